"""The motor behaviours (MODEL.md 2.4, 7): Transport = Grab {Reach, Close} then Place
{Reach, Open}, the arm target field Reach reads its target from, and the gripper fields.

Elements (``motor.`` by default)
    ``transport.`` (+ ``task``), ``transport.grab.``, ``transport.place.``,
    ``transport.grab.reach.``, ``transport.grab.close.``, ``transport.place.reach.``,
    ``transport.place.open.``: one elementary behaviour each (:mod:`.eb`), with preconditions
    Grab -> Place, Reach -> Close, Reach -> Open; a parent is done when its last child is.
    ``gate.target`` / ``gate.reference`` (N_O): the active role's object index, an AND of the
    index and the Grab / Place intention; ``arm.*`` (:mod:`.arm`); ``gripper.*`` (:mod:`.gripper`).

Input ports
    ``task`` (C_A, the conceptual structure's ``action``: its Transport node is the task),
    ``target_index`` / ``reference_index`` (N_O, the conceptual structure's ``target`` /
    ``reference``), ``recall`` (N_O x rows x cols, index memory's ``recall.reach``),
    ``end_effector`` (rows x cols), ``end_effector_rows`` / ``end_effector_cols`` (rows x
    cols ramps for the offset nodes), ``motion`` (0-D), ``aperture`` (gripper samples),
    ``holding`` (0-D) — sensor encodings from :mod:`.interface` —, ``target_height`` /
    ``place_height`` (height samples; perception's attended height, or a stand-in).

Output ports
    ``cos`` (0-D, Transport's CoS memory: for the conceptual structure's ``motor_cos``),
    ``read.target`` / ``read.reference`` (N_O, both into index memory's ``read.reach``),
    ``place_intention`` (0-D, boosts the relational location field), ``arm_target``,
    ``reach_cos_field``, ``aperture``, ... (read by :func:`.interface.motor_command`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from intentio.dft import AbsSigmoid, Architecture, NeuralField, Projection, StaticGain, WeightMatrix
from intentio.plans import action_concepts

from ..parameters import MotorParameters
from ..ports import InputPort, OutputPort
from ..table_grid import TableGrid
from .arm import build_arm
from .eb import Behaviour, add_competition, add_precondition, build_behaviour
from .gripper import build_gripper

__all__ = [
    "Behaviour",
    "Motor",
    "add_competition",
    "add_precondition",
    "build_behaviour",
    "build_motor",
]

SEQUENCE = ("grab.reach", "grab.close", "grab", "place.reach", "place.open", "place", "transport")


@dataclass(frozen=True)
class Motor:
    """Handle of the motor sub-network (see the module docstring for its ports)."""

    prefix: str
    grid: TableGrid
    max_objects: int
    parameters: MotorParameters
    behaviours: dict[str, Behaviour]  # "transport", "grab", "grab.reach", ...
    inputs: dict[str, InputPort]
    outputs: dict[str, OutputPort]


def _role_gate(arch, p: MotorParameters, name: str, n_o: int, behaviour: Behaviour) -> InputPort:
    arch.add(
        NeuralField(
            name,
            sizes=(n_o,),
            tau=p.gate_tau,
            resting_level=p.behaviour.resting_level,
            sigmoid=AbsSigmoid(beta=p.behaviour.beta),
            input_noise_gain=p.behaviour.noise,
        )
    )
    arch.connect(
        behaviour.intention, name, Projection((), (n_o,)), StaticGain(p.gate_intention_gain)
    )
    return InputPort(name, couplings=(StaticGain(p.gate_index_gain),), shape=(n_o,))


def build_motor(
    arch: Architecture,
    grid: TableGrid,
    max_objects: int,
    params: MotorParameters | None = None,
    prefix: str = "motor.",
) -> Motor:
    """Add the motor behaviours, arm and gripper fields under ``prefix``; return the ports."""
    p = params or MotorParameters()
    b = p.behaviour
    top = prefix + "transport."
    transport = build_behaviour(arch, b, top)
    grab = build_behaviour(arch, b, top + "grab.", task=transport.intention)
    place = build_behaviour(arch, b, top + "place.", task=transport.intention)
    add_precondition(arch, b, top + "grab_before_place", transport.intention, grab, place)
    parts = {"transport": transport, "grab": grab, "place": place}
    for parent, (first, last) in {"grab": ("reach", "close"), "place": ("reach", "open")}.items():
        owner = parts[parent]
        a = build_behaviour(arch, b, f"{owner.prefix}{first}.", task=owner.intention)
        z = build_behaviour(arch, b, f"{owner.prefix}{last}.", task=owner.intention)
        add_precondition(arch, b, f"{owner.prefix}{first}_before_{last}", owner.intention, a, z)
        arch.connect(z.memory, owner.cos, *owner.inputs["condition"].couplings)
        parts[f"{parent}.{first}"], parts[f"{parent}.{last}"] = a, z
    arch.connect(place.memory, transport.cos, *transport.inputs["condition"].couplings)

    reaches = (parts["grab.reach"], parts["place.reach"])
    arm_in, arm_out = build_arm(
        arch,
        p.arm,
        prefix + "arm.",
        grid,
        max_objects,
        reaches,
        holder=transport.intention,
        stopping=(*reaches, parts["grab.close"]),
    )
    grip_in, grip_out = build_gripper(
        arch, p.gripper, prefix + "gripper.", parts["grab.close"], parts["place.open"]
    )
    concepts = action_concepts()
    select = np.zeros((1, len(concepts)))
    select[0, concepts.index("transport")] = 1.0
    task = transport.inputs["task"]
    inputs = {
        "task": InputPort(
            task.element,
            couplings=(WeightMatrix(select, ()), *task.couplings),
            shape=select[0].shape,
        ),
        "target_index": _role_gate(arch, p, prefix + "gate.target", max_objects, grab),
        "reference_index": _role_gate(arch, p, prefix + "gate.reference", max_objects, place),
        **arm_in,
        **grip_in,
    }
    outputs = {
        "cos": transport.outputs["cos_memory"],
        "read.target": OutputPort(prefix + "gate.target", shape=(max_objects,)),
        "read.reference": OutputPort(prefix + "gate.reference", shape=(max_objects,)),
        "place_intention": place.outputs["intention"],
        **arm_out,
        **grip_out,
    }
    return Motor(prefix, grid, max_objects, p, parts, inputs, outputs)
