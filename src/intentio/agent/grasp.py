"""Grasp orientation: the gripper's yaw chosen from the free space round the target.

The open fingers reach ``finger_reach`` to either side of the grasp point along the finger
axis; descending onto a target with a neighbour under one of them, a finger lands on the
neighbour and the grasp fails (layouts 4 and 7 of the trials: a cube placed 5 cm beside the
next target). The sub-network (:func:`build_grasp`), on the agent's :class:`TableGrid`:

``target`` (rows x cols, selective: narrow excitation, global inhibition)
    The arm's target (input ``target``: the motor's arm-target field, a disk of ~4.5 cm,
    blurred so it is highest at its centre) AND Grab's reach (input ``reaching``, 0-D): a
    small peak (~12 samples) at the grasp point only while Grab reaches, so a Place's target
    (beside other objects) does not turn the carried object, and an object 13 cm away (as
    far as the disk would reach) does not count.
``occupancy`` (rows x cols, input-driven)
    The objects on the table as last seen (input ``occupied``: perception's last view), the
    target's own footprint included: a long object's own ends rule out the yaws along it.
``yaw`` (yaw samples over 0 .. 180 deg, cyclic, selective)
    The occupancy cross-correlated with the target peak (``FieldConvolution`` with the flipped
    target as kernel: the table re-centred on the grasp point) and summed under the two finger
    footprints of each yaw (a weight matrix) inhibits; a preference for the start yaw
    (``default``) and the remembered footprint axis turned by 90 deg excite.
``axis`` (axis samples, input-driven)
    The target's remembered footprint axis (input ``axis``) AND the grasp point's peak: the
    axis preference arrives with the free space round the grasp point, not before it.
    The target's peak (its max) lifts the field so one peak forms where the fingers land on
    bare table; Transport's intention (input ``holding``, 0-D) alone holds that peak through
    the Place, so the carried object keeps its yaw, and lets it decay after.

A long carried object (a banana) is put down along the axis its body fits at the place, not
the axis it was picked up at (layouts 9, 16 and 19 of the trials: a banana put with an end
over a neighbour rolled or slid off it):

``place`` (rows x cols, selective, as ``target``)
    The relation's place while it is chosen (input ``place``: the relation network's location
    peak) AND a long target (input ``long``: the target's remembered axis): a small peak at the
    place's centre.
``place_axis`` (axis samples over 0 .. 180 deg, cyclic, selective)
    The last view re-centred on that peak and summed under the carried body of each axis (a
    bar ``body_reach`` to either side) inhibits; the target's own axis (input ``keep_axis``)
    excites weakly, so the object keeps its axis where that fits. Output ``place_axis``: to be
    written into the orientation memory at the relational object's index (gate: the relation's
    CoS), the place's remembered axis.
``turn`` (axis samples, cyclic, selective)
    That remembered axis (input ``place_recall``: the orientation memory read at the
    reference) AND Place's intention (input ``placing``): it resets the yaw field (uniform
    inhibition) and excites the fingers across the place's axis, so the wrist turns the
    carried object on its way. No remembered place axis (a round object, a plate): no turn.

The read-out (:func:`yaw_of`) is the circular mean of the peak; no peak: the start yaw.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from intentio.dft import (
    AbsSigmoid,
    Architecture,
    Convolution,
    ExternalInput,
    FieldConvolution,
    GaussKernel,
    NeuralField,
    Projection,
    StaticGain,
    WeightMatrix,
)

from .parameters import GraspParameters
from .perception.interface import orientation_of
from .ports import InputPort, OutputPort
from .table_grid import TableGrid


@dataclass(frozen=True)
class Grasp:
    """Handle of the grasp-orientation sub-network (ports: see the module docstring)."""

    prefix: str
    samples: int
    inputs: dict[str, InputPort]
    outputs: dict[str, OutputPort]


def yaw_angles(samples: int) -> np.ndarray:
    """The finger-axis angle (rad) of each yaw sample: ``i * pi / samples``."""
    return np.arange(samples) * math.pi / samples


def finger_weights(grid: TableGrid, p: GraspParameters) -> np.ndarray:
    """(yaw samples, rows * cols): for each yaw, the two open-finger footprints (Gaussians of
    ``finger_sigma``, each summing to 1) at +-``finger_reach`` along the finger axis, as
    offsets on the re-centred table (zero offset at the sample ``(n - 1) - n // 2`` of each
    dimension, where the flipped-kernel convolution puts it)."""
    rows, cols = np.indices(grid.shape)
    centre = [(n - 1) - n // 2 for n in grid.shape]
    dx = (rows - centre[0]) * grid.resolution  # rows run along the table's x
    dy = (cols - centre[1]) * grid.resolution
    weights = np.zeros((p.yaw_samples, rows.size))
    for i, yaw in enumerate(yaw_angles(p.yaw_samples)):
        reach = p.finger_reach * np.array([math.cos(yaw), math.sin(yaw)])
        for side in (1.0, -1.0):
            d2 = (dx - side * reach[0]) ** 2 + (dy - side * reach[1]) ** 2
            pad = np.exp(-0.5 * d2 / p.finger_sigma**2)
            weights[i] += (pad / pad.sum()).reshape(-1)
    return weights


def body_weights(grid: TableGrid, axis_samples: int, p: GraspParameters) -> np.ndarray:
    """(axis samples, rows * cols): for each axis, the carried body's footprint beyond its
    middle: Gaussians of ``body_sigma`` every centimetre from ``body_reach[0]`` to
    ``body_reach[1]`` to either side along the axis, each side summing to 1, as offsets on the
    re-centred table (as :func:`finger_weights`)."""
    rows, cols = np.indices(grid.shape)
    centre = [(n - 1) - n // 2 for n in grid.shape]
    dx = (rows - centre[0]) * grid.resolution
    dy = (cols - centre[1]) * grid.resolution
    inner, outer = p.body_reach
    reaches = np.arange(inner, outer + 1e-9, 0.01)
    weights = np.zeros((axis_samples, rows.size))
    for i in range(axis_samples):
        axis = i * math.pi / axis_samples
        for side in (1.0, -1.0):
            body = np.zeros(grid.shape)
            for reach in reaches:
                ux, uy = side * reach * math.cos(axis), side * reach * math.sin(axis)
                body += np.exp(-0.5 * ((dx - ux) ** 2 + (dy - uy) ** 2) / p.body_sigma**2)
            weights[i] += (body / body.sum()).reshape(-1)
    return weights


def axis_to_yaw(axis_samples: int, p: GraspParameters) -> np.ndarray:
    """(yaw samples, axis samples): a footprint axis turned by 90 deg (fingers closing across
    the object), as a Gaussian of ``axis_sigma`` yaw samples in circular distance."""
    turned = (np.arange(axis_samples) * math.pi / axis_samples + math.pi / 2) % math.pi
    diff = yaw_angles(p.yaw_samples)[:, None] - turned[None, :]
    distance = np.abs((diff + math.pi / 2) % math.pi - math.pi / 2) * p.yaw_samples / math.pi
    return np.exp(-0.5 * (distance / p.axis_sigma) ** 2)


def default_preference(p: GraspParameters, yaw: float) -> np.ndarray:
    """The start yaw's bump over the yaw axis (circular over 180 deg)."""
    diff = yaw_angles(p.yaw_samples) - yaw
    distance = np.abs((diff + math.pi / 2) % math.pi - math.pi / 2)
    return p.default_amplitude * np.exp(-0.5 * (distance / p.default_sigma) ** 2)


