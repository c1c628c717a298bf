"""Which memory each interpreter op reads and writes, and the ops of a step that may run while
numpy code of the same step runs beside them on another thread.

An op may run ahead when it touches nothing the numpy code writes, writes nothing the numpy
code reads, and touches nothing an op kept back (earlier in the step) writes, nor writes what
such an op reads: so every memory cell sees the same reads and writes in the same order, and
the results are bit for bit those of the step in its written order.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from . import numba_kernels as k

Span = tuple[int, int]  # [start, stop) in the interpreter's memory
Effects = tuple[list[Span], list[Span]]  # (read, written)


def _span(start: int, size: int) -> Span:
    return (start, start + max(0, size))


def _elementwise(a, b, n, e, idx) -> Effects:  # d (op) s, d and s of n
    return [_span(a, n), _span(b, n)], [_span(a, n)]


def _from_source(a, b, n, e, idx) -> Effects:  # d = f(s), both of n
    return [_span(b, n)], [_span(a, n)]


# one entry per opcode: (a, b, n, the further operands, idx) -> (read, written)
EFFECTS: dict[int, Callable[..., Effects]] = {
    k.COPY: _from_source,
    k.ADD: _elementwise,
    k.ADD_SCALAR: lambda a, b, n, e, idx: ([_span(a, n), _span(b, 1)], [_span(a, n)]),
    k.SCALE_ADD: _elementwise,
    k.SCALE: _from_source,
    k.FILL: lambda a, b, n, e, idx: ([], [_span(a, n)]),
    k.CONV1D: _elementwise,
    k.GLOBAL: _elementwise,
    k.MATVEC: lambda a, b, n, e, idx: ([_span(b, e[0])], [_span(a, n)]),
    k.GATHER: lambda a, b, n, e, idx: (
        [(b, b + int(idx[e[0] : e[0] + n].max(initial=0)) + 1)],
        [_span(a, n)],
    ),
    k.SCATTER: lambda a, b, n, e, idx: ([_span(b, e[1])], [_span(a, n)]),
    k.MULTIPLY: lambda a, b, n, e, idx: (
        [_span(b, n), _span(e[0], 1 if e[1] == 1 else n)],
        [_span(a, n)],
    ),
    k.FIELD_UPDATE: _elementwise,
    k.TRACE_UPDATE: lambda a, b, n, e, idx: (
        [_span(a, n), _span(b, n)] + ([_span(e[0], 1)] if e[0] >= 0 else []),
        [_span(a, n)],
    ),
    k.SIGMOID: _from_source,
    k.TIMED: lambda a, b, n, e, idx: ([], [_span(a, 1)]),
    k.SPARSE: lambda a, b, n, e, idx: (
        [_span(int(i), 1) for i in idx[e[0] : e[0] + 2 * n]],
        [_span(int(i), 1) for i in idx[e[0] : e[0] + 2 * n : 2]],
    ),
    k.REDUCE_ALL: lambda a, b, n, e, idx: ([_span(b, n)], [_span(a, 1)]),
    k.MATMUL_ADD: lambda a, b, n, e, idx: (
        [_span(a, n * e[1]), _span(b, n * e[0])],
        [_span(a, n * e[1]), _span(e[3], n * e[1])],
    ),
    k.SEPARABLE2D: lambda a, b, n, e, idx: (
        [_span(a, n * e[0] * e[1]), _span(b, n * e[0] * e[1])],
        [_span(a, n * e[0] * e[1]), _span(e[4], 2 * e[0] * e[1])],
    ),
    k.REDUCE_AXIS: lambda a, b, n, e, idx: (
        [_span(b, e[0] * e[1] * e[2])],
        [_span(a, e[0] * e[2])],
    ),
    k.BROADCAST: lambda a, b, n, e, idx: ([_span(b, e[0] * e[2])], [_span(a, e[0] * e[1] * e[2])]),
}


def op_effects(row: np.ndarray, idx: np.ndarray) -> Effects:
    """The spans one op (a row of the program) reads and writes."""
    code, a, b, n, *rest = (int(v) for v in row)
    return EFFECTS[code](a, b, n, rest, idx)


def ahead_of_numpy(
    ops: np.ndarray, idx: np.ndarray, memory: int, numpy_reads: list[Span],
    numpy_writes: list[Span],
) -> np.ndarray:  # fmt: skip
    """For each op of one step: True when it may run while numpy code that reads
    ``numpy_reads`` and writes ``numpy_writes`` runs beside it (see the module docstring)."""

    def mask(spans: list[Span]) -> np.ndarray:
        m = np.zeros(memory, dtype=bool)
        for start, stop in spans:
            m[start:stop] = True
        return m

    def touches(m: np.ndarray, spans: list[Span]) -> bool:
        return any(m[start:stop].any() for start, stop in spans)

    kept_reads, kept_writes = mask([]), mask([])
    busy_reads, busy_writes = mask(numpy_reads), mask(numpy_writes)
    ahead = np.zeros(len(ops), dtype=bool)
    for i, row in enumerate(ops):
        reads, writes = op_effects(row, idx)
        conflict = (
            touches(busy_writes, reads + writes)
            or touches(busy_reads, writes)
            or touches(kept_writes, reads + writes)
            or touches(kept_reads, writes)
        )
        if conflict:
            for start, stop in reads:
                kept_reads[start:stop] = True
            for start, stop in writes:
                kept_writes[start:stop] = True
        else:
            ahead[i] = True
    return ahead
