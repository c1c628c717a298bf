"""Helpers shared by the command modules: the one error path, option checks, output paths.

Every user mistake ends in :class:`CommandGroup`: a typed error raised anywhere below a command
(the engine's :class:`~intentio.dft.DFTError`, a plan, scene or YAML error, an ``OSError`` on a
file, :class:`UserError` from :func:`fail`) becomes one paragraph on stderr and exit status 1;
option values that make no sense are usage errors (status 2). ``intentio --debug ...`` (or
``INTENTIO_DEBUG=1``) lets the traceback through instead.
"""

from __future__ import annotations

import math
import os
import tempfile
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import NoReturn

import typer
from rich.console import Console
from typer.core import TyperGroup

# User text (names from files, paths) goes through these consoles literally: no markup, no
# highlighting, and no wrapping at 80 columns, so that scripts can read the lines.
console = Console(markup=False, highlight=False, soft_wrap=True)
err_console = Console(stderr=True, markup=False, highlight=False, soft_wrap=True)

# click's UsageError (typer vendors click and exports only this subclass of it)
_UsageError: type[Exception] = typer.BadParameter.__mro__[1]
INTERRUPTED = 130  # the shell's status for a process ended by Ctrl-C (128 + SIGINT)


class UserError(Exception):
    """A mistake of the user that a command found itself (see :func:`fail`)."""


def fail(message: str) -> NoReturn:
    """End the command with a user-facing error (stderr, exit status 1)."""
    raise UserError(message)


def _user_errors() -> tuple[type[BaseException], ...]:
    from intentio.dft import DFTError
    from intentio.plans import PlanError
    from intentio.world.scene import SceneError
    from intentio.yamlfile import YamlError

    return (UserError, DFTError, PlanError, SceneError, YamlError, OSError, MemoryError)


def describe_error(exc: BaseException) -> str:
    """The one-paragraph text of a user error."""
    if isinstance(exc, OSError) and exc.filename is not None:
        reason = exc.strerror or str(exc)
        return f"{exc.filename}: {reason}; check the path and its permissions"
    from intentio.dft import DFTError

    if isinstance(exc, MemoryError) and not isinstance(exc, DFTError):
        return (
            f"out of memory ({exc or 'no details'}); make the architecture smaller or run on "
            "a machine with more memory"
        )
    return " ".join(str(exc).split()) or type(exc).__name__


def debug_enabled(ctx: typer.Context | None) -> bool:
    """True with ``intentio --debug`` or ``INTENTIO_DEBUG=1``: tracebacks are shown."""
    if os.environ.get("INTENTIO_DEBUG", "") not in ("", "0"):
        return True
    while ctx is not None:
        if ctx.params.get("debug"):
            return True
        ctx = ctx.parent
    return False


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    err_console.print(f"warning: {message}")


class CommandGroup(TyperGroup):
    """The root command group: the single place where user errors become messages."""

    def invoke(self, ctx: typer.Context):
        try:
            with warnings.catch_warnings():
                warnings.showwarning = _show_warning
                return super().invoke(ctx)
        except _UsageError as exc:
            if debug_enabled(ctx):
                raise
            where = exc.ctx.command_path if exc.ctx is not None else "intentio"
            err_console.print(
                f"error: {' '.join(exc.format_message().split())} (see '{where} --help')"
            )
            raise typer.Exit(code=2) from None
        except BrokenPipeError:  # the reader of our output went away (| head): typer's business
            raise
        except _user_errors() as exc:
            if debug_enabled(ctx):
                raise
            err_console.print(f"error: {describe_error(exc)}")
            raise typer.Exit(code=1) from None
        except KeyboardInterrupt:
            if debug_enabled(ctx):
                raise
            err_console.print("interrupted (Ctrl-C); nothing more was written")
            raise typer.Exit(code=INTERRUPTED) from None


