"""The figure of one transport: where the arm was sent, the relational location, and the
elementary behaviours' nodes over time."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from intentio.dft import Recording

from .fields import plt, save_figure


def plot_transport(
    recording: Recording,
    path: str | os.PathLike,
    arm_target: str,
    location: str,
    behaviours: dict[str, str],
) -> Path:
    """Arm target and relational location field (each the max over time: every place the
    arm was sent to, the place that was chosen) and each behaviour's intention / CoS-memory
    nodes over time."""
    figure = plt.figure(figsize=(12, 7))
    grid = figure.add_gridspec(2, 2, height_ratios=(1, 1.1))
    times = recording.times
    for column, (name, title) in enumerate(
        ((arm_target, "arm target"), (location, "relational location"))
    ):
        ax = figure.add_subplot(grid[0, column])
        frame = recording[name].max(axis=0)
        image = ax.imshow(frame, origin="lower", cmap="viridis", aspect="equal")
        figure.colorbar(image, ax=ax)
        ax.set_title(f"{title} (max over time)\n{name}", fontsize=9)
        ax.set_xlabel("y sample (robot's left ->)")
        ax.set_ylabel("x sample (away from robot ->)")
    ax = figure.add_subplot(grid[1, :])
    for offset, prefix in enumerate(reversed(behaviours.values())):
        for kind, style in (("intention", "-"), ("cos_memory", "--")):
            trace = recording[prefix + kind]
            ax.plot(times, np.clip(trace, -6, 6) / 12 + offset, style, lw=1)
        ax.axhline(offset, color="grey", lw=0.3)
    ax.set_yticks(range(len(behaviours)), list(reversed(behaviours)))
    ax.set_xlabel("time [ms]  (solid: intention, dashed: CoS memory; line = threshold)")
    ax.set_title("elementary behaviours")
    figure.tight_layout()
    return save_figure(figure, path)
