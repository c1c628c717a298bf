"""Linear couplings that change an array's shape, with cedar's semantics: Resize, MatrixSlice,
MatrixPadding, and the entries of ScalarsToVector / VectorToScalars."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .couplings import Coupling
from .errors import ParameterError, ShapeMismatchError


def _linear_weights(n_in: int, n_out: int) -> np.ndarray:
    """OpenCV's INTER_LINEAR along one axis: sample ``(i + 0.5) n_in / n_out - 0.5``, clamped
    to the border samples (an ``n_out x n_in`` matrix)."""
    w = np.zeros((n_out, n_in))
    scale = n_in / n_out
    for i in range(n_out):
        x = (i + 0.5) * scale - 0.5
        left = int(np.floor(x))
        frac = x - left
        if left < 0:
            left, frac = 0, 0.0
        if left >= n_in - 1:
            left, frac = n_in - 1, 0.0
        w[i, left] += 1.0 - frac
        if frac:
            w[i, left + 1] += frac
    return w


def _nearest_weights(n_in: int, n_out: int) -> np.ndarray:
    """OpenCV's INTER_NEAREST: sample ``floor(i n_in / n_out)``."""
    w = np.zeros((n_out, n_in))
    for i in range(n_out):
        w[i, min(int(np.floor(i * n_in / n_out)), n_in - 1)] = 1.0
    return w


def _area_weights(n_in: int, n_out: int) -> np.ndarray:
    """OpenCV's INTER_AREA for shrinking: the mean of the input over each output sample's
    footprint (fractional overlaps weighted)."""
    scale = n_in / n_out
    edges = np.arange(n_out + 1) * scale
    cells = np.arange(n_in)
    overlap = np.minimum(cells + 1, edges[1:, None]) - np.maximum(cells, edges[:-1, None])
    return np.clip(overlap, 0.0, None) / scale


class Resize(Coupling):
    """cedar's Resize: interpolate each dimension onto ``output_sizes`` ('linear', 'nearest'
    or 'area', as OpenCV's cv::resize). Separable: one small matrix per resized dimension, so a
    60x50 -> 24x20 resize costs ~0.1 M multiply-adds, not a dense 3000 x 480 matrix."""

    parameters = ("output_sizes", "interpolation")
    METHODS = {"linear": _linear_weights, "nearest": _nearest_weights, "area": _area_weights}

    def __init__(self, output_sizes: Sequence[int], interpolation: str = "linear") -> None:
        self.output_sizes = tuple(int(s) for s in output_sizes)
        self.interpolation = str(interpolation).lower()
        if self.interpolation not in self.METHODS:
            raise ParameterError(
                f"Resize: interpolation must be one of {sorted(self.METHODS)}, got "
                f"{interpolation!r}"
            )

    def output_shape(self, input_shape):
        if len(input_shape) != len(self.output_sizes):
            raise ShapeMismatchError(
                f"Resize: {len(self.output_sizes)} output sizes {self.output_sizes} for a "
                f"{len(input_shape)}-D input {input_shape}; give one size per dimension"
            )
        return self.output_sizes

    def build(self, input_shape, architecture, dtype):
        output_shape = self.output_shape(input_shape)
        make = self.METHODS[self.interpolation]
        # one matmul per resized axis, (out, n) @ (pre, n, post), into buffers made once
        steps = []
        shape = tuple(input_shape)
        for axis, (n_in, n_out) in enumerate(zip(input_shape, output_shape)):
            if n_in == n_out:
                continue
            pre, post = math.prod(shape[:axis]), math.prod(shape[axis + 1 :])
            shape = (*shape[:axis], n_out, *shape[axis + 1 :])
            matrix = np.ascontiguousarray(make(n_in, n_out), dtype=dtype)
            steps.append((matrix, (pre, n_in, post), np.empty((pre, n_out, post), dtype=dtype)))

        def apply(x):
            for matrix, view, buffer in steps:
                x = np.matmul(matrix, x.reshape(view), out=buffer)
            return x.reshape(output_shape)

        return apply


