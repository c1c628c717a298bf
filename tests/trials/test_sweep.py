"""A small real sweep (2 seeds x the Figure-1 scene and one random layout, 1 simulated second
per run) locally in 2 processes and on a dask.distributed LocalCluster: the same rows.

Slow: 8 real runs cost about 2 minutes on this shared 2-core machine."""

from __future__ import annotations

import json

import pytest
from conftest import SHORT

from intentio.trials import SweepOptions, run_sweep

# what a run's outcome is made of (not its wall time, pid or directory)
OUTCOME = ("key", "run", "seed", "layout", "status", "success", "ended", "order", "actions",
           "failure_stage", "failure_action", "failure_message", "sim_time_s")  # fmt: skip


def outcomes(rows: list[dict]) -> list[dict]:
    return [{k: row[k] for k in OUTCOME} for row in rows]


@pytest.fixture(scope="module")
def local_sweep(fig1, tmp_path_factory):
    plan, scene = fig1
    out = tmp_path_factory.mktemp("local")
    result = run_sweep(plan, scene, [0, 1], 1, SweepOptions(max_time_s=SHORT), out, workers=2)
    return out, result


@pytest.mark.slow
def test_a_local_sweep_writes_every_run_and_the_tables(local_sweep):
    out, result = local_sweep
    assert (result.ran, result.skipped) == (4, 0)
    rows = result.rows
    assert [(r["layout"], r["seed"]) for r in rows] == [(0, 0), (0, 1), (1, 0), (1, 1)]
    assert all(r["status"] == "done" and r["sim_time_s"] == SHORT for r in rows), rows
    # 1 s is too short to finish anything: each run ends at the time limit, in a search
    assert {r["ended"] for r in rows} == {"max_time"}
    assert {r["failure_stage"] for r in rows} <= {"search", "relation"}
    # within the first second exactly one action has been selected, and no action is done
    for r in rows:
        started = [a for a, t in r["actions"].items() if t["start_s"] is not None]
        assert len(started) == 1 and r["order"] == [], r
    for r in rows:
        run_dir = out / r["run_dir"]
        report = json.loads((run_dir / "report.json").read_text())
        assert report["success"] is False and report["seed"] == r["seed"]
        assert (run_dir / "recording.h5").is_file()  # kept: the run failed
        assert json.loads((run_dir / "trial.json").read_text())["key"] == r["key"]
    assert json.loads((out / "runs/layout01-seed0/report.json").read_text())["scene"].endswith(
        "layouts/layout01.yaml"
    )
    assert not list((out / "runs").glob(".partial-*"))
    summary = (out / "summary.md").read_text()
    assert "| all | 4 | 0 | 0.0 % |" in summary
    assert "[scene-seed0](runs/scene-seed0/report.md)" in summary
    assert len((out / "trials.csv").read_text().splitlines()) == 5


@pytest.mark.slow
def test_dask_localcluster_gives_the_same_rows(local_sweep, fig1, tmp_path):
    distributed = pytest.importorskip("distributed")
    plan, scene = fig1
    out, local = local_sweep
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:  # fmt: skip
        remote = run_sweep(plan, scene, [0, 1], 1, SweepOptions(max_time_s=SHORT), tmp_path,
                           dask=cluster.scheduler_address)  # fmt: skip
    assert remote.ran == 4
    assert outcomes(remote.rows) == outcomes(local.rows)


@pytest.mark.slow
def test_on_dask_a_raising_or_dying_run_is_a_crash_and_the_others_finish(fig1, tmp_path):
    distributed = pytest.importorskip("distributed")
    from trial_functions import DYING_SEED, RAISING_SEED, raise_or_die

    plan, scene = fig1
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:  # fmt: skip
        address = cluster.scheduler_address
        options = SweepOptions(max_time_s=SHORT)
        result = run_sweep(plan, scene, [0, 1, 2, 3], 0, options, tmp_path, dask=address,
                           function=raise_or_die)  # fmt: skip
    rows = {r["seed"]: r for r in result.rows}
    assert sorted(rows) == [0, 1, 2, 3]
    assert "injected failure" in rows[RAISING_SEED]["error"]
    assert rows[DYING_SEED]["status"] == "crash" and "KilledWorker" in rows[DYING_SEED]["error"]
    # the first run finished before any death; a run queued beside the dying one on the same
    # worker may be counted as its victim by Dask (see intentio.trials.executors)
    assert rows[0]["status"] == "done"
