"""Interaction kernels with cedar's exact discretisation.

A kernel is separable: one 1-D factor per dimension, the amplitude applied once. The factor of
dimension ``d`` has an anchor (its centre sample) at ``width // 2 + shift``; convolving with it
moves activation by ``+shift`` samples (true convolution, not correlation).

A 0-D kernel (no sigmas) is a scalar self-excitation of value ``amplitude``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .errors import ParameterError
from .parameters import Parametrised


def _as_tuple(values, name: str, owner: str) -> tuple[float, ...]:
    if values is None:
        return ()
    if np.isscalar(values):
        return (float(values),)
    try:
        return tuple(float(v) for v in values)
    except (TypeError, ValueError) as exc:
        raise ParameterError(
            f"{owner}: '{name}' must be a sequence of numbers, got {values!r}"
        ) from exc


class Kernel(Parametrised):
    """Base class of separable kernels: ``factors()`` and ``anchors()`` per dimension."""

    amplitude: float

    @property
    def dimensionality(self) -> int:
        raise NotImplementedError

    def factors(self) -> list[np.ndarray]:
        """One 1-D array per dimension; their outer product is the kernel (amplitude included)."""
        raise NotImplementedError

    def anchors(self) -> tuple[int, ...]:
        """Index of the centre sample of each factor."""
        raise NotImplementedError

    @property
    def sizes(self) -> tuple[int, ...]:
        """Number of samples of the kernel along each dimension."""
        return tuple(len(f) for f in self.factors())

    def dense(self) -> np.ndarray:
        """The full kernel array (outer product of the factors)."""
        factors = self.factors()
        if not factors:
            return np.array(self.amplitude, dtype=float)
        out = factors[0]
        for f in factors[1:]:
            out = np.multiply.outer(out, f)
        return out

    def centre_value(self) -> float:
        """The kernel's value at its anchor: what cedar uses when this kernel acts on a node."""
        factors, anchors = self.factors(), self.anchors()
        value = 1.0 if factors else float(self.amplitude)
        for f, a in zip(factors, anchors):
            value *= float(f[a]) if 0 <= a < len(f) else 0.0
        return value


class GaussKernel(Kernel):
    """A (normalised) Gaussian ``amplitude * prod_d g_d`` as in cedar's ``kernel::Gauss``.

    Width per dimension: ``ceil(limit * sigma)`` samples, made odd by adding one (so ``limit`` is
    the *full* width in units of sigma; cedar's default 5 spans about +-2.5 sigma). Each factor is
    normalised to unit sum when ``normalize`` is true. A sigma of 0 gives a single sample of 1.
    """

    parameters = ("amplitude", "sigmas", "normalize", "limit", "shifts")

    def __init__(
        self,
        amplitude: float = 1.0,
        sigmas: Sequence[float] | float = (3.0,),
        normalize: bool = True,
        limit: float = 5.0,
        shifts: Sequence[float] | None = None,
    ) -> None:
        self.amplitude = float(amplitude)
        self.sigmas = _as_tuple(sigmas, "sigmas", "GaussKernel")
        self.normalize = bool(normalize)
        self.limit = float(limit)
        self.shifts = _as_tuple(shifts, "shifts", "GaussKernel") or (0.0,) * len(self.sigmas)
        self.validate()

    def validate(self) -> None:
        """Raise :class:`ParameterError` for sigmas/shifts that do not fit together."""
        if len(self.shifts) != len(self.sigmas):
            raise ParameterError(
                f"GaussKernel: {len(self.sigmas)} sigmas but {len(self.shifts)} shifts; "
                "give one shift per dimension (or none)"
            )
        if any(s < 0 for s in self.sigmas):
            raise ParameterError(f"GaussKernel: sigmas must be >= 0, got {self.sigmas}")
        if self.limit <= 0:
            raise ParameterError(f"GaussKernel: limit must be > 0, got {self.limit}")

    @property
    def dimensionality(self) -> int:
        return len(self.sigmas)

    def widths(self) -> tuple[int, ...]:
        """cedar's width rule per dimension."""
        out = []
        for sigma in self.sigmas:
            if sigma == 0:
                out.append(1)
                continue
            width = int(math.ceil(self.limit * sigma))
            out.append(width + 1 if width % 2 == 0 else width)
        return tuple(out)

    def anchors(self) -> tuple[int, ...]:
        return tuple(w // 2 for w in self.widths())

    def factors(self) -> list[np.ndarray]:
        factors = []
        for dim, (sigma, width, shift) in enumerate(zip(self.sigmas, self.widths(), self.shifts)):
            if sigma == 0:
                g = np.ones(1)
            else:
                x = np.arange(width) - (width // 2 + shift)
                g = np.exp(-0.5 * x * x / (sigma * sigma))
            if self.normalize:
                g = g / g.sum()
            if dim == 0:
                g = g * self.amplitude
            factors.append(g)
        return factors


class BoxKernel(Kernel):
    """A box of ``amplitude`` over ``widths`` samples per dimension (cedar's ``kernel::Box``)."""

    parameters = ("amplitude", "widths")

    def __init__(self, amplitude: float = 1.0, widths: Sequence[int] | int = (5,)) -> None:
        self.amplitude = float(amplitude)
        self.widths = tuple(int(w) for w in _as_tuple(widths, "widths", "BoxKernel"))
        if any(w < 1 for w in self.widths):
            raise ParameterError(f"BoxKernel: widths must be >= 1, got {self.widths}")

    @property
    def dimensionality(self) -> int:
        return len(self.widths)

    def anchors(self) -> tuple[int, ...]:
        return tuple(w // 2 for w in self.widths)

    def factors(self) -> list[np.ndarray]:
        factors = [np.ones(w) for w in self.widths]
        if factors:
            factors[0] = factors[0] * self.amplitude
        return factors
