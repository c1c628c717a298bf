"""``intentio run``: the robot performs a plan file on its own, from pixels (the mission)."""

from __future__ import annotations

import time
from pathlib import Path

import typer

from .apps import app
from .common import console, fail, finite, output_directory, require_files

DEFAULT_PLAN = Path("examples/fig1/plan.yaml")
DEFAULT_SCENE = Path("examples/fig1/scene.yaml")


@app.command("run")
def run(
    plan: Path = typer.Argument(DEFAULT_PLAN, help="Plan file (YAML)."),
    scene: Path = typer.Option(DEFAULT_SCENE, "--scene", help="Scene file (YAML)."),
    seed: int = typer.Option(0, min=0, help="Seed of the whole run (the fields' noise)."),
    out: Path | None = typer.Option(
        None, help="Run directory (default: runs/<plan>-seed<N>-<time>)."
    ),
    max_time: float = typer.Option(
        240.0, "--max-time", callback=finite(0.0, strict=True), help="Simulated seconds at most."
    ),
    video: bool = typer.Option(False, "--video", help="Also keep frames for video.mp4."),
    force: bool = typer.Option(False, "--force", help="Replace a previous run in --out."),
) -> None:
    """Perform PLAN on SCENE with the neural agent; write the run directory.

    Exit 0 when every action is satisfied in an allowed order and the plan is complete."""
    from rich.live import Live

    from intentio.agent.run import run_plan
    from intentio.viz.report import write_run

    require_files(plan=plan, scene=scene)
    if out is None:
        stamp = time.strftime("%Y%m%d-%H%M%S")
        out = Path("runs") / f"{plan.parent.name or plan.stem}-seed{seed}-{stamp}"
    if out.exists() and out.is_dir() and any(out.iterdir()) and not force:
        fail(f"--out {out} is not empty; choose another directory or pass --force")
    output_directory(out, force, "report.json")
    with Live(console=console, transient=True, refresh_per_second=4) as live:

        def progress(sim_ms: float, phrase: str, rtf: float) -> None:
            live.update(f"{sim_ms / 1000:7.1f} s  {phrase}  ({rtf:.2f}x real time)")

        result = run_plan(plan, scene, seed, max_time, video=video, progress=progress)
    write_run(result, out, force=True)  # --out was checked before the run
    verdict = "succeeded" if result.success else "did not succeed"
    console.print(
        f"{'interrupted: ' if result.interrupted else ''}plan {verdict}: order "
        f"{' '.join(result.order) or '-'}, {result.sim_time_ms / 1000:.1f} s simulated, "
        f"{result.real_time_factor:.2f}x real time -> {out}"
    )
    if result.stall is not None:
        console.print(f"stalled: {result.stall.message}")
    raise typer.Exit(0 if result.success else 1)
