"""`intentio agent search`: the visual search sub-network alone in the world."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from .apps import agent_app, console

RECORDED = (
    "perception.priority",
    "perception.ior",
    "perception.saccade.cos",
    "perception.mismatch",
    "perception.search_cos",
    "perception.failure",
    "perception.attended_colour",
    "perception.attended_shape",
    "index_memory.field",
)


def _bad(message: str) -> None:
    console.print(f"[red]error:[/red] {message}", highlight=False)
    raise typer.Exit(code=2)


@agent_app.command("search")
def agent_search(
    scene: Path = typer.Argument(..., help="A scene (.yaml)."),
    cue: tuple[str, str] = typer.Option(..., "--cue", help="COLOUR SHAPE of the searched object."),
    seed: int = typer.Option(0, help="Seed of the neural noise."),
    max_time: float = typer.Option(30000.0, "--max-time", help="Give up after this many ms."),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object."),
    out: Path | None = typer.Option(None, "--out", help="Write figures/search.png, recording.h5."),
) -> None:
    """Search SCENE for the cued object with the perception sub-network: pixels -> fields ->
    saccades. The cue is fed as the conceptual structure's production would be (a labelled
    stand-in). Ends when the search CoS (found) or the failure node (not found) fires."""
    from intentio.plans.vocabulary import COLOURS, SHAPES

    colour, shape = cue
    if colour not in COLOURS:
        _bad(f"--cue: unknown colour {colour!r}; known: {', '.join(COLOURS)}")
    if shape not in SHAPES:
        _bad(f"--cue: unknown shape {shape!r}; known: {', '.join(SHAPES)}")
    if not max_time > 0:
        _bad(f"--max-time must be > 0 ms, got {max_time}")
    from intentio.world import SceneError, World

    try:
        world = World.from_scene(scene, seed=seed)
    except SceneError as exc:
        _bad(str(exc))
    from intentio.agent.search import run_search

    result = run_search(
        world,
        (colour, shape),
        seed=seed,
        max_time_ms=max_time,
        record=RECORDED if out else (),
        keep_frames=out is not None,
    )
    if out is not None:
        from intentio.viz.search import plot_search

        plot_search(result, out / "figures" / "search.png")
        result.recorder.save(out / "recording.h5")
    if as_json:
        print(json.dumps({
            "found": result.found,
            "location": None if result.location is None else list(result.location),
            "saccades": [{"time_ms": f.time_ms, "pan": f.pan, "tilt": f.tilt,
                          "match": f.match} for f in result.saccades],
            "time_ms": result.time_ms,
        }))  # fmt: skip
    else:
        for f in result.saccades:
            hue = "-" if f.hue is None else f"{f.hue:.0f} deg"
            height = "-" if f.height is None else f"{f.height * 100:.1f} cm"
            console.print(
                f"{f.time_ms:7.0f} ms  saccade to ({f.target[0]:+.2f}, {f.target[1]:+.2f}) m: "
                f"hue {hue}, shape {f.shape or '-'}, height {height} -> "
                f"{'match' if f.match else 'mismatch'}"
            )
        if result.found:
            where = (
                ""
                if result.location is None
                else " at ({:+.3f}, {:+.3f}) m".format(*result.location)
            )
            console.print(f"found {colour} {shape}{where} after {result.time_ms:.0f} ms")
        elif result.ended:
            console.print(
                f"no {colour} {shape}: search ended (failure) after {result.time_ms:.0f} ms"
            )
        else:
            console.print(f"the search did not end within {max_time:.0f} ms")
        if out is not None:
            console.print(f"wrote {out / 'figures' / 'search.png'} and {out / 'recording.h5'}")
    if not result.ended:
        raise typer.Exit(code=1)
