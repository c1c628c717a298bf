"""The numba backend: the architecture compiled into a program for one cached interpreter.

``Architecture(backend="numba")`` (``pip install intentio[fast]``). Nodes, node arrays, 1-D
fields and every gain, projection, flip, weight matrix and multiplication run inside
:func:`~intentio.dft.numba_kernels.run_program`, many steps per call. Lateral interactions of
2-D/3-D (and FFT-sized 1-D) fields and the convolution couplings stay numpy code (BLAS and FFT
beat hand loops there); when an architecture has any, the interpreter runs one step per call
after them; a large such network shares each step between threads (the parts' input sums
and updates at once, then every output: the same ops in the same order per target, so the
same results bit for bit as on one thread). Noise rows come from the architecture's normal
stream in the same layout as the reference stepper, so both backends agree to rounding error.
"""

from __future__ import annotations

import math
from collections import defaultdict
from typing import TYPE_CHECKING

import numpy as np

from .couplings import (
    ComponentMultiply,
    Flip,
    Projection,
    StaticGain,
    WeightMatrix,
    to_scalar_target,
)
from .field import NeuralField
from .memory import Preshape
from .numba_layout import (
    interpreted_convolution,
    lateral_operator,
    noise_layout,
    reference_groups,
    runs_in_numpy,
    stacked_form,
)
from .numba_program import Block, Program, identity_order, previous_state, uniform_runs
from .partitions import coupled_parts, independent_parts, numpy_work
from .processing import Processing, ProcessingPlan, processing_order
from .sigmoids import (
    AbsSigmoid,
    ExpSigmoid,
    HeavisideSigmoid,
    LinearSigmoid,
    SemiLinearSigmoid,
)
from .sources import TimedBoost
from .stepper import _group_key, _is_constant
from .workers import usable_cores, wait_for_all, worker_pool

if TYPE_CHECKING:
    from .architecture import Architecture

# couplings the interpreter runs; any other (convolutions, resizing, slicing...) is numpy code
INTERPRETED = (StaticGain, Flip, WeightMatrix, ComponentMultiply, Projection)
BLOCK = 64  # at most this many steps' noise is drawn at once
NOISE_BLOCK_SAMPLES = 1 << 17  # samples per noise buffer (1 MB), at least one step's
PARTS_BLOCK_SAMPLES = 1 << 20  # the same with parts on threads (one buffer of up to 8 MB)


