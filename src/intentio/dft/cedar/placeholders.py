"""Unsupported cedar steps loaded with ``unknown="external"``: an ExternalInput for each output
slot in use, the step itself kept (parameters and inputs) so that saving writes it back."""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from typing import TYPE_CHECKING

from ..architecture import Architecture
from ..sources import ExternalInput
from .shapes import placeholder_shape
from .steps import lookup

if TYPE_CHECKING:
    from .context import Context
    from .loading import Route


def add_placeholders(
    arch: Architecture,
    ctx: Context,
    roles: dict[str, str],
    routes: list[Route],
    sinks: list[Route],
) -> Callable[[str, str], tuple[str, str]]:
    """Add the ExternalInputs, record the unsupported steps in ``arch.metadata`` and return the
    map from a step's output slot to (element name, what the connection reads)."""
    graph = ctx.graph
    names: dict[tuple[str, str], str] = {}
    placeholders, unsupported, originals = [], [], {}
    for name, role in roles.items():
        if role != "unsupported":
            continue
        step = graph.steps[name]
        slots = list(dict.fromkeys(ss for s, ss, _, _ in graph.edges if s == name))
        consumes = any(d == name for _, _, d, _ in graph.edges)
        unsupported.append(
            {
                "name": name,
                "type": step.type,
                "location": step.location,
                "feeds": bool(slots),
                "consumes": consumes,
            }
        )
        # a slot the file connects more than once is a collection; any other takes one
        # connection, so the writer sums what arrives there (e.g. through a Sum step) again
        direct = Counter(ds for _, _, d, ds in graph.edges if d == name)
        originals[name] = {
            "type": step.type,
            "params": step.params,
            "inputs": [],
            "outputs": {},
            "collections": sorted(slot for slot, n in direct.items() if n > 1),
        }
        for slot in slots:
            element = ctx.element_name(name, slot)
            shape, how = placeholder_shape(ctx.path, arch, step, slot, routes)
            arch.add(ExternalInput(element, shape))
            names[(name, slot)] = element
            originals[name]["outputs"][element] = slot
            placeholders.append(
                {
                    "name": element,
                    "step": name,
                    "type": step.type,
                    "slot": slot,
                    "location": step.location,
                    "shape": list(shape),
                    "shape_from": how,
                }
            )

    def element_of(step: str, slot: str) -> tuple[str, str]:
        if (step, slot) in names:
            return names[(step, slot)], "output"
        row = lookup(graph.steps[step].type)
        is_field = row is not None and row.name == "cedar.dynamics.NeuralField"
        return step, "activation" if (is_field and slot == "activation") else "output"

    for sink in sinks:
        source, read = element_of(sink.source, sink.source_slot)
        originals[sink.target]["inputs"].append(
            {"source": source, "read": read, "couplings": sink.couplings, "slot": sink.slot}
        )
    arch.metadata["placeholders"] = placeholders
    arch.metadata["sinks"] = sorted({s.target for s in sinks})
    arch.metadata["unsupported"] = unsupported
    arch.metadata["cedar_steps"] = originals
    return element_of
