"""The ``intentio`` command line: one module per command group, all on :data:`app`."""

from __future__ import annotations

from . import (  # noqa: F401  (register)
    agent_search,
    agent_transport,
    dft,
    plan,
    run,
    trials,
    world,
)
from .apps import app

__all__ = ["app"]
