"""`intentio world ...`: the simulated table-top world."""

from __future__ import annotations

from pathlib import Path

import typer

from .apps import console, world_app
from .common import fail, output_file


def _load_world(scene: Path, seed: int = 0):
    from intentio.world import World

    return World.from_scene(scene, seed=seed)


@world_app.command("show")
def world_show(
    scene: Path = typer.Argument(..., help="A scene (.yaml)."),
    out: Path = typer.Option(Path("scene.png"), help="PNG to write."),
) -> None:
    """Camera view, depth image and an overview of a scene, side by side."""
    from intentio.viz.world import plot_world_views

    output_file(out, ".png")
    world = _load_world(scene)
    world.step(400)
    path = plot_world_views(world.observe(), world.render_overview(), out)
    console.print(f"wrote {path}")


@world_app.command("demo")
def world_demo(
    scene: Path = typer.Argument(..., help="A scene (.yaml)."),
    seed: int = typer.Option(0, min=0, help="Seed."),
) -> None:
    """Scripted pick-and-place from ground truth: the first objects of the scene are put on
    its plates, one per plate (a check of the world, not of the agent)."""
    from intentio.world.demo import pick_and_place

    world = _load_world(scene, seed)
    truth = world.ground_truth()
    plates = [s for s in truth if s.shape == "plate"]
    if not plates:
        fail(f"{scene}: the demo needs a plate to put objects on")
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
