"""Processing elements with cedar's semantics (each docstring names the cedar step).

All of them compute their output from the inputs of the current step only, except
:class:`SpaceToRateCode`, which relaxes towards its fixed point with its own time scale.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import ParameterError, ShapeMismatchError
from .processing import Inputs, Processing
from .sigmoids import Sigmoid


def _scalar(shape: tuple[int, ...]) -> bool:
    return int(np.prod(shape)) == 1


class Product(Processing):
    """cedar's ComponentMultiply when more than one operand is processed: the element-wise
    product of everything connected to ``operands``; 0-D operands are scalar factors."""

    input_slots = ("operands",)
    separate_slots = ("operands",)
    required_slots = ("operands",)
    shape_slot = "operands"

    def output_shape(self, shapes):
        arrays = [s for s in shapes["operands"] if not _scalar(s)]
        if len(set(arrays)) > 1:
            raise ShapeMismatchError(
                f"Product '{self.name}': operands of shapes {sorted(set(arrays))}; multiply "
                "arrays of one shape (and any number of nodes)"
            )
        return arrays[0] if arrays else (shapes["operands"][0] if shapes["operands"] else ())

    def compute(self, inputs: Inputs, out: np.ndarray, dt: float) -> None:
        out.fill(1.0)
        for x in inputs["operands"]:
            out *= x.reshape(()) if (_scalar(x.shape) and x.shape != out.shape) else x


class TransferFunction(Processing):
    """cedar.processing.steps.TransferFunction: ``sigmoid(input)``."""

    parameters = ("sigmoid",)

    def __init__(self, name: str, sigmoid: Sigmoid) -> None:
        super().__init__(name)
        self.sigmoid = sigmoid

    def nested_parts(self):
        return [self.sigmoid]

    def compute(self, inputs, out, dt):
        self.sigmoid.apply(inputs["input"][0], out=out)


class AddConstant(Processing):
    """cedar.processing.steps.AddConstant: ``input + constant``."""

    parameters = ("constant",)

    def __init__(self, name: str, constant: float = 0.0) -> None:
        super().__init__(name)
        self.constant = float(constant)

    def compute(self, inputs, out, dt):
        np.add(inputs["input"][0], self.constant, out=out)


class Clamp(Processing):
    """cedar.processing.steps.Clamp: values below ``lower`` become ``lower`` (or
    ``lower_replacement``), above ``upper`` become ``upper`` (or ``upper_replacement``); each
    limit applies only when enabled."""

    parameters = (
        "lower",
        "upper",
        "apply_lower",
        "apply_upper",
        "lower_replacement",
        "upper_replacement",
    )

    def __init__(
        self,
        name: str,
        lower: float = 0.0,
        upper: float = 1.0,
        apply_lower: bool = True,
        apply_upper: bool = True,
        lower_replacement: float | None = None,
        upper_replacement: float | None = None,
    ) -> None:
        super().__init__(name)
        self.lower, self.upper = float(lower), float(upper)
        self.apply_lower, self.apply_upper = bool(apply_lower), bool(apply_upper)
        self.lower_replacement = lower_replacement
        self.upper_replacement = upper_replacement

    def compute(self, inputs, out, dt):
        x = inputs["input"][0]
        out[...] = x
        if self.apply_lower:
            low = self.lower if self.lower_replacement is None else self.lower_replacement
            out[x < self.lower] = low
        if self.apply_upper:
            high = self.upper if self.upper_replacement is None else self.upper_replacement
            out[x > self.upper] = high


class Norm(Processing):
    """cedar.processing.steps.Norm: the L2 norm of the input, 0-D."""

    shape_slot = None

    def output_shape(self, shapes):
        return ()

    def compute(self, inputs, out, dt):
        out[...] = math.sqrt(float(np.vdot(inputs["input"][0], inputs["input"][0])))


NORMS = {"L1Norm": 1, "L2Norm": 2, "InfinityNorm": math.inf, "None": None}


class Normalization(Processing):
    """cedar.processing.steps.Normalization over all dimensions: ``input / ||input||`` with the
    L1, L2 or infinity norm ('None': unchanged). A zero norm gives zero, as cedar's guarded
    inverse does."""

    parameters = ("norm",)

    def __init__(self, name: str, norm: str = "L2Norm") -> None:
        super().__init__(name)
        if norm not in NORMS:
            raise ParameterError(f"Normalization '{name}': norm must be one of {sorted(NORMS)}")
        self.norm = norm

    def compute(self, inputs, out, dt):
        x = inputs["input"][0]
        order = NORMS[self.norm]
        if order is None:
            out[...] = x
            return
        norm = float(np.linalg.norm(x.ravel(), order))
        np.multiply(
            x,
            0.0 if norm < np.finfo(np.float32).tiny or not math.isfinite(norm) else 1.0 / norm,
            out=out,
        )


class ScalarDivision(Processing):
    """cedar.processing.steps.ScalarDivision: ``matrix / divisor`` (0-D); a divisor within
    float32 epsilon of 0 is replaced by ``zero_replacement`` when ``treat_zero``."""

    input_slots = ("matrix", "divisor")
    required_slots = ("matrix", "divisor")
    shape_slot = "matrix"
    parameters = ("treat_zero", "zero_replacement")

    def __init__(self, name: str, treat_zero: bool = True, zero_replacement: float = 1e-6) -> None:
        super().__init__(name)
        self.treat_zero = bool(treat_zero)
        self.zero_replacement = float(zero_replacement)

    def output_shape(self, shapes):
        if not _scalar(shapes["divisor"][0]):
            raise ShapeMismatchError(
                f"ScalarDivision '{self.name}': the divisor has shape {shapes['divisor'][0]}; "
                "connect a node or a 1-sample input"
            )
        return shapes["matrix"][0]

    def compute(self, inputs, out, dt):
        divisor = float(inputs["divisor"][0].reshape(-1)[0])
        if self.treat_zero and abs(divisor) <= np.finfo(np.float32).eps:
            divisor = self.zero_replacement
        np.divide(inputs["matrix"][0], divisor, out=out)


class RateToSpaceCode(Processing):
    """cedar.dynamics.RateToSpaceCode: a Gaussian of ``amplitude`` and ``sigmas`` over
    ``sizes``, centred at ``size * (r - lower) / (upper - lower)`` per dimension for the rate
    code input ``r`` (one value per dimension)."""

    parameters = ("sizes", "amplitude", "sigmas", "lower", "upper", "cyclic")
    shape_slot = None

    def __init__(
        self, name, sizes, amplitude=1.0, sigmas=(3.0,), lower=(0.0,), upper=(1.0,), cyclic=False
    ) -> None:
        super().__init__(name)
        self.sizes = tuple(int(s) for s in sizes)
        self.amplitude = float(amplitude)
        self.sigmas = tuple(float(s) for s in sigmas)
        self.lower = tuple(float(v) for v in lower)
        self.upper = tuple(float(v) for v in upper)
        self.cyclic = bool(cyclic)
        for key in ("sigmas", "lower", "upper"):
            if len(getattr(self, key)) < len(self.sizes):
                raise ParameterError(
                    f"RateToSpaceCode '{name}': {key} needs one value per output dimension "
                    f"({len(self.sizes)})"
                )

    def output_shape(self, shapes):
        return self.sizes

    def compute(self, inputs, out, dt):
        rate = np.asarray(inputs["input"][0], dtype=float).reshape(-1)
        value = np.array(self.amplitude)
        for d, n in enumerate(self.sizes):
            span = self.upper[d] - self.lower[d]
            centre = n * (rate[min(d, rate.size - 1)] - self.lower[d]) / span
            x = np.arange(n) - centre
            if self.cyclic:
                x = np.mod(x + n / 2.0, n) - n / 2.0
            value = value[..., None] * np.exp(-0.5 * x * x / (self.sigmas[d] ** 2))
        out[...] = value.reshape(self.sizes)


class SpaceToRateCode(Processing):
    """cedar.dynamics.SpaceToRateCode: a rate ``x`` with ``tau dx/dt = -s x + o``, where
    ``s = sum(r)`` and ``o = sum(ramp * r)`` of the 1-D input ``r`` and the ramp runs from
    ``lower`` to ``upper`` over its samples; its fixed point is the centre of mass. As cedar,
    a step that ``s`` makes unstable is split into stable sub-steps (summed in closed form)."""

    parameters = ("lower", "upper", "tau", "jump")
    shape_slot = None

    def __init__(self, name, lower=0.0, upper=1.0, tau=100.0, jump=False) -> None:
        super().__init__(name)
        self.lower, self.upper, self.tau = float(lower), float(upper), float(tau)
        self.jump = bool(jump)
        self._x = 0.0

    def output_shape(self, shapes):
        return ()

    def reset(self) -> None:
        self._x = 0.0

    def compute(self, inputs, out, dt):
        r = np.asarray(inputs["input"][0], dtype=float).reshape(-1)
        ramp = np.linspace(self.lower, self.upper, r.size)
        s, o = float(r.sum()), float(r @ ramp)
        x0, tau = self._x, self.tau
        if self.jump:
            self._x = x0 if s == 0 else o / s
        else:
            h = dt if dt / tau * s < 2 else tau / s
            steps = math.floor(dt / h)
            rest = dt - h * steps
            v, v_rest = 1.0 - h * s / tau, 1.0 - rest * s / tau
            geometric = (1 - v**steps) / (1 - v) if v != 1.0 else steps
            self._x = v_rest * (v**steps * x0 + h * o / tau * geometric) + rest * o / tau
        out[...] = self._x


class KernelConvolution(Processing):
    """cedar's Convolution whose kernel arrives processed: ``matrix`` convolved with
    ``kernel`` each step ('same' mode, the kernel anchored at its centre ``size // 2``; zero
    or cyclic border), as :class:`~intentio.dft.couplings.FieldConvolution` computes it."""

    input_slots = ("matrix", "kernel")
    required_slots = ("matrix", "kernel")
    shape_slot = "matrix"
    parameters = ("border",)

    def __init__(self, name: str, border: str = "zero") -> None:
        super().__init__(name)
        if border not in ("zero", "cyclic"):
            raise ParameterError(f"KernelConvolution '{name}': border must be 'zero' or 'cyclic'")
        self.border = border

    def output_shape(self, shapes):
        matrix, kernel = shapes["matrix"][0], shapes["kernel"][0]
        if len(kernel) != len(matrix) and int(np.prod(kernel)) != 1:
            raise ShapeMismatchError(
                f"KernelConvolution '{self.name}': a {len(kernel)}-D kernel {kernel} for a "
                f"{len(matrix)}-D matrix {matrix}; use equal dimensionality"
            )
        return matrix

    def compute(self, inputs, out, dt):
        import scipy.signal

        x, k = inputs["matrix"][0], inputs["kernel"][0]
        if k.ndim != x.ndim:
            np.multiply(x, float(k.reshape(-1)[0]), out=out)
            return
        if self.border == "cyclic":
            wrapped = np.zeros(x.shape)
            grids = np.meshgrid(
                *[(np.arange(m) - m // 2) % n for m, n in zip(k.shape, x.shape)], indexing="ij"
            )
            np.add.at(wrapped, tuple(grids), k)
            spectrum = np.fft.rfftn(x) * np.fft.rfftn(wrapped)
            out[...] = np.fft.irfftn(spectrum, s=x.shape)
            return
        full = scipy.signal.fftconvolve(x, k, mode="full") if x.size else x
        out[...] = full[tuple(slice(m // 2, m // 2 + n) for m, n in zip(k.shape, x.shape))]


class RateMatrixToSpaceCode(Processing):
    """cedar.dynamics.RateMatrixToSpaceCode: each entry of the ``bin map`` (1-D or 2-D) selects
    bin ``round((v - lower) / (upper - lower) * (bins - 1))`` along a new last dimension of
    ``bins`` samples, which gets the matching entry of ``values`` (1 without values); entries
    outside ``[lower, upper]`` select nothing."""

    input_slots = ("bin map", "values")
    required_slots = ("bin map",)
    shape_slot = None
    parameters = ("bins", "lower", "upper")

    def __init__(self, name: str, bins: int = 10, lower: float = 0.0, upper: float = 1.0) -> None:
        super().__init__(name)
        self.bins, self.lower, self.upper = int(bins), float(lower), float(upper)
        if self.bins < 1 or self.upper == self.lower:
            raise ParameterError(
                f"RateMatrixToSpaceCode '{name}': needs bins >= 1 and upper != lower"
            )

    def output_shape(self, shapes):
        bin_map = shapes["bin map"][0]
        if int(np.prod(bin_map)) == 1:
            bin_map = (1,)
        if len(bin_map) > 2:
            raise ShapeMismatchError(
                f"RateMatrixToSpaceCode '{self.name}': the bin map {bin_map} must be 1-D or 2-D"
            )
        if shapes["values"] and int(np.prod(shapes["values"][0])) != int(np.prod(bin_map)):
            raise ShapeMismatchError(
                f"RateMatrixToSpaceCode '{self.name}': values {shapes['values'][0]} and bin map "
                f"{bin_map} differ in shape"
            )
        return (*bin_map, self.bins)

    def input_shape_for(self, slot, output_shape):
        return tuple(output_shape[:-1]) if output_shape else None

    def compute(self, inputs, out, dt):
        bin_map = inputs["bin map"][0].reshape(out.shape[:-1])
        scaled = (bin_map - self.lower) / (self.upper - self.lower)
        inside = (scaled >= 0.0) & (scaled <= 1.0)
        index = np.floor(np.where(inside, scaled, 0.0) * (self.bins - 1) + 0.5).astype(np.intp)
        values = inputs["values"][0].reshape(bin_map.shape) if inputs["values"] else 1.0
        out.fill(0.0)
        np.put_along_axis(out, index[..., None], np.where(inside, values, 0.0)[..., None], -1)
