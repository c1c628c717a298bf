"""Figure-4-style pictures of a run: per key moment the robot's camera image with its fixation,
the priority map, the index memory and the arm target; the final overview; video frames.

Table-plane fields are drawn as the robot sees the table from its base (:data:`VIEW`): +x
(away from the robot) points up, +y (the robot's left) points left, axes in metres of the table
frame. Colours are activation u; the black contour is the threshold u = 0, so a peak is the
region inside it.
"""

from __future__ import annotations

import os
import textwrap
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib import patheffects

from .fields import plt, save_figure

VIEW = "seen from the robot's base: +x (away from the robot) up, +y (robot's left) to the left"
FIXATION_STYLE = dict(marker="+", color="white", markersize=18, markeredgewidth=2.5)
COLOUR_SPAN = 1.0  # activation: the colour scale covers at least [-1, 1] around the threshold
LABEL_WIDTH = 40  # characters per line of a snapshot's label
STACKED = 0.03  # m: objects closer than this share a spot on the overview map
LABEL = dict(
    color="white",
    fontsize=7,
    ha="center",
    va="bottom",
    path_effects=[patheffects.withStroke(linewidth=2, foreground="black")],
)


def _extent(table_extent: tuple[float, float, float, float]) -> tuple[float, ...]:
    """imshow extent of a (rows along x, cols along y) array: y across, x up (then the y axis
    is inverted so that +y is on the left)."""
    x0, x1, y0, y1 = table_extent
    return (y0, y1, x0, x1)


def draw_table_field(ax, data: np.ndarray, table_extent, title: str, cmap: str = "viridis"):
    """One table-plane field in the robot's view, with the threshold contour; returns the
    image (for a colour bar)."""
    extent = _extent(table_extent)
    # the colour range always spans the threshold, so a field without a peak looks dark
    # instead of showing its noise at full contrast
    low, high = min(float(data.min()), -COLOUR_SPAN), max(float(data.max()), COLOUR_SPAN)
    image = ax.imshow(
        data, origin="lower", extent=extent, cmap=cmap, aspect="equal", vmin=low, vmax=high
    )
    if data.min() < 0.0 < data.max():
        ax.contour(data, levels=[0.0], colors="k", linewidths=0.8, origin="lower", extent=extent)
    ax.set_xlim(extent[1], extent[0])  # +y (the robot's left) on the left
    ax.set_xlabel("y (m)  ← left", fontsize=7)
    ax.set_ylabel("x (m)  away →", fontsize=7)
    ax.tick_params(labelsize=6)
    ax.set_title(title, fontsize=8)
    return image


def _peak_xy(data: np.ndarray, table_extent) -> tuple[float, float]:
    x0, x1, y0, y1 = table_extent
    row, col = np.unravel_index(int(np.argmax(data)), data.shape)
    x = x0 + (row + 0.5) * (x1 - x0) / data.shape[0]
    y = y0 + (col + 0.5) * (y1 - y0) / data.shape[1]
    return float(x), float(y)


def _index_memory(ax, memory: np.ndarray, labels: Sequence[str], table_extent) -> object:
    """Max over object indices, each supra-threshold slice labelled at its peak."""
    flat = memory.max(axis=0) if memory.ndim == 3 else memory
    image = draw_table_field(ax, flat, table_extent, "index memory (max over objects)")
    if memory.ndim == 3:
        for i, layer in enumerate(memory):
            if layer.max() > 0.0:
                x, y = _peak_xy(layer, table_extent)
                name = labels[i] if i < len(labels) else f"#{i}"
                ax.annotate(name, (y, x), xytext=(0, 7), textcoords="offset points", **LABEL)
    return image


def _blank(ax, title: str) -> None:
    ax.text(0.5, 0.5, "not recorded", ha="center", va="center", transform=ax.transAxes)
    ax.set_title(title, fontsize=8)
    ax.set_xticks([])
    ax.set_yticks([])


def plot_snapshots(snapshots: Sequence, path: str | os.PathLike, title: str = "") -> Path:
    """The Figure-4 grid: one row per :class:`~intentio.agent.run_result.Snapshot`."""
    if not snapshots:
        raise ValueError("plot_snapshots: no snapshots to draw")
    figure, axes = plt.subplots(
        len(snapshots), 4, figsize=(13, 3.1 * len(snapshots)), squeeze=False
    )
    for row, snap in zip(axes, snapshots):
        camera = row[0]
        camera.imshow(snap.camera_rgb)
        if snap.fixation_px is not None:
            camera.plot(*snap.fixation_px, **FIXATION_STYLE)
        camera.set_xticks([])
        camera.set_yticks([])
        label = textwrap.fill(snap.label, LABEL_WIDTH)
        camera.set_title(f"t = {snap.time_ms / 1000:.2f} s · {label}", fontsize=8)
        camera.set_xlabel("robot camera, + fixation", fontsize=7)
        panels = [
            (row[1], snap.priority, "priority map"),
            (row[2], snap.index_memory, None),
            (row[3], snap.arm_target, "arm target"),
        ]
        for ax, data, name in panels:
            if data is None:
                _blank(ax, name or "index memory")
                continue
            data = np.asarray(data, float)
            if name is None:
                image = _index_memory(ax, data, snap.object_labels, snap.table_extent)
            else:
                image = draw_table_field(ax, data, snap.table_extent, name)
            figure.colorbar(image, ax=ax, fraction=0.046, pad=0.02).ax.tick_params(labelsize=6)
    figure.suptitle((title + "\n" if title else "") + f"fields {VIEW}; contour: u = 0", fontsize=9)
    # fixed spacing: tight_layout would measure every tick label again (seconds per figure)
    figure.subplots_adjust(wspace=0.35, hspace=0.35, top=1 - 0.85 / figure.get_figheight())
    return save_figure(figure, path)