# -- option checks (usage errors, exit status 2) ---------------------------------------------
def finite(minimum: float | None = None, strict: bool = False) -> Callable:
    """A typer callback refusing NaN, infinities and values below ``minimum`` (or equal to
    it when ``strict``)."""

    def check(ctx: typer.Context, param: typer.CallbackParam, value: float | None):
        if value is None:
            return value
        name = f"--{param.name.replace('_', '-')}"
        if not math.isfinite(value):
            raise typer.BadParameter(f"{value} is not a finite number", param_hint=name)
        if minimum is not None and (value <= minimum if strict else value < minimum):
            bound = f"> {minimum:g}" if strict else f">= {minimum:g}"
            raise typer.BadParameter(f"must be {bound}, got {value:g}", param_hint=name)
        return value

    return check


def one_of(*choices: str) -> Callable:
    """A typer callback refusing values outside ``choices``."""

    def check(ctx: typer.Context, param: typer.CallbackParam, value: str):
        if value not in choices:
            raise typer.BadParameter(
                f"{value!r} is not one of {', '.join(choices)}",
                param_hint=f"--{param.name.replace('_', '-')}",
            )
        return value

    return check


def names_list(text: str) -> list[str]:
    """Comma-separated names, stripped, empty ones dropped, each kept once (first place)."""
    return list(dict.fromkeys(n.strip() for n in text.split(",") if n.strip()))


# -- outputs ---------------------------------------------------------------------------------
def _writable_directory(directory: Path, option: str) -> None:
    """Fail unless ``directory`` exists and can be written, or can be created."""
    existing = directory
    while not existing.exists():
        if existing.parent == existing:
            break
        existing = existing.parent
    if not existing.is_dir():
        fail(f"{option} {directory}: {existing} is not a directory; choose another path")
    try:  # a real probe: permissions, read-only file systems, quotas (os.access lies to root)
        with tempfile.TemporaryFile(dir=existing):
            pass
    except OSError as exc:
        reason = exc.strerror or exc
        fail(f"{option} {directory}: {existing} is not writable ({reason}); choose another path")


def output_file(path: Path, suffix: str, option: str = "--out") -> Path:
    """Check before any work that ``path`` can be written as a ``suffix`` file."""
    if path.is_dir():
        fail(f"{option} {path} is a directory; give a file name ending in {suffix}")
    if path.suffix.lower() != suffix:
        fail(f"{option} {path}: the file must end in {suffix} (it is written as {suffix[1:]})")
    _writable_directory(path.parent, option)
    if path.exists() and not os.access(path, os.W_OK):
        fail(f"{option} {path} exists and is not writable; choose another path")
    return path


def output_directory(path: Path, force: bool, marker: str, option: str = "--out") -> Path:
    """Check before any work that ``path`` can take a run's outputs.

    A directory that already holds ``marker`` (a previous run) is refused unless ``force``;
    even then the old files are only replaced once the new run has succeeded.
    """
    if path.exists() and not path.is_dir():
        fail(f"{option} {path} is a file; give a directory for the outputs")
    if (path / marker).exists() and not force:
        fail(
            f"{option} {path} already holds a previous run ({marker}); choose another "
            "directory or pass --force to replace it"
        )
    _writable_directory(path, option)
    return path


def load_cedar_file(file: Path, **kwargs):
    """Load a cedar file (errors are reported by :class:`CommandGroup`)."""
    from intentio.dft import load_cedar

    return load_cedar(file, **kwargs)


def file_name(name: str) -> str:
    """An element name made safe as a file name."""
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


def count_peaks(activation) -> int:
    """Number of supra-threshold runs in a 1-D activation."""
    above = (activation > 0).astype(int)
    return int(((above[1:] - above[:-1]) == 1).sum() + above[0])


def require_files(**paths: Path) -> None:
    """Fail with a located message unless every path (by label) is a file; a relative path
    is also shown resolved, as the examples are found from the repository's root."""
    for label, path in paths.items():
        if not path.is_file():
            where = "" if path.is_absolute() else f" (looked in {Path.cwd()})"
            fail(
                f"{label} file {path} does not exist{where}; give its path, or run from the "
                "intentio repository's root for the examples/ defaults"
            )
