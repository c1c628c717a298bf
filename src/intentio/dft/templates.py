"""Constant sources with cedar's definitions: BoxInput, ConstantInput (cedar's ConstMatrix and
ConstVector) and SpatialTemplate."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .element import normalise_sizes
from .errors import ParameterError
from .sources import Source


class BoxInput(Source):
    """cedar's BoxInput: ``amplitude`` on ``left[d] <= i < left[d] + widths[d]`` (clipped to
    the field; a left bound past the end puts a one-sample box on the last sample, as cedar
    does), ``reference`` elsewhere."""

    parameters = ("sizes", "amplitude", "widths", "left", "reference")

    def __init__(
        self,
        name: str,
        sizes: Sequence[int],
        amplitude: float = 1.0,
        widths: Sequence[int] = (10,),
        left: Sequence[int] = (0,),
        reference: float = 0.0,
    ) -> None:
        super().__init__(name)
        self.sizes = normalise_sizes(sizes, f"BoxInput '{name}'")
        self.amplitude, self.reference = float(amplitude), float(reference)
        self.widths = tuple(int(w) for w in widths)
        self.left = tuple(int(v) for v in left)
        if len(self.widths) < len(self.sizes) or len(self.left) < len(self.sizes):
            raise ParameterError(
                f"BoxInput '{name}': give one width and one left bound per dimension"
            )

    @property
    def shape(self) -> tuple[int, ...]:
        return self.sizes

    def value_at(self, time: float) -> np.ndarray:
        value = np.full(self.sizes, self.reference)
        index = []
        for n, w, left in zip(self.sizes, self.widths, self.left):
            if left >= n:
                left, w = n - 1, 1
            index.append(slice(left, min(left + w, n)))
        value[tuple(index)] = self.amplitude
        return value


class ConstantInput(Source):
    """A fixed array: cedar's ConstMatrix (``value`` everywhere) and ConstVector (its
    ``entries``)."""

    parameters = ("sizes", "values")

    def __init__(self, name: str, values) -> None:
        super().__init__(name)
        array = np.array(values, dtype=float)
        self.sizes = tuple(array.shape)
        self.values = tuple(float(v) for v in array.ravel())  # plain data: comparable, hashable

    @property
    def shape(self) -> tuple[int, ...]:
        return self.sizes

    def value_at(self, time: float) -> np.ndarray:
        return np.array(self.values).reshape(self.sizes)


class UniformInput(ConstantInput):
    """``value`` everywhere over ``sizes`` (cedar's ConstMatrix)."""

    parameters = ("sizes", "value")

    def __init__(self, name: str, sizes: Sequence[int], value: float = 1.0) -> None:
        sizes = normalise_sizes(sizes, f"UniformInput '{name}'")
        super().__init__(name, np.full(sizes, float(value)))
        self.value = float(value)

    def value_at(self, time: float) -> np.ndarray:
        return np.full(self.sizes, self.value)


class SpatialTemplate(Source):
    """cedar's SpatialTemplate: a Gaussian in log-polar coordinates about the centre of a
    ``size_x x size_y`` grid, ``exp(-(th - mu_th)^2 / (2 sigma_th^2) - (ln r - mu_r)^2 /
    (2 sigma_r^2))`` with ``th`` the angle (wrapped into ``mu_th +- pi``) and ``r`` the
    distance from the centre in samples; 0 at the centre."""

    parameters = ("size_x", "size_y", "mu_th", "sigma_th", "mu_r", "sigma_r")

    def __init__(
        self,
        name: str,
        size_x: int = 50,
        size_y: int = 50,
        mu_th: float = 0.0,
        sigma_th: float = 0.25,
        mu_r: float = 15.0,
        sigma_r: float = 100.0,
    ) -> None:
        super().__init__(name)
        self.size_x, self.size_y = int(size_x), int(size_y)
        self.mu_th, self.sigma_th = float(mu_th), float(sigma_th)
        self.mu_r, self.sigma_r = float(mu_r), float(sigma_r)

    @property
    def shape(self) -> tuple[int, ...]:
        return (self.size_x, self.size_y)

    def value_at(self, time: float) -> np.ndarray:
        x = np.arange(self.size_x)[:, None] - (self.size_x - 1) / 2.0
        y = np.arange(self.size_y)[None, :] - (self.size_y - 1) / 2.0
        th = np.arctan2(y, x)
        th = self.mu_th - math.pi + np.mod(th - self.mu_th - math.pi, 2 * math.pi)
        with np.errstate(divide="ignore"):
            r = np.log(np.hypot(x, y))
        value = np.exp(
            -0.5 * (th - self.mu_th) ** 2 / self.sigma_th**2
            - 0.5 * (r - self.mu_r) ** 2 / self.sigma_r**2
        )
        value[(np.abs(x) < 1e-12) & (np.abs(y) < 1e-12)] = 0.0
        return value
