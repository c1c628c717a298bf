"""One run as a pure function: run_one's row and run directory, and how failures are staged."""

from __future__ import annotations

import json
import math
from types import SimpleNamespace

from conftest import SHORT

from intentio.agent.evaluation import initial_positions
from intentio.agent.parameters import AgentParameters
from intentio.agent.run_result import Stall
from intentio.plans import load_plan
from intentio.trials import SweepOptions, plan_tasks, run_one
from intentio.trials.runner import _drop_recording, _failure
from intentio.world import load_scene


def test_run_one_writes_a_complete_run_directory_and_returns_its_row(fig1, tmp_path):
    plan, scene = fig1
    (task,) = plan_tasks(plan, scene, [1], 0, SweepOptions(max_time_s=SHORT / 2), tmp_path,
                         load_scene(scene))  # fmt: skip
    row = run_one(task)
    assert row["status"] == "done" and row["error"] is None, row.get("error")
    period = AgentParameters().control_period / 1000.0  # a run stops on a whole period
    limit = math.ceil(SHORT / 2 / period - 1e-9) * period
    assert (row["success"], row["ended"]) == (False, "max_time")
    assert row["sim_time_s"] == round(limit, 3)
    assert row["failure_stage"] == "search"
    assert f"time limit reached at {round(limit, 3):g} s" in row["failure_message"]
    run_dir = tmp_path / "runs" / "scene-seed1"
    assert json.loads((run_dir / "trial.json").read_text()) == row
    report = json.loads((run_dir / "report.json").read_text())
    assert report["plan"] == str(plan) and report["scene"] == str(scene) and report["seed"] == 1
    assert (run_dir / "recording.h5").is_file()  # a failed run keeps its recording
    assert [p.name for p in (tmp_path / "runs").iterdir()] == ["scene-seed1"]


def test_a_run_that_raises_is_a_crash_row(fig1, tmp_path):
    plan, scene = fig1
    (task,) = plan_tasks(plan, scene, [0], 0, SweepOptions(max_time_s=SHORT), tmp_path,
                         load_scene(scene))  # fmt: skip
    broken = task.__class__(**{**vars(task), "scene_text": "objects: 3\n"})
    row = run_one(broken)
    assert row["status"] == "crash" and row["failure_stage"] == "crash"
    assert "SceneError" in row["error"] and not (tmp_path / "runs" / "scene-seed0").exists()


def result(**kw):
    base = dict(interrupted=False, stall=None, complete=False, success=False, order=[],
                objects={}, sim_time_ms=40000.0)  # fmt: skip
    return SimpleNamespace(**{**base, **kw})


def test_failure_stages(fig1):
    plan, scene = load_plan(fig1[0]), load_scene(fig1[1])
    reach = Stall(12000.0, "A1", "grasp", "grab.reach", {}, "no progress for 30 s")
    assert _failure(result(stall=reach), plan, scene, None)[:3] == ("stall", "reach", "A1")
    close = Stall(12000.0, "A1", "grasp", "grab.close", {}, "no progress")
    assert _failure(result(stall=close), plan, scene, None)[1] == "grasp"
    ended = _failure(result(), plan, scene, ("A4", "relation", "search O6"))
    assert ended[:3] == ("max_time", "relation", "A4") and "reached at 40 s" in ended[3]
    # complete, but nothing moved: A1's donut is not on the plate
    unmoved = {k: v for k, v in initial_positions(scene).items()}
    judged = _failure(result(complete=True, order=["A1", "A2", "A3", "A4"], objects=unmoved),
                      plan, scene, None)  # fmt: skip
    assert judged[:3] == ("complete", "relation", "A1") and "not on top of" in judged[3]


def test_a_successful_run_drops_its_recording_and_says_so(tmp_path):
    (tmp_path / "recording.h5").write_bytes(b"x")
    (tmp_path / "report.md").write_text("## Files\n\n- [recording.h5](recording.h5)\n- x\n")
    _drop_recording(tmp_path)
    assert not (tmp_path / "recording.h5").exists()
    text = (tmp_path / "report.md").read_text()
    assert "[recording.h5](recording.h5)" not in text and "--keep-recordings" in text
