"""Visual search in the world through the runner (MODEL.md 4.3 tests 1-3 and 5, 4.4 test 1):
pixels -> vision front end -> perception -> camera; the cue is fed as the conceptual
structure's production would be (the runner's labelled stand-in)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from intentio.agent.search import run_search
from intentio.world import World, parse_scene_text

FIG1 = Path(__file__).resolve().parents[2] / "examples" / "fig1" / "scene.yaml"
# five objects, well apart, for free viewing (their hues and shapes all differ)
FIVE = """
table: {size: [0.6, 0.5]}
objects:
  - {shape: cube, color: red, position: [0.15, -0.12]}
  - {shape: sphere, color: blue, position: [-0.12, -0.10]}
  - {shape: cylinder, color: yellow, position: [0.0, 0.15]}
  - {shape: plate, color: green, position: [-0.02, -0.02]}
  - {shape: donut, color: magenta, position: [0.17, 0.10]}
"""


def nearest(world: World, point) -> str:
    truth = world.ground_truth()
    d = [np.hypot(t.position[0] - point[0], t.position[1] - point[1]) for t in truth]
    return truth[int(np.argmin(d))].name


@pytest.fixture(scope="module")
def blue_cube_search(fast_backend):
    world = World.from_scene(FIG1)
    result = run_search(world, ("blue", "cube"), seed=0, max_time_ms=10000, backend=fast_backend)
    return world, result


def test_cued_search_fires_the_cos_only_on_the_cued_object(blue_cube_search):
    # Figure 1: the blue cube among a blue donut (same colour) and two more cubes
    world, result = blue_cube_search
    assert result.found and result.ended
    assert result.saccades and result.saccades[-1].match
    assert not any(f.match for f in result.saccades[:-1])
    assert nearest(world, result.saccades[-1].target) == "blue_cube"
    assert len(result.saccades) <= 3  # guidance: the target is among the first candidates


def test_index_memory_holds_the_found_location(blue_cube_search):
    # MODEL.md 4.4 test 1: one peak in the searched slice, at the object (+-1 sample = 1 cm)
    world, result = blue_cube_search
    truth = next(t for t in world.ground_truth() if t.name == "blue_cube").position
    assert result.location is not None
    assert np.hypot(result.location[0] - truth[0], result.location[1] - truth[1]) <= 0.015
    net = result.network
    memory = net.arch[net.index_memory.outputs["memory"].element].output
    others = np.delete(memory, net.params.standin_index, axis=0)
    assert others.max() < 0.5  # only the searched index was written
    from scipy.ndimage import label

    assert label(memory[net.params.standin_index] > 0.5)[1] == 1  # exactly one peak


# seeds 1 and 2 were the far-corner defect: two priority peaks (the green cube and the blue
# cube) made two target peaks, the camera aimed between them and both were inhibited unseen
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_after_a_mismatch_the_next_saccade_goes_elsewhere(fast_backend, seed):
    world = World.from_scene(FIG1)
    result = run_search(
        world, ("green", "cube"), seed=seed, max_time_ms=12000, backend=fast_backend
    )
    assert result.found and len(result.saccades) >= 2
    for before, after in zip(result.saccades, result.saccades[1:]):
        assert before.match is False
        assert (
            np.hypot(after.target[0] - before.target[0], after.target[1] - before.target[1]) > 0.04
        )


@pytest.mark.slow
def test_free_viewing_visits_every_object_once_then_ends(fast_backend):
    world = World.from_scene(parse_scene_text(FIVE))
    result = run_search(world, (None, None), seed=0, max_time_ms=15000, backend=fast_backend)
    visited = [nearest(world, f.target) for f in result.saccades]
    assert sorted(visited) == sorted(t.name for t in world.ground_truth())
    assert result.ended and not result.found  # the failure node: nothing left to look at


def test_absent_cue_ends_not_found(fast_backend):
    world = World.from_scene(parse_scene_text(FIVE))
    result = run_search(
        world, ("purple", "banana"), seed=0, max_time_ms=15000, backend=fast_backend
    )
    assert result.ended and not result.found and result.location is None
    assert result.time_ms < 15000
    visited = [nearest(world, f.target) for f in result.saccades]
    assert len(set(visited)) == len(visited)  # no refixation on the way


def test_attended_colour_in_the_world_has_one_peak_at_the_object_hue(blue_cube_search):
    world, result = blue_cube_search
    hue = result.saccades[-1].hue
    assert hue is not None and abs((hue - 229.4 + 180) % 360 - 180) <= 10
    assert result.saccades[-1].shape == "cube"


def test_cli_search_prints_json_and_writes_its_files(tmp_path):
    import json

    from typer.testing import CliRunner

    from intentio.cli import app

    runner = CliRunner()
    out = tmp_path / "run"
    args = ["agent", "search", str(FIG1), "--cue", "red", "donut", "--json", "--out", str(out)]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    report = json.loads(result.output.strip().splitlines()[-1])
    assert set(report) == {"found", "location", "saccades", "time_ms"}
    assert (
        report["found"]
        and np.hypot(report["location"][0] + 0.06, report["location"][1] - 0.10) < 0.02
    )
    assert set(report["saccades"][-1]) == {"time_ms", "pan", "tilt", "match"}
    assert (out / "figures" / "search.png").stat().st_size > 10_000
    assert (out / "recording.h5").stat().st_size > 10_000
    for bad in (["--cue", "pink", "donut"], ["--cue", "red", "pyramid"], ["--max-time", "0"]):
        cue = [] if bad[0] == "--cue" else ["--cue", "red", "donut"]
        result = runner.invoke(app, ["agent", "search", str(FIG1), *cue, *bad])
        assert result.exit_code == 2, result.output
    result = runner.invoke(
        app, ["agent", "search", str(tmp_path / "none.yaml"), "--cue", "red", "cube"]
    )
    assert result.exit_code == 2 and "none.yaml" in result.output


@pytest.mark.slow
def test_a_target_in_scene_memory_is_found_with_fewer_saccades(fast_backend):
    # MODEL.md 4.3 test 4: the search for the green cube visits several objects; the yellow
    # plate, seen on the way, is then out of view. Searched next, scene memory's recall of
    # its hue leads the first saccade to it; without scene memory the search starts over.
    from intentio.agent.search import next_search

    saccades = {}
    for with_memory in (True, False):
        world = World.from_scene(FIG1)
        first = run_search(world, ("green", "cube"), seed=0, max_time_ms=12000,
                           backend=fast_backend, scene_memory=with_memory)  # fmt: skip
        assert first.found and len(first.saccades) >= 3
        next_search(world, first.network, ("yellow", "plate"), index=1)
        second = run_search(world, ("yellow", "plate"), max_time_ms=12000, network=first.network)
        assert second.found and nearest(world, second.saccades[-1].target) == "yellow_plate"
        truth = next(t for t in world.ground_truth() if t.name == "yellow_plate").position
        assert np.hypot(second.location[0] - truth[0], second.location[1] - truth[1]) < 0.03
        saccades[with_memory] = len(second.saccades)
        # MODEL.md 4.4: the first object's slice keeps its place after gaze moved on (and
        # writing the second index did not alter it)
        net = first.network
        memory = net.arch[net.index_memory.outputs["memory"].element].output
        kept = net.index_memory.grid.centroid(memory[0])
        assert kept == pytest.approx(first.location, abs=0.01)
    # with memory the first saccade may still go to the last search's winner under the camera
    # (its priority peak holds through the task gap); the remembered target comes next
    assert saccades[True] <= 2 and saccades[True] < saccades[False]
