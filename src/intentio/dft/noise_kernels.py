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


@njit(cache=True)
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


@njit(cache=True)
def fill_kernel(key, start, out, k_table, w_table, f_table):
    """Samples ``start .. start + out.size - 1`` into the 1-D array ``out`` (``k_table`` as
    int64)."""
    # branch-free fast path (the sign is a coin flip a branch would mispredict half the
    # time; positions < 2**52 convert to float as signed integers, which is one instruction)
    for i in range(out.size):
        bits = _mix(key + (start + np.uint64(i) + ONE) * GOLDEN)
        layer = np.intp(bits & LAYER_MASK)
        position = np.int64((bits >> SHIFT_SIGN) & POSITION_MASK)
        sign = 1.0 - 2.0 * float(np.int64((bits >> SHIFT_LAYER) & ONE))
        out[i] = sign * (float(position) * w_table[layer])
        if position >= k_table[layer]:
            out[i] = _slow(key, start + np.uint64(i), bits, k_table, w_table, f_table)
