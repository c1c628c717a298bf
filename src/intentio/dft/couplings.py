"""Couplings: linear maps applied to a source's output on its way to a target.

A coupling knows the output shape it makes from an input shape (checked at connect and compile
time) and builds a function that maps an input array to an output array using buffers allocated
once. Couplings chain: ``arch.connect(a, b, Projection(...), StaticGain(2.0))``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np
import scipy.fft

from .convolution import ConvolutionOperator, normalise_borders
from .errors import ParameterError, ShapeMismatchError
from .kernels import Kernel
from .parameters import Parametrised

if TYPE_CHECKING:
    from .architecture import Architecture
    from .element import Element

Apply = Callable[[np.ndarray], np.ndarray]
DROPPED = 4294967295  # cedar's sentinel for a dimension that a projection compresses away
COMPRESSIONS = {"sum": np.sum, "max": np.max, "mean": np.mean, "min": np.min}


class Coupling(Parametrised):
    """Base class of couplings."""

    def output_shape(self, input_shape: tuple[int, ...]) -> tuple[int, ...]:
        """The shape this coupling produces from ``input_shape`` (raises ShapeMismatchError)."""
        raise NotImplementedError

    def resolve_shape(
        self, input_shape: tuple[int, ...], architecture: Architecture
    ) -> tuple[int, ...]:
        """Like :meth:`output_shape`, for couplings that also look at other elements."""
        return self.output_shape(input_shape)

    def build(self, input_shape: tuple[int, ...], architecture: Architecture, dtype) -> Apply:
        """A function computing the coupling's output for one input array."""
        raise NotImplementedError

    def referenced_elements(self) -> list[str | Element]:
        """Other elements whose outputs this coupling reads (beside its source)."""
        return []

    def nested_parts(self) -> list[Parametrised]:
        """Kernels or other parametrised objects held by this coupling."""
        return []


class StaticGain(Coupling):
    """Multiply by a constant ``gain``."""

    parameters = ("gain",)

    def __init__(self, gain: float = 1.0) -> None:
        self.gain = float(gain)

    def output_shape(self, input_shape):
        return input_shape

    def build(self, input_shape, architecture, dtype):
        buffer = np.empty(input_shape, dtype=dtype)
        gain = self.gain

        def apply(x):
            return np.multiply(x, gain, out=buffer)

        return apply


class Projection(Coupling):
    """cedar's Projection: compress, reorder and expand dimensions.

    ``dimension_mapping[i]`` is the output dimension that input dimension ``i`` goes to, or
    ``None`` (cedar: 4294967295) to compress it with ``compression`` ('sum', 'max', 'mean',
    'min'). Output dimensions that no input maps to are filled by repetition (expansion).
    """

    parameters = ("dimension_mapping", "output_sizes", "compression")

    def __init__(
        self,
        dimension_mapping: Sequence[int | None],
        output_sizes: Sequence[int],
        compression: str = "sum",
    ) -> None:
        self.dimension_mapping = tuple(
            None if m is None or int(m) == DROPPED else int(m) for m in dimension_mapping
        )
        self.output_sizes = tuple(int(s) for s in output_sizes)
        self.compression = str(compression).lower()
        if self.compression not in COMPRESSIONS:
            raise ParameterError(
                f"Projection: compression must be one of "
                f"{sorted(COMPRESSIONS)}, got {compression!r}"
            )
        kept = [m for m in self.dimension_mapping if m is not None]
        if len(set(kept)) != len(kept) or any(m < 0 or m >= len(self.output_sizes) for m in kept):
            raise ParameterError(
                f"Projection: dimension_mapping {self.dimension_mapping} must send input "
                f"dimensions to distinct output dimensions in 0..{len(self.output_sizes) - 1}"
            )

    def output_shape(self, input_shape):
        if len(input_shape) != len(self.dimension_mapping):
            raise ShapeMismatchError(
                f"Projection: dimension_mapping has {len(self.dimension_mapping)} entries but the "
                f"input is {len(input_shape)}-D {input_shape}; give one entry per input dimension"
            )
        for i, m in enumerate(self.dimension_mapping):
            if m is not None and input_shape[i] != self.output_sizes[m]:
                raise ShapeMismatchError(
                    f"Projection: input dimension {i} has {input_shape[i]} samples but output "
                    f"dimension {m} has {self.output_sizes[m]}; use matching sizes"
                )
        return self.output_sizes

    def build(self, input_shape, architecture, dtype):
        self.output_shape(input_shape)
        dropped = tuple(i for i, m in enumerate(self.dimension_mapping) if m is None)
        kept_targets = [m for m in self.dimension_mapping if m is not None]
        order = tuple(np.argsort(kept_targets))  # reorder kept axes by output dimension
        expanded = tuple(d for d in range(len(self.output_sizes)) if d not in kept_targets)
        reduce = COMPRESSIONS[self.compression]
        reduced_shape = tuple(n for i, n in enumerate(input_shape) if i not in dropped)
        buffer = np.empty(reduced_shape, dtype=dtype)
        out_shape = self.output_sizes
        identity_order = order == tuple(range(len(order)))

        def apply(x):
            y = reduce(x, axis=dropped, out=buffer) if dropped else x
            if not identity_order:
                y = y.transpose(order)
            if expanded:
                y = np.broadcast_to(np.expand_dims(y, expanded), out_shape)
            return y

        return apply


