"""Outputs are never lost: a previous run is kept unless --force, a failed run replaces
nothing, Ctrl-C during a save is not swallowed, and a killed save leaves nothing that counts."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from intentio.atomic import atomic_path, remove_stale_temporaries
from intentio.cli import app
from intentio.dft import load_recording

FILES = Path(__file__).parent / "files"
WORKING_MEMORY = Path(__file__).resolve().parents[2] / "examples" / "dft" / "working_memory.json"
runner = CliRunner()


def run(*args) -> object:
    return runner.invoke(app, ["dft", "run", *map(str, args)])


def test_previous_run_is_refused_unless_forced_and_a_failed_run_replaces_nothing(tmp_path):
    out = tmp_path / "out"
    first = run(WORKING_MEMORY, "--steps", "50", "--seed", "1", "--out", out)
    assert first.exit_code == 0, first.output
    good = (out / "recording.h5").read_bytes()
    # invalid options, an existing run, a diverging run: each leaves the good file as it was
    assert run(WORKING_MEMORY, "--steps", "-1", "--out", out).exit_code == 2
    again = run(WORKING_MEMORY, "--steps", "50", "--out", out)
    assert again.exit_code == 1 and "--force" in again.stderr
    diverging = run(FILES / "cedar_tau_below_dt.json", "--steps", "1100", "--out", out, "--force")
    assert diverging.exit_code == 1, diverging.output
    assert (
        "'fast' diverged" in diverging.stderr and "warning: 'fast': dt = 1.0 ms" in diverging.stderr
    )
    assert (out / "recording.h5").read_bytes() == good
    assert load_recording(out / "recording.h5").seed == 1
    forced = run(WORKING_MEMORY, "--steps", "40", "--seed", "2", "--out", out, "--force")
    assert forced.exit_code == 0, forced.output
    assert load_recording(out / "recording.h5").seed == 2
    assert [p.name for p in out.iterdir()] == ["recording.h5"]  # no temporaries left


def test_record_names_given_twice_are_recorded_once(tmp_path):
    result = run(WORKING_MEMORY, "--steps", "20", "--record", "memory, memory,", "--out", tmp_path)
    assert result.exit_code == 0, result.output
    recording = load_recording(tmp_path / "recording.h5")
    assert recording.names == ["memory"]
    assert recording["memory"].shape[0] == len(recording.times)


def test_ctrl_c_during_a_save_is_reported_and_leaves_the_old_file(tmp_path, monkeypatch):
    import h5py

    out = tmp_path / "out"
    assert run(WORKING_MEMORY, "--steps", "20", "--out", out).exit_code == 0
    good = (out / "recording.h5").read_bytes()

    def interrupted(self, *args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(h5py.Group, "create_dataset", interrupted)
    result = run(WORKING_MEMORY, "--steps", "20", "--out", out, "--force")
    assert result.exit_code == 130 and "interrupted" in result.stderr
    assert (out / "recording.h5").read_bytes() == good
    assert [p.name for p in out.iterdir()] == ["recording.h5"]


def test_sigint_inside_a_write_is_raised_after_it(tmp_path):
    target = tmp_path / "data.bin"
    # the handler in force before (Python's default, or SIG_IGN in a job started in the
    # background by a non-interactive shell) must be the one in force after
    before = signal.getsignal(signal.SIGINT)
    with pytest.raises(KeyboardInterrupt), atomic_path(target) as tmp:
        os.kill(os.getpid(), signal.SIGINT)  # arrives while "C code" writes
        tmp.write_bytes(b"complete")
    assert target.read_bytes() == b"complete"  # the write finished before the interrupt
    assert sorted(p.name for p in tmp_path.iterdir()) == ["data.bin"]
    assert signal.getsignal(signal.SIGINT) is before


def test_temporaries_of_a_killed_save_are_cleaned(tmp_path):
    target = tmp_path / "recording.h5"
    script = (
        "import os, sys\n"
        "from intentio.atomic import atomic_path\n"
        "with atomic_path(sys.argv[1]) as tmp:\n"
        "    tmp.write_bytes(b'half')\n"
        "    os._exit(9)  # killed during the save\n"
    )
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2] / "src")}
    subprocess.run([sys.executable, "-c", script, str(target)], env=env, check=False)
    (stale,) = tmp_path.glob(".recording.*.h5.tmp")
    assert not target.exists()
    own = tmp_path / f".recording.{os.getpid()}.x.h5.tmp"  # a write of this process: kept
    own.write_bytes(b"busy")
    assert remove_stale_temporaries(target) == [stale]
    with atomic_path(target) as tmp:
        tmp.write_bytes(b"whole")
    assert target.read_bytes() == b"whole"
    assert sorted(p.name for p in tmp_path.iterdir()) == [own.name, "recording.h5"]