def plot_overview(
    overview_rgb: np.ndarray | None,
    objects: Mapping[str, Sequence[float]],
    table_size: tuple[float, float],
    path: str | os.PathLike,
    title: str = "",
    highlight: Sequence[str] = (),
) -> Path:
    """The final state: the overview camera image (if any) and a map of the final object
    positions (ground truth, evaluation only) in the robot's view; ``highlight`` names the
    objects the plan moved."""
    panels = 2 if overview_rgb is not None else 1
    figure, axes = plt.subplots(1, panels, figsize=(5.5 * panels, 4.2), squeeze=False)
    if overview_rgb is not None:
        axes[0, 0].imshow(overview_rgb)
        axes[0, 0].set_axis_off()
        axes[0, 0].set_title("overview camera, end of run", fontsize=9)
    ax = axes[0, -1]
    half_x, half_y = table_size[0] / 2, table_size[1] / 2
    ax.add_patch(plt.Rectangle((-half_y, -half_x), 2 * half_y, 2 * half_x, color="0.9", zorder=0))
    labelled: list[tuple[float, float]] = []
    for name, (x, y, *_z) in objects.items():
        moved = name in highlight
        ax.plot(
            y, x, "o", color="tab:red" if moved else "0.4", markersize=6, zorder=3 if moved else 2
        )
        # stacked objects (a donut on its plate) get their labels one below the other
        below = sum(np.hypot(x - a, y - b) < STACKED for a, b in labelled)
        labelled.append((x, y))
        ax.annotate(name, (y, x), fontsize=7, xytext=(3, 3 - 9 * below), textcoords="offset points")
    ax.set_xlim(half_y, -half_y)
    ax.set_ylim(-half_x, half_x)
    ax.set_aspect("equal")
    ax.set_xlabel("y (m)  ← left", fontsize=8)
    ax.set_ylabel("x (m)  away from the robot →", fontsize=8)
    ax.set_title("final positions (ground truth; red: moved by the plan)", fontsize=9)
    if title:
        figure.suptitle(title, fontsize=10)
    return save_figure(figure, path)


def field_rgb(data: np.ndarray, vmin: float = -5.0, vmax: float = 5.0) -> np.ndarray:
    """A table-plane field as an RGB uint8 image in the robot's view (+x up, +y left),
    activation mapped from [vmin, vmax] onto viridis."""
    view = np.asarray(data, float)[::-1, ::-1]  # row 0 = far edge (max x), col 0 = max y
    scaled = np.clip((view - vmin) / (vmax - vmin), 0.0, 1.0)
    return (plt.get_cmap("viridis")(scaled)[..., :3] * 255).astype(np.uint8)


def _to_height(image: np.ndarray, height: int) -> np.ndarray:
    """Nearest-neighbour rescale of an H x W x 3 image to ``height`` rows, aspect kept."""
    rows = np.minimum((np.arange(height) * image.shape[0] / height).astype(int), image.shape[0] - 1)
    width = max(1, round(image.shape[1] * height / image.shape[0]))
    cols = np.minimum((np.arange(width) * image.shape[1] / width).astype(int), image.shape[1] - 1)
    return image[rows][:, cols]


def video_frame(
    overview_rgb: np.ndarray,
    camera_rgb: np.ndarray,
    fields: Sequence[np.ndarray],
    height: int = 240,
    vmin: float = -5.0,
    vmax: float = 5.0,
) -> np.ndarray:
    """One video frame: overview camera, robot camera and the table-plane ``fields`` (e.g.
    priority map and arm target, in the robot's view) side by side, all ``height`` pixels high;
    the width is padded to a multiple of 16 (what H.264 encoders want)."""
    if height < 16 or height % 16:
        raise ValueError(f"video_frame: height must be a multiple of 16, got {height}")
    parts = [np.asarray(overview_rgb, np.uint8)[..., :3], np.asarray(camera_rgb, np.uint8)[..., :3]]
    parts += [field_rgb(f, vmin, vmax) for f in fields]
    scaled = [_to_height(p, height) for p in parts]
    gap = np.full((height, 4, 3), 255, np.uint8)
    frame = np.concatenate([x for p in scaled for x in (p, gap)][:-1], axis=1)
    pad = -frame.shape[1] % 16
    return np.pad(frame, ((0, 0), (0, pad), (0, 0)), constant_values=255)
