"""Dynamic neural fields and nodes."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .convolution import METHODS, normalise_borders
from .element import Element, normalise_sizes
from .errors import ParameterError
from .kernels import Kernel
from .sigmoids import AbsSigmoid, Sigmoid


class NeuralField(Element):
    """A dynamic neural field (``sizes=()`` for a node), integrated as in cedar:

    ``tau du/dt = -u + h + inputs + kernels * f(u) + global_inhibition * sum f(u)``, with
    Euler-Maruyama noise ``sqrt(dt)/tau * input_noise_gain * N(0, 1)``. Time in milliseconds.

    A node (0-D) takes its self-excitation from its kernels' centre values (cedar's behaviour);
    ``GaussKernel(amplitude, sigmas=())`` is a plain self-excitation of ``amplitude``.
    ``convolution`` picks the lateral method ('auto', 'dense', 'fft', 'direct', 'scalar').
    """

    kind = "field"
    has_state = True
    accepts_input = True
    input_slots = ("input",)
    parameters = (
        "sizes",
        "tau",
        "resting_level",
        "sigmoid",
        "lateral_kernels",
        "global_inhibition",
        "input_noise_gain",
        "border",
        "convolution",
    )

    def __init__(
        self,
        name: str,
        sizes: Sequence[int] = (),
        tau: float = 100.0,
        resting_level: float = -5.0,
        sigmoid: Sigmoid | None = None,
        lateral_kernels: Sequence[Kernel] | Kernel = (),
        global_inhibition: float = 0.0,
        input_noise_gain: float = 0.1,
        border: str | Sequence[str] = "zero",
        convolution: str = "auto",
    ) -> None:
        super().__init__(name)
        self.sizes = normalise_sizes(sizes, f"field '{name}'")
        self.tau = float(tau)
        self.resting_level = float(resting_level)
        self.sigmoid = AbsSigmoid(beta=100.0) if sigmoid is None else sigmoid
        if isinstance(lateral_kernels, Kernel):
            lateral_kernels = (lateral_kernels,)
        self.lateral_kernels = tuple(lateral_kernels)
        self.global_inhibition = float(global_inhibition)
        self.input_noise_gain = float(input_noise_gain)
        self.border = border
        self.convolution = convolution
        self.validate()
        object.__setattr__(self, "_activation", self.initial_activation())
        object.__setattr__(self, "_output", self.sigmoid(self._activation))

    @property
    def shape(self) -> tuple[int, ...]:
        return self.sizes

    def validate(self) -> None:
        owner = f"field '{self.name}'"
        self.sizes = (
            normalise_sizes(self.sizes, owner) if not isinstance(self.sizes, tuple) else self.sizes
        )
        if not self.tau > 0:
            raise ParameterError(
                f"{owner}: tau must be > 0 ms, got {self.tau}; cedar's default time scale is 100 ms"
            )
        if self.input_noise_gain < 0:
            raise ParameterError(
                f"{owner}: input_noise_gain must be >= 0, got {self.input_noise_gain}"
            )
        if not isinstance(self.sigmoid, Sigmoid):
            raise ParameterError(
                f"{owner}: sigmoid must be a Sigmoid (AbsSigmoid, ExpSigmoid, "
                f"HeavisideSigmoid), got {self.sigmoid!r}"
            )
        for k in self.lateral_kernels:
            if not isinstance(k, Kernel):
                raise ParameterError(f"{owner}: lateral_kernels must hold kernels, got {k!r}")
        if self.convolution not in METHODS:
            raise ParameterError(f"{owner}: convolution must be one of {METHODS}")
        try:
            self.borders()
        except ValueError as exc:
            raise ParameterError(str(exc)) from exc

    def borders(self) -> tuple[str, ...]:
        """The border type of each dimension."""
        return normalise_borders(self.border, len(self.sizes), f"field '{self.name}'")

    def initial_activation(self) -> np.ndarray:
        """The state a field starts from and returns to on reset: its resting level."""
        return np.full(self.sizes, self.resting_level, dtype=float)

    def nested_parts(self):
        return [self.sigmoid, *self.lateral_kernels]

    @property
    def activation(self) -> np.ndarray:
        """The current activation ``u`` (a live view; copy it to keep a snapshot)."""
        return self._activation

    @activation.setter
    def activation(self, value) -> None:
        value = np.asarray(value, dtype=float)
        if value.shape not in (self.sizes, ()):
            raise ParameterError(
                f"field '{self.name}': activation of shape {value.shape} does "
                f"not fit the field's shape {self.sizes}"
            )
        self._activation[...] = value
        self.sigmoid.apply(self._activation, out=self._output)

    @property
    def output(self) -> np.ndarray:
        """The sigmoided activation ``f(u)`` (a live view)."""
        return self._output
