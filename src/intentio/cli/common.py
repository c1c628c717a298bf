"""Helpers shared by the command modules: located errors, file names, peak counting."""

from __future__ import annotations

from pathlib import Path

import typer

from .apps import console


def load_cedar_file(file: Path, **kwargs):
    """Load a cedar file or fail with its located message."""
    from intentio.dft import CedarFormatError, load_cedar

    try:
        return load_cedar(file, **kwargs)
    except CedarFormatError as exc:
        fail(str(exc))


def fail(message: str) -> None:
    """Print a user-facing error (markup in it escaped) and exit with status 1."""
    from rich.markup import escape

    console.print(f"[red]error:[/red] {escape(message)}", highlight=False)
    raise typer.Exit(code=1)


def file_name(name: str) -> str:
    """An element name made safe as a file name."""
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


def count_peaks(activation) -> int:
    """Number of supra-threshold runs in a 1-D activation."""
    above = (activation > 0).astype(int)
    return int(((above[1:] - above[:-1]) == 1).sum() + above[0])
