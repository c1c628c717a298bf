"""What a sweep runs: one :class:`RunTask` per (layout, seed), and the options that key it.

A task carries the plan and scene as *text*, so that a worker (a local process or a Dask worker
on another machine) needs nothing but the task and a directory to write into. Its ``key`` is a
hash of everything that decides the run's outcome (plan text, scene text, seed, max time,
perturbation); :func:`options_hash` is the same for the sweep as a whole, without the seeds and
layouts, so that a sweep can be extended with more seeds or layouts but not silently mixed
with runs of other options.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass
from pathlib import Path

from intentio.world.layouts import random_layout, scene_yaml
from intentio.world.scene import Scene

GIVEN_SCENE = 0  # layout index of the scene file itself; random layouts are 1..M


@dataclass(frozen=True)
class SweepOptions:
    """The options of a sweep that change what a run does (part of every run's key)."""

    max_time_s: float = 240.0
    perturb: bool = False
    jitter_cm: float | None = None  # None: random layouts anywhere on the table

    def as_dict(self) -> dict:
        """JSON-ready."""
        return asdict(self)


@dataclass(frozen=True)
class RunTask:
    """One run of a sweep: everything a worker needs (picklable, no open files)."""

    key: str  # hash of what decides the outcome (see the module docstring)
    seed: int
    layout: int  # 0: the scene file; k >= 1: random layout k (drawn from seed k)
    plan_label: str  # the plan file as the user named it (shown in reports)
    plan_text: str
    scene_label: str  # the scene file, or the layout file the sweep wrote
    scene_text: str
    run_dir: str  # where the run directory goes (absolute)
    max_time_s: float
    perturb: bool
    keep_recording: bool = False

    @property
    def name(self) -> str:
        """The run directory's name, e.g. ``scene-seed3`` or ``layout02-seed3``."""
        return run_name(self.layout, self.seed)


def run_name(layout: int, seed: int) -> str:
    """``scene-seed<N>`` for the scene file, ``layout<K>-seed<N>`` for random layout K."""
    return f"{layout_label(layout)}-seed{seed}"


def layout_label(layout: int) -> str:
    """``scene`` or ``layout<K>`` (two digits)."""
    return "scene" if layout == GIVEN_SCENE else f"layout{layout:02d}"


def _digest(data: dict) -> str:
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def options_hash(plan_text: str, scene_text: str, options: SweepOptions) -> str:
    """The hash a sweep's ``trials.json`` keeps: a resumed sweep must have the same."""
    return _digest({"plan": plan_text, "scene": scene_text, **options.as_dict()})


def run_key(plan_text: str, scene_text: str, seed: int, options: SweepOptions) -> str:
    """The key of one run (the scene text is that of its layout)."""
    return _digest(
        {"plan": plan_text, "scene": scene_text, "seed": seed, "max_time_s": options.max_time_s,
         "perturb": options.perturb}
    )  # fmt: skip


def layouts(scene: Scene, count: int, jitter_cm: float | None) -> dict[int, Scene]:
    """The given scene (index 0) and ``count`` random layouts of its objects (1..count)."""
    out = {GIVEN_SCENE: scene}
    for k in range(1, count + 1):
        out[k] = random_layout(scene, seed=k, jitter_cm=jitter_cm)
    return out


def plan_tasks(
    plan_path: Path,
    scene_path: Path,
    seeds: list[int],
    layout_count: int,
    options: SweepOptions,
    out: Path,
    scene: Scene,
    keep_recordings: bool = False,
) -> list[RunTask]:
    """The sweep's tasks in (layout, seed) order; writes each random layout as
    ``out/layouts/layout<K>.yaml`` (the scene file a run's report names)."""
    plan_text = plan_path.read_text(encoding="utf-8")
    scene_text = scene_path.read_text(encoding="utf-8")
    tasks = []
    for k, layout in layouts(scene, layout_count, options.jitter_cm).items():
        if k == GIVEN_SCENE:
            label, text = str(scene_path), scene_text
        else:
            path = out / "layouts" / f"{layout_label(k)}.yaml"
            text = scene_yaml(layout)
            _write_if_changed(path, text)
            label = str(path)
        for seed in seeds:
            tasks.append(
                RunTask(
                    run_key(plan_text, text, seed, options),
                    seed,
                    k,
                    str(plan_path),
                    plan_text,
                    label,
                    text,
                    str((out / "runs" / run_name(k, seed)).resolve()),
                    options.max_time_s,
                    options.perturb,
                    keep_recordings,
                )  # fmt: skip
            )
    return tasks


def _write_if_changed(path: Path, text: str) -> None:
    from intentio.atomic import atomic_path

    if path.is_file() and path.read_text(encoding="utf-8") == text:
        return
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
