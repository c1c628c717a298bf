"""Hostile files and options through the command line: every user mistake is one located
message on stderr with exit status 1 (2 for usage errors), never a traceback."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from intentio.cli import app

FILES = Path(__file__).parent / "files"
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
WORKING_MEMORY = EXAMPLES / "dft" / "working_memory.json"
FIG1_PLAN = EXAMPLES / "fig1" / "plan.yaml"
runner = CliRunner()


def invoke(*args: str, env: dict | None = None):
    return runner.invoke(app, [str(a) for a in args], env=env)


def assert_user_error(result, status: int, *words: str) -> str:
    """One message on stderr naming what is wrong, nothing on stdout that looks like it."""
    assert result.exit_code == status, (result.exit_code, result.output, result.exception)
    assert "Traceback" not in result.output
    assert "error:" not in result.stdout
    message = result.stderr
    assert message.startswith("error: "), message
    assert len(message.strip().splitlines()) == 1, message  # one paragraph, not wrapped
    for word in words:
        assert word in message, (word, message)
    return message


# -- files ---------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("command", "file", "words"),
    [
        ("plan check", "alias_bomb.yaml", ["alias_bomb.yaml", "aliases", "20,000 values"]),
        ("plan check", "recursive_alias.yaml", ["recursive_alias.yaml", "nested more than"]),
        ("plan check", "plan_is_a_list.yaml", ["plan_is_a_list.yaml", "valid dictionary"]),
        ("plan check", "plan_latin1.yaml", ["plan_latin1.yaml", "not UTF-8", "0xe9"]),
        ("plan check", "binary.yaml", ["binary.yaml", "not UTF-8"]),
        ("world show", "scene_is_a_list.yaml", ["scene_is_a_list.yaml", "mapping", "list"]),
        ("world show", "scene_is_a_scalar.yaml", ["scene_is_a_scalar.yaml", "not a int"]),
        ("world show", "scene_nan_position.yaml", [":2: objects.0.position.0", "finite"]),
        ("world show", "scene_inf_yaw.yaml", ["objects.0.yaw", "finite"]),
        ("world show", "scene_nan_table.yaml", ["table.size.0", "finite"]),
        ("world show", "scene_negative_size.yaml", ["objects.0.size", "greater than 0"]),
        ("world show", "scene_large_cylinder.yaml", ["objects[1]", "overlaps", "cylinder"]),
        ("world show", "scene_quote_name.yaml", ["objects.0.name", "letters, digits"]),
        ("world show", "scene_name_clash.yaml", ["objects[1].name", "'red_cube'", "objects[0]"]),
        (
            "dft info",
            "cedar_nan_resting_level.json",
            ["resting_level.json: NeuralField 'f'", "nan"],
        ),
        ("dft info", "cedar_string_amplitude.json", ["step 'f'", "wrong type", "'strong'"]),
        ("dft info", "cedar_kernel_is_a_string.json", ["step 'f'", "wrong type"]),
        ("dft info", "cedar_sizes_as_string.json", ["step 'f'", "'sizes'", "fifty"]),
        ("dft info", "cedar_zero_step_size.json", ["trigger 'clock'", "'0 s'", "positive"]),
        ("dft info", "cedar_latin1.json", ["cedar_latin1.json", "not UTF-8"]),
        ("dft info", "cedar_huge_field.json", ["'big'", "10,000,000,000 neurons", "limit"]),
    ],
)
def test_hostile_file_is_one_located_message(command, file, words):
    result = invoke(*command.split(), FILES / file)
    assert_user_error(result, 1, *words)


def test_generated_hostile_files(tmp_path):
    deep = tmp_path / "deep.json"
    deep.write_text("[" * 5000 + "]" * 5000)
    assert_user_error(invoke("dft", "info", deep), 1, "deep.json", "nested too deeply")
    nested = tmp_path / "nested.yaml"
    nested.write_text("[" * 1000 + "]" * 1000)
    assert_user_error(invoke("plan", "check", nested), 1, "nested.yaml", "nested")
    big = tmp_path / "big.yaml"
    big.write_text("# " + "x" * 2_000_000 + "\n")
    assert_user_error(invoke("plan", "check", big), 1, "big.yaml", "2,000,003 bytes")
    assert_user_error(invoke("plan", "check", tmp_path), 1, "is a directory")


def test_markup_in_user_text_is_printed_literally():
    result = invoke("plan", "check", FILES / "markup_names.yaml")
    assert result.exit_code == 0, result.output
    assert "[/x]: [transport] [blue donut]" in result.stdout
    assert "[red]A2[/red] after [/x]" in result.stdout
    assert "[/x] -> [red]A2[/red]" in result.stdout


def test_debug_shows_the_traceback():
    result = invoke("--debug", "plan", "check", FILES / "alias_bomb.yaml")
    assert result.exit_code == 1 and type(result.exception).__name__ == "PlanError"
    result = invoke("plan", "check", FILES / "alias_bomb.yaml", env={"INTENTIO_DEBUG": "1"})
    assert type(result.exception).__name__ == "PlanError"


def test_memory_limit_is_checked_at_compile_time_and_overridable(tmp_path):
    field = FILES / "cedar_large_field.json"
    limited = {"INTENTIO_MEMORY_LIMIT": "1M"}  # running a 100 x 100 field needs about 1.3 MB
    result = invoke("dft", "run", field, "--steps", "1", "--out", tmp_path / "a", env=limited)
    message = assert_user_error(result, 1, "'large' (100, 100)", "1.3 MB", "1.0 MB")
    assert "INTENTIO_MEMORY_LIMIT" in message
    assert not (tmp_path / "a").exists()
    result = invoke("dft", "run", field, "--steps", "1", "--out", tmp_path / "b")
    assert result.exit_code == 0 and (tmp_path / "b" / "recording.h5").exists()


# -- options -------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["dft", "run", WORKING_MEMORY, "--steps", "-1"], ["--steps", "equal to 1"]),
        (["dft", "run", WORKING_MEMORY, "--steps", "0", "--plot"], ["--steps"]),
        (["dft", "run", WORKING_MEMORY, "--steps", "5", "--seed", "-1"], ["--seed"]),
        (["dft", "run", WORKING_MEMORY, "--steps", "5", "--interval", "nan"], ["--interval"]),
        (["dft", "demo", "--duration", "-100"], ["--duration", "> 0"]),
        (["dft", "demo", "--duration", "nan"], ["--duration", "not a finite"]),
        (["dft", "demo", "--duration", "inf"], ["--duration", "not a finite"]),
        (["dft", "demo", "--seed", "-1"], ["--seed"]),
        (["plan", "rehearse", FIG1_PLAN, "--seeds", "0"], ["--seeds"]),
        (["plan", "rehearse", FIG1_PLAN, "--seeds", "-3"], ["--seeds"]),
        (["plan", "rehearse", FIG1_PLAN, "--time-limit", "-5"], ["--time-limit", ">= 0"]),
        (["plan", "rehearse", FIG1_PLAN, "--backend", "foo"], ["--backend", "'foo'"]),
        (["plan", "check", FIG1_PLAN, "--max-actions", "0"], ["--max-actions"]),
        (["world", "demo", "scene.yaml", "--seed", "-1"], ["--seed"]),
        (["dft", "rnu"], ["No such command", "run"]),
    ],
)
def test_bad_option_is_a_usage_error(args, words):
    result = invoke(*args)
    message = assert_user_error(result, 2, *words)
    assert "--help" in message


def test_unusable_out_is_refused_before_any_work(tmp_path):
    plain = tmp_path / "plain.txt"
    plain.write_text("not a directory")
    assert_user_error(invoke("dft", "demo", "--out", tmp_path), 1, "is a directory", ".png")
    assert_user_error(invoke("dft", "demo", "--out", plain), 1, "must end in .png")
    assert_user_error(
        invoke("dft", "demo", "--out", plain / "x.png"), 1, "plain.txt is not a directory"
    )
    assert_user_error(
        invoke("world", "show", FILES / "scene_is_a_list.yaml", "--out", tmp_path / "a.jpg"),
        1,
        "must end in .png",
    )
    result = invoke("dft", "run", WORKING_MEMORY, "--steps", "200000", "--out", plain / "run")
    assert_user_error(result, 1, "plain.txt is not a directory")
    if Path("/proc/self").is_dir():  # a file system nobody can write to, not even root
        result = invoke("dft", "run", WORKING_MEMORY, "--steps", "200000", "--out", "/proc/x")
        assert_user_error(result, 1, "/proc is not writable")
    result = invoke("dft", "run", WORKING_MEMORY, "--steps", "5", "--out", plain)
    assert_user_error(result, 1, "is a file")
    assert plain.read_text() == "not a directory"
