"""cedar parameter values turned into engine elements and couplings."""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any, TypeVar

from ..couplings import DROPPED, Convolution, Coupling, Flip, Projection, StaticGain
from ..element import Element
from ..errors import DFTError, ParameterError
from ..field import NeuralField
from ..kernels import BoxKernel, GaussKernel, Kernel
from ..memory import Preshape
from ..sigmoids import AbsSigmoid, Sigmoid
from ..sources import Boost, GaussInput
from .format import (
    BOOST,
    BORDERS_IN,
    COMPRESSION_IN,
    CONVOLUTION,
    FIELD,
    FLIP,
    GAUSS_INPUT,
    PRESHAPE,
    PROJECTION,
    SIGMOIDS,
    STATIC_GAIN,
    CedarFormatError,
    Obj,
    Step,
)

_Converter = TypeVar("_Converter", bound=Callable[..., Any])


def _typed(convert: _Converter) -> _Converter:
    """Turn a wrong-typed value (a string where a list belongs, a list where a number does)
    met while converting ``step`` into a located :class:`CedarFormatError`."""

    @functools.wraps(convert)
    def checked(step: Step, path: str, *args: Any) -> Any:
        try:
            return convert(step, path, *args)
        except ParameterError as exc:  # e.g. a NaN: the engine names the key, we add the file
            raise CedarFormatError(f"{path}: {exc}") from None
        except DFTError:
            raise
        except (TypeError, ValueError, AttributeError, KeyError) as exc:
            raise CedarFormatError(
                f"{path}: step '{step.name}' ({step.type}): a value has the wrong type "
                f'({exc}); cedar writes numbers as strings ("5"), sizes and sigmas as lists '
                '(["50"]), kernels and sigmoids as objects'
            ) from None

    return checked  # type: ignore[return-value]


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


@_typed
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


@_typed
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
