"""Independent sub-networks of an architecture, shared out between threads.

Elements that no connection joins (directly, or through an element a coupling reads) never
exchange a value, so their steps can run at the same time on different cores, as cedar runs
its triggers in threads. :func:`independent_parts` cuts the connected components, in the
order of the architecture, into contiguous runs of similar cost, one per thread.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .architecture import Architecture

# threads are used only when they could make a step this many times faster (a handoff costs
# 40-100 us per block of steps on a virtual machine)
MIN_GAIN = 1.25


def connected_components(architecture: Architecture) -> list[list[str]]:
    """Element names grouped by connected component, each in the architecture's order, the
    components ordered by their first element."""
    names = list(architecture.elements)
    parent = {name: name for name in names}

    def root(name: str) -> str:
        while parent[name] != name:
            parent[name] = parent[parent[name]]
            name = parent[name]
        return name

    for c in architecture.connections:
        linked = [c.source.name, c.target.name]
        for coupling in c.couplings:
            linked += [e if isinstance(e, str) else e.name for e in coupling.referenced_elements()]
        for name in linked[1:]:
            parent[root(name)] = root(linked[0])
    components: dict[str, list[str]] = {}
    for name in names:
        components.setdefault(root(name), []).append(name)
    return list(components.values())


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
