"""A sweep's results on disk: ``trials.json`` and ``trials.csv``, rewritten after every run.

``trials.json`` holds the sweep's configuration (with the :func:`~.tasks.options_hash` that a
resumed sweep must match) and one row per finished run; ``trials.csv`` is the same rows flat,
one column per action time. Both are written atomically, so an interrupted sweep keeps every
row written before. A run counts as finished when its row is here and its run directory is
complete (``trial.json`` in it), or — a sweep killed between a worker's rename and the next
save — when only its run directory holds the row (it is adopted). Crashed runs have no run
directory; they count as finished unless ``retry_crashed``.
"""

from __future__ import annotations

import csv
import io
import json
import shutil
from pathlib import Path

from intentio.atomic import atomic_path

from .runner import ROW_FILE
from .tasks import RunTask

RESULTS, TABLE = "trials.json", "trials.csv"
FORMAT = 1  # version of trials.json
CSV_FIELDS = (
    "run", "seed", "layout", "status", "success", "ended", "order", "failure_stage",
    "failure_action", "failure_message", "sim_time_s", "wall_time_s", "perturbed_object",
)  # fmt: skip


class SweepMismatchError(ValueError):
    """``--out`` holds a sweep with other options (plan, scene, max time, perturbation...)."""


class TrialStore:
    """The rows of one sweep directory (see the module docstring)."""

    def __init__(self, out: Path, config: dict) -> None:
        self.out = Path(out)
        self.config = config
        self.rows: dict[str, dict] = {}

    @classmethod
    def open(cls, out: Path, config: dict, force: bool = False) -> TrialStore:
        """Load ``out/trials.json`` if it exists; refuse one with another options hash unless
        ``force``, which starts the sweep afresh (its rows and run directories are removed)."""
        store = cls(out, config)
        path = store.out / RESULTS
        if not path.is_file():
            return store
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
            old = data["config"]["options_hash"]
            rows = data["rows"]
        except (ValueError, KeyError, TypeError) as error:
            raise SweepMismatchError(
                f"{path} is not a trials file of intentio ({error}); choose another --out"
            ) from None
        if old != config["options_hash"]:
            if not force:
                keys = ("plan", "scene", "max_time_s", "perturb", "jitter_cm")
                differ = [k for k in keys if data["config"].get(k) != config.get(k)]
                what = ", ".join(differ)
                if not what and data["config"].get("code") != config.get("code"):
                    what = "intentio's code (an upgrade or an edit since)"
                what = what or "the plan or scene file's content"
                raise SweepMismatchError(
                    f"{store.out} holds a sweep with other options ({what} differ); use the "
                    "same options to resume it, another --out, or --force to start it afresh "
                    "(its runs are deleted)"
                )
            shutil.rmtree(store.out / "runs", ignore_errors=True)
            shutil.rmtree(store.out / "layouts", ignore_errors=True)
            return store
        store.rows = {row["key"]: row for row in rows}
        return store

    def finished(self, task: RunTask, retry_crashed: bool = False) -> bool:
        """Whether ``task`` needs no run (adopting a row left only in its run directory)."""
        row = self.rows.get(task.key)
        if row is not None and row["status"] == "crash":
            return not retry_crashed
        marker = Path(task.run_dir) / ROW_FILE
        if not marker.is_file():
            return False
        if row is None:
            try:
                row = json.loads(marker.read_text(encoding="utf-8"))
            except ValueError:
                return False
            if row.get("key") != task.key:
                return False
            self.rows[task.key] = row
        return True

    def add(self, row: dict) -> None:
        """Record a finished run and rewrite both files (a row of the same run directory with
        another key, e.g. of a layout the generator now draws otherwise, is replaced)."""
        for key in [k for k, r in self.rows.items() if r["run"] == row["run"]]:
            del self.rows[key]
        self.rows[row["key"]] = row
        self.save()

    def ordered(self) -> list[dict]:
        """Rows sorted by layout, then seed."""
        return sorted(self.rows.values(), key=lambda r: (r["layout"], r["seed"]))

    def save(self) -> None:
        """Write ``trials.json`` and ``trials.csv`` atomically."""
        rows = self.ordered()
        with atomic_path(self.out / RESULTS) as tmp:
            text = json.dumps({"format": FORMAT, "config": self.config, "rows": rows}, indent=2)
            tmp.write_text(text + "\n", encoding="utf-8")
        with atomic_path(self.out / TABLE) as tmp:
            tmp.write_text(csv_text(rows), encoding="utf-8")


def csv_text(rows: list[dict]) -> str:
    """The rows as CSV: the fixed columns, then start, end, duration and satisfied of every
    action (s), then the run directory and the first line of an error."""
    actions = sorted({a for row in rows for a in row.get("actions", {})})
    fields = list(CSV_FIELDS)
    for a in actions:
        fields += [f"{a}_start_s", f"{a}_end_s", f"{a}_duration_s", f"{a}_satisfied"]
    fields += ["run_dir", "plan", "scene", "error"]
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fields, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        flat = {k: row.get(k) for k in fields if k in row}
        flat["order"] = " ".join(row.get("order", []))
        moved = row.get("perturbation") or {}
        flat["perturbed_object"] = moved.get("object") if moved.get("moved") else None
        flat["error"] = (row.get("error") or "").strip().splitlines()[-1:] or None
        flat["error"] = flat["error"][0] if flat["error"] else None
        for a, record in row.get("actions", {}).items():
            for part in ("start_s", "end_s", "duration_s", "satisfied"):
                flat[f"{a}_{part}"] = record.get(part)
        writer.writerow(flat)
    return buffer.getvalue()
