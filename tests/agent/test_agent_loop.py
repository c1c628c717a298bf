"""The Agent's loop timing: camera images every ``vision_period``, the body every tick."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from intentio.agent.agent import Agent
from intentio.agent.parameters import AgentParameters
from intentio.plans import load_plan
from intentio.world import World, load_scene

ROOT = Path(__file__).resolve().parents[2]


def test_images_are_taken_every_vision_period_and_the_body_every_tick():
    world = World(load_scene(ROOT / "examples/fig1/scene.yaml"), seed=0, width=128, height=96)
    params = replace(AgentParameters(), vision_period=40.0)
    agent = Agent(world, load_plan(ROOT / "examples/fig1/plan.yaml"), params, seed=0)
    taken = []
    observe = world.observe

    def counting(images: bool = True):
        taken.append(images)
        return observe(images=images)

    world.observe = counting
    hue = "perception.fovea.hue"  # a retinal input the vision front end sets
    seen = []
    for _ in range(4):
        agent.step()
        seen.append(np.array(agent.arch[hue].value, copy=True))
        assert agent.observation.rgb.shape == (96, 128, 3)  # the last picture stays at hand
    assert taken == [True, False, True, False]
    assert np.array_equal(seen[0], seen[1])  # held between pictures
    assert seen[0].any()  # the objects are seen
    assert agent.arch.time == 80.0


@pytest.mark.parametrize("changes", [{"vision_period": 30.0}, {"control_period": 12.0}])
def test_periods_must_be_whole_multiples(changes):
    with pytest.raises(ValueError, match="whole multiple"):
        replace(AgentParameters(), **changes)
