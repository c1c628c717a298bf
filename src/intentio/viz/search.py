"""The figure of a visual search: camera frames at the fixations, the priority map on the
table with the fixation targets, and the index memory's searched slice."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .fields import save_figure  # noqa: E402

MAX_FRAMES = 6


def plot_search(result, path: str | os.PathLike) -> Path:
    """``result`` is a :class:`intentio.agent.search.SearchResult` run with frames kept."""
    net = result.network
    grid = net.perception.grid
    frames = result.frames[-MAX_FRAMES:]
    columns = max(len(frames), 2)
    figure, axes = plt.subplots(2, columns, figsize=(3.2 * columns, 6.4), squeeze=False)
    for ax, frame, fixation in zip(axes[0], frames, result.saccades[-len(frames) :]):
        ax.imshow(frame["rgb"])
        h, w = frame["rgb"].shape[:2]
        ax.plot([w / 2], [h / 2], "w+", ms=14, mew=2)
        verdict = "match" if fixation.match else "mismatch"
        ax.set_title(f"{frame['time_ms']:.0f} ms: {fixation.shape}, {verdict}", fontsize=9)
    for ax in axes[0][len(frames) :]:
        ax.axis("off")
    # seen from the robot (looking along +x): left (+y) is on the left, away (+x) is up
    extent = (grid.y_min + grid.cols * grid.resolution, grid.y_min,
              grid.x_min, grid.x_min + grid.rows * grid.resolution)  # fmt: skip
    arch = net.arch
    priority = arch[net.perception.outputs["priority"].element].output
    seen = arch[net.perception.element("seen")].output
    ax = axes[1][0]
    ax.imshow(seen + priority, origin="lower", extent=extent, cmap="viridis")
    targets = np.array([f.target for f in result.saccades]) if result.saccades else np.zeros((0, 2))
    ax.plot(targets[:, 1], targets[:, 0], "w.-", lw=0.8)
    for k, (x, y) in enumerate(targets):
        ax.text(y, x, str(k + 1), color="w", fontsize=8)
    ax.set_title("seen + priority (table), fixations", fontsize=9)
    ax.set_xlabel("y [m] (left +)")
    ax.set_ylabel("x [m] (away +)")
    memory = arch[net.index_memory.outputs["memory"].element].output[net.params.standin_index]
    ax = axes[1][1]
    ax.imshow(memory, origin="lower", extent=extent, cmap="magma", vmin=0, vmax=1)
    title = "index memory (searched index)"
    if result.location is not None:
        ax.plot([result.location[1]], [result.location[0]], "c+", ms=12)
        title += f": ({result.location[0]:.2f}, {result.location[1]:.2f}) m"
    ax.set_title(title, fontsize=9)
    for ax in axes[1][2:]:
        ax.axis("off")
    verdict = "found" if result.found else ("not found" if result.ended else "did not end")
    figure.suptitle(f"search: {verdict} after {result.time_ms:.0f} ms, "
                    f"{len(result.saccades)} saccade(s)")  # fmt: skip
    return save_figure(figure, path)
