"""Processing elements: outputs computed each step from their inputs (cedar's non-linear and
multi-operand processing steps such as TransferFunction, Clamp or ScalarDivision).

Linear single-input steps are couplings (they act on each connection); a step whose output is
not the sum of what it makes of each input on its own (a sigmoid of a sum, a quotient, a product
of two processed signals) must see all its inputs at once, so it is an element of its own.

Each step, after the sources refresh and before any field sums its inputs, every processing
element computes its output from the outputs of step ``t`` (in dependency order), as cedar
recomputes processing steps right after the fields they read.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from .element import Element
from .errors import ShapeMismatchError, WiringError

if TYPE_CHECKING:
    from .architecture import Architecture

Inputs = Mapping[str, Sequence[np.ndarray]]


class Processing(Element):
    """Base class. Subclasses name their ``input_slots``, list in ``separate_slots`` the slots
    whose connections stay apart (operands; the others are summed), give ``output_shape`` from
    the input shapes and ``compute`` the output into ``out``."""

    kind = "processing"
    accepts_input = True
    input_slots: tuple[str, ...] = ("input",)
    separate_slots: tuple[str, ...] = ()
    required_slots: tuple[str, ...] = ("input",)
    shape_slot: str | None = "input"  # the output has the shape of this input (None: its own)

    def __init__(self, name: str) -> None:
        super().__init__(name)
        object.__setattr__(self, "_output", None)

    # -- shapes ----------------------------------------------------------------------------
    def input_shapes(self) -> dict[str, list[tuple[int, ...]]]:
        """The shape that arrives through each incoming connection, by slot."""
        arch = self._owner()
        shapes: dict[str, list[tuple[int, ...]]] = {slot: [] for slot in self.input_slots}
        for c in arch.connections:
            if c.target is self:
                shape = c.source.shape
                for coupling in c.couplings:
                    shape = tuple(coupling.resolve_shape(shape, arch))
                shapes[c.slot].append(shape)
        return shapes

    @property
    def shape(self) -> tuple[int, ...]:
        shapes = self.input_shapes()
        missing = [s for s in self.required_slots if not shapes[s]]
        if missing:
            raise WiringError(
                f"{type(self).__name__} '{self.name}': nothing is connected to its slot(s) "
                f"{missing}; connect an input"
            )
        for slot, arriving in shapes.items():
            distinct = {() if int(np.prod(s)) == 1 else s for s in arriving}
            if slot not in self.separate_slots and len(distinct) > 1:
                raise ShapeMismatchError(
                    f"{type(self).__name__} '{self.name}': the inputs of slot '{slot}' have "
                    f"different shapes {sorted(set(arriving))}; they are summed, so give them "
                    "one shape"
                )
        return tuple(self.output_shape(shapes))

    def output_shape(self, shapes: dict[str, list[tuple[int, ...]]]) -> tuple[int, ...]:
        """The output shape for these input shapes (default: that of 'input')."""
        return shapes["input"][0]

    def input_shape_for(self, slot: str, output_shape: tuple[int, ...]) -> tuple[int, ...] | None:
        """The shape an input on ``slot`` has when the output has ``output_shape`` (None: not
        determined by it); used to size placeholders that feed this element."""
        return tuple(output_shape) if slot == self.shape_slot else None

    # -- computing -------------------------------------------------------------------------
    def prepare(self, dt: float) -> None:
        """Allocate the output (and any state) at compile time."""
        shape = self.shape
        if self._output is None or self._output.shape != shape:
            object.__setattr__(self, "_output", np.zeros(shape))

    def compute(self, inputs: Inputs, out: np.ndarray, dt: float) -> None:
        """Write the output for this step into ``out``."""
        raise NotImplementedError

    def reset(self) -> None:
        """Forget any state (``Architecture.reset``)."""

    @property
    def output(self) -> np.ndarray:
        if self._output is None:
            object.__setattr__(self, "_output", np.zeros(self.shape))
        return self._output


def processing_order(architecture: Architecture) -> list[Processing]:
    """Processing elements in dependency order (a step after every step it reads)."""
    steps = [e for e in architecture.elements.values() if isinstance(e, Processing)]
    after: dict[str, set[str]] = {p.name: set() for p in steps}
    for c in architecture.connections:
        if isinstance(c.target, Processing):
            readers = [c.source, *_referenced(c, architecture)]
            for source in readers:
                if isinstance(source, Processing):
                    after[c.target.name].add(source.name)
    ordered: list[Processing] = []
    done: set[str] = set()
    by_name = {p.name: p for p in steps}
    while len(ordered) < len(steps):
        ready = [n for n in after if n not in done and after[n] <= done]
        if not ready:
            loop = sorted(n for n in after if n not in done)
            raise WiringError(
                f"processing elements {loop} feed each other without a field in between; "
                "cedar needs a field (or a delay) in every loop"
            )
        for n in ready:
            done.add(n)
            ordered.append(by_name[n])
    return ordered


def _referenced(connection, architecture) -> list[Element]:
    out = []
    for coupling in connection.couplings:
        for e in coupling.referenced_elements():
            out.append(architecture[e] if isinstance(e, str) else e)
    return out


class ProcessingPlan:
    """The compiled form of one processing element: its incoming chains and input buffers."""

    def __init__(self, step: Processing, architecture: Architecture, dtype, dt: float) -> None:
        self.step = step
        self.dt = dt
        step.prepare(dt)
        shapes = step.input_shapes()
        self.chains: list[tuple[np.ndarray, tuple, str, int]] = []
        self.buffers: dict[str, list[np.ndarray]] = {}
        for slot in step.input_slots:
            if slot in step.separate_slots:
                self.buffers[slot] = [np.zeros(s, dtype=dtype) for s in shapes[slot]]
            else:
                self.buffers[slot] = (
                    [np.zeros(shapes[slot][0], dtype=dtype)] if shapes[slot] else []
                )
        counters = {slot: 0 for slot in step.input_slots}
        for c in architecture.connections:
            if c.target is not step:
                continue
            shape = c.source.shape
            chain = []
            for coupling in c.couplings:
                chain.append(coupling.build(shape, architecture, dtype))
                shape = tuple(coupling.resolve_shape(shape, architecture))
            source = c.source.activation if c.read == "activation" else c.source.output
            index = counters[c.slot] if c.slot in step.separate_slots else 0
            counters[c.slot] += 1
            self.chains.append((source, tuple(chain), c.slot, index))

    def run(self) -> None:
        """Gather the inputs of this step and compute the output."""
        buffers = self.buffers
        for slot, arrays in buffers.items():
            if slot not in self.step.separate_slots:
                for a in arrays:
                    a.fill(0.0)
        for source, chain, slot, index in self.chains:
            x = source
            for apply in chain:
                x = apply(x)
            target = buffers[slot][index]
            if x.shape != target.shape and x.size == target.size:
                x = x.reshape(target.shape)  # cedar's 1x1 and 0-D are one thing
            if slot in self.step.separate_slots:
                target[...] = x
            else:
                np.add(target, x, out=target)
        self.step.compute(buffers, self.step.output, self.dt)
