"""The process's worker threads, beside the thread that steps an architecture.

The numba kernels release the GIL, so a worker can draw noise ahead while the caller steps,
or every worker step an independent sub-network while the caller waits. One pool per process,
a thread per usable core; a forked child gets its own, as the parent's threads do not exist
there and jobs sent to them would never run.
"""

from __future__ import annotations

import os
import threading
from concurrent.futures import Future, ThreadPoolExecutor

_pool: ThreadPoolExecutor | None = None
_pool_pid = 0
_pool_lock = threading.Lock()


def usable_cores() -> int:
    """Cores this process may run on (its CPU affinity where the system reports it)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - macOS and Windows
        return os.cpu_count() or 1


def worker_pool() -> ThreadPoolExecutor:
    """The pool of worker threads of this process."""
    global _pool, _pool_pid
    with _pool_lock:
        if _pool is None or _pool_pid != os.getpid():
            workers = max(1, usable_cores())
            _pool = ThreadPoolExecutor(workers, thread_name_prefix="intentio-worker")
            _pool_pid = os.getpid()
        return _pool


def wait_for_all(jobs: list[Future]) -> BaseException | None:
    """Wait until every job has finished, also when the wait itself is interrupted (Ctrl-C),
    so that nothing runs on after the caller returns; the first exception met (a job's own or
    the interruption) is returned, not raised."""
    first = None
    for job in jobs:
        while True:
            try:
                job.result()
                break
            except BaseException as exc:  # noqa: BLE001 - re-raised by the caller
                first = first or exc
                if job.done():
                    break
    return first