class Convolution(Coupling):
    """Convolve with fixed kernels (summed), zero or cyclic borders, same output shape."""

    parameters = ("kernels", "border", "method")

    def __init__(
        self,
        kernels: Sequence[Kernel] | Kernel,
        border: str | Sequence[str] = "zero",
        method: str = "auto",
    ) -> None:
        self.kernels = (kernels,) if isinstance(kernels, Kernel) else tuple(kernels)
        self.border = border
        self.method = method

    def output_shape(self, input_shape):
        return input_shape

    def nested_parts(self):
        return list(self.kernels)

    def build(self, input_shape, architecture, dtype):
        borders = normalise_borders(self.border, len(input_shape), "Convolution")
        op = ConvolutionOperator(
            input_shape,
            self.kernels,
            borders,
            self.method,
            owner="Convolution coupling",
            dtype=dtype,
        )
        buffer = np.empty((1, *input_shape), dtype=dtype)
        result = buffer[0]

        def apply(x):
            op.apply(x[None], buffer)
            return result

        return apply


class _ReadsElement(Coupling):
    """A coupling that reads another element's output each step."""

    element_parameter = "kernel"

    def referenced_elements(self):
        return [getattr(self, self.element_parameter)]

    def _resolve(self, architecture: Architecture) -> Element:
        return architecture[getattr(self, self.element_parameter)]


