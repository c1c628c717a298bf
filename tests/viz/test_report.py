"""The run directory, written from a realistic RunResult built WITHOUT the closed loop.

Test fixture: a rehearsal of the Figure-1 plan (conceptual structure with neural stand-ins)
gives the concept traces, the order and the action times; a World of the Figure-1 scene gives
the camera images and the overview; the final positions are placed by hand (the plan's
placements), the field maps are synthetic Gaussians, the events a few made-up ones.
"""

from __future__ import annotations

import json
import sys
from dataclasses import replace
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest

from intentio.agent.evaluation import initial_positions, judge
from intentio.agent.events import EventLog, read_events
from intentio.agent.rehearsal import rehearsal_architecture, watch
from intentio.agent.run_result import ActionRecord, RunResult, Snapshot, Stall
from intentio.agent.table_grid import TableGrid
from intentio.dft import Recorder, Recording, load_recording
from intentio.plans import load_plan
from intentio.viz.report import MARKER, RunDirectoryExistsError, RunOutputWarning, write_run
from intentio.viz.snapshots import field_rgb, video_frame
from intentio.world import World
from intentio.world.camera import world_to_pixel
from intentio.world.scene import load_scene

FIG1 = Path(__file__).resolve().parents[2] / "examples" / "fig1"
PLAN = load_plan(FIG1 / "plan.yaml")
SCENE = load_scene(FIG1 / "scene.yaml")
GRID = TableGrid.over_table(SCENE.table.size, 0.01)
EXTENT = (GRID.x_min, -GRID.x_min, GRID.y_min, -GRID.y_min)
KEYS = {
    "success", "order", "actions", "objects", "sim_time_ms", "wall_time_s", "real_time_factor",
    "seed", "plan", "scene", "version", "stall", "interrupted", "timing", "backend", "precision",
}  # fmt: skip
PLACED = {  # where a perfect run leaves the transported objects (table frame, m)
    "blue_donut": [-0.02, -0.05, 0.022],  # on top of the green plate
    "red_cube": [-0.02, 0.10, 0.0225],  # left of it
    "orange_cube": [-0.18, -0.14, 0.0345],  # on top of the yellow plate
    "yellow_banana": [-0.01, -0.20, 0.0136],  # right of the green plate
}


def bump(x: float, y: float, amplitude: float = 8.0) -> np.ndarray:
    """A synthetic field: a peak at table (x, y) on a resting level of -5."""
    xs, ys = GRID.to_metres(*np.indices(GRID.shape))
    return -5.0 + amplitude * np.exp(-((xs - x) ** 2 + (ys - y) ** 2) / (2 * 0.03**2))


@pytest.fixture(scope="module")
def run_parts():
    structure = rehearsal_architecture(PLAN, seed=1, backend="numpy")  # no compile time
    recorder = Recorder(
        structure.architecture,
        [f"concepts.{k}" for k in ("AC", "AT", "AR", "OC", "DR")],
        interval=20.0,
    )
    rehearsal = watch(structure, seed=1)
    world = World.from_scene(SCENE, seed=1)
    try:
        observation = world.observe()
        overview = world.render_overview(320, 240)
    finally:
        world.close()
    u, v, _ = world_to_pixel(
        np.array([0.12, 0.14, 0.01]), observation.intrinsics, observation.camera_pose
    )
    memory = np.stack([bump(0.12, 0.14), bump(-0.02, -0.05)] + [bump(0, 0, 0.0)] * 10)
    snapshots = [
        Snapshot(500.0, "A3 · search O4 · fixation", observation.rgb, (float(u), float(v)),
                 bump(-0.2, 0.16), memory, None, EXTENT, tuple(PLAN.objects)),
        Snapshot(1200.0, "A3 · Grab · Reach", observation.rgb, None, bump(-0.2, 0.16),
                 memory.max(axis=0), bump(-0.2, 0.16), EXTENT, tuple(PLAN.objects)),
    ]  # fmt: skip
    events = EventLog()
    for action in rehearsal.order:
        events.add(rehearsal.started_ms[action], "action selected", name=action)
        events.add(rehearsal.finished_ms[action], "Transport CoS", name=action)
    events.add(rehearsal.sim_time_ms, "plan complete")
    frame = video_frame(overview, observation.rgb, [bump(0.1, 0.1), bump(-0.1, 0.0)], 160)
    return rehearsal, recorder.recording(), snapshots, overview, events, frame


