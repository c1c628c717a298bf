"""The sampling of the table plane shared by every allocentric field of the agent.

Scene memory, index memory, relations and the arm target all live on one grid, so their
outputs can be coupled sample to sample without resampling. Rows run along the table's x axis
(away from the robot), columns along y (to the robot's left); sample centres sit at
``x_min + (i + 0.5) * resolution``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class TableGrid:
    """A regular grid over the table top, in metres of the table frame."""

    x_min: float
    y_min: float
    rows: int
    cols: int
    resolution: float  # metres per sample

    @classmethod
    def over_table(cls, size: tuple[float, float], resolution: float = 0.01) -> TableGrid:
        """The grid covering a table of ``size`` (x, y) metres centred at the origin."""
        if resolution <= 0 or not math.isfinite(resolution):
            raise ValueError(f"TableGrid: resolution must be a positive number, got {resolution}")
        rows = max(1, round(size[0] / resolution))
        cols = max(1, round(size[1] / resolution))
        return cls(-rows * resolution / 2, -cols * resolution / 2, rows, cols, resolution)

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, cols) of a field on this grid."""
        return (self.rows, self.cols)

    def to_samples(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """Fractional (row, col) sample coordinates of table points."""
        row = (np.asarray(x, float) - self.x_min) / self.resolution - 0.5
        col = (np.asarray(y, float) - self.y_min) / self.resolution - 0.5
        return row, col

    def to_metres(self, row, col) -> tuple[np.ndarray, np.ndarray]:
        """Table (x, y) of fractional sample coordinates."""
        x = self.x_min + (np.asarray(row, float) + 0.5) * self.resolution
        y = self.y_min + (np.asarray(col, float) + 0.5) * self.resolution
        return x, y

    def contains(self, x: float, y: float) -> bool:
        """Whether a table point lies on the grid."""
        row, col = self.to_samples(x, y)
        return bool(-0.5 <= row <= self.rows - 0.5 and -0.5 <= col <= self.cols - 0.5)

    def centroid(self, output: np.ndarray, threshold: float = 0.5) -> tuple[float, float] | None:
        """Table (x, y) of the output-weighted centre of the supra-threshold samples of a 2-D
        field output, or None without such samples (an observation, never a decision)."""
        weights = np.where(output > threshold, output, 0.0)
        total = float(weights.sum())
        if total <= 0.0:
            return None
        rows, cols = np.indices(output.shape)
        x, y = self.to_metres((weights * rows).sum() / total, (weights * cols).sum() / total)
        return float(x), float(y)
