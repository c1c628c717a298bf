"""The reference (numpy) stepper: the compiled form of an architecture.

Compiling groups fields of equal shape, sigmoid type and lateral kernels into stacks, so one
numpy call updates all of them; per-field parameters (tau, resting level, noise, global
inhibition, sigmoid beta/threshold, node self-excitation) become arrays along the stack axis.
Every buffer is allocated here; the step loop only writes into them (the FFT path excepted,
where scipy allocates its spectra). Elements' ``activation``/``output`` become views into the
stacks, so what the user reads is always the live state.

One step, synchronously: sources refresh, every connection reads outputs of step t into the
targets' input sums, then every field and trace moves to t + dt and recomputes its output.
"""

from __future__ import annotations

import math
from collections import defaultdict
from typing import TYPE_CHECKING

import numpy as np

from .convolution import ConvolutionOperator
from .field import NeuralField
from .memory import Preshape
from .sigmoids import AbsSigmoid

if TYPE_CHECKING:
    from .architecture import Architecture


def _lateral_signature(field: NeuralField) -> tuple:
    if not field.sizes:  # nodes: self-excitation is a per-node scalar, any kernels can stack
        return ()
    return (
        field.borders(),
        field.convolution,
        tuple(
            (type(k).__name__, tuple(sorted(k.parameter_values().items())))
            for k in field.lateral_kernels
        ),
    )


def _group_key(field: NeuralField) -> tuple:
    return (
        field.sizes,
        type(field.sigmoid),
        _lateral_signature(field),
        field.input_noise_gain > 0,
        field.global_inhibition != 0,
    )


class FieldGroup:
    """A stack of fields that share shape, sigmoid type and lateral kernels."""

    def __init__(self, fields: list[NeuralField], dt: float, dtype) -> None:
        self.fields = fields
        first = fields[0]
        self.shape = first.sizes
        n = len(fields)
        stack = (n, *self.shape)
        per_field = (n,) + (1,) * len(self.shape)
        self.u = np.empty(stack, dtype=dtype)
        for k, f in enumerate(fields):
            previous = np.asarray(f._activation)
            self.u[k] = previous if previous.shape == self.shape else f.initial_activation()
        self.out = np.empty(stack, dtype=dtype)
        self.inp = np.zeros(stack, dtype=dtype)
        self.work = np.empty(stack, dtype=dtype)
        self.scratch = np.empty(stack, dtype=dtype)

        def column(values):
            return np.asarray(values, dtype=dtype).reshape(per_field)

        tau = np.array([f.tau for f in fields])
        self.rate = column(dt / tau)
        self.resting = column([f.resting_level for f in fields])
        q = np.array([f.input_noise_gain for f in fields])
        self.noise_scale = column(math.sqrt(dt) / tau * q)
        self.noise = np.empty(stack, dtype=dtype) if np.any(q > 0) else None
        glob = np.array([f.global_inhibition for f in fields])
        self.global_inhibition = column(glob) if np.any(glob != 0) else None
        self.sum_axes = tuple(range(1, len(self.shape) + 1))
        self.global_sum = np.empty(per_field, dtype=dtype)
        self.sigmoid = first.sigmoid
        self.beta = column([f.sigmoid.beta for f in fields])
        self.threshold = column([f.sigmoid.threshold for f in fields])
        self.operator = None
        self.self_excitation = None
        if not self.shape:
            excitation = np.array(
                [sum(k.centre_value() for k in f.lateral_kernels) for f in fields]
            )
            if np.any(excitation != 0):
                self.self_excitation = column(excitation)
        elif first.lateral_kernels:
            self.operator = ConvolutionOperator(
                self.shape,
                first.lateral_kernels,
                first.borders(),
                first.convolution,
                owner=f"field '{first.name}'",
                dtype=dtype,
            )
        self._compute_output()
        for k, f in enumerate(fields):
            object.__setattr__(f, "_activation", self.u[k, ...])
            object.__setattr__(f, "_output", self.out[k, ...])

    def _compute_output(self) -> None:
        scratch = self.scratch if isinstance(self.sigmoid, AbsSigmoid) else None
        self.sigmoid.apply(
            self.u, out=self.out, beta=self.beta, threshold=self.threshold, scratch=scratch
        )

    def update(self, rng: np.random.Generator) -> None:
        """Move every field of the stack from t to t + dt (``inp`` holds the summed inputs)."""
        inp, out, work = self.inp, self.out, self.work
        if self.operator is not None:
            self.operator.apply(out, work)
            inp += work
        elif self.self_excitation is not None:
            np.multiply(out, self.self_excitation, out=work)
            inp += work
        if self.global_inhibition is not None:
            if self.sum_axes:
                np.sum(out, axis=self.sum_axes, keepdims=True, out=self.global_sum)
                self.global_sum *= self.global_inhibition
                inp += self.global_sum
            else:
                inp += out * self.global_inhibition
        inp -= self.u
        inp += self.resting
        inp *= self.rate
        self.u += inp
        if self.noise is not None:
            rng.standard_normal(out=self.noise, dtype=self.noise.dtype)
            self.noise *= self.noise_scale
            self.u += self.noise
        self._compute_output()


