"""What a sweep runs: one :class:`RunTask` per (layout, seed), and the options that key it.

A task carries the plan and scene as *text*, so that a worker (a local process or a Dask worker
on another machine) needs nothing but the task and a directory to write into. Its ``key`` is a
hash of everything that decides the run's outcome (plan text, scene text, seed, max time,
perturbation); :func:`options_hash` is the same for the sweep as a whole, without the seeds and
layouts but with intentio's own code (:func:`code_digest`), so that a sweep can be extended
with more seeds or layouts but not silently mixed with runs of other options or other code.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass
from functools import lru_cache
from pathlib import Path

from intentio.plans import Plan, parse_plan_text
from intentio.world.layouts import LayoutError, random_layout, scene_yaml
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


@lru_cache(maxsize=1)
def code_digest() -> str:
    """A hash of intentio's own files (sources and data) as installed: a sweep resumed with
    other code (an upgrade, an edited parameter) would mix runs that are not comparable."""
    import intentio

    root = Path(intentio.__file__).parent
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*")):
        if path.is_file() and "__pycache__" not in path.parts and path.suffix != ".pyc":
            digest.update(path.relative_to(root).as_posix().encode("utf-8") + b"\0")
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def options_hash(plan_text: str, scene_text: str, options: SweepOptions) -> str:
    """The hash a sweep's ``trials.json`` keeps: a resumed sweep must have the same (the
    same plan, scene, options and intentio code)."""
    return _digest(
        {"plan": plan_text, "scene": scene_text, **options.as_dict(), "code": code_digest()}
    )


def run_key(plan_text: str, scene_text: str, seed: int, options: SweepOptions) -> str:
    """The key of one run (the scene text is that of its layout)."""
    return _digest(
        {"plan": plan_text, "scene": scene_text, "seed": seed, "max_time_s": options.max_time_s,
         "perturb": options.perturb}
    )  # fmt: skip


LAYOUT_ATTEMPTS = 50  # layouts drawn for one index before the plan is declared impossible
ATTEMPT_STRIDE = 100_003  # seed of attempt j of layout k: k + j * stride (distinct streams)


def goals_fit(plan: Plan, layout: Scene) -> bool:
    """Whether every directional relational goal of ``plan`` ("left of O2") has room on the
    table: the nearest place that satisfies it (one object width from the anchor along the
    relation's axis) keeps the action's target on the table and within reach. A layout that
    puts every such place off the table asks the impossible."""
    from intentio.agent.evaluation import match_objects
    from intentio.agent.parameters import RelationParameters
    from intentio.agent.relations import spatial_relation
    from intentio.world.scene import ARM_BASE, ARM_REACH

    p = RelationParameters()
    matches, _ = match_objects(plan, layout)
    by_name = dict(zip(layout.names(), layout.objects))
    half_x, half_y = layout.table.size[0] / 2, layout.table.size[1] / 2
    for action in plan.actions.values():
        ref = plan.objects.get(action.reference) if action.reference else None
        if ref is None or not ref.is_location:
            continue
        relation = spatial_relation(ref.relation)
        anchor, target = (
            by_name.get(matches.get(ref.anchor)),
            by_name.get(matches.get(action.target)),
        )
        if relation.direction is None or anchor is None or target is None:
            continue
        x = anchor.position[0] + p.object_width * math.cos(relation.direction)
        y = anchor.position[1] + p.object_width * math.sin(relation.direction)
        r = target.footprint_radius
        if abs(x) + r > half_x or abs(y) + r > half_y or math.dist((x, y), ARM_BASE) > ARM_REACH:
            return False
    return True


def layouts(
    scene: Scene, count: int, jitter_cm: float | None, plan: Plan | None = None
) -> dict[int, Scene]:
    """The given scene (index 0) and ``count`` random layouts of its objects (1..count).

    With ``plan``, layout k is the first of the draws k, k + stride, ... whose relational
    goals fit on the table (:func:`goals_fit`)."""
    out = {GIVEN_SCENE: scene}
    for k in range(1, count + 1):
        for attempt in range(LAYOUT_ATTEMPTS):
            layout = random_layout(scene, seed=k + attempt * ATTEMPT_STRIDE, jitter_cm=jitter_cm)
            if plan is None or goals_fit(plan, layout):
                break
        else:
            raise LayoutError(
                scene.source, None, "objects",
                f"no layout of {LAYOUT_ATTEMPTS} drawn for layout {k} leaves the plan's "
                "relational goals on the table; use a bigger table or a smaller --jitter",
            )  # fmt: skip
        out[k] = layout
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
    plan = parse_plan_text(plan_text, str(plan_path))
    for k, layout in layouts(scene, layout_count, options.jitter_cm, plan).items():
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
