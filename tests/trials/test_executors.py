"""The sweep machinery with injected run functions: crashes, resume, interruption, options."""

from __future__ import annotations

import json
import shutil

import pytest
from trial_functions import DYING_SEED, RAISING_SEED, raise_or_die, synthetic_row

from intentio.trials import (
    SweepMismatchError,
    SweepOptions,
    plan_tasks,
    run_local,
    run_sweep,
)
from intentio.world import load_scene

OPTIONS = SweepOptions(max_time_s=1.0)


def test_a_crashed_worker_marks_its_run_failed_and_the_others_finish(fig1, tmp_path):
    plan, scene = fig1
    tasks = plan_tasks(plan, scene, [0, 1, 2, 3, 4], 0, OPTIONS, tmp_path, load_scene(scene))
    rows = {r["seed"]: r for r in run_local(tasks, 2, raise_or_die)}
    assert sorted(rows) == [0, 1, 2, 3, 4]
    assert rows[RAISING_SEED]["status"] == "crash"
    assert "injected failure in scene-seed1" in rows[RAISING_SEED]["error"]
    assert rows[DYING_SEED]["status"] == "crash"
    assert "died" in rows[DYING_SEED]["error"]
    for seed in (0, 3, 4):
        assert rows[seed]["status"] == "done", rows[seed]
    assert all(rows[s]["failure_stage"] == "crash" and not rows[s]["success"]
               for s in (RAISING_SEED, DYING_SEED))  # fmt: skip


def test_resume_runs_only_what_is_missing(fig1, tmp_path):
    plan, scene = fig1
    args = dict(seeds=[0, 1], layouts=1, options=OPTIONS, out=tmp_path, workers=2,
                function=synthetic_row)  # fmt: skip
    first = run_sweep(plan, scene, **args)
    assert (first.ran, first.skipped) == (4, 0)
    stored = json.loads((tmp_path / "trials.json").read_text())["rows"]
    assert [(r["layout"], r["seed"]) for r in stored] == [(0, 0), (0, 1), (1, 0), (1, 1)]
    again = run_sweep(plan, scene, **args)
    assert (again.ran, again.skipped) == (0, 4)
    shutil.rmtree(tmp_path / "runs" / "layout01-seed0")
    third = run_sweep(plan, scene, **args)
    assert (third.ran, third.skipped) == (1, 3)
    assert (tmp_path / "runs" / "layout01-seed0" / "trial.json").is_file()
    more = run_sweep(plan, scene, **{**args, "seeds": [0, 1, 2]})  # extending is resuming
    assert (more.ran, more.skipped) == (2, 4)
    assert len(more.rows) == 6
    csv_lines = (tmp_path / "trials.csv").read_text().splitlines()
    assert len(csv_lines) == 7 and csv_lines[0].startswith("run,seed,layout,status,success")


def test_a_row_left_only_in_its_run_directory_is_adopted(fig1, tmp_path):
    plan, scene = fig1
    args = dict(seeds=[0, 1], options=OPTIONS, out=tmp_path, function=synthetic_row)
    run_sweep(plan, scene, **args)
    data = json.loads((tmp_path / "trials.json").read_text())
    data["rows"] = data["rows"][:1]  # as if the sweep was killed before saving the second
    (tmp_path / "trials.json").write_text(json.dumps(data))
    again = run_sweep(plan, scene, **args)
    assert (again.ran, again.skipped) == (0, 2) and len(again.rows) == 2


def test_a_sweep_of_other_intentio_code_is_refused_unless_forced(fig1, tmp_path, monkeypatch):
    """A sweep resumed after an upgrade or an edit of intentio would mix runs of two models."""
    from intentio.trials import tasks

    plan, scene = fig1
    run_sweep(plan, scene, [0], out=tmp_path, options=OPTIONS, function=synthetic_row)
    recorded = json.loads((tmp_path / "trials.json").read_text())["config"]["code"]
    assert recorded == tasks.code_digest()
    monkeypatch.setattr(tasks, "code_digest", lambda: "0" * 16)
    monkeypatch.setattr("intentio.trials.sweep.code_digest", tasks.code_digest)
    with pytest.raises(SweepMismatchError, match="intentio's code .* differ.*--force"):
        run_sweep(plan, scene, [0], out=tmp_path, options=OPTIONS, function=synthetic_row)
    fresh = run_sweep(plan, scene, [0], out=tmp_path, options=OPTIONS, force=True,
                      function=synthetic_row)  # fmt: skip
    assert (fresh.ran, fresh.skipped) == (1, 0)


