"""Plots of recorded field activity: lines for 0-D/1-D snapshots, images over time, 2-D maps,
max-projections for 3-D. All figures are written atomically."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from intentio.atomic import atomic_path  # noqa: E402
from intentio.dft import Recording  # noqa: E402


def save_figure(figure, path: str | os.PathLike, dpi: int = 110) -> Path:
    """Save a matplotlib figure to ``path`` via a temporary file and a rename."""
    try:
        with atomic_path(path) as tmp:
            figure.savefig(tmp, dpi=dpi, bbox_inches="tight", format=Path(path).suffix[1:] or "png")
    finally:
        plt.close(figure)
    return Path(path)


def _panel(ax_time, ax_final, name: str, times: np.ndarray, data: np.ndarray) -> None:
    if data.ndim == 1:  # node: activation over time
        ax_time.plot(times, data)
        ax_time.axhline(0.0, color="grey", lw=0.5)
        ax_time.set_ylabel("u")
        ax_final.axis("off")
    elif data.ndim == 2:  # 1-D field: space-time image + final profile
        image = ax_time.imshow(
            data.T,
            aspect="auto",
            origin="lower",
            cmap="viridis",
            extent=(times[0], times[-1], -0.5, data.shape[1] - 0.5),
        )
        ax_time.figure.colorbar(image, ax=ax_time)
        ax_time.set_ylabel("sample")
        ax_final.plot(data[-1])
        ax_final.axhline(0.0, color="grey", lw=0.5)
        ax_final.set_title(f"t = {times[-1]:.0f} ms")
    else:  # 2-D: final map; 3-D: max over the last dimension
        frame = data[-1] if data.ndim == 3 else data[-1].max(axis=-1)
        ax_time.plot(times, data.reshape(len(times), -1).max(axis=1))
        ax_time.set_ylabel("max u")
        image = ax_final.imshow(frame.T, origin="lower", cmap="viridis")
        ax_final.figure.colorbar(image, ax=ax_final)
        ax_final.set_title(
            f"t = {times[-1]:.0f} ms" + (" (max over dim 2)" if data.ndim == 4 else "")
        )
    ax_time.set_title(name)
    ax_time.set_xlabel("time [ms]")


def plot_recording(
    recording: Recording, path: str | os.PathLike, names: list[str] | None = None
) -> Path:
    """One row per recorded element: its history and its final state."""
    names = names or recording.names
    figure, axes = plt.subplots(
        len(names),
        2,
        figsize=(11, 2.8 * len(names)),
        squeeze=False,
        gridspec_kw={"width_ratios": (2.2, 1)},
    )
    for row, name in zip(axes, names):
        _panel(row[0], row[1], name, recording.times, recording[name])
    figure.tight_layout()
    return save_figure(figure, path)
