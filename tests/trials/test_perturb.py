"""--perturb in a real run: while the first action's Transport runs, the target of a later
action that has not been searched yet is moved to a free valid place (slow: ~10 s simulated;
the first Grab starts after 4-8 s, whichever branch the seed takes first)."""

from __future__ import annotations

import json
import math

import pytest

from intentio.plans import load_plan
from intentio.trials import SweepOptions, plan_tasks, run_one
from intentio.trials.perturb import MIN_MOVE
from intentio.world import load_scene
from intentio.world.scene import check_scene


@pytest.mark.slow
def test_perturb_moves_a_later_target_while_the_robot_is_busy(fig1, tmp_path):
    plan_path, scene_path = fig1
    plan, scene = load_plan(plan_path), load_scene(scene_path)
    (task,) = plan_tasks(plan_path, scene_path, [0], 0, SweepOptions(max_time_s=10.0, perturb=True),
                         tmp_path, scene)  # fmt: skip
    row = run_one(task)
    assert row["status"] == "done", row["error"]
    moved = row["perturbation"]
    assert moved["moved"], moved
    started = [a for a, t in row["actions"].items() if t["start_s"] is not None]
    first = min(started, key=lambda a: row["actions"][a]["start_s"])
    later = {a.target for name, a in plan.actions.items() if name != first}
    assert moved["plan_object"] in later - {plan.actions[first].target}
    assert moved["during"].startswith(first)
    assert moved["time_ms"] > 1000 * row["actions"][first]["start_s"]
    assert math.dist(moved["from"], moved["to"]) >= MIN_MOVE
    names = scene.names()
    index = names.index(moved["object"])
    objects = list(scene.objects)
    objects[index] = objects[index].model_copy(update={"position": tuple(moved["to"])})
    check_scene(scene.model_copy(update={"objects": objects}))  # a valid place
    events = (tmp_path / "runs/scene-seed0/events.jsonl").read_text().splitlines()
    searched = [json.loads(e) for e in events if '"object_searched"' in e]
    # the moved object was not searched before the move
    assert all(e["name"] != moved["plan_object"] or e["time_ms"] > moved["time_ms"]
               for e in searched), searched  # fmt: skip
