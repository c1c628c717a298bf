"""The numba kernel of :mod:`intentio.dft.noise` (importing it needs numba).

It follows the definition in that module sample by sample; the numpy code there is its
reference and the tests hold them equal."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .noise import EXTRA_PER_SAMPLE, GOLDEN, MIX1, MIX2, SLOW_SALT, TAIL, U53

SHIFT_LAYER, SHIFT_SIGN, SHIFT_POSITION = np.uint64(8), np.uint64(9), np.uint64(11)
LAYER_MASK = np.uint64(0xFF)
SIGN_LAYER_MASK = np.uint64(0x1FF)
POSITION_MASK = np.uint64(0xFFFFFFFFFFFFF)
ONE = np.uint64(1)


@njit(cache=True, inline="always")
def _mix(z):
    z = (z ^ (z >> np.uint64(30))) * MIX1
    z = (z ^ (z >> np.uint64(27))) * MIX2
    return z ^ (z >> np.uint64(31))


@njit(cache=True, inline="always")
def _extra(key, n, extra):
    return _mix((key ^ SLOW_SALT) + (n * EXTRA_PER_SAMPLE + extra + ONE) * GOLDEN)


@njit(cache=True, inline="always")
def _uniform(bits):
    return float((bits >> SHIFT_POSITION) + ONE) * U53


@njit(cache=True, nogil=True)
def _slow(key, n, bits, k_table, w_table, f_table):
    extra = np.uint64(0)
    while True:
        layer = np.intp(bits & LAYER_MASK)
        negative = (bits >> SHIFT_LAYER) & ONE
        position = np.int64((bits >> SHIFT_SIGN) & POSITION_MASK)
        x = float(position) * w_table[layer]
        if negative:
            x = -x
        if layer == 0:
            while True:
                a = -math.log(_uniform(_extra(key, n, extra))) / TAIL
                b = -math.log(_uniform(_extra(key, n, extra + ONE)))
                extra += np.uint64(2)
                if b + b > a * a:
                    return -(TAIL + a) if negative else TAIL + a
        u = _uniform(_extra(key, n, extra))
        extra += ONE
        f = f_table[layer]
        if f + u * (f_table[layer - 1] - f) < math.exp(-0.5 * x * x):
            return x
        bits = _extra(key, n, extra)
        extra += ONE
        layer = np.intp(bits & LAYER_MASK)
        position = np.int64((bits >> SHIFT_SIGN) & POSITION_MASK)
        if position < k_table[layer]:
            x = float(position) * w_table[layer]
            return -x if (bits >> SHIFT_LAYER) & ONE else x


@njit(cache=True, inline="always")
def _fast(bits, signed_w, signed_k):
    """The fast path: the value ``+-position * w[layer]`` and whether it is rejected (the sign
    is folded into the table, as a coin-flip branch would mispredict half the time;
    positions < 2**52 convert to float as signed integers, one instruction)."""
    index = np.intp(bits & SIGN_LAYER_MASK)
    position = np.int64((bits >> SHIFT_SIGN) & POSITION_MASK)
    return float(position) * signed_w[index], position >= signed_k[index]


@njit(cache=True, nogil=True)
def fill_kernel(key, start, out, k_table, w_table, f_table, signed_w, signed_k):
    """Samples ``start .. start + out.size - 1`` into the 1-D array ``out`` (``k_table`` as
    int64; ``signed_w``/``signed_k`` from :data:`intentio.dft.noise.SIGNED_W`/``SIGNED_K``)."""
    # two samples per iteration: their hashes are independent, so the two multiply chains
    # overlap (10 % faster than one at a time); the counter advances by addition
    n = out.size
    counter = key + (start + ONE) * GOLDEN
    pairs = n - n % 2
    for i in range(0, pairs, 2):
        first, second = _mix(counter), _mix(counter + GOLDEN)
        counter += GOLDEN + GOLDEN
        out[i], reject_first = _fast(first, signed_w, signed_k)
        out[i + 1], reject_second = _fast(second, signed_w, signed_k)
        if reject_first | reject_second:
            if reject_first:
                out[i] = _slow(key, start + np.uint64(i), first, k_table, w_table, f_table)
            if reject_second:
                j = start + np.uint64(i + 1)
                out[i + 1] = _slow(key, j, second, k_table, w_table, f_table)
    for i in range(pairs, n):
        bits = _mix(key + (start + np.uint64(i) + ONE) * GOLDEN)
        out[i], reject = _fast(bits, signed_w, signed_k)
        if reject:
            out[i] = _slow(key, start + np.uint64(i), bits, k_table, w_table, f_table)


@njit(cache=True, nogil=True)
def fill_columns_kernel(key, start, out, columns, k_table, w_table, f_table, signed_w, signed_k):
    """Columns ``[c, c + n)`` (one row ``(c, n)`` of ``columns`` each) of every row ``r`` of
    the 2-D ``out``: samples ``start + r * width + c ..``, where ``width`` is a row's length."""
    width = out.shape[1]
    for r in range(out.shape[0]):
        row = out[r]
        for s in range(columns.shape[0]):
            c, n = columns[s, 0], columns[s, 1]
            first = start + np.uint64(r * width + c)
            fill_kernel(key, first, row[c : c + n], k_table, w_table, f_table, signed_w, signed_k)
