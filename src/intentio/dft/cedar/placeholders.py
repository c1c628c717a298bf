"""Unsupported cedar steps loaded with ``unknown="external"``: an ExternalInput for each output
slot in use, the step itself kept (parameters and inputs) so that saving writes it back."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from ..architecture import Architecture
from ..couplings import ComponentMultiply, Flip, StaticGain
from ..sources import ExternalInput
from .format import CedarFormatError, Step
from .steps import lookup

if TYPE_CHECKING:
    from .loading import Context, Route

SHAPE_KEEPING = (StaticGain, Flip)


def _shape_from_parameters(step: Step) -> tuple[int, ...] | None:
    sizes = step.params.get("sizes")
    if isinstance(sizes, list):
        try:
            return tuple(int(float(s)) for s in sizes)
        except ValueError:
            return None
    if str(step.params.get("dimensionality", "")).strip() == "0":
        return ()
    return None


def _shape_from_consumers(arch: Architecture, routes: list[Route]) -> dict[tuple, list[str]]:
    """Shapes the targets expect, where the couplings on the way keep the shape."""
    shapes: dict[tuple, list[str]] = {}
    for r in routes:
        if r.target not in arch or arch[r.target].kind == "processing":
            continue
        target = arch[r.target]
        if not all(
            isinstance(c, SHAPE_KEEPING)
            or (
                isinstance(c, ComponentMultiply)
                and c.other in arch
                and arch[c.other].shape == target.shape
            )
            for c in r.couplings
        ):
            continue
        shape = target.shape if r.slot == "input" else ()
        shapes.setdefault(tuple(shape), []).append(f"'{r.target}.{r.slot}'")
    return shapes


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
        slots = list(dict.fromkeys(r.source_slot for r in routes if r.source == name))
        slots += [s.source_slot for s in sinks if s.source == name and s.source_slot not in slots]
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
        originals[name] = {"type": step.type, "params": step.params, "inputs": [], "outputs": {}}
        for slot in slots:
            element = name if len(slots) == 1 else f"{name}.{slot}"
            shape, how = _placeholder_shape(ctx, arch, step, slot, routes)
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


def _placeholder_shape(
    ctx: Context, arch: Architecture, step: Step, slot: str, routes: list[Route]
) -> tuple[tuple[int, ...], str]:
    own = _shape_from_parameters(step)
    if own is not None:
        return own, "its parameters"
    mine = [r for r in routes if r.source == step.name and r.source_slot == slot]
    shapes = _shape_from_consumers(arch, mine)
    if len(shapes) == 1:
        shape, targets = next(iter(shapes.items()))
        return shape, f"its consumer(s) {', '.join(targets)}"
    if len(shapes) > 1:
        listing = "; ".join(f"{list(s)} for {', '.join(t)}" for s, t in shapes.items())
        raise CedarFormatError(
            f"{ctx.path}: unsupported step '{step.name}' ({step.type}) feeds, from its slot "
            f"'{slot}', targets that expect different shapes ({listing}); its placeholder "
            "cannot take one shape. Give the step a 'sizes' parameter or feed the targets "
            "through steps of their own"
        )
    return (), "nothing (no parameter or consumer gives a shape): 0-D assumed"
