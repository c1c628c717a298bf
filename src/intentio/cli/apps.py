"""The typer applications of the ``intentio`` command and its shared console.

Each command group lives in its own module of this package and registers on the app here.
The root app's :class:`~intentio.cli.common.CommandGroup` turns user errors from any command
into one message on stderr.
"""

from __future__ import annotations

import typer

from .common import CommandGroup, console, err_console

app = typer.Typer(
    cls=CommandGroup,
    help="intentio: dynamic neural fields for cognitive robotics.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


@app.callback()
def _root(
    debug: bool = typer.Option(
        False, "--debug", help="Show the full traceback of an error (also INTENTIO_DEBUG=1)."
    ),
) -> None:
    """intentio: dynamic neural fields for cognitive robotics."""


dft_app = typer.Typer(help="The neural field engine.", no_args_is_help=True)
app.add_typer(dft_app, name="dft")
world_app = typer.Typer(help="The simulated table-top world.", no_args_is_help=True)
app.add_typer(world_app, name="world")
plan_app = typer.Typer(help="Action plans: check them, rehearse them.", no_args_is_help=True)
app.add_typer(plan_app, name="plan")
agent_app = typer.Typer(
    help="The agent's sub-networks, one at a time, in the world.", no_args_is_help=True
)
app.add_typer(agent_app, name="agent")

__all__ = ["agent_app", "app", "console", "dft_app", "err_console", "plan_app", "world_app"]
