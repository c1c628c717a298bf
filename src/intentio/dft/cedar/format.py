"""Reading a cedar file into a flat graph of steps and slot-to-slot edges (groups resolved)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import DFTError
from ..sigmoids import AbsSigmoid, ExpSigmoid, HeavisideSigmoid


class CedarFormatError(DFTError, ValueError):
    """A cedar file is malformed; the message names the file, the step and the field."""


class UnsupportedStepError(CedarFormatError):
    """A cedar file contains steps the engine cannot run (all of them are listed)."""

    def __init__(self, message: str, steps: list[tuple[str, str, str]]) -> None:
        super().__init__(message)
        self.steps = steps  # (name, type, location)


FIELD = "cedar.dynamics.NeuralField"
PRESHAPE = "cedar.dynamics.Preshape"
GAUSS_INPUT = "cedar.processing.sources.GaussInput"
BOOST = "cedar.processing.sources.Boost"
STATIC_GAIN = "cedar.processing.StaticGain"
PROJECTION = "cedar.processing.Projection"
CONVOLUTION = "cedar.processing.steps.Convolution"
MULTIPLY = ("cedar.processing.ComponentMultiply", "cedar.processing.steps.ComponentMultiply")
FLIP = "cedar.processing.Flip"
SUM = "cedar.processing.steps.Sum"
SIGMOIDS = {
    "cedar.aux.math.AbsSigmoid": AbsSigmoid,
    "cedar.aux.math.ExpSigmoid": ExpSigmoid,
    "cedar.aux.math.HeavisideSigmoid": HeavisideSigmoid,
}
COMPRESSION_IN = {"SUM": "sum", "AVERAGE": "mean", "MAXIMUM": "max", "MINIMUM": "min"}
COMPRESSION_OUT = {v: k for k, v in COMPRESSION_IN.items()}
BORDERS_IN = {"Zero": "zero", "Cyclic": "cyclic"}
BORDERS_OUT = {v: k for k, v in BORDERS_IN.items()}
DYNAMIC = (FIELD, PRESHAPE)
SOURCES = (GAUSS_INPUT, BOOST)
PROCESSING = (STATIC_GAIN, PROJECTION, CONVOLUTION, FLIP, SUM, *MULTIPLY)
OUTPUT_SLOTS = {
    FIELD: ("activation", "sigmoided activation"),
    PRESHAPE: ("activation",),
    GAUSS_INPUT: ("Gauss input",),
    BOOST: ("boost",),
}


class Obj:
    """A JSON object kept as its list of pairs (cedar repeats keys)."""

    def __init__(self, pairs: list[tuple[str, Any]]) -> None:
        self.pairs = pairs

    def get(self, key: str, default: Any = None) -> Any:
        for k, v in self.pairs:
            if k == key:
                return v
        return default

    def __contains__(self, key: str) -> bool:
        return any(k == key for k, _ in self.pairs)

    def items(self) -> list[tuple[str, Any]]:
        return list(self.pairs)


@dataclass
class Step:
    """One cedar step as read from the file."""

    name: str  # full name, group members as "group.member"
    type: str
    params: Obj
    location: str  # "root" or the group path, for messages
    kind: str = "step"  # "step" | "connector"


@dataclass
class Graph:
    """Steps and slot-level connections of a whole file, groups flattened."""

    path: str
    steps: dict[str, Step] = field(default_factory=dict)
    edges: list[tuple[str, str, str, str]] = field(default_factory=list)  # src, slot, dst, slot
    dt: float | None = None
    triggers: list[str] = field(default_factory=list)


def _read_json(path: Path) -> Obj:
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise CedarFormatError(f"{path}: cannot read the file ({exc.strerror})") from None
    except UnicodeDecodeError as exc:
        raise CedarFormatError(
            f"{path}: not UTF-8 text (byte offset {exc.start}); cedar writes UTF-8 JSON"
        ) from None
    try:
        root = json.loads(text, object_pairs_hook=Obj)
    except json.JSONDecodeError as exc:
        raise CedarFormatError(
            f"{path}: not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})"
        ) from None
    except RecursionError:
        raise CedarFormatError(f"{path}: the JSON is nested too deeply to read") from None
    if not isinstance(root, Obj) or ("steps" not in root and "groups" not in root):
        raise CedarFormatError(
            f"{path}: not a cedar architecture (no 'steps' or 'groups' at the top level)"
        )
    return root


def _parse_time(text: str, where: str) -> float:
    """'0.001 s' or '1 ms' -> milliseconds."""
    parts = str(text).split()
    try:
        value = float(parts[0])
    except (ValueError, IndexError):
        raise CedarFormatError(f"{where}: cannot read the time {text!r}") from None
    unit = parts[1] if len(parts) > 1 else "s"
    scale = {"s": 1000.0, "ms": 1.0, "us": 1e-3}.get(unit)
    if scale is None:
        raise CedarFormatError(f"{where}: unknown time unit {unit!r} in {text!r}")
    if not (math.isfinite(value) and value > 0):
        raise CedarFormatError(f"{where}: the time {text!r} must be a positive number")
    return value * scale


def _split(endpoint: str, where: str) -> tuple[str, str]:
    if not isinstance(endpoint, str) or "." not in endpoint:
        raise CedarFormatError(f"{where}: connection end {endpoint!r} is not 'step.slot'")
    name, slot = endpoint.rsplit(".", 1)
    return name, slot


def _collect(graph: Graph, obj: Obj, prefix: str, location: str) -> None:
    steps = obj.get("steps")
    if steps is not None:
        if not isinstance(steps, Obj):
            raise CedarFormatError(f"{graph.path}: 'steps' of {location} is not an object")
        for step_type, params in steps.items():
            if not isinstance(params, Obj) or not isinstance(params.get("name"), str):
                raise CedarFormatError(
                    f"{graph.path}: a step of type {step_type} in {location} has no 'name'"
                )
            name = prefix + params.get("name")
            if name in graph.steps:
                raise CedarFormatError(f"{graph.path}: two steps are named '{name}'")
            graph.steps[name] = Step(name, step_type, params, location)
    groups = obj.get("groups")
    group_names = set()
    if isinstance(groups, Obj):
        for group_name, group in groups.items():
            if not isinstance(group, Obj):
                raise CedarFormatError(f"{graph.path}: group '{group_name}' is not an object")
            group_names.add(group_name)
            inner = f"{prefix}{group_name}."
            connectors = group.get("connectors")
            if isinstance(connectors, Obj):
                for connector, is_input in connectors.items():
                    graph.steps[inner + connector] = Step(
                        inner + connector,
                        "connector",
                        Obj([("input", is_input)]),
                        f"group '{prefix}{group_name}'",
                        kind="connector",
                    )
            _collect(graph, group, inner, f"group '{prefix}{group_name}'")
    for i, c in enumerate(obj.get("connections") or []):
        where = f"{graph.path}: {location}, connection {i}"
        if not isinstance(c, Obj) or "source" not in c or "target" not in c:
            raise CedarFormatError(f"{where}: needs 'source' and 'target'")
        src, src_slot = _split(c.get("source"), where)
        dst, dst_slot = _split(c.get("target"), where)
        # "Group.connector" outside a group addresses the connector step inside it
        if src in group_names:
            src, src_slot = f"{src}.{src_slot}", "output"
        if dst in group_names:
            dst, dst_slot = f"{dst}.{dst_slot}", "input"
        graph.edges.append((prefix + src, src_slot, prefix + dst, dst_slot))
    triggers = obj.get("triggers")
    if isinstance(triggers, Obj):
        for trigger_type, params in triggers.items():
            if trigger_type.endswith("LoopedTrigger") and isinstance(params, Obj):
                where = f"{graph.path}: trigger '{params.get('name')}'"
                dt = _parse_time(params.get("step size", "0.001 s"), where)
                graph.triggers.append(f"{params.get('name')}: {dt:g} ms")
                if graph.dt is None:
                    graph.dt = dt
