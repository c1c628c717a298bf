"""Run functions injected into sweeps by the tests (importable by spawned worker processes).

They stand in for :func:`intentio.trials.run_one` where a test is about the sweep machinery
(scheduling, crashes, resume), not about the robot: each returns a row made from the task
alone, and some fail on purpose.
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

from intentio.trials.runner import ROW_FILE, base_row

RAISING_SEED = 1  # this seed's run raises
DYING_SEED = 2  # this seed's run kills its worker process


def synthetic_row(task) -> dict:
    """A deterministic 'done' row (success on even seeds) and its run directory."""
    row = {
        **base_row(task), "status": "done", "success": task.seed % 2 == 0,
        "ended": "complete" if task.seed % 2 == 0 else "stall", "order": ["A1"],
        "actions": {"A1": {"start_s": 0.1, "end_s": 1.0 + task.seed, "duration_s": 0.9 + task.seed,
                           "satisfied": True}},
        "failure_stage": None if task.seed % 2 == 0 else "search", "failure_action": None,
        "failure_message": "", "sim_time_s": 1.0 + task.seed, "wall_time_s": 0.01,
        "perturbation": None, "error": None, "pid": os.getpid(),
    }  # fmt: skip
    run_dir = Path(task.run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / ROW_FILE).write_text(json.dumps(row), encoding="utf-8")
    return row


def raise_or_die(task) -> dict:
    """Raise for :data:`RAISING_SEED`, end the worker process for :data:`DYING_SEED`."""
    if task.seed == RAISING_SEED:
        raise RuntimeError(f"injected failure in {task.name}")
    if task.seed == DYING_SEED:
        time.sleep(0.2)  # let the other runs in flight get going
        os._exit(3)
    return synthetic_row(task)


def sleep_long(task) -> dict:
    """Write the worker's pid into the run directory, then sleep far beyond any test."""
    run_dir = Path(task.run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / "worker.pid").write_text(str(os.getpid()), encoding="utf-8")
    time.sleep(600)
    return synthetic_row(task)
