"""Transport in the world: the neural motor behaviours and the relation network move each
graspable shape to each relation of a plate (perception, scene memory and the conceptual
structure are the labelled stand-ins of ``agent.transport``; ground truth is read here only,
to judge the result)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from intentio.agent.events import read_events
from intentio.agent.motor import SEQUENCE
from intentio.agent.relations import relation_holds
from intentio.agent.transport import STAND_IN, build_transport, object_height, run_transport
from intentio.cli import app
from intentio.plans import RELATIONS
from intentio.world import parse_scene_text

SHAPES = ("cube", "block", "sphere", "cylinder", "donut", "banana")
runner = CliRunner()


def scene_text(shape: str, yaw: float = 20.0) -> str:
    return f"""
table: {{size: [0.6, 0.5]}}
objects:
  - {{shape: {shape}, color: red, position: [0.14, 0.12], yaw: {yaw}}}
  - {{shape: plate, color: green, position: [0.0, -0.01]}}
  - {{shape: cube, color: blue, position: [0.16, -0.14]}}
  - {{shape: cylinder, color: yellow, position: [-0.15, 0.14]}}
"""


def upright(world, name: str) -> bool:
    """The object's own z axis still points up (within ~25 degrees)."""
    q = world.data.xquat[world.model.body(f"obj:{name}").id]
    z_up = 1 - 2 * (q[1] ** 2 + q[2] ** 2)  # (R @ e_z) . e_z
    return z_up > 0.9


def transport_and_judge(shape: str, relation: str, backend: str, seed: int = 0):
    scene = parse_scene_text(scene_text(shape))
    target = f"red_{shape}"
    run = build_transport(scene, target, relation, "green_plate", seed, backend=backend)
    result = run_transport(run)
    assert result.done, result.events
    assert [e["cos"] for e in result.events] == list(SEQUENCE)
    final = np.array(result.objects[target])
    selected = np.array(result.selected_location)
    plate = np.array(result.objects["green_plate"])
    assert relation_holds(relation, selected, plate[:2])  # the relation network's choice
    assert np.linalg.norm(final[:2] - selected) < 0.02  # the object went there
    assert not run.world.holding()
    resting = object_height(scene, target) / 2 + (0.012 if relation == "on_top_of" else 0.0)
    assert abs(final[2] - resting) < 0.006  # lying on its surface: not dropped, not held
    if shape != "sphere":
        assert upright(run.world, target)
    for name, start in result.start_objects.items():
        if name != target:
            assert np.linalg.norm(np.array(result.objects[name]) - start) < 0.01, name
    return result


def test_cube_is_put_on_the_plate(fast_backend):
    transport_and_judge("cube", "on_top_of", fast_backend)


CASES = [(s, r) for s in SHAPES for r in RELATIONS if (s, r) != ("cube", "on_top_of")]


@pytest.mark.slow
@pytest.mark.parametrize("shape, relation", CASES)
def test_each_graspable_shape_goes_where_each_relation_says(fast_backend, shape, relation):
    transport_and_judge(shape, relation, fast_backend)


@pytest.mark.slow
def test_cli_json_reports_events_positions_and_the_stand_in(tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text(scene_text("cube"))
    args = ["agent", "transport", str(path), "--target", "red_cube", "--relation", "on_top_of"]
    out = tmp_path / "out"
    result = runner.invoke(app, [*args, "--reference", "green_plate", "--json", "--out", str(out)])
    assert result.exit_code == 0, result.output
    record = json.loads(result.output)
    assert record["done"] is True and record["stand_in"] == STAND_IN
    assert [e["cos"] for e in record["events"]][-1] == "transport"
    assert set(record["objects"]) == {"red_cube", "green_plate", "blue_cube", "yellow_cylinder"}
    assert (out / "recording.h5").stat().st_size > 0
    assert (out / "figures" / "transport.png").stat().st_size > 0
    logged = [e["name"] for e in read_events(out / "events.jsonl") if e["event"] == "cos"]
    assert logged == list(SEQUENCE)
    # too little time: Transport's CoS cannot fire, exit 1
    result = runner.invoke(app, [*args, "--reference", "green_plate", "--max-time", "500"])
    assert result.exit_code == 1 and "NOT done" in result.output


PLATE = ["--reference", "green_plate"]


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--target", "pink_cube", "--relation", "on_top_of", *PLATE], "pink"),
        (["--target", "red_cube", "--relation", "under", *PLATE], "under"),
        (["--target", "red_cube", "--relation", "on_top_of", "--reference", "red_cube"], "differ"),
    ],
)
def test_cli_bad_arguments_exit_2_with_a_message(tmp_path, extra, message):
    path = tmp_path / "scene.yaml"
    path.write_text(scene_text("cube"))
    result = runner.invoke(app, ["agent", "transport", str(path), *extra])
    assert result.exit_code == 2 and message in result.output


def test_cli_bad_scene_exits_2_naming_the_file(tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text("objects:\n  - {shape: pyramid, color: red, position: [0, 0]}\n")
    args = ["--target", "red_pyramid", "--relation", "on_top_of", "--reference", "x"]
    result = runner.invoke(app, ["agent", "transport", str(path), *args])
    assert result.exit_code == 2 and "scene.yaml" in result.output and "pyramid" in result.output
