"""One transport in the world: the motor behaviours, index memory and the relation network
coupled to the simulated arm.

Perception, scene memory and the conceptual structure are **stand-ins** here, labelled
``standin.*`` (:mod:`.transport_stand_ins`): the stand-in perception writes the target's and
the reference's table locations (and heights) from the scene file into index memory through
its write ports, one after the other, as the visual search would; the stand-in conceptual
structure holds the Transport task, the role indices, the relation concept, the reference's
index for the relation reader and the search of the relational object (slot 2); the stand-in
scene memory gives the other objects' footprints as occupied places. The relation network
(boosted by Place) selects the place and its CoS writes it into slot 2, which Place's Reach
recalls. Everything after the stand-ins is neural: which behaviour runs, where the arm goes,
when the gripper closes, when it is done. Python only encodes sensors, reads the gated peaks
out as commands and records.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from intentio.dft import (
    Architecture,
    ExternalInput,
    Recorder,
)
from intentio.plans import action_concepts
from intentio.world import Scene, World

from .events import EventLog, Probe
from .index_memory import IndexMemory, build_index_memory, recall_over_indices
from .motor import SEQUENCE, Motor, build_motor
from .motor.interface import (
    BODY_SENSORS,
    encode_body,
    encode_height,
    gaussian_on_grid,
    motor_command,
)
from .parameters import TransportParameters
from .ports import OutputPort, wire
from .relations import Relations, build_relations, spatial_relation
from .table_grid import TableGrid
from .transport_stand_ins import (
    SLOTS,
    add_search_stand_in,
    grasp_yaw,
    object_height,
    set_conceptual_stand_in,
)

STAND_IN = (
    "stand-in perception: the target's and the reference's table locations and heights are "
    "read from the scene file and written into index memory (as the visual search would); "
    "the task, relation concept and role indices are held by a stand-in for the conceptual "
    "structure; the other objects' footprints (from the scene file) stand in for scene memory"
)


@dataclass
class TransportResult:
    """What one transport did (positions are ground truth, for evaluation)."""

    done: bool
    time_ms: float
    events: list[dict] = field(default_factory=list)
    objects: dict[str, list[float]] = field(default_factory=dict)
    start_objects: dict[str, list[float]] = field(default_factory=dict)
    place_location: tuple[float, float] | None = None  # read from the arm target
    selected_location: tuple[float, float] | None = None  # written relational location
    stand_in: str = STAND_IN
    log: EventLog = field(default_factory=EventLog)  # the same CoS events, absolute times

    def as_json(self) -> dict:
        """The record printed by ``intentio agent transport --json``."""
        return {
            "done": self.done,
            "objects": self.objects,
            "time_ms": round(self.time_ms, 3),
            "events": self.events,
            "stand_in": self.stand_in,
        }


@dataclass
class TransportRun:
    """The architecture of one transport, with its world and handles."""

    world: World
    architecture: Architecture
    grid: TableGrid
    motor: Motor
    index_memory: IndexMemory
    relations: Relations
    target: str
    relation: str
    reference: str
    parameters: TransportParameters
    recorder: Recorder | None = None


def build_transport(
    scene: Scene,
    target: str,
    relation: str,
    reference: str,
    seed: int = 0,
    params: TransportParameters | None = None,
    backend: str | None = None,
    record: bool = False,
) -> TransportRun:
    """The world, the motor and index memory, the stand-ins and the sensor inputs, wired."""
    p = params or TransportParameters()
    names = scene.names()
    for role, name in (("target", target), ("reference", reference)):
        if name not in names:
            raise ValueError(f"{role} {name!r} is not in the scene; objects: {', '.join(names)}")
    if target == reference:
        raise ValueError("the target and the reference must be different objects")
    spatial_relation(relation)  # ValueError naming the known relations
    world = World(scene, seed=seed)
    grid = TableGrid.over_table(scene.table.size, 0.01)
    arch = Architecture(dt=p.dt, seed=seed, backend=backend)
    memory = build_index_memory(
        arch, grid, p.max_objects, p.index_memory, readers=("reach", "relation")
    )
    motor = build_motor(arch, grid, p.max_objects, p.motor)
    relations = build_relations(arch, grid, p.relations)
    n_o = p.max_objects
    stand_ins = {
        "task": (len(action_concepts()),),
        "target_index": (n_o,),
        "reference_index": (n_o,),
        "target_height": (p.motor.arm.height_samples,),
        "place_height": (p.motor.arm.height_samples,),
    }
    for name, shape in stand_ins.items():
        arch.add(ExternalInput(f"standin.{name}", shape))
        wire(arch, OutputPort(f"standin.{name}"), motor.inputs[name])
    for name, shape in (("index", (n_o,)), ("location", grid.shape), ("gate", ())):
        arch.add(ExternalInput(f"standin.write_{name}", shape))
        wire(arch, OutputPort(f"standin.write_{name}"), memory.inputs[name])
    for name in BODY_SENSORS:
        arch.add(ExternalInput(f"sensor.{name}", motor.inputs[name].shape))
        wire(arch, OutputPort(f"sensor.{name}"), motor.inputs[name])
    wire(arch, memory.outputs["recall.reach"], motor.inputs["recall"])
    wire(arch, motor.outputs["read.target"], memory.inputs["read.reach"])
    wire(arch, motor.outputs["read.reference"], memory.inputs["read.reach"])
    # the relation network: reference recalled through its own reader, Place boosts it, its
    # CoS writes the selected place into the relational object's slot
    arch.add(ExternalInput("standin.relative_to", (n_o,)))
    arch.add(ExternalInput("standin.occupied", grid.shape))
    wire(arch, OutputPort("standin.relative_to"), memory.inputs["read.relation"])
    wire(arch, OutputPort("standin.occupied"), relations.inputs["occupied"])
    wire(
        arch,
        memory.outputs["recall.relation"],
        relations.inputs["reference"],
        recall_over_indices(n_o, grid),
    )
    wire(arch, motor.outputs["place_intention"], relations.inputs["boost"])
    wire(arch, relations.outputs["location"], memory.inputs["location"])
    wire(arch, relations.outputs["cos"], memory.inputs["gate"])
    add_search_stand_in(arch, p, relations, memory, relation)
    run = TransportRun(world, arch, grid, motor, memory, relations, target, relation, reference, p)
    if record:
        nodes = [
            getattr(motor.behaviours[b], kind)
            for b in SEQUENCE
            for kind in ("intention", "cos", "memory")
        ]
        fields = [
            motor.outputs["arm_target"].element,
            motor.outputs["aperture"].element,
            memory.outputs["memory"].element,
            relations.outputs["location"].element,
        ]
        run.recorder = Recorder(arch, [*fields, *nodes], interval=p.record_interval)
    return run


def _sense(run: TransportRun, previous) -> tuple:
    """Encode the body's state into the sensor inputs; return it for the next speed."""
    obs = run.world.observe(images=False)
    ee, opening = obs.ee_position, obs.gripper_opening
    p = run.parameters
    values = encode_body(run.grid, p.motor, ee, opening, obs.holding, previous, p.control_period)
    for name, value in values.items():
        run.architecture[f"sensor.{name}"].value = value
    return ee, opening