def numba_available() -> bool:
    """True when numba can be imported."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def _one_product(stack: list[NeuralField]) -> bool:
    """True when a stack's lateral interaction is one product over all its fields (a dense
    kernel, 1-D separable ones, or numpy code), whose rounding may depend on the stack."""
    operator = lateral_operator(stack[0])
    if operator is None or operator.method == "scalar":
        return False
    if operator.method == "dense" or runs_in_numpy(operator):
        return True
    return any(left is None for left, _ in stacked_form(operator, len(stack))[3])


class NumbaStepper:
    """Executes an architecture with the compiled interpreter (see the module docstring)."""

    def __init__(self, architecture: Architecture) -> None:
        self.architecture = architecture
        self.p = Program()
        dt = architecture.dt
        elements = list(architecture.elements.values())
        fields = [e for e in elements if isinstance(e, NeuralField)]
        connections = architecture.connections
        self.processing_steps = processing_order(architecture)
        self.convolution_links = {
            c: link for c in connections if (link := interpreted_convolution(c)) is not None
        }
        numpy_chains = [
            c
            for c in connections
            if not isinstance(c.target, Processing)
            and c not in self.convolution_links
            and any(not isinstance(k, INTERPRETED) for k in c.couplings)
        ]
        needs_ext = {c.target.name for c in numpy_chains}
        stacks = reference_groups(fields)
        self._stack_of = {f.name: stack for stack in stacks for f in stack}
        # independent sub-networks run on threads of their own for whole blocks of steps
        only_interpreted = not (
            self.processing_steps
            or numpy_chains
            or any(runs_in_numpy(lateral_operator(stack[0])) for stack in stacks)
        )
        threads = architecture.threads or usable_cores()
        self.part_of = independent_parts(architecture, threads if only_interpreted else 1)
        # numpy code between the interpreter's calls (so one call per step anyway): the fields
        # of a step shared between threads that meet once per step
        self.coupled = not only_interpreted
        if self.coupled:  # one matrix product for a stack's lateral: cut, it would round
            together = [[f.name for f in stack] for stack in stacks if _one_product(stack)]
            work = numpy_work(numpy_chains)
            for stack in stacks:  # FFT laterals
                if runs_in_numpy(lateral_operator(stack[0])):
                    for f in stack:
                        work[f.name] = work.get(f.name, 0) + int(np.prod(f.sizes))
            self.part_of = coupled_parts(architecture, threads, together, work)
        self.parts = 1 + max(self.part_of.values(), default=0)
        self.coupled = self.coupled and self.parts > 1
        by_key: dict[tuple, list[NeuralField]] = defaultdict(list)
        for f in fields:
            by_key[(_group_key(f), self.part_of[f.name])].append(f)
        self.groups = list(by_key.values())
        self._noise_of, self.noise_size = noise_layout(stacks)
        self.noise_columns = self._part_columns(fields)
        self._lay_out(elements, needs_ext)
        self._write_program(connections, numpy_chains, dt)
        self._bind_memory(elements)

    def _lay_out(self, elements, needs_ext) -> None:
        """Memory for fields (stack by stack), traces and sources."""
        p, architecture = self.p, self.architecture
        connections = architecture.connections
        # -- memory: fields group by group (stacks stay contiguous for numpy's lateral ops)
        self.u, self.f, self.inp, self.const, self.ext = {}, {}, {}, {}, {}
        self.numpy_laterals = []
        self.blocks = []
        lateral_ops = []
        for fields in self.groups:
            size = int(np.prod(fields[0].sizes))
            count = len(fields)
            u0 = np.concatenate([previous_state(f, f.sizes).ravel() for f in fields])
            first = fields[0]
            operator = lateral_operator(first)
            big = runs_in_numpy(operator)
            u_block = p.alloc(size * count, u0)
            f_block = p.alloc(size * count)
            inp_block = p.alloc(size * count)
            const_block = p.alloc(size * count)
            ext_block = None
            if big or any(f.name in needs_ext for f in fields):
                ext_block = p.alloc(size * count)
            if big:
                self.numpy_laterals.append((operator, f_block, ext_block, count, first.sizes))
            self.blocks.append(
                Block(
                    fields,
                    u_block,
                    f_block,
                    inp_block,
                    const_block,
                    ext_block,
                    size * count,
                    size,
                    operator,
                    big,
                    self.part_of[first.name],
                )
            )
            for k, f in enumerate(fields):
                off = k * size
                self.u[f.name] = (u_block + off, size)
                self.f[f.name] = (f_block + off, size)
                self.inp[f.name] = (inp_block + off, size)
                self.const[f.name] = (const_block + off, size, f.resting_level)
                if ext_block is not None:
                    self.ext[f.name] = (ext_block + off, size)
                lateral_ops.append((f, operator, big))
        self.traces = [e for e in elements if isinstance(e, Preshape)]
        self.gate = {}
        for t in self.traces:
            size = int(np.prod(t.sizes))
            self.u[t.name] = (p.alloc(size, previous_state(t, t.sizes).ravel()), size)
            self.f[t.name] = self.u[t.name]
            self.inp[t.name] = (p.alloc(size), size)
            self.const[t.name] = (p.alloc(size), size, 0.0)
            if t.name in needs_ext:
                self.ext[t.name] = (p.alloc(size), size)
            self.gate[t.name] = p.alloc(1, 0.0)
        self.sources = [e for e in elements if e.kind == "source"]
        for s in self.sources:
            s.prepare(architecture.time)
            value = np.asarray(s.output, dtype=float)
            self.f[s.name] = (p.alloc(value.size, value.ravel()), value.size)
        for step in self.processing_steps:
            size = int(np.prod(step.shape))
            self.f[step.name] = (p.alloc(size, np.asarray(step.output).ravel()), size)
        self.program_constants(connections)
        self._lateral_ops = lateral_ops

    def _write_program(self, connections, numpy_chains, dt) -> None:
        """The ops of one step, in the order of the reference stepper; each op is written for
        the part (thread) of the element it writes to."""
        p = self.p
        lateral_ops, noise_of, part_of = self._lateral_ops, self._noise_of, self.part_of
        k = p.k
        for s in self.sources:
            if isinstance(s, TimedBoost):
                p.part = part_of[s.name]
                p.op(k.TIMED, self.f[s.name][0], floats=(s.strength, s.start, s.end))
        # shared steps: the sources' outputs first (read by every part), on one thread
        self._phases = [len(p.ops)]
        for b in self.blocks:
            p.part = b.part
            p.op(k.COPY, b.inp, b.const, b.n)
            if b.ext is not None:
                p.op(k.ADD, b.inp, b.ext, b.n)
        for t in self.traces:
            p.part = part_of[t.name]
            p.op(k.COPY, self.inp[t.name][0], self.const[t.name][0], self.inp[t.name][1])
            if t.name in self.ext:
                p.op(k.ADD, self.inp[t.name][0], self.ext[t.name][0], self.inp[t.name][1])
        gated = {c.target.name for c in connections if c.slot == "peak detector"}
        for name in gated:
            p.part = part_of[name]
            p.op(k.FILL, self.gate[name], 0, 1, floats=(0.0,))
        scalar_links: list[tuple[int, int, float, int]] = []  # (target, source, gain, part)
        folded_global = set()
        for b in self.blocks:
            op_ = b.operator
            p.part = b.part
            if not b.fields[0].sizes:
                for f in b.fields:
                    c = sum(kern.centre_value() for kern in f.lateral_kernels)
                    if c:
                        scalar_links.append((self.inp[f.name][0], self.f[f.name][0], c, b.part))
            elif op_ is None or b.big:
                continue
            elif op_.method == "scalar":
                p.op(k.SCALE_ADD, b.inp, b.f, b.n, floats=(op_.scale,))
            elif op_.method == "dense":
                matrix = op_.matrix_t.copy()
                # as the reference stepper: c_glob folded into the matrix when the whole stack
                # shares it (decided for the stack, also when it is cut between threads)
                glob = {f.global_inhibition for f in self._stack_of[b.fields[0].name]}
                if len(glob) == 1:
                    matrix += glob.pop()
                    folded_global.update(f.name for f in b.fields)
                scratch = p.alloc(b.n)
                p.op(
                    k.MATMUL_ADD,
                    b.inp,
                    b.f,
                    len(b.fields),
                    b.size,
                    b.size,
                    p.matrix(matrix),
                    scratch,
                )
            else:  # separable, acting on the last one or two dimensions
                self._program_stacked(stacked_form(op_, len(b.fields)), b.inp, b.f, 1.0)
        self.numpy_plans = []
        chains = []
        for c in connections:
            if (_is_constant(c) and c.slot == "input") or isinstance(c.target, Processing):
                continue
            if c in self.convolution_links:
                continue
            if c in numpy_chains:
                self.numpy_plans.append(c)
            elif (link := self._scalar_link(c)) is not None:
                scalar_links.append((*link, part_of[c.target.name]))
            else:
                chains.append(c)
        for part in range(self.parts):  # every node-to-node gain of a part in one op
            links = [link for link in scalar_links if link[3] == part]
            if links:
                p.part = part
                pairs = np.array([(t, s_) for t, s_, _, _ in links], dtype=np.int64)
                gains = np.array([g for _, _, g, _ in links])
                p.op(k.SPARSE, 0, 0, len(links), p.index(pairs), p.matrix(gains))
        for c in chains:
            p.part = part_of[c.target.name]
            self.program_chain(c)
        for c, (operator, gain) in self.convolution_links.items():
            p.part = part_of[c.target.name]
            table = self.u if c.read == "activation" else self.f
            target, source = self.inp[c.target.name][0], table[c.source.name][0]
            if operator.method == "scalar":
                size = int(np.prod(operator.shape))
                p.op(k.SCALE_ADD, target, source, size, floats=(operator.scale * gain,))
            elif operator.method == "dense":
                n = operator.shape[0]
                matrix = p.matrix(operator.matrix_t * gain)
                p.op(k.MATMUL_ADD, target, source, 1, n, n, matrix, p.alloc(n))
            else:
                self._program_stacked(stacked_form(operator, 1), target, source, gain)
        for f, _, _ in lateral_ops:
            if f.global_inhibition and f.name not in folded_global:
                p.part = part_of[f.name]
                p.op(
                    k.GLOBAL,
                    self.inp[f.name][0],
                    self.f[f.name][0],
                    self.f[f.name][1],
                    floats=(f.global_inhibition,),
                )
        for b in self.blocks:
            p.part = b.part
            for start, stop in self._update_runs(b):
                first = b.fields[start]
                scale = math.sqrt(dt) / first.tau * first.input_noise_gain
                p.op(
                    k.FIELD_UPDATE,
                    b.u + start * b.size,
                    b.inp + start * b.size,
                    (stop - start) * b.size,
                    noise_of.get(first.name, -1),
                    floats=(dt / first.tau, scale),
                )
        # ... and after every part's input sums and updates, the traces and outputs (which the
        # parts read) on one thread
        self._phases.append(len(p.ops))
        for t in self.traces:
            (u_off, size), inp_off = self.u[t.name], self.inp[t.name][0]
            p.part = part_of[t.name]
            p.op(
                k.TRACE_UPDATE,
                u_off,
                inp_off,
                size,
                self.gate[t.name] if t.name in gated else -1,
                floats=(dt / t.tau_build, dt / t.tau_decay, t.threshold, 1.0 / t.beta),
            )
        for b in self.blocks:
            p.part = b.part
            runs = uniform_runs(b.fields, lambda f: (f.sigmoid.beta, f.sigmoid.threshold))
            for start, stop in runs:
                self.program_sigmoid(
                    b.fields[start],
                    b.f + start * b.size,
                    b.u + start * b.size,
                    (stop - start) * b.size,
                )

    def _part_columns(self, fields: list[NeuralField]) -> list[np.ndarray]:
        """Each part's ``(first column, count)`` runs of the noise row."""
        columns: list[list[list[int]]] = [[] for _ in range(self.parts)]
        for f in sorted(fields, key=lambda f: self._noise_of.get(f.name, -1)):
            if f.name not in self._noise_of:
                continue
            runs, start = columns[self.part_of[f.name]], self._noise_of[f.name]
            size = int(np.prod(f.sizes))
            if runs and runs[-1][0] + runs[-1][1] == start:
                runs[-1][1] += size
            else:
                runs.append([start, size])
        return [np.array(runs, dtype=np.int64).reshape(-1, 2) for runs in columns]

    def _update_runs(self, b: Block) -> list[tuple[int, int]]:
        """Runs of a block's fields that one update op serves: the same tau and noise gain,
        and noise columns that follow each other (fields of one stack of the reference
        stepper can sit on different threads here)."""
        runs = []
        for start, stop in uniform_runs(b.fields, lambda f: (f.tau, f.input_noise_gain)):
            begin = start
            for i in range(start + 1, stop):
                here, before = (self._noise_of.get(b.fields[j].name) for j in (i, i - 1))
                if here is not None and here != before + b.size:
                    runs.append((begin, i))
                    begin = i
            runs.append((begin, stop))
        return runs

    def _bind_memory(self, elements) -> None:
        """Allocate the memory, fill it, and make the elements look into it."""
        p, architecture = self.p, self.architecture
        lateral_ops = self._lateral_ops
        dtype = architecture.dtype
        self.M = np.zeros(p.size, dtype)
        for offset, values in p.initial:
            self.M[offset : offset + values.size] = values
        for name, (off, size, _) in self.const.items():
            self.M[off : off + size] += self._constant_value(name)
        self.ops, self.fops, self.idx, self.mats = p.arrays(dtype)
        self.part_programs = p.part_ops(self.ops, self.fops, self.parts)
        if self.coupled:
            first, last = self._phases
            middle = p.part_ops(self.ops, self.fops, self.parts, first, last)
            self.shared_step = (
                (self.ops[:first], self.fops[:first]),
                middle,
                (np.ascontiguousarray(self.ops[last:]), np.ascontiguousarray(self.fops[last:])),
            )
        for f, _, _ in lateral_ops:  # outputs of the initial state, computed as every step does
            view = self.view(self.f, f.name, f.sizes)
            f.sigmoid.apply(self.view(self.u, f.name, f.sizes), out=view)
        self._bind_views(elements)
        self.numpy_closures = []
        for c in self.numpy_plans:
            chain, shape = [], c.source.shape
            for coupling in c.couplings:
                chain.append(coupling.build(shape, architecture, dtype))
                shape = tuple(coupling.resolve_shape(shape, architecture))
            squeeze = to_scalar_target(shape, c.target.shape if c.slot == "input" else ())
            if squeeze is not None:
                chain.append(squeeze)
            source = c.source.activation if c.read == "activation" else c.source.output
            target = self.view(self.ext, c.target.name, c.target.shape)
            self.numpy_closures.append((source, tuple(chain), target))
        self.ext_views = [self.M[off : off + size] for off, size in self.ext.values()]
        self.lateral_views = [
            (
                op,
                self.M[fo : fo + n * int(np.prod(s))].reshape(n, *s),
                self.M[eo : eo + n * int(np.prod(s))].reshape(n, *s),
            )
            for op, fo, eo, n, s in self.numpy_laterals
        ]
        self.processing = [
            ProcessingPlan(step, architecture, dtype, architecture.dt)
            for step in self.processing_steps
        ]
        self.per_step = bool(self.numpy_laterals or self.numpy_closures or self.processing)
        self.numpy_after_sources = self.coupled and self._numpy_reads_no_timed_source()
        # the parts on the workers run only the interpreter: nothing they step is fed by numpy
        if self.coupled and any(self.part_of[name] for name in self.ext):
            raise RuntimeError("NumbaStepper: a field fed by numpy code is off the calling thread")
        # noise rows for a block of steps, drawn at once. One thread: two buffers of ~1 MB, the
        # steps read one while a worker draws into the other (handing a block to a worker costs
        # 40-100 us on a virtual machine, so blocks are long: on 100 x 1-D(100), blocks of 16-64
        # steps gave 5,500-5,600 steps/s in one session, blocks of 3 gave 4,700). Parts on
        # threads: one buffer, each part drawing its columns, then a handoff per block, so the
        # blocks are longer still (the same design: 12,100 steps/s with blocks of 13, 15,300
        # with 32, 15,000-15,900 with 64)
        one_stream = self.parts == 1 or self.coupled
        samples = NOISE_BLOCK_SAMPLES if one_stream else PARTS_BLOCK_SAMPLES
        rows = max(1, min(BLOCK, samples // max(1, self.noise_size)))
        buffers = 2 if one_stream else 1
        self.noise_buffers = [
            np.empty((rows, max(1, self.noise_size)), dtype) for _ in range(buffers)
        ]

    # -- translation helpers ---------------------------------------------------------------
    def program_constants(self, connections) -> None:
        """Constant inputs are summed once, as in the reference stepper."""
        self._constants: dict[str, list[np.ndarray]] = defaultdict(list)
        arch = self.architecture
        for c in connections:
            if _is_constant(c) and c.slot == "input":
                x, shape = c.source.output, c.source.shape
                for coupling in c.couplings:
                    x = coupling.build(shape, arch, np.float64)(x)
                    shape = tuple(coupling.resolve_shape(shape, arch))
                if to_scalar_target(shape, c.target.shape) is not None:
                    x = np.reshape(x, ())
                self._constants[c.target.name].append(np.array(x, dtype=float))

    def _constant_value(self, name: str) -> np.ndarray:
        _, size, resting = self.const[name]
        element = self.architecture[name]
        total = np.broadcast_to(np.asarray(resting, float), element.shape).copy()
        for value in self._constants.get(name, []):
            total += value
        return total.ravel()

    def _program_stacked(self, form, target: int, source: int, gain: float) -> None:
        """``target += gain * K source`` for a :func:`stacked_form` of a separable operator:
        per kernel, one 2-D op (left and right band) or one matmul (right band only)."""
        p, k = self.p, self.p.k
        fields, rows, cols, bands = form
        for left, right in bands:
            right = p.matrix(right * gain)
            if left is None:  # a stack of 1-D convolutions along the last axis
                n = fields * rows
                p.op(k.MATMUL_ADD, target, source, n, cols, cols, right, p.alloc(n * cols))
            else:
                scratch = p.alloc(2 * rows * cols)
                p.op(k.SEPARABLE2D, target, source, fields, rows, cols, p.matrix(left), right,
                     scratch)  # fmt: skip

    def _scalar_link(self, c) -> tuple[int, int, float] | None:
        """(target, source, gain) for a node-to-node connection made of gains only."""
        into_node = c.slot == "peak detector" or c.target.shape == ()
        if c.source.shape != () or not into_node:
            return None
        gain = 1.0
        for coupling in c.couplings:
            if not isinstance(coupling, StaticGain):
                return None
            gain *= coupling.gain
        table = self.u if c.read == "activation" else self.f
        target = (
            self.gate[c.target.name] if c.slot == "peak detector" else self.inp[c.target.name][0]
        )
        return target, table[c.source.name][0], gain

    def program_sigmoid(self, f: NeuralField, f_off: int, u_off: int, size: int) -> None:
        k = self.p.k
        s = f.sigmoid
        if isinstance(s, AbsSigmoid):
            kind = k.ABS_SIGMOID
        elif isinstance(s, ExpSigmoid):
            kind = k.EXP_SIGMOID
        elif isinstance(s, SemiLinearSigmoid):
            kind = k.SEMILINEAR
        elif isinstance(s, LinearSigmoid):
            kind = k.LINEAR
        elif isinstance(s, HeavisideSigmoid):
            kind = k.HEAVISIDE
        else:  # pragma: no cover - every sigmoid of the engine has an op
            raise TypeError(f"no interpreter op for {type(s).__name__}")
        inverse_beta = 1.0 / s.beta if s.beta else math.inf
        # 0.5 as a parameter: in a float32 program a literal would make the loop float64
        floats = (s.beta, s.threshold, inverse_beta, 0.5)
        self.p.op(k.SIGMOID, f_off, u_off, size, kind, floats=floats)

    def program_chain(self, c) -> None:
        """Ops that carry one connection from its source to its target's input sum."""
        p, k = self.p, self.p.k
        arch = self.architecture
        table = self.u if c.read == "activation" else self.f
        offset, size = table[c.source.name]
        shape = c.source.shape
        couplings = list(c.couplings)
        fused_gain = None
        if couplings and isinstance(couplings[-1], StaticGain):
            fused_gain = couplings.pop().gain
        for coupling in couplings:
            out_shape = tuple(coupling.resolve_shape(shape, arch))
            n_out = int(np.prod(out_shape))
            out = p.alloc(n_out)
            if isinstance(coupling, StaticGain):
                p.op(k.SCALE, out, offset, n_out, floats=(coupling.gain,))
            elif isinstance(coupling, Flip):
                order = np.flip(np.arange(size).reshape(shape), axis=coupling.dims_for(len(shape)))
                p.op(k.GATHER, out, offset, n_out, p.index(order))
            elif isinstance(coupling, WeightMatrix):
                p.op(k.MATVEC, out, offset, n_out, size, p.matrix(coupling.matrix))
            elif isinstance(coupling, ComponentMultiply):
                other_off, other_size = self.f[coupling.other]
                if size == 1 and n_out > 1:  # a scalar times an array: the array leads
                    p.op(k.MULTIPLY, out, other_off, n_out, offset, 1)
                else:
                    p.op(k.MULTIPLY, out, offset, n_out, other_off, int(other_size == 1))
            elif (
                isinstance(coupling, Projection)
                and size == 1
                and all(
                    isinstance(later, StaticGain)
                    for later in couplings[couplings.index(coupling) :]
                    if later is not coupling
                )
            ):
                continue  # a node expanded and scaled: add it as a scalar everywhere
            elif isinstance(coupling, Projection) and out_shape == ():
                mode = {"sum": k.SUM, "max": k.MAX, "min": k.MIN, "mean": k.MEAN}
                p.op(k.REDUCE_ALL, out, offset, size, mode[coupling.compression])
            elif isinstance(coupling, Projection):
                out = self._projection(coupling, offset, shape, out_shape, out)
            else:  # pragma: no cover - guarded by INTERPRETED
                raise TypeError(type(coupling).__name__)
            offset, size, shape = out, n_out, out_shape
        if c.slot == "peak detector":
            target, target_size = self.gate[c.target.name], 1
        else:
            target, target_size = self.inp[c.target.name]
        if fused_gain is not None:
            if size == target_size:
                p.op(k.SCALE_ADD, target, offset, size, floats=(fused_gain,))
                return
            scaled = p.alloc(size)
            p.op(k.SCALE, scaled, offset, size, floats=(fused_gain,))
            offset = scaled
        if size == target_size:
            p.op(k.ADD, target, offset, size)
        else:  # a node's output added everywhere
            p.op(k.ADD_SCALAR, target, offset, target_size)

    def _projection(self, proj: Projection, offset: int, shape, out_shape, out: int) -> int:
        p, k = self.p, self.p.k
        mapping = proj.dimension_mapping
        dropped = [i for i, m in enumerate(mapping) if m is None]
        kept = [i for i, m in enumerate(mapping) if m is not None]
        reduced_shape = tuple(shape[i] for i in kept)
        source = offset
        contiguous = dropped == list(range(dropped[0], dropped[-1] + 1)) if dropped else False
        if contiguous and identity_order(mapping) and reduced_shape == tuple(out_shape):
            # one block of neighbouring axes reduced: summed in the same order as SCATTER
            first, last = dropped[0], dropped[-1]
            outer, inner = int(np.prod(shape[:first])), int(np.prod(shape[last + 1 :]))
            mid = int(np.prod(shape[first : last + 1]))
            mode = {"sum": k.SUM, "max": k.MAX, "min": k.MIN, "mean": k.MEAN}[proj.compression]
            p.op(k.REDUCE_AXIS, out, offset, int(np.prod(out_shape)), outer, mid, inner, mode)
            return out
        if dropped:
            coords = np.indices(shape).reshape(len(shape), -1)
            reduced_index = (
                np.ravel_multi_index(tuple(coords[i] for i in kept), reduced_shape)
                if kept
                else np.zeros(coords.shape[1], dtype=np.int64)
            )
            n_red = int(np.prod(reduced_shape))
            reduced = (
                out
                if reduced_shape == tuple(out_shape) and identity_order(mapping)
                else p.alloc(n_red)
            )
            mode = {"sum": k.SUM, "max": k.MAX, "min": k.MIN, "mean": k.MEAN}[proj.compression]
            p.op(
                k.SCATTER, reduced, offset, n_red, p.index(reduced_index), int(np.prod(shape)), mode
            )
            if reduced == out:
                return out
            source = reduced
        # a block of neighbouring new axes, the kept ones in order: a repeating copy
        targets = [mapping[i] for i in kept]
        new_axes = [d for d in range(len(out_shape)) if d not in targets]
        if (
            new_axes
            and targets == sorted(targets)
            and new_axes == list(range(new_axes[0], new_axes[-1] + 1))
            and tuple(out_shape[d] for d in targets) == reduced_shape
        ):
            first, last = new_axes[0], new_axes[-1]
            outer, inner = int(np.prod(out_shape[:first])), int(np.prod(out_shape[last + 1 :]))
            mid = int(np.prod(out_shape[first : last + 1]))
            p.op(k.BROADCAST, out, source, int(np.prod(out_shape)), outer, mid, inner)
            return out
        # gather: each output element reads the reduced element its kept coordinates name
        out_coords = np.indices(out_shape).reshape(len(out_shape), -1)
        if kept:
            index = np.ravel_multi_index(tuple(out_coords[mapping[i]] for i in kept), reduced_shape)
        else:
            index = np.zeros(out_coords.shape[1], dtype=np.int64)
        p.op(k.GATHER, out, source, int(np.prod(out_shape)), p.index(index))
        return out

    def view(self, table, name: str, shape) -> np.ndarray:
        off, size = table[name][:2]
        return self.M[off : off + size].reshape(shape)

    def _bind_views(self, elements) -> None:
        for e in elements:
            if isinstance(e, NeuralField):
                object.__setattr__(e, "_activation", self.view(self.u, e.name, e.sizes))
                object.__setattr__(e, "_output", self.view(self.f, e.name, e.sizes))
            elif isinstance(e, Preshape):
                object.__setattr__(e, "_activation", self.view(self.u, e.name, e.sizes))
            elif e.kind in ("source", "processing"):
                object.__setattr__(e, "_output", self.view(self.f, e.name, e.shape))

    # -- running ---------------------------------------------------------------------------
    def run(self, steps: int) -> None:
        """Advance the architecture by ``steps`` Euler steps. On one thread, the noise of the
        next block of steps is drawn on a worker while this block runs (the other core is
        otherwise idle: BLAS is pinned to one thread); with independent parts on threads of
        their own, each draws its own columns of a block's noise, then runs the block. Either
        way the samples are the ones drawn in turn."""
        arch = self.architecture
        recorders = arch._recorders
        for recorder in recorders:
            recorder.begin()
        blocks = self._block_sizes(steps)
        stream = arch.noise if self.noise_size else None
        first_step, first_sample = arch.step_count, arch.noise.position
        waiting = None  # waits for the block drawn ahead
        try:
            for i, block in enumerate(blocks):
                noise = self.noise_buffers[i % len(self.noise_buffers)][:block]
                if stream is not None and self.parts > 1 and not self.coupled:
                    # each part draws its own columns
                    drawn_from = stream.position
                    stream.position += noise.size
                    self._interpret(noise, block, draw_from=drawn_from)
                else:
                    if stream is not None:
                        if waiting is not None:
                            waiting()
                            waiting = None
                        else:
                            stream.fill(noise)
                        if i + 1 < len(blocks):
                            upcoming = self.noise_buffers[(i + 1) % 2][: blocks[i + 1]]
                            waiting = stream.fill_ahead(upcoming)
                    if self.coupled:
                        self._shared_steps(noise, block)
                    elif self.per_step:
                        for row in range(block):
                            self._numpy_phase()
                            self._interpret(noise[row : row + 1], 1)
                    else:
                        self._interpret(noise, block)
                for recorder in recorders:
                    recorder.after_step()
        finally:  # stopped early (an error, Ctrl-C): the stream ends where the steps ended
            if waiting is not None:
                waiting()
            if stream is not None:
                stream.position = first_sample + (arch.step_count - first_step) * self.noise_size

    def _block_sizes(self, steps: int) -> list[int]:
        """The blocks of steps whose noise is drawn at once; a block ends where a recorder
        captures."""
        recorders = self.architecture._recorders
        rows = len(self.noise_buffers[0])
        count, sizes = self.architecture.step_count, []
        while steps > 0:
            block = min(rows, steps)
            for r in recorders:
                block = min(block, r.every - count % r.every)
            sizes.append(block)
            steps -= block
            count += block
        return sizes

    def _interpret(self, noise: np.ndarray, steps: int, draw_from: int | None = None) -> None:
        """``steps`` steps of every part; several parts run on the worker threads while this
        thread waits (a Ctrl-C arrives only in this thread: the parts still finish the block,
        so the state is always that of whole steps). With ``draw_from``, each part first draws
        its own columns of the block's noise, samples from that position of the stream on."""
        from .numba_kernels import run_program

        arch = self.architecture
        clock = (arch._time_base, arch.step_count - arch._step_base, arch.dt)

        def run_part(part: int) -> None:
            if draw_from is not None:
                arch.noise.fill_columns(draw_from, noise, self.noise_columns[part])
            ops, fops = self.part_programs[part]
            run_program(self.M, ops, fops, self.idx, self.mats, noise, steps, *clock)

        if self.parts == 1:
            run_part(0)
            arch.step_count += steps
            return
        jobs = [worker_pool().submit(run_part, part) for part in range(self.parts)]
        error = wait_for_all(jobs)
        if all(job.exception() is None for job in jobs):  # every part ran the whole block
            arch.step_count += steps
        if error is not None:
            raise error

    def _shared_steps(self, noise: np.ndarray, steps: int) -> None:
        """``steps`` steps of one network shared between threads. Per step: the processing
        steps and the sources; then every part at once (the others on workers) computes its
        input sums and state updates, this thread first the numpy code into the inputs of its
        fields (the only ones it feeds); then the traces and outputs. Each op runs as on one
        thread, in the same order per target, so the results are the same bit for bit.
        (Numpy code that reads a timed source runs before the sources.)"""
        from .numba_kernels import run_program

        arch = self.architecture
        sources, parts, outputs = self.shared_step
        shared = (self.M, self.idx, self.mats)
        for row in range(steps):
            clock = (arch._time_base, arch.step_count - arch._step_base, arch.dt)
            rows = noise[row : row + 1]

            def run(program, rows=rows, clock=clock) -> None:
                ops, fops = program
                if len(ops):
                    run_program(shared[0], ops, fops, shared[1], shared[2], rows, 1, *clock)

            if self.numpy_after_sources:
                for plan in self.processing:
                    plan.run()
            else:
                self._numpy_phase()
            run(sources)
            jobs = [worker_pool().submit(run, part) for part in parts[1:]]
            error = None
            try:
                if self.numpy_after_sources:
                    self._numpy_work(self.ext_views, self.lateral_views, self.numpy_closures)
                run(parts[0])
            except BaseException as exc:  # noqa: BLE001 - re-raised once the parts stopped
                error = exc
            error = wait_for_all(jobs) or error
            if error is not None:  # an interrupted step is not counted (nor its outputs made)
                raise error
            run(outputs)
            arch.step_count += 1

    def _numpy_reads_no_timed_source(self) -> bool:
        """Whether the step's numpy code may run after the sources (none of it reads a timed
        source, which the step sets first)."""
        timed = {s.name for s in self.sources if isinstance(s, TimedBoost)}
        for c in self.numpy_plans:
            read = {c.source.name}
            for coupling in c.couplings:
                read |= {e if isinstance(e, str) else e.name
                         for e in coupling.referenced_elements()}  # fmt: skip
            if read & timed:
                return False
        return True

    @staticmethod
    def _numpy_work(ext_views, laterals, closures) -> None:
        for view in ext_views:
            view.fill(0.0)
        for operator, outputs, ext in laterals:
            operator.apply(outputs, ext)
        for source, chain, target in closures:
            x = source
            for apply in chain:
                x = apply(x)
            np.add(target, x, out=target)

    def _numpy_phase(self) -> None:
        for plan in self.processing:
            plan.run()
        self._numpy_work(self.ext_views, self.lateral_views, self.numpy_closures)