def build_grasp(
    arch: Architecture,
    grid: TableGrid,
    axis_samples: int,
    params: GraspParameters | None = None,
    default_yaw: float = 0.0,
    prefix: str = "grasp.",
) -> Grasp:
    """Add the grasp-orientation sub-network under ``prefix``; return its ports."""
    p = params or GraspParameters()
    sigmoid = AbsSigmoid(beta=p.beta)
    target, occupancy, yaw = prefix + "target", prefix + "occupancy", prefix + "yaw"
    axis = prefix + "axis"
    place, place_axis, turn = prefix + "place", prefix + "place_axis", prefix + "turn"
    arch.add(
        NeuralField(
            occupancy, sizes=grid.shape, tau=p.input_tau, resting_level=p.resting_level,
            sigmoid=sigmoid, input_noise_gain=0.0,
        )
    )  # fmt: skip
    arch.add(
        NeuralField(
            axis, sizes=(axis_samples,), tau=p.input_tau, resting_level=p.resting_level,
            sigmoid=sigmoid, input_noise_gain=0.0,
        )
    )  # fmt: skip
    for point in (target, place):
        arch.add(
            NeuralField(
                point,
                sizes=grid.shape,
                tau=p.input_tau,
                resting_level=p.resting_level,
                sigmoid=sigmoid,
                lateral_kernels=[
                    GaussKernel(p.target_excitation, sigmas=(p.target_excitation_sigma,) * 2)
                ],
                global_inhibition=p.target_global_inhibition,
                input_noise_gain=p.noise,
            )
        )

    def cyclic(name: str, samples: int, tau: float, global_inhibition: float) -> None:
        """A selective field over an axis (0 .. 180 deg, cyclic): one peak."""
        arch.add(
            NeuralField(
                name,
                sizes=(samples,),
                tau=tau,
                resting_level=p.resting_level,
                sigmoid=sigmoid,
                lateral_kernels=[GaussKernel(p.excitation, sigmas=(p.excitation_sigma,))],
                global_inhibition=global_inhibition,
                input_noise_gain=p.noise,
                border="cyclic",
            )
        )

    cyclic(yaw, p.yaw_samples, p.tau, p.global_inhibition)
    cyclic(place_axis, axis_samples, p.place_axis_tau, p.place_axis_global_inhibition)
    # the turn: selective too, so its peak has its own width whatever the recalled width
    cyclic(turn, axis_samples, p.input_tau, p.global_inhibition)
    # the target's peak has ~target_samples samples: the product is the occupied fraction
    fingers = finger_weights(grid, p) / p.target_samples
    arch.connect(
        occupancy,
        yaw,
        FieldConvolution(target, flip=True),
        WeightMatrix(fingers, (p.yaw_samples,)),
        StaticGain(-p.clearance_gain),
    )
    arch.connect(
        target, yaw, Projection((None, None), (), "max"), Projection((), (p.yaw_samples,)),
        StaticGain(p.reach_boost),
    )  # fmt: skip
    body = body_weights(grid, axis_samples, p) / p.place_samples
    arch.connect(
        occupancy,
        place_axis,
        FieldConvolution(place, flip=True),
        WeightMatrix(body, (axis_samples,)),
        StaticGain(-p.body_clearance_gain),
    )
    arch.connect(
        place, place_axis, Projection((None, None), (), "max"), Projection((), (axis_samples,)),
        StaticGain(p.place_boost),
    )  # fmt: skip
    # the remembered axis counts only with the grasp point (an AND): before it, Transport's
    # intention and the axis alone formed a yaw peak that the neighbours seen then could not move
    arch.connect(
        target, axis, Projection((None, None), (), "max"), Projection((), (axis_samples,)),
        StaticGain(p.axis_input_gain),
    )  # fmt: skip
    turned = axis_to_yaw(axis_samples, p)
    arch.connect(axis, yaw, WeightMatrix(turned), StaticGain(p.axis_gain))
    arch.connect(turn, yaw, WeightMatrix(turned), StaticGain(p.turn_gain))
    arch.connect(
        turn, yaw, Projection((None,), (), "max"), Projection((), (p.yaw_samples,)),
        StaticGain(-p.turn_reset),
    )  # fmt: skip
    default = arch.add(ExternalInput(prefix + "default", (p.yaw_samples,)))
    default.value = default_preference(p, default_yaw)
    arch.connect(default, yaw)
    point_input = (  # a disk-like peak, blurred so it is highest at its centre
        Convolution(GaussKernel(1.0, sigmas=(p.target_blur / grid.resolution,) * 2)),
        StaticGain(p.target_gain),
    )
    inputs = {
        "target": InputPort(target, couplings=point_input, shape=grid.shape),
        "occupied": InputPort(
            occupancy, couplings=(StaticGain(p.occupancy_gain),), shape=grid.shape
        ),
        "axis": InputPort(axis, couplings=(StaticGain(p.axis_input_gain),), shape=(axis_samples,)),
        "reaching": InputPort(
            target,
            couplings=(Projection((), grid.shape), StaticGain(p.reaching_gain)),
            shape=(),
        ),
        "holding": InputPort(
            yaw, couplings=(Projection((), (p.yaw_samples,)), StaticGain(p.hold_boost)), shape=()
        ),
        "place": InputPort(place, couplings=point_input, shape=grid.shape),
        "long": InputPort(
            place,
            couplings=(
                Projection((None,), (), "max"),
                Projection((), grid.shape),
                StaticGain(p.long_gain),
            ),
            shape=(axis_samples,),
        ),
        "keep_axis": InputPort(
            place_axis, couplings=(StaticGain(p.keep_axis_gain),), shape=(axis_samples,)
        ),
        "place_recall": InputPort(
            turn, couplings=(StaticGain(p.turn_input_gain),), shape=(axis_samples,)
        ),
        "placing": InputPort(
            turn,
            couplings=(Projection((), (axis_samples,)), StaticGain(p.turn_input_gain)),
            shape=(),
        ),
    }
    outputs = {
        "yaw": OutputPort(yaw, shape=(p.yaw_samples,)),
        "place_axis": OutputPort(place_axis, shape=(axis_samples,)),
    }
    return Grasp(prefix, p.yaw_samples, inputs, outputs)


def yaw_of(code: np.ndarray, default: float = 0.0) -> float:
    """The finger axis (rad, in [0, pi)) of the yaw field's peak; ``default`` without one."""
    axis = orientation_of(code)
    return default if axis is None else axis
