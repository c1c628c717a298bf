"""From a cedar step graph to an Architecture.

Elements are the steps the table calls dynamic or source, the processing steps that must see
all their inputs at once, and placeholders for unsupported steps. Every path from an element
through linear processing steps (and group connectors) to an element becomes one connection
with the chain of couplings met on the way.
"""

from __future__ import annotations

import os
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from ..architecture import Architecture
from ..couplings import Coupling, Projection
from ..element import Element
from ..errors import DFTError
from .context import Context, decide_roles, element_slot, out_slots
from .format import CedarFormatError, Graph, Step, UnsupportedStepError, _collect, _read_json
from .placeholders import add_placeholders
from .steps import lookup


@dataclass
class Route:
    """One path from an element's output slot to an input slot of a target step."""

    source: str  # step name
    source_slot: str
    couplings: list[Coupling]
    target: str
    slot: str


def _walk(
    ctx: Context,
    roles: dict[str, str],
    start: str,
    slot: str,
    couplings: list[Coupling],
    seen: tuple[str, ...],
    sinks: list[Route],
) -> Iterator[tuple[list[Coupling], str, str]]:
    """Follow edges out of ``start.slot`` through coupling steps to elements."""
    graph = ctx.graph
    for src, src_slot, dst, dst_slot in graph.edges:
        if src != start or src_slot != slot:
            continue
        step = graph.steps[dst]
        role = roles[dst]
        if role == "element":
            yield couplings, dst, element_slot(ctx, dst, dst_slot, (src, src_slot))
            continue
        if role == "unsupported":
            sinks.append(Route("", "", list(couplings), dst, dst_slot))
            continue
        if dst in seen:
            raise CedarFormatError(
                f"{ctx.path}: processing steps form a loop through '{dst}' with no field in it"
            )
        for out_slot in out_slots(graph, dst):
            if role == "connector":
                added: list[Coupling] | None = []
            else:
                row = lookup(step.type)
                ctx.arriving = (src, src_slot)
                try:
                    if row.route is not None:
                        added = row.route(ctx, step, dst_slot, out_slot)
                    else:
                        made = row.read(step, ctx.path, dst_slot, out_slot)
                        added = [] if made is None else [made]
                except CedarFormatError:
                    raise
                except DFTError as exc:
                    raise CedarFormatError(
                        f"{ctx.path}: step '{dst}' ({step.type}): {exc}"
                    ) from None
                except (TypeError, ValueError, AttributeError, KeyError) as exc:
                    raise wrong_type(ctx.path, step, exc) from None
            if added is None:
                continue  # another input of this step carries the path
            yield from _walk(ctx, roles, dst, out_slot, [*couplings, *added], (*seen, dst), sinks)


def load_cedar(
    path: str | os.PathLike, unknown: str = "error", seed: int | None = 0, dt: float | None = None
) -> Architecture:
    """Read a cedar architecture file into an :class:`Architecture`.

    ``unknown="error"`` refuses steps the engine cannot run (listing all of them);
    ``unknown="external"`` replaces each by an ExternalInput the host can feed (one per output
    slot in use; see ``metadata["placeholders"]``) and keeps the step itself, so
    :func:`save_cedar` writes it back unchanged. ``dt`` defaults to the first LoopedTrigger's
    Euler step (1 ms if the file has none). Facts about the import are in
    ``architecture.metadata``.
    """
    if unknown not in ("error", "external"):
        raise ValueError("unknown must be 'error' or 'external'")
    path = Path(path)
    graph = Graph(str(path))
    _collect(graph, _read_json(path), "", "root")
    unsupported = [
        (s.name, s.type, s.location)
        for s in graph.steps.values()
        if s.kind != "connector" and lookup(s.type) is None
    ]
    if unsupported and unknown == "error":
        listing = "\n".join(f"  - '{n}' ({t}) in {loc}" for n, t, loc in unsupported)
        raise UnsupportedStepError(
            f"{path}: {len(unsupported)} step(s) cannot run in intentio:\n{listing}\n"
            "Remove them, or load with unknown='external' to feed them from Python.",
            unsupported,
        )
    for src, _, dst, _ in graph.edges:
        for name in (src, dst):
            if name not in graph.steps:
                raise CedarFormatError(
                    f"{path}: a connection refers to step '{name}', which does not exist"
                )
    arch = Architecture(dt=dt if dt is not None else (graph.dt or 1.0), seed=seed)
    arch.metadata.update(
        source=str(path),
        dt_from=(
            "argument"
            if dt is not None
            else (f"trigger {graph.triggers[0]}" if graph.triggers else "default (1 ms)")
        ),
        triggers=graph.triggers,
    )
    ctx = Context(str(path), graph)
    ctx.element_steps = {
        s.name
        for s in graph.steps.values()
        if s.kind != "connector"
        and (lookup(s.type) is None or lookup(s.type).role in ("dynamic", "source"))
    }
    roles = decide_roles(ctx)
    _check_output_slots(ctx, roles)
    routes: list[Route] = []
    sinks: list[Route] = []
    for name, role in roles.items():
        if role not in ("element", "unsupported"):
            continue
        for slot in out_slots(graph, name):
            found: list[Route] = []
            for couplings, target, target_slot in _walk(ctx, roles, name, slot, [], (name,), found):
                routes.append(Route(name, slot, couplings, target, target_slot))
            for sink in found:
                sinks.append(Route(name, slot, sink.couplings, sink.target, sink.slot))
    operands = _operand_counts(ctx, roles, routes)
    for name, role in roles.items():
        if role == "element" and lookup(graph.steps[name].type) is not None:
            arch.add(_read_element(ctx, graph.steps[name], operands.get(name)))
    element_of = add_placeholders(arch, ctx, roles, routes, sinks)
    _connect(arch, ctx, routes, element_of)
    return arch


