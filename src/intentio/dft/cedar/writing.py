"""Writing an Architecture as a cedar file (each coupling becomes a processing step)."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from ...atomic import atomic_path
from ..architecture import Architecture, Connection
from ..couplings import (
    DROPPED,
    ComponentMultiply,
    Convolution,
    Coupling,
    FieldConvolution,
    Flip,
    Projection,
    StaticGain,
)
from ..element import Element
from ..field import NeuralField
from ..kernels import BoxKernel, GaussKernel, Kernel
from ..memory import Preshape
from ..sigmoids import Sigmoid
from ..sources import Boost, GaussInput, TimedBoost
from .format import (
    BOOST,
    BORDERS_OUT,
    COMPRESSION_OUT,
    CONVOLUTION,
    FIELD,
    FLIP,
    GAUSS_INPUT,
    MULTIPLY,
    OUTPUT_SLOTS,
    PRESHAPE,
    PROJECTION,
    STATIC_GAIN,
    CedarFormatError,
)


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
        count = max(2, max(c.dims, default=0) + 1)
        flags = ["true" if d in c.dims else "false" for d in range(count)]
        return FLIP, {"name": name, "flipped dimensions": flags}, "input", "output"
    raise CedarFormatError(f"coupling {type(c).__name__} has no cedar step type")


def save_cedar(architecture: Architecture, path: str | os.PathLike) -> Path:
    """Write ``architecture`` as a cedar file (atomically). Each coupling becomes a processing
    step named ``<source> -> <target> [k] <Type>``; ``load_cedar`` reads it back to the same
    architecture."""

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
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return path
