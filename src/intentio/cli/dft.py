"""`intentio dft ...`: the neural field engine."""

from __future__ import annotations

from pathlib import Path

import typer

from .apps import console, dft_app
from .common import (
    count_peaks,
    fail,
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


BACKEND_HELP = "numpy, numba or auto (numba when installed)."


def _compiled(arch, file: Path, backend: str = "auto"):
    """Compile now (on ``backend``) so that wiring and parameter errors print as located
    messages."""
    from intentio.dft import DFTError
    from intentio.dft.numba_stepper import numba_available

    if backend not in ("auto", "numpy", "numba"):
        fail(f"--backend must be numpy, numba or auto, got {backend!r}")
    if backend == "auto":
        backend = "numba" if numba_available() else "numpy"
    try:
        arch.backend = backend
    except DFTError as exc:
        fail(str(exc))
    try:
        arch.compile()
    except DFTError as exc:
        fail(f"{file}: {exc}")
    return arch


def _print_unsupported(arch) -> None:
    for i in arch.metadata.get("inactive") or []:
        console.print(
            f"connection '{i['source']}' -> '{i['target']}' left out: {i['reason']}",
            highlight=False,
        )
    unsupported = arch.metadata.get("unsupported") or []
    if not unsupported:
        return
    shapes = {p["name"]: p for p in arch.metadata["placeholders"]}
    console.print(f"{len(unsupported)} unsupported step(s), loaded as placeholders:")
    for u in unsupported:
        console.print(f"  - unsupported step '{u['name']}' ({u['type']}) in {u['location']}")
        for p in (p for p in shapes.values() if p["step"] == u["name"]):
            console.print(
                f"      output '{p['slot']}': ExternalInput '{p['name']}' of shape "
                f"{tuple(p['shape'])} (shape from {p['shape_from']}); fed zeros unless set"
            )
        if u["consumes"]:
            console.print(f"      ignored sink: its inputs go nowhere ({u['type']})")
        if not u["feeds"] and not u["consumes"]:
            console.print("      connected to nothing")


@dft_app.command("info")
def dft_info(
    file: Path = typer.Argument(..., help="A cedar architecture (.json)."),
    backend: str = typer.Option("auto", help=BACKEND_HELP),
) -> None:
    """Elements, shapes, connections, dt and unsupported steps of a cedar file."""
    arch = _compiled(load_cedar_file(file, unknown="external"), file, backend)
    console.print(arch.summary())
    console.print(f"dt = {arch.dt} ms ({arch.metadata['dt_from']})")
    _print_threads(arch)
    _print_unsupported(arch)


def _print_threads(arch) -> None:
    from intentio.dft.partitions import connected_components

    parts = getattr(arch._stepper, "parts", 1)
    console.print(
        f"{len(connected_components(arch))} independent sub-network(s); the {arch.backend} "
        f"backend steps them on {parts} thread(s)"
    )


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
    unknown: str = typer.Option(
        "error",
        help="Unsupported steps: 'error' refuses the file, 'external' runs them as placeholders "
        "fed zeros (listed as by 'dft info').",
    ),
    threads: int = typer.Option(
        0, min=0, help="Threads for independent sub-networks (numba backend; 0: every core)."
    ),
    backend: str = typer.Option("auto", help=BACKEND_HELP),
) -> None:
    """Run a cedar file; save the HDF5 recording (and plots) to OUT."""
    from rich.progress import Progress

    from intentio.dft import DFTError, Recorder

    if unknown not in ("error", "external"):
        fail(f"--unknown must be 'error' or 'external', got {unknown!r}")
    output_directory(out, force, "recording.h5")
    arch = load_cedar_file(file, unknown=unknown, seed=seed)
    arch.threads = threads or None
    arch = _compiled(arch, file, backend)
    _print_unsupported(arch)
    names = names_list(record) or [e.name for e in arch if e.has_state]
    every = interval or max(arch.dt, round(steps / 200) * arch.dt)
    recorder = Recorder(arch, names, interval=every)
    chunk = max(1, steps // 100)
    with Progress(console=console, transient=True) as progress:
        task = progress.add_task("simulating", total=steps)
        done = 0
        while done < steps:
            n = min(chunk, steps - done)
            try:
                arch.run(steps=n)
            except DFTError as exc:
                fail(f"{file}: at t = {arch.time:g} ms: {exc}")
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


@dft_app.command("steps")
def dft_steps() -> None:
    """The cedar step types the engine runs (any other loads as a placeholder)."""
    from intentio.dft.cedar.steps import markdown_list

    console.print(markdown_list(), highlight=False, markup=False)
    console.print(
        "Other steps: refused by default; with --unknown external (dft run) or "
        "unknown='external' (load_cedar) they become ExternalInputs you feed from Python.",
        highlight=False,
    )