class FieldConvolution(_ReadsElement):
    """Convolve with another element's output as kernel (cedar's NeuralCoordinateTransform core).

    ``mode='same'`` keeps the input shape (kernel anchored at ``size // 2``); ``'full'`` gives
    ``N + M - 1`` per dimension. ``flip=True`` flips the kernel, turning the convolution into a
    cross-correlation (target relative to reference). ``border='cyclic'`` (same mode only) wraps.
    """

    parameters = ("kernel", "mode", "flip", "border")

    def __init__(
        self, kernel: str | Element, mode: str = "same", flip: bool = False, border: str = "zero"
    ) -> None:
        self.kernel = kernel if isinstance(kernel, str) else kernel.name
        if mode not in ("same", "full"):
            raise ParameterError(f"FieldConvolution: mode must be 'same' or 'full', got {mode!r}")
        if border not in ("zero", "cyclic"):
            raise ParameterError("FieldConvolution: border must be 'zero' or 'cyclic'")
        if border == "cyclic" and mode == "full":
            raise ParameterError("FieldConvolution: a cyclic border needs mode='same'")
        self.mode, self.flip, self.border = mode, bool(flip), border

    def shape_with(self, input_shape, kernel_shape):
        """Output shape for an input and a kernel shape."""
        if len(kernel_shape) != len(input_shape):
            raise ShapeMismatchError(
                f"FieldConvolution: kernel element '{self.kernel}' is {len(kernel_shape)}-D "
                f"{kernel_shape} but the input is {len(input_shape)}-D {input_shape}; "
                "use elements of equal dimensionality"
            )
        if self.mode == "same":
            return input_shape
        return tuple(n + m - 1 for n, m in zip(input_shape, kernel_shape))

    def output_shape(self, input_shape):
        if self.mode == "same":
            return input_shape
        raise ShapeMismatchError(
            "FieldConvolution(mode='full') needs its kernel element's shape; "
            "use resolve_shape(input_shape, architecture)"
        )

    def resolve_shape(self, input_shape, architecture):
        return self.shape_with(input_shape, self._resolve(architecture).shape)

    def build(self, input_shape, architecture, dtype):
        kernel_element = self._resolve(architecture)
        kshape = kernel_element.shape
        self.shape_with(input_shape, kshape)
        axes = tuple(range(len(input_shape)))
        anchors = tuple(m // 2 for m in kshape)
        if self.border == "cyclic":
            lengths = input_shape
        elif self.mode == "same":  # the shortest padding whose wrap-around misses the crop
            lengths = tuple(
                scipy.fft.next_fast_len(n + max(a, m - 1 - a), real=True)
                for n, m, a in zip(input_shape, kshape, anchors)
            )
        else:
            lengths = tuple(
                scipy.fft.next_fast_len(n + m - 1, real=True) for n, m in zip(input_shape, kshape)
            )
        if self.mode == "full":
            crop = tuple(slice(0, n + m - 1) for n, m in zip(input_shape, kshape))
        elif self.border == "cyclic":
            crop = None
        else:
            crop = tuple(slice(a, a + n) for a, n in zip(anchors, input_shape))
        flip = self.flip
        cyclic = self.border == "cyclic"
        wrapped = np.zeros(lengths, dtype=dtype)
        grids = (
            np.meshgrid(
                *[(np.arange(m) - a) % n for m, a, n in zip(kshape, anchors, lengths)],
                indexing="ij",
            )
            if cyclic
            else None
        )

        def apply(x):
            k = kernel_element.output
            if flip:
                k = np.flip(k)
            if cyclic:
                wrapped[...] = 0.0
                np.add.at(wrapped, tuple(grids), k)
                k = wrapped
            spectrum = scipy.fft.rfftn(x, s=lengths, axes=axes, workers=1)
            spectrum *= scipy.fft.rfftn(k, s=lengths, axes=axes, workers=1)
            full = scipy.fft.irfftn(spectrum, s=lengths, axes=axes, workers=1)
            return full if crop is None else full[crop]

        return apply


class ComponentMultiply(_ReadsElement):
    """Multiply element-wise by another element's output (same shape, or a 0-D element)."""

    parameters = ("other",)
    element_parameter = "other"

    def __init__(self, other: str | Element) -> None:
        self.other = other if isinstance(other, str) else other.name

    def output_shape(self, input_shape):
        return input_shape

    def build(self, input_shape, architecture, dtype):
        other = self._resolve(architecture)
        if other.shape not in ((), input_shape):
            raise ShapeMismatchError(
                f"ComponentMultiply: element '{self.other}' has shape {other.shape} but the input "
                f"has shape {input_shape}; multiply arrays of equal shape or by a node"
            )
        buffer = np.empty(input_shape, dtype=dtype)

        def apply(x):
            return np.multiply(x, other.output, out=buffer)

        return apply


class Flip(Coupling):
    """Reverse the order of samples along ``dims`` (indices, or one bool per dimension)."""

    parameters = ("dims",)

    def __init__(self, dims: Sequence[int] | Sequence[bool] = (0,)) -> None:
        dims = tuple(dims)
        if dims and all(isinstance(d, (bool, np.bool_)) for d in dims):
            dims = tuple(i for i, d in enumerate(dims) if d)
        self.dims = tuple(int(d) for d in dims)

    def output_shape(self, input_shape):
        if any(d < 0 or d >= len(input_shape) for d in self.dims):
            raise ShapeMismatchError(
                f"Flip: dims {self.dims} do not exist in a {len(input_shape)}-D input {input_shape}"
            )
        return input_shape

    def build(self, input_shape, architecture, dtype):
        self.output_shape(input_shape)
        dims = self.dims

        def apply(x):
            return np.flip(x, axis=dims)

        return apply


class WeightMatrix(Coupling):
    """A dense linear map: ``y = matrix @ x.ravel()``, reshaped to ``output_sizes``."""

    parameters = ("matrix", "output_sizes")

    def __init__(self, matrix, output_sizes: Sequence[int] | None = None) -> None:
        self.matrix = np.atleast_2d(np.asarray(matrix, dtype=float))
        self.output_sizes = (
            tuple(int(s) for s in output_sizes)
            if output_sizes is not None
            else (self.matrix.shape[0],)
        )
        if int(np.prod(self.output_sizes)) != self.matrix.shape[0]:
            raise ParameterError(
                f"WeightMatrix: {self.matrix.shape[0]} rows cannot fill output "
                f"sizes {self.output_sizes}"
            )

    def output_shape(self, input_shape):
        n = int(np.prod(input_shape))
        if n != self.matrix.shape[1]:
            raise ShapeMismatchError(
                f"WeightMatrix: the matrix has {self.matrix.shape[1]} columns but the input "
                f"{input_shape} has {n} samples; give a matrix of shape (outputs, {n})"
            )
        return self.output_sizes

    def build(self, input_shape, architecture, dtype):
        self.output_shape(input_shape)
        matrix = np.ascontiguousarray(self.matrix, dtype=dtype)
        buffer = np.empty(self.matrix.shape[0], dtype=dtype)
        result = buffer.reshape(self.output_sizes)

        def apply(x):
            np.matmul(matrix, x.reshape(-1), out=buffer)
            return result

        return apply


def resize_matrix(n_in: int, n_out: int, interpolation: str) -> np.ndarray:
    """The ``n_out x n_in`` matrix that resizes one dimension as cedar's Resize (OpenCV's
    geometry: sample centres aligned, ``x_in = (x_out + 0.5) * n_in / n_out - 0.5``).

    ``'linear'`` interpolates between the two nearest input samples (borders replicated);
    ``'area'`` averages the input over each output sample's footprint (for shrinking).
    """
    scale = n_in / n_out
    matrix = np.zeros((n_out, n_in))
    if interpolation == "linear":
        source = np.clip((np.arange(n_out) + 0.5) * scale - 0.5, 0.0, n_in - 1)
        low = np.floor(source).astype(int)
        high = np.minimum(low + 1, n_in - 1)
        frac = source - low
        np.add.at(matrix, (np.arange(n_out), low), 1.0 - frac)
        np.add.at(matrix, (np.arange(n_out), high), frac)
        return matrix
    edges = np.arange(n_out + 1) * scale
    cells = np.arange(n_in)
    for j in range(n_out):
        overlap = np.minimum(cells + 1, edges[j + 1]) - np.maximum(cells, edges[j])
        matrix[j] = np.clip(overlap, 0.0, None) / scale
    return matrix


class Resize(Coupling):
    """cedar's Resize: change the number of samples of every dimension (``output_sizes``), by
    ``interpolation`` 'linear' or 'area' (averaging, for shrinking). Separable: one small matrix
    per dimension, so a 60x50 -> 24x20 resize costs ~0.1 M multiply-adds, not a dense 3000x480."""

    parameters = ("output_sizes", "interpolation")
    INTERPOLATIONS = ("linear", "area")

    def __init__(self, output_sizes: Sequence[int], interpolation: str = "linear") -> None:
        self.output_sizes = tuple(int(s) for s in output_sizes)
        self.interpolation = str(interpolation).lower()
        if self.interpolation not in self.INTERPOLATIONS:
            raise ParameterError(
                f"Resize: interpolation must be one of {self.INTERPOLATIONS}, got {interpolation!r}"
            )
        if any(s < 1 for s in self.output_sizes):
            raise ParameterError(f"Resize: output_sizes must be >= 1, got {self.output_sizes}")

    def output_shape(self, input_shape):
        if len(input_shape) != len(self.output_sizes):
            raise ShapeMismatchError(
                f"Resize: output_sizes {self.output_sizes} has {len(self.output_sizes)} "
                f"dimensions but the input is {len(input_shape)}-D {input_shape}; give one size "
                "per input dimension"
            )
        return self.output_sizes

    def matrices(self, input_shape: tuple[int, ...]) -> list[np.ndarray | None]:
        """The matrix of each dimension (None where the size does not change)."""
        return [
            None if n_in == n_out else resize_matrix(n_in, n_out, self.interpolation)
            for n_in, n_out in zip(input_shape, self.output_shape(input_shape))
        ]

    def build(self, input_shape, architecture, dtype):
        # one matmul per resized axis: (out, n) @ (pre, n, post) into a buffer made once
        steps = []
        shape = tuple(input_shape)
        for axis, matrix in enumerate(self.matrices(input_shape)):
            if matrix is None:
                continue
            pre, post = math.prod(shape[:axis]), math.prod(shape[axis + 1 :])
            shape = (*shape[:axis], matrix.shape[0], *shape[axis + 1 :])
            buffer = np.empty((pre, matrix.shape[0], post), dtype=dtype)
            steps.append((np.ascontiguousarray(matrix, dtype=dtype), (pre, -1, post), buffer))
        output_shape = self.output_sizes

        def apply(x):
            for matrix, view, buffer in steps:
                x = np.matmul(matrix, x.reshape(view), out=buffer)
            return x.reshape(output_shape)

        return apply
