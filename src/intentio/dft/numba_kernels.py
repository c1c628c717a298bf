"""The compiled step interpreter of the numba backend (see :mod:`intentio.dft.numba_stepper`).

One function, compiled once per machine and cached, executes a *program*: rows of integer
operands (``ops``) and float operands (``fops``) acting on one flat memory ``M`` that holds
every state, output, input sum and temporary of the architecture. Index maps (projections,
flips) live in ``idx``, matrices and kernels in ``mats``. ``M``, ``fops``, ``mats`` and the
noise share the architecture's dtype (float64 or float32: one compiled version each). Noise
rows are drawn beforehand from the architecture's normal stream, so both backends consume the
same numbers.
"""

from __future__ import annotations

import math

import numba
import numpy as np

# opcodes (column 0 of ops); operand meanings are given next to each branch below
COPY = 0
ADD = 1
ADD_SCALAR = 2
SCALE_ADD = 3
SCALE = 4
FILL = 5
CONV1D = 6
GLOBAL = 7
MATVEC = 8
GATHER = 9
SCATTER = 10
MULTIPLY = 11
FIELD_UPDATE = 12
TRACE_UPDATE = 13
SIGMOID = 14
TIMED = 15
SPARSE = 16
REDUCE_ALL = 17
MATMUL_ADD = 18
SEPARABLE2D = 19
REDUCE_AXIS = 20
BROADCAST = 21
ABS_SIGMOID, EXP_SIGMOID, HEAVISIDE, SEMILINEAR, LINEAR = 0, 1, 2, 3, 4
SUM, MAX, MIN, MEAN = 0, 1, 2, 3
WIDTH = 10  # integer operands per op (opcode included)


@numba.njit(cache=True, nogil=True, fastmath=True)
def _total(x):
    """Sum with reassociation allowed, so it vectorises (differs from numpy's pairwise sum
    by rounding only)."""
    total = 0.0
    for i in range(x.size):
        total += x[i]
    return total


@numba.njit(cache=True, nogil=True, fastmath=True)
def _maximum(x):
    """Maximum, vectorised (no NaN can arise in field outputs)."""
    best = -np.inf
    for i in range(x.size):
        best = max(best, x[i])
    return best


@numba.njit(cache=True, nogil=True, fastmath=True)
def _minimum(x):
    """Minimum, vectorised."""
    best = np.inf
    for i in range(x.size):
        best = min(best, x[i])
    return best


# exp by range reduction x = k ln2 + r (|r| <= ln2/2) and a degree-13 Taylor polynomial of
# exp(r) (truncation error < 5e-18), with 2**k put into the exponent bits. Unlike
# math.exp (a libm call per element) the loops vectorise: 4.5 instead of 9 ns per logistic.
LN2_HIGH = 6.93147180369123816490e-01
LN2_LOW = 1.90821492927058770002e-10
LOG2E = 1.4426950408889634
ROUNDING = 6755399441055744.0  # 2**52 + 2**51: adding it rounds to an integer in the low bits
ROUNDING_BITS = np.array([ROUNDING]).view(np.int64)[0]
CHUNK = 256
EXP_TAYLOR = tuple(1.0 / math.factorial(i) for i in range(13, -1, -1))  # Horner order
# contraction to FMAs but no reassociation, which would undo the rounding trick
_NO_REASSOC = {"contract", "nnan", "ninf", "nsz", "arcp"}


