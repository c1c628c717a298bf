"""Where the runs of a sweep are performed: local processes or a Dask cluster.

Both yield rows as runs finish (streamed, in completion order) and never stop for a failed run:

* :func:`run_local` — a :class:`concurrent.futures.ProcessPoolExecutor` of ``workers`` spawned
  processes (spawned, not forked: MuJoCo's GL contexts and numba do not survive a fork well),
  at most ``workers`` runs in flight. A worker that dies (segfault, ``os._exit``, the OOM
  killer) breaks the whole pool and every run in flight with it; the pool is then started
  again and those runs are repeated one at a time, so that the one that kills its worker again
  is marked ``crash`` and the others finish. When the sweep stops with runs in flight
  (Ctrl-C, SIGTERM), the workers get ``STOP_GRACE_S`` to end them (Ctrl-C reaches them too and
  their runs write what they have) and are then terminated, so none is left running.
* :func:`run_dask` — ``dask.distributed``: one task per run submitted to the scheduler at
  ``address``, results taken with ``as_completed``. Dask reschedules a task whose worker died
  and gives up with ``KilledWorker`` after its ``allowed-failures``; that run is a ``crash``.
  Dask counts a death against every run on that worker, so a run queued beside the culprit
  each time may be a ``crash`` too (``--retry-crashed`` repeats them). Needs the
  ``[cluster]`` extra.
"""

from __future__ import annotations

import multiprocessing
import time
import traceback
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool

from .runner import crash_row, run_one
from .tasks import RunTask

RunFunction = Callable[[RunTask], dict]
CLUSTER_HELP = "pip install 'intentio[cluster]' (dask.distributed)"
CONNECT_TIMEOUT = "20s"  # to reach the scheduler: a busy one answers in far less
STOP_GRACE_S = 10.0  # an interrupted run writes its report and figures in a few seconds


class ClusterError(RuntimeError):
    """The Dask cluster cannot be used (extra not installed, scheduler not reachable)."""


def _error_text(error: BaseException) -> str:
    return "".join(traceback.format_exception(type(error), error, error.__traceback__, limit=8))


def run_local(
    tasks: Iterable[RunTask], workers: int, function: RunFunction = run_one
) -> Iterator[dict]:
    """Rows of ``tasks`` performed in ``workers`` local processes (see the module docstring)."""
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    pending, suspects = deque(tasks), deque()
    inflight: dict[Future, RunTask] = {}
    context = multiprocessing.get_context("spawn")
    pool: ProcessPoolExecutor | None = None
    others = set(multiprocessing.active_children())  # child processes that are not workers
    try:
        while pending or suspects or inflight:
            if pool is None:
                pool = ProcessPoolExecutor(workers, mp_context=context)
            # after a dead worker, the runs that were in flight go one at a time
            source, limit = (suspects, 1) if suspects else (pending, workers)
            while len(inflight) < limit and source:
                task = source.popleft()
                inflight[pool.submit(function, task)] = task
            done, _ = wait(inflight, return_when=FIRST_COMPLETED)
            lost: list[RunTask] = []
            for future in done:
                task = inflight.pop(future)
                try:
                    yield future.result()
                except BrokenProcessPool:
                    lost.append(task)
                except Exception as error:  # noqa: BLE001 - the function itself raised
                    yield crash_row(task, _error_text(error))
            if lost:  # the pool is dead: every run still in flight went with it
                lost += inflight.values()
                inflight.clear()
                pool.shutdown(wait=True, cancel_futures=True)
                pool = None
                if len(lost) == 1:
                    yield crash_row(lost[0], "the worker process running this run died "
                                    "(killed by a signal, the OOM killer or os._exit)")  # fmt: skip
                else:
                    suspects.extend(lost)
    finally:
        if pool is not None:
            pool.shutdown(wait=False, cancel_futures=True)
            if inflight:  # stopped early: the runs still going are abandoned, not awaited
                _stop([p for p in multiprocessing.active_children() if p not in others])


def _stop(processes: list, grace: float = STOP_GRACE_S) -> None:
    """Let ``processes`` end within ``grace`` seconds in all, then terminate the rest. A second
    Ctrl-C or SIGTERM during the grace ends it at once: it must not leave the workers running
    (it did: a sweep killed twice kept both workers busy with runs nobody collected)."""
    end = time.monotonic() + grace
    try:
        for process in processes:
            process.join(max(0.0, end - time.monotonic()))
    except KeyboardInterrupt:
        pass  # the first interrupt is already on its way out; no more grace
    finally:
        for process in processes:
            if process.is_alive():
                process.terminate()
                process.join(5.0)


def run_dask(
    tasks: Iterable[RunTask], address: str, function: RunFunction = run_one
) -> Iterator[dict]:
    """Rows of ``tasks`` performed on the Dask cluster at ``address`` (``tcp://host:port``)."""
    try:
        from distributed import Client, as_completed
    except ImportError as error:
        raise ClusterError(f"--dask needs dask.distributed: {CLUSTER_HELP}") from error
    try:
        client = Client(address, timeout=CONNECT_TIMEOUT, set_as_default=False)
    except (OSError, TimeoutError) as error:
        raise ClusterError(
            f"cannot reach the Dask scheduler at {address} ({error}); start one with "
            "'dask scheduler' and workers with 'dask worker ADDRESS --nthreads 1', or check "
            "the address"
        ) from error
    futures: dict = {}
    try:
        for task in tasks:
            key = f"trial-{task.name}-{task.key}-{id(futures):x}"
            futures[client.submit(function, task, pure=False, key=key)] = task
        for future in as_completed(list(futures), loop=client.loop):
            task = futures[future]
            try:
                yield future.result()
            except Exception as error:  # noqa: BLE001 - KilledWorker, a lost worker, a raise
                yield crash_row(task, _error_text(error))
    finally:
        for future in futures:
            future.cancel()
        client.close()
