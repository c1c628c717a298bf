"""Independent sub-networks of an architecture, shared out between threads.

Elements that no connection joins (directly, or through an element a coupling reads) never
exchange a value, so their steps can run at the same time on different cores, as cedar runs
its triggers in threads. :func:`independent_parts` cuts the connected components, in the
order of the architecture, into contiguous runs of similar cost, one per thread.

One connected network can still share a step out, as cedar's threads share a trigger chain:
within an Euler step every field reads only outputs of the step before, so the input sums and
state updates of different fields may run at the same time once the outputs stay put until
all are done. :func:`coupled_parts` cuts such a network into parts of similar cost; the
stepper meets the parts once per step (see ``NumbaStepper``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .architecture import Architecture

# threads are used only when they could make a step this many times faster (a handoff costs
# 40-100 us per block of steps on a virtual machine)
MIN_GAIN = 1.25
# a step shared between threads costs a handoff per step (40-100 us): worth it only for
# large networks (the Figure-1 agent, 163,000 field samples, costs 1.40 million; its step
# took 3.1 instead of 3.8 ms of wall time on two threads)
COUPLED_MIN_COST = 400_000
# numpy code per sample of its work (see numpy_work) in the units of the interpreter's cost:
# on the Figure-1 agent a step's numpy code (FFT convolutions, resizing; 27,552 samples)
# took 0.78 ms, the interpreter's 1.40 million 1.48 ms
NUMPY_COST = 27


def _joined(names: list[str], links) -> list[list[str]]:
    """``names`` grouped so that the names of each link (a list) share a group; the groups
    and their members in the order of ``names``."""
    parent = {name: name for name in names}

    def root(name: str) -> str:
        while parent[name] != name:
            parent[name] = parent[parent[name]]
            name = parent[name]
        return name

    for linked in links:
        for name in linked[1:]:
            parent[root(name)] = root(linked[0])
    groups: dict[str, list[str]] = {}
    for name in names:
        groups.setdefault(root(name), []).append(name)
    return list(groups.values())


def connected_components(architecture: Architecture) -> list[list[str]]:
    """Element names grouped by connected component, each in the architecture's order, the
    components ordered by their first element."""
    links = []
    for c in architecture.connections:
        linked = [c.source.name, c.target.name]
        for coupling in c.couplings:
            linked += [e if isinstance(e, str) else e.name for e in coupling.referenced_elements()]
        links.append(linked)
    return _joined(list(architecture.elements), links)


def independent_parts(architecture: Architecture, parts: int) -> dict[str, int]:
    """The thread (0 .. ``parts`` - 1) of every element: whole components, contiguous in the
    architecture's order, with about the same number of samples on each thread; all on thread 0
    when the busiest thread would carry nearly everything."""
    components = connected_components(architecture)
    parts = max(1, min(parts, len(components)))
    costs = [
        sum(int(np.prod(architecture[name].shape)) + 1 for name in component)
        for component in components
    ]
    total = sum(costs)
    part_of, before, loads = {}, 0, [0] * parts
    for component, cost in zip(components, costs):
        part = min(parts - 1, int(parts * (before + cost / 2) / total))
        before += cost
        loads[part] += cost
        for name in component:
            part_of[name] = part
    if total < MIN_GAIN * max(loads):  # one sub-network carries nearly all: one thread
        return dict.fromkeys(part_of, 0)
    return part_of


def _step_cost(architecture: Architecture) -> dict[str, int]:
    """A field's (or memory trace's) share of a step: its samples per incoming connection
    and lateral kernel, plus its state update (the interpreter's work grows with these)."""
    cost = {}
    for e in architecture:
        if e.has_state:
            size = int(np.prod(e.shape or (1,)))
            kernels = len(getattr(e, "lateral_kernels", ()) or ())
            cost[e.name] = size * (3 + 4 * kernels)
    for c in architecture.connections:
        if c.target.name in cost:
            cost[c.target.name] += int(np.prod(c.target.shape or (1,)))
    return cost


def numpy_work(connections) -> dict[str, int]:
    """Target name -> samples of numpy code per step (the larger of each connection's source
    and target: an FFT convolution or a resize works over both)."""
    work: dict[str, int] = {}
    for c in connections:
        samples = max(int(np.prod(c.source.shape or (1,))), int(np.prod(c.target.shape or (1,))))
        work[c.target.name] = work.get(c.target.name, 0) + samples
    return work


def coupled_parts(
    architecture: Architecture,
    parts: int,
    together: list[list[str]] = (),
    numpy_samples: dict[str, int] | None = None,
) -> dict[str, int]:
    """The thread (0 .. ``parts`` - 1) of every element for sharing each step of one
    connected network: fields and memory traces dealt out largest first to the least loaded
    thread. They stay together when one reads the other's activation (it changes within the
    step: a trace's gate reading a field's activation too) and
    within each group of ``together`` (e.g. fields whose interactions one matrix product
    computes: cut, it would round differently); everything else is on thread 0. Fields that
    numpy code writes into (``numpy_samples``: name -> samples of that code, see
    :func:`numpy_work`) are on thread 0 too, which runs the code first (it holds Python's
    lock: on two threads each would wait for the other's), its cost counted as thread 0's
    head start. All on thread 0 for a small network or when one group carries nearly
    everything."""
    cost = _step_cost(architecture)
    part_of = dict.fromkeys(architecture.elements, 0)
    total = sum(cost.values())
    if parts < 2 or total < COUPLED_MIN_COST:
        return part_of
    numpy_samples = numpy_samples or {}
    # fields joined by a read of the activation move together
    reads = [
        [c.source.name, c.target.name]
        for c in architecture.connections
        if c.read == "activation" and c.source.name in cost and c.target.name in cost
    ]
    groups = _joined(list(cost), reads + [list(g) for g in together])
    weighted = sorted(groups, key=lambda g: (-sum(cost[n] for n in g), g[0]))
    loads = [NUMPY_COST * sum(numpy_samples.values())] + [0] * (parts - 1)
    total += loads[0]
    pinned = [g for g in weighted if any(n in numpy_samples for n in g)]
    for group in pinned + [g for g in weighted if g not in pinned]:
        part = 0 if group in pinned else loads.index(min(loads))
        loads[part] += sum(cost[n] for n in group)
        for name in group:
            part_of[name] = part
    if total < MIN_GAIN * max(loads):
        return dict.fromkeys(part_of, 0)
    return part_of
