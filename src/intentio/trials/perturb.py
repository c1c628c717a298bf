"""``--perturb``: the harness moves an object that a later action needs while the robot is busy.

:class:`MoveLaterTarget` is a ``run_plan`` harness (evaluation only: it reads the agent's nodes
to decide *when*, moves the object with the world's test API, and never touches the agent):

1. when the first action becomes active, it picks the target of another action that is not
   part of the active one and has not been searched yet (plan order);
2. once the robot is busy with that first action (a Grab or Place intention on) and the object
   is still unsearched, it moves it to a free valid place at least ``MIN_MOVE`` away, outside
   the gripper's surroundings and the places of the plan's relational goals.

What it did is kept in :attr:`MoveLaterTarget.record` (the sweep's row and ``trial.json``).
"""

from __future__ import annotations

import numpy as np

from intentio.agent.evaluation import match_objects
from intentio.agent.run import stage_of
from intentio.plans import Plan
from intentio.world import World
from intentio.world.layouts import free_place

MIN_MOVE = 0.08  # m: farther than the scene memory's blob, so the old place is really empty
GRIPPER_CLEARANCE = 0.10  # m around the end effector: not into the hand's way
GOAL_CLEARANCE = 0.10  # m around the anchor of a relational goal ("left of O2"): keep it free
BUSY = ("grasp", "place")  # stages of stage_of() in which the robot is busy with an object


class MoveLaterTarget:
    """The ``--perturb`` harness (see the module docstring); one instance per run."""

    def __init__(self, plan: Plan, seed: int) -> None:
        self.plan = plan
        self.rng = np.random.default_rng([seed, 0x9E37])  # its own stream, from the run's seed
        self.searched: set[str] = set()
        self.first_action: str | None = None
        self.done = False
        self.record: dict | None = None  # what was moved, from where to where, when
        self.last_agent = None  # the agent of the run (to read its final stage afterwards)

    def _candidates(self) -> list[str]:
        first = self.plan.actions[self.first_action]
        involved = {first.target, first.reference}
        if first.reference is not None and self.plan.objects[first.reference].is_location:
            involved.add(self.plan.objects[first.reference].anchor)
        return [
            a.target
            for name, a in self.plan.actions.items()
            if name != self.first_action and a.target not in involved
            and a.target not in self.searched
        ]  # fmt: skip

    def __call__(self, world: World, agent, now: float) -> None:
        self.last_agent = agent
        if self.done:
            return
        concepts = agent.network.concepts
        self.searched.update(concepts.selected_objects())
        if self.first_action is None:
            active = concepts.active_actions()
            if not active:
                return
            self.first_action = active[0]
        action, stage, behaviour = stage_of(agent)
        if stage not in BUSY:
            return
        candidates = self._candidates()
        self.done = True  # one move per run, or none if nothing is left to move
        if not candidates:
            self.record = {"moved": False, "reason": "every later target was already searched"}
            return
        self._move(world, agent, candidates[0], now, f"{action} {behaviour}")

    def _move(self, world: World, agent, plan_object: str, now: float, during: str) -> None:
        matches, _ = match_objects(self.plan, world.scene)
        name = matches.get(plan_object)
        if name is None:
            self.record = {"moved": False, "reason": f"{plan_object} is not in the scene"}
            return
        truth = {s.name: (float(s.position[0]), float(s.position[1]))
                 for s in world.ground_truth()}  # fmt: skip
        names = world.scene.names()
        others = [truth[n] for n in names]
        avoid = []
        if agent.observation is not None:
            ee = agent.observation.ee_position
            avoid.append(((float(ee[0]), float(ee[1])), GRIPPER_CLEARANCE))
        for spec in self.plan.objects.values():
            if spec.is_location and spec.anchor in matches:
                avoid.append((truth[matches[spec.anchor]], GOAL_CLEARANCE))
        index = names.index(name)
        to = free_place(world.scene, index, others, self.rng, avoid, MIN_MOVE)
        if to is None:  # a crowded table: only the scene rules and the distance then
            to = free_place(world.scene, index, others, self.rng, (), MIN_MOVE)
        if to is None:
            self.record = {"moved": False, "reason": f"no free place for {name}"}
            return
        world.move_object(name, to)
        self.record = {
            "moved": True, "object": name, "plan_object": plan_object, "time_ms": round(now, 1),
            "during": during, "from": [round(v, 4) for v in truth[name]],
            "to": [round(v, 4) for v in to],
        }  # fmt: skip
