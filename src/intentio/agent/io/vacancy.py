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
    edges = (np.arange(grid.rows + 1) - 0.5, np.arange(grid.cols + 1) - 0.5)
    total = np.histogram2d(row, col, bins=edges)[0]
    table = np.histogram2d(row[bare[seen]], col[bare[seen]], bins=edges)[0]
    total = gaussian_filter(total, smoothing, mode="constant")
    table = gaussian_filter(table, smoothing, mode="constant")
    return np.where(total > 0.25, table / np.maximum(total, 1e-12), 0.0)
