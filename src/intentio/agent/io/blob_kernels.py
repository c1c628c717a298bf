"""Compiled loops of :func:`intentio.agent.io.blob_batch.measure` (importing this module
needs numba): the blobs' flags from the label image, and the top-view canvas with its
morphology (closing, filling holes, the hole count, the distance to the footprint's edge) and
the per-blob sums over its cells. Scipy's image operations cost a tenth of a millisecond or
more each on a canvas of a few thousand cells; these loops do them all in one pass or two.
The results equal the numpy/scipy code bit for bit (the same float64 operations, sums in the
order ``np.bincount`` takes, integer squared distances); that code stays the reference and the
tests hold them equal.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .blob_batch import PLATEAU

__all__ = ["blob_canvas", "blob_flags", "blob_spans"]


@njit(cache=True, nogil=True)
def blob_flags(labels, behind_robot, remap, n):  # pragma: no cover - compiled
    """(clipped, occluded) of the kept blobs (``remap``: label -> kept index or -1): a blob
    touches the image border; a robot-hidden pixel is on it or next to it (4-neighbours)."""
    rows, cols = labels.shape
    clipped = np.zeros(n, np.bool_)
    occluded = np.zeros(n, np.bool_)
    for i in range(rows):
        for j in range(cols):
            k = remap[labels[i, j]]
            if k >= 0 and (i == 0 or j == 0 or i == rows - 1 or j == cols - 1):
                clipped[k] = True
            if not behind_robot[i, j]:
                continue
            for di, dj in ((0, 0), (1, 0), (-1, 0), (0, 1), (0, -1)):
                ni, nj = min(max(i + di, 0), rows - 1), min(max(j + dj, 0), cols - 1)
                k = remap[labels[ni, nj]]
                if k >= 0:
                    occluded[k] = True
    return clipped, occluded


@njit(cache=True, nogil=True)
def _squared_distance_to_empty(occupied):  # pragma: no cover - compiled
    """Per cell the squared Euclidean distance (integer-valued) to the nearest empty cell,
    outside the canvas counting as empty: columns, then the lower envelope of parabolas per
    row (Felzenszwalb and Huttenlocher), which is exact on integers."""
    rows, cols = occupied.shape
    far = float((rows + cols + 2) ** 2)
    vertical = np.empty((rows, cols))
    for j in range(cols):
        last = -1  # the row of the empty cell above (the border: -1)
        for i in range(rows):
            if not occupied[i, j]:
                last = i
            vertical[i, j] = i - last
        last = rows  # the border below
        for i in range(rows - 1, -1, -1):
            if not occupied[i, j]:
                last = i
            vertical[i, j] = min(vertical[i, j], last - i)
    out = np.empty((rows, cols))
    width = cols + 2  # the empty border columns at -1 and cols
    f = np.empty(width)
    parabola = np.empty(width, np.int64)
    bound = np.empty(width + 1)
    for i in range(rows):
        for q in range(width):
            j = q - 1
            f[q] = 0.0 if j < 0 or j >= cols else min(vertical[i, j] ** 2, far)
        k = 0
        parabola[0] = 0
        bound[0], bound[1] = -np.inf, np.inf
        for q in range(1, width):
            while True:
                v = parabola[k]
                s = ((f[q] + q * q) - (f[v] + v * v)) / (2.0 * q - 2.0 * v)
                if s <= bound[k]:
                    k -= 1
                    continue
                break
            k += 1
            parabola[k] = q
            bound[k], bound[k + 1] = s, np.inf
        k = 0
        for q in range(width):
            while bound[k + 1] < q:
                k += 1
            v = parabola[k]
            if 1 <= q <= cols:
                out[i, q - 1] = (q - v) ** 2 + f[v]
    return out


@njit(cache=True, nogil=True)
def blob_canvas(flat, z, shape, column_owner, offset, top, n):  # pragma: no cover - compiled
    """The top-view canvas of all blobs and its per-blob sums, as ``measure`` computes them.

    ``flat``: each sample's canvas cell, ``z`` its height; ``shape`` (rows, cols) of the
    canvas, ``column_owner`` the blob of each canvas column, ``offset`` each blob's first
    column, ``top`` its highest sample. Returns the filled canvas, the occupied cells, and per
    blob (area, height sum, plateau count, sums of i, j, i*i, j*j, i*j over its cells with j
    from its own first column, filled area, holes, largest distance to the edge, height sum
    and count of the rim cells (distance <= 1.5))."""
    rows, cols = shape
    size = rows * cols
    canvas = np.zeros(size)
    touched = np.zeros(size, np.bool_)
    for p in range(flat.size):
        c = flat[p]
        if touched[c]:
            canvas[c] = max(canvas[c], z[p])
        else:
            canvas[c], touched[c] = z[p], True
    grid = canvas.reshape((rows, cols))
    seen = grid > 0
    dilated = np.zeros((rows, cols), np.bool_)
    filler = np.empty((rows, cols))
    for i in range(rows):
        for j in range(cols):
            any_seen = False
            highest = grid[i, j]
            for ni in range(max(i - 1, 0), min(i + 2, rows)):
                for nj in range(max(j - 1, 0), min(j + 2, cols)):
                    any_seen |= seen[ni, nj]
                    highest = max(highest, grid[ni, nj])
            dilated[i, j], filler[i, j] = any_seen, highest
    occupied = seen.copy()
    for i in range(1, rows - 1):  # the erosion: the border (outside = empty) is never kept
        for j in range(1, cols - 1):
            kept = True
            for ni in range(i - 1, i + 2):
                for nj in range(j - 1, j + 2):
                    kept &= dilated[ni, nj]
            occupied[i, j] |= kept
    filled_grid = np.empty((rows, cols))
    for i in range(rows):
        for j in range(cols):
            if seen[i, j]:
                filled_grid[i, j] = grid[i, j]
            elif occupied[i, j]:
                filled_grid[i, j] = filler[i, j]
            else:
                filled_grid[i, j] = 0.0
    # background reached from outside through empty cells (4-neighbours): not a hole
    outside = np.zeros((rows, cols), np.bool_)
    stack = np.empty(size, np.int64)
    top_of_stack = 0
    for i in range(rows):
        for j in range(cols):
            on_border = i == 0 or j == 0 or i == rows - 1 or j == cols - 1
            if on_border and not occupied[i, j]:
                outside[i, j] = True
                stack[top_of_stack] = i * cols + j
                top_of_stack += 1
    while top_of_stack:
        top_of_stack -= 1
        i, j = divmod(stack[top_of_stack], cols)
        for ni, nj in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
            if 0 <= ni < rows and 0 <= nj < cols and not occupied[ni, nj] and not outside[ni, nj]:
                outside[ni, nj] = True
                stack[top_of_stack] = ni * cols + nj
                top_of_stack += 1
    # hole components (4-neighbours), each counted for the blob of its last cell
    hole_of = np.full((rows, cols), -1, np.int64)
    hole_owner = np.empty(size, np.int64)
    n_parts = 0
    for i in range(rows):
        for j in range(cols):
            if occupied[i, j] or outside[i, j] or hole_of[i, j] >= 0:
                continue
            hole_of[i, j] = n_parts
            stack[0] = i * cols + j
            top_of_stack = 1
            while top_of_stack:
                top_of_stack -= 1
                ci, cj = divmod(stack[top_of_stack], cols)
                for ni, nj in ((ci + 1, cj), (ci - 1, cj), (ci, cj + 1), (ci, cj - 1)):
                    if (0 <= ni < rows and 0 <= nj < cols and not occupied[ni, nj]
                            and not outside[ni, nj] and hole_of[ni, nj] < 0):  # fmt: skip
                        hole_of[ni, nj] = n_parts
                        stack[top_of_stack] = ni * cols + nj
                        top_of_stack += 1
            n_parts += 1
    for i in range(rows):
        for j in range(cols):
            if hole_of[i, j] >= 0:
                hole_owner[hole_of[i, j]] = column_owner[j]
    holes = np.zeros(n, np.int64)
    for part in range(n_parts):
        holes[hole_owner[part]] += 1
    squared = _squared_distance_to_empty(occupied)
    sums = np.zeros((8, n))  # area, h, plateau, i, j, i*i, j*j, i*j
    filled_area = np.zeros(n, np.int64)
    thickness = np.zeros(n)
    reached = np.zeros(n, np.bool_)
    rim_sum = np.zeros(n)
    rim_count = np.zeros(n)
    for i in range(rows):
        for j in range(cols):
            owner = column_owner[j]
            if not outside[i, j]:
                filled_area[owner] += 1
            if not occupied[i, j]:
                continue
            local_j = j - offset[owner]
            h = filled_grid[i, j]
            sums[0, owner] += 1.0
            sums[1, owner] += h
            sums[2, owner] += 1.0 if h > PLATEAU * top[owner] else 0.0
            sums[3, owner] += float(i)
            sums[4, owner] += float(local_j)
            sums[5, owner] += float(i * i)
            sums[6, owner] += float(local_j * local_j)
            sums[7, owner] += float(i * local_j)
            distance = math.sqrt(squared[i, j])
            if reached[owner]:
                thickness[owner] = max(thickness[owner], distance)
            else:
                thickness[owner], reached[owner] = distance, True
            if distance <= 1.5:
                rim_sum[owner] += h
                rim_count[owner] += 1.0
    return (filled_grid, occupied, sums, filled_area, holes, thickness, rim_sum, rim_count)


@njit(cache=True, nogil=True)
def blob_spans(occupied, column_owner, offset, mi, mj, cos_a, sin_a, n):  # pragma: no cover
    """Per blob the extent of its cells along and across its axis (cells, +1), as
    ``group_max(owner, p) + group_max(owner, -p) + 1`` of ``measure``."""
    rows, cols = occupied.shape
    most = np.full((4, n), -np.inf)  # along, -along, across, -across
    for i in range(rows):
        for j in range(cols):
            if not occupied[i, j]:
                continue
            owner = column_owner[j]
            di = i - mi[owner]
            dj = (j - offset[owner]) - mj[owner]
            along = di * cos_a[owner] + dj * sin_a[owner]
            across = -di * sin_a[owner] + dj * cos_a[owner]
            most[0, owner] = max(most[0, owner], along)
            most[1, owner] = max(most[1, owner], -along)
            most[2, owner] = max(most[2, owner], across)
            most[3, owner] = max(most[3, owner], -across)
    return most[0] + most[1] + 1.0, most[2] + most[3] + 1.0
