"""From a cedar step graph to an Architecture: every path from a field or source through
processing steps to a field becomes one connection with a chain of couplings."""

from __future__ import annotations

import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..architecture import Architecture
from ..couplings import ComponentMultiply, Coupling, FieldConvolution, Flip, StaticGain
from ..element import Element
from ..errors import DFTError
from ..sources import ExternalInput
from .format import (
    CONVOLUTION,
    DYNAMIC,
    FIELD,
    MULTIPLY,
    OUTPUT_SLOTS,
    PROCESSING,
    SOURCES,
    CedarFormatError,
    Graph,
    Obj,
    UnsupportedStepError,
    _collect,
    _read_json,
)
from .values import _border, _coupling, _element


@dataclass
class _Path:
    """One route from a source element to a target, with the couplings met on the way."""

    source: str
    read: str
    couplings: list[Coupling]
    target: str
    slot: str


def _paths(
    graph: Graph,
    start: str,
    slot: str,
    couplings: list[Coupling],
    seen: tuple[str, ...],
    resolved: dict[str, Element],
    coupling_of: dict[str, Coupling | None],
    sinks: list[str],
) -> Iterator[tuple[list[Coupling], str, str]]:
    """Follow edges out of ``start.slot`` through processing steps to dynamic elements."""
    for src, src_slot, dst, dst_slot in graph.edges:
        if src != start or src_slot != slot:
            continue
        if dst not in graph.steps:
            raise CedarFormatError(
                f"{graph.path}: a connection goes to '{dst}.{dst_slot}', but there is no step "
                f"named '{dst}'"
            )
        step = graph.steps[dst]
        if step.type in DYNAMIC:
            yield couplings, dst, dst_slot
            continue
        if step.type not in PROCESSING and step.kind != "connector":
            sinks.append(dst)  # an unsupported step consumes this: a placeholder sink
            continue
        if dst in seen:
            raise CedarFormatError(
                f"{graph.path}: processing steps form a loop through '{dst}' with no field in it"
            )
        chain = list(couplings)
        if step.type == CONVOLUTION and dst_slot == "kernel":
            continue  # handled from the matrix side
        if step.type in MULTIPLY:
            operands = [(s, ss) for s, ss, d, _ in graph.edges if d == dst]
            carrier = _product_carrier(graph, dst, operands, resolved)
            if operands[carrier] != (start, slot):
                continue
            for other, _ in operands[:carrier] + operands[carrier + 1 :]:
                chain.append(ComponentMultiply(other))
            chain_coupling = None
        elif step.type == CONVOLUTION:
            kernel_sources = [s for s, _, d, ds in graph.edges if d == dst and ds == "kernel"]
            if kernel_sources:
                if kernel_sources[0] not in resolved:
                    raise CedarFormatError(
                        f"{graph.path}: the kernel of convolution '{dst}' must come directly "
                        "from a field or source"
                    )
                mode = (step.params.get("convolution") or Obj([])).get("mode", "Same")
                chain_coupling = FieldConvolution(
                    kernel_sources[0],
                    mode="full" if mode == "Full" else "same",
                    border=_border(step.params.get("convolution"), f"step '{dst}'"),
                )
            else:
                chain_coupling = coupling_of[dst]
        else:
            chain_coupling = coupling_of.get(dst)
        if chain_coupling is not None:
            chain.append(chain_coupling)
        yield from _paths(
            graph,
            dst,
            _any_output_slot(graph, dst, "output"),
            chain,
            (*seen, dst),
            resolved,
            coupling_of,
            sinks,
        )


def _product_carrier(
    graph: Graph, name: str, operands: list[tuple[str, str]], resolved: dict[str, Element]
) -> int:
    """Which operand of a ComponentMultiply carries the product along its path; every other
    must be an element's output, read each step. cedar multiplies 0-D operands as scalars in
    any order, so the carrier is the one that is not an element output, else the largest."""

    def direct(operand: tuple[str, str]) -> bool:
        source, slot = operand
        return source in resolved and slot != "activation"

    indirect = [i for i, o in enumerate(operands) if not direct(o)]
    if len(indirect) > 1:
        listing = ", ".join(f"'{s}.{ss}'" for s, ss in (operands[i] for i in indirect))
        raise CedarFormatError(
            f"{graph.path}: step '{name}' (ComponentMultiply) multiplies {listing}; at most one "
            "operand may come through other processing steps or a field's 'activation' slot, "
            "the others must be a field's sigmoided activation or a source's output"
        )
    if indirect:
        return indirect[0]
    sizes = [int(np.prod(resolved[s].shape)) for s, _ in operands]
    return sizes.index(max(sizes))


