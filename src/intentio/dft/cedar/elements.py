"""Readers and writers of cedar's fields, traces and basic sources (rows of the step table)."""

from __future__ import annotations

from ..field import NeuralField
from ..memory import Preshape
from ..sigmoids import AbsSigmoid
from ..sources import Boost, GaussInput
from .format import CedarFormatError, Step
from .values import (
    _border,
    _convolution_json,
    _flag,
    _kernels,
    _kernels_json,
    _list,
    _number,
    _numbers,
    _s,
    _sigmoid,
    _sigmoid_json,
    _sizes,
)


def read_field(step: Step, path: str) -> NeuralField:
    """cedar.dynamics.NeuralField. "activation as output" only adds an output slot in cedar
    (the activation is readable either way), so it changes nothing here."""
    where = f"{path}: step '{step.name}'"
    p = step.params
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


def write_field(e: NeuralField) -> dict:
    borders = e.borders()
    border = borders[0] if borders else "zero"
    if len(set(borders)) > 1:
        raise CedarFormatError(
            f"field '{e.name}': cedar has one border type per field, not {borders}"
        )
    return {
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
        "lateral kernel convolution": _convolution_json(border),
    }


def read_preshape(step: Step, path: str) -> Preshape:
    """cedar.dynamics.Preshape (memory trace)."""
    where = f"{path}: step '{step.name}'"
    sigmoid = _sigmoid(step.params.get("sigmoid"), where, AbsSigmoid(beta=1000.0, threshold=0.5))
    return Preshape(
        step.name,
        sizes=_sizes(step, path),
        tau_build=_number(step, "time scale build up", 100, path),
        tau_decay=_number(step, "time scale decay", 1000, path),
        threshold=sigmoid.threshold,
        beta=sigmoid.beta,
    )


def write_preshape(e: Preshape) -> dict:
    return {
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


def read_gauss_input(step: Step, path: str) -> GaussInput:
    """cedar.processing.sources.GaussInput."""
    where = f"{path}: step '{step.name}'"
    p = step.params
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


def write_gauss_input(e: GaussInput) -> dict:
    return {
        "name": e.name,
        "amplitude": _s(e.amplitude),
        "dimensionality": str(len(e.sizes)),
        "sigma": _list(e.sigmas),
        "centers": _list(e.centers),
        "sizes": _list(e.sizes),
        "cyclic": "true" if e.cyclic else "false",
    }


def read_boost(step: Step, path: str) -> Boost:
    """cedar.processing.sources.Boost."""
    return Boost(
        step.name, _number(step, "strength", 1, path), _flag(step.params.get("active", "true"))
    )


def write_boost(e: Boost) -> dict:
    return {
        "name": e.name,
        "strength": _s(e.strength),
        "active": "true" if e.active else "false",
        "deactivate on reset": "false",
    }
