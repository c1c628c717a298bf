"""The world's evaluation/test harness: moving and recolouring objects mid-run (MODEL.md 5.3
change detection tests). The agent never calls these."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from matplotlib.colors import rgb_to_hsv

from intentio.world import World, hue_degrees, load_scene, pan_tilt_towards
from intentio.world.assets import CAMERA_MAST

FIG1 = Path(__file__).resolve().parents[2] / "examples" / "fig1" / "scene.yaml"


@pytest.fixture(scope="module")
def world():
    world = World(load_scene(FIG1))
    yield world
    world.close()


def state_of(world: World, name: str):
    return next(s for s in world.ground_truth() if s.name == name)


def seen_hue(world: World, name: str) -> float:
    position = state_of(world, name).position
    world.command(camera=pan_tilt_towards(position, CAMERA_MAST))
    world.step(1500.0)
    mask = np.isin(world.render("segmentation"), world.object_geoms(name))
    hue = rgb_to_hsv(world.render("rgb")[mask].astype(float) / 255.0)[:, 0] * 2 * np.pi
    return math.degrees(math.atan2(np.sin(hue).mean(), np.cos(hue).mean())) % 360


def test_moved_object_rests_at_its_new_place(world):
    world.move_object("red_cube", (-0.05, -0.18), yaw=math.radians(40))
    world.step(500.0)
    state = state_of(world, "red_cube")
    assert np.hypot(state.position[0] + 0.05, state.position[1] + 0.18) < 0.003
    assert abs(math.degrees(state.yaw) - 40) < 2 or abs(math.degrees(state.yaw) % 90 - 40) < 2
    assert abs(state.position[2] - 0.0225) < 0.003  # still standing on the table


def test_recoloured_object_renders_and_reports_its_new_colour(world):
    scene_before = world.scene
    assert abs((seen_hue(world, "red_cube") - hue_degrees("red") + 180) % 360 - 180) <= 15
    world.recolour_object("red_cube", "cyan")
    difference = (seen_hue(world, "red_cube") - hue_degrees("cyan") + 180) % 360 - 180
    assert abs(difference) <= 15
    assert state_of(world, "red_cube").color == "cyan"
    assert next(o for o in scene_before.objects if o.color == "red" and o.shape == "cube")


def test_harness_rejects_unknown_names(world):
    with pytest.raises(KeyError, match="objects"):
        world.move_object("purple_elephant", (0.0, 0.0))
    with pytest.raises(KeyError, match="colours"):
        world.recolour_object("red_cube", "mauve")