def test_the_code_digest_follows_intentios_files(tmp_path, monkeypatch):
    import intentio
    from intentio.trials import tasks

    package = tmp_path / "intentio"
    (package / "agent").mkdir(parents=True)
    (package / "__init__.py").write_text("")
    (package / "agent" / "parameters.py").write_text("gain = 1.0\n")
    monkeypatch.setattr(intentio, "__file__", str(package / "__init__.py"))
    tasks.code_digest.cache_clear()
    try:
        before = tasks.code_digest()
        (package / "agent" / "parameters.py").write_text("gain = 1.5\n")
        tasks.code_digest.cache_clear()
        assert tasks.code_digest() != before
    finally:
        tasks.code_digest.cache_clear()


def test_other_options_are_refused_unless_forced(fig1, tmp_path):
    plan, scene = fig1
    run_sweep(plan, scene, [0], out=tmp_path, options=OPTIONS, function=synthetic_row)
    other = SweepOptions(max_time_s=2.0)
    with pytest.raises(SweepMismatchError, match="max_time_s differ.*--force"):
        run_sweep(plan, scene, [0], out=tmp_path, options=other, function=synthetic_row)
    fresh = run_sweep(plan, scene, [0], out=tmp_path, options=other, force=True,
                      function=synthetic_row)  # fmt: skip
    assert (fresh.ran, fresh.skipped) == (1, 0)
    assert json.loads((tmp_path / "trials.json").read_text())["config"]["max_time_s"] == 2.0


def test_crashed_runs_are_kept_unless_retried(fig1, tmp_path):
    plan, scene = fig1
    args = dict(seeds=[0, 1, 2, 3], options=OPTIONS, out=tmp_path, workers=2,
                function=raise_or_die)  # fmt: skip
    first = run_sweep(plan, scene, **args)
    assert first.ran == 4
    assert sorted(r["seed"] for r in first.rows if r["status"] == "crash") == [1, 2]
    summary = (tmp_path / "summary.md").read_text()
    assert "### crash (2)" in summary and "injected failure" not in summary.split("### crash")[0]
    assert run_sweep(plan, scene, **args).ran == 0
    assert run_sweep(plan, scene, **args, retry_crashed=True).ran == 2


def test_an_interrupted_sweep_keeps_every_finished_row(fig1, tmp_path):
    plan, scene = fig1
    seen = []

    def stop_after_two(row, done, total, failed):
        if row is not None:
            seen.append(row["key"])
            if len(seen) == 2:
                raise KeyboardInterrupt

    args = dict(seeds=[0, 1, 2, 3], options=OPTIONS, out=tmp_path, function=synthetic_row)
    cut = run_sweep(plan, scene, **args, progress=stop_after_two)
    assert cut.interrupted and cut.ran == 2
    stored = json.loads((tmp_path / "trials.json").read_text())["rows"]
    assert sorted(r["key"] for r in stored) == sorted(seen)
    rest = run_sweep(plan, scene, **args)
    assert rest.skipped >= 2 and len(rest.rows) == 4


@pytest.mark.parametrize("signals", [1, 2], ids=["once", "twice"])
def test_a_terminated_sweep_stops_its_workers_and_keeps_its_files(fig1, tmp_path, signals):
    # SIGTERM to the sweep's process (a scheduler's kill, `kill PID`): it ends as after
    # Ctrl-C, writes trials.json and summary.md, and leaves no worker running its run; a
    # second SIGTERM during the workers' grace ends the grace, it does not abandon them
    import os
    import signal
    import subprocess
    import sys
    import time
    from pathlib import Path

    plan, scene = fig1
    here = Path(__file__).parent
    script = (
        "import sys; from pathlib import Path; from trial_functions import sleep_long; "
        "from intentio.trials import SweepOptions, run_sweep; "
        f"r = run_sweep(Path({str(plan)!r}), Path({str(scene)!r}), [0, 1], workers=2, "
        f"options=SweepOptions(max_time_s=1.0), out=Path({str(tmp_path)!r}), "
        "function=sleep_long); sys.exit(3 if r.interrupted else 0)"
    )
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(here), *sys.path])}
    sweep = subprocess.Popen([sys.executable, "-c", script], env=env)
    pid_files = [tmp_path / "runs" / f"scene-seed{s}" / "worker.pid" for s in (0, 1)]
    deadline = time.monotonic() + 120
    while not all(f.is_file() for f in pid_files) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert all(f.is_file() for f in pid_files), "the workers never started their runs"
    workers = [int(f.read_text()) for f in pid_files]
    sweep.send_signal(signal.SIGTERM)
    if signals == 2:
        time.sleep(1.0)
        sweep.send_signal(signal.SIGTERM)
    assert sweep.wait(timeout=60) == 3  # interrupted, not killed
    time.sleep(0.5)
    for pid in workers:
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)  # gone (terminated and reaped by the sweep)
    assert (tmp_path / "trials.json").is_file() and (tmp_path / "summary.md").is_file()
