"""Reproducible random layouts of a scene's objects: the same objects, other places.

:func:`random_layout` keeps every object of a scene (shape, colour, size, name) and draws new
positions, either anywhere on the table (``jitter_cm=None``, random yaw too) or within
``jitter_cm`` of where the scene puts it (yaw kept). A layout is valid by the scene rules
(:func:`~intentio.world.scene.check_scene`: on the table, within reach, apart) with an extra
``clearance_m`` between footprints, so that the gripper's fingers fit between neighbours. The
same scene and seed give the same layout on every machine (numpy's PCG64 stream).

:func:`free_place` finds a free valid place for one object among others (a test harness that
moves an object during a run uses it); :func:`scene_yaml` writes a scene as a scene file.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import yaml

from .scene import ARM_BASE, ARM_REACH, Scene, SceneError, SceneObject, check_scene

CLEARANCE = 0.03  # m between footprints: about a gripper finger and its travel on each side
EDGE_MARGIN = 0.02  # m between a footprint and the table's edge (the scene rule allows 0)
PLACEMENT_TRIES = 400  # samples per object before the layout is started again
LAYOUT_TRIES = 50  # whole layouts drawn before giving up with a LayoutError


class LayoutError(SceneError):
    """A scene whose objects cannot be laid out as asked (the table is too small for them)."""


def _fits(
    xy: tuple[float, float], radius: float, placed: Sequence[tuple[tuple[float, float], float]],
    half: tuple[float, float], margin: float, clearance: float,
) -> bool:  # fmt: skip
    x, y = xy
    if abs(x) + radius + margin > half[0] or abs(y) + radius + margin > half[1]:
        return False
    if math.dist(xy, ARM_BASE) > ARM_REACH:
        return False
    return all(math.dist(xy, p) >= radius + r + clearance for p, r in placed)


def _sample(
    rng: np.random.Generator, obj: SceneObject, half: tuple[float, float], margin: float,
    jitter: float | None,
) -> tuple[float, float]:  # fmt: skip
    if jitter is None:
        span = [max(h - obj.footprint_radius - margin, 0.0) for h in half]
        return (float(rng.uniform(-span[0], span[0])), float(rng.uniform(-span[1], span[1])))
    angle, distance = rng.uniform(0, 2 * math.pi), jitter * math.sqrt(rng.uniform())
    x, y = obj.position
    return (float(x + distance * math.cos(angle)), float(y + distance * math.sin(angle)))


def random_layout(
    scene: Scene,
    seed: int,
    jitter_cm: float | None = None,
    clearance_m: float = CLEARANCE,
    margin_m: float = EDGE_MARGIN,
) -> Scene:
    """The objects of ``scene`` at new places drawn from ``seed`` (see the module docstring).

    Raises :class:`LayoutError` (naming the scene and what to change) when no valid layout is
    found within ``LAYOUT_TRIES`` x ``PLACEMENT_TRIES`` samples."""
    if jitter_cm is not None and not (math.isfinite(jitter_cm) and jitter_cm > 0):
        raise ValueError(f"jitter_cm must be a positive number of centimetres, got {jitter_cm}")
    rng = np.random.default_rng(seed)
    half = (scene.table.size[0] / 2, scene.table.size[1] / 2)
    jitter = None if jitter_cm is None else jitter_cm / 100.0
    # the largest first: they are the hardest to fit once the table fills up
    order = sorted(range(len(scene.objects)), key=lambda i: -scene.objects[i].footprint_radius)
    source = f"{scene.source} (layout {seed}" + (f", jitter {jitter_cm:g} cm)" if jitter else ")")
    for _ in range(LAYOUT_TRIES):
        placed: dict[int, tuple[tuple[float, float], float]] = {}
        for i in order:
            obj = scene.objects[i]
            for _ in range(PLACEMENT_TRIES):
                xy = _sample(rng, obj, half, margin_m, jitter)
                if _fits(xy, obj.footprint_radius, list(placed.values()), half, margin_m,
                         clearance_m):  # fmt: skip
                    placed[i] = (xy, obj.footprint_radius)
                    break
            else:
                break
        if len(placed) < len(scene.objects):
            continue
        objects = []
        for i, obj in enumerate(scene.objects):
            x, y = placed[i][0]
            update = {"position": (round(x, 4), round(y, 4))}
            if jitter is None:
                update["yaw"] = round(float(rng.uniform(-90.0, 90.0)), 1)
            objects.append(obj.model_copy(update=update))
        layout = scene.model_copy(update={"objects": objects, "source": source})
        check_scene(layout)  # the rules of every scene file; _fits is stricter
        return layout
    table = f"{scene.table.size[0]:g} x {scene.table.size[1]:g} m"
    how = "anywhere on" if jitter is None else f"within {jitter_cm:g} cm of their places on"
    raise LayoutError(
        scene.source, None, "objects",
        f"cannot lay out its {len(scene.objects)} objects {how} the {table} table with "
        f"{100 * clearance_m:g} cm between them ({LAYOUT_TRIES} layouts of seed {seed} tried); "
        "use a bigger table, fewer or smaller objects" + (", or a larger jitter" if jitter else ""),
    )  # fmt: skip


def free_place(
    scene: Scene,
    index: int,
    others: Sequence[tuple[float, float]],
    rng: np.random.Generator,
    avoid: Sequence[tuple[tuple[float, float], float]] = (),
    min_move_m: float = 0.0,
    clearance_m: float = CLEARANCE,
    margin_m: float = EDGE_MARGIN,
) -> tuple[float, float] | None:
    """A place for ``scene.objects[index]`` that is valid among the other objects at
    ``others`` (their current xy, in scene order, the object's own entry ignored), outside the
    discs ``avoid`` ((xy, radius) pairs) and at least ``min_move_m`` from where it is now
    (``others[index]``). None if no such place is found in ``PLACEMENT_TRIES`` samples."""
    half = (scene.table.size[0] / 2, scene.table.size[1] / 2)
    obj = scene.objects[index]
    placed = [(tuple(p), o.footprint_radius) for j, (p, o) in enumerate(zip(others, scene.objects))
              if j != index]  # fmt: skip
    placed += [(tuple(p), r) for p, r in avoid]
    for _ in range(PLACEMENT_TRIES):
        xy = _sample(rng, obj, half, margin_m, None)
        if math.dist(xy, others[index]) < min_move_m:
            continue
        if _fits(xy, obj.footprint_radius, placed, half, margin_m, clearance_m):
            return xy
    return None


def scene_yaml(scene: Scene) -> str:
    """The scene as the text of a scene file (``parse_scene_text`` reads it back equal)."""
    objects = []
    for obj in scene.objects:
        entry = {"shape": obj.shape, "color": obj.color, "position": list(obj.position)}
        if obj.yaw:
            entry["yaw"] = obj.yaw
        if obj.size is not None:
            entry["size"] = obj.size
        if obj.name is not None:
            entry["name"] = obj.name
        objects.append(entry)
    data = {
        "table": {"size": list(scene.table.size), "colour": list(scene.table.colour)},
        "objects": objects,
    }
    header = f"# {scene.source}\n"
    return header + yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)
