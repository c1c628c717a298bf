"""Pictures of the world: what the camera sees, its depth image, an overview."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .fields import save_figure  # noqa: E402


def plot_world_views(observation, overview: np.ndarray, path: str | os.PathLike) -> Path:
    """Camera RGB, depth (m) and the overview image side by side."""
    figure, axes = plt.subplots(1, 3, figsize=(15, 4), gridspec_kw={"width_ratios": (1, 1, 1.4)})
    axes[0].imshow(observation.rgb)
    axes[0].set_title(
        f"camera (pan {np.degrees(observation.pan):.0f} deg, tilt "
        f"{np.degrees(observation.tilt):.0f} deg)"
    )
    image = axes[1].imshow(observation.depth, cmap="viridis")
    figure.colorbar(image, ax=axes[1], label="depth [m]")
    axes[1].set_title("depth")
    axes[2].imshow(overview)
    axes[2].set_title("overview")
    for ax in axes:
        ax.set_xticks([])
        ax.set_yticks([])
    return save_figure(figure, path)