def make_result(run_parts, placed=PLACED, **changes) -> RunResult:
    rehearsal, recording, snapshots, overview, events, frame = run_parts
    objects = initial_positions(SCENE) | placed
    satisfied, success = judge(PLAN, SCENE, objects, rehearsal.order, rehearsal.complete)
    actions = {
        a: ActionRecord(rehearsal.started_ms.get(a), rehearsal.finished_ms.get(a), satisfied[a])
        for a in PLAN.actions
    }
    result = RunResult(
        str(FIG1 / "plan.yaml"), str(FIG1 / "scene.yaml"), 1, events, recording, snapshots,
        overview, list(rehearsal.order), actions, objects, rehearsal.complete, success,
        rehearsal.sim_time_ms, 3.2, {"engine": 2.0, "render": 0.7, "physics": 0.3, "rest": 0.2},
        version="0.1.0", backend="numpy", frames=[frame, frame, frame], precision="float32",
    )  # fmt: skip
    return replace(result, **changes)


# for tests about other things than the snapshots, the overview image and the video
LIGHT = {"snapshots": [], "frames": [], "overview_rgb": None}


def non_blank(path: Path) -> bool:
    image = matplotlib.image.imread(path)
    return image.ndim == 3 and float(image[..., :3].std()) > 0.05


def test_a_successful_run_writes_every_file(run_parts, tmp_path, monkeypatch):
    import intentio.viz.report as report_module

    monkeypatch.setattr(report_module, "SNAPSHOTS_PER_PAGE", 1)  # two pages of one snapshot
    result = make_result(run_parts)
    assert result.success and PLAN.is_linear_extension(result.order) and len(result.order) == 4
    out = write_run(result, tmp_path / "run", plan=PLAN, scene=SCENE)
    report = json.loads((out / "report.json").read_text())
    assert set(report) == KEYS
    assert report["success"] is True and report["order"] == result.order
    assert set(report["actions"]) == {"A1", "A2", "A3", "A4"}
    for name, entry in report["actions"].items():
        assert entry["satisfied"] is True
        assert entry["start_ms"] == pytest.approx(result.actions[name].start_ms)
        assert entry["start_ms"] < entry["end_ms"]
    assert report["objects"]["blue_donut"] == PLACED["blue_donut"]
    assert report["real_time_factor"] == pytest.approx(result.sim_time_ms / 1000 / 3.2, 1e-3)
    assert report["seed"] == 1 and report["stall"] is None and report["interrupted"] is False
    assert report["plan"].endswith("plan.yaml") and report["version"] == "0.1.0"
    assert report["backend"] == "numpy" and report["precision"] == "float32"
    assert read_events(out / "events.jsonl") == [e.as_json() for e in result.events.events]
    recording = load_recording(out / "recording.h5")
    np.testing.assert_allclose(recording["concepts.DR"], result.recording["concepts.DR"])
    for name in ("timeline", "snapshots", "snapshots_2", "overview"):
        assert non_blank(out / "figures" / f"{name}.png"), name
    markdown = (out / "report.md").read_text()
    figures = ("timeline", "snapshots", "snapshots_2", "overview")
    for link in (f"figures/{name}.png" for name in figures):
        assert f"]({link})" in markdown
    assert PLAN.phrase("A1") in markdown
    assert f"{' → '.join(result.order)} (an order the plan allows)" in markdown
    assert "No other object moved by more than 1 cm" in markdown
    import imageio.v2 as imageio

    assert len(imageio.mimread(out / "video.mp4", format="FFMPEG")) == 3


def test_an_unsatisfied_action_means_no_success(run_parts, tmp_path):
    result = make_result(
        run_parts, placed={k: v for k, v in PLACED.items() if k != "red_cube"}, **LIGHT
    )
    assert not result.success and not result.actions["A2"].satisfied
    out = write_run(result, tmp_path / "run")  # plan and scene read from the result's paths
    report = json.loads((out / "report.json").read_text())
    assert report["success"] is False
    assert [n for n, a in report["actions"].items() if not a["satisfied"]] == ["A2"]
    markdown = (out / "report.md").read_text()
    assert "NO SUCCESS" in markdown and "not left of" in markdown


def test_a_stalled_interrupted_run_still_writes_a_report_saying_so(run_parts, tmp_path):
    stall = Stall(2400.0, "A4", "search", "search O6", {"priority": -1.3, "match": -4.0},
                  "no yellow banana found in 10 s of search")  # fmt: skip
    rehearsal = run_parts[0]
    actions = {a: ActionRecord() for a in PLAN.actions}
    actions["A3"] = ActionRecord(rehearsal.started_ms["A3"], rehearsal.finished_ms["A3"], True)
    actions["A4"] = ActionRecord(rehearsal.started_ms["A4"], None, False)
    result = make_result(
        run_parts, order=["A3"], actions=actions, complete=False, success=False, stall=stall,
        interrupted=True, **LIGHT,
    )  # fmt: skip
    out = write_run(result, tmp_path / "run", plan=PLAN, scene=SCENE)
    report = json.loads((out / "report.json").read_text())
    assert report["interrupted"] is True and report["success"] is False
    assert report["stall"]["action"] == "A4" and report["stall"]["fields"]["priority"] == -1.3
    markdown = (out / "report.md").read_text()
    assert "INTERRUPTED" in markdown and "## Where it stalled" in markdown
    assert "no yellow banana found" in markdown and "snapshots not drawn" in markdown
    assert not (out / "figures/snapshots.png").exists() and not (out / "video.mp4").exists()
    assert non_blank(out / "figures/timeline.png")  # A4 drawn as unfinished
    assert report["actions"]["A4"] == {
        "start_ms": rehearsal.started_ms["A4"], "end_ms": None, "satisfied": False,
    }  # fmt: skip


