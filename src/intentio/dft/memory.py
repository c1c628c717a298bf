"""Memory traces (cedar's Preshape)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .element import Element, normalise_sizes
from .errors import ParameterError


class Preshape(Element):
    """A memory trace ``P`` that builds up where its input is on and decays elsewhere:

    ``P += dt/tau_build (-P + I) s(I) - dt/tau_decay P (1 - s(I))``, where ``I`` is the summed
    input and ``s`` an AbsSigmoid(threshold, beta) (cedar: 0.5, 1000). The output is ``P``.

    Inputs connected to the ``"peak detector"`` slot (0-D) multiply the whole update, so the
    trace only learns while that signal is on (cedar's peak-detector gate).
    """

    kind = "preshape"
    has_state = True
    accepts_input = True
    input_slots = ("input", "peak detector")
    parameters = ("sizes", "tau_build", "tau_decay", "threshold", "beta")

    def __init__(
        self,
        name: str,
        sizes: Sequence[int] = (),
        tau_build: float = 100.0,
        tau_decay: float = 1000.0,
        threshold: float = 0.5,
        beta: float = 1000.0,
    ) -> None:
        super().__init__(name)
        self.sizes = normalise_sizes(sizes, f"Preshape '{name}'")
        self.tau_build = float(tau_build)
        self.tau_decay = float(tau_decay)
        self.threshold = float(threshold)
        self.beta = float(beta)
        self.validate()
        object.__setattr__(self, "_activation", self.initial_activation())

    @property
    def shape(self) -> tuple[int, ...]:
        return self.sizes

    def validate(self) -> None:
        for name in ("tau_build", "tau_decay"):
            if not getattr(self, name) > 0:
                raise ParameterError(
                    f"Preshape '{self.name}': {name} must be > 0 ms, got {getattr(self, name)}"
                )

    def initial_activation(self) -> np.ndarray:
        """An empty trace."""
        return np.zeros(self.sizes)

    @property
    def activation(self) -> np.ndarray:
        """The trace ``P`` (a live view)."""
        return self._activation

    @activation.setter
    def activation(self, value) -> None:
        self._activation[...] = np.asarray(value, dtype=float)

    @property
    def output(self) -> np.ndarray:
        return self._activation