@numba.njit(cache=True, nogil=True, fastmath=_NO_REASSOC, error_model="numpy")
def _logistic(s, d, threshold, beta):
    """``d = 1 / (1 + exp(-beta (s - threshold)))``; exp's argument is clipped to
    [-708, 709], where the logistic is 1 or 0 to double precision anyway."""
    n = s.size
    power = np.empty(CHUNK)
    power_bits = power.view(np.int64)
    rounded = np.empty(CHUNK)
    rounded_bits = rounded.view(np.int64)
    for start in range(0, n, CHUNK):
        m = min(CHUNK, n - start)
        x_in = s[start : start + m]
        out = d[start : start + m]
        for i in range(m):
            x = min(max(-((x_in[i] - threshold) * beta), -708.0), 709.0)
            y = x * LOG2E + ROUNDING
            k = y - ROUNDING
            r = (x - k * LN2_HIGH) - k * LN2_LOW
            e = EXP_TAYLOR[0]
            for c in EXP_TAYLOR[1:]:
                e = e * r + c
            power[i] = e
            rounded[i] = y
        for i in range(m):
            power_bits[i] += (rounded_bits[i] - ROUNDING_BITS) << 52
        for i in range(m):
            out[i] = 1.0 / (1.0 + power[i])


@numba.njit(cache=True, nogil=True, error_model="numpy")
def run_program(M, ops, fops, idx, mats, noise, steps, time_base, first_step, dt):  # noqa: C901
    """Execute ``steps`` steps of the program; noise row ``i`` belongs to step ``i``.

    Every op works on array views (``d = M[a:a+n]``): loops over views vectorise, loops over
    offsets into ``M`` do not (measured 0.14 vs 0.73 ns per element).
    """
    n_ops = ops.shape[0]
    for step in range(steps):
        now = time_base + (first_step + step) * dt
        for k in range(n_ops):
            op = ops[k, 0]
            a = ops[k, 1]
            b = ops[k, 2]
            n = ops[k, 3]
            d = M[a : a + n]
            if op == COPY:  # d = M[b:b+n]
                s = M[b : b + n]
                for i in range(n):
                    d[i] = s[i]
            elif op == ADD:  # d += M[b:b+n]
                s = M[b : b + n]
                for i in range(n):
                    d[i] += s[i]
            elif op == ADD_SCALAR:  # d += M[b]
                v = M[b]
                for i in range(n):
                    d[i] += v
            elif op == SCALE_ADD:  # d += g * M[b:b+n]
                g = fops[k, 0]
                s = M[b : b + n]
                for i in range(n):
                    d[i] += g * s[i]
            elif op == SCALE:  # d = g * M[b:b+n]
                g = fops[k, 0]
                s = M[b : b + n]
                for i in range(n):
                    d[i] = g * s[i]
            elif op == FILL:  # d = v
                v = fops[k, 0]
                for i in range(n):
                    d[i] = v
            elif op == CONV1D:  # d[i] += sum_r K[r] x[i - (r - anchor)], x = M[b:b+n]
                kernel, width, anchor, cyclic = ops[k, 4], ops[k, 5], ops[k, 6], ops[k, 7]
                x = M[b : b + n]
                for r in range(width):  # one shifted, contiguous multiply-add per tap
                    w = mats[kernel + r]
                    shift = r - anchor  # output i reads input i - shift
                    if cyclic == 1:
                        shift = shift % n
                        head = d[shift:]
                        tail = x[: n - shift]
                        for i in range(n - shift):
                            head[i] += w * tail[i]
                        wrap_d = d[:shift]
                        wrap_x = x[n - shift :]
                        for i in range(shift):
                            wrap_d[i] += w * wrap_x[i]
                    else:
                        lo = max(0, shift)
                        hi = min(n, n + shift)
                        if hi > lo:
                            dd = d[lo:hi]
                            xx = x[lo - shift : hi - shift]
                            for i in range(hi - lo):
                                dd[i] += w * xx[i]
            elif op == GLOBAL:  # d += g * sum(M[b:b+n])
                v = _total(M[b : b + n]) * fops[k, 0]
                for i in range(n):
                    d[i] += v
            elif op == MATVEC:  # d = W @ M[b:b+cols], W (n x cols) at mats[w]
                cols, w = ops[k, 4], ops[k, 5]
                np.dot(mats[w : w + n * cols].reshape((n, cols)), M[b : b + cols], d)
            elif op == GATHER:  # d[i] = M[b + idx[m+i]]
                m = ops[k, 4]
                where = idx[m : m + n]
                for i in range(n):
                    d[i] = M[b + where[i]]
            elif op == SCATTER:  # d = reduce over inputs i of M[b+i] into d[idx[m+i]]
                m, n_in, mode = ops[k, 4], ops[k, 5], ops[k, 6]
                s = M[b : b + n_in]
                where = idx[m : m + n_in]
                if mode == MAX:
                    for i in range(n):
                        d[i] = -np.inf
                    for i in range(n_in):
                        if s[i] > d[where[i]]:
                            d[where[i]] = s[i]
                elif mode == MIN:
                    for i in range(n):
                        d[i] = np.inf
                    for i in range(n_in):
                        if s[i] < d[where[i]]:
                            d[where[i]] = s[i]
                else:
                    for i in range(n):
                        d[i] = 0.0
                    for i in range(n_in):
                        d[where[i]] += s[i]
                    if mode == MEAN:
                        count = n_in // n
                        for i in range(n):
                            d[i] /= count
            elif op == MULTIPLY:  # d = M[b:b+n] * M[c(:c+n)]
                other, scalar = ops[k, 4], ops[k, 5]
                s = M[b : b + n]
                if scalar == 1:
                    v = M[other]
                    for i in range(n):
                        d[i] = s[i] * v
                else:
                    o = M[other : other + n]
                    for i in range(n):
                        d[i] = s[i] * o[i]
            elif op == FIELD_UPDATE:  # d = u, input sum at b, noise column at ops[k,4]
                column = ops[k, 4]
                rate, scale = fops[k, 0], fops[k, 1]
                s = M[b : b + n]
                for i in range(n):
                    d[i] += (s[i] - d[i]) * rate
                if column >= 0:
                    z = noise[step, column : column + n]
                    for i in range(n):
                        d[i] += z[i] * scale
            elif op == TRACE_UPDATE:  # d = trace, input at b, gate at ops[k,4] (-1: none)
                gate = ops[k, 4]
                build, decay = fops[k, 0], fops[k, 1]
                threshold, inverse_beta = fops[k, 2], fops[k, 3]
                g = 1.0 if gate < 0 else M[gate]
                s = M[b : b + n]
                for i in range(n):
                    x = s[i] - threshold
                    on = x / (abs(x) + inverse_beta) * 0.5 + 0.5
                    p = d[i]
                    change = (s[i] - p) * on * build - p * (1.0 - on) * decay
                    if gate >= 0:
                        change *= g
                    d[i] = p + change
            elif op == SIGMOID:  # d = f(M[b:b+n]); fops: beta, threshold, 1 / beta, 0.5
                kind = ops[k, 4]
                beta, threshold = fops[k, 0], fops[k, 1]
                s = M[b : b + n]
                if kind == ABS_SIGMOID:
                    inverse_beta, half = fops[k, 2], fops[k, 3]
                    for i in range(n):
                        x = s[i] - threshold
                        d[i] = x / (abs(x) + inverse_beta) * half + half
                elif kind == EXP_SIGMOID:
                    _logistic(s, d, threshold, beta)
                elif kind == SEMILINEAR:
                    for i in range(n):
                        d[i] = threshold if s[i] < threshold else threshold + beta * s[i]
                elif kind == LINEAR:
                    for i in range(n):
                        d[i] = beta * s[i] + threshold
                else:
                    for i in range(n):
                        d[i] = 1.0 if s[i] > threshold else 0.0
            elif op == TIMED:  # M[a] = strength while start <= t < end
                M[a] = fops[k, 0] if fops[k, 1] <= now < fops[k, 2] else 0.0
            elif op == SPARSE:  # n scalar links: M[idx[m+2i]] += mats[w+i] * M[idx[m+2i+1]]
                m, w = ops[k, 4], ops[k, 5]
                for i in range(n):
                    M[idx[m + 2 * i]] += mats[w + i] * M[idx[m + 2 * i + 1]]
            elif op == REDUCE_ALL:  # M[a] = reduce(M[b:b+n])
                mode = ops[k, 4]
                s = M[b : b + n]
                if mode == MAX:
                    v = _maximum(s)
                elif mode == MIN:
                    v = _minimum(s)
                else:
                    v = _total(s)
                    if mode == MEAN:
                        v /= n
                M[a] = v
            elif op == MATMUL_ADD:  # M[a] (n x cols) += M[b] (n x rows) @ W (rows x cols)
                rows, cols, w, t = ops[k, 4], ops[k, 5], ops[k, 6], ops[k, 7]
                stack = M[b : b + n * rows].reshape((n, rows))
                weights = mats[w : w + rows * cols].reshape((rows, cols))
                product = M[t : t + n * cols].reshape((n, cols))
                np.dot(stack, weights, product)
                d = M[a : a + n * cols]
                flat = M[t : t + n * cols]
                for i in range(n * cols):
                    d[i] += flat[i]
            elif op == SEPARABLE2D:  # per field of n: M[a] += B_h @ (X @ B_w^T), H x W fields
                rows, cols, bh, bw, t = ops[k, 4], ops[k, 5], ops[k, 6], ops[k, 7], ops[k, 8]
                size = rows * cols
                left = mats[bh : bh + rows * rows].reshape((rows, rows))
                right = mats[bw : bw + cols * cols].reshape((cols, cols))
                first = M[t : t + size].reshape((rows, cols))
                second = M[t + size : t + 2 * size].reshape((rows, cols))
                for j in range(n):
                    x = M[b + j * size : b + (j + 1) * size].reshape((rows, cols))
                    np.dot(x, right, first)
                    np.dot(left, first, second)
                    d = M[a + j * size : a + (j + 1) * size]
                    flat = M[t + size : t + 2 * size]
                    for i in range(size):
                        d[i] += flat[i]
            elif op == BROADCAST:  # M[a] (outer x mid x inner) = M[b] (outer x inner) along mid
                outer, mid, inner = ops[k, 4], ops[k, 5], ops[k, 6]
                for o in range(outer):
                    if inner == 1:
                        v = M[b + o]
                        row = M[a + o * mid : a + (o + 1) * mid]
                        for m in range(mid):
                            row[m] = v
                        continue
                    s = M[b + o * inner : b + (o + 1) * inner]
                    for m in range(mid):
                        start = a + (o * mid + m) * inner
                        row = M[start : start + inner]
                        for i in range(inner):
                            row[i] = s[i]
            elif op == REDUCE_AXIS:  # M[a] (outer x inner) = reduce over mid of M[b]
                outer, mid, inner, mode = ops[k, 4], ops[k, 5], ops[k, 6], ops[k, 7]
                if inner == 1:  # the last axis: reduce contiguous rows
                    for o in range(outer):
                        row = M[b + o * mid : b + (o + 1) * mid]
                        v = row[0]
                        if mode == MAX:
                            for m in range(1, mid):
                                v = max(v, row[m])
                        elif mode == MIN:
                            for m in range(1, mid):
                                v = min(v, row[m])
                        else:
                            for m in range(1, mid):
                                v += row[m]
                            if mode == MEAN:
                                v /= mid
                        M[a + o] = v
                    continue
                for o in range(outer):
                    out = M[a + o * inner : a + (o + 1) * inner]
                    base = b + o * mid * inner
                    row = M[base : base + inner]
                    for i in range(inner):
                        out[i] = row[i]
                    for m in range(1, mid):
                        row = M[base + m * inner : base + (m + 1) * inner]
                        if mode == MAX:
                            for i in range(inner):
                                out[i] = max(out[i], row[i])
                        elif mode == MIN:
                            for i in range(inner):
                                out[i] = min(out[i], row[i])
                        else:
                            for i in range(inner):
                                out[i] += row[i]
                    if mode == MEAN:
                        for i in range(inner):
                            out[i] /= mid
