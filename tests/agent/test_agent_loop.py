"""The Agent's loop timing: camera images every ``vision_period``, the body every tick, the
motor command of a period read at its start while the world moves beside the engine."""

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


def _agent(seed: int = 0, **changes) -> Agent:
    world = World(load_scene(ROOT / "examples/fig1/scene.yaml"), seed=seed, width=128, height=96)
    params = replace(AgentParameters(), **changes)
    return Agent(world, load_plan(ROOT / "examples/fig1/plan.yaml"), params, seed=seed)


def _state(agent: Agent) -> list[np.ndarray]:
    return [np.array(e.activation, copy=True) for e in agent.arch if hasattr(e, "activation")]


@pytest.mark.parametrize("pipelined", [False, True])
def test_images_are_taken_every_vision_period_and_the_body_every_tick(pipelined):
    agent = _agent(control_period=20.0, vision_period=40.0, pipelined_vision=pipelined)
    world = agent.world
    taken = []
    observe, observe_later = world.observe, world.observe_later

    def counting(images: bool = True):
        taken.append(images)
        return observe(images=images)

    def counting_later():
        taken.append("image")
        return observe_later()

    world.observe, world.observe_later = counting, counting_later
    hue = "perception.fovea.hue"  # a retinal input the vision front end sets
    seen, image_times = [], []
    for _ in range(6):
        agent.step()
        seen.append(np.array(agent.arch[hue].value, copy=True))
        image_times.append(agent.image_time_ms)
        assert agent.observation.rgb.shape == (96, 128, 3)  # the last picture stays at hand
    # the first image is taken before the first period's body (the engine is built while it
    # is drawn and encoded), then body and image at every vision tick, the body alone between
    assert taken == ["image", False, False] + [False, "image", False] * 2
    assert np.array_equal(seen[0], seen[1])  # held between pictures
    assert seen[0].any()  # the objects are seen
    assert agent.arch.time == 120.0
    # the image the fields take: of this tick, or of the last vision tick (the first: its own)
    expected = [0, 0, 0, 0, 40, 40] if pipelined else [0, 0, 40, 40, 80, 80]
    assert image_times == pytest.approx(expected, abs=1e-9)


def test_a_slow_vision_thread_changes_nothing():
    """The delayed image reaches the fields at a fixed tick, however long the encoding takes:
    an encoder slowed down by 300 ms per image (longer than three vision periods) gives the same
    state bit for bit."""
    import time

    fast, slow = _agent(seed=2), _agent(seed=2)
    assert fast.params.pipelined_vision  # the default
    encode = slow.vision.encode

    def slowly(observation):
        time.sleep(0.3)
        return encode(observation)

    slow.vision.encode = slowly
    # one after the other: the work of one agent's period must not hide the other's waits
    for agent in (fast, slow):
        for _ in range(8):
            agent.step()
    assert slow.vision.timing["vision_wait"] > 0.3  # the loop did wait for the slow frames
    for a, b in zip(_state(fast), _state(slow), strict=True):
        assert np.array_equal(a, b)
    fast.close()
    slow.close()


@pytest.mark.parametrize("pipelined", [False, True])
def test_the_command_of_a_period_comes_from_the_fields_at_its_start_when_pipelined(pipelined):
    agent = _agent(pipelined_motor=pipelined)
    world, period = agent.world, agent.params.control_period
    read_at = []
    command = world.command

    def reading(**kwargs):
        read_at.append((agent.arch.time, world.time_ms))
        return command(**kwargs)

    world.command = reading
    for _ in range(3):
        agent.step()
    # pipelined: fields and world at the period's start (the world moves while the fields
    # integrate); in line: the fields' end of the period drives the world over that period
    lag = 0.0 if pipelined else period
    expected = [(k * period + lag, k * period) for k in range(3)]
    assert np.allclose(read_at, expected, atol=1e-9), read_at
    assert world.time_ms == pytest.approx(3 * period) == agent.arch.time
    assert agent.timing["physics"] > 0
    agent.close()


def test_a_slow_world_changes_nothing():
    """The world moves on its own thread for one control period while the engine runs; a
    world slowed down by 100 ms per period gives the same agent and world state bit for bit."""
    import time

    fast, slow = _agent(seed=3), _agent(seed=3)
    assert fast.params.pipelined_motor  # the default
    step = slow.world.step

    def slowly(duration_ms):
        time.sleep(0.1)
        step(duration_ms)

    slow.world.step = slowly
    # one after the other: the work of one agent's period must not hide the other's waits
    for agent in (fast, slow):
        for _ in range(8):
            agent.step()
    assert slow.timing["physics_wait"] > 0.2  # the loop did wait for the slow world
    for a, b in zip(_state(fast), _state(slow), strict=True):
        assert np.array_equal(a, b)
    assert np.array_equal(fast.world.data.qpos, slow.world.data.qpos)
    fast.close()
    slow.close()


@pytest.mark.parametrize("changes", [{"vision_period": 30.0}, {"control_period": 12.0}])
def test_periods_must_be_whole_multiples(changes):
    with pytest.raises(ValueError, match="whole multiple"):
        replace(AgentParameters(), **changes)


def test_an_agent_is_freed_when_dropped():
    """No reference cycle through the vision thread's encoder: the architecture, the world
    and their threads go with the last reference, not at some later garbage collection."""
    import gc
    import weakref

    agent = _agent()
    agent.step()
    gone = weakref.ref(agent)
    gc.disable()
    try:
        del agent
        assert gone() is None
    finally:
        gc.enable()


def test_a_video_gets_a_frame_per_100_ms_of_simulated_time():
    """video.mp4 plays at 10 frames per second: one frame for every 100 ms simulated,
    whatever the control period (with 40 ms a test for whole 100 ms kept one in 200 ms)."""
    from intentio.agent.run import run_plan

    plan, scene = ROOT / "examples/fig1/plan.yaml", ROOT / "examples/fig1/scene.yaml"
    result = run_plan(plan, scene, seed=0, max_time_s=1.0, video=True, camera_size=(128, 96))
    assert result.sim_time_ms == pytest.approx(1000.0)
    assert len(result.frames) == 11  # at 40, 120, 200, ..., 920 and 1000 ms
    assert result.frames[0].shape == (96, 128, 3)