def _any_output_slot(graph: Graph, name: str, default: str) -> str:
    """Processing steps have one output slot; take the name the file uses."""
    for src, src_slot, _, _ in graph.edges:
        if src == name:
            return src_slot
    return default


def load_cedar(
    path: str | os.PathLike, unknown: str = "error", seed: int | None = 0, dt: float | None = None
) -> Architecture:
    """Read a cedar architecture file into an :class:`Architecture`.

    ``unknown="error"`` refuses steps the engine cannot run (listing all of them);
    ``unknown="external"`` replaces each by an ExternalInput the host can feed. ``dt`` defaults
    to the first LoopedTrigger's step size (1 ms if the file has none).
    Facts about the import are in ``architecture.metadata``.
    """
    if unknown not in ("error", "external"):
        raise ValueError("unknown must be 'error' or 'external'")
    path = Path(path)
    graph = Graph(str(path))
    _collect(graph, _read_json(path), "", "root")
    known = set(DYNAMIC) | set(SOURCES) | set(PROCESSING) | {"connector"}
    unsupported = [
        (s.name, s.type, s.location) for s in graph.steps.values() if s.type not in known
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
        placeholders=[],
    )
    resolved: dict[str, Element] = {}
    for step in graph.steps.values():
        if step.type in DYNAMIC or step.type in SOURCES:
            resolved[step.name] = arch.add(_element(step, str(path)))
    coupling_of = {
        s.name: _coupling(s, str(path)) for s in graph.steps.values() if s.type in PROCESSING
    }
    paths: list[_Path] = []
    sinks: list[str] = []
    placeholders = {name for name, _, _ in unsupported}
    for name in list(graph.steps):
        if name not in resolved and name not in placeholders:
            continue
        step = graph.steps[name]
        slots = OUTPUT_SLOTS.get(step.type)
        for src, src_slot, _, _ in list(graph.edges):
            if src != name:
                continue
            if slots is not None and src_slot not in slots:
                raise CedarFormatError(
                    f"{path}: step '{name}' ({step.type}) has no output slot '{src_slot}'; "
                    f"its outputs are {list(slots)}"
                )
        for slot in dict.fromkeys(s for src, s, _, _ in graph.edges if src == name):
            read = "activation" if (step.type == FIELD and slot == "activation") else "output"
            for couplings, target, target_slot in _paths(
                graph, name, slot, [], (name,), resolved, coupling_of, sinks
            ):
                paths.append(_Path(name, read, couplings, target, target_slot))
    for p in paths:
        if p.source not in resolved:  # an unsupported step feeding fields: placeholder
            resolved[p.source] = arch.add(ExternalInput(p.source, _shape_into(arch, p)))
            arch.metadata["placeholders"].append(
                {
                    "name": p.source,
                    "type": graph.steps[p.source].type,
                    "shape": list(resolved[p.source].shape),
                }
            )
    arch.metadata["sinks"] = sorted(set(sinks))
    for p in paths:
        slot = "peak detector" if p.slot == "peak detector" else "input"
        if p.slot not in ("input", "peak detector"):
            raise CedarFormatError(
                f"{path}: connection into '{p.target}.{p.slot}': fields have the input slot "
                "'input' (preshapes also 'peak detector')"
            )
        try:
            arch.connect(p.source, p.target, *p.couplings, read=p.read, slot=slot)
        except DFTError as exc:
            raise CedarFormatError(f"{path}: {exc}") from None
    return arch


def _shape_into(arch: Architecture, p: _Path) -> tuple[int, ...]:
    """The shape a placeholder must have so that its path fits the target (no couplings that
    change shape: those cannot be inverted)."""
    target = arch[p.target]
    for c in p.couplings:
        if not isinstance(c, (StaticGain, Flip)):
            raise CedarFormatError(
                f"cannot infer the shape of placeholder '{p.source}': it reaches "
                f"'{p.target}' through a {type(c).__name__}; replace the step by a GaussInput "
                "or remove it"
            )
    return target.shape if p.slot == "input" else ()
