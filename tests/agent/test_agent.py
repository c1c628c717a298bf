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


def _fig1_events(seed: int, tmp_path: Path) -> tuple[object, list[dict]]:
    from intentio.agent.events import read_events
    from intentio.agent.run import run_plan, write_minimal_report

    result = run_plan(PLAN, SCENE, seed=seed, max_time_s=200.0)
    out = write_minimal_report(result, tmp_path / f"seed{seed}")
    return result, read_events(out / "events.jsonl")


A3_FIRST_GRASP = pytest.mark.xfail(
    reason="known defect (issue 10): with this seed A3 comes first and A4 searches O2 as the "
    "anchor of 'right of O2' (fixed); A1's donut is then located between it and the blue cube "
    "beside it, the reach pushes the cube off the table and the donut lands 5 cm off the plate",
    strict=False,
)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, pytest.param(0, marks=A3_FIRST_GRASP)])
def test_figure_1_plan_succeeds(seed, tmp_path):
    result, events = _fig1_events(seed, tmp_path)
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
    assert result.actions["A1"].start_ms is not None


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
@pytest.mark.xfail(
    reason="known failure: the first search (red cube, far right of the table, out of the first "
    "views) ends in the search failure node after ~1.5 s; perception in the closed loop does "
    "not yet look beyond what it has seen",
    strict=False,
)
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
