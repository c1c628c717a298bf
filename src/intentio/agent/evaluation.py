"""Judging a finished run from ground truth (evaluation only: the agent never sees any of this).

The plan names objects by concepts ("blue donut"); the scene file says which scene object is
which. :func:`match_objects` maps one to the other by colour and shape, :func:`evaluate` judges
every action's relation with the registry geometry of :mod:`intentio.agent.relations` and the
order of the actions against the plan's partial order; :func:`judge` is the short form the run
report uses. :func:`displaced_objects` checks that the objects no action moves stayed put.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from intentio.plans import Plan
from intentio.plans.vocabulary import PLACE_ON_OBJECT
from intentio.world.assets import object_geoms
from intentio.world.scene import Scene, SceneObject

from .parameters import RelationParameters
from .relations import distance_to_ideal, relation_holds

# A placed object may tilt on its reference (a donut on a plate's rim, a cube on a banana):
# 1.5 cm of height either way still means "resting on it", a target left on the table beside
# a plate is 0 cm up, one held in the air above it is several cm too high.
ON_TOP_HEIGHT_TOLERANCE = 0.015  # m
UNMOVED_TOLERANCE = 0.01  # m: "other objects not moved by more than 1 cm" (issue 10)


class EvaluationError(ValueError):
    """A plan object that cannot be found unambiguously in the scene file."""


@dataclass(frozen=True)
class Verdict:
    """The judgement of one action: satisfied or not, and why in words."""

    satisfied: bool
    reason: str
    distance_to_ideal_m: float | None = None


@dataclass
class Evaluation:
    """The judgement of a run: per action, the order, and overall success."""

    verdicts: dict[str, Verdict]
    order_allowed: bool
    complete: bool
    matches: dict[str, str] = field(default_factory=dict)  # plan object -> scene object
    problems: list[str] = field(default_factory=list)  # objects that could not be matched

    @property
    def satisfied(self) -> dict[str, bool]:
        """Action name -> satisfied."""
        return {name: v.satisfied for name, v in self.verdicts.items()}

    @property
    def success(self) -> bool:
        """Every action satisfied, in an order the plan allows, and the plan complete."""
        return self.order_allowed and self.complete and all(self.satisfied.values())


def _describe(obj: SceneObject) -> str:
    return f"{obj.color} {obj.shape}"


def match_objects(plan: Plan, scene: Scene) -> tuple[dict[str, str], list[str]]:
    """Map each physical plan object to the one scene object with its colour and shape.

    Returns (plan object -> scene object name, problems): a plan object that matches no scene
    object or several is left out and described in ``problems``."""
    names = scene.names()
    matches: dict[str, str] = {}
    problems: list[str] = []
    for name, spec in plan.objects.items():
        if spec.is_location:
            continue
        found = [
            n
            for n, obj in zip(names, scene.objects)
            if (spec.colour is None or obj.color == spec.colour)
            and (spec.shape is None or obj.shape == spec.shape)
        ]
        wanted = plan.describe_object(name)
        if not found:
            problems.append(f"{name} ({wanted}): no such object in {scene.source}")
        elif len(found) > 1:
            problems.append(
                f"{name} ({wanted}): ambiguous in {scene.source}, it could be any of "
                f"{', '.join(found)}; describe it by colour and shape"
            )
        else:
            matches[name] = found[0]
    return matches, problems


def resting_height(obj: SceneObject) -> float:
    """Height (m) of the object's centre above the surface it rests on."""
    return object_geoms(obj, "0 0 0 1")[1]


def _relation_verdict(
    relation: str,
    target: np.ndarray,
    reference: np.ndarray,
    target_obj: SceneObject,
    reference_obj: SceneObject | None,
    params: RelationParameters,
) -> Verdict:
    distance = distance_to_ideal(relation, target, reference, params)
    words = relation.replace("_", " ")
    if not relation_holds(relation, target, reference, params):
        offset = np.asarray(target[:2]) - np.asarray(reference[:2])
        return Verdict(
            False,
            f"not {words}: offset ({offset[0]:+.3f}, {offset[1]:+.3f}) m from the reference, "
            f"{100 * distance:.1f} cm from the ideal place",
            distance,
        )
    if relation == PLACE_ON_OBJECT and reference_obj is not None:
        top = reference[2] + resting_height(reference_obj)
        expected = top + resting_height(target_obj)
        if abs(target[2] - expected) > ON_TOP_HEIGHT_TOLERANCE:
            return Verdict(
                False,
                f"over the reference but not resting on it: centre at z = {target[2]:.3f} m, "
                f"resting would be {expected:.3f} m",
                distance,
            )
    return Verdict(True, f"{words}: {100 * distance:.1f} cm from the ideal place", distance)


