"""The ``intentio`` command line."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.console import Console

app = typer.Typer(
    help="intentio: dynamic neural fields for cognitive robotics.",
    no_args_is_help=True,
    add_completion=False,
)
dft_app = typer.Typer(help="The neural field engine.", no_args_is_help=True)
app.add_typer(dft_app, name="dft")
world_app = typer.Typer(help="The simulated table-top world.", no_args_is_help=True)
app.add_typer(world_app, name="world")
plan_app = typer.Typer(help="Action plans: check them, rehearse them.", no_args_is_help=True)
app.add_typer(plan_app, name="plan")
console = Console()


@dft_app.command("demo")
def dft_demo(
    out: Path = typer.Option(Path("intentio-demo.png"), help="PNG to write."),
    seed: int = typer.Option(0, help="Seed of the noise."),
    duration: float = typer.Option(1000.0, help="Simulated ms (inputs off at half)."),
) -> None:
    """Run a selection field and a working-memory field and plot them to a PNG."""
    from intentio.dft import Recorder
    from intentio.dft.demos import demo_architecture, remove_stimuli
    from intentio.viz import plot_recording

    arch = demo_architecture(seed)
    recorder = Recorder(arch, ["selection", "memory"], interval=5.0)
    half = round(duration / 2 / arch.dt) * arch.dt
    arch.run(duration=half)
    remove_stimuli(arch, "memory")
    arch.run(duration=half)
    selection, memory = arch["selection"].activation, arch["memory"].activation
    peaks_sel = _count_peaks(selection)
    peaks_mem = _count_peaks(memory)
    path = plot_recording(recorder.recording(), out)
    console.print(
        f"selection field: {peaks_sel} peak(s) from two equal inputs "
        f"(max u = {selection.max():.2f})"
    )
    console.print(
        f"memory field: {peaks_mem} peak(s) held {duration - half:.0f} ms after its "
        f"three inputs were removed (max u = {memory.max():.2f})"
    )
    console.print(f"wrote {path}")


@dft_app.command("info")
def dft_info(file: Path = typer.Argument(..., help="A cedar architecture (.json).")) -> None:
    """Elements, shapes, connections, dt and unsupported steps of a cedar file."""
    from intentio.dft import UnsupportedStepError

    try:
        arch = _load(file, unknown="external")
    except UnsupportedStepError:  # pragma: no cover - unknown="external" does not raise it
        raise
    console.print(arch.summary())
    console.print(f"dt = {arch.dt} ms ({arch.metadata['dt_from']})")
    for p in arch.metadata["placeholders"]:
        console.print(
            f"unsupported step '{p['name']}' ({p['type']}): replaced by an "
            f"ExternalInput of shape {tuple(p['shape'])}"
        )
    for name in arch.metadata["sinks"]:
        console.print(f"unsupported step '{name}': consumes outputs; ignored")


@dft_app.command("run")
def dft_run(
    file: Path = typer.Argument(..., help="A cedar architecture (.json)."),
    steps: int = typer.Option(..., "--steps", help="Euler steps to run."),
    seed: int = typer.Option(0, help="Seed of the noise."),
    record: str = typer.Option("", help="Comma-separated element names (default: all fields)."),
    out: Path = typer.Option(Path("dft-run"), help="Output directory."),
    plot: bool = typer.Option(False, "--plot", help="Write a PNG per recorded element."),
    interval: float = typer.Option(0.0, help="Recording interval in ms (default: ~200 frames)."),
) -> None:
    """Run a cedar file; save the HDF5 recording (and plots) to OUT."""
    from rich.progress import Progress

    from intentio.dft import ParameterError, Recorder, UnknownElementError

    arch = _load(file, unknown="error", seed=seed)
    names = [n.strip() for n in record.split(",") if n.strip()] or [
        e.name for e in arch if e.has_state
    ]
    every = interval or max(arch.dt, round(steps / 200) * arch.dt)
    try:
        recorder = Recorder(arch, names, interval=every)
    except (UnknownElementError, ParameterError) as exc:
        _fail(str(exc))
    chunk = max(1, steps // 100)
    with Progress(console=console, transient=True) as progress:
        task = progress.add_task("simulating", total=steps)
        done = 0
        while done < steps:
            n = min(chunk, steps - done)
            arch.run(steps=n)
            done += n
            progress.update(task, completed=done, description=f"t = {arch.time:.0f} ms")
    out.mkdir(parents=True, exist_ok=True)
    path = recorder.save(out / "recording.h5")
    console.print(f"ran {steps} steps ({arch.time:.0f} ms); wrote {path}")
    if plot:
        from intentio.viz import plot_recording

        recording = recorder.recording()
        for name in names:
            figure = plot_recording(
                recording, out / "figures" / f"{_file_name(name)}.png", names=[name]
            )
            console.print(f"wrote {figure}")


def _load_plan(path: Path, max_actions: int, max_objects: int):
    from intentio.plans import PlanError, load_plan

    try:
        return load_plan(path, max_actions=max_actions, max_objects=max_objects)
    except PlanError as exc:
        _fail(str(exc))


MAX_ACTIONS = typer.Option(8, "--max-actions", help="Action indices of the structure.")
MAX_OBJECTS = typer.Option(12, "--max-objects", help="Object indices of the structure.")


@plan_app.command("check")
def plan_check(
    plan_file: Path = typer.Argument(..., help="A plan (.yaml)."),
    max_actions: int = MAX_ACTIONS,
    max_objects: int = MAX_OBJECTS,
) -> None:
    """Validate a plan; print its phrases, its partial order and how many orders it allows."""
    plan = _load_plan(plan_file, max_actions, max_objects)
    console.print(
        f"{plan_file}: valid plan, {len(plan.actions)} actions, {len(plan.objects)} object indices"
    )
    for name in plan.actions:
        console.print(f"  {name}: {plan.phrase(name)}", highlight=False, markup=False)
    console.print("partial order:")
    for name, spec in plan.actions.items():
        after = ", ".join(spec.after) if spec.after else "start"
        console.print(f"  {name} after {after}")
    count = plan.count_orders()
    console.print(f"orders allowed: {count}")
    if count <= 24:
        for order in plan.orders():
            console.print("  " + " -> ".join(order))


@plan_app.command("rehearse")
def plan_rehearse(
    plan_file: Path = typer.Argument(..., help="A plan (.yaml)."),
    seeds: int = typer.Option(10, help="Seeds 0..N-1 to run."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
    backend: str = typer.Option("auto", help="numpy, numba or auto."),
    time_limit: float = typer.Option(
        0.0, help="Simulated ms before a run counts as incomplete (0: 3 s + 4 s per action)."
    ),
    max_actions: int = MAX_ACTIONS,
    max_objects: int = MAX_OBJECTS,
) -> None:
    """Mental simulation: the conceptual structure alone, with neural stand-ins for
    perception and motor, performs the plan once per seed."""
    import json

    from intentio.agent.parameters import ConceptParameters
    from intentio.agent.rehearsal import rehearse
    from intentio.dft.numba_stepper import numba_available

    plan = _load_plan(plan_file, max_actions, max_objects)
    if backend == "auto":
        backend = "numba" if numba_available() else "numpy"
    parameters = ConceptParameters(max_actions=max_actions, max_objects=max_objects)
    results = [
        rehearse(plan, seed, parameters, backend=backend, time_limit_ms=time_limit or None)
        for seed in range(seeds)
    ]
    if as_json:
        print(json.dumps([r.as_json() for r in results], indent=1))
        return
    console.print(
        "mental simulation (conceptual structure with stand-ins for perception and motor)"
    )
    for r in results:
        status = (
            "complete"
            if r.complete
            else (
                f"INCOMPLETE (active: {', '.join(r.active_at_end) or 'none'}; searched: "
                f"{', '.join(r.searched_at_end) or 'none'})"
            )
        )
        console.print(
            f"  seed {r.seed}: {' -> '.join(r.order) or '-'}  {status}  "
            f"{r.sim_time_ms / 1000:.2f} s",
            highlight=False,
        )
    complete = sum(r.complete for r in results)
    console.print(f"{complete}/{len(results)} complete")


def _load_world(scene: Path, seed: int = 0):
    from intentio.world import SceneError, World

    try:
        return World.from_scene(scene, seed=seed)
    except SceneError as exc:
        _fail(str(exc))


@world_app.command("show")
def world_show(
    scene: Path = typer.Argument(..., help="A scene (.yaml)."),
    out: Path = typer.Option(Path("scene.png"), help="PNG to write."),
) -> None:
    """Camera view, depth image and an overview of a scene, side by side."""
    from intentio.viz.world import plot_world_views

    world = _load_world(scene)
    world.step(400)
    path = plot_world_views(world.observe(), world.render_overview(), out)
    console.print(f"wrote {path}")


@world_app.command("demo")
def world_demo(
    scene: Path = typer.Argument(..., help="A scene (.yaml)."),
    seed: int = typer.Option(0, help="Seed."),
) -> None:
    """Scripted pick-and-place from ground truth: the first objects of the scene are put on
    its plates, one per plate (a check of the world, not of the agent)."""
    from intentio.world.demo import pick_and_place

    world = _load_world(scene, seed)
    truth = world.ground_truth()
    plates = [s for s in truth if s.shape == "plate"]
    if not plates:
        _fail(f"{scene}: the demo needs a plate to put objects on")
    movable = [s for s in truth if s.shape != "plate"][: len(plates)]
    done = 0
    for state, plate in zip(movable, plates):
        result = pick_and_place(world, state.name, plate.name)
        done += result.placed
        verdict = "placed" if result.placed else ("dropped" if result.grasped else "missed")
        console.print(
            f"{state.name} -> {plate.name}: {verdict} ({result.offset * 100:.1f} cm "
            f"from its centre, {result.time_ms / 1000:.1f} s)"
        )
    console.print(f"{done}/{len(movable)} pick-and-place operations succeeded")
    if done < len(movable):
        raise typer.Exit(code=1)


def _load(file: Path, **kwargs):
    from intentio.dft import CedarFormatError, load_cedar

    try:
        return load_cedar(file, **kwargs)
    except CedarFormatError as exc:
        _fail(str(exc))


def _fail(message: str) -> None:
    from rich.markup import escape

    console.print(f"[red]error:[/red] {escape(message)}", highlight=False)
    raise typer.Exit(code=1)


def _file_name(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


def _count_peaks(activation) -> int:
    above = (activation > 0).astype(int)
    return int(((above[1:] - above[:-1]) == 1).sum() + above[0])


if __name__ == "__main__":  # pragma: no cover
    app()
