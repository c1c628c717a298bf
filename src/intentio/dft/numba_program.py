"""The data the numba interpreter runs: a flat memory layout and rows of ops
(see :mod:`intentio.dft.numba_kernels` for what each op does)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .convolution import ConvolutionOperator
from .field import NeuralField


class Program:
    """Collects memory regions and ops while an architecture is translated; each op belongs
    to the part (thread) that ``part`` names when it is written."""

    def __init__(self) -> None:
        from . import numba_kernels as kernels

        self.k = kernels
        self.size = 0
        self.initial: list[tuple[int, np.ndarray]] = []
        self.ops: list[list[int]] = []
        self.fops: list[list[float]] = []
        self.idx: list[np.ndarray] = []
        self.idx_size = 0
        self.mats: list[np.ndarray] = []
        self.mats_size = 0
        self.part = 0
        self.op_parts: list[int] = []

    def alloc(self, n: int, value: np.ndarray | float | None = None) -> int:
        offset = self.size
        self.size += int(n)
        if value is not None:
            self.initial.append((offset, np.broadcast_to(np.asarray(value, float), (n,)).copy()))
        return offset

    def index(self, array: np.ndarray) -> int:
        offset = self.idx_size
        self.idx.append(np.asarray(array, dtype=np.int64).ravel())
        self.idx_size += self.idx[-1].size
        return offset

    def matrix(self, array: np.ndarray) -> int:
        offset = self.mats_size
        self.mats.append(np.asarray(array, dtype=np.float64).ravel())
        self.mats_size += self.mats[-1].size
        return offset

    def op(self, code: int, *ints: int, floats: tuple[float, ...] = ()) -> None:
        row = [code, *[int(i) for i in ints]]
        row += [0] * (self.k.WIDTH - len(row))
        self.ops.append(row)
        self.fops.append(list(floats) + [0.0] * (4 - len(floats)))
        self.op_parts.append(self.part)

    def arrays(self, dtype=np.float64):
        """The program as arrays; the float ones (op parameters, matrices) in ``dtype``, the
        state's, so that the kernels run in one precision."""
        ops = np.array(self.ops, dtype=np.int64).reshape(-1, self.k.WIDTH)
        fops = np.array(self.fops, dtype=np.float64).reshape(-1, 4).astype(dtype)
        idx = np.concatenate(self.idx) if self.idx else np.zeros(1, np.int64)
        mats = (np.concatenate(self.mats) if self.mats else np.zeros(1)).astype(dtype)
        return ops, fops, idx, mats

    def part_ops(
        self, ops: np.ndarray, fops: np.ndarray, parts: int, first: int = 0, last: int | None = None
    ):
        """``(ops, fops)`` of each part among ops ``first .. last``, every part's ops in the
        order they were written."""
        tags = np.array(self.op_parts, dtype=np.int64)
        keep = np.zeros(len(tags), dtype=bool)
        keep[first:last] = True
        return [(np.ascontiguousarray(ops[keep & (tags == j)]),
                 np.ascontiguousarray(fops[keep & (tags == j)])) for j in range(parts)]  # fmt: skip


@dataclass
class Block:
    """Memory of one stack of fields (the grouping of the reference stepper)."""

    fields: list[NeuralField]
    u: int
    f: int
    inp: int
    const: int
    ext: int | None
    n: int  # samples in the whole stack
    size: int  # samples per field
    operator: ConvolutionOperator | None
    big: bool  # lateral interaction computed by numpy between interpreter calls
    part: int  # the thread that steps it


def uniform_runs(fields, key) -> list[tuple[int, int]]:
    """Consecutive index ranges of fields that share ``key`` (one op can serve each run)."""
    runs, start = [], 0
    for i in range(1, len(fields) + 1):
        if i == len(fields) or key(fields[i]) != key(fields[start]):
            runs.append((start, i))
            start = i
    return runs


def identity_order(mapping) -> bool:
    kept = [m for m in mapping if m is not None]
    return kept == sorted(kept)


def previous_state(element, sizes) -> np.ndarray:
    previous = np.asarray(element._activation)
    return previous if previous.shape == tuple(sizes) else element.initial_activation()
