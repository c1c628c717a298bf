"""Defects found with real cedar files, each on a small file that shows it (issue 11)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from cedar_files import Pairs, cedar_file, field, trigger

from intentio.dft import CedarFormatError, load_cedar, save_cedar


@pytest.mark.parametrize(
    "step, expected",
    [("1", 1.0), ("1 ms", 1.0), ("0.005 s", 5.0), ("20", 20.0), ("2.5e-3 s", 2.5)],
)
def test_trigger_step_without_unit_is_milliseconds(tmp_path, step, expected):
    path = cedar_file(tmp_path, [field("f")], triggers=trigger(**{"step size": step}))
    assert load_cedar(path).dt == expected


def test_fake_delta_t_integrates_with_the_fake_euler_step(tmp_path):
    params = {"step size": "0.001 s", "loop mode": "fake deltaT", "fake Euler step size": "0.02 s"}
    arch = load_cedar(cedar_file(tmp_path, [field("f")], triggers=trigger(**params)))
    assert arch.dt == 20.0 and "fake Euler step size" in arch.metadata["dt_from"]


def test_fake_delta_t_without_its_own_step_uses_the_group_simulation_step(tmp_path):
    params = {"step size": "1", "loop mode": "fake deltaT"}
    path = cedar_file(
        tmp_path,
        [field("f")],
        triggers=trigger(**params),
        **{"simulation euler step": "10 ms"},
    )
    assert load_cedar(path).dt == 10.0


def _flip_file(tmp_path, flags):
    steps = [
        (
            "cedar.processing.sources.GaussInput",
            {
                "name": "g",
                "dimensionality": "2",
                "sizes": ["6", "5"],
                "amplitude": "1",
                "centers": ["1", "1"],
                "sigma": ["0.7", "0.7"],
            },
        ),
        ("cedar.processing.Flip", {"name": "flip", "flipped dimensions": flags}),
        field("f", sizes=(6, 5), **{"resting level": "0", "time scale": "1"}),
    ]
    return cedar_file(
        tmp_path, steps, [("g.Gauss input", "flip.input"), ("flip.output", "f.input")]
    )


@pytest.mark.parametrize("flags, row, col", [(["true", "false"], 4, 1), (["false", "true"], 1, 3)])
def test_flip_reads_flipped_dimensions(tmp_path, flags, row, col):
    arch = load_cedar(_flip_file(tmp_path, flags))
    arch.run(steps=50)  # tau = dt: u follows its input
    assert np.unravel_index(np.argmax(arch["f"].activation), (6, 5)) == (row, col)
    out = save_cedar(arch, tmp_path / "back.json")
    text = out.read_text()
    assert '"flipped dimensions"' in text and "flip first dimension" not in text
    again = load_cedar(out)
    again.run(steps=50)
    np.testing.assert_allclose(again["f"].activation, arch["f"].activation)


def test_networks_key_is_read_as_groups(tmp_path):
    network = {"steps": Pairs([field("inner")]), "connectors": ""}
    path = cedar_file(tmp_path, [field("outer")], networks=Pairs([("net", network)]))
    arch = load_cedar(path)
    assert "net.inner" in arch and "outer" in arch


def test_cedar_default_two_d_field_loads_and_runs(tmp_path):
    kernel = Pairs(
        [
            (
                "cedar.aux.kernel.Gauss",
                {
                    "dimensionality": "2",
                    "amplitude": "1",
                    "sigmas": ["3", "3"],
                    "shifts": ["0", "0"],
                    "limit": "5",
                },
            )
        ]
    )
    step = field("new NeuralField", sizes=(10, 10), **{"lateral kernels": kernel})
    arch = load_cedar(cedar_file(tmp_path, [step]))
    arch.run(steps=10)
    assert np.allclose(arch["new NeuralField"].activation, arch["new NeuralField"].activation[0, 0])


@pytest.mark.parametrize("node_first", [True, False])
def test_component_multiply_takes_a_node_as_scalar_in_any_order(tmp_path, node_first):
    steps = [
        (
            "cedar.processing.sources.GaussInput",
            {
                "name": "g",
                "dimensionality": "1",
                "sizes": ["10"],
                "amplitude": "2",
                "centers": ["4"],
                "sigma": ["1"],
            },
        ),
        ("cedar.processing.sources.Boost", {"name": "b", "strength": "3"}),
        ("cedar.processing.steps.ComponentMultiply", {"name": "m"}),
        field("f", **{"resting level": "0", "time scale": "1"}),
    ]
    operands = [("b.boost", "m.operands"), ("g.Gauss input", "m.operands")]
    if not node_first:
        operands.reverse()
    arch = load_cedar(cedar_file(tmp_path, steps, [*operands, ("m.product", "f.input")]))
    arch.run(steps=30)
    expected = 6.0 * np.exp(-0.5 * (np.arange(10) - 4.0) ** 2)
    np.testing.assert_allclose(arch["f"].activation, expected, atol=1e-9)


TCP = "cedar.processing.steps.TCPReader"
WRITER = "cedar.processing.steps.TCPWriter"


def _robot_file(tmp_path, reader=None):
    reader = reader or {"name": "robot", "port": "50000", "ip": "127.0.0.1"}
    steps = [
        (TCP, reader),
        field("arm", sizes=(20,)),
        field("gripper", sizes=()),
        ("cedar.processing.StaticGain", {"name": "gain", "gain factor": "2"}),
        (WRITER, {"name": "to robot", "port": "50001"}),
    ]
    connections = [
        ("robot.joints", "arm.input"),
        ("robot.grip", "gain.input"),
        ("gain.output", "gripper.input"),
        ("arm.sigmoided activation", "to robot.input"),
    ]
    return cedar_file(tmp_path, steps, connections)


def test_placeholder_takes_a_shape_per_output_slot(tmp_path):
    arch = load_cedar(_robot_file(tmp_path), unknown="external")
    assert arch["robot.joints"].shape == (20,) and arch["robot.grip"].shape == ()
    by_name = {p["name"]: p for p in arch.metadata["placeholders"]}
    assert (
        by_name["robot.grip"]["slot"] == "grip" and "gripper" in by_name["robot.grip"]["shape_from"]
    )
    arch["robot.joints"].value = np.full(20, 7.0)
    arch["robot.grip"].value = 4.0
    arch.run(steps=2000)
    assert arch["arm"].activation.min() > 0 and arch["gripper"].activation > 0


def test_placeholder_shape_from_its_own_parameters(tmp_path):
    reader = {"name": "robot", "dimensionality": "1", "sizes": ["20"]}
    steps = [(TCP, reader), field("arm", sizes=(20,))]
    arch = load_cedar(cedar_file(tmp_path, steps, [("robot.out", "arm.input")]), unknown="external")
    assert arch.metadata["placeholders"][0]["shape_from"] == "its parameters"


def test_placeholder_feeding_different_shapes_from_one_slot_is_explained(tmp_path):
    steps = [(TCP, {"name": "robot"}), field("arm", sizes=(20,)), field("hand", sizes=(5,))]
    path = cedar_file(tmp_path, steps, [("robot.out", "arm.input"), ("robot.out", "hand.input")])
    with pytest.raises(CedarFormatError, match=r"'robot' \(.*TCPReader\).*'out'.*\[20\].*\[5\]"):
        load_cedar(path, unknown="external")


def test_round_trip_with_unsupported_steps_is_lossless(tmp_path):
    first = load_cedar(_robot_file(tmp_path), unknown="external")
    saved = save_cedar(first, tmp_path / "saved.json")
    document = json.loads(saved.read_text(), object_pairs_hook=list)
    steps = dict(document[[k for k, _ in document].index("steps")][1])
    assert dict(steps[TCP]) == {"name": "robot", "port": "50000", "ip": "127.0.0.1"}
    assert dict(steps[WRITER]) == {"name": "to robot", "port": "50001"}
    second = load_cedar(saved, unknown="external")

    def facts(arch):
        drop = {"shape_from"}
        return (
            [{k: v for k, v in p.items() if k not in drop} for p in arch.metadata["placeholders"]],
            arch.metadata["sinks"],
            [{k: v for k, v in u.items() if k != "location"} for u in arch.metadata["unsupported"]],
        )

    assert facts(first) == facts(second)
    assert [e.describe() for e in first] == [e.describe() for e in second]
    assert len(first.connections) == len(second.connections)
    inputs = second.metadata["cedar_steps"]["to robot"]["inputs"]
    assert [(i["source"], i["slot"]) for i in inputs] == [("arm", "input")]


def test_placeholder_shape_read_back_through_processing_steps(tmp_path):
    """A camera placeholder feeding a TransferFunction (same shape) and a Projection that only
    reorders takes the shape the field needs; a MatrixSlice needs at least its upper bounds,
    and two slices of one reader combine to the larger."""
    steps = [
        (TCP, {"name": "camera"}),
        ("cedar.processing.TransferFunction", {"name": "tf"}),
        (
            "cedar.processing.Projection",
            {
                "name": "swap",
                "dimension mapping": Pairs([("0", "1"), ("1", "0")]),
                "output dimensionality": "2",
                "output dimension sizes": ["3", "7"],
            },
        ),
        field("retina", sizes=(3, 7)),
        (TCP, {"name": "sensors"}),
        (
            "cedar.processing.MatrixSlice",
            {"name": "left", "range lower": ["0"], "range upper": ["3"]},
        ),
        (
            "cedar.processing.MatrixSlice",
            {"name": "right", "range lower": ["5"], "range upper": ["8"]},
        ),
        ("cedar.processing.Norm", {"name": "norm"}),
        field("l", sizes=(3,)),
        field("n", sizes=()),
    ]
    connections = [
        ("camera.out", "tf.input"),
        ("tf.sigmoided output", "swap.input"),
        ("swap.output", "retina.input"),
        ("sensors.out", "left.matrix"),
        ("left.slice", "l.input"),
        ("sensors.out", "right.matrix"),
        ("right.slice", "norm.input"),
        ("norm.output", "n.input"),
    ]
    arch = load_cedar(cedar_file(tmp_path, steps, connections), unknown="external")
    assert arch["camera"].shape == (7, 3)
    assert arch["sensors"].shape == (8,)
    by_name = {p["name"]: p["shape_from"] for p in arch.metadata["placeholders"]}
    assert "via 'tf'" in by_name["camera"] and "largest" in by_name["sensors"]
    arch.run(steps=3)


def test_projection_with_a_stale_mapping_passes_nothing_as_in_cedar(tmp_path):
    """A Projection saved without a mapping ("") that receives a 1-D input: cedar resets its
    mapping to drop everything, which is invalid for a 1-D output, so the step passes nothing;
    for a 0-D output the reset mapping is a full compression."""
    steps = [
        (
            "cedar.processing.sources.GaussInput",
            {
                "name": "g",
                "dimensionality": "1",
                "sizes": ["10"],
                "amplitude": "1",
                "centers": ["4"],
                "sigma": ["2"],
            },
        ),
        (
            "cedar.processing.Projection",
            {"name": "stale", "dimension mapping": "", "output dimension sizes": ["10"]},
        ),
        (
            "cedar.processing.Projection",
            {
                "name": "to node",
                "dimension mapping": "",
                "output dimension sizes": "",
                "compression type": "SUM",
            },
        ),
        field("f", sizes=(10,)),
        field("n", sizes=(), **{"time scale": "1", "resting level": "0"}),
    ]
    connections = [
        ("g.Gauss input", "stale.input"),
        ("stale.output", "f.input"),
        ("g.Gauss input", "to node.input"),
        ("to node.output", "n.input"),
    ]
    arch = load_cedar(cedar_file(tmp_path, steps, connections))
    assert [i["target"] for i in arch.metadata["inactive"]] == ["f.input"]
    assert [c.target.name for c in arch.connections] == ["n"]
    arch.run(steps=2)
    g = np.exp(-0.5 * (np.arange(10) - 4.0) ** 2 / 4)
    assert abs(float(arch["n"].activation) - g.sum()) < 1e-9


def test_architecture_wide_loop_mode_of_cedar_6(tmp_path):
    """cedar 6.1 keeps the loop mode next to the steps; in fake deltaT its simulation Euler
    step is the integration step, whatever the trigger says."""
    params = {"step size": "0.02 s", "fake Euler step size": "0.005 s", "loop mode": "Fixed"}
    top = {
        "loop mode": "fake deltaT",
        "simulation euler step": "0.002 s",
        "triggers": trigger(**params),
    }
    assert load_cedar(cedar_file(tmp_path, [field("f")], **top)).dt == 2.0
    top["loop mode"] = "real deltaT"
    assert load_cedar(cedar_file(tmp_path, [field("f")], **top)).dt == 20.0
