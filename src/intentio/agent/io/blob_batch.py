"""All blobs of an observation measured at once: the same features as
:func:`intentio.agent.io.blob_features.blob_features` (the readable one-blob reference, which
the tests compare against), computed for every blob in one pass.

Per-blob numpy/scipy calls cost tens of microseconds each whatever the blob's size, and a
view holds up to a dozen blobs; so the blobs' top-view grids are laid side by side on one
canvas (each with an empty margin of two cells, which 3 x 3 morphology cannot bridge), every
image operation runs once on the canvas, and per-blob sums, means and maxima are grouped
reductions (``np.bincount``, ``np.maximum.reduceat``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from .blob_features import CROSS, FEATURE_NAMES, SQUARE, group_max
from .kernels import compiled
from .segmentation import Segmentation

FOOTPRINT_CELLS_PER_PIXEL = 1.25  # top-view cell >= 1.25 pixel footprints: few empty cells
MARGIN = 2  # empty cells around each blob's grid
PLATEAU = 0.85  # a cell within 15 % of the blob's top is on its plateau


@dataclass(frozen=True)
class BlobMeasurements:
    """Per-blob measurements (arrays of length n, one entry per classifiable blob)."""

    labels: np.ndarray  # blob values in the label image
    features: np.ndarray  # (n, len(FEATURE_NAMES))
    centroid_px: np.ndarray  # (n, 2): column, row
    table_xy: np.ndarray  # (n, 2): centre of the top-view footprint (m)
    axis: np.ndarray  # the footprint's major axis (rad from +x towards +y, in [-pi/2, pi/2])
    hue: np.ndarray  # circular mean hue (degrees), weighted by saturation
    n_pixels: np.ndarray
    clipped: np.ndarray  # bool: touches the image border
    occluded: np.ndarray  # bool: the robot hides part of it
    cells: np.ndarray  # top-view cell size per blob (m)
    stride: int = 1  # features use the pixels whose row and column are multiples of this

    def __len__(self) -> int:
        return int(self.labels.size)


def _group_sums(group: np.ndarray, n: int, *weights: np.ndarray) -> list[np.ndarray]:
    return [np.bincount(group, w, minlength=n) for w in weights]


def _flags(seg: Segmentation, keep: np.ndarray, remap: np.ndarray, n: int):
    """(clipped, occluded) per kept blob: it touches the image border; the robot hides part
    of it (a robot-hidden pixel on it or next to it)."""
    height, width = seg.labels.shape
    boxes = ndimage.find_objects(seg.labels)
    clipped = np.array(
        [boxes[k - 1][0].start == 0 or boxes[k - 1][1].start == 0
         or boxes[k - 1][0].stop == height or boxes[k - 1][1].stop == width for k in keep]
    )  # fmt: skip
    # the robot hides part of a blob next to it (edge pixels belong to no blob: look around)
    hidden_rows, hidden_cols = np.nonzero(seg.behind_robot)
    near = [
        seg.labels[
            np.clip(hidden_rows + dr, 0, height - 1), np.clip(hidden_cols + dc, 0, width - 1)
        ]
        for dr, dc in ((0, 0), (1, 0), (-1, 0), (0, 1), (0, -1))
    ]
    hidden = remap[np.concatenate(near)]
    occluded = np.bincount(hidden[hidden >= 0], minlength=n) > 0
    return clipped, occluded


def _canvas(flat, z, shape, column_owner, offset, top, n: int):
    """The blobs' top-view canvas and its per-blob sums (the reference of
    :func:`intentio.agent.io.blob_kernels.blob_canvas`, which documents the results)."""
    canvas = group_max(flat, z, shape[0] * shape[1]).reshape(shape)
    seen = canvas > 0
    occupied = ndimage.binary_closing(seen, structure=SQUARE, border_value=0) | seen
    filler = ndimage.grey_dilation(canvas, size=(3, 3))
    canvas = np.where(seen, canvas, np.where(occupied, filler, 0.0))
    cells = np.flatnonzero(occupied)
    ci, cj = np.divmod(cells, shape[1])
    owner = column_owner[cj]
    cj = cj - offset[owner]
    h = canvas.ravel()[cells]
    sums = _group_sums(
        owner, n, None, h, (h > PLATEAU * top[owner]).astype(float), ci, cj, ci * ci, cj * cj,
        ci * cj
    )  # fmt: skip
    filled = ndimage.binary_fill_holes(occupied)
    filled_area = np.bincount(column_owner[np.flatnonzero(filled) % shape[1]], minlength=n)
    hole_labels, n_hole_parts = ndimage.label(filled & ~occupied, structure=CROSS)
    hole_owner = np.zeros(n_hole_parts + 1, dtype=np.intp)
    hole_cells = np.flatnonzero(hole_labels)
    hole_owner[hole_labels.ravel()[hole_cells]] = column_owner[hole_cells % shape[1]]
    n_holes = np.bincount(hole_owner[1:], minlength=n)
    distance = ndimage.distance_transform_edt(np.pad(occupied, 1))[1:-1, 1:-1].ravel()[cells]
    rim = distance <= 1.5
    rim_sum, rim_count = _group_sums(owner[rim], n, h[rim], None)
    inner = group_max(owner, distance, n)
    return canvas, occupied, np.array(sums, float), filled_area, n_holes, inner, rim_sum, rim_count


def _spans(occupied, column_owner, offset, mi, mj, cos_axis, sin_axis, n: int):
    """Extent of each blob's cells along and across its axis (the reference of
    :func:`intentio.agent.io.blob_kernels.blob_spans`)."""
    cells = np.flatnonzero(occupied)
    ci, cj = np.divmod(cells, occupied.shape[1])
    owner = column_owner[cj]
    cj = cj - offset[owner]
    di, dj = ci - mi[owner], cj - mj[owner]
    along = di * cos_axis[owner] + dj * sin_axis[owner]
    across = -di * sin_axis[owner] + dj * cos_axis[owner]
    return tuple(
        group_max(owner, p, n, empty=-np.inf) + group_max(owner, -p, n, empty=-np.inf) + 1.0
        for p in (along, across)
    )


def measure(seg: Segmentation, focal: float, min_area: float, min_cell: float):
    """Measure every blob of ``seg`` whose seen area is at least ``min_area`` (m^2)."""
    height, width = seg.labels.shape
    flat_labels = seg.labels.ravel()
    pixels = np.flatnonzero(flat_labels)
    footprint = seg.depth.ravel()[pixels] / focal  # m per pixel
    seen_area = np.bincount(flat_labels[pixels], footprint**2, minlength=seg.n_blobs + 1)
    keep = np.flatnonzero(seen_area >= min_area)
    keep = keep[keep > 0]
    n = keep.size
    empty = np.zeros((0, 2))
    if n == 0:
        return BlobMeasurements(
            keep, np.zeros((0, len(FEATURE_NAMES))), empty, empty, np.zeros(0), np.zeros(0),
            np.zeros(0, int), np.zeros(0, bool), np.zeros(0, bool), np.zeros(0)
        )  # fmt: skip
    remap = np.full(seg.n_blobs + 1, -1)
    remap[keep] = np.arange(n)
    blob = remap[flat_labels[pixels]]
    chosen = blob >= 0
    pixels, blob, footprint = pixels[chosen], blob[chosen], footprint[chosen]
    rows, cols = np.divmod(pixels, width)
    n_pixels, row_sum, col_sum = _group_sums(blob, n, None, rows, cols)
    kernels = compiled()
    if kernels is None:
        clipped, occluded = _flags(seg, keep, remap, n)
    else:
        clipped, occluded = kernels.blob_flags(seg.labels, seg.behind_robot, remap, n)
    # samples spaced as the top-view cells need: more pixels cost time and add nothing
    stride = max(1, int(min_cell / (FOOTPRINT_CELLS_PER_PIXEL * float(footprint.mean()))))
    if stride > 1:
        sample = (rows % stride == 0) & (cols % stride == 0)
        sample |= (np.bincount(blob[sample], minlength=n) == 0)[blob]  # thin slivers: all
        pixels, blob, footprint, rows, cols = (
            a[sample] for a in (pixels, blob, footprint, rows, cols)
        )
    points = seg.points(rows, cols)
    # group the samples by blob (a radix sort of 16-bit keys)
    order = np.argsort(blob.astype(np.int16 if n < 2**15 else np.int32), kind="stable")
    blob, pixels, points, footprint = (a[order] for a in (blob, pixels, points, footprint))
    z = points[:, 2]
    count = np.bincount(blob, minlength=n)
    start = np.r_[0, np.cumsum(count)[:-1]]
    top = np.maximum.reduceat(z, start)
    (footprint_sum,) = _group_sums(blob, n, footprint)
    spacing = stride * footprint_sum / count  # m between samples
    cell = np.maximum(min_cell, FOOTPRINT_CELLS_PER_PIXEL * spacing)
    origin = np.minimum.reduceat(points[:, :2], start, axis=0) - MARGIN * cell[:, None]
    index = np.floor((points[:, :2] - origin[blob]) / cell[blob, None]).astype(np.intp)
    extent = np.maximum.reduceat(index, start, axis=0) + MARGIN + 1  # (n, 2) grid shapes
    offset = np.r_[0, np.cumsum(extent[:, 1])[:-1]]
    canvas_shape = (int(extent[:, 0].max()), int(extent[:, 1].sum()))
    column_owner = np.repeat(np.arange(n), extent[:, 1])
    flat = index[:, 0] * canvas_shape[1] + index[:, 1] + offset[blob]
    canvas_of = _canvas if kernels is None else kernels.blob_canvas
    canvas, occupied, sums, filled_area, n_holes, inner, rim_sum, rim_count = canvas_of(
        flat, z, canvas_shape, column_owner, offset, top, n
    )
    area, h_sum, plateau, si, sj, sii, sjj, sij = sums
    thickness = 2.0 * inner * cell

    mi, mj = si / area, sj / area
    a = sii / area - mi * mi + 1.0 / 12.0
    c = sjj / area - mj * mj + 1.0 / 12.0
    b = sij / area - mi * mj
    half_gap = np.sqrt(((a - c) / 2.0) ** 2 + b * b)
    major_var, minor_var = (a + c) / 2.0 + half_gap, (a + c) / 2.0 - half_gap
    angle = 0.5 * np.arctan2(2.0 * b, a - c)
    spans_of = _spans if kernels is None else kernels.blob_spans
    spans = spans_of(occupied, column_owner, offset, mi, mj, np.cos(angle), np.sin(angle), n)
    centre_i = np.clip(np.rint(mi).astype(int), 0, extent[:, 0] - 1)
    centre_j = np.clip(np.rint(mj).astype(int), 0, extent[:, 1] - 1)
    centre_h = canvas[centre_i, centre_j + offset]
    minor_axis, major_axis = 4.0 * np.sqrt(minor_var), 4.0 * np.sqrt(major_var)
    width_m = minor_axis * cell
    values = {
        "area": area * cell**2,
        "height": top,
        "length": major_axis * cell,
        "width": width_m,
        "thickness": thickness,
        "height_per_width": top / np.maximum(width_m, cell),
        "flatness": h_sum / area / top,
        "plateau": plateau / area,
        "rim_height": rim_sum / np.maximum(rim_count, 1) / top,
        "hole": 1.0 - area / filled_area,
        "euler": 1.0 - n_holes,
        "eccentricity": np.sqrt(np.maximum(0.0, 1.0 - minor_var / major_var)),
        "box_fill": area / (spans[0] * spans[1]),
        "centre_height": centre_h / top,
    }
    hue = np.radians(seg.hue.ravel()[pixels])
    weight = seg.saturation.ravel()[pixels]
    sin_sum, cos_sum = _group_sums(blob, n, weight * np.sin(hue), weight * np.cos(hue))
    return BlobMeasurements(
        labels=keep,
        features=np.stack([values[name] for name in FEATURE_NAMES], axis=1),
        centroid_px=np.stack([col_sum / n_pixels, row_sum / n_pixels], axis=1),
        table_xy=origin + (np.stack([mi, mj], axis=1) + 0.5) * cell[:, None],
        axis=angle,
        hue=np.degrees(np.arctan2(sin_sum, cos_sum)) % 360.0,
        n_pixels=n_pixels.astype(int),
        clipped=clipped,
        occluded=occluded,
        cells=cell,
        stride=stride,
    )
