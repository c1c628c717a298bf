"""The arm's fields (MODEL.md 7.1-7.3): the arm target field on the table grid (Reach's
intention field, shared by Reach-in-Grab and Reach-in-Place), the Reach CoS field, the motion
node ("the arm has stopped") and the two remembered heights (target object, place surface).
"""

from __future__ import annotations

import numpy as np

from intentio.dft import (
    AbsSigmoid,
    Architecture,
    ComponentMultiply,
    Convolution,
    ExpSigmoid,
    GaussKernel,
    NeuralField,
    Projection,
    StaticGain,
    WeightMatrix,
)

from ..index_memory import recall_over_indices
from ..parameters import ArmParameters
from ..ports import InputPort, OutputPort
from ..table_grid import TableGrid
from .eb import Behaviour


def _field(
    arch: Architecture, p: ArmParameters, name: str, sizes, tau: float, kernels=(), sigmoid=None
):
    return arch.add(
        NeuralField(
            name,
            sizes=sizes,
            tau=tau,
            resting_level=p.resting_level,
            sigmoid=sigmoid or AbsSigmoid(beta=p.beta),
            lateral_kernels=list(kernels),
            input_noise_gain=p.noise,
        )
    )


def build_arm(
    arch: Architecture,
    p: ArmParameters,
    prefix: str,
    grid: TableGrid,
    max_objects: int,
    reaches: tuple[Behaviour, ...],
    holder: str,
    stopping: tuple[Behaviour, ...],
) -> tuple[dict[str, InputPort], dict[str, OutputPort]]:
    """Add the arm fields under ``prefix``. Every Reach in ``reaches`` boosts the arm target
    field and reads its CoS from the Reach CoS field; the motion node vetoes the CoS of every
    behaviour in ``stopping``; ``holder`` (the Transport intention) holds the heights."""
    shape = grid.shape
    target = _field(
        arch,
        p,
        prefix + "target",
        shape,
        p.tau_target,
        [
            GaussKernel(p.target_excitation, sigmas=(p.target_excitation_sigma,) * 2),
            GaussKernel(-p.target_inhibition, sigmas=(p.target_inhibition_sigma,) * 2),
        ],
        sigmoid=ExpSigmoid(beta=p.target_beta),
    )
    cos_field = _field(arch, p, prefix + "cos_field", shape, p.tau_cos_field)
    arch.connect(
        target, cos_field, Convolution(GaussKernel(p.preshape_gain, (p.preshape_sigma,) * 2))
    )
    motion = _field(arch, p, prefix + "motion", (), p.tau_motion)
    for reach in reaches:
        arch.connect(reach.intention, target, Projection((), shape), StaticGain(p.intention_boost))
        arch.connect(
            cos_field,
            reach.cos,
            Projection((None, None), (), "max"),
            *reach.inputs["condition"].couplings,
        )
    for behaviour in stopping:
        arch.connect(motion, behaviour.cos, StaticGain(-p.motion_veto))
    # offset nodes per axis: [too far on the + side, too far on the - side]
    tolerance = p.tolerance / grid.resolution
    offsets = {}
    for axis in ("rows", "cols"):
        name = f"{prefix}offset.{axis}"
        _field(arch, p, name, (2,), p.tau_offset)
        arch.connect(
            target,
            name,
            Projection((None, None), (), "sum"),
            WeightMatrix(np.full((2, 1), -p.offset_gain * tolerance), (2,)),
        )
        for reach in reaches:
            arch.connect(
                name, reach.cos, Projection((None,), (), "max"), StaticGain(-p.offset_veto)
            )
        offsets[axis] = InputPort(
            name,
            couplings=(
                ComponentMultiply(target.name),
                Projection((None, None), (), "sum"),
                WeightMatrix(np.array([[p.offset_gain], [-p.offset_gain]]), (2,)),
            ),
            shape=shape,
        )
    heights = {}
    for role in ("target", "place"):
        name = f"{prefix}height.{role}"
        _field(arch, p, name, (p.height_samples,), p.tau_height)
        arch.connect(holder, name, Projection((), (p.height_samples,)), StaticGain(p.height_boost))
        heights[role] = name
    inputs = {
        "recall": InputPort(
            target.name,
            couplings=(recall_over_indices(max_objects, grid), StaticGain(p.recall_gain)),
            shape=(max_objects, *shape),
        ),
        "end_effector": InputPort(
            cos_field.name, couplings=(StaticGain(p.sensed_amplitude),), shape=shape
        ),
        "motion": InputPort(motion.name, couplings=(StaticGain(p.motion_gain),)),
        "end_effector_rows": offsets["rows"],
        "end_effector_cols": offsets["cols"],
        "target_height": InputPort(
            heights["target"],
            couplings=(StaticGain(p.height_input_gain),),
            shape=(p.height_samples,),
        ),
        "place_height": InputPort(
            heights["place"],
            couplings=(StaticGain(p.height_input_gain),),
            shape=(p.height_samples,),
        ),
    }
    outputs = {
        "arm_target": OutputPort(target.name, shape=shape),
        "reach_cos_field": OutputPort(cos_field.name, shape=shape),
        "motion": OutputPort(motion.name),
        "target_height": OutputPort(heights["target"], shape=(p.height_samples,)),
        "place_height": OutputPort(heights["place"], shape=(p.height_samples,)),
    }
    return inputs, outputs