def evaluate(
    plan: Plan,
    scene: Scene,
    final_positions: Mapping[str, Sequence[float]],
    order: Sequence[str],
    complete: bool,
    params: RelationParameters | None = None,
) -> Evaluation:
    """Judge a run: ``final_positions`` are scene object name -> [x, y, z] (ground truth),
    ``order`` the actions in the order they were completed, ``complete`` the plan's node."""
    p = params or RelationParameters()
    matches, problems = match_objects(plan, scene)
    by_name = dict(zip(scene.names(), scene.objects))

    def where(plan_object: str) -> tuple[np.ndarray | None, SceneObject | None, str]:
        scene_name = matches.get(plan_object)
        if scene_name is None:
            return None, None, f"{plan_object} is not in the scene"
        if scene_name not in final_positions:
            return None, None, f"no final position of {scene_name} ({plan_object})"
        return np.asarray(final_positions[scene_name], float), by_name[scene_name], ""

    verdicts: dict[str, Verdict] = {}
    for name, spec in plan.actions.items():
        target, target_obj, missing = where(spec.target)
        if target is None:
            verdicts[name] = Verdict(False, missing)
            continue
        if name not in order:
            verdicts[name] = Verdict(False, "never completed")
            continue
        if spec.reference is None:
            verdicts[name] = Verdict(True, "completed (no reference to judge)")
            continue
        ref_spec = plan.objects[spec.reference]
        relation = ref_spec.relation if ref_spec.is_location else PLACE_ON_OBJECT
        anchor = ref_spec.anchor if ref_spec.is_location else spec.reference
        reference, reference_obj, missing = where(anchor)
        if reference is None:
            verdicts[name] = Verdict(False, missing)
            continue
        verdicts[name] = _relation_verdict(
            relation, target, reference, target_obj, reference_obj, p
        )
    return Evaluation(
        verdicts, plan.is_linear_extension(list(order)), bool(complete), matches, problems
    )


def judge(
    plan: Plan,
    scene: Scene,
    final_positions: Mapping[str, Sequence[float]],
    order: Sequence[str],
    complete: bool,
    params: RelationParameters | None = None,
) -> tuple[dict[str, bool], bool]:
    """(action -> satisfied, success) of a run; see :func:`evaluate` for the reasons."""
    evaluation = evaluate(plan, scene, final_positions, order, complete, params)
    return evaluation.satisfied, evaluation.success


def initial_positions(scene: Scene) -> dict[str, list[float]]:
    """Scene object name -> [x, y, z] as the scene file places it (resting on the table)."""
    return {
        name: [float(o.position[0]), float(o.position[1]), resting_height(o)]
        for name, o in zip(scene.names(), scene.objects)
    }


def moved_objects(plan: Plan, scene: Scene) -> set[str]:
    """Scene objects that the plan's actions transport (their targets)."""
    matches, _ = match_objects(plan, scene)
    return {matches[a.target] for a in plan.actions.values() if a.target in matches}


def displaced_objects(
    initial: Mapping[str, Sequence[float]],
    final: Mapping[str, Sequence[float]],
    exclude: Iterable[str] = (),
    tolerance: float = UNMOVED_TOLERANCE,
) -> dict[str, float]:
    """Objects (other than ``exclude``) whose final position is more than ``tolerance`` m from
    their initial one: name -> distance moved (m). Empty when nothing else was disturbed."""
    skip = set(exclude)
    out = {}
    for name, start in initial.items():
        if name in skip or name not in final:
            continue
        moved = float(np.linalg.norm(np.asarray(final[name], float) - np.asarray(start, float)))
        if moved > tolerance:
            out[name] = moved
    return out
