"""Output nonlinearities f(u), with cedar's definitions.

Each sigmoid writes into a preallocated ``out`` array; ``beta`` and ``threshold`` may be arrays
that broadcast against ``u`` (the stepper stacks many fields with different parameters).
"""

from __future__ import annotations

import numpy as np
from scipy.special import expit

from .parameters import Parametrised


class Sigmoid(Parametrised):
    """Base class: ``f(u)`` with a steepness ``beta`` and a ``threshold``."""

    parameters = ("beta", "threshold")
    cedar_name = ""
    cedar_keys = ("beta", "threshold")  # the names of beta and threshold in cedar files

    def __init__(self, beta: float = 100.0, threshold: float = 0.0) -> None:
        self.beta = float(beta)
        self.threshold = float(threshold)

    def apply(
        self,
        u: np.ndarray,
        out: np.ndarray | None = None,
        beta=None,
        threshold=None,
        scratch: np.ndarray | None = None,
    ) -> np.ndarray:
        """Evaluate ``f(u)`` into ``out`` (allocated if None)."""
        raise NotImplementedError

    def __call__(self, u: np.ndarray) -> np.ndarray:
        return self.apply(np.asarray(u, dtype=float))

    def __eq__(self, other: object) -> bool:
        return type(self) is type(other) and self.parameter_values() == other.parameter_values()

    def __hash__(self) -> int:
        return hash((type(self).__name__, self.beta, self.threshold))


class AbsSigmoid(Sigmoid):
    """cedar's default: ``f(u) = 0.5 (1 + beta (u - theta) / (1 + beta |u - theta|))``.

    Its tails are algebraic: ``f(-5) ~ 1e-3`` at beta 100, so sums over large resting fields are
    not zero. Gate read-outs accordingly.
    """

    cedar_name = "cedar.aux.math.AbsSigmoid"

    def apply(self, u, out=None, beta=None, threshold=None, scratch=None):
        beta = self.beta if beta is None else beta
        threshold = self.threshold if threshold is None else threshold
        if out is None:
            out = np.empty_like(u)
        if scratch is None:
            scratch = np.empty_like(u)
        # 0.5 (1 + b x / (1 + b |x|)) = 0.5 + 0.5 x / (1/b + |x|): one operation fewer
        if isinstance(threshold, float) and threshold == 0.0:
            x = u
        else:
            x = np.subtract(u, threshold, out=out)
        np.abs(x, out=scratch)
        scratch += 1.0 / beta
        np.divide(x, scratch, out=out)
        out *= 0.5
        out += 0.5
        return out


class ExpSigmoid(Sigmoid):
    """The logistic function ``1 / (1 + exp(-beta (u - theta)))`` (cosivina's sigmoid)."""

    cedar_name = "cedar.aux.math.ExpSigmoid"

    def apply(self, u, out=None, beta=None, threshold=None, scratch=None):
        beta = self.beta if beta is None else beta
        threshold = self.threshold if threshold is None else threshold
        if out is None:
            out = np.empty_like(u)
        np.subtract(u, threshold, out=out)
        np.multiply(out, beta, out=out)
        expit(out, out=out)
        return out


class HeavisideSigmoid(Sigmoid):
    """A step: ``f(u) = 1`` where ``u > threshold`` (strictly), else 0. ``beta`` is unused."""

    cedar_name = "cedar.aux.math.HeavisideSigmoid"

    def apply(self, u, out=None, beta=None, threshold=None, scratch=None):
        threshold = self.threshold if threshold is None else threshold
        if out is None:
            out = np.empty_like(u)
        np.greater(u, threshold, out=out)
        return out


class SemiLinearSigmoid(Sigmoid):
    """cedar's SemiLinearTransferFunction on arrays: ``theta + beta u`` where ``u >= theta``,
    else ``theta`` (its matrix code scales ``u``, not ``u - theta``; defaults theta 0, beta 1).
    """

    cedar_name = "cedar.aux.math.SemiLinearTransferFunction"
    cedar_aliases = ("cedar.aux.math.SemiLinearSigmoid",)

    def __init__(self, beta: float = 1.0, threshold: float = 0.0) -> None:
        super().__init__(beta, threshold)

    def apply(self, u, out=None, beta=None, threshold=None, scratch=None):
        beta = self.beta if beta is None else beta
        threshold = self.threshold if threshold is None else threshold
        if out is None:
            out = np.empty_like(u)
        below = u < threshold
        np.multiply(u, beta, out=out)
        out += threshold
        np.copyto(out, np.broadcast_to(threshold, out.shape), where=below)
        return out


class LinearSigmoid(Sigmoid):
    """cedar's LinearTransferFunction: ``factor * u + offset`` (stored as ``beta`` and
    ``threshold``; cedar's defaults 1 and 0)."""

    cedar_name = "cedar.aux.math.LinearTransferFunction"
    cedar_keys = ("factor", "offset")

    def __init__(self, beta: float = 1.0, threshold: float = 0.0) -> None:
        super().__init__(beta, threshold)

    def apply(self, u, out=None, beta=None, threshold=None, scratch=None):
        beta = self.beta if beta is None else beta
        threshold = self.threshold if threshold is None else threshold
        if out is None:
            out = np.empty_like(u)
        np.multiply(u, beta, out=out)
        out += threshold
        return out
