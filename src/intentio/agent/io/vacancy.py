"""The scene memory's ``empty`` input from the retinal features: where the camera sees bare
table (MODEL.md 5.3: a moved object's old place is forgotten when the robot looks there)."""

from __future__ import annotations

import numpy as np
from scipy.ndimage import gaussian_filter

from ..table_grid import TableGrid


def vacancy_evidence(
    table_xy: np.ndarray, saliency: np.ndarray, grid: TableGrid, smoothing: float = 1.0
) -> np.ndarray:
    """The ``empty`` input: per table-grid sample, the fraction of retinal cells seen there
    that show bare table (saliency < 0.5), smoothed over ``smoothing`` samples; 0 where
    nothing is seen. ``table_xy`` (r, c, 2) and ``saliency`` (r, c) are the retinal features."""
    xy = np.asarray(table_xy, float).reshape(-1, 2)
    bare = np.asarray(saliency, float).reshape(-1) < 0.5
    seen = np.isfinite(xy).all(axis=1)
    row, col = grid.to_samples(xy[seen, 0], xy[seen, 1])
    cell = _cells(row, col, grid)
    total = _count(cell, grid)
    table = _count(cell[bare[seen]], grid)
    total = gaussian_filter(total, smoothing, mode="constant")
    table = gaussian_filter(table, smoothing, mode="constant")
    return np.where(total > 0.25, table / np.maximum(total, 1e-12), 0.0)


def _cells(row: np.ndarray, col: np.ndarray, grid: TableGrid) -> np.ndarray:
    """Flat grid cell of each fractional (row, col), -1 off the grid: the bins of
    ``np.histogram2d`` with edges at the samples' half-way points, found as it finds them
    (``searchsorted``, a point on the last edge in the last bin), without its overhead."""
    index = []
    for values, n in ((row, grid.rows), (col, grid.cols)):
        edges = np.arange(n + 1) - 0.5
        k = np.searchsorted(edges, values, side="right") - 1
        k[values == edges[-1]] -= 1
        index.append(k)
    on_grid = (index[0] >= 0) & (index[0] < grid.rows) & (index[1] >= 0) & (index[1] < grid.cols)
    return np.where(on_grid, index[0] * grid.cols + index[1], -1)


def _count(cell: np.ndarray, grid: TableGrid) -> np.ndarray:
    """Points per grid cell (float, as ``np.histogram2d`` gives them)."""
    counts = np.bincount(cell[cell >= 0], minlength=grid.rows * grid.cols)
    return counts.reshape(grid.shape).astype(float)
