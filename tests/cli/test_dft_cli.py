"""`intentio dft info/run` on files with unsupported steps and with errors found only when the
architecture is compiled."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from intentio.cli import app

runner = CliRunner()

ROBOT = {
    "steps": {
        "cedar.dynamics.NeuralField": {"name": "f", "sizes": ["4"], "input noise gain": "0"},
        "cedar.processing.steps.TCPReader": {"name": "camera"},
    },
    "groups": {
        "g": {
            "steps": {"cedar.processing.steps.TCPWriter": {"name": "to robot"}},
            "connectors": {"in": "true"},
            "connections": [{"source": "in.output", "target": "to robot.input"}],
        }
    },
    "connections": [
        {"source": "camera.output", "target": "f.input"},
        {"source": "f.sigmoided activation", "target": "g.in"},
    ],
}


def _write(tmp_path, document) -> str:
    path = tmp_path / "arch.json"
    path.write_text(json.dumps(document))
    return str(path)


def test_info_lists_unsupported_steps_with_type_group_and_sinks(tmp_path):
    result = runner.invoke(app, ["dft", "info", _write(tmp_path, ROBOT)])
    assert result.exit_code == 0, result.output
    out = " ".join(result.output.split())
    assert "2 unsupported step(s)" in out
    assert "'camera' (cedar.processing.steps.TCPReader) in root" in out
    assert "ExternalInput 'camera' of shape (4,)" in out
    assert "'g.to robot' (cedar.processing.steps.TCPWriter) in group 'g'" in out
    assert "ignored sink: its inputs go nowhere (cedar.processing.steps.TCPWriter)" in out


def test_run_refuses_unsupported_steps_unless_external(tmp_path):
    path = _write(tmp_path, ROBOT)
    refused = runner.invoke(app, ["dft", "run", path, "--steps", "5", "--out", str(tmp_path)])
    assert refused.exit_code == 1 and "unknown='external'" in refused.output
    ran = runner.invoke(
        app, ["dft", "run", path, "--steps", "5", "--unknown", "external", "--out", str(tmp_path)]
    )
    assert ran.exit_code == 0, ran.output
    assert "ran 5 steps" in ran.output and "TCPReader" in ran.output


def test_compile_errors_are_located_messages_not_tracebacks(tmp_path):
    kernel = {"cedar.aux.kernel.Gauss": {"dimensionality": "2", "sigmas": ["3", "3"]}}
    document = {
        "steps": {
            "cedar.dynamics.NeuralField": {
                "name": "f",
                "dimensionality": "1",
                "sizes": ["10"],
                "lateral kernels": kernel,
            }
        }
    }
    path = _write(tmp_path, document)
    for command in (["info", path], ["run", path, "--steps", "3", "--out", str(tmp_path)]):
        result = runner.invoke(app, ["dft", *command])
        assert result.exit_code == 1, result.output
        out = " ".join(result.output.split())
        assert "arch.json: field 'f': a 2-D GaussKernel cannot act on a 1-D field" in out
        assert isinstance(result.exception, SystemExit)  # no traceback


def test_steps_lists_the_table_and_the_readme_lists_the_same():
    from pathlib import Path

    from intentio.dft.cedar.steps import markdown_list, supported_types

    result = runner.invoke(app, ["dft", "steps"])
    assert result.exit_code == 0, result.output
    for row in supported_types():
        assert f"`{row.short_name}`" in result.output
    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text(encoding="utf-8")
    assert markdown_list() in readme  # the README's list is the table's


def _two_fields() -> str:
    """Two unconnected noisy fields (cedar repeats a step type's key, one per step)."""
    field = (
        '"cedar.dynamics.NeuralField": {{"name": "{0}", "sizes": ["60"], "input noise gain": "1",'
        ' "resting level": "-2"}}'
    )
    return '{"steps": {' + field.format("left") + ", " + field.format("right") + "}}"


def test_independent_fields_run_on_both_cores_with_the_numbers_of_one_thread(tmp_path):
    import numpy as np
    import pytest

    from intentio.dft.numba_stepper import numba_available
    from intentio.dft.recording import load_recording
    from intentio.dft.workers import usable_cores

    if not numba_available() or usable_cores() < 2:
        pytest.skip("needs numba and two cores")
    path = tmp_path / "two.json"
    path.write_text(_two_fields())
    info = runner.invoke(app, ["dft", "info", str(path)])
    assert info.exit_code == 0, info.output
    assert "2 independent sub-network(s); the numba backend steps them on 2 thread(s)" in " ".join(
        info.output.split()
    )
    recordings = []
    for threads in ("0", "1"):
        out = tmp_path / f"threads{threads}"
        ran = runner.invoke(app, ["dft", "run", str(path), "--steps", "300", "--threads", threads,
                                  "--out", str(out)])  # fmt: skip
        assert ran.exit_code == 0, ran.output
        recordings.append(load_recording(out / "recording.h5"))
    assert recordings[0].names == recordings[1].names == ["left", "right"]
    np.testing.assert_array_equal(recordings[0].times, recordings[1].times)
    for name in ("left", "right"):  # one stack cut in two: equal to rounding
        np.testing.assert_allclose(recordings[0].data[name], recordings[1].data[name], rtol=0,
                                   atol=1e-12, err_msg=name)  # fmt: skip
    assert np.ptp(recordings[0].data["left"]) > 0  # the noise moved it
