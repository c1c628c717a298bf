"""Input sources: elements without dynamics whose output is set by parameters or by the host."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .element import Element, normalise_sizes
from .errors import ParameterError


class Source(Element):
    """Base class of sources. ``value_at(time)`` gives the output at a time in ms."""

    kind = "source"
    time_dependent = False  # True when the output must be refreshed every step

    def __init__(self, name: str) -> None:
        super().__init__(name)
        object.__setattr__(self, "_output", None)

    @property
    def output(self) -> np.ndarray:
        if self._output is None:
            object.__setattr__(self, "_output", np.array(self.value_at(0.0), dtype=float))
        return self._output

    def value_at(self, time: float) -> np.ndarray:
        """The output at ``time`` (ms)."""
        raise NotImplementedError

    def refresh(self, time: float) -> None:
        """Write the output for ``time`` into the output buffer."""
        self.output[...] = self.value_at(time)

    def prepare(self, time: float) -> None:
        """(Re)build the output buffer from the current parameters (at compile time)."""
        object.__setattr__(self, "_output", np.array(self.value_at(time), dtype=float))


def _broadcast(values, count: int, name: str, owner: str) -> tuple[float, ...]:
    if np.isscalar(values):
        return (float(values),) * count
    values = tuple(float(v) for v in values)
    if len(values) != count:
        raise ParameterError(
            f"{owner}: {name} has {len(values)} entries for {count} dimensions; "
            "give one per dimension"
        )
    return values


class GaussInput(Source):
    """An unnormalised Gaussian ``amplitude * exp(-d^2 / (2 sigma^2))`` (cedar's GaussInput).

    ``centers`` are sample indices (0-based); ``cyclic`` measures distance around the border.
    """

    parameters = ("sizes", "amplitude", "centers", "sigmas", "cyclic")

    def __init__(
        self,
        name: str,
        sizes: Sequence[int],
        amplitude: float = 1.0,
        centers: Sequence[float] | float = 0.0,
        sigmas: Sequence[float] | float = 3.0,
        cyclic: bool = False,
    ) -> None:
        super().__init__(name)
        self.sizes = normalise_sizes(sizes, f"GaussInput '{name}'")
        self.amplitude = float(amplitude)
        self.centers = centers
        self.sigmas = sigmas
        self.cyclic = bool(cyclic)
        self.validate()

    @property
    def shape(self) -> tuple[int, ...]:
        return self.sizes

    def validate(self) -> None:
        owner = f"GaussInput '{self.name}'"
        self.centers = _broadcast(self.centers, len(self.sizes), "centers", owner)
        self.sigmas = _broadcast(self.sigmas, len(self.sizes), "sigmas", owner)
        if any(s <= 0 for s in self.sigmas):
            raise ParameterError(f"{owner}: sigmas must be > 0, got {self.sigmas}")

    def value_at(self, time: float) -> np.ndarray:
        value = np.array(self.amplitude, dtype=float)
        for d, (n, c, s) in enumerate(zip(self.sizes, self.centers, self.sigmas)):
            x = np.arange(n, dtype=float) - c
            if self.cyclic:
                x = np.mod(x + n / 2.0, n) - n / 2.0
            g = np.exp(-0.5 * x * x / (s * s))
            value = value[..., None] * g.reshape((1,) * d + (n,))
        return value.reshape(self.sizes)


class Boost(Source):
    """A homogeneous input of ``strength`` while ``active`` (cedar's Boost); 0-D, so it is
    added everywhere in the target."""

    parameters = ("strength", "active")

    def __init__(self, name: str, strength: float = 1.0, active: bool = True) -> None:
        super().__init__(name)
        self.strength = float(strength)
        self.active = bool(active)

    @property
    def shape(self) -> tuple[int, ...]:
        return ()

    def value_at(self, time: float) -> np.ndarray:
        return np.array(self.strength if self.active else 0.0)


class TimedBoost(Source):
    """A homogeneous ``strength`` during ``start <= t < end`` (ms); 0-D, added everywhere."""

    parameters = ("strength", "start", "end")
    unbounded = ("start", "end")  # a boost may have been on forever, or never end
    time_dependent = True

    def __init__(
        self, name: str, strength: float = 1.0, start: float = 0.0, end: float = float("inf")
    ) -> None:
        super().__init__(name)
        self.strength = float(strength)
        self.start = float(start)
        self.end = float(end)
        if self.end < self.start:
            raise ParameterError(f"TimedBoost '{name}': end ({end}) is before start ({start})")

    @property
    def shape(self) -> tuple[int, ...]:
        return ()

    def value_at(self, time: float) -> np.ndarray:
        return np.array(self.strength if self.start <= time < self.end else 0.0)


class ExternalInput(Source):
    """An array that the host program sets (``element.value = array``), e.g. from a camera.

    The value is copied into a fixed buffer, so the host may reuse its own array.
    """

    parameters = ("sizes",)

    def __init__(self, name: str, sizes: Sequence[int] = ()) -> None:
        super().__init__(name)
        self.sizes = normalise_sizes(sizes, f"ExternalInput '{name}'")
        object.__setattr__(self, "_output", np.zeros(self.sizes))

    @property
    def shape(self) -> tuple[int, ...]:
        return self.sizes

    @property
    def output(self) -> np.ndarray:
        if self._output.shape != self.sizes:
            object.__setattr__(self, "_output", np.zeros(self.sizes))
        return self._output

    @property
    def value(self) -> np.ndarray:
        """The current value (a live view)."""
        return self.output

    @value.setter
    def value(self, array) -> None:
        array = np.asarray(array, dtype=float)
        if array.shape not in (self.sizes, ()):
            raise ParameterError(
                f"ExternalInput '{self.name}': value of shape {array.shape} "
                f"does not fit its sizes {self.sizes}"
            )
        self.output[...] = array

    def value_at(self, time: float) -> np.ndarray:
        return self.output

    def refresh(self, time: float) -> None:  # the host writes the buffer directly
        pass

    def prepare(self, time: float) -> None:
        self.output  # noqa: B018 - makes sure the buffer has the current sizes
