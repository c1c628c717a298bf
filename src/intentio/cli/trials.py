"""``intentio trials``: a plan over many seeds and layouts, locally or on a Dask cluster."""

from __future__ import annotations

import time
from pathlib import Path

import typer

from .apps import app
from .common import console, fail, finite, require_files
from .run import DEFAULT_PLAN, DEFAULT_SCENE


@app.command("trials")
def trials(
    plan: Path = typer.Argument(DEFAULT_PLAN, help="Plan file (YAML)."),
    scene: Path = typer.Option(DEFAULT_SCENE, "--scene", help="Scene file (YAML)."),
    seeds: int = typer.Option(20, "--seeds", min=1, help="Seeds per layout (0..N-1)."),
    first_seed: int = typer.Option(0, "--first-seed", min=0, help="The first seed."),
    layouts: int = typer.Option(
        0, "--layouts", min=0, help="Random layouts of the scene's objects, besides the scene."
    ),
    jitter: float | None = typer.Option(
        None,
        "--jitter",
        callback=finite(0.0, strict=True),
        help="Layouts move each object at most this many cm (default: anywhere on the table).",
    ),  # fmt: skip
    workers: int = typer.Option(1, "--workers", min=1, help="Local worker processes."),
    dask: str | None = typer.Option(
        None, "--dask", help="Run on the Dask scheduler at this address (tcp://host:port)."
    ),
    out: Path | None = typer.Option(
        None, "--out", help="Sweep directory (default: trials/<plan>-<time>); reuse to resume."
    ),
    max_time: float = typer.Option(
        240.0,
        "--max-time",
        callback=finite(0.0, strict=True),
        help="Simulated seconds at most per run.",
    ),  # fmt: skip
    perturb: bool = typer.Option(
        False, "--perturb", help="Move an object a later action needs while the robot is busy."
    ),
    keep_recordings: bool = typer.Option(
        False, "--keep-recordings", help="Keep recording.h5 of successful runs too."
    ),
    retry_crashed: bool = typer.Option(
        False, "--retry-crashed", help="Run again the runs whose worker crashed."
    ),
    force: bool = typer.Option(
        False, "--force", help="Start afresh when --out holds a sweep with other options."
    ),
) -> None:
    """Run PLAN over seeds x (SCENE + random layouts); write trials.json, trials.csv,
    summary.md and every run's directory to --out. Re-running with the same --out resumes."""
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    from intentio.trials import ClusterError, SweepMismatchError, SweepOptions, run_sweep
    from intentio.world.layouts import LayoutError

    require_files(plan=plan, scene=scene)
    if dask is not None and workers != 1:
        fail("--workers is for local runs; with --dask the cluster's workers run them")
    if dask is not None and "://" not in dask:
        fail(f"--dask {dask}: give the scheduler's address as tcp://host:port")
    if out is None:
        out = Path("trials") / f"{plan.parent.name or plan.stem}-{time.strftime('%Y%m%d-%H%M%S')}"
    if out.exists() and not out.is_dir():
        fail(f"--out {out} is a file; give a directory for the sweep")
    options = SweepOptions(max_time_s=max_time, perturb=perturb, jitter_cm=jitter)
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
               TextColumn("failed {task.fields[failed]}"), TimeElapsedColumn(),
               TextColumn("left"), TimeRemainingColumn())  # fmt: skip
    with Progress(*columns, console=console, transient=False) as bar:
        job = bar.add_task("runs", total=None, failed=0)

        def progress(row: dict | None, done: int, total: int, failed: int) -> None:
            if row is None:  # the start: the runs found finished count as done
                bar.reset(job, total=total, completed=done, failed=failed)
            else:
                bar.update(job, completed=done, failed=failed)

        try:
            result = run_sweep(
                plan, scene, list(range(first_seed, first_seed + seeds)), layouts, options,
                out, workers, dask, force, keep_recordings, retry_crashed, progress,
            )  # fmt: skip
        except (ClusterError, SweepMismatchError, LayoutError) as error:
            fail(str(error))
    rows = result.rows
    wins = sum(bool(r["success"]) for r in rows)
    crashed = sum(r["status"] == "crash" for r in rows)
    console.print(
        f"{'interrupted: ' if result.interrupted else ''}{result.ran} runs now, "
        f"{result.skipped} found finished; {wins} of {len(rows)} succeeded"
        + (f", {crashed} crashed" if crashed else "")
        + f" -> {out / 'summary.md'}"
    )
    if result.interrupted:
        console.print(f"resume with: intentio trials ... --out {out}")
        raise typer.Exit(130)
