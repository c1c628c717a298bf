"""Processing elements with cedar's semantics (each docstring names the cedar step).

All of them compute their output from the inputs of the current step only (cedar's space and
rate codes are in :mod:`intentio.dft.space_codes`).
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
    product of its operands; 0-D operands are scalar factors. With ``operands=0`` every
    connection to the slot ``operands`` is one factor; with ``operands=n`` the factors are
    the slots ``operand 0`` ... ``operand n-1``, each the sum of what it receives (a cedar
    operand that comes from a step several paths feed, such as a Sum)."""

    parameters = ("operands",)

    def __init__(self, name: str, operands: int = 0) -> None:
        super().__init__(name)
        if int(operands) != operands or operands < 0:
            raise ParameterError(f"Product '{name}': operands must be a count >= 0")
        self.operands = int(operands)

    @property
    def input_slots(self) -> tuple[str, ...]:  # type: ignore[override]
        if not self.operands:
            return ("operands",)
        return tuple(f"operand {i}" for i in range(self.operands))

    @property
    def separate_slots(self) -> tuple[str, ...]:  # type: ignore[override]
        return () if self.operands else ("operands",)

    @property
    def required_slots(self) -> tuple[str, ...]:  # type: ignore[override]
        return self.input_slots

    def input_shape_for(self, slot, output_shape):
        return tuple(output_shape) if slot in self.input_slots else None

    def _factors(self, by_slot):
        if not self.operands:
            return list(by_slot["operands"])
        return [x for slot in self.input_slots for x in by_slot[slot][:1]]

    def output_shape(self, shapes):
        factors = self._factors(shapes)
        arrays = [s for s in factors if not _scalar(s)]
        if len(set(arrays)) > 1:
            raise ShapeMismatchError(
                f"Product '{self.name}': operands of shapes {sorted(set(arrays))}; multiply "
                "arrays of one shape (and any number of nodes)"
            )
        return arrays[0] if arrays else (factors[0] if factors else ())

    def compute(self, inputs: Inputs, out: np.ndarray, dt: float) -> None:
        out.fill(1.0)
        for x in self._factors(inputs):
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


class IterativeBoost(Processing):
    """The IterativeBoost plugin step (rouzinho/IterativeBoost): a 0-D boost that grows by
    ``step`` each step while ``ready`` is above 0.8 and ``peak stop`` is not, up to ``limit``,
    and drops to 0 when ``ready`` falls to 0.8 or below."""

    input_slots = ("peak stop", "ready")
    required_slots = ("ready",)
    shape_slot = None
    parameters = ("step", "limit")
    ON = 0.8  # the plugin's fixed threshold on both inputs

    def __init__(self, name: str, step: float = 0.005, limit: float = 1.0) -> None:
        super().__init__(name)
        self.step, self.limit = float(step), float(limit)
        self._boost = 0.0

    def output_shape(self, shapes):
        return ()

    def reset(self) -> None:
        self._boost = 0.0

    def compute(self, inputs, out, dt):
        ready = float(inputs["ready"][0].reshape(-1)[0]) > self.ON
        stop = bool(inputs["peak stop"]) and float(inputs["peak stop"][0].reshape(-1)[0]) > self.ON
        if not ready:
            self._boost = 0.0
        elif not stop:
            self._boost = min(self._boost + self.step, self.limit)
        out[...] = self._boost
