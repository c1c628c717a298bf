"""`intentio agent transport ...`: one transport by the neural motor behaviours in the world,
with a labelled stand-in for perception."""

from __future__ import annotations

from pathlib import Path

import typer

from .apps import agent_app, console

BAD_ARGUMENTS = 2


def _bad(message: str) -> None:
    from rich.markup import escape

    console.print(f"[red]error:[/red] {escape(message)}", highlight=False)
    raise typer.Exit(code=BAD_ARGUMENTS)


@agent_app.command("transport")
def agent_transport(
    scene_file: Path = typer.Argument(..., help="A scene (.yaml)."),
    target: str = typer.Option(..., help="The object to move (a scene name, e.g. red_cube)."),
    relation: str = typer.Option(..., help="Where to put it: a relation concept, e.g. on_top_of."),
    reference: str = typer.Option(..., help="The object the relation is relative to."),
    seed: int = typer.Option(0, help="Seed of the neural noise."),
    max_time: float = typer.Option(
        30000.0, "--max-time", help="Simulated ms for the transport (after the stand-in writes)."
    ),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
    out: Path | None = typer.Option(None, help="Write recording.h5 and figures/ here."),
    backend: str = typer.Option("auto", help="numpy, numba or auto."),
) -> None:
    """Transport TARGET to RELATION of REFERENCE. Exit 0 when Transport's CoS fired, 1 when
    it did not within --max-time, 2 on bad arguments. Perception is a labelled stand-in: the
    two objects' locations and heights come from the scene file."""
    import json

    from intentio.agent.transport import build_transport, run_transport
    from intentio.dft.numba_stepper import numba_available
    from intentio.plans.vocabulary import RELATIONS
    from intentio.world import SceneError, load_scene

    try:
        scene = load_scene(scene_file)
    except (SceneError, OSError) as exc:
        _bad(str(exc))
    relations = list(RELATIONS)
    if relation not in relations:
        _bad(f"unknown relation {relation!r}; relations: {', '.join(relations)}")
    if max_time <= 0:
        _bad(f"--max-time must be > 0 ms, got {max_time}")
    if backend == "auto":
        backend = "numba" if numba_available() else "numpy"
    try:
        run = build_transport(
            scene, target, relation, reference, seed, backend=backend, record=out is not None
        )
    except ValueError as exc:
        _bad(f"{scene_file}: {exc}")
    result = run_transport(run, max_time)
    if out is not None:
        _write_outputs(run, out)
        result.log.write(out / "events.jsonl")
    if as_json:
        print(json.dumps(result.as_json(), indent=1))
    else:
        console.print(f"[yellow]{result.stand_in}[/yellow]", highlight=False)
        for event in result.events:
            console.print(f"  {event['time_ms'] / 1000:6.2f} s  CoS {event['cos']}")
        moved = result.objects[target]
        verdict = "done" if result.done else "NOT done"
        console.print(
            f"transport {verdict} after {result.time_ms / 1000:.2f} s; {target} now at "
            f"({moved[0]:.3f}, {moved[1]:.3f}, {moved[2]:.3f}) m",
            highlight=False,
        )
        if out is not None:
            console.print(f"wrote recording.h5, events.jsonl and figures/transport.png to {out}")
    if not result.done:
        raise typer.Exit(code=1)


def _write_outputs(run, out: Path) -> None:
    from intentio.agent.motor import SEQUENCE
    from intentio.viz.transport import plot_transport

    recorder = run.recorder
    recorder.save(out / "recording.h5")
    motor = run.motor
    plot_transport(
        recorder.recording(),
        out / "figures" / "transport.png",
        motor.outputs["arm_target"].element,
        run.relations.outputs["location"].element,
        {b: motor.behaviours[b].prefix for b in SEQUENCE},
    )