def _operand_counts(ctx: Context, roles: dict[str, str], routes: list[Route]) -> dict[str, int]:
    """For each element with a slot per operand, how many numbered slots it needs: one per
    cedar operand when some operand is reached by several paths (their sum), else 0 (the
    single slot 'operands', each path one factor; the routes are renamed to it)."""
    counts = {}
    for name, role in roles.items():
        row = ctx.row(name) if role == "element" else None
        if row is None or not row.operand_slots:
            continue
        into = [r for r in routes if r.target == name]
        if len(into) == len({r.slot for r in into}):
            for r in into:
                r.slot = "operands"
            counts[name] = 0
        else:
            counts[name] = len(ctx.operands(name, None))
    return counts


def _read_element(ctx: Context, step: Step, operands: int | None = None) -> Element:
    row = lookup(step.type)
    read = row.read_element if (row.read_element and not row.element) else row.read
    more = {"operands": operands or 0} if row.operand_slots else {}
    try:
        return read(step, ctx.path, **more)
    except CedarFormatError:
        raise
    except DFTError as exc:
        raise CedarFormatError(f"{ctx.path}: step '{step.name}' ({step.type}): {exc}") from None
    except (TypeError, ValueError, AttributeError, KeyError) as exc:
        raise wrong_type(ctx.path, step, exc) from None


def wrong_type(path: str, step: Step, exc: Exception) -> CedarFormatError:
    """A value of the wrong type met while reading a step (a string where a list or a number
    belongs, a list where an object does), as a located error with the fix."""
    return CedarFormatError(
        f"{path}: step '{step.name}' ({step.type}): a value has the wrong type ({exc}); cedar "
        'writes numbers as strings ("5"), sizes and sigmas as lists (["50"]), kernels and '
        "sigmoids as objects"
    )


def _check_output_slots(ctx: Context, roles: dict[str, str]) -> None:
    for src, src_slot, _, _ in ctx.graph.edges:
        step = ctx.graph.steps[src]
        row = lookup(step.type) if step.kind != "connector" else None
        if row is not None and row.outputs and not _slot_allowed(row.outputs, src_slot):
            raise CedarFormatError(
                f"{ctx.path}: step '{src}' ({step.type}) has no output slot '{src_slot}'; "
                f"its outputs are {list(row.outputs)}"
            )


def _slot_allowed(outputs: tuple[str, ...], slot: str) -> bool:
    """Slots named ``'<prefix> *'`` in the table stand for numbered slots (``output 0`` ...)."""
    for name in outputs:
        if name == slot or (name.endswith("*") and slot.startswith(name[:-1])):
            return True
    return False


def _connect(arch: Architecture, ctx: Context, routes: list[Route], element_of) -> None:
    """Connect every route; those into a processing element before those out of it (its
    shape comes from its inputs)."""
    resolved = [(r, *element_of(r.source, r.source_slot)) for r in routes]
    pending_into = Counter(r.target for r, _, _ in resolved if arch[r.target].kind == "processing")
    waiting = resolved
    while waiting:
        ready = [w for w in waiting if all(pending_into[d] == 0 for d in _reads(w))]
        if not ready:
            names = sorted({w[1] for w in waiting})
            raise CedarFormatError(
                f"{ctx.path}: processing steps {names} feed each other without a field in between"
            )
        for r, source, read in ready:
            _connect_one(arch, ctx, r, source, read)
            if arch[r.target].kind == "processing":
                pending_into[r.target] -= 1
        waiting = [w for w in waiting if w not in ready]


def _reads(waiting: tuple[Route, str, str]) -> list[str]:
    """The elements whose shape a route needs: its source and what its couplings read."""
    route, source, _ = waiting
    names = [source]
    for coupling in route.couplings:
        names += [e if isinstance(e, str) else e.name for e in coupling.referenced_elements()]
    return names


def _connect_one(arch: Architecture, ctx: Context, r: Route, source: str, read: str) -> None:
    target = arch[r.target]
    if r.slot not in target.input_slots:
        raise CedarFormatError(
            f"{ctx.path}: connection into '{r.target}.{r.slot}': "
            f"{type(target).__name__} '{r.target}' has the input slots "
            f"{list(target.input_slots)}"
        )
    try:
        couplings, reason = _as_cedar_reinitialises(arch, arch[source].shape, r.couplings)
    except DFTError as exc:
        raise CedarFormatError(f"{ctx.path}: route '{source}' -> '{r.target}': {exc}") from None
    if reason:
        arch.metadata.setdefault("inactive", []).append(
            {"source": source, "target": f"{r.target}.{r.slot}", "reason": reason}
        )
        return
    try:
        arch.connect(source, target, *couplings, read=read, slot=r.slot)
    except DFTError as exc:
        raise CedarFormatError(f"{ctx.path}: {exc}") from None


def _as_cedar_reinitialises(arch: Architecture, shape: tuple[int, ...], couplings):
    """The couplings as cedar runs them, and why it would pass nothing ('' if it does). A
    Projection whose saved mapping does not fit its input is re-initialised by cedar to drop
    every input dimension: valid (a full compression) for a 0-D output, otherwise the step
    stays in its error state and its output at zero."""
    out = []
    for c in couplings:
        if isinstance(c, Projection) and len(c.dimension_mapping) != len(shape):
            if c.output_sizes:
                return out, (
                    f"its Projection has a {len(c.dimension_mapping)}-entry mapping for a "
                    f"{len(shape)}-D input (cedar marks such a step invalid)"
                )
            c = Projection([None] * len(shape), (), c.compression)
        out.append(c)
        shape = tuple(c.resolve_shape(shape, arch))
    return out, ""
