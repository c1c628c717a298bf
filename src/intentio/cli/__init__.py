"""The ``intentio`` command line: one module per command group, all on :data:`app`."""

from __future__ import annotations

from . import agent_search, agent_transport, dft, plan, run, trials, world  # noqa: F401  (register)
from .apps import app

__all__ = ["app"]
