"""The gripper's fields (MODEL.md 7.2): one 1-D aperture intention field shared by Open and
Close (sample 0 = closed), its CoS field with the sensed aperture, and the holding node.

Close's condition is "an object is held" (the holding node) while the fingers have stopped
(the motion veto, wired by the caller); Open's is "the aperture is wide" (the CoS field, where
the Open peak and the sensed aperture overlap) while nothing is held.
"""

from __future__ import annotations

import numpy as np

from intentio.dft import (
    AbsSigmoid,
    Architecture,
    Convolution,
    GaussKernel,
    NeuralField,
    Projection,
    StaticGain,
    WeightMatrix,
)

from ..parameters import GripperParameters
from ..ports import InputPort, OutputPort
from .eb import Behaviour


def _field(arch: Architecture, p: GripperParameters, name: str, sizes, tau: float):
    return arch.add(
        NeuralField(
            name,
            sizes=sizes,
            tau=tau,
            resting_level=p.resting_level,
            sigmoid=AbsSigmoid(beta=p.beta),
            input_noise_gain=p.noise,
        )
    )


def _drive(p: GripperParameters, centre: int) -> WeightMatrix:
    """An intention node's input into the aperture field: a homogeneous boost plus a Gaussian
    at its end of the aperture axis."""
    x = np.arange(p.samples)
    pattern = p.intention_boost + p.intention_input * np.exp(
        -0.5 * ((x - centre) / p.input_sigma) ** 2
    )
    return WeightMatrix(pattern[:, None], (p.samples,))


def build_gripper(
    arch: Architecture, p: GripperParameters, prefix: str, close: Behaviour, open_: Behaviour
) -> tuple[dict[str, InputPort], dict[str, OutputPort]]:
    """Add the gripper fields under ``prefix``, driven by ``close`` and ``open_``."""
    n = (p.samples,)
    aperture = _field(arch, p, prefix + "aperture", n, p.tau_field)
    cos_field = _field(arch, p, prefix + "cos_field", n, p.tau_cos_field)
    holding = _field(arch, p, prefix + "holding", (), p.tau_holding)
    arch.connect(close.intention, aperture, _drive(p, p.closed_sample))
    arch.connect(open_.intention, aperture, _drive(p, p.open_sample))
    arch.connect(
        aperture, cos_field, Convolution(GaussKernel(p.preshape_gain, (p.preshape_sigma,)))
    )
    arch.connect(
        cos_field,
        open_.cos,
        Projection((None,), (), "max"),
        *open_.inputs["condition"].couplings,
    )
    arch.connect(holding, open_.cos, StaticGain(-p.holding_veto))
    arch.connect(holding, close.cos, *close.inputs["condition"].couplings)
    inputs = {
        "aperture": InputPort(cos_field.name, couplings=(StaticGain(p.sensed_amplitude),), shape=n),
        "holding": InputPort(holding.name, couplings=(StaticGain(p.holding_gain),)),
    }
    outputs = {
        "aperture": OutputPort(aperture.name, shape=n),
        "gripper_cos_field": OutputPort(cos_field.name, shape=n),
        "holding": OutputPort(holding.name),
    }
    return inputs, outputs
