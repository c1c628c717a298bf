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


def _count_peaks(activation) -> int:
    above = (activation > 0).astype(int)
    return int(((above[1:] - above[:-1]) == 1).sum() + above[0])


if __name__ == "__main__":  # pragma: no cover
    app()
