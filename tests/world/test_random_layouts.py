"""Random layouts of a scene's objects: reproducible, valid by the scene rules, the same objects."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from intentio.world import load_scene
from intentio.world.layouts import (
    CLEARANCE,
    LayoutError,
    free_place,
    random_layout,
    scene_yaml,
)
from intentio.world.scene import Scene, SceneObject, check_scene, parse_scene_text

FIG1 = Path(__file__).resolve().parents[2] / "examples" / "fig1" / "scene.yaml"


@pytest.fixture(scope="module")
def scene() -> Scene:
    return load_scene(FIG1)


def kinds(scene: Scene) -> list[tuple]:
    return [(o.shape, o.color, o.extent, o.name) for o in scene.objects]


def min_gap(scene: Scene) -> float:
    objs = scene.objects
    return min(
        math.dist(a.position, b.position) - a.footprint_radius - b.footprint_radius
        for i, a in enumerate(objs) for b in objs[:i]
    )  # fmt: skip


def test_layouts_are_reproducible_and_differ_between_seeds(scene):
    first, again, other = (random_layout(scene, s) for s in (3, 3, 4))
    assert first.objects == again.objects
    assert [o.position for o in first.objects] != [o.position for o in other.objects]


def test_layouts_keep_the_objects_and_obey_the_scene_rules(scene):
    for seed in range(1, 21):
        layout = random_layout(scene, seed)
        check_scene(layout)
        assert kinds(layout) == kinds(scene)
        assert min_gap(layout) >= CLEARANCE - 1e-4  # rounded to 0.1 mm
        moved = [math.dist(a.position, b.position) for a, b in zip(layout.objects, scene.objects)]
        assert np.median(moved) > 0.05  # really another layout, not the scene again


def test_jitter_keeps_each_object_near_its_place(scene):
    layout = random_layout(scene, 7, jitter_cm=3)
    check_scene(layout)
    for a, b in zip(layout.objects, scene.objects):
        assert math.dist(a.position, b.position) <= 0.03 + 1e-4
        assert a.yaw == b.yaw


def test_a_table_too_small_is_a_clear_error():
    crowded = Scene(
        table={"size": (0.3, 0.3)},
        objects=[SceneObject(shape="plate", color=c, position=(0.0, 0.0))
                 for c in ("green", "yellow", "blue", "red", "orange")],
        source="crowded.yaml",
    )  # fmt: skip
    with pytest.raises(LayoutError, match=r"crowded.yaml: objects: cannot lay out its 5 objects"
                       r".*0.3 x 0.3 m table.*bigger table"):  # fmt: skip
        random_layout(crowded, 1)


def test_scene_yaml_reads_back_as_the_same_scene(scene):
    layout = random_layout(scene, 2)
    again = parse_scene_text(scene_yaml(layout), "layout.yaml")
    assert again.objects == layout.objects and again.table == layout.table


def test_free_place_is_valid_and_far_enough(scene):
    rng = np.random.default_rng(0)
    others = [o.position for o in scene.objects]
    for _ in range(10):
        xy = free_place(scene, 0, others, rng, min_move_m=0.08)
        assert xy is not None and math.dist(xy, others[0]) >= 0.08
        moved = scene.objects[0].model_copy(update={"position": xy})
        check_scene(scene.model_copy(update={"objects": [moved, *scene.objects[1:]]}))
