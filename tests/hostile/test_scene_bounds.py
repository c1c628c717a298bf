"""Scenes: every shape's footprint follows its size, names are used as given and must be
unique, and the number of objects is bounded before the pairwise checks."""

from __future__ import annotations

import pytest

from intentio.world import SceneError
from intentio.world.palette import DEFAULT_SIZES, SHAPES
from intentio.world.scene import FOOTPRINT, MAX_OBJECTS, SceneObject, parse_scene_text


def two(shape: str, size: float, gap_factor: float) -> str:
    """Two objects of ``shape`` and ``size`` whose centres are ``gap_factor`` footprints
    apart (footprint: the sum of their two radii)."""
    distance = gap_factor * 2 * FOOTPRINT[shape] * size
    return (
        "objects:\n"
        f"  - {{shape: {shape}, color: red, position: [0.0, 0.0], size: {size}}}\n"
        f"  - {{shape: {shape}, color: blue, position: [{distance:.4f}, 0.0], size: {size}}}\n"
    )


@pytest.mark.parametrize("shape", SHAPES)
def test_every_footprint_follows_its_size(shape):
    small, large = 0.5 * DEFAULT_SIZES[shape], 1.0 * DEFAULT_SIZES[shape]
    assert SceneObject(shape=shape, color="red", position=(0, 0), size=large).footprint_radius == (
        pytest.approx(
            2 * SceneObject(shape=shape, color="red", position=(0, 0), size=small).footprint_radius
        )
    )
    # apart at 1.3 footprints of the large size: fine for both sizes; 0.9 overlaps
    parse_scene_text(two(shape, large, 1.3))
    with pytest.raises(SceneError, match="overlaps objects\\[0\\]"):
        parse_scene_text(two(shape, large, 0.9))


def test_a_large_cylinder_overlaps_what_a_small_one_does_not():
    cube = "  - {shape: cube, color: blue, position: [0.05, 0.05]}\n"
    small = "objects:\n  - {shape: cylinder, color: red, position: [0, 0], size: 0.07}\n"
    parse_scene_text(small + cube)
    large = "objects:\n  - {shape: cylinder, color: red, position: [0, 0], size: 0.2}\n"
    with pytest.raises(SceneError, match="blue cube overlaps objects\\[0\\] \\(red cylinder\\)"):
        parse_scene_text(large + cube)


def test_names_are_verbatim_and_unique():
    text = (
        "objects:\n"
        "  - {shape: cube, color: red, position: [0.0, 0.0]}\n"
        "  - {shape: cube, color: red, position: [0.1, 0.0]}\n"
        "  - {shape: cube, color: blue, position: [0.0, 0.1], name: my-cube.1}\n"
    )
    assert parse_scene_text(text).names() == ["red_cube", "red_cube_2", "my-cube.1"]
    clash = text.replace("name: my-cube.1", "name: red_cube_2")
    with pytest.raises(SceneError, match=r":4: objects\[2\].name: the name 'red_cube_2'"):
        parse_scene_text(clash)


def test_too_many_objects_are_refused_before_the_pairwise_checks():
    objects = "".join(
        f"  - {{shape: sphere, color: red, position: [0.0, {i * 1e-4:.4f}]}}\n"
        for i in range(MAX_OBJECTS + 1)
    )
    with pytest.raises(SceneError, match="objects: List should have at most 100 items"):
        parse_scene_text("objects:\n" + objects)
