"""Reading a cedar file into a flat graph of steps and slot-to-slot edges (groups resolved)."""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import DFTError


class CedarFormatError(DFTError, ValueError):
    """A cedar file is malformed; the message names the file, the step and the field."""


class UnsupportedStepError(CedarFormatError):
    """A cedar file contains steps the engine cannot run (all of them are listed)."""

    def __init__(self, message: str, steps: list[tuple[str, str, str]]) -> None:
        super().__init__(message)
        self.steps = steps  # (name, type, location)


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
    if not isinstance(root, Obj) or not any(k in root for k in ("steps", "groups", "networks")):
        raise CedarFormatError(
            f"{path}: not a cedar architecture (no 'steps' or 'groups' at the top level)"
        )
    return root


TIME_UNITS = {"s": 1000.0, "ms": 1.0, "us": 1e-3}
FAKE_DT_MODES = ("fake deltaT", "simulated")  # loop modes that integrate with a fixed fake step


def _parse_time(text: str, where: str) -> float:
    """'0.001 s', '1 ms' or '1' -> milliseconds (cedar's time parameters default to ms)."""
    match = re.fullmatch(r"\s*([-+0-9.eE]+)\s*([a-z]*)\s*", str(text))
    try:
        value = float(match.group(1)) if match else float("nan")
    except ValueError:
        value = float("nan")
    if not math.isfinite(value):
        raise CedarFormatError(f"{where}: cannot read the time {text!r}") from None
    unit = match.group(2) or "ms"
    scale = TIME_UNITS.get(unit)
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


def _groups(obj: Obj) -> list[tuple[str, Any]]:
    pairs = []
    for key in ("groups", "networks"):
        groups = obj.get(key)
        if isinstance(groups, Obj):
            pairs.extend(groups.items())
    return pairs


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
    group_names = set()
    # "networks" is the older name of "groups"; cedar still reads both
    for group_name, group in _groups(obj):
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
                dt, how = _trigger_step(
                    params, obj, f"{graph.path}: trigger '{params.get('name')}'"
                )
                graph.triggers.append(f"{params.get('name')}: {dt:g} ms{how}")
                if graph.dt is None:
                    graph.dt = dt


def _trigger_step(trigger: Obj, group: Obj, where: str) -> tuple[float, str]:
    """The Euler step a LoopedTrigger sends, in ms, and how it was found. cedar 6.1 files set
    the loop mode for the whole architecture ("loop mode" and "simulation euler step" next to
    the steps); older ones per trigger. In the fake-deltaT mode cedar integrates with that
    fake Euler step, not with the trigger's period; otherwise with the period ("default CPU
    step" when the trigger uses it)."""
    global_mode = group.get("loop mode")
    mode = str(global_mode if global_mode is not None else trigger.get("loop mode", "Fixed"))
    if mode in FAKE_DT_MODES:
        keys = [("fake Euler step size", trigger), ("simulation euler step", group)]
        if global_mode is not None:
            keys.reverse()
        for key, owner in keys:
            if key in owner:
                return _parse_time(owner.get(key), f"{where} '{key}'"), f" ({mode}: {key})"
    if str(trigger.get("use default CPU step", "false")) == "true" and "default CPU step" in group:
        step = _parse_time(group.get("default CPU step"), f"{where} 'default CPU step'")
        return step, " (default CPU step)"
    if "step size" not in trigger and "LoopTime" in trigger:  # cedar's oldest trigger format
        return _parse_time(trigger.get("LoopTime"), f"{where} 'LoopTime'"), ""
    return _parse_time(trigger.get("step size", "1 ms"), f"{where} 'step size'"), ""
