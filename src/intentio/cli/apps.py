"""The typer applications of the ``intentio`` command and its shared console.

Each command group lives in its own module of this package and registers on the app here.
"""

from __future__ import annotations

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
agent_app = typer.Typer(
    help="The agent's sub-networks, one at a time, in the world.", no_args_is_help=True
)
app.add_typer(agent_app, name="agent")
console = Console()
