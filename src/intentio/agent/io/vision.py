"""Field inputs from one observation: hue x space, saliency, height, shape and the table
location seen at each cell of the retinal field grid.

Pixels are pooled into field cells with ``np.bincount`` over a per-pixel cell index (exact
area pooling; any image size and grid), never with Python loops over pixels. The robot is left
out by colour: foreground pixels must be above the table (depth) *and* saturated (the robot is
grey), see :mod:`intentio.agent.io.segmentation`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from intentio.agent.parameters import VisionParameters
from intentio.world import SHAPES, Observation

from .blob_features import FEATURE_NAMES, group_max
from .kernels import compiled
from .segmentation import Segmentation, segment
from .shapes import Blob, ShapeClassifier, blobs_of_segmentation

DEFAULT_GRID = (48, 64)  # rows x cols of the retinal fields (MODEL.md 4.3: 64 x 48)
DEFAULT_HUE_SAMPLES = 36  # 10 degrees per hue sample


@dataclass(frozen=True)
class RetinalFeatures:
    """Field inputs computed from one Observation, at field resolution (rows x cols)."""

    hue: np.ndarray  # (rows, cols, n_hue) in [0, 1]: fraction of the cell's pixels that are
    # object pixels of hue sample k (cyclic over 0..360 deg, sample k at k * 360 / n_hue,
    # linear interpolation between the two nearest samples), weighted by saturation
    saliency: np.ndarray  # (rows, cols) in [0, 1]: fraction of object (non-table) pixels
    height: np.ndarray  # (rows, cols) highest object point in the cell, metres above the
    # table top (0 on the table/outside)
    shape: np.ndarray  # (rows, cols, n_shapes) class probabilities of the blobs covering the
    # cell, weighted by the fraction of the cell they cover (so inside a blob it is that
    # blob's probability; 0 where no object and on fragments smaller than
    # VisionParameters.min_blob_area); order = intentio.world.palette.SHAPES
    table_xy: np.ndarray  # (rows, cols, 2) table-frame x, y (metres) of the surface seen at
    # the cell centre (NaN where the ray misses the table/objects: floor, robot)
    blobs: tuple[Blob, ...] = ()  # the measured and classified blobs (for reports and tests)
    labels: np.ndarray | None = None  # (H, W) blob label image at camera resolution
    blob_height: np.ndarray | None = None  # (rows, cols) top (m) of the classified blob that
    # covers most of the cell, 0 where none: one height per object, for the attended height
    object_xy: np.ndarray | None = None  # (rows, cols, 2) table-frame centre of the footprint
    # of the blob that covers most of the cell, else table_xy: where an object stands, for
    # the scene memory (table_xy is the surface seen, ~2 cm towards the camera on a cube)
    blob_axis: np.ndarray | None = None  # (rows, cols) major axis (rad, table frame, from +x
    # towards +y) of the footprint of the blob that covers most of the cell, 0 where none
    blob_elongation: np.ndarray | None = None  # (rows, cols) that blob's eccentricity (0 for
    # a round footprint, near 1 for a long one), 0 where none: how much its axis means


@lru_cache(maxsize=8)
def _cells(height: int, width: int, rows: int, cols: int) -> tuple[np.ndarray, ...]:
    """Per-pixel cell index (H*W,), pixel count per cell (rows*cols,), and the flat pixels
    ordered by cell (ascending within one) with where each cell's run starts (rows*cols+1,)."""
    row = np.arange(height) * rows // height
    col = np.arange(width) * cols // width
    cell = (row[:, None] * cols + col[None, :]).ravel()
    counts = np.bincount(cell, minlength=rows * cols).astype(np.float64)
    order = np.argsort(cell, kind="stable")
    starts = np.r_[0, np.cumsum(counts.astype(np.intp))]
    for array in (cell, counts, order, starts):
        array.setflags(write=False)
    return cell, counts, order, starts


def _pool_hue(seg: Segmentation, cell, counts, fg, n_hue: int) -> np.ndarray:
    position = seg.hue.ravel()[fg] * (n_hue / 360.0)
    lower = np.floor(position)
    upper_weight = position - lower
    lower = lower.astype(np.intp) % n_hue
    weight = seg.saturation.ravel()[fg]
    base = cell[fg] * n_hue
    size = counts.size * n_hue
    total = np.bincount(base + lower, weight * (1.0 - upper_weight), minlength=size)
    total += np.bincount(base + (lower + 1) % n_hue, weight * upper_weight, minlength=size)
    return np.clip(total.reshape(counts.size, n_hue) / counts[:, None], 0.0, 1.0)