def test_a_run_stopped_before_its_first_frame_still_writes_a_report(run_parts, tmp_path):
    result = make_result(
        run_parts, recording=Recording(np.zeros(0), {}), order=[], complete=False,
        success=False, interrupted=True, sim_time_ms=0.0, **LIGHT,
    )  # fmt: skip
    out = write_run(result, tmp_path / "run", plan=PLAN, scene=SCENE)
    assert json.loads((out / MARKER).read_text())["real_time_factor"] == 0.0
    assert "timeline not drawn" in (out / "report.md").read_text()
    assert non_blank(out / "figures/overview.png")


def test_a_previous_run_is_refused_unless_forced(run_parts, tmp_path):
    out = write_run(
        make_result(run_parts, **(LIGHT | {"frames": [run_parts[5]]})),
        tmp_path / "run",
        plan=PLAN,
        scene=SCENE,
    )
    with pytest.raises(RunDirectoryExistsError, match="--force"):
        write_run(make_result(run_parts, seed=7), out, plan=PLAN, scene=SCENE)
    assert json.loads((out / MARKER).read_text())["seed"] == 1
    write_run(make_result(run_parts, seed=7, **LIGHT), out, plan=PLAN, scene=SCENE, force=True)
    assert json.loads((out / MARKER).read_text())["seed"] == 7
    assert not (out / "video.mp4").exists()  # nothing of the old run stays behind


def test_a_failed_write_leaves_no_report_json(run_parts, tmp_path, monkeypatch):
    import intentio.viz.report as report

    def broken(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(report, "save_recording", broken)
    with pytest.raises(OSError, match="disk full"):
        write_run(make_result(run_parts, **LIGHT), tmp_path / "run", plan=PLAN, scene=SCENE)
    assert (tmp_path / "run/events.jsonl").exists() and not (tmp_path / "run" / MARKER).exists()
    monkeypatch.undo()  # an incomplete directory is not a previous run: no --force needed
    write_run(make_result(run_parts, **LIGHT), tmp_path / "run", plan=PLAN, scene=SCENE)
    assert (tmp_path / "run" / MARKER).exists()


def test_without_the_video_extra_the_rest_is_written(run_parts, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # import fails
    with pytest.warns(RunOutputWarning, match=r"intentio\[video\]"):
        result = make_result(run_parts, **(LIGHT | {"frames": [run_parts[5]]}))
        out = write_run(result, tmp_path / "run", plan=PLAN, scene=SCENE)
    assert not (out / "video.mp4").exists() and (out / MARKER).exists()
    assert "pip install 'intentio[video]'" in (out / "report.md").read_text()


def test_video_frames_show_fields_as_the_robot_sees_the_table(run_parts):
    frame = run_parts[5]
    assert frame.dtype == np.uint8 and frame.shape[0] == 160 and frame.shape[1] % 16 == 0
    # a peak far from the robot (+x) on its left (+y) is at the top left of the image
    image = field_rgb(bump(0.25, 0.2))
    bright = image.sum(axis=2)
    row, col = np.unravel_index(np.argmax(bright), bright.shape)
    assert row < GRID.rows / 4 and col < GRID.cols / 4


def test_the_time_table_shares_the_loops_thread_and_lists_the_other_threads_apart(run_parts):
    from intentio.viz.report_text import _timing_lines

    timing = {"engine": 6.0, "sense": 1.0, "physics_wait": 0.5, "vision_wait": 0.5, "rest": 2.0,
              "physics": 2.0, "render": 3.0, "encode": 7.0}  # fmt: skip
    beside = ("physics", "render", "encode")
    result = replace(make_result(run_parts), timing_s=timing, timing_beside=beside)
    rows = {line.split(" | ")[0].lstrip("| "): line for line in _timing_lines(result)
            if line.startswith("| ")}  # fmt: skip
    assert rows["engine"].endswith("| 6.00 | 60 % |")  # of the loop's 10 s, not of all 22 s
    assert rows["physics"].endswith("| 2.00 | own thread |")
    assert rows["render"].endswith("| 3.00 | own thread |")
    assert rows["encode"].endswith("| 7.00 | own thread |")
    in_line = replace(result, timing_beside=("render", "encode"))  # the loop moved the world
    rows = {line.split(" | ")[0].lstrip("| "): line for line in _timing_lines(in_line)
            if line.startswith("| ")}  # fmt: skip
    assert rows["engine"].endswith("| 6.00 | 50 % |") and rows["physics"].endswith("| 17 % |")
