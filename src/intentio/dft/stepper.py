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
from .couplings import StaticGain, WeightMatrix, to_scalar_target
from .field import NeuralField
from .memory import Preshape
from .processing import Processing, ProcessingPlan, processing_order
from .sigmoids import AbsSigmoid
from .sources import ExternalInput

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
    """A stack of fields that share shape, sigmoid type and lateral kernels.

    Per-field parameters that are equal across the stack are kept as Python floats (numpy
    broadcasts a scalar faster than a column); the others become columns along axis 0.
    """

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

        def per_field_value(values):
            values = np.asarray(values, dtype=float)
            if np.all(values == values[0]):
                return float(values[0])
            return values.astype(dtype).reshape(per_field)

        tau = np.array([f.tau for f in fields])
        self.rate = per_field_value(dt / tau)
        self.resting = per_field_value([f.resting_level for f in fields])
        self.constant = self.resting  # becomes an array when constant inputs are added
        q = np.array([f.input_noise_gain for f in fields])
        self.noise_scale = per_field_value(math.sqrt(dt) / tau * q)
        self.noisy = bool(np.any(q > 0))
        self.noise: np.ndarray | None = None  # a view into the stepper's noise buffer
        glob = np.array([f.global_inhibition for f in fields])
        self.global_inhibition = per_field_value(glob) if np.any(glob != 0) else None
        self.sum_axes = tuple(range(1, len(self.shape) + 1))
        self.global_sum = np.empty(per_field, dtype=dtype)
        self.sigmoid = first.sigmoid
        self.beta = per_field_value([f.sigmoid.beta for f in fields])
        self.threshold = per_field_value([f.sigmoid.threshold for f in fields])
        self.operator = None
        self.self_excitation = None
        if not self.shape:
            excitation = [sum(k.centre_value() for k in f.lateral_kernels) for f in fields]
            if np.any(np.asarray(excitation) != 0):
                self.self_excitation = per_field_value(excitation)
        elif first.lateral_kernels:
            self.operator = ConvolutionOperator(
                self.shape,
                first.lateral_kernels,
                first.borders(),
                first.convolution,
                owner=f"field '{first.name}'",
                dtype=dtype,
            )
            if self.operator.method == "dense" and isinstance(self.global_inhibition, float):
                # sum f(u) times c_glob is one more constant matrix entry: fold it in
                self.operator.matrix_t += self.global_inhibition
                self.global_inhibition = None
        self._compute_output()
        for k, f in enumerate(fields):
            object.__setattr__(f, "_activation", self.u[k, ...])
            object.__setattr__(f, "_output", self.out[k, ...])

    def _compute_output(self) -> None:
        scratch = self.scratch if isinstance(self.sigmoid, AbsSigmoid) else None
        self.sigmoid.apply(
            self.u, out=self.out, beta=self.beta, threshold=self.threshold, scratch=scratch
        )

    def absorb_self_connection(self, matrix: np.ndarray) -> bool:
        """Fold a linear connection of a lone 1-D field onto itself (``matrix @ f(u)``) into
        the lateral matrix, so a winner-take-all node array costs one matmul per step.
        Returns False when this group cannot absorb it."""
        if len(self.fields) != 1 or len(self.shape) != 1:
            return False
        if self.operator is not None and self.operator.method == "dense":
            self.operator.matrix_t += matrix.T
            return True
        if self.operator is not None and self.operator.method != "scalar":
            return False
        n = self.shape[0]
        scale = self.operator.scale if self.operator is not None else 0.0
        total = scale * np.eye(n) + matrix
        if isinstance(self.global_inhibition, float):
            total += self.global_inhibition
            self.global_inhibition = None
        self.operator = _DenseLateral(np.ascontiguousarray(total.T, dtype=self.u.dtype))
        return True

    def add_constant_input(self, index: int, value: np.ndarray) -> None:
        """Add a never-changing input (a constant source through pure couplings) to field
        ``index``; it is summed once here instead of every step."""
        if not isinstance(self.constant, np.ndarray) or self.constant.shape != self.u.shape:
            self.constant = np.broadcast_to(self.constant, self.u.shape).astype(self.u.dtype)
        self.constant[index] += value

    def begin(self) -> None:
        """Start the input sum of this step: lateral interaction of f(u(t)) plus the resting
        level and all constant inputs."""
        if self.operator is not None:
            self.operator.apply(self.out, self.inp)
            self.inp += self.constant
        elif self.self_excitation is not None:
            np.multiply(self.out, self.self_excitation, out=self.inp)
            self.inp += self.constant
        else:
            np.copyto(self.inp, self.constant)

    def update(self) -> None:
        """Move every field of the stack from t to t + dt (``inp`` holds the summed inputs)."""
        inp, out, u = self.inp, self.out, self.u
        if self.global_inhibition is not None:
            if self.sum_axes:
                np.sum(out, axis=self.sum_axes, keepdims=True, out=self.global_sum)
                self.global_sum *= self.global_inhibition
                inp += self.global_sum
            else:
                np.multiply(out, self.global_inhibition, out=self.work)
                inp += self.work
        inp -= u
        inp *= self.rate
        u += inp
        if self.noise is not None:
            self.noise *= self.noise_scale
            u += self.noise
        self._compute_output()


