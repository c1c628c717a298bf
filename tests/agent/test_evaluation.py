"""Judging runs from hand-made final positions: every relation, the height of on_top_of, the
order against the plan's partial order, unmatched objects and disturbed bystanders."""

from pathlib import Path

import pytest

from intentio.agent.evaluation import (
    displaced_objects,
    evaluate,
    initial_positions,
    judge,
    match_objects,
    moved_objects,
)
from intentio.plans import load_plan, parse_plan_text
from intentio.world.scene import load_scene, parse_scene_text

FIG1 = Path(__file__).resolve().parents[2] / "examples" / "fig1"
SCENE = parse_scene_text(
    """
table: {size: [0.6, 0.5]}
objects:
  - {shape: cube, color: red, position: [0.2, 0.1]}
  - {shape: plate, color: green, position: [0.0, 0.0]}
""",
    "two.yaml",
)
PLATE_TOP = 0.012  # the plate's centre is 6 mm up, its top 12 mm
CUBE_UP = 0.0225  # a 4.5 cm cube's centre above what it rests on


def one_action(relation: str):
    return parse_plan_text(
        "objects: {T: [red, cube], R: [green, plate]}\n"
        f"actions:\n  A1: {{action: transport, target: T, reference: {{{relation}: R}}}}\n"
    )


def final(target_xyz, plate=(0.0, 0.0, 0.006)):
    return {"red_cube": list(target_xyz), "green_plate": list(plate)}


# (relation, a placement that satisfies it, one that does not); the plate is at the origin
CASES = [
    ("on_top_of", (0.01, -0.01, PLATE_TOP + CUBE_UP), (0.06, 0.0, CUBE_UP)),
    ("left_of", (0.0, 0.15, CUBE_UP), (0.0, -0.15, CUBE_UP)),
    ("right_of", (0.02, -0.14, CUBE_UP), (0.0, 0.15, CUBE_UP)),
    ("in_front_of", (-0.15, 0.0, CUBE_UP), (0.15, 0.0, CUBE_UP)),
    ("behind", (0.15, 0.03, CUBE_UP), (-0.15, 0.0, CUBE_UP)),
    ("next_to", (-0.1, 0.1, CUBE_UP), (0.3, 0.0, CUBE_UP)),
]


@pytest.mark.parametrize("relation,good,bad", CASES, ids=[c[0] for c in CASES])
def test_every_relation_is_judged_by_its_geometry(relation, good, bad):
    plan = one_action(relation)
    satisfied, success = judge(plan, SCENE, final(good), ["A1"], True)
    assert satisfied == {"A1": True} and success
    satisfied, success = judge(plan, SCENE, final(bad), ["A1"], True)
    assert satisfied == {"A1": False} and not success


def test_left_and_right_are_as_the_robot_sees_the_table():
    # the robot looks along +x: its left is +y
    assert judge(one_action("left_of"), SCENE, final((0.0, 0.15, CUBE_UP)), ["A1"], True)[1]
    assert not judge(one_action("right_of"), SCENE, final((0.0, 0.15, CUBE_UP)), ["A1"], True)[1]


def test_on_top_of_needs_the_target_resting_on_the_reference():
    plan = one_action("on_top_of")
    over_it_in_the_air = (0.0, 0.0, PLATE_TOP + CUBE_UP + 0.05)
    evaluation = evaluate(plan, SCENE, final(over_it_in_the_air), ["A1"], True)
    assert not evaluation.success
    assert "not resting" in evaluation.verdicts["A1"].reason
    # within the tolerance of a slight tilt it counts
    tilted = (0.0, 0.0, PLATE_TOP + CUBE_UP + 0.008)
    assert judge(plan, SCENE, final(tilted), ["A1"], True)[1]


def test_success_needs_completion_and_the_completed_order():
    plan = one_action("on_top_of")
    placed = final((0.0, 0.0, PLATE_TOP + CUBE_UP))
    assert judge(plan, SCENE, placed, ["A1"], False) == ({"A1": True}, False)
    evaluation = evaluate(plan, SCENE, placed, [], True)
    assert evaluation.verdicts["A1"].reason == "never completed" and not evaluation.success


FIG1_PLAN = load_plan(FIG1 / "plan.yaml")
FIG1_SCENE = load_scene(FIG1 / "scene.yaml")


def fig1_done():
    """Final positions of a perfect Figure-1 run (plates: green at (-0.02, -0.05), yellow at
    (-0.18, -0.14))."""
    positions = initial_positions(FIG1_SCENE)
    positions["blue_donut"] = [-0.02, -0.05, PLATE_TOP + 0.01]
    positions["red_cube"] = [-0.02, 0.10, CUBE_UP]  # left of the green plate
    positions["orange_cube"] = [-0.18, -0.14, PLATE_TOP + CUBE_UP]
    positions["yellow_banana"] = [-0.01, -0.20, 0.0136]  # right of the green plate
    return positions


@pytest.mark.parametrize(
    "order,allowed",
    [
        (["A1", "A2", "A3", "A4"], True),
        (["A3", "A1", "A4", "A2"], True),
        (["A3", "A4", "A1", "A2"], True),
        (["A2", "A1", "A3", "A4"], False),  # A2 before the A1 it comes after
        (["A1", "A4", "A3", "A2"], False),
        (["A1", "A2", "A3"], False),  # A4 missing
        (["A1", "A2", "A3", "A4", "A4"], False),  # an action twice
    ],
)
def test_the_order_must_be_a_linear_extension_of_the_plan(order, allowed):
    satisfied, success = judge(FIG1_PLAN, FIG1_SCENE, fig1_done(), order, True)
    assert success is allowed
    assert evaluate(FIG1_PLAN, FIG1_SCENE, fig1_done(), order, True).order_allowed is allowed


def test_figure_1_objects_match_by_colour_and_shape_despite_distractors():
    matches, problems = match_objects(FIG1_PLAN, FIG1_SCENE)
    assert problems == []
    assert matches == {
        "O1": "blue_donut",
        "O2": "green_plate",
        "O3": "red_cube",
        "O4": "orange_cube",
        "O5": "yellow_plate",
        "O6": "yellow_banana",
    }
    assert moved_objects(FIG1_PLAN, FIG1_SCENE) == {
        "blue_donut",
        "red_cube",
        "orange_cube",
        "yellow_banana",
    }


def test_missing_and_ambiguous_objects_give_reasons_and_fail():
    plan = parse_plan_text(
        "objects: {T: [purple, sphere], R: [plate]}\n"
        "actions:\n  A1: {action: transport, target: T, reference: {on_top_of: R}}\n"
    )
    evaluation = evaluate(plan, FIG1_SCENE, initial_positions(FIG1_SCENE), ["A1"], True)
    assert not evaluation.success
    assert any("T (purple sphere): no such object" in p for p in evaluation.problems)
    assert any("ambiguous" in p and "green_plate" in p for p in evaluation.problems)
    assert "not in the scene" in evaluation.verdicts["A1"].reason


def test_displaced_objects_reports_bystanders_moved_more_than_a_centimetre():
    start = initial_positions(FIG1_SCENE)
    end = fig1_done()
    end["red_donut"] = [start["red_donut"][0] + 0.008, start["red_donut"][1], 0.01]  # 8 mm
    end["green_cube"] = [start["green_cube"][0], start["green_cube"][1] - 0.03, CUBE_UP]
    moved = displaced_objects(start, end, exclude=moved_objects(FIG1_PLAN, FIG1_SCENE))
    assert list(moved) == ["green_cube"] and moved["green_cube"] == pytest.approx(0.03)
    assert displaced_objects(start, start) == {}