class TraceUpdate:
    """The cedar Preshape rule for one memory trace."""

    def __init__(self, trace: Preshape, dt: float, dtype) -> None:
        self.trace = trace
        previous = np.asarray(trace._activation)
        self.p = np.array(
            previous if previous.shape == trace.sizes else trace.initial_activation(), dtype=dtype
        )
        self.inp = np.zeros(trace.sizes, dtype=dtype)
        self.on = np.empty(trace.sizes, dtype=dtype)
        self.scratch = np.empty(trace.sizes, dtype=dtype)
        self.build = dt / trace.tau_build
        self.decay = dt / trace.tau_decay
        self.sigmoid = AbsSigmoid(beta=trace.beta, threshold=trace.threshold)
        object.__setattr__(trace, "_activation", self.p)

    def update(self) -> None:
        """``P += dt/tau_build (I - P) s(I) - dt/tau_decay P (1 - s(I))``."""
        p, on = self.p, self.on
        self.sigmoid.apply(self.inp, out=on, scratch=self.scratch)
        growth = (self.inp - p) * on * self.build
        fading = p * (1.0 - on) * self.decay
        p += growth
        p -= fading


class NumpyStepper:
    """Executes an architecture step by step with numpy (the reference backend)."""

    def __init__(self, architecture: Architecture) -> None:
        self.architecture = architecture
        dt, dtype = architecture.dt, architecture.dtype
        elements = list(architecture.elements.values())
        by_key: dict[tuple, list[NeuralField]] = defaultdict(list)
        for element in elements:
            if isinstance(element, NeuralField):
                by_key[_group_key(element)].append(element)
        self.groups = [FieldGroup(fields, dt, dtype) for fields in by_key.values()]
        self.traces = [TraceUpdate(e, dt, dtype) for e in elements if isinstance(e, Preshape)]
        self.input_of: dict[str, np.ndarray] = {}
        for group in self.groups:
            for k, f in enumerate(group.fields):
                self.input_of[f.name] = group.inp[k, ...]
        for t in self.traces:
            self.input_of[t.trace.name] = t.inp
        sources = [e for e in elements if e.kind == "source"]
        for s in sources:
            s.prepare(architecture.time)
        self.timed_sources = [s for s in sources if s.time_dependent]
        self.plans = []
        for c in architecture.connections:
            shape = c.source.shape
            chain = []
            for coupling in c.couplings:
                chain.append(coupling.build(shape, architecture, dtype))
                shape = tuple(coupling.resolve_shape(shape, architecture))
            self.plans.append((c.source.output, tuple(chain), self.input_of[c.target.name]))
        self.inputs = [g.inp for g in self.groups] + [t.inp for t in self.traces]

    def run(self, steps: int) -> None:
        """Advance the architecture by ``steps`` Euler steps."""
        arch = self.architecture
        rng = arch.rng
        recorders = arch._recorders
        for recorder in recorders:
            recorder.begin()
        groups, traces, plans, inputs = self.groups, self.traces, self.plans, self.inputs
        timed = self.timed_sources
        for _ in range(steps):
            now = arch.time
            for source in timed:
                source.refresh(now)
            for buffer in inputs:
                buffer.fill(0.0)
            for source, chain, target in plans:
                x = source
                for apply in chain:
                    x = apply(x)
                np.add(target, x, out=target)
            for group in groups:
                group.update(rng)
            for trace in traces:
                trace.update()
            arch.step_count += 1
            for recorder in recorders:
                recorder.after_step()
