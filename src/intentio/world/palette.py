"""Named colours and object shapes of the simulated world."""

from __future__ import annotations

import colorsys

# well-separated hues, full saturation; values are sRGB in 0..1
COLOURS: dict[str, tuple[float, float, float]] = {
    "red": (0.85, 0.08, 0.08),
    "orange": (0.95, 0.50, 0.05),
    "yellow": (0.92, 0.85, 0.10),
    "green": (0.10, 0.70, 0.15),
    "cyan": (0.05, 0.75, 0.80),
    "blue": (0.10, 0.20, 0.85),
    "purple": (0.50, 0.15, 0.75),
    "magenta": (0.85, 0.10, 0.65),
}
SHAPES: tuple[str, ...] = ("cube", "block", "sphere", "cylinder", "plate", "donut", "banana")
# default size per shape (metres): the extent that a scene's 'size' scales
DEFAULT_SIZES: dict[str, float] = {
    "cube": 0.045,
    "block": 0.09,
    "sphere": 0.05,
    "cylinder": 0.07,
    "plate": 0.14,
    "donut": 0.08,
    "banana": 0.15,
}
TABLE_COLOUR = (0.78, 0.76, 0.72)


def hue_degrees(colour: str) -> float:
    """The hue (0..360) of a palette colour."""
    r, g, b = COLOURS[colour]
    return colorsys.rgb_to_hsv(r, g, b)[0] * 360.0
