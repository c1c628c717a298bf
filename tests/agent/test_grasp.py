"""The grasp network: the yaw field chooses a finger axis where the open fingers land on bare
table, across a long target, and holds it through the Place (scripted inputs)."""

from __future__ import annotations

import math
from pathlib import Path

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
        table, code = GRID.shape, (18,)
        shapes = {"target": table, "occupied": table, "place": table, "axis": code}
        shapes.update({"long": code, "keep_axis": code, "place_recall": code})
        for name in self.grasp.inputs:
            source = self.arch.add(ExternalInput("script." + name, shapes.get(name, ())))
            wire(self.arch, OutputPort(source.name), self.grasp.inputs[name])
            self.inputs[name] = source
        self.view(footprints)
        self.inputs["target"].value = arm_target(*TARGET)
        if axis is not None:
            self.inputs["axis"].value = axis_code(axis)

    def remember_axis(self, axis: float) -> None:
        """The target's remembered footprint axis (orientation memory's recall)."""
        for name in ("axis", "long", "keep_axis"):
            self.inputs[name].value = axis_code(axis)

    def view(self, footprints) -> None:
        occupied = np.clip(sum(footprints, np.zeros(GRID.shape)), 0.0, 1.0)
        self.inputs["occupied"].value = BARE + (OBJECT - BARE) * occupied

    def run(self, ms: float, reaching: float, holding: float, placing: float = 0.0) -> float | None:
        self.inputs["reaching"].value = reaching
        self.inputs["holding"].value = holding
        self.inputs["placing"].value = placing
        self.arch.run(duration=ms)
        return yaw_of(self.arch[self.grasp.outputs["yaw"].element].output, math.nan)

    def place_axis(self) -> float:
        """The place axis field's peak (rad), NaN without one."""
        return yaw_of(self.arch[self.grasp.outputs["place_axis"].element].output, math.nan)


