"""Compiled per-pixel loops of the vision front end (importing this module needs numba).

Each kernel does what a stretch of whole-array numpy code in :mod:`.segmentation` and
:mod:`.vision` does, in one pass over the pixels instead of a few dozen array operations
(each of which costs microseconds of call overhead and a pass over memory). They compute the
same numbers bit for bit: the same float32 operations in the same order, comparisons against
the thresholds rounded to float32 as numpy rounds a Python float next to a float32 array, and
float64 sums accumulated pixel by pixel in the order ``np.bincount`` does. The numpy code
stays the reference and the tests hold them equal.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["grid_cells", "largest_per_cell_closed", "pool_pixels", "segment_pixels"]

F32_ZERO = np.float32(0.0)
F32_ONE = np.float32(1.0)
F32_60 = np.float32(60.0)
F32_120 = np.float32(120.0)
F32_240 = np.float32(240.0)
F32_360 = np.float32(360.0)
F32_BY_255 = np.float32(1.0 / 255.0)


@njit(cache=True, nogil=True)
def segment_pixels(
    rgb, depth, z, foreground_height, min_saturation, min_value, depth_jump, hue_jump
):  # pragma: no cover - compiled; tested against the numpy code
    """(hue, saturation, height, foreground, cut, behind_robot) of
    :func:`intentio.agent.io.segmentation.segment`; thresholds are float32 scalars."""
    rows, cols = depth.shape
    hue = np.zeros((rows, cols), np.float32)
    saturation = np.zeros((rows, cols), np.float32)
    height = np.zeros((rows, cols), np.float32)
    foreground = np.zeros((rows, cols), np.bool_)
    robot = np.zeros((rows, cols), np.bool_)
    for i in range(rows):
        for j in range(cols):
            if not z[i, j] > foreground_height:
                continue
            r, g, b = np.float32(rgb[i, j, 0]), np.float32(rgb[i, j, 1]), np.float32(rgb[i, j, 2])
            value = max(max(r, g), b)
            chroma = value - min(min(r, g), b)
            scale = F32_60 / max(chroma, F32_ONE)
            if value == r:
                h = (g - b) * scale
            elif value == g:
                h = (b - r) * scale + F32_120
            else:
                h = (r - g) * scale + F32_240
            if h < F32_ZERO:
                h += F32_360
            if chroma == F32_ZERO:
                h = F32_ZERO
            s = chroma / max(value, F32_ONE)
            hue[i, j], saturation[i, j] = h, s
            if s > min_saturation and value * F32_BY_255 > min_value:
                foreground[i, j] = True
                height[i, j] = z[i, j]
            else:
                robot[i, j] = True
    edges = np.zeros((rows, cols), np.bool_)
    behind = np.zeros((rows, cols), np.bool_)
    for i in range(rows):
        for j in range(cols):
            for di, dj in ((1, 0), (0, 1)):  # trail = lead + (di, dj)
                ti, tj = i + di, j + dj
                if ti >= rows or tj >= cols:
                    continue
                d = depth[ti, tj] - depth[i, j]
                dh = abs(hue[ti, tj] - hue[i, j])
                colour_edge = min(dh, F32_360 - dh) > hue_jump and foreground[i, j]
                if d > depth_jump or colour_edge:
                    edges[ti, tj] = True
                if d < -depth_jump:
                    edges[i, j] = True
                if foreground[ti, tj] and robot[i, j] and d > depth_jump:
                    behind[ti, tj] = True
                if foreground[i, j] and robot[ti, tj] and d < -depth_jump:
                    behind[i, j] = True
    cut = foreground & ~edges
    return hue, saturation, height, foreground, cut, behind


@njit(cache=True, nogil=True)
def pool_pixels(
    hue, saturation, foreground, height, order, starts, counts, n_hue, hue_scale
):  # pragma: no cover - compiled; tested against the numpy code
    """(saliency, pooled hue (cells x n_hue), top) of
    :func:`intentio.agent.io.vision.encode_observation`: per cell the foreground fraction,
    the hue code and the highest point (float32). ``order``: the flat pixels sorted by cell
    (ascending within a cell, so each sum runs in ``np.bincount``'s order), the cell ``c``'s
    are ``order[starts[c]:starts[c + 1]]``; ``hue_scale`` = float32(n_hue / 360)."""
    n = counts.size
    flat_hue, flat_saturation = hue.ravel(), saturation.ravel()
    flat_foreground, flat_height = foreground.ravel(), height.ravel()
    lower_total = np.empty(n_hue)
    upper_total = np.empty(n_hue)
    saliency = np.empty(n)
    pooled = np.empty((n, n_hue))
    top = np.empty(n, np.float32)
    for c in range(n):
        lower_total[:] = 0.0
        upper_total[:] = 0.0
        inside = 0
        highest = flat_height[order[starts[c]]]
        for q in range(starts[c], starts[c + 1]):
            p = order[q]
            highest = max(highest, flat_height[p])
            if not flat_foreground[p]:
                continue
            inside += 1
            position = flat_hue[p] * hue_scale
            lower = np.float32(np.floor(position))
            upper_weight = position - lower
            k = np.intp(lower) % n_hue
            weight = flat_saturation[p]
            lower_total[k] += np.float64(weight * (F32_ONE - upper_weight))
            upper_total[(k + 1) % n_hue] += np.float64(weight * upper_weight)
        saliency[c] = inside / counts[c]
        top[c] = highest
        for k in range(n_hue):
            v = (lower_total[k] + upper_total[k]) / counts[c]
            pooled[c, k] = min(max(v, 0.0), 1.0)
    return saliency, pooled, top


@njit(cache=True, nogil=True)
def grid_cells(xy, x_min, y_min, resolution, rows, cols):  # pragma: no cover - compiled
    """(row, col, inside) of :meth:`PerceptionInterface.projection`: the nearest grid sample
    of each table point (N, 2) and whether it is on the grid (a NaN point is not)."""
    n = xy.shape[0]
    row = np.empty(n, np.int64)
    col = np.empty(n, np.int64)
    inside = np.zeros(n, np.bool_)
    for p in range(n):
        x, y = xy[p, 0], xy[p, 1]
        seen = np.isfinite(x) and np.isfinite(y)
        if not seen:
            x, y = 0.0, 0.0
        r = np.int64(np.rint((x - x_min) / resolution - 0.5))
        c = np.int64(np.rint((y - y_min) / resolution - 0.5))
        row[p], col[p] = r, c
        inside[p] = seen and 0 <= r < rows and 0 <= c < cols
    return row, col, inside


@njit(cache=True, nogil=True)
def largest_per_cell_closed(values, row, col, rows, cols):  # pragma: no cover - compiled
    """:meth:`PerceptionInterface.to_table` on the samples that land on the grid: per cell
    the largest value there (0 where none), then a 3 x 3 grey closing with 0 outside."""
    out = np.zeros((rows, cols))
    for p in range(values.size):
        out[row[p], col[p]] = max(out[row[p], col[p]], values[p])
    dilated = np.empty((rows, cols))
    for i in range(rows):
        for j in range(cols):
            best = -np.inf if 0 < i < rows - 1 and 0 < j < cols - 1 else 0.0
            for ni in range(max(i - 1, 0), min(i + 2, rows)):
                for nj in range(max(j - 1, 0), min(j + 2, cols)):
                    best = max(best, out[ni, nj])
            dilated[i, j] = best
    closed = np.empty((rows, cols))
    for i in range(rows):
        for j in range(cols):
            least = np.inf if 0 < i < rows - 1 and 0 < j < cols - 1 else 0.0
            for ni in range(max(i - 1, 0), min(i + 2, rows)):
                for nj in range(max(j - 1, 0), min(j + 2, cols)):
                    least = min(least, dilated[ni, nj])
            closed[i, j] = least
    return closed
