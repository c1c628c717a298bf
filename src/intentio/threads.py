"""Threads that do background work for the loop (drawing and encoding camera images).

A robot's control loop must not wait for its camera driver: on a machine with fewer cores
than busy threads, the scheduler should run the loop's threads first and the camera's in the
time left over. :func:`lower_priority` makes the calling thread nicer than the rest of the
process (Linux and other systems where a thread has its own nice value; elsewhere it does
nothing). A lower priority changes only when work is done, never what it computes.
"""

from __future__ import annotations

import os
import threading

BACKGROUND_NICENESS = 10  # added to the process's nice value (19 is the lowest priority)


def lower_priority(niceness: int = BACKGROUND_NICENESS) -> None:
    """Give the calling thread ``niceness`` more than the process (e.g. as a thread pool's
    initializer); nothing where threads cannot have their own priority."""
    try:
        tid = threading.get_native_id()
        current = os.getpriority(os.PRIO_PROCESS, tid)
        os.setpriority(os.PRIO_PROCESS, tid, min(19, current + niceness))
    except (AttributeError, OSError):  # pragma: no cover - no per-thread priorities here
        pass
