"""A sweep: N seeds x (the scene file + M random layouts), resumable, locally or on Dask.

:func:`run_sweep` plans the tasks, skips those that are finished in ``out`` (see
:mod:`.store`), performs the rest with :func:`~.executors.run_local` or
:func:`~.executors.run_dask`, records every row as it arrives (``trials.json``/``trials.csv``
rewritten each time) and writes ``summary.md`` at the end, also when interrupted (Ctrl-C, or
SIGTERM, which is taken as Ctrl-C while the sweep runs).
"""

from __future__ import annotations

import shutil
import signal
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from intentio import __version__
from intentio.world.scene import load_scene

from .executors import RunFunction, run_dask, run_local
from .runner import run_one
from .store import TrialStore
from .summary import write_summary
from .tasks import RunTask, SweepOptions, code_digest, options_hash, plan_tasks

# (the row just finished or None at the start, runs done, runs in all, failed runs among done)
Progress = Callable[[dict | None, int, int, int], None]


@dataclass
class SweepResult:
    """What one invocation of a sweep did."""

    rows: list[dict]  # every row of the sweep directory (earlier invocations' too)
    ran: int  # runs performed by this invocation
    skipped: int  # runs found finished
    wall_time_s: float  # of this invocation
    interrupted: bool = False

    @property
    def runs_per_hour(self) -> float:
        """Throughput of this invocation (runs performed per wall-clock hour)."""
        return 3600.0 * self.ran / self.wall_time_s if self.wall_time_s > 0 else 0.0


def sweep_config(plan: Path, scene: Path, options: SweepOptions) -> dict:
    """The configuration a sweep's ``trials.json`` keeps (with its options hash)."""
    plan_text, scene_text = plan.read_text(encoding="utf-8"), scene.read_text(encoding="utf-8")
    return {
        "plan": str(plan), "scene": str(scene), **options.as_dict(),
        "intentio": __version__, "code": code_digest(),
        "options_hash": options_hash(plan_text, scene_text, options),
    }  # fmt: skip


def pending_tasks(
    plan: Path, scene: Path, seeds: list[int], layouts: int, options: SweepOptions, out: Path,
    force: bool = False, keep_recordings: bool = False, retry_crashed: bool = False,
) -> tuple[TrialStore, list[RunTask], int]:  # fmt: skip
    """(the store, the tasks still to run, how many are finished) for a sweep in ``out``."""
    out = Path(out)
    store = TrialStore.open(out, sweep_config(plan, scene, options), force=force)
    tasks = plan_tasks(plan, scene, seeds, layouts, options, out, load_scene(scene),
                       keep_recordings)  # fmt: skip
    todo = [t for t in tasks if not store.finished(t, retry_crashed)]
    for partial in (out / "runs").glob(".partial-*"):  # left by a killed worker
        shutil.rmtree(partial, ignore_errors=True)
    return store, todo, len(tasks) - len(todo)


def _interrupt(signum, frame) -> None:
    raise KeyboardInterrupt(f"signal {signum}")


@contextmanager
def _sigterm_as_interrupt() -> Iterator[None]:
    """SIGTERM raises KeyboardInterrupt in the main thread meanwhile (a killed sweep keeps its
    rows and stops its workers as after Ctrl-C); elsewhere signals cannot be handled."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, _interrupt)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def run_sweep(
    plan: Path, scene: Path, seeds: list[int], layouts: int = 0,
    options: SweepOptions | None = None, out: Path = Path("trials"), workers: int = 1,
    dask: str | None = None, force: bool = False, keep_recordings: bool = False,
    retry_crashed: bool = False, progress: Progress | None = None,
    function: RunFunction = run_one,
) -> SweepResult:  # fmt: skip
    """Run (or resume) a sweep; see the module docstring. ``function`` performs one task (the
    default :func:`~.runner.run_one`; tests inject others)."""
    options = options or SweepOptions()
    out = Path(out)
    start = time.perf_counter()
    store, todo, skipped = pending_tasks(plan, scene, seeds, layouts, options, out, force,
                                         keep_recordings, retry_crashed)  # fmt: skip
    store.save()  # the configuration (and any adopted rows) before the first run
    total, done, ran, interrupted = len(todo) + skipped, skipped, 0, False
    again = {t.key for t in todo}  # a stored row of these is replaced by the new run
    failed = sum(not r["success"] for k, r in store.rows.items() if k not in again)
    if progress is not None:
        progress(None, done, total, failed)
    rows = run_dask(todo, dask, function) if dask else run_local(todo, workers, function)
    with _sigterm_as_interrupt():
        try:
            for row in rows:
                if row.get("ended") == "interrupted":
                    continue  # not a result; the next invocation runs it again
                store.add(row)
                done, ran, failed = done + 1, ran + 1, failed + (not row["success"])
                if progress is not None:
                    progress(row, done, total, failed)
        except KeyboardInterrupt:
            interrupted = True
        finally:
            rows.close()
    wall = time.perf_counter() - start
    result = SweepResult(store.ordered(), ran, skipped, wall, interrupted)
    where = f"Dask at {dask}" if dask else f"{workers} local worker{'s' * (workers > 1)}"
    throughput = (f"this invocation: {ran} runs in {wall:.0f} s wall time on {where} "
                  f"({result.runs_per_hour:.0f} runs per hour)") if ran else ""  # fmt: skip
    write_summary(out, result.rows, store.config, throughput)
    return result
