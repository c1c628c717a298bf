"""Labelled stand-ins of ``intentio agent transport`` for what other sub-networks will give:
perception (object heights and grasp orientation from the scene file), scene memory (the
occupied places) and the conceptual structure (role indices, the relation concept, the search
of the relational object). Nothing here reads the world's ground truth.
"""

from __future__ import annotations

import math

import numpy as np

from intentio.dft import (
    AbsSigmoid,
    Architecture,
    ExternalInput,
    GaussKernel,
    NeuralField,
    StaticGain,
    WeightMatrix,
)
from intentio.world import Scene
from intentio.world.assets import object_geoms

from .index_memory import IndexMemory
from .parameters import TransportParameters
from .ports import OutputPort, wire
from .relations import Relations
from .table_grid import TableGrid

SLOTS = {"target": 0, "reference": 1, "location": 2}  # index-memory slots of the roles


def object_height(scene: Scene, name: str) -> float:
    """Stand-in for the attended height: a scene object's height (m) as it rests."""
    obj = scene.objects[scene.names().index(name)]
    return 2.0 * object_geoms(obj, "1 1 1 1")[1]


# the yaws that grasp a shape across a narrow side, as offsets from its own yaw (rad), and
# the step between them: round shapes any way, a cube on either pair of faces
GRASP_YAWS: dict[str, tuple[float, float]] = {
    "cube": (0.0, math.pi / 2),
    "block": (math.pi / 2, math.pi),
    "banana": (math.pi / 2, math.pi),
    "sphere": (0.0, math.pi / 12),
    "cylinder": (0.0, math.pi / 12),
    "donut": (0.0, math.pi / 12),
    "plate": (0.0, math.pi / 12),
}


def finger_clearance(
    scene: Scene, name: str, yaw: float, p: TransportParameters | None = None
) -> float:
    """Smallest gap (m) between the open fingers, descending at ``yaw`` onto object
    ``name``, and the footprints of the other objects (negative: a finger lands on one)."""
    p = p or TransportParameters()
    names = scene.names()
    centre = np.asarray(scene.objects[names.index(name)].position)
    axis = np.array([math.cos(yaw), math.sin(yaw)]) * p.finger_reach
    gaps = [
        math.dist(pad, o.position) - o.footprint_radius - p.pad_radius
        for pad in (centre + axis, centre - axis)
        for o, n in zip(scene.objects, names)
        if n != name
    ]
    return min(gaps, default=math.inf)


def grasp_yaw(scene: Scene, name: str, p: TransportParameters | None = None) -> float:
    """Stand-in for a perceived grasp orientation: of the yaws that close the gripper across
    a narrow side of the object, the one whose open fingers keep farthest from the other
    objects (up to ``enough_clearance``; then the one nearest the object's own yaw)."""
    p = p or TransportParameters()
    obj = scene.objects[scene.names().index(name)]
    offset, step = GRASP_YAWS[obj.shape]
    base = math.radians(obj.yaw) + offset
    candidates = [base + k * step for k in range(round(math.pi / step))]

    def preference(yaw: float) -> tuple[float, float]:
        return min(finger_clearance(scene, name, yaw, p), p.enough_clearance), -abs(yaw - base)

    best = max(candidates, key=preference)
    return (best + math.pi / 2) % math.pi - math.pi / 2  # the gripper is symmetric: near 0


def occupied_places(scene: Scene, grid: TableGrid, free: tuple[str, ...]) -> np.ndarray:
    """Stand-in for scene memory: the footprints of the objects not named in ``free``."""
    occupied = np.zeros(grid.shape)
    rows, cols = np.indices(grid.shape)
    for obj, name in zip(scene.objects, scene.names()):
        if name not in free:
            r, c = grid.to_samples(*obj.position)
            radius = obj.footprint_radius / grid.resolution
            occupied = np.maximum(occupied, np.hypot(rows - r, cols - c) <= radius)
    return occupied


def add_search_stand_in(
    arch: Architecture,
    p: TransportParameters,
    relations: Relations,
    memory: IndexMemory,
    relation: str,
) -> None:
    """Stand-in for the conceptual structure's search of the relational object: while
    ``search`` is on it produces the object's relation concept (which selects the template)
    and names its index (slot 2) to index memory; the relation CoS and the search switch
    ``found`` on, which latches and ends the search, as the structure moves on after a
    match. The relation concept then goes off, the location peak decays and the written place
    stays in slot 2 (a concept left on would drag it: ``next_to``'s ring lets the location
    peak wander). Neural, so that the write lasts as long as the dynamics need."""
    sigmoid = AbsSigmoid(beta=p.motor.behaviour.beta)
    arch.add(ExternalInput("standin.search_request"))
    arch.add(NeuralField("standin.search", tau=p.search_tau, sigmoid=sigmoid))
    arch.add(
        NeuralField(
            "standin.found",
            tau=p.found_tau,
            sigmoid=sigmoid,
            lateral_kernels=[GaussKernel(p.found_self, sigmas=())],
        )
    )
    arch.connect("standin.search_request", "standin.search", StaticGain(p.search_gain))
    arch.connect("standin.found", "standin.search", StaticGain(-p.found_inhibition))
    arch.connect(relations.outputs["cos"].element, "standin.found", StaticGain(p.found_gain))
    arch.connect("standin.search", "standin.found", StaticGain(p.found_gain))
    slot = np.eye(p.max_objects)[SLOTS["location"]][:, None]
    wire(arch, OutputPort("standin.search"), memory.inputs["index"], WeightMatrix(slot))
    concept = np.eye(len(relations.relations))[relations.relations.index(relation)][:, None]
    wire(arch, OutputPort("standin.search"), relations.inputs["relation"], WeightMatrix(concept))


def set_conceptual_stand_in(
    arch: Architecture, scene: Scene, grid: TableGrid, target: str, reference: str
) -> None:
    """What the conceptual structure and scene memory would give once both objects are
    found: the role indices, the reference's index for the relation reader, the search of
    the relational object, and the occupied places. The target is in
    the hand when Place chooses; the reference is left free too, because the relation network
    gives back only its recalled peak (~4.5 cm across), narrower than a plate (14 cm), whose
    rim would then block ``on_top_of``."""
    slots = np.eye(len(arch["standin.target_index"].value))
    arch["standin.target_index"].value = slots[SLOTS["target"]]
    arch["standin.reference_index"].value = slots[SLOTS["location"]]
    arch["standin.relative_to"].value = slots[SLOTS["reference"]]
    arch["standin.search_request"].value = 1.0
    arch["standin.occupied"].value = occupied_places(scene, grid, (target, reference))
