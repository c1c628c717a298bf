"""cedar's conversions between space codes (activation over a dimension) and rate codes
(values): RateToSpaceCode, SpaceToRateCode (which relaxes with its own time scale) and
RateMatrixToSpaceCode."""

from __future__ import annotations

import math

import numpy as np

from .errors import ParameterError, ShapeMismatchError
from .processing import Processing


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
