"""A scripted pick-and-place from ground-truth poses: a check of the world, not of the agent."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .world import World

GRASP_DEPTH = {
    "cube": 0.6,
    "block": 0.6,
    "sphere": 0.55,
    "cylinder": 0.7,
    "donut": 1.0,
    "banana": 1.0,
    "plate": 1.0,
}  # grasp height as a fraction of the object height


@dataclass
class PlaceResult:
    """How a scripted pick-and-place went."""

    grasped: bool
    placed: bool
    final_position: np.ndarray
    offset: float  # horizontal distance from the place target (m)
    time_ms: float


def _move(
    world: World, target, tolerance: float = 0.004, timeout_ms: float = 6000.0, **kwargs
) -> bool:
    world.command(ee_target=target, **kwargs)
    start = world.time_ms
    target = np.asarray(target, float)
    while world.time_ms - start < timeout_ms:
        world.step(20)
        at_goal = np.allclose(world.arm.setpoint, target, atol=1e-6)
        if at_goal and np.linalg.norm(world.data.site_xpos[world._ee] - target) < tolerance:
            return True
    return False


def _height(state) -> float:
    return 2 * state.position[2]  # objects rest on the table: the centre is at half height


def pick_and_place(world: World, name: str, onto: str) -> PlaceResult:
    """Grab object ``name`` (ground truth pose) and put it on top of object ``onto``."""
    start = world.time_ms
    truth = {s.name: s for s in world.ground_truth()}
    obj, base = truth[name], truth[onto]
    height = _height(obj) if obj.shape not in ("donut", "banana") else 2 * obj.position[2]
    grasp_z = max(0.008, height * GRASP_DEPTH[obj.shape] - 0.01)
    above = np.array([obj.position[0], obj.position[1], 0.12])
    world.command(gripper="open")
    _move(world, above, align_to_object=True)
    _move(world, [obj.position[0], obj.position[1], grasp_z], tolerance=0.003)
    world.command(gripper="closed")
    world.step(500)
    _move(world, [obj.position[0], obj.position[1], 0.16])
    grasped = world.holding()
    place_z = 2 * base.position[2] + grasp_z + 0.006  # release just above the plate
    _move(world, [base.position[0], base.position[1], 0.16])
    _move(world, [base.position[0], base.position[1], place_z], tolerance=0.004)
    world.command(gripper="open")
    world.step(400)
    _move(world, [base.position[0], base.position[1], 0.16])
    world.step(500)
    final = {s.name: s for s in world.ground_truth()}[name].position
    offset = float(np.linalg.norm(final[:2] - base.position[:2]))
    placed = offset < 0.02 and final[2] > 2 * base.position[2]
    return PlaceResult(grasped, placed, final, offset, world.time_ms - start)
