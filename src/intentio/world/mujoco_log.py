"""MuJoCo's warnings go to Python's ``logging``, not to a ``MUJOCO_LOG.TXT`` in the user's
current directory (its default handler writes that file uninvited)."""

from __future__ import annotations

import logging

import mujoco

logger = logging.getLogger("intentio.world.mujoco")


def _log_warning(message: str) -> None:
    logger.warning("MuJoCo: %s", message)


def route_warnings() -> None:
    """Install the handler (idempotent); unstable simulations still show in
    ``data.warning`` and in the log."""
    mujoco.set_mju_user_warning(_log_warning)


route_warnings()
