"""cedar parameter values: reading them from a step and writing them back (all strings)."""

from __future__ import annotations

import json
from typing import Any

from ..kernels import BoxKernel, GaussKernel, Kernel
from ..sigmoids import (
    AbsSigmoid,
    ExpSigmoid,
    HeavisideSigmoid,
    LinearSigmoid,
    SemiLinearSigmoid,
    Sigmoid,
)
from .format import CedarFormatError, Obj, Step

SIGMOIDS: dict[str, type[Sigmoid]] = {
    cls.cedar_name: cls
    for cls in (AbsSigmoid, ExpSigmoid, HeavisideSigmoid, SemiLinearSigmoid, LinearSigmoid)
}
SIGMOID_ALIASES = {
    alias: cls.cedar_name
    for cls in SIGMOIDS.values()
    for alias in getattr(cls, "cedar_aliases", ())
}
COMPRESSION_IN = {"SUM": "sum", "AVERAGE": "mean", "MAXIMUM": "max", "MINIMUM": "min"}
COMPRESSION_OUT = {v: k for k, v in COMPRESSION_IN.items()}
BORDERS_IN = {"Zero": "zero", "Cyclic": "cyclic"}
BORDERS_OUT = {v: k for k, v in BORDERS_IN.items()}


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
    kind = SIGMOID_ALIASES.get(kind, kind)
    if kind not in SIGMOIDS:
        raise CedarFormatError(
            f"{where}: sigmoid type {kind!r} is not supported; use one of {sorted(SIGMOIDS)}"
        )
    cls = SIGMOIDS[kind]
    beta_key, threshold_key = cls.cedar_keys
    defaults = cls() if type(default) is not cls else default
    try:
        return cls(
            beta=float(obj.get(beta_key, defaults.beta)),
            threshold=float(obj.get(threshold_key, defaults.threshold)),
        )
    except (TypeError, ValueError):
        raise CedarFormatError(
            f"{where}: sigmoid {beta_key}/{threshold_key} must be numbers"
        ) from None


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


def _flip_flags(p: Obj) -> tuple[bool, ...]:
    """cedar's current "flipped dimensions" (one flag per dimension), else its legacy keys."""
    flags = p.get("flipped dimensions")
    if isinstance(flags, list):
        return tuple(_flag(f) for f in flags)
    return (
        _flag(p.get("flip first dimension", "true")),
        _flag(p.get("flip second dimension", "true")),
    )


# -- writing --------------------------------------------------------------------------------
def _s(value: float) -> str:
    return repr(float(value)) if not float(value).is_integer() else str(int(value))


def _list(values) -> list[str] | str:
    values = list(values)
    return [_s(v) for v in values] if values else ""


class Pairs(list):
    """A list of (key, value) pairs that is written as an object with repeated keys."""


def encode(value: Any, indent: int = 0) -> str:
    """JSON text of ``value``; :class:`Pairs` and :class:`Obj` keep their repeated keys."""
    pad, inner = "    " * indent, "    " * (indent + 1)
    if isinstance(value, (Pairs, dict, Obj)):
        items = value if isinstance(value, Pairs) else list(value.items())
        if not items:
            return "{}"
        body = ",\n".join(f"{inner}{json.dumps(k)}: {encode(v, indent + 1)}" for k, v in items)
        return "{\n" + body + "\n" + pad + "}"
    if isinstance(value, list):
        if not value:
            return "[]"
        body = ",\n".join(inner + encode(v, indent + 1) for v in value)
        return "[\n" + body + "\n" + pad + "]"
    return json.dumps(value)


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


def _kernels_json(kernels) -> Pairs | str:
    return Pairs(_kernel_json(k) for k in kernels) if kernels else ""


def _sigmoid_json(sigmoid: Sigmoid) -> dict:
    beta_key, threshold_key = sigmoid.cedar_keys
    return {
        "type": sigmoid.cedar_name,
        threshold_key: _s(sigmoid.threshold),
        beta_key: _s(sigmoid.beta),
    }


def _convolution_json(border: str, mode: str = "Same") -> dict:
    return {
        "borderType": BORDERS_OUT[border],
        "mode": mode,
        "engine": {"type": "cedar.aux.conv.OpenCV"},
    }
