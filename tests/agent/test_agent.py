"""The closed loop: the whole agent wired (fast) and the Figure-1 plan performed (slow)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from intentio.agent.agent import build_agent
from intentio.agent.parameters import AgentParameters
from intentio.agent.table_grid import TableGrid
from intentio.dft import Architecture
from intentio.plans import load_plan

ROOT = Path(__file__).resolve().parents[2]
PLAN = ROOT / "examples/fig1/plan.yaml"
SCENE = ROOT / "examples/fig1/scene.yaml"


def _network(plan):
    arch = Architecture(dt=5.0, seed=0, backend="numpy")
    grid = TableGrid.over_table((0.6, 0.5), 0.01)
    return build_agent(arch, AgentParameters(), plan, grid)


def _supra(net) -> list[str]:
    """Decision nodes that are on: concepts, the Transport task, search, motor intentions."""
    arch = net.arch
    names = [f"concepts.{n}" for n in ("AC", "AT", "AR", "OC", "DONE", "complete")]
    names += [net.roles, net.perception.element("search"), net.relations.outputs["cos"].element]
    names += [b.intention for b in net.motor.behaviours.values()]
    return [n for n in names if float(np.max(arch[n].output)) > 0.5]


def test_agent_builds_for_figure_1_and_rests_before_the_start_pulse():
    net = _network(load_plan(PLAN))
    net.arch.run(duration=60.0)  # the start pulse comes at 100 ms
    assert _supra(net) == []
    net.arch.run(duration=700.0)  # started: an action and an object are selected
    on = _supra(net)
    assert "concepts.AC" in on and "concepts.OC" in on
    assert net.perception.element("search") in on  # a colour/shape object is searched
    assert not any(n.startswith("motor.") for n in on)  # no Transport before both roles


def test_agent_without_a_plan_stays_at_rest():
    net = _network(None)
    net.arch.run(duration=500.0)
    assert _supra(net) == []


def test_an_object_seen_but_never_attended_is_an_occupied_place_for_placements():
    # layouts 19 and 20 of the trials: a banana put "right of the plate" onto a donut that was
    # in view but never attended (scene memory holds attended objects only)
    net = _network(None)
    arch, grid = net.arch, net.grid
    sensors = net.perception.sensors
    occupancy = net.relations.prefix + "occupancy"
    spot = tuple(int(v) for v in grid.to_samples(0.1, -0.1))
    seen = np.zeros(grid.shape)
    seen[spot[0] - 3 : spot[0] + 4, spot[1] - 3 : spot[1] + 4] = 1.0
    arch[sensors["table.view"]].value = np.ones(grid.shape)
    arch[sensors["table.saliency"]].value = seen
    arch.run(duration=400.0)
    arch[sensors["table.view"]].value = np.zeros(grid.shape)  # the camera turns away
    arch[sensors["table.saliency"]].value = np.zeros(grid.shape)
    arch.run(duration=1000.0)
    held = np.asarray(arch[occupancy].output)
    assert held[spot] > 0.9
    assert held[spot[0] + 15, spot[1]] < 0.05  # bare table seen: free
    arch[sensors["table.view"]].value = np.ones(grid.shape)  # seen bare again: free
    arch.run(duration=400.0)
    assert np.asarray(arch[occupancy].output)[spot] < 0.05


@pytest.mark.slow
def test_a_search_given_up_puts_its_action_off_and_another_one_starts():
    # the whole table seen bare: nothing could match, the search's failure node comes on; held
    # ~3.9 s it puts the action off (not at once: a failure of 2-3 s was followed by a find on
    # the unexplored parts of the table in layouts 6 and 16 of the trials)
    from intentio.plans.io import parse_plan_text

    plan = parse_plan_text(
        "objects: {X: [purple, sphere], Y: [green, plate], Z: [red, cube]}\n"
        "actions: {A1: {action: transport, target: X, reference: {on_top_of: Y}},\n"
        "          A2: {action: transport, target: Z, reference: {on_top_of: Y}}}\n"
    )
    net = _network(plan)
    arch, structure = net.arch, net.concepts
    sensors = net.perception.sensors
    arch[sensors["table.view"]].value = np.ones(net.grid.shape)
    arch[sensors["table.saliency"]].value = np.zeros(net.grid.shape)
    failure = net.perception.outputs["failure"].element
    first, failed_at, put_off_at = None, None, None
    while arch.time < 12000.0 and put_off_at is None:
        arch.run(duration=50.0)
        first = first or (structure.active_actions() or [None])[0]
        if failed_at is None and float(arch[failure].output) > 0.5:
            failed_at = arch.time
        if structure.deferred_actions():
            put_off_at = arch.time
    assert first is not None and failed_at is not None and put_off_at is not None
    assert structure.deferred_actions() == [first]
    assert 3000.0 <= put_off_at - failed_at <= 5000.0
    arch.run(duration=1500.0)
    other = "A2" if first == "A1" else "A1"
    assert structure.active_actions() == [other] and structure.deferred_actions() == [first]


_FIG1_RUNS: dict[int, tuple[object, list[dict], dict]] = {}


def _place_heights(heights: dict):
    """A harness (reads only) that collects, per action, the place-surface heights the motor
    decodes while Place opens the gripper."""
    from intentio.agent.motor.interface import decode_height

    def look(world, agent, now) -> None:
        motor, arch = agent.network.motor, agent.arch
        if float(arch[motor.behaviours["place.open"].intention].output) < 0.5:
            return
        surface = arch[motor.outputs["place_height"].element].output
        for action in agent.network.concepts.active_actions():
            heights.setdefault(action, set()).add(decode_height(motor.parameters.arm, surface))

    return look


def _fig1_events(seed: int, tmp_path: Path) -> tuple[object, list[dict], dict]:
    """One Figure-1 run per seed per test session."""
    from intentio.agent.events import read_events
    from intentio.agent.run import run_plan, write_minimal_report

    if seed not in _FIG1_RUNS:
        heights: dict = {}
        result = run_plan(PLAN, SCENE, seed=seed, max_time_s=200.0, harness=_place_heights(heights))
        out = write_minimal_report(result, tmp_path / f"seed{seed}")
        _FIG1_RUNS[seed] = (result, read_events(out / "events.jsonl"), heights)
    return _FIG1_RUNS[seed]


FIG1_SEEDS = (0, 1)  # which branch comes first depends on the seed (benchmarks: both occur)


@pytest.mark.slow
@pytest.mark.parametrize("seed", FIG1_SEEDS)
def test_figure_1_plan_succeeds(seed, tmp_path):
    result, events, place_heights = _fig1_events(seed, tmp_path)
    assert result.success, (result.order, result.stall)
    order = result.order
    assert order.index("A2") == order.index("A1") + 1
    assert order.index("A4") == order.index("A3") + 1
    plan = load_plan(PLAN)
    searched = [e for e in events if e["event"] == "object_searched"]
    for action, spec in plan.actions.items():
        start = result.actions[action].start_ms
        during = [e["name"] for e in searched if e["time_ms"] >= start - 1]
        assert during.index(spec.target) < during.index(spec.reference)
    assert events[-1]["time_ms"] <= result.sim_time_ms
    for action in plan.actions:  # each selected once at least, and nothing active at the end
        on = [e["event"] for e in events if e.get("name") == action and "selected" in e["event"]]
        assert on and on.count("action_selected") == on.count("action_deselected"), (action, on)
    # the gripper opens just above the surface: a plate's top (1.5 cm) for "on top of", the
    # table (no height) for a relational place, which had got the last target's (3 cm)
    for action, spec in plan.actions.items():
        released = place_heights[action]
        if ":" in spec.reference:
            assert released == {None}, (action, released)
        else:
            assert released and all(h is not None and abs(h - 0.015) <= 0.003 for h in released)
    if order[0] == "A3":  # A4's "right of O2" before any search of O2: O2 is searched then
        a4 = result.actions["A4"]
        during = [e["name"] for e in searched if a4.start_ms <= e["time_ms"] <= a4.end_ms]
        assert during[:3] == ["O6", "right_of:O2", "O2"], during


@pytest.mark.slow
def test_absent_object_ends_with_a_search_diagnosis():
    from intentio.agent.run import run_plan

    result = run_plan(ROOT / "examples/fig1/absent.yaml", SCENE, seed=0, max_time_s=90.0)
    assert not result.success and result.order == []
    assert result.stall is not None, "the run must stop with a diagnosis, not time out"
    assert result.stall.stage == "search" and result.stall.action == "A1"
    assert "search found nothing" in result.stall.message
    assert result.sim_time_ms < 90000.0


@pytest.mark.slow
def test_three_independent_actions_on_another_scene():
    from intentio.agent.run import run_plan

    plan = ROOT / "examples/three/plan.yaml"
    result = run_plan(plan, ROOT / "examples/three/scene.yaml", seed=0, max_time_s=200.0)
    assert result.success, (result.order, result.stall)
    assert sorted(result.order) == ["A1", "A2", "A3"]


def test_run_command_refuses_a_missing_plan_and_a_used_directory(tmp_path):
    from typer.testing import CliRunner

    from intentio.cli import app

    runner = CliRunner()
    missing = runner.invoke(app, ["run", str(tmp_path / "nope.yaml")])
    assert missing.exit_code == 1 and "does not exist" in missing.output
    used = tmp_path / "used"
    used.mkdir()
    (used / "report.json").write_text("{}")
    refused = runner.invoke(app, ["run", str(PLAN), "--scene", str(SCENE), "--out", str(used)])
    assert refused.exit_code == 1 and "--force" in refused.output
