"""Trials at scale: success statistics of a plan over seeds and layouts (``intentio trials``).

This layer sits above the agent: it imports ``agent``, ``world`` and ``viz``; only the command
line imports it. A sweep is N seeds x (the scene file + M random layouts of its objects); every
run is a pure function of its :class:`RunTask` (:func:`run_one`), performed in local processes
or on a Dask cluster (:mod:`.executors`), recorded as a row in ``trials.json``/``trials.csv`` as
soon as it finishes (:mod:`.store`), and summarised in ``summary.md`` (:mod:`.summary`).
``--perturb`` is :class:`.perturb.MoveLaterTarget`. The agent and MuJoCo are imported only
where a run is performed.
"""

from .executors import ClusterError, run_dask, run_local
from .runner import STAGES, crash_row, run_one
from .store import SweepMismatchError, TrialStore, csv_text
from .summary import Rate, success_rate, summary_markdown, write_summary
from .sweep import SweepResult, pending_tasks, run_sweep, sweep_config
from .tasks import RunTask, SweepOptions, layouts, options_hash, plan_tasks, run_key, run_name

__all__ = [
    "STAGES",
    "ClusterError",
    "Rate",
    "RunTask",
    "SweepMismatchError",
    "SweepOptions",
    "SweepResult",
    "TrialStore",
    "crash_row",
    "csv_text",
    "layouts",
    "options_hash",
    "pending_tasks",
    "plan_tasks",
    "run_dask",
    "run_key",
    "run_local",
    "run_name",
    "run_one",
    "run_sweep",
    "success_rate",
    "summary_markdown",
    "sweep_config",
    "write_summary",
]