class _DenseLateral:
    """A lateral interaction given directly as a matrix (see ``absorb_self_connection``)."""

    method = "dense"

    def __init__(self, matrix_t: np.ndarray) -> None:
        self.matrix_t = matrix_t

    def apply(self, stack: np.ndarray, out: np.ndarray) -> np.ndarray:
        return np.matmul(stack, self.matrix_t, out=out)


ABSORBED_MAX_SIZE = 4096  # a 1-D field's self-connection folded into a dense lateral matrix


def _self_connection_matrix(connection) -> np.ndarray | None:
    """The matrix of a 1-D field-to-itself connection made only of gains and square weights
    (only those can be absorbed into a lateral matrix; a 3-D index memory of 36,000 samples
    once had a 9.7 GiB identity built here for nothing)."""
    if connection.source is not connection.target or not isinstance(connection.source, NeuralField):
        return None
    if len(connection.source.sizes) != 1 or connection.source.sizes[0] > ABSORBED_MAX_SIZE:
        return None
    n = int(np.prod(connection.source.sizes))
    matrix = np.eye(n)
    for coupling in connection.couplings:
        if isinstance(coupling, StaticGain):
            matrix = coupling.gain * matrix
        elif isinstance(coupling, WeightMatrix) and coupling.matrix.shape == (n, n):
            matrix = coupling.matrix @ matrix
        else:
            return None
    return matrix


class TraceUpdate:
    """The cedar Preshape rule for one memory trace."""

    def __init__(self, trace: Preshape, dt: float, dtype) -> None:
        self.trace = trace
        previous = np.asarray(trace._activation)
        self.p = np.array(
            previous if previous.shape == trace.sizes else trace.initial_activation(), dtype=dtype
        )
        self.inp = np.zeros(trace.sizes, dtype=dtype)
        self.constant = np.zeros(trace.sizes, dtype=dtype)
        self.gate = np.ones((), dtype=dtype)
        self.gated = False
        self.on = np.empty(trace.sizes, dtype=dtype)
        self.scratch = np.empty(trace.sizes, dtype=dtype)
        self.change = np.empty(trace.sizes, dtype=dtype)
        self.fading = np.empty(trace.sizes, dtype=dtype)
        self.build = dt / trace.tau_build
        self.decay = dt / trace.tau_decay
        self.sigmoid = AbsSigmoid(beta=trace.beta, threshold=trace.threshold)
        object.__setattr__(trace, "_activation", self.p)

    def update(self) -> None:
        """``P += dt/tau_build (I - P) s(I) - dt/tau_decay P (1 - s(I))``."""
        p, on, change, fading = self.p, self.on, self.change, self.fading
        self.sigmoid.apply(self.inp, out=on, scratch=self.scratch)
        np.subtract(self.inp, p, out=change)
        change *= on
        change *= self.build
        np.subtract(1.0, on, out=fading)
        fading *= p
        fading *= self.decay
        change -= fading
        if self.gated:
            change *= self.gate
        p += change


