"""``intentio trials``: the mistakes a user makes end in one clear message, before any run."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from intentio.cli import app

runner = CliRunner()


def trials(*args: str):
    return runner.invoke(app, ["trials", *args])


def test_missing_files_and_bad_cluster_options_are_refused(fig1, tmp_path):
    plan, scene = fig1
    result = trials(str(tmp_path / "nope.yaml"), "--scene", str(scene))
    assert result.exit_code == 1 and "plan file" in result.output
    result = trials(str(plan), "--scene", str(scene), "--dask", "localhost:8786")
    assert result.exit_code == 1 and "tcp://host:port" in result.output
    result = trials(str(plan), "--scene", str(scene), "--dask", "tcp://x:1", "--workers", "2")
    assert result.exit_code == 1 and "--workers is for local runs" in result.output
    result = trials(str(plan), "--scene", str(scene), "--max-time", "0")
    assert result.exit_code == 2


def test_a_sweep_with_other_options_is_refused(fig1, tmp_path):
    plan, scene = fig1
    config = {"plan": str(plan), "scene": str(scene), "max_time_s": 5.0, "perturb": False,
              "jitter_cm": None, "options_hash": "0123456789abcdef"}  # fmt: skip
    (tmp_path / "trials.json").write_text(json.dumps({"format": 1, "config": config, "rows": []}))
    result = trials(str(plan), "--scene", str(scene), "--out", str(tmp_path), "--max-time", "1")
    assert result.exit_code == 1
    assert "holds a sweep with other options (max_time_s differ)" in result.output
    assert "--force" in result.output


def test_an_unreachable_scheduler_is_a_clear_error(fig1, tmp_path, monkeypatch):
    plan, scene = fig1
    monkeypatch.setattr("intentio.trials.executors.CONNECT_TIMEOUT", "1s")
    result = trials(str(plan), "--scene", str(scene), "--out", str(tmp_path), "--seeds", "1",
                    "--dask", "tcp://127.0.0.1:9")  # fmt: skip
    assert result.exit_code == 1, result.output
    assert "cannot reach the Dask scheduler at tcp://127.0.0.1:9" in result.output
