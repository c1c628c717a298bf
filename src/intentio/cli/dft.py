"""`intentio dft ...`: the neural field engine."""

from __future__ import annotations

from pathlib import Path

import typer

from .apps import console, dft_app
from .common import (
    count_peaks,
    file_name,
    finite,
    load_cedar_file,
    names_list,
    output_directory,
    output_file,
)


@dft_app.command("demo")
def dft_demo(
    out: Path = typer.Option(Path("intentio-demo.png"), help="PNG to write."),
    seed: int = typer.Option(0, min=0, help="Seed of the noise."),
    duration: float = typer.Option(
        1000.0, callback=finite(0.0, strict=True), help="Simulated ms (inputs off at half)."
    ),
) -> None:
    """Run a selection field and a working-memory field and plot them to a PNG."""
    from intentio.dft import Recorder
    from intentio.dft.demos import demo_architecture, remove_stimuli
    from intentio.viz import plot_recording

    output_file(out, ".png")
    arch = demo_architecture(seed)
    recorder = Recorder(arch, ["selection", "memory"], interval=5.0)
    half = round(duration / 2 / arch.dt) * arch.dt
    arch.run(duration=half)
    remove_stimuli(arch, "memory")
    arch.run(duration=half)
    selection, memory = arch["selection"].activation, arch["memory"].activation
    peaks_sel = count_peaks(selection)
    peaks_mem = count_peaks(memory)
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
        arch = load_cedar_file(file, unknown="external")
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
    steps: int = typer.Option(..., "--steps", min=1, help="Euler steps to run."),
    seed: int = typer.Option(0, min=0, help="Seed of the noise."),
    record: str = typer.Option("", help="Comma-separated element names (default: all fields)."),
    out: Path = typer.Option(Path("dft-run"), help="Output directory."),
    plot: bool = typer.Option(False, "--plot", help="Write a PNG per recorded element."),
    interval: float = typer.Option(
        0.0, callback=finite(0.0), help="Recording interval in ms (default: ~200 frames)."
    ),
    force: bool = typer.Option(False, "--force", help="Replace a previous run in OUT."),
) -> None:
    """Run a cedar file; save the HDF5 recording (and plots) to OUT."""
    from rich.progress import Progress

    from intentio.dft import Recorder

    output_directory(out, force, "recording.h5")
    arch = load_cedar_file(file, unknown="error", seed=seed)
    names = names_list(record) or [e.name for e in arch if e.has_state]
    every = interval or max(arch.dt, round(steps / 200) * arch.dt)
    recorder = Recorder(arch, names, interval=every)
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
                recording, out / "figures" / f"{file_name(name)}.png", names=[name]
            )
            console.print(f"wrote {figure}")