def _is_constant(connection) -> bool:
    """True for a source whose output only changes with its parameters (which trigger a
    recompile) through couplings that read nothing else."""
    source = connection.source
    if source.kind != "source" or source.time_dependent or isinstance(source, ExternalInput):
        return False
    return not any(c.referenced_elements() for c in connection.couplings)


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
        # All noise of a step comes from one draw, laid out group after group: one call is
        # cheaper than one per group, and an accelerated backend can draw many steps at once
        # and still consume exactly the same numbers.
        noisy = [g for g in self.groups if g.noisy]
        self.noise = np.empty(sum(g.u.size for g in noisy))
        start = 0
        for g in noisy:
            g.noise = self.noise[start : start + g.u.size].reshape(g.u.shape)
            start += g.u.size
        self.traces = [TraceUpdate(e, dt, dtype) for e in elements if isinstance(e, Preshape)]
        self.input_of: dict[str, np.ndarray] = {}
        constant_sink = {}
        for group in self.groups:
            for k, f in enumerate(group.fields):
                self.input_of[f.name] = group.inp[k, ...]
                constant_sink[f.name] = (group, k)
        for t in self.traces:
            self.input_of[t.trace.name] = t.inp
            self.input_of[(t.trace.name, "peak detector")] = t.gate
            constant_sink[t.trace.name] = (t, None)
            t.gated = any(
                c.target is t.trace and c.slot == "peak detector" for c in architecture.connections
            )
        sources = [e for e in elements if e.kind == "source"]
        for s in sources:
            s.prepare(architecture.time)
        self.timed_sources = [s for s in sources if s.time_dependent]
        self.processing = [
            ProcessingPlan(step, architecture, dtype, dt) for step in processing_order(architecture)
        ]
        self.plans = []
        group_of = {f.name: g for g in self.groups for f in g.fields}
        for c in architecture.connections:
            if isinstance(c.target, Processing):
                continue  # gathered by its processing plan
            matrix = _self_connection_matrix(c) if c.read == "output" else None
            if matrix is not None and group_of[c.target.name].absorb_self_connection(matrix):
                continue
            shape = c.source.shape
            chain = []
            for coupling in c.couplings:
                chain.append(coupling.build(shape, architecture, dtype))
                shape = tuple(coupling.resolve_shape(shape, architecture))
            squeeze = to_scalar_target(shape, c.target.shape if c.slot == "input" else ())
            if squeeze is not None:
                chain.append(squeeze)
            source_array = c.source.activation if c.read == "activation" else c.source.output
            target_key = c.target.name if c.slot == "input" else (c.target.name, c.slot)
            if _is_constant(c) and c.slot == "input":
                x = c.source.output
                for apply in chain:
                    x = apply(x)
                sink, index = constant_sink[c.target.name]
                if index is None:
                    sink.constant += x
                else:
                    sink.add_constant_input(index, x)
            else:
                self.plans.append((source_array, tuple(chain), self.input_of[target_key]))
        self.trace_inputs = [(t.inp, t.constant) for t in self.traces]
        self.gates = [t.gate for t in self.traces if t.gated]

    def run(self, steps: int) -> None:
        """Advance the architecture by ``steps`` Euler steps."""
        arch = self.architecture
        noise_source = arch.noise
        recorders = arch._recorders
        for recorder in recorders:
            recorder.begin()
        groups, traces, plans, noise = self.groups, self.traces, self.plans, self.noise
        trace_inputs, timed, gates = self.trace_inputs, self.timed_sources, self.gates
        processing = self.processing
        for _ in range(steps):
            if timed:
                now = arch.time
                for source in timed:
                    source.refresh(now)
            for plan in processing:
                plan.run()
            for group in groups:
                group.begin()
            for buffer, constant in trace_inputs:
                np.copyto(buffer, constant)
            for gate in gates:
                gate.fill(0.0)
            for source, chain, target in plans:
                x = source
                for apply in chain:
                    x = apply(x)
                np.add(target, x, out=target)
            if noise.size:
                noise_source.fill(noise)
            for group in groups:
                group.update()
            for trace in traces:
                trace.update()
            arch.step_count += 1
            if recorders:
                for recorder in recorders:
                    recorder.after_step()
