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
