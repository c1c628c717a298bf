"""The run directory a researcher inspects after ``intentio run``.

:func:`write_run` writes a :class:`~intentio.agent.run_result.RunResult` as

``events.jsonl``, ``recording.h5``, ``figures/timeline.png`` (Figure 3), ``figures/snapshots.png``
(Figure 4), ``figures/overview.png``, ``video.mp4`` (with frames and the ``[video]`` extra),
``report.md`` and, LAST, ``report.json``: every file atomically, and a directory without
``report.json`` is an incomplete run. A directory holding a previous run is refused unless
``force``; then its ``report.json`` is removed first, so a half-rewritten directory never looks
complete.
"""

from __future__ import annotations

import json
import os
import warnings
from pathlib import Path
from types import SimpleNamespace

import numpy as np

import intentio
from intentio.agent.evaluation import (
    displaced_objects,
    evaluate,
    initial_positions,
    moved_objects,
)
from intentio.agent.run_result import RunResult
from intentio.atomic import atomic_path
from intentio.dft import save_recording
from intentio.plans import Plan, action_concepts, load_plan, object_concepts
from intentio.world.scene import Scene, load_scene

from .report_text import report_markdown
from .snapshots import plot_overview, plot_snapshots
from .timeline import TimelineRows, plot_timeline

MARKER = "report.json"  # written last: its presence means the run directory is complete
OUTPUTS = (
    "report.md",
    "events.jsonl",
    "recording.h5",
    "video.mp4",
    "figures/timeline.png",
    "figures/snapshots.png",
    "figures/overview.png",
)
SNAPSHOTS_PER_PAGE = 6  # rows of one snapshots figure (more go to snapshots_2.png, ...)
VIDEO_FPS = 10  # frames per second of video.mp4 (the loop grabs one frame per 100 ms)
VIDEO_HELP = "pip install 'intentio[video]' (imageio with its ffmpeg plugin)"


def snapshot_page(page: int) -> str:
    """The file of the ``page``-th snapshots figure (1: ``figures/snapshots.png``)."""
    return "figures/snapshots.png" if page == 1 else f"figures/snapshots_{page}.png"


class RunDirectoryExistsError(FileExistsError):
    """The output directory already holds a complete previous run."""


class RunOutputWarning(UserWarning):
    """Part of the run directory could not be written (the rest was)."""


def _float(value: float | None, digits: int = 3) -> float | None:
    """A rounded number for JSON; None for a missing or non-finite one (JSON has no NaN)."""
    if value is None or not np.isfinite(value):
        return None
    return round(float(value), digits)


def report_dict(result: RunResult) -> dict:
    """The content of ``report.json``."""
    stall = None
    if result.stall is not None:
        s = result.stall
        stall = {
            "time_ms": _float(s.time_ms),
            "action": s.action,
            "stage": s.stage,
            "behaviour": s.behaviour,
            "fields": {k: _float(v) for k, v in s.fields.items()},
            "message": s.message,
        }
    return {
        "success": bool(result.success),
        "order": list(result.order),
        "actions": {
            name: {
                "start_ms": _float(a.start_ms),
                "end_ms": _float(a.end_ms),
                "satisfied": bool(a.satisfied),
            }
            for name, a in result.actions.items()
        },
        "objects": {name: [_float(v, 4) for v in xyz] for name, xyz in result.objects.items()},
        "sim_time_ms": _float(result.sim_time_ms),
        "wall_time_s": _float(result.wall_time_s),
        "real_time_factor": _float(result.real_time_factor),
        "seed": int(result.seed),
        "plan": str(result.plan_path),
        "scene": str(result.scene_path),
        "version": result.version or intentio.__version__,
        "stall": stall,
        "interrupted": bool(result.interrupted),
        "timing": {k: _float(v) for k, v in result.timing_s.items()},
        "backend": result.backend,
        "precision": result.precision,
    }


def timeline_rows(result: RunResult, plan: Plan) -> TimelineRows:
    """The loop's rows, or those of a conceptual structure with the default vocabulary holding
    ``plan`` (its indices are the plan's order, as ``ConceptualStructure.load_plan`` sets)."""
    if result.timeline_rows is not None:
        return result.timeline_rows
    structure = SimpleNamespace(
        plan=plan,
        action_index={a: i for i, a in enumerate(plan.actions)},
        object_index={o: i for i, o in enumerate(plan.objects)},
        action_concepts=action_concepts(),
        object_concepts=object_concepts(),
    )
    return TimelineRows.from_structure(structure)


