"""cedar's JSON architecture files: ``load_cedar`` and ``save_cedar``.

cedar stores an architecture as ``steps`` (one JSON key per step *type*, repeated for every
instance, so objects are read as lists of pairs), nested ``groups`` with ``connectors``,
``connections`` between ``"step.slot"`` strings, and ``triggers`` whose Euler step becomes
``dt``. All numbers are strings. In cedar, gains, projections and convolutions are steps of
their own; the engine treats them as couplings, so every path from a field or source through
processing steps to a field becomes one :class:`~intentio.dft.Connection`.

Steps the engine cannot run are refused in one :class:`UnsupportedStepError` that lists them
all, or, with ``unknown="external"``, replaced by an :class:`~intentio.dft.ExternalInput` of
the shape their consumer expects (listed in ``architecture.metadata["placeholders"]``).
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .architecture import Architecture, Connection
from .couplings import (
    DROPPED,
    ComponentMultiply,
    Convolution,
    Coupling,
    FieldConvolution,
    Flip,
    Projection,
    StaticGain,
)
from .element import Element
from .errors import DFTError
from .field import NeuralField
from .kernels import BoxKernel, GaussKernel, Kernel
from .memory import Preshape
from .sigmoids import AbsSigmoid, ExpSigmoid, HeavisideSigmoid, Sigmoid
from .sources import Boost, ExternalInput, GaussInput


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


# -- reading ------------------------------------------------------------------------------------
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
    try:
        root = json.loads(text, object_pairs_hook=Obj)
    except json.JSONDecodeError as exc:
        raise CedarFormatError(
            f"{path}: not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})"
        ) from None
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


# -- values -------------------------------------------------------------------------------------
def _number(step: Step, key: str, default: Any = None, path: str = "") -> float:
    value = step.params.get(key, default)
    if value is None:
        raise CedarFormatError(f"{path}: step '{step.name}' ({step.type}) has no '{key}'")
    try:
        return float(value)
    except (TypeError, ValueError):
        raise CedarFormatError(
            f"{path}: step '{step.name}' field '{key}' should be a number, got {value!r}"
        ) from None


def _flag(value: Any) -> bool:
    return str(value).lower() == "true"


def _numbers(value: Any, where: str) -> list[float]:
    if value in (None, ""):
        return []
    if isinstance(value, (str, int, float)):
        value = [value]
    try:
        return [float(v) for v in value]
    except (TypeError, ValueError):
        raise CedarFormatError(f"{where}: expected a list of numbers, got {value!r}") from None


def _sizes(step: Step, path: str, key: str = "sizes") -> tuple[int, ...]:
    where = f"{path}: step '{step.name}' field '{key}'"
    if key not in step.params:
        raise CedarFormatError(f"{path}: step '{step.name}' ({step.type}) has no '{key}'")
    sizes = _numbers(step.params.get(key), where)
    dims = step.params.get("dimensionality")
    if dims is not None and int(float(dims)) != len(sizes):
        raise CedarFormatError(
            f"{where}: {len(sizes)} sizes for dimensionality {dims}; give one size per dimension"
        )
    return tuple(int(s) for s in sizes)


def _kernels(obj: Any, where: str) -> list[Kernel]:
    if obj in (None, ""):
        return []
    if not isinstance(obj, Obj):
        raise CedarFormatError(f"{where}: kernels must be an object")
    out: list[Kernel] = []
    for kernel_type, p in obj.items():
        if kernel_type == "cedar.aux.kernel.Gauss":
            sigmas = _numbers(p.get("sigmas"), where)
            shifts = _numbers(p.get("shifts"), where) or [0.0] * len(sigmas)
            out.append(
                GaussKernel(
                    float(p.get("amplitude", 1)),
                    sigmas=sigmas,
                    normalize=_flag(p.get("normalize", "true")),
                    limit=float(p.get("limit", 5)),
                    shifts=shifts,
                )
            )
        elif kernel_type == "cedar.aux.kernel.Box":
            out.append(
                BoxKernel(float(p.get("amplitude", 1)), [int(float(w)) for w in p.get("widths")])
            )
        else:
            raise CedarFormatError(
                f"{where}: kernel type {kernel_type} is not supported "
                "(use cedar.aux.kernel.Gauss or cedar.aux.kernel.Box)"
            )
    return out


def _sigmoid(obj: Any, where: str, default: Sigmoid) -> Sigmoid:
    if not isinstance(obj, Obj):
        return default
    kind = obj.get("type")
    if kind not in SIGMOIDS:
        raise CedarFormatError(
            f"{where}: sigmoid type {kind!r} is not supported; use one of {sorted(SIGMOIDS)}"
        )
    return SIGMOIDS[kind](
        beta=float(obj.get("beta", default.beta)),
        threshold=float(obj.get("threshold", default.threshold)),
    )


def _border(obj: Any, where: str) -> str:
    if not isinstance(obj, Obj):
        return "zero"
    border = obj.get("borderType", "Zero")
    if border not in BORDERS_IN:
        raise CedarFormatError(
            f"{where}: borderType {border!r} is not supported; use 'Zero' or 'Cyclic'"
        )
    mode = obj.get("mode", "Same")
    if mode not in ("Same", "Full"):
        raise CedarFormatError(f"{where}: convolution mode {mode!r} is not supported")
    return BORDERS_IN[border]


def _element(step: Step, path: str) -> Element:
    where = f"{path}: step '{step.name}'"
    p = step.params
    if step.type == FIELD:
        if _flag(p.get("activation as output", "false")):
            raise CedarFormatError(f"{where}: 'activation as output' = true is not supported")
        return NeuralField(
            step.name,
            sizes=_sizes(step, path),
            tau=_number(step, "time scale", 100, path),
            resting_level=_number(step, "resting level", -5, path),
            sigmoid=_sigmoid(p.get("sigmoid"), where, AbsSigmoid(beta=100.0)),
            lateral_kernels=_kernels(p.get("lateral kernels"), f"{where} 'lateral kernels'"),
            global_inhibition=_number(step, "global inhibition", -0.01, path),
            input_noise_gain=_number(step, "input noise gain", 0.1, path),
            border=_border(p.get("lateral kernel convolution"), where),
        )
    if step.type == PRESHAPE:
        sigmoid = _sigmoid(p.get("sigmoid"), where, AbsSigmoid(beta=1000.0, threshold=0.5))
        return Preshape(
            step.name,
            sizes=_sizes(step, path),
            tau_build=_number(step, "time scale build up", 100, path),
            tau_decay=_number(step, "time scale decay", 1000, path),
            threshold=sigmoid.threshold,
            beta=sigmoid.beta,
        )
    if step.type == GAUSS_INPUT:
        sizes = _sizes(step, path)
        sigmas = _numbers(p.get("sigma"), f"{where} field 'sigma'")
        centers = _numbers(p.get("centers"), f"{where} field 'centers'")
        if len(sigmas) != len(sizes) or len(centers) != len(sizes):
            raise CedarFormatError(
                f"{where}: {len(sizes)} sizes but {len(centers)} centers and {len(sigmas)} "
                "sigmas; give one of each per dimension"
            )
        return GaussInput(
            step.name,
            sizes=sizes,
            amplitude=_number(step, "amplitude", 1, path),
            centers=centers,
            sigmas=sigmas,
            cyclic=_flag(p.get("cyclic", "false")),
        )
    if step.type == BOOST:
        return Boost(step.name, _number(step, "strength", 1, path), _flag(p.get("active", "true")))
    raise AssertionError(step.type)


def _coupling(step: Step, path: str) -> Coupling | None:
    """The coupling a processing step stands for (None: identity)."""
    where = f"{path}: step '{step.name}'"
    p = step.params
    if step.type == STATIC_GAIN:
        return StaticGain(_number(step, "gain factor", 1, path))
    if step.type == PROJECTION:
        raw = p.get("dimension mapping")
        mapping: list[int | None] = []
        if isinstance(raw, Obj):
            pairs = sorted(((int(k), int(float(v))) for k, v in raw.items()))
            if [k for k, _ in pairs] != list(range(len(pairs))):
                raise CedarFormatError(f"{where}: 'dimension mapping' keys must be 0, 1, ...")
            mapping = [None if v == DROPPED else v for _, v in pairs]
        compression = p.get("compression type", "SUM")
        if compression not in COMPRESSION_IN:
            raise CedarFormatError(
                f"{where}: 'compression type' {compression!r} is not one of "
                f"{sorted(COMPRESSION_IN)}"
            )
        return Projection(
            mapping,
            [int(s) for s in _numbers(p.get("output dimension sizes"), where)],
            COMPRESSION_IN[compression],
        )
    if step.type == CONVOLUTION:
        return Convolution(
            _kernels(p.get("kernels"), f"{where} 'kernels'"),
            border=_border(p.get("convolution"), where),
        )
    if step.type == FLIP:
        return Flip(
            (
                _flag(p.get("flip first dimension", "true")),
                _flag(p.get("flip second dimension", "true")),
            )
        )
    return None  # Sum and connectors pass their input on


# -- turning the step graph into connections ----------------------------------------------------
@dataclass
class _Path:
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
            # the first operand in the file carries the product; the others must be elements
            operands = [(s, ss) for s, ss, d, _ in graph.edges if d == dst]
            if operands[0] != (start, slot):
                continue
            for other, other_slot in operands[1:]:
                if other not in resolved or other_slot == "activation":
                    raise CedarFormatError(
                        f"{graph.path}: step '{dst}' multiplies by '{other}.{other_slot}'; "
                        "every operand but the first must be a field's sigmoided activation or "
                        "a source's output"
                    )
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


# -- writing ------------------------------------------------------------------------------------
def _s(value: float) -> str:
    return repr(float(value)) if not float(value).is_integer() else str(int(value))


def _list(values) -> list[str] | str:
    values = list(values)
    return [_s(v) for v in values] if values else ""


def _kernel_json(kernel: Kernel) -> tuple[str, dict]:
    if isinstance(kernel, GaussKernel):
        return "cedar.aux.kernel.Gauss", {
            "dimensionality": str(kernel.dimensionality),
            "anchor": ["0"] * kernel.dimensionality,
            "amplitude": _s(kernel.amplitude),
            "sigmas": _list(kernel.sigmas),
            "normalize": "true" if kernel.normalize else "false",
            "shifts": _list(kernel.shifts),
            "limit": _s(kernel.limit),
        }
    if isinstance(kernel, BoxKernel):
        return "cedar.aux.kernel.Box", {
            "dimensionality": str(kernel.dimensionality),
            "anchor": ["0"] * kernel.dimensionality,
            "amplitude": _s(kernel.amplitude),
            "widths": _list(kernel.widths),
        }
    raise CedarFormatError(f"kernel {kernel!r} has no cedar equivalent")


class _Pairs(list):
    """A list of (key, value) pairs that json writes as an object with repeated keys."""


def _encode(value: Any, indent: int = 0) -> str:
    pad, inner = "    " * indent, "    " * (indent + 1)
    if isinstance(value, (_Pairs, dict)):
        items = value if isinstance(value, _Pairs) else list(value.items())
        if not items:
            return "{}"
        body = ",\n".join(f"{inner}{json.dumps(k)}: {_encode(v, indent + 1)}" for k, v in items)
        return "{\n" + body + "\n" + pad + "}"
    if isinstance(value, list):
        if not value:
            return "[]"
        body = ",\n".join(inner + _encode(v, indent + 1) for v in value)
        return "[\n" + body + "\n" + pad + "]"
    return json.dumps(value)


def _kernels_json(kernels) -> _Pairs | str:
    return _Pairs(_kernel_json(k) for k in kernels) if kernels else ""


def _sigmoid_json(sigmoid: Sigmoid) -> dict:
    return {
        "type": sigmoid.cedar_name,
        "threshold": _s(sigmoid.threshold),
        "beta": _s(sigmoid.beta),
    }


def _element_json(e: Element) -> tuple[str, dict]:
    if isinstance(e, NeuralField):
        borders = e.borders()
        border = borders[0] if borders else "zero"
        if len(set(borders)) > 1:
            raise CedarFormatError(
                f"field '{e.name}': cedar has one border type per field, not {borders}"
            )
        return FIELD, {
            "name": e.name,
            "resting level": _s(e.resting_level),
            "time scale": _s(e.tau),
            "global inhibition": _s(e.global_inhibition),
            "activation as output": "false",
            "discrete metric (workaround)": "false",
            "dimensionality": str(len(e.sizes)),
            "sizes": _list(e.sizes),
            "input noise gain": _s(e.input_noise_gain),
            "sigmoid": _sigmoid_json(e.sigmoid),
            "lateral kernels": _kernels_json(e.lateral_kernels),
            "lateral kernel convolution": {
                "borderType": BORDERS_OUT[border],
                "mode": "Same",
                "engine": {"type": "cedar.aux.conv.OpenCV"},
            },
        }
    if isinstance(e, Preshape):
        return PRESHAPE, {
            "name": e.name,
            "dimensionality": str(len(e.sizes)),
            "sizes": _list(e.sizes),
            "time scale build up": _s(e.tau_build),
            "time scale decay": _s(e.tau_decay),
            "sigmoid": {
                "type": "cedar.aux.math.AbsSigmoid",
                "threshold": _s(e.threshold),
                "beta": _s(e.beta),
            },
        }
    if isinstance(e, GaussInput):
        return GAUSS_INPUT, {
            "name": e.name,
            "amplitude": _s(e.amplitude),
            "dimensionality": str(len(e.sizes)),
            "sigma": _list(e.sigmas),
            "centers": _list(e.centers),
            "sizes": _list(e.sizes),
            "cyclic": "true" if e.cyclic else "false",
        }
    if isinstance(e, Boost):
        return BOOST, {
            "name": e.name,
            "strength": _s(e.strength),
            "active": "true" if e.active else "false",
            "deactivate on reset": "false",
        }
    raise CedarFormatError(
        f"element '{e.name}' ({type(e).__name__}) has no cedar step type; cedar files can hold "
        "NeuralField, Preshape, GaussInput and Boost"
    )


def _coupling_json(c: Coupling, name: str) -> tuple[str, dict, str, str]:
    """(type, params, input slot, output slot) of the step standing for a coupling."""
    if isinstance(c, StaticGain):
        return STATIC_GAIN, {"name": name, "gain factor": _s(c.gain)}, "input", "output"
    if isinstance(c, Projection):
        mapping = _Pairs(
            (str(i), str(DROPPED if m is None else m)) for i, m in enumerate(c.dimension_mapping)
        )
        return (
            PROJECTION,
            {
                "name": name,
                "dimension mapping": mapping if mapping else "",
                "output dimensionality": str(len(c.output_sizes)),
                "output dimension sizes": _list(c.output_sizes),
                "compression type": COMPRESSION_OUT[c.compression],
            },
            "input",
            "output",
        )
    if isinstance(c, Convolution):
        borders = {c.border} if isinstance(c.border, str) else set(c.border)
        return (
            CONVOLUTION,
            {
                "name": name,
                "kernels": _kernels_json(c.kernels),
                "convolution": {
                    "borderType": BORDERS_OUT[borders.pop()],
                    "mode": "Same",
                    "engine": {"type": "cedar.aux.conv.OpenCV"},
                },
            },
            "matrix",
            "result",
        )
    if isinstance(c, FieldConvolution):
        return (
            CONVOLUTION,
            {
                "name": name,
                "kernels": "",
                "convolution": {
                    "borderType": BORDERS_OUT[c.border],
                    "mode": "Full" if c.mode == "full" else "Same",
                    "engine": {"type": "cedar.aux.conv.OpenCV"},
                },
            },
            "matrix",
            "result",
        )
    if isinstance(c, ComponentMultiply):
        return MULTIPLY[0], {"name": name}, "operands", "product"
    if isinstance(c, Flip):
        if any(d > 1 for d in c.dims):
            raise CedarFormatError("cedar's Flip only flips the first two dimensions")
        return (
            FLIP,
            {
                "name": name,
                "flip first dimension": "true" if 0 in c.dims else "false",
                "flip second dimension": "true" if 1 in c.dims else "false",
            },
            "input",
            "output",
        )
    raise CedarFormatError(f"coupling {type(c).__name__} has no cedar step type")


def save_cedar(architecture: Architecture, path: str | os.PathLike) -> Path:
    """Write ``architecture`` as a cedar file (atomically). Each coupling becomes a processing
    step named ``<source> -> <target> [k] <Type>``; ``load_cedar`` reads it back to the same
    architecture."""
    from .sources import TimedBoost

    steps = _Pairs()
    connections = []
    for e in architecture.elements.values():
        if isinstance(e, TimedBoost):
            raise CedarFormatError(f"element '{e.name}': cedar has no TimedBoost step")
        steps.append(_element_json(e))
    for index, c in enumerate(architecture.connections):
        _append_connection(steps, connections, index, c)
    document = {
        "meta": {"format": "1"},
        "steps": steps,
        "triggers": {
            "cedar.processing.LoopedTrigger": {
                "name": "default trigger",
                "step size": f"{architecture.dt / 1000.0!r} s",
                "idle time": "1e-05 s",
                "simulated time": f"{architecture.dt / 1000.0!r} s",
                "loop mode": "Fixed",
                "listeners": [e.name for e in architecture.elements.values() if e.has_state],
            }
        },
        "connections": connections,
        "name": "root",
        "connectors": "",
        "is looped": "false",
    }
    return _write_atomically(Path(path), _encode(document) + "\n")


def _append_connection(steps: _Pairs, connections: list, index: int, c: Connection) -> None:
    if isinstance(c.source, NeuralField):
        out = "activation" if c.read == "activation" else "sigmoided activation"
    else:
        out = OUTPUT_SLOTS[_element_json(c.source)[0]][0]
    current = f"{c.source.name}.{out}"
    for k, coupling in enumerate(c.couplings):
        name = f"{c.source.name} -> {c.target.name} [{index}.{k}] {type(coupling).__name__}"
        step_type, params, in_slot, out_slot = _coupling_json(coupling, name)
        steps.append((step_type, params))
        connections.append({"source": current, "target": f"{name}.{in_slot}"})
        if isinstance(coupling, ComponentMultiply):
            connections.append(
                {"source": _output_endpoint(c, coupling.other), "target": f"{name}.operands"}
            )
        if isinstance(coupling, FieldConvolution):
            connections.append(
                {"source": _output_endpoint(c, coupling.kernel), "target": f"{name}.kernel"}
            )
        current = f"{name}.{out_slot}"
    connections.append({"source": current, "target": f"{c.target.name}.{c.slot}"})


def _output_endpoint(c: Connection, name: str) -> str:
    element = c.source.architecture[name]
    if isinstance(element, NeuralField):
        return f"{name}.sigmoided activation"
    return f"{name}.{OUTPUT_SLOTS[_element_json(element)[0]][0]}"


def _write_atomically(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


__all__ = ["CedarFormatError", "UnsupportedStepError", "load_cedar", "save_cedar"]
