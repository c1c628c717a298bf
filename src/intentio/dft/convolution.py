"""Precomputed convolution of stacks of equally shaped arrays with a sum of kernels.

One :class:`ConvolutionOperator` serves a field's lateral interaction and the fixed-kernel
:class:`~intentio.dft.couplings.Convolution` coupling. It is built once at compile time and picks
the fastest exact method for the shape:

- ``scalar``: the kernel is a single sample (node self-excitation): one multiply;
- ``dense``: 1-D fields: a precomputed ``N x N`` matrix, one BLAS call for the whole stack;
- ``separable``: 3-D and small 2-D fields: per kernel, one banded matrix per dimension applied
  with BLAS (measured 3-5x faster than the FFT on 50x50x20, slower beyond ~64x64 in 2-D);
- ``fft``: larger 2-D: real FFT with the kernel spectrum precomputed, zero borders by padding;
- ``direct``: separable passes with :func:`scipy.ndimage.convolve1d` (reference / small cases).

All methods compute ``y[i] = sum_r K[r] x[i - (r - anchor)]`` with zero or cyclic borders per
dimension, and agree to rounding error.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.fft
import scipy.ndimage

from .errors import KernelSizeError
from .kernels import Kernel

METHODS = ("auto", "scalar", "dense", "separable", "fft", "direct")
SEPARABLE_LIMIT_2D = 64 * 64  # measured: above this a 2-D FFT is cheaper than banded matmuls
DENSE_LIMIT_1D = 400  # measured crossover: above ~400 samples the FFT is cheaper


def normalise_borders(border: str | Sequence[str], ndim: int, owner: str) -> tuple[str, ...]:
    """Expand a border spec ('zero' | 'cyclic' | one per dimension) into a per-dimension tuple."""
    borders = (border,) * ndim if isinstance(border, str) else tuple(border)
    for b in borders:
        if b not in ("zero", "cyclic"):
            raise ValueError(f"{owner}: border must be 'zero' or 'cyclic', got {b!r}")
    if len(borders) != ndim:
        raise ValueError(
            f"{owner}: {len(borders)} borders given for a {ndim}-D field; give one per dimension"
        )
    return borders


def combine(kernels: Sequence[Kernel], ndim: int) -> tuple[np.ndarray, tuple[int, ...]]:
    """Sum kernels into one dense array with a common anchor per dimension."""
    left = [0] * ndim
    right = [0] * ndim
    parts = []
    for k in kernels:
        dense, anchors = k.dense(), k.anchors()
        parts.append((dense, anchors))
        for d in range(ndim):
            left[d] = max(left[d], anchors[d])
            right[d] = max(right[d], dense.shape[d] - anchors[d] - 1)
    total = np.zeros([left[d] + right[d] + 1 for d in range(ndim)])
    for dense, anchors in parts:
        index = tuple(
            slice(left[d] - anchors[d], left[d] - anchors[d] + dense.shape[d]) for d in range(ndim)
        )
        total[index] += dense
    return total, tuple(left)


class ConvolutionOperator:
    """Convolution of a stack ``(n, *shape)`` with a fixed sum of kernels (see module doc)."""

    def __init__(
        self,
        shape: tuple[int, ...],
        kernels: Sequence[Kernel],
        borders: tuple[str, ...],
        method: str = "auto",
        owner: str = "field",
        dtype=np.float64,
    ) -> None:
        self.shape = tuple(shape)
        self.ndim = len(shape)
        self.borders = borders
        self.kernels = list(kernels)
        self.dtype = dtype
        if method not in METHODS:
            raise ValueError(
                f"{owner}: convolution method must be one of {METHODS}, got {method!r}"
            )
        for k in self.kernels:
            if k.dimensionality != self.ndim:
                raise KernelSizeError(
                    f"{owner}: a {k.dimensionality}-D {type(k).__name__} cannot act on a "
                    f"{self.ndim}-D field of shape {self.shape}; give it {self.ndim} sigmas/widths"
                )
            for d, (size, border) in enumerate(zip(k.sizes, borders)):
                if border == "zero" and size > shape[d]:
                    raise KernelSizeError(
                        f"{owner}: {type(k).__name__} {k.sizes} is wider than the field "
                        f"{self.shape} along dimension {d} ({size} > {shape[d]} samples) with a "
                        "zero border; lower the kernel's sigma or limit, enlarge the field, or "
                        "use border='cyclic'"
                    )
        self.kernel, self.anchor = combine(self.kernels, self.ndim)
        if method == "auto":
            if all(s == 1 for s in self.kernel.shape):
                method = "scalar"
            elif self.ndim == 1 and shape[0] <= DENSE_LIMIT_1D:
                method = "dense"
            elif self.ndim == 3 or (self.ndim == 2 and int(np.prod(shape)) <= SEPARABLE_LIMIT_2D):
                method = "separable"
            else:
                method = "fft"
        if method == "scalar" and any(s != 1 for s in self.kernel.shape):
            raise ValueError(f"{owner}: method 'scalar' needs a single-sample kernel")
        if method == "dense" and self.ndim != 1:
            raise ValueError(f"{owner}: method 'dense' is for 1-D fields only")
        self.method = method
        getattr(self, f"_prepare_{method}")()

    # -- preparation -----------------------------------------------------------------------
    def _prepare_scalar(self) -> None:
        self.scale = float(self.kernel.reshape(-1)[0]) if self.kernel.size else 0.0

    def _prepare_dense(self) -> None:
        n = self.shape[0]
        matrix = np.zeros((n, n))
        rows = np.arange(n)
        for r, value in enumerate(self.kernel):
            cols = rows - (r - self.anchor[0])
            if self.borders[0] == "cyclic":
                np.add.at(matrix, (rows, cols % n), value)
            else:
                ok = (cols >= 0) & (cols < n)
                matrix[rows[ok], cols[ok]] += value
        self.matrix_t = np.ascontiguousarray(matrix.T, dtype=self.dtype)

    def _band(self, dim: int, factor: np.ndarray, anchor: int) -> np.ndarray:
        """The matrix of a 1-D convolution along ``dim`` with this border."""
        n = self.shape[dim]
        matrix = np.zeros((n, n))
        rows = np.arange(n)
        for r, value in enumerate(factor):
            cols = rows - (r - anchor)
            if self.borders[dim] == "cyclic":
                np.add.at(matrix, (rows, cols % n), value)
            else:
                ok = (cols >= 0) & (cols < n)
                matrix[rows[ok], cols[ok]] += value
        return matrix

    def _prepare_separable(self) -> None:
        self._bands = []
        for k in self.kernels:
            bands = [self._band(d, f, a) for d, (f, a) in enumerate(zip(k.factors(), k.anchors()))]
            # a single-sample factor (sigma 0 along that dimension) is a scalar: fold it into
            # the last band and skip its matmul (a stack of 1-D fields along one axis)
            scale = 1.0
            for d, (factor, anchor) in enumerate(zip(k.factors(), k.anchors())):
                if d < self.ndim - 1 and len(factor) == 1 and anchor == 0:
                    scale *= float(factor[0])
                    bands[d] = None
            bands[-1] = np.ascontiguousarray(bands[-1].T) * scale  # multiplies from the right
            self._bands.append([None if b is None else b.astype(self.dtype) for b in bands])
        self._buffers: dict[int, tuple[np.ndarray, np.ndarray]] = {}

    def _apply_separable(self, stack: np.ndarray, out: np.ndarray) -> np.ndarray:
        n = stack.shape[0]
        if n not in self._buffers:
            self._buffers[n] = (
                np.empty(stack.shape, self.dtype),
                np.empty(stack.shape, self.dtype),
            )
        current, spare = self._buffers[n]
        sizes = (n, *self.shape)
        last = sizes[-1]
        for i, bands in enumerate(self._bands):
            np.matmul(stack.reshape(-1, last), bands[-1], out=current.reshape(-1, last))
            for axis in range(self.ndim - 1, 0, -1):  # stack axes ndim-1 .. 1
                if bands[axis - 1] is None:
                    continue
                pre, post = int(np.prod(sizes[:axis])), int(np.prod(sizes[axis + 1 :]))
                np.matmul(
                    bands[axis - 1],
                    current.reshape(pre, sizes[axis], post),
                    out=spare.reshape(pre, sizes[axis], post),
                )
                current, spare = spare, current
            if i == 0:
                out[...] = current
            else:
                out += current
        return out

    def _prepare_fft(self) -> None:
        lengths = []
        last = self.ndim - 1
        for d in range(self.ndim):
            n, w, a = self.shape[d], self.kernel.shape[d], self.anchor[d]
            if self.borders[d] == "cyclic":
                lengths.append(n)
            else:  # the shortest padding that keeps wrapped-around taps in the zero region
                lengths.append(scipy.fft.next_fast_len(n + max(a, w - 1 - a), real=d == last))
        wrapped = np.zeros(lengths)
        grids = np.meshgrid(
            *[
                (np.arange(self.kernel.shape[d]) - self.anchor[d]) % lengths[d]
                for d in range(self.ndim)
            ],
            indexing="ij",
        )
        np.add.at(wrapped, tuple(grids), self.kernel)
        self.fft_lengths = tuple(lengths)
        self.fft_axes = tuple(range(1, self.ndim + 1))
        self.spectrum = scipy.fft.rfftn(wrapped, s=lengths, workers=1)
        self._crop = (slice(None), *(slice(0, n) for n in self.shape))
        # 3-D: transforming axis by axis skips the all-zero lines of the padding (~45 % less)
        self._pruned = self.ndim >= 3

    def _fft_pruned(self, stack: np.ndarray) -> np.ndarray:
        last = self.ndim
        spectrum = scipy.fft.rfft(stack, n=self.fft_lengths[-1], axis=last, workers=1)
        for axis in range(last - 1, 0, -1):
            spectrum = scipy.fft.fft(
                spectrum, n=self.fft_lengths[axis - 1], axis=axis, workers=1, overwrite_x=True
            )
        spectrum *= self.spectrum
        for axis in range(1, last):
            spectrum = scipy.fft.ifft(spectrum, axis=axis, workers=1, overwrite_x=True)
            spectrum = spectrum[(slice(None),) * axis + (slice(0, self.shape[axis - 1]),)]
        full = scipy.fft.irfft(spectrum, n=self.fft_lengths[-1], axis=last, workers=1)
        return full[..., : self.shape[-1]]

    def _prepare_direct(self) -> None:
        self._passes = []
        for k in self.kernels:
            passes = []
            for d, (factor, anchor) in enumerate(zip(k.factors(), k.anchors())):
                width = len(factor)
                # ndimage centres a filter at width // 2; origin moves that centre to our anchor
                origin = anchor - width // 2
                mode = "grid-wrap" if self.borders[d] == "cyclic" else "constant"
                passes.append((d + 1, factor, mode, origin))
            self._passes.append(passes)

    # -- application -----------------------------------------------------------------------
    def apply(self, stack: np.ndarray, out: np.ndarray) -> np.ndarray:
        """Convolve every array of ``stack`` (shape ``(n, *shape)``) into ``out``."""
        method = self.method
        if method == "scalar":
            np.multiply(stack, self.scale, out=out)
        elif method == "dense":
            np.matmul(stack, self.matrix_t, out=out)
        elif method == "separable":
            self._apply_separable(stack, out)
        elif method == "fft":
            if self._pruned:
                out[...] = self._fft_pruned(stack)
            else:
                spectrum = scipy.fft.rfftn(stack, s=self.fft_lengths, axes=self.fft_axes, workers=1)
                spectrum *= self.spectrum
                full = scipy.fft.irfftn(spectrum, s=self.fft_lengths, axes=self.fft_axes, workers=1)
                out[...] = full[self._crop]
        else:
            out[...] = 0.0
            for passes in self._passes:
                y = stack
                for axis, factor, mode, origin in passes:
                    y = scipy.ndimage.convolve1d(
                        y, factor, axis=axis, mode=mode, cval=0.0, origin=origin
                    )
                out += y
        return out
