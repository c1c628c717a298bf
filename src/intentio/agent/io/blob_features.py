"""Metric shape features of one blob, from pixels and depth only.

The blob's pixels are lifted to table-frame points with depth and the camera model and drawn
as a **top-view height map** (the highest point seen in each cell of a metric grid on the
table plane). From above, every shape looks like itself whatever the camera's pan and tilt: a
square plateau (cube), a long plateau (block), a dome (sphere), a small tall disc (cylinder), a
wide thin disc (plate), a ring with a hole (donut), a curved tube (banana). The features
describe that map: size, height, flatness, holes, convexity, elongation, tube thickness.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

# one entry per feature: the name and what it tells apart
FEATURES: dict[str, str] = {
    "area": "top-view footprint (m^2): plate and banana are large, cube and cylinder small",
    "height": "top of the blob above the table (m): plate lowest, cylinder highest",
    "length": "major axis of the footprint (m): block, banana, plate long",
    "width": "minor axis of the footprint (m): banana and block narrow against their length",
    "thickness": "twice the largest inner distance to the footprint edge (m): tubes are thin",
    "height_per_width": "height over width: tall cylinder, flat plate",
    "flatness": "mean height over the top height: plateaus near 1, dome and tubes lower",
    "plateau": "fraction of the footprint within 15 % of the top height",
    "rim_height": "mean height at the footprint edge over the top height: dome and tube low",
    "hole": "fraction of the filled footprint that is a hole: the donut",
    "euler": "Euler number of the footprint: 0 with one hole",
    "eccentricity": "of the footprint's ellipse: block and banana high",
    "box_fill": "footprint over its oriented bounding box: square 1, disc 0.79, arc low",
    "centre_height": "height at the footprint's centroid over the top height: 0 in a hole/arc",
}
FEATURE_NAMES: tuple[str, ...] = tuple(FEATURES)
CROSS = ndimage.generate_binary_structure(2, 1)
SQUARE = np.ones((3, 3), dtype=bool)


@dataclass(frozen=True)
class TopView:
    """A blob's top-view height map on a metric grid of the table plane."""

    height: np.ndarray  # (nx, ny) highest point per cell (m), 0 where none
    occupied: np.ndarray  # (nx, ny) bool: footprint (small gaps closed)
    cell: float  # m
    origin: np.ndarray  # table-frame x, y of cell (0, 0)


def group_max(index: np.ndarray, values: np.ndarray, size: int, empty: float = 0.0) -> np.ndarray:
    """Maximum of ``values`` per group ``index`` in 0..size-1 (``empty`` for empty groups): a
    sort and ``np.maximum.reduceat``, several times faster than ``np.maximum.at``."""
    out = np.full(size, empty, dtype=float)
    if index.size == 0:
        return out
    order = np.argsort(index, kind="stable")
    ordered = index[order]
    starts = np.flatnonzero(np.r_[True, ordered[1:] != ordered[:-1]])
    out[ordered[starts]] = np.maximum.reduceat(values[order], starts)
    return out


def top_view(points: np.ndarray, cell: float) -> TopView:
    """The top-view height map of table-frame points (N, 3)."""
    origin = points[:, :2].min(axis=0) - 2 * cell
    index = np.floor((points[:, :2] - origin) / cell).astype(np.intp)
    shape = tuple(index.max(axis=0) + 3)
    flat = index[:, 0] * shape[1] + index[:, 1]
    height = group_max(flat, points[:, 2], shape[0] * shape[1]).reshape(shape)
    seen = height > 0
    # close one-cell gaps between sparse samples; a hole (the donut's) is many cells wide
    occupied = ndimage.binary_closing(seen, structure=SQUARE, border_value=0) | seen
    filler = ndimage.grey_dilation(height, size=(3, 3))
    height = np.where(seen, height, np.where(occupied, filler, 0.0))
    return TopView(height, occupied, cell, origin)


def blob_features(points: np.ndarray, cell: float) -> tuple[np.ndarray, TopView]:
    """The feature vector (order of FEATURE_NAMES) of a blob's table-frame points (N, 3).

    Shape descriptors come from numpy moments and ndimage on the small top-view grid (the
    quantities of scikit-image's ``regionprops``, at a fraction of its cost). Solidity (convex
    hull) was dropped: grouped cross-validation on the training data showed no loss without
    it (box_fill, hole and centre_height carry the banana and the donut), and it was the one
    per-blob call left."""
    view = top_view(points, cell)
    occupied, height = view.occupied, view.height
    top = float(points[:, 2].max())  # renders have no stray depth pixels
    inside = height[occupied]
    area_cells = float(inside.size)
    filled = ndimage.binary_fill_holes(occupied)
    n_holes = ndimage.label(filled & ~occupied, structure=CROSS)[1]
    distance = ndimage.distance_transform_edt(np.pad(occupied, 1))[1:-1, 1:-1]
    rim = (distance > 0) & (distance <= 1.5)
    coords = np.argwhere(occupied).astype(float)
    centre = coords.mean(axis=0)
    centred = coords - centre
    # skimage's axis lengths: 4 sqrt(eigenvalue) of the covariance (+1/12 per cell square)
    eigen, axes = np.linalg.eigh(centred.T @ centred / area_cells + np.eye(2) / 12.0)
    minor, major = 4.0 * np.sqrt(eigen)
    spans = np.ptp(centred @ axes, axis=0) + 1.0
    ci, cj = np.clip(np.rint(centre).astype(int), 0, np.array(occupied.shape) - 1)
    width = minor * cell
    values = {
        "area": area_cells * cell**2,
        "height": top,
        "length": major * cell,
        "width": width,
        "thickness": 2.0 * float(distance.max()) * cell,
        "height_per_width": top / max(width, cell),
        "flatness": float(inside.mean()) / top,
        "plateau": float(np.mean(inside > 0.85 * top)),
        "rim_height": float(height[rim].mean()) / top,
        "hole": 1.0 - area_cells / float(filled.sum()),
        "euler": float(1 - n_holes),  # of a connected footprint
        "eccentricity": float(np.sqrt(max(0.0, 1.0 - eigen[0] / eigen[1]))),
        "box_fill": area_cells / float(np.prod(spans)),
        "centre_height": float(height[ci, cj]) / top,
    }
    return np.array([values[name] for name in FEATURE_NAMES]), view
