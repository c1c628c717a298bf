"""The grasp network: the yaw field chooses a finger axis where the open fingers land on bare
table, across a long target, and holds it through the Place (scripted inputs)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from intentio.agent.grasp import build_grasp, yaw_of
from intentio.agent.parameters import GraspParameters
from intentio.agent.ports import OutputPort, wire
from intentio.agent.table_grid import TableGrid
from intentio.dft import Architecture, ExternalInput

GRID = TableGrid.over_table((0.6, 0.5), 0.01)
ROWS, COLS = np.indices(GRID.shape)
X, Y = GRID.to_metres(ROWS, COLS)
TARGET = (0.05, 0.0)
CUBE_HALF = 0.0225  # the world's cube: 4.5 cm
BARE, OBJECT = 0.55, 1.55  # perception's last view


def square(x: float, y: float, half: float = CUBE_HALF) -> np.ndarray:
    return ((np.abs(X - x) <= half) & (np.abs(Y - y) <= half)).astype(float)


def ellipse(x: float, y: float, axis: float, half_length: float, half_width: float):
    u = (X - x) * math.cos(axis) + (Y - y) * math.sin(axis)
    v = -(X - x) * math.sin(axis) + (Y - y) * math.cos(axis)
    return ((u / half_length) ** 2 + (v / half_width) ** 2 <= 1).astype(float)


def arm_target(x: float, y: float, radius: float = 0.045) -> np.ndarray:
    """The motor's arm-target peak: a disk of ~63 samples, as measured in the agent."""
    return (np.hypot(X - x, Y - y) <= radius).astype(float)


class Rig:
    """The grasp network alone, its inputs scripted."""

    def __init__(self, footprints, axis: float | None = None, seed: int = 0) -> None:
        self.arch = Architecture(dt=5.0, seed=seed)
        self.grasp = build_grasp(self.arch, GRID, 18, GraspParameters())
        self.inputs = {}
        shapes = {"target": GRID.shape, "occupied": GRID.shape, "axis": (18,)}
        for name in ("target", "occupied", "axis", "reaching", "holding"):
            source = self.arch.add(ExternalInput("script." + name, shapes.get(name, ())))
            wire(self.arch, OutputPort(source.name), self.grasp.inputs[name])
            self.inputs[name] = source
        self.view(footprints)
        self.inputs["target"].value = arm_target(*TARGET)
        if axis is not None:
            code = np.zeros(18)
            code[round(axis / math.pi * 18) % 18] = 1.0
            self.inputs["axis"].value = code

    def view(self, footprints) -> None:
        occupied = np.clip(sum(footprints, np.zeros(GRID.shape)), 0.0, 1.0)
        self.inputs["occupied"].value = BARE + (OBJECT - BARE) * occupied

    def run(self, ms: float, reaching: float, holding: float) -> float | None:
        self.inputs["reaching"].value = reaching
        self.inputs["holding"].value = holding
        self.arch.run(duration=ms)
        return yaw_of(self.arch[self.grasp.outputs["yaw"].element].output, math.nan)


def axis_distance(a: float, b: float) -> float:
    """Angle (rad) between two finger axes (the gripper is symmetric: modulo 180 deg)."""
    return abs((a - b + math.pi / 2) % math.pi - math.pi / 2)


def pad_clearance(yaw: float, neighbour: tuple[float, float], half: float = CUBE_HALF) -> float:
    """Smallest distance (m) from an open finger pad's centre to a square neighbour."""
    reach = GraspParameters().finger_reach
    gaps = []
    for side in (1.0, -1.0):
        px = TARGET[0] + side * reach * math.cos(yaw)
        py = TARGET[1] + side * reach * math.sin(yaw)
        dx = max(abs(px - neighbour[0]) - half, 0.0)
        dy = max(abs(py - neighbour[1]) - half, 0.0)
        gaps.append(math.hypot(dx, dy))
    return min(gaps)


def test_with_nothing_near_a_round_target_the_fingers_keep_the_start_yaw():
    rig = Rig([square(*TARGET)])
    yaw = rig.run(1000, reaching=1, holding=1)
    assert axis_distance(yaw, 0.0) < math.radians(6)


@pytest.mark.parametrize("direction_deg", [0, 25, 60, 90, 140])
def test_a_neighbour_under_a_finger_turns_the_fingers_onto_bare_table(direction_deg):
    """A cube 5.5 cm from the target's centre (1 cm between the two): at the start yaw (the
    fingers along x) a pad lands on it for the directions near 0 and 180 deg; the chosen yaw
    keeps both pads' centres at least 2.5 cm off it whatever the direction."""
    a = math.radians(direction_deg)
    neighbour = (TARGET[0] + 0.055 * math.cos(a), TARGET[1] + 0.055 * math.sin(a))
    rig = Rig([square(*TARGET), square(*neighbour)])
    yaw = rig.run(1000, reaching=1, holding=1)
    assert not math.isnan(yaw), "no yaw peak formed"
    assert pad_clearance(yaw, neighbour) > 0.025, math.degrees(yaw)
    if direction_deg == 0:
        assert pad_clearance(0.0, neighbour) < 0.005  # the start yaw would have failed


@pytest.mark.parametrize("axis_deg", [0, 40, 90, 130])
def test_a_long_target_is_grasped_across_its_axis(axis_deg):
    axis = math.radians(axis_deg)
    rig = Rig([ellipse(*TARGET, axis, 0.065, 0.018)], axis=axis)
    yaw = rig.run(1000, reaching=1, holding=1)
    assert axis_distance(yaw, axis + math.pi / 2) < math.radians(15), math.degrees(yaw)


def test_transport_holds_the_yaw_through_the_place_and_lets_it_go_after():
    """Chosen at 115 deg away from a neighbour; then the arm target moves to a place with an
    object across that yaw (Grab's reach over): the peak stays; Transport off: no peak."""
    neighbour = (TARGET[0] + 0.055, TARGET[1] + 0.02)
    rig = Rig([square(*TARGET), square(*neighbour)])
    chosen = rig.run(1000, reaching=1, holding=1)
    assert axis_distance(chosen, 0.0) > math.radians(45)
    place = (-0.1, 0.1)
    rig.inputs["target"].value = arm_target(*place)
    across = (place[0] + 0.06 * math.cos(chosen), place[1] + 0.06 * math.sin(chosen))
    rig.view([square(*neighbour), square(*across)])
    held = rig.run(1500, reaching=0, holding=1)
    assert axis_distance(held, chosen) < math.radians(10)
    assert math.isnan(rig.run(1000, reaching=0, holding=0))


def test_transport_alone_forms_no_yaw_peak_before_grab_reaches():
    rig = Rig([square(*TARGET), square(TARGET[0] + 0.055, TARGET[1])])
    assert math.isnan(rig.run(1000, reaching=0, holding=1))
