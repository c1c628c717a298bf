"""The command line, as a user calls it."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from intentio.cli import app
from intentio.dft import load_recording

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "dft"
runner = CliRunner()


def test_dft_demo_writes_its_figure(tmp_path):
    out = tmp_path / "demo.png"
    result = runner.invoke(app, ["dft", "demo", "--out", str(out), "--duration", "600"])
    assert result.exit_code == 0, result.output
    assert "selection field: 1 peak(s)" in result.output
    assert "memory field: 3 peak(s)" in result.output
    assert out.stat().st_size > 10_000


def test_dft_info_lists_elements_dt_and_placeholders(tmp_path):
    result = runner.invoke(app, ["dft", "info", str(EXAMPLES / "elementary_behavior.json")])
    assert result.exit_code == 0, result.output
    assert "reach.CoS field" in result.output and "dt = 2.0 ms" in result.output
    broken = tmp_path / "tcp.json"
    broken.write_text(
        '{"steps": {"cedar.dynamics.NeuralField": {"name": "f", "sizes": ["4"]}, '
        '"cedar.processing.steps.TCPReader": {"name": "tcp"}}, "connections": '
        '[{"source": "tcp.output", "target": "f.input"}]}'
    )
    result = runner.invoke(app, ["dft", "info", str(broken)])
    assert result.exit_code == 0 and "unsupported step 'tcp'" in result.output


def test_dft_run_saves_recording_and_plots(tmp_path):
    result = runner.invoke(
        app,
        [
            "dft",
            "run",
            str(EXAMPLES / "working_memory.json"),
            "--steps",
            "300",
            "--seed",
            "4",
            "--out",
            str(tmp_path),
            "--plot",
        ],
    )
    assert result.exit_code == 0, result.output
    recording = load_recording(tmp_path / "recording.h5")
    assert recording.names == ["memory"] and recording.seed == 4
    assert recording["memory"][-1].max() > 0  # the item formed a peak
    assert (tmp_path / "figures" / "memory.png").exists()


def test_dft_run_reports_bad_files_without_a_traceback(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    result = runner.invoke(app, ["dft", "run", str(bad), "--steps", "5"])
    assert result.exit_code == 1
    assert "not valid JSON" in result.output and "Traceback" not in result.output
    result = runner.invoke(
        app,
        [
            "dft",
            "run",
            str(EXAMPLES / "selection.json"),
            "--steps",
            "5",
            "--record",
            "feild",
            "--out",
            str(tmp_path),
        ],
    )
    assert result.exit_code == 1 and "did you mean 'field'" in result.output


FIG1_SCENE = EXAMPLES.parent / "fig1" / "scene.yaml"


def test_world_show_writes_the_three_views(tmp_path):
    out = tmp_path / "scene.png"
    result = runner.invoke(app, ["world", "show", str(FIG1_SCENE), "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert out.stat().st_size > 20_000


def test_world_demo_places_objects_and_reports_bad_scenes(tmp_path):
    result = runner.invoke(app, ["world", "demo", str(FIG1_SCENE)])
    assert result.exit_code == 0, result.output
    assert "2/2 pick-and-place operations succeeded" in result.output
    bad = tmp_path / "bad.yaml"
    bad.write_text("objects:\n  - {shape: cube, color: teal, position: [0, 0]}\n")
    result = runner.invoke(app, ["world", "demo", str(bad)])
    assert result.exit_code == 1 and "unknown colour 'teal'" in result.output
