"""One run of a sweep as a pure function: :func:`run_one` (:class:`RunTask` -> row dict).

It runs in a worker (a local process or a Dask worker): writes the plan and scene text to a
temporary folder, performs the run with :func:`intentio.agent.run.run_plan`, writes the run
directory with :func:`intentio.viz.report.write_run` into ``.partial-<name>-<pid>`` beside its
final place and renames it when complete (with ``trial.json``, the row, inside), so a run
directory either is whole or is not there. ``recording.h5`` is kept only for failed runs unless
the task asks for it. Any exception becomes a row with ``status: crash`` and the error; the
sweep goes on.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
import time
import traceback
from pathlib import Path

from intentio.atomic import atomic_path

from .tasks import RunTask

ROW_FILE = "trial.json"  # the row of a run, inside its run directory
RECORDING = "recording.h5"
STAGES = ("search", "reach", "grasp", "place", "relation", "order", "stall", "crash")


def refine_stage(stage: str, behaviour: str) -> str:
    """``stage_of``'s stage, with the reach for the object (``grab.reach``) as its own."""
    return "reach" if behaviour == "grab.reach" else stage


def _failure(result, plan, scene, final_stage) -> tuple[str, str | None, str | None, str]:
    """(how the run ended, failure stage, failing action, message); stage None on success."""
    from intentio.agent.evaluation import evaluate

    if result.interrupted:
        return "interrupted", None, None, "interrupted (Ctrl-C)"
    if result.stall is not None:
        s = result.stall
        return "stall", refine_stage(s.stage, s.behaviour), s.action, s.message
    if result.complete:
        if result.success:
            return "complete", None, None, ""
        ev = evaluate(plan, scene, result.objects, result.order, result.complete)
        wrong = [(a, v) for a, v in ev.verdicts.items() if not v.satisfied]
        if wrong:
            return "complete", "relation", wrong[0][0], f"{wrong[0][0]}: {wrong[0][1].reason}"
        return "complete", "order", None, f"order {' '.join(result.order)} not allowed by plan"
    action, stage, behaviour = final_stage
    reached = result.sim_time_ms / 1000.0  # the limit, rounded up to whole control periods
    return (
        "max_time", refine_stage(stage, behaviour), action,
        f"time limit reached at {reached:g} s: action {action or '-'}, {stage} ({behaviour})",
    )  # fmt: skip


def _seconds(ms: float | None) -> float | None:
    return None if ms is None else round(ms / 1000.0, 3)


def base_row(task: RunTask) -> dict:
    """The fields of a row that the task alone decides."""
    return {
        "key": task.key, "run": task.name, "seed": task.seed, "layout": task.layout,
        "plan": task.plan_label, "scene": task.scene_label, "run_dir": f"runs/{task.name}",
    }  # fmt: skip


def crash_row(task: RunTask, error: str, wall_time_s: float = 0.0) -> dict:
    """The row of a run that did not finish: its worker raised or died."""
    return {
        **base_row(task), "status": "crash", "success": False, "ended": "crash", "order": [],
        "actions": {}, "failure_stage": "crash", "failure_action": None,
        "failure_message": error.strip().splitlines()[-1] if error.strip() else "crash",
        "sim_time_s": None, "wall_time_s": round(wall_time_s, 3), "perturbation": None,
        "error": error,
    }  # fmt: skip


def run_one(task: RunTask) -> dict:
    """Perform one task and write its run directory; returns its row (never raises)."""
    start = time.perf_counter()
    try:
        return _run(task, start)
    except Exception:  # noqa: BLE001 - a failed run is a result of the sweep, not its end
        return crash_row(task, traceback.format_exc(limit=8), time.perf_counter() - start)


def _run(task: RunTask, start: float) -> dict:
    # the agent, MuJoCo and matplotlib are imported where a run is performed, so that the
    # parent of a sweep (and a worker's start) stays light
    from intentio.agent.run import run_plan, stage_of
    from intentio.plans import parse_plan_text
    from intentio.viz.report import write_run
    from intentio.world.scene import parse_scene_text

    from .perturb import MoveLaterTarget

    plan = parse_plan_text(task.plan_text, task.plan_label)
    scene = parse_scene_text(task.scene_text, task.scene_label)
    perturber = MoveLaterTarget(plan, task.seed) if task.perturb else None
    seen: dict = {}

    def harness(world, agent, now: float) -> None:
        seen["agent"] = agent
        if perturber is not None:
            perturber(world, agent, now)

    with tempfile.TemporaryDirectory(prefix="intentio-trial-") as inputs:
        plan_file, scene_file = Path(inputs) / "plan.yaml", Path(inputs) / "scene.yaml"
        plan_file.write_text(task.plan_text, encoding="utf-8")
        scene_file.write_text(task.scene_text, encoding="utf-8")
        result = run_plan(plan_file, scene_file, task.seed, task.max_time_s, harness=harness)
    result.plan_path, result.scene_path = task.plan_label, task.scene_label
    final_stage = stage_of(seen["agent"]) if "agent" in seen else (None, "stall", "nothing")
    ended, stage, action, message = _failure(result, plan, scene, final_stage)
    row = {
        **base_row(task), "status": "done", "success": bool(result.success), "ended": ended,
        "order": list(result.order),
        "actions": {
            name: {"start_s": _seconds(a.start_ms), "end_s": _seconds(a.end_ms),
                   "duration_s": None if a.start_ms is None or a.end_ms is None
                   else round((a.end_ms - a.start_ms) / 1000.0, 3),
                   "satisfied": bool(a.satisfied)}
            for name, a in result.actions.items()
        },
        "failure_stage": stage, "failure_action": action, "failure_message": message,
        "sim_time_s": _seconds(result.sim_time_ms),
        "perturbation": perturber.record if perturber is not None else None, "error": None,
    }  # fmt: skip
    if result.interrupted:  # not a result: the sweep reruns it when resumed
        row["wall_time_s"] = round(time.perf_counter() - start, 3)
        return row
    final = Path(task.run_dir)
    partial = final.parent / f".partial-{final.name}-{os.getpid()}"
    shutil.rmtree(partial, ignore_errors=True)
    write_run(result, partial, plan=plan, scene=scene)
    if result.success and not task.keep_recording:
        _drop_recording(partial)
    row["wall_time_s"] = round(time.perf_counter() - start, 3)
    with atomic_path(partial / ROW_FILE) as tmp:
        tmp.write_text(json.dumps(row, indent=2) + "\n", encoding="utf-8")
    if final.exists():  # an earlier, superseded run of the same name
        shutil.rmtree(final)
    os.replace(partial, final)
    return row


def _drop_recording(run_dir: Path) -> None:
    """Remove ``recording.h5`` and say so in ``report.md`` where it was listed."""
    (run_dir / RECORDING).unlink(missing_ok=True)
    report = run_dir / "report.md"
    text = report.read_text(encoding="utf-8")
    note = f"- {RECORDING}: not kept for a successful run (intentio trials --keep-recordings)"
    listed = f"- [{RECORDING}]({RECORDING})"
    text = text.replace(listed, note) if listed in text else text.rstrip("\n") + f"\n\n{note}\n"
    with atomic_path(report) as tmp:
        tmp.write_text(text, encoding="utf-8")