def _step(run: TransportRun, previous, act: bool = True):
    p = run.parameters
    previous = _sense(run, previous)
    run.architecture.run(duration=p.control_period)
    if act:
        command = motor_command(run.architecture, run.motor)
        run.world.command(ee_target=command.ee_target, gripper=command.gripper)
    run.world.step(p.control_period)
    return previous


def _write(run: TransportRun, slot: int, name: str, previous):
    """Stand-in perception: write ``name``'s scene location into index slot ``slot``."""
    arch, p = run.architecture, run.parameters
    obj = run.world.scene.objects[run.world.scene.names().index(name)]
    arch["standin.write_index"].value = np.eye(p.max_objects)[slot]
    arch["standin.write_location"].value = gaussian_on_grid(run.grid, *obj.position, p.write_sigma)
    arch["standin.write_gate"].value = 1.0
    for _ in range(round(p.write_ms / p.control_period)):
        previous = _step(run, previous, act=False)
    for key in ("index", "location", "gate"):
        element = arch[f"standin.write_{key}"]
        element.value = np.zeros(element.shape)
    for _ in range(round(p.settle_ms / p.control_period)):
        previous = _step(run, previous, act=False)
    return previous


def _positions(world: World) -> dict[str, list[float]]:
    return {s.name: [round(float(v), 5) for v in s.position] for s in world.ground_truth()}


def run_transport(run: TransportRun, max_time_ms: float | None = None) -> TransportResult:
    """Stand-in perception first, then the neural transport until Transport's CoS (plus a
    short settling time) or ``max_time_ms`` of simulated time."""
    arch, p, motor = run.architecture, run.parameters, run.motor
    scene = run.world.scene
    limit = max_time_ms or p.max_time_ms
    result = TransportResult(False, 0.0, start_objects=_positions(run.world))
    previous = None
    previous = _write(run, SLOTS["target"], run.target, previous)
    previous = _write(run, SLOTS["reference"], run.reference, previous)
    set_conceptual_stand_in(arch, scene, run.grid, run.target, run.reference)
    arm = p.motor.arm
    arch["standin.target_height"].value = encode_height(arm, object_height(scene, run.target))
    on_top = run.relation == "on_top_of"
    surface = object_height(scene, run.reference) if on_top else 0.0
    arch["standin.place_height"].value = encode_height(arm, surface)
    run.world.command(yaw=grasp_yaw(scene, run.target, p))
    arch["standin.task"].value = np.eye(len(action_concepts()))[
        action_concepts().index("transport")
    ]
    start = run.world.time_ms
    probes = [Probe("cos", motor.behaviours[b].memory, [b]) for b in SEQUENCE]
    done_at = None
    while run.world.time_ms - start < limit:
        previous = _step(run, previous)
        if float(arch[motor.behaviours["place.reach"].intention].output) > 0.5:
            stored = arch[run.index_memory.outputs["memory"].element].output[SLOTS["location"]]
            written = run.grid.centroid(stored)
            if written is not None:
                result.selected_location = written
            xy = run.grid.centroid(arch[motor.outputs["arm_target"].element].output)
            if xy is not None:
                result.place_location = xy
        for probe in probes:
            for event in probe.check(arch, result.log):
                result.events.append(
                    {"cos": event.detail["name"], "time_ms": round(event.time_ms - start, 1)}
                )
                if event.detail["name"] == "transport" and done_at is None:
                    done_at = event.time_ms
        if done_at is not None and run.world.time_ms - done_at >= p.after_cos_ms:
            break
    result.done = done_at is not None
    result.time_ms = (done_at if done_at is not None else run.world.time_ms) - start
    result.objects = _positions(run.world)
    return result
