"""Seeded random layouts of one object and a plate, for pick-and-place tests."""

from __future__ import annotations

import math
import random

from intentio.world import Scene, SceneError, SceneObject
from intentio.world.scene import check_scene


def random_layout(shape: str, seed: int) -> Scene:
    """A valid scene: a red ``shape`` and a green plate at random places and yaws."""
    rng = random.Random(seed * 7919 + hash(shape) % 1000)
    while True:
        objects = [
            SceneObject(
                shape=shape,
                color="red",
                yaw=rng.uniform(-90, 90),
                position=(rng.uniform(-0.22, 0.22), rng.uniform(-0.17, 0.17)),
            ),
            SceneObject(
                shape="plate",
                color="green",
                position=(rng.uniform(-0.2, 0.2), rng.uniform(-0.15, 0.15)),
            ),
        ]
        scene = Scene(objects=objects, source=f"<layout {shape} {seed}>")
        try:
            check_scene(scene)
        except SceneError:
            continue
        if math.dist(objects[0].position, objects[1].position) > 0.15:
            return scene