def _pool_blobs(seg: Segmentation, blobs, cell, counts):
    """Coverage-weighted shape probabilities; top height, table-frame centre, footprint axis
    and eccentricity of the blob covering most of each cell (0, NaN, 0, 0 where none)."""
    table = np.zeros((seg.n_blobs + 1, len(SHAPES)))
    tops = np.zeros(seg.n_blobs + 1)
    centres = np.full((seg.n_blobs + 1, 2), np.nan)
    axes, elongations = np.zeros(seg.n_blobs + 1), np.zeros(seg.n_blobs + 1)
    eccentricity = FEATURE_NAMES.index("eccentricity")
    for blob in blobs:
        table[blob.label] = blob.probabilities
        tops[blob.label] = blob.height
        centres[blob.label] = blob.table_xy
        axes[blob.label] = blob.axis
        elongations[blob.label] = blob.features[eccentricity]
    labels = seg.labels.ravel()
    inside = np.flatnonzero(labels)
    cover = np.bincount(
        cell[inside] * (seg.n_blobs + 1) + labels[inside],
        minlength=counts.size * (seg.n_blobs + 1),
    ).reshape(counts.size, seg.n_blobs + 1)
    cover[:, 0] = 0  # no blob
    dominant = np.argmax(cover, axis=1)
    pooled = cover @ table / counts[:, None]
    return pooled, tops[dominant], centres[dominant], axes[dominant], elongations[dominant]


def _table_xy(seg: Segmentation, rows: int, cols: int, params: VisionParameters) -> np.ndarray:
    height, width = seg.depth.shape
    v = ((np.arange(rows) + 0.5) * height / rows).astype(np.intp)
    u = ((np.arange(cols) + 0.5) * width / cols).astype(np.intp)
    vv, uu = np.meshgrid(v, u, indexing="ij")
    points = seg.points(vv, uu)
    z = points[..., 2]
    # the floor lies below the table; the robot is above it but not foreground
    hit = (z >= -params.table_tolerance) & (
        seg.foreground[vv, uu] | (z <= params.foreground_height)
    )
    return np.where(hit[..., None], points[..., :2], np.nan)


def encode_observation(
    obs: Observation,
    grid: tuple[int, int] = DEFAULT_GRID,
    n_hue: int = DEFAULT_HUE_SAMPLES,
    classifier: ShapeClassifier | None = None,
    params: VisionParameters | None = None,
) -> RetinalFeatures:
    """The retinal field inputs of one observation at ``grid`` = (rows, cols)."""
    params = params or VisionParameters()
    rows, cols = grid
    height, width = obs.depth.shape
    if not (0 < rows <= height and 0 < cols <= width) or n_hue < 2:
        raise ValueError(
            f"encode_observation: grid {grid} must be at most the image ({height}, {width}) "
            f"and n_hue ({n_hue}) at least 2"
        )
    seg = segment(obs, params)
    blobs = blobs_of_segmentation(seg, obs.intrinsics.focal, classifier, params)
    cell, counts, order, starts = _cells(height, width, rows, cols)
    kernels = compiled()
    whole_blocks = height % rows == 0 and width % cols == 0
    if kernels is None:
        fg = np.flatnonzero(seg.foreground)
        saliency = np.bincount(cell[fg], minlength=counts.size) / counts
        hue = _pool_hue(seg, cell, counts, fg, n_hue)
        if whole_blocks:  # a reshape-max
            top = seg.height.reshape(rows, height // rows, cols, width // cols).max(axis=(1, 3))
        else:
            top = group_max(cell[fg], seg.height.ravel()[fg], counts.size)
    else:
        saliency, hue, top = kernels.pool_pixels(
            seg.hue, seg.saturation, seg.foreground, seg.height, order, starts, counts, n_hue,
            np.float32(n_hue / 360.0),
        )  # fmt: skip
        if not whole_blocks:  # as group_max gives it (heights off the foreground are 0)
            top = top.astype(np.float64)
    shape, blob_top, blob_centre, blob_axis, blob_elongation = _pool_blobs(seg, blobs, cell, counts)
    table_xy = _table_xy(seg, rows, cols, params)
    blob_centre = blob_centre.reshape(rows, cols, 2)
    return RetinalFeatures(
        hue=hue.reshape(rows, cols, n_hue),
        saliency=saliency.reshape(rows, cols),
        height=top.reshape(rows, cols),
        shape=shape.reshape(rows, cols, len(SHAPES)),
        table_xy=table_xy,
        blobs=tuple(blobs),
        labels=seg.labels,
        blob_height=blob_top.reshape(rows, cols),
        object_xy=np.where(np.isnan(blob_centre), table_xy, blob_centre),
        blob_axis=blob_axis.reshape(rows, cols),
        blob_elongation=blob_elongation.reshape(rows, cols),
    )