class MatrixSlice(Coupling):
    """cedar's MatrixSlice: the block ``lower[d] <= i < upper[d]`` per dimension ('absolute'
    anchor), or, with the 'center' anchor, a block of ``upper[d]`` samples around the centre
    shifted by ``lower[d]``; ranges are clipped to the input as cedar clips them."""

    parameters = ("lower", "upper", "anchor")

    def __init__(self, lower: Sequence[int], upper: Sequence[int], anchor: str = "absolute"):
        self.lower = tuple(int(v) for v in lower)
        self.upper = tuple(int(v) for v in upper)
        self.anchor = anchor.lower()
        if self.anchor not in ("absolute", "center"):
            raise ParameterError("MatrixSlice: anchor must be 'absolute' or 'center'")

    def ranges(self, input_shape) -> list[tuple[int, int]]:
        """The (start, stop) of the block along each dimension."""
        if len(self.lower) != len(input_shape) or len(self.upper) != len(input_shape):
            raise ShapeMismatchError(
                f"MatrixSlice: ranges {self.lower}..{self.upper} for a {len(input_shape)}-D "
                f"input {input_shape}; give one range per dimension"
            )
        out = []
        for lower, upper, n in zip(self.lower, self.upper, input_shape):
            if self.anchor == "center":
                width = upper // 2
                lower, upper = n // 2 - (upper - width) + lower, n // 2 + width
            if lower > upper:
                lower, upper = upper, lower
            elif lower == upper:
                upper, lower = (upper + 1, lower) if upper < n else (upper, lower - 1)
            out.append((min(max(lower, 0), n - 1), min(max(upper, 0), n)))
        return out

    def output_shape(self, input_shape):
        return tuple(b - a for a, b in self.ranges(input_shape))

    def build(self, input_shape, architecture, dtype):
        index = tuple(slice(a, b) for a, b in self.ranges(input_shape))

        def apply(x):
            return x[index]

        return apply


class MatrixPadding(Coupling):
    """cedar's MatrixPadding: add ``border[d]`` samples on both sides of dimension ``d``
    ('border' mode) or pad to ``border[d]`` samples, the extra split as cedar splits it
    ('size' mode); zero or cyclic fill."""

    parameters = ("border", "mode", "fill")

    def __init__(self, border: Sequence[int], mode: str = "border", fill: str = "zero") -> None:
        self.border = tuple(int(b) for b in border)
        self.mode, self.fill = mode, fill
        if mode not in ("border", "size") or fill not in ("zero", "cyclic"):
            raise ParameterError("MatrixPadding: mode 'border'|'size', fill 'zero'|'cyclic'")

    def widths(self, input_shape) -> list[tuple[int, int]]:
        """(before, after) padding per dimension."""
        out = []
        for d, n in enumerate(input_shape):
            b = self.border[d] if d < len(self.border) else 0
            if self.mode == "border":
                out.append((b, b))
            else:
                diff = b - n
                before = diff // 2
                out.append((max(before, 0), max(diff - before, 0)))
        return out

    def output_shape(self, input_shape):
        return tuple(n + a + b for n, (a, b) in zip(input_shape, self.widths(input_shape)))

    def build(self, input_shape, architecture, dtype):
        widths = self.widths(input_shape)
        mode = "wrap" if self.fill == "cyclic" else "constant"

        def apply(x):
            return np.pad(x, widths, mode=mode)

        return apply


class VectorEntry(Coupling):
    """Place a single value at ``index`` of a vector of ``size`` zeros (one input slot of
    cedar's ScalarsToVector; the slots add up at the target)."""

    parameters = ("index", "size")

    def __init__(self, index: int, size: int) -> None:
        self.index, self.size = int(index), int(size)
        if not 0 <= self.index < self.size:
            raise ParameterError(f"VectorEntry: index {index} outside a vector of {size}")

    def output_shape(self, input_shape):
        if int(np.prod(input_shape)) != 1:
            raise ShapeMismatchError(
                f"VectorEntry: the input {input_shape} is not a single value; connect a node"
            )
        return (self.size,)

    def build(self, input_shape, architecture, dtype):
        buffer = np.zeros(self.size, dtype=dtype)
        index = self.index

        def apply(x):
            buffer[index] = x.reshape(-1)[0]
            return buffer

        return apply


class VectorComponent(Coupling):
    """Entry ``index`` of a vector, 0-D (one output slot of cedar's VectorToScalars, whose
    vector has ``size`` entries)."""

    parameters = ("index", "size")

    def __init__(self, index: int, size: int | None = None) -> None:
        self.index = int(index)
        self.size = int(size) if size is not None else self.index + 1

    def output_shape(self, input_shape):
        if self.index >= int(np.prod(input_shape)):
            raise ShapeMismatchError(
                f"VectorComponent: entry {self.index} of an input of shape {input_shape}"
            )
        return ()

    def build(self, input_shape, architecture, dtype):
        index = self.index
        buffer = np.zeros((), dtype=dtype)

        def apply(x):
            buffer[...] = x.reshape(-1)[index]
            return buffer

        return apply