def write_video(frames: list[np.ndarray], path: str | os.PathLike, fps: int = VIDEO_FPS) -> Path:
    """Encode RGB frames as H.264 MP4, atomically. ImportError (saying how to install) without
    the ``[video]`` extra."""
    try:
        import imageio_ffmpeg  # the ffmpeg binary and pipe of imageio's FFMPEG plugin
    except ImportError as error:
        raise ImportError(f"video.mp4 needs imageio-ffmpeg: {VIDEO_HELP}") from error
    height, width = np.asarray(frames[0]).shape[:2]
    with atomic_path(path) as tmp:
        # the temporary's name ends in .tmp, so the container is named explicitly
        writer = imageio_ffmpeg.write_frames(
            str(tmp), (width, height), fps=fps, codec="libx264", output_params=["-f", "mp4"]
        )
        writer.send(None)  # start the encoder
        try:
            for frame in frames:
                writer.send(np.ascontiguousarray(frame, np.uint8))
        finally:
            writer.close()
    return Path(path)


def _prepare(out: Path, force: bool) -> None:
    if out.exists() and not out.is_dir():
        raise NotADirectoryError(f"{out} is a file; give a directory for the run's outputs")
    if (out / MARKER).exists():
        if not force:
            raise RunDirectoryExistsError(
                f"{out} already holds a previous run ({MARKER}); choose another directory "
                "or pass --force to replace it"
            )
        (out / MARKER).unlink()  # from here on the directory is an incomplete run
    # what a replaced or an unfinished earlier write left must not pass for this run's
    for name in OUTPUTS:
        (out / name).unlink(missing_ok=True)
    for page in out.glob("figures/snapshots_*.png"):
        page.unlink()
    (out / "figures").mkdir(parents=True, exist_ok=True)


def _figures(result: RunResult, out: Path, plan: Plan, scene: Scene, notes: list[str]) -> None:
    status = "success" if result.success else "no success"
    title = f"{Path(result.plan_path).name} · seed {result.seed} · {status}"
    recording = result.recording
    if len(recording.times) >= 2:
        intervals = {
            name: (a.start_ms, a.end_ms)
            for name, a in result.actions.items()
            if a.start_ms is not None
        }
        try:
            plot_timeline(
                recording, timeline_rows(result, plan), out / "figures/timeline.png",
                intervals=intervals, title=title,
            )  # fmt: skip
        except ValueError as error:
            notes.append(f"timeline not drawn: {error}")
    else:
        notes.append("timeline not drawn: the recording holds fewer than two frames")
    if result.snapshots:
        pages = range(0, len(result.snapshots), SNAPSHOTS_PER_PAGE)
        for page, first in enumerate(pages, 1):
            chunk = result.snapshots[first : first + SNAPSHOTS_PER_PAGE]
            heading = title + (f" · page {page} of {len(pages)}" if len(pages) > 1 else "")
            plot_snapshots(chunk, out / snapshot_page(page), title=heading)
    else:
        notes.append("snapshots not drawn: the run took no snapshot")
    plot_overview(
        result.overview_rgb,
        result.objects,
        scene.table.size,
        out / "figures/overview.png",
        title=title,
        highlight=sorted(moved_objects(plan, scene)),
    )


def write_run(
    result: RunResult,
    out_dir: str | os.PathLike,
    *,
    plan: Plan | None = None,
    scene: Scene | None = None,
    force: bool = False,
) -> Path:
    """Write the run directory (see the module docstring); returns its path. ``plan`` and
    ``scene`` default to the files the result names.

    Raises :class:`RunDirectoryExistsError` for a previous run without ``force``; a video that
    cannot be encoded (no ``[video]`` extra) is a :class:`RunOutputWarning`, the rest is
    written."""
    plan = plan if plan is not None else load_plan(result.plan_path)
    scene = scene if scene is not None else load_scene(result.scene_path)
    out = Path(out_dir)
    _prepare(out, force)
    notes: list[str] = []
    result.events.write(out / "events.jsonl")
    save_recording(result.recording, out / "recording.h5")
    _figures(result, out, plan, scene, notes)
    if result.frames:
        try:
            write_video(result.frames, out / "video.mp4")
        except ImportError as error:
            notes.append(str(error))
            warnings.warn(RunOutputWarning(str(error)), stacklevel=2)
    evaluation = evaluate(plan, scene, result.objects, result.order, result.complete)
    displaced = displaced_objects(
        initial_positions(scene), result.objects, exclude=moved_objects(plan, scene)
    )
    pages = sorted(out.glob("figures/snapshots_*.png"), key=lambda f: int(f.stem.split("_")[1]))
    present = [name for name in OUTPUTS if (out / name).exists()]
    if pages:  # further snapshot pages right after the first
        at = present.index(snapshot_page(1)) + 1
        present[at:at] = [f"figures/{f.name}" for f in pages]
    text = report_markdown(result, plan, evaluation, displaced, present, notes)
    with atomic_path(out / "report.md") as tmp:
        tmp.write_text(text, encoding="utf-8")
    with atomic_path(out / MARKER) as tmp:
        tmp.write_text(json.dumps(report_dict(result), indent=2) + "\n", encoding="utf-8")
    return out
