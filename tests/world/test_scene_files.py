"""Scene files and their errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from intentio.plans import COLOURS as PLAN_COLOURS
from intentio.plans import SHAPES as PLAN_SHAPES
from intentio.world import COLOURS, SHAPES, SceneError, load_scene, parse_scene_text

FIG1 = Path(__file__).resolve().parents[2] / "examples" / "fig1" / "scene.yaml"


def test_fig1_scene_has_the_plan_objects_and_distractors():
    scene = load_scene(FIG1)
    pairs = {(o.color, o.shape) for o in scene.objects}
    assert {
        ("blue", "donut"),
        ("green", "plate"),
        ("red", "cube"),
        ("orange", "cube"),
        ("yellow", "banana"),
        ("yellow", "plate"),
    } <= pairs
    assert {("blue", "cube"), ("red", "donut"), ("green", "cube")} <= pairs


def test_world_palette_matches_the_plan_vocabulary():
    assert tuple(COLOURS) == PLAN_COLOURS and SHAPES == PLAN_SHAPES


@pytest.mark.parametrize(
    "text,line,words",
    [
        (
            "objects:\n  - {shape: pyramid, color: red, position: [0, 0]}\n",
            2,
            ["unknown shape 'pyramid'", "donut"],
        ),
        (
            "objects:\n  - {shape: cube, color: teal, position: [0, 0]}\n",
            2,
            ["unknown colour 'teal'", "cyan"],
        ),
        ("objects:\n  - {shape: cube, color: red, position: [0.5, 0]}\n", 2, ["off the table"]),
        (
            "objects:\n  - {shape: cube, color: red, position: [0, 0]}\n"
            "  - {shape: donut, color: blue, position: [0.02, 0.01]}\n",
            3,
            ["overlaps objects[0]"],
        ),
        (
            "table: {size: [1.6, 1.0]}\nobjects:\n"
            "  - {shape: cube, color: red, position: [0.7, 0]}\n",
            3,
            ["out of the arm's reach"],
        ),
        (
            "objects:\n  - {shape: cube, color: red, position: [0, 0], weight: 3}\n",
            2,
            ["Extra inputs"],
        ),
    ],
)
def test_scene_errors(text, line, words):
    with pytest.raises(SceneError) as info:
        parse_scene_text(text, source="scene.yaml")
    assert info.value.line == line, str(info.value)
    assert str(info.value).startswith(f"scene.yaml:{line}:")
    for w in words:
        assert w in str(info.value)


def test_unreadable_and_invalid_yaml(tmp_path):
    with pytest.raises(SceneError, match="cannot read"):
        load_scene(tmp_path / "missing.yaml")
    with pytest.raises(SceneError, match="not valid YAML"):
        parse_scene_text("objects: [unclosed")
