"""cedar JSON files: the shipped examples, the cross-framework suite as cedar files, round
trips, and every documented error."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from crossframework import cedar_fair_limit, load_reference
from test_regimes import peak_positions

from intentio.dft import (
    Architecture,
    CedarFormatError,
    ExternalInput,
    NeuralField,
    UnsupportedStepError,
    load_cedar,
    save_cedar,
)

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "dft"
ALL_EXAMPLES = sorted(EXAMPLES.glob("*.json"))


def test_examples_are_shipped():
    assert {p.stem for p in ALL_EXAMPLES} >= {
        "detection",
        "selection",
        "working_memory",
        "elementary_behavior",
    }


def test_detection_example_forms_a_peak_at_its_input_and_the_trace_learns_it():
    arch = load_cedar(EXAMPLES / "detection.json", seed=1)
    assert arch.dt == 1.0 and "trigger" in arch.metadata["dt_from"]
    assert arch["field"].activation.max() < 0
    arch.run(duration=1000.0)
    assert peak_positions(arch["field"].activation) == [30]
    trace = arch["memory trace"].activation
    assert trace[30] > 0.9 and trace[80] < 1e-3


@pytest.mark.parametrize("seed", range(5))
def test_selection_example_forms_one_peak(seed):
    arch = load_cedar(EXAMPLES / "selection.json", seed=seed)
    arch.run(duration=400.0)
    peaks = peak_positions(arch["field"].activation)
    assert len(peaks) == 1 and min(abs(peaks[0] - 25), abs(peaks[0] - 75)) <= 2


def test_working_memory_example_holds_its_peak_after_input_removal():
    arch = load_cedar(EXAMPLES / "working_memory.json", seed=2)
    arch.run(duration=300.0)
    arch["item"].amplitude = 0.0
    arch.run(duration=1000.0)
    peaks = peak_positions(arch["memory"].activation)
    assert len(peaks) == 1 and abs(peaks[0] - 60) <= 1  # held where the item was (noise: +-1)


def test_elementary_behaviour_cos_switches_the_intention_off():
    arch = load_cedar(EXAMPLES / "elementary_behavior.json", seed=0)
    assert arch.dt == 2.0  # the group's LoopedTrigger step size
    intention, cos = arch["reach.intention node"], arch["reach.CoS node"]
    arch.run(duration=1500.0)
    assert intention.activation > 0 and -2 < cos.activation < 0
    assert peak_positions(arch["reach.intention field"].activation) == [20]
    arch["sensed position"].amplitude = 3.0  # the sensed state arrives at the target
    arch.run(duration=1500.0)
    assert cos.activation > 0 and intention.activation < -3
    assert arch["reach.intention field"].activation.max() < 0
    arch["task"].active = False  # removing the task resets the behaviour
    arch.run(duration=2000.0)
    assert cos.activation < -3 and intention.activation < -3


def _signature(arch: Architecture):
    elements = [e.describe() for e in arch]
    connections = [
        (c.source.name, c.target.name, [repr(k) for k in c.couplings], c.read, c.slot)
        for c in arch.connections
    ]
    return elements, connections, arch.dt


@pytest.mark.parametrize("example", ALL_EXAMPLES, ids=lambda p: p.stem)
def test_round_trip_is_lossless(example, tmp_path):
    first = load_cedar(example, seed=7)
    path = save_cedar(first, tmp_path / "again.json")
    second = load_cedar(path, seed=7)
    assert _signature(first) == _signature(second)
    first.run(steps=250)
    second.run(steps=250)
    for a, b in zip(first, second):
        if hasattr(a, "activation"):
            assert np.array_equal(a.activation, b.activation), a.name
    # and the file is cedar's layout: steps keyed by type, connections as step.slot
    text = path.read_text()
    assert '"cedar.dynamics.NeuralField": {' in text and '"connections": [' in text
    assert '"step size": "' in text


# -- the cross-framework suite written as cedar files -------------------------------------------
REFERENCE = load_reference()


def cedar_file_for(sim: dict, path: Path) -> Path:
    fixed = REFERENCE["fixed"]
    k = sim["kernel"]
    parts = (
        [(k["amp"], k["sigma"])]
        if k["type"] == "gauss"
        else [(k["amp_exc"], k["sigma_exc"]), (-k["amp_inh"], k["sigma_inh"])]
    )
    kernels = [
        (
            "cedar.aux.kernel.Gauss",
            {
                "dimensionality": "1",
                "anchor": ["0"],
                "amplitude": repr(a),
                "sigmas": [repr(s)],
                "normalize": "true",
                "shifts": ["0"],
                "limit": repr(cedar_fair_limit(s)),
            },
        )
        for a, s in parts
    ]
    steps = [
        (
            "cedar.dynamics.NeuralField",
            {
                "name": "field",
                "resting level": repr(sim["h"]),
                "time scale": repr(fixed["tau_ms"]),
                "global inhibition": repr(sim["global_inhibition"]),
                "dimensionality": "1",
                "sizes": [str(fixed["field_size"])],
                "input noise gain": "0",
                "sigmoid": {"type": "cedar.aux.math.AbsSigmoid", "threshold": "0", "beta": "100"},
                "lateral kernels": kernels,
                "lateral kernel convolution": {"borderType": "Cyclic", "mode": "Same"},
            },
        )
    ]
    connections = []
    for i, s in enumerate(sim["stimuli"]):
        steps.append(
            (
                "cedar.processing.sources.GaussInput",
                {
                    "name": f"stimulus {i}",
                    "amplitude": repr(s["amp"]),
                    "dimensionality": "1",
                    "sigma": [repr(s["sigma"])],
                    "centers": [str(s["pos"] - 1)],
                    "sizes": [str(fixed["field_size"])],
                    "cyclic": "true",
                },
            )
        )
        connections.append({"source": f"stimulus {i}.Gauss input", "target": "field.input"})
    trigger = {
        "cedar.processing.LoopedTrigger": {
            "name": "t",
            "step size": f"{fixed['deltaT_ms'] / 1000} s",
            "listeners": ["field"],
        }
    }

    def encode(value):  # lists of (key, value) pairs become objects with repeated keys
        if isinstance(value, list) and value and isinstance(value[0], tuple):
            return "{" + ", ".join(f"{json.dumps(k)}: {encode(v)}" for k, v in value) + "}"
        if isinstance(value, dict):
            return "{" + ", ".join(f"{json.dumps(k)}: {encode(v)}" for k, v in value.items()) + "}"
        return json.dumps(value)

    text = (
        '{"meta": {"format": "1"}, "steps": '
        + encode(steps)
        + ', "triggers": '
        + json.dumps(trigger)
        + ', "connections": '
        + json.dumps(connections)
        + "}"
    )
    path.write_text(text)
    return path


@pytest.mark.parametrize("sim", REFERENCE["sims"], ids=lambda s: s["id"])
def test_crossframework_suite_through_cedar_files(sim, tmp_path):
    fixed = REFERENCE["fixed"]
    arch = load_cedar(cedar_file_for(sim, tmp_path / f"sim{sim['id']}.json"))
    assert arch.dt == fixed["deltaT_ms"]
    expected = sim["peaks"]["cedar_opencv_abssigmoid_b100"]
    arch.run(steps=fixed["steps_with_stimulus"])
    assert abs(arch["field"].activation.max() - expected["with_stimulus"]) <= 2e-4
    for e in arch:
        if e.name.startswith("stimulus"):
            e.amplitude = 0.0
    arch.run(steps=fixed["steps_without_stimulus"])
    assert abs(arch["field"].activation.max() - expected["without_stimulus"]) <= 2e-4


# -- errors ---------------------------------------------------------------------------------------
def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "arch.json"
    path.write_text(text)
    return path


FIELD_STEP = '"cedar.dynamics.NeuralField": {"name": "f", "dimensionality": "1", "sizes": ["10"]}'


def test_bad_json_names_the_line(tmp_path):
    with pytest.raises(CedarFormatError, match=r"arch.json: not valid JSON \(line 2"):
        load_cedar(write(tmp_path, '{"steps":\n {"x": }}'))


def test_not_an_architecture(tmp_path):
    with pytest.raises(CedarFormatError, match="not a cedar architecture"):
        load_cedar(write(tmp_path, '{"hello": 1}'))


def test_missing_sizes_names_step_and_field(tmp_path):
    with pytest.raises(CedarFormatError, match="step 'f'.*'sizes'"):
        load_cedar(write(tmp_path, '{"steps": {"cedar.dynamics.NeuralField": {"name": "f"}}}'))


def test_non_numeric_value_names_step_and_field(tmp_path):
    text = (
        '{"steps": {"cedar.dynamics.NeuralField": {"name": "f", "sizes": ["10"], '
        '"time scale": "fast"}}}'
    )
    with pytest.raises(CedarFormatError, match="step 'f' field 'time scale'"):
        load_cedar(write(tmp_path, text))


def test_connection_to_missing_step(tmp_path):
    text = (
        '{"steps": {' + FIELD_STEP + '}, "connections": '
        '[{"source": "f.sigmoided activation", "target": "ghost.input"}]}'
    )
    with pytest.raises(CedarFormatError, match="step 'ghost', which does not exist"):
        load_cedar(write(tmp_path, text))


def test_mismatched_shapes(tmp_path):
    text = (
        '{"steps": {' + FIELD_STEP + ', "cedar.dynamics.NeuralField": {"name": "g", '
        '"dimensionality": "1", "sizes": ["12"]}}, "connections": '
        '[{"source": "f.sigmoided activation", "target": "g.input"}]}'
    )
    with pytest.raises(CedarFormatError, match=r"'f'.*'g'.*\(10,\).*\(12,\)"):
        load_cedar(write(tmp_path, text))


def test_unknown_output_slot(tmp_path):
    text = (
        '{"steps": {' + FIELD_STEP + '}, "connections": '
        '[{"source": "f.spikes", "target": "f.input"}]}'
    )
    with pytest.raises(CedarFormatError, match="no output slot 'spikes'"):
        load_cedar(write(tmp_path, text))


UNSUPPORTED = (
    '{"steps": {' + FIELD_STEP + ', "cedar.processing.steps.TCPReader": {"name": '
    '"camera"}, "cedar.processing.steps.TCPWriter": {"name": "to robot"}}, '
    '"groups": {"g": {"steps": {"cedar.processing.steps.PythonScript": {"name": '
    '"script"}}}}, "connections": [{"source": "camera.output", "target": '
    '"f.input"}, {"source": "f.sigmoided activation", "target": "to robot.input"}]}'
)


def test_unsupported_steps_are_all_listed(tmp_path):
    with pytest.raises(UnsupportedStepError) as info:
        load_cedar(write(tmp_path, UNSUPPORTED))
    message = str(info.value)
    for name in (
        "'camera' (cedar.processing.steps.TCPReader) in root",
        "'to robot' (cedar.processing.steps.TCPWriter)",
        "'g.script' (cedar.processing.steps.PythonScript) in group 'g'",
        "unknown='external'",
    ):
        assert name in message
    assert len(info.value.steps) == 3


def test_unsupported_steps_become_external_inputs(tmp_path):
    arch = load_cedar(write(tmp_path, UNSUPPORTED), unknown="external")
    camera = arch["camera"]
    assert isinstance(camera, ExternalInput) and camera.shape == (10,)
    assert arch.metadata["sinks"] == ["to robot"]
    assert [p["name"] for p in arch.metadata["placeholders"]] == ["camera"]
    camera.value = np.full(10, 6.0)
    arch.run(steps=2000)
    assert arch["f"].activation.min() > 0


def test_saving_an_element_cedar_lacks_is_refused(tmp_path):
    arch = Architecture()
    arch.add(ExternalInput("camera", sizes=(3,)))
    arch.add(NeuralField("f", sizes=(3,)))
    arch.connect("camera", "f")
    with pytest.raises(CedarFormatError, match="'camera'.*no cedar step type"):
        save_cedar(arch, tmp_path / "out.json")
    assert not (tmp_path / "out.json").exists()