def axis_code(axis: float, width: int = 1) -> np.ndarray:
    """The orientation code of an axis: ``width`` samples of 1 round its sample."""
    code = np.zeros(18)
    centre = round(axis / math.pi * 18)
    for k in range(centre - (width - 1) // 2, centre + width // 2 + 1):
        code[k % 18] = 1.0
    return code


def axis_distance(a: float, b: float) -> float:
    """Angle (rad) between two finger axes (the gripper is symmetric: modulo 180 deg)."""
    return abs((a - b + math.pi / 2) % math.pi - math.pi / 2)


def ends_clearance(
    centre: tuple[float, float], reach: float, angle: float, square_at: tuple[float, float]
) -> float:
    """Smallest distance (m) from the two points ``reach`` to either side of ``centre`` along
    ``angle`` (open finger pads, a banana's tips) to the edge of a cube standing at
    ``square_at``."""
    gaps = []
    for side in (1.0, -1.0):
        px = centre[0] + side * reach * math.cos(angle)
        py = centre[1] + side * reach * math.sin(angle)
        dx = max(abs(px - square_at[0]) - CUBE_HALF, 0.0)
        dy = max(abs(py - square_at[1]) - CUBE_HALF, 0.0)
        gaps.append(math.hypot(dx, dy))
    return min(gaps)


def pad_clearance(yaw: float, neighbour: tuple[float, float]) -> float:
    """Smallest distance (m) from an open finger pad's centre to a cube beside the target."""
    return ends_clearance(TARGET, GraspParameters().finger_reach, yaw, neighbour)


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


def test_a_remembered_axis_does_not_choose_the_yaw_before_the_reach_sees_the_neighbours():
    """Layout 19 of the trials: the blue donut remembered with the axis of the banana lying
    beside it (its attended footprint took in the banana's end). Transport's intention comes
    ~200 ms before Grab reaches: the axis alone formed a yaw peak then, across the remembered
    axis, and it held against the neighbour under a finger. The axis counts only with the
    reach's grasp point, together with the free space round it."""
    neighbour = (TARGET[0] + 0.065, TARGET[1])
    rig = Rig([arm_target(*TARGET, radius=0.035), square(*neighbour)], axis=math.radians(90))
    assert pad_clearance(0.0, neighbour) == 0.0  # across the remembered axis: on the cube
    assert math.isnan(rig.run(200, reaching=0, holding=1)), "a yaw peak before the reach"
    yaw = rig.run(700, reaching=1, holding=1)
    assert not math.isnan(yaw), "no yaw peak formed"
    assert pad_clearance(yaw, neighbour) >= 0.01, math.degrees(yaw)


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


# --- the place axis of a long carried object -------------------------------------------------

PLACE = (0.1, -0.12)
BANANA_TIP = 0.084  # the world's banana: its tips 8.4 cm from its centre


def relation_place(x: float, y: float, radius: float = 0.03) -> np.ndarray:
    """The relation network's location peak (a disk)."""
    return (np.hypot(X - x, Y - y) <= radius).astype(float)


def tip_clearance(axis: float, neighbour: tuple[float, float]) -> float:
    """Smallest distance (m) from the carried banana's tips, put at PLACE along ``axis``, to
    a cube beside the place."""
    return ends_clearance(PLACE, BANANA_TIP, axis, neighbour)


def choose_place_axis(rig: Rig, ms: float = 150.0) -> float:
    """The relation's place peak for ``ms`` (as long as its CoS writes the memory)."""
    rig.inputs["place"].value = relation_place(*PLACE)
    rig.run(ms, reaching=0, holding=0)
    return rig.place_axis()


@pytest.mark.parametrize("axis_deg", [0, 50, 130])
def test_a_long_target_keeps_its_axis_where_its_body_fits(axis_deg):
    axis = math.radians(axis_deg)
    rig = Rig([square(*TARGET)])
    rig.remember_axis(axis)
    chosen = choose_place_axis(rig)
    assert not math.isnan(chosen), "no place axis formed"
    assert axis_distance(chosen, axis) < math.radians(15), math.degrees(chosen)


@pytest.mark.parametrize("axis_deg", [0, 50, 130])
def test_a_neighbour_under_the_carried_body_turns_the_place_axis(axis_deg):
    """A cube 7 cm from the place along the target's axis: kept, a tip would lie on it; the
    place axis chosen within the 150 ms of the relation's CoS keeps both tips >= 1 cm off."""
    axis = math.radians(axis_deg)
    cube = (PLACE[0] + 0.07 * math.cos(axis), PLACE[1] + 0.07 * math.sin(axis))
    rig = Rig([square(*TARGET), square(*cube)])
    rig.remember_axis(axis)
    chosen = choose_place_axis(rig)
    assert tip_clearance(axis, cube) == 0.0  # keeping the axis would fail
    assert not math.isnan(chosen), "no place axis formed"
    assert tip_clearance(chosen, cube) >= 0.01, math.degrees(chosen)


def test_a_round_target_gets_no_place_axis():
    rig = Rig([square(*TARGET), square(PLACE[0] + 0.07, PLACE[1])])
    assert math.isnan(choose_place_axis(rig, ms=500))


def test_no_place_axis_without_the_relation_place():
    rig = Rig([square(*TARGET)])
    rig.remember_axis(0.3)
    rig.run(500, reaching=0, holding=0)
    assert math.isnan(rig.place_axis())


@pytest.mark.parametrize("width", [1, 3])
def test_the_place_turns_the_fingers_across_the_remembered_place_axis(width):
    """Grasped across a banana at 20 deg; the place's remembered axis 100 deg (1 or 3 samples
    of the memory): the Place turns the fingers across it (~10 deg), Transport's end lets it
    go; without a remembered place axis the grasp yaw is kept."""
    axis, place_axis = math.radians(20), math.radians(100)
    rig = Rig([ellipse(*TARGET, axis, 0.065, 0.018)])
    rig.remember_axis(axis)
    grasped = rig.run(1000, reaching=1, holding=1)
    assert axis_distance(grasped, axis + math.pi / 2) < math.radians(15)
    kept = rig.run(1000, reaching=0, holding=1, placing=1)
    assert axis_distance(kept, grasped) < math.radians(10)
    rig.inputs["place_recall"].value = axis_code(place_axis, width)
    turned = rig.run(1000, reaching=0, holding=1, placing=1)
    assert axis_distance(turned, place_axis + math.pi / 2) < math.radians(15), math.degrees(turned)
    assert math.isnan(rig.run(1000, reaching=0, holding=0, placing=0))


def test_no_turn_before_the_place():
    """The place's axis is remembered from the relation's CoS on; during Grab it must not
    turn the fingers off the target's axis."""
    axis = math.radians(20)
    rig = Rig([ellipse(*TARGET, axis, 0.065, 0.018)])
    rig.remember_axis(axis)
    rig.inputs["place_recall"].value = axis_code(math.radians(100))
    grasped = rig.run(1000, reaching=1, holding=1)
    assert axis_distance(grasped, axis + math.pi / 2) < math.radians(15)


def test_in_a_crowded_place_the_least_covered_axis_still_forms():
    """Layout 9 of the trials: the place 7 cm beside a cube along the banana's axis (20 deg)
    and 13.5 cm from a plate (radius 8 cm) the other way: every axis covers something, the
    least covered still forms and keeps both tips >= 1 cm off the cube."""
    axis = math.radians(20)
    cube = (PLACE[0] - 0.07 * math.cos(axis), PLACE[1] - 0.07 * math.sin(axis))
    plate_dir = math.radians(105)
    plate = (PLACE[0] + 0.135 * math.cos(plate_dir), PLACE[1] + 0.135 * math.sin(plate_dir))
    plate_disc = (np.hypot(X - plate[0], Y - plate[1]) <= 0.08).astype(float)
    rig = Rig([square(*TARGET), square(*cube), plate_disc])
    rig.remember_axis(axis)
    chosen = choose_place_axis(rig)
    assert tip_clearance(axis, cube) == 0.0
    assert not math.isnan(chosen), "no place axis formed"
    assert tip_clearance(chosen, cube) >= 0.01, math.degrees(chosen)


def test_the_recorded_place_of_layout_9_turns_the_banana_off_the_green_cube():
    """Recorded from the closed loop (layout 9 of the trials, the relation's CoS of A4): the
    last view and the relation's location peak 8.6 cm from the green cube along the banana's
    remembered axis (10-30 deg); kept, the banana rolled off the cube and the table (the
    curved body reaches further than its tips' chord). Every axis covers something there;
    the place axis still forms and keeps both tips >= 4 cm off the cube."""
    recorded = np.load(Path(__file__).parent.parent / "data" / "layout09_place.npz")
    green_cube, axis = (0.109, -0.192), math.radians(20)
    rig = Rig([])
    rig.inputs["occupied"].value = recorded["last_view"].astype(float)
    rig.remember_axis(axis)
    rig.inputs["long"].value = rig.inputs["keep_axis"].value = axis_code(axis, 3)
    rig.inputs["place"].value = recorded["location"].astype(float)
    rig.run(150, reaching=0, holding=0)
    chosen = rig.place_axis()
    place = GRID.centroid(recorded["location"].astype(float))
    assert not math.isnan(chosen), "no place axis formed"

    def clearance(a: float) -> float:
        return ends_clearance(place, BANANA_TIP, a, green_cube)

    assert clearance(axis) < 0.02  # kept: a tip 1.6 cm from the cube (the banana is curved)
    assert clearance(chosen) >= 0.04, math.degrees(chosen)


def test_the_recorded_grasp_of_layout_19_forms_a_yaw_off_the_banana():
    """Recorded from the closed loop (layout 19 of the trials, A1's Grab of the blue donut
    with the banana put 1.7 cm beside it): every yaw costs something; a yaw peak still forms
    and both open pads land on bare table (at the start yaw one lands on the banana)."""
    recorded = np.load(Path(__file__).parent.parent / "data" / "layout19_grasp.npz")
    view = recorded["last_view"].astype(float)
    rig = Rig([])
    rig.inputs["occupied"].value = view
    rig.inputs["target"].value = recorded["arm_target"].astype(float)
    yaw = rig.run(700, reaching=1, holding=1)
    centre = GRID.centroid(recorded["arm_target"].astype(float))

    def pads_on_objects(a: float) -> int:
        reach = GraspParameters().finger_reach
        count = 0
        for side in (1.0, -1.0):
            px, py = centre[0] + side * reach * math.cos(a), centre[1] + side * reach * math.sin(a)
            count += int((view[np.hypot(X - px, Y - py) <= 0.01] > 1.0).any())
        return count

    assert pads_on_objects(0.0) >= 1
    assert not math.isnan(yaw), "no yaw peak formed"
    assert pads_on_objects(yaw) == 0, math.degrees(yaw)
