"""Plan files: the Figure-1 plan, and every validation error with file, line, key and choices."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from intentio.cli import app
from intentio.plans import PlanError, load_plan, parse_plan_text

FIG1 = Path(__file__).resolve().parents[2] / "examples" / "fig1" / "plan.yaml"
HEAD = "objects:\n  O1: [blue, donut]\n  O2: [green, plate]\nactions:\n"


def test_fig1_plan_phrases_and_order():
    plan = load_plan(FIG1)
    assert plan.phrase("A1") == "[transport] [blue donut] [on top of green plate]"
    assert plan.phrase("A4") == "[transport] [yellow banana] [right of green plate]"
    assert plan.first_actions() == ("A1", "A3") and plan.last_actions() == ("A2", "A4")
    assert plan.count_orders() == 6 and len(list(plan.orders())) == 6
    assert plan.is_linear_extension(["A3", "A1", "A4", "A2"])
    assert not plan.is_linear_extension(["A2", "A1", "A3", "A4"])
    # relational references are object indices of their own, anchored at their object
    assert plan.objects["left_of:O2"].anchor == "O2" and plan.actions["A1"].reference == "O2"


def error(text: str, **kwargs) -> PlanError:
    with pytest.raises(PlanError) as info:
        parse_plan_text(text, source="plan.yaml", **kwargs)
    return info.value


@pytest.mark.parametrize(
    "text,line,key,words",
    [
        (
            HEAD + "  A1: {action: transport, target: O9, reference: {on_top_of: O2}}\n",
            5,
            "actions.A1.target",
            ["unknown object 'O9'", "O1, O2"],
        ),
        (
            "objects:\n  O1: [blue, doughnut]\nactions:\n  A1: {action: transport, target: O1}\n",
            2,
            "objects.O1",
            ["unknown concept 'doughnut'", "donut", "blue"],
        ),
        (
            HEAD + "  A1: {action: transport, target: O1, reference: {under: O2}}\n",
            5,
            "actions.A1.reference",
            ["unknown relation 'under'", "left_of"],
        ),
        (
            HEAD + "  A1: {action: transport, target: O1, reference: O2}\n",
            5,
            "actions.A1.reference",
            ["one relation and one object", "on_top_of"],
        ),
        (
            HEAD + "  A1: {action: transport, target: O1}\n",
            5,
            "actions.A1.reference",
            ["needs a reference"],
        ),
        (
            HEAD + "  A1: {action: juggle, target: O1, reference: {on_top_of: O2}}\n",
            5,
            "actions.A1.action",
            ["unknown action concept 'juggle'", "transport"],
        ),
        (
            HEAD
            + "  A1: {action: transport, target: O1, reference: {on_top_of: O2}, after: [A7]}\n",
            5,
            "actions.A1.after",
            ["unknown action 'A7'"],
        ),
        (
            HEAD
            + "  A1: {action: transport, target: O1, reference: {on_top_of: O2}, colour: red}\n",
            5,
            "actions.A1.colour",
            ["unknown key"],
        ),
        (
            HEAD + "  A1: {action: transport, target: O1, reference: {on_top_of: O1}}\n",
            5,
            "actions.A1.reference",
            ["its own reference"],
        ),
        ("objects:\n  O1: [blue, red]\nactions: {}\n", 2, "objects.O1", ["one colour"]),
    ],
)
def test_each_error_names_line_key_and_choices(text, line, key, words):
    e = error(text)
    assert (e.line, e.key) == (line, key), str(e)
    assert str(e).startswith(f"plan.yaml:{line}: {key}: ")
    for w in words:
        assert w in str(e)


def test_cycle_is_printed():
    text = HEAD + (
        "  A1: {action: transport, target: O1, reference: {on_top_of: O2}, after: [A3]}\n"
        "  A2: {action: transport, target: O2, reference: {on_top_of: O1}, after: [A1]}\n"
        "  A3: {action: transport, target: O1, reference: {left_of: O2}, after: [A2]}\n"
    )
    e = error(text)
    assert "form a cycle" in str(e)
    assert (
        "A1 -> A2 -> A3 -> A1" in str(e)
        or "A3 -> A1 -> A2 -> A3" in str(e)
        or "A2 -> A3 -> A1 -> A2" in str(e)
    )


def test_duplicate_names():
    e = error("objects:\n  O1: [blue]\n  O1: [red]\nactions: {}\n")
    assert e.line == 3 and "defined twice" in str(e)
    e = error(
        HEAD + "  A1: {action: transport, target: O1, reference: {on_top_of: O2}}\n"
        "  A1: {action: transport, target: O2, reference: {on_top_of: O1}}\n"
    )
    assert e.line == 6 and e.key == "actions.A1"


def test_capacity_says_how_to_raise_it():
    text = HEAD + "".join(
        f"  A{i}: {{action: transport, target: O1, reference: {{on_top_of: O2}}}}\n"
        for i in range(3)
    )
    e = error(text, max_actions=2)
    assert "holds 2" in str(e) and "--max-actions 3" in str(e)
    e = error(
        HEAD + "  A1: {action: transport, target: O1, reference: {left_of: O2}}\n", max_objects=2
    )
    assert "3 object indices" in str(e) and "--max-objects 3" in str(e)


def test_bad_yaml_and_missing_file(tmp_path):
    e = error("objects: [unclosed\n")
    assert "not valid YAML" in str(e)
    with pytest.raises(PlanError, match="cannot read"):
        load_plan(tmp_path / "nope.yaml")
    assert "is required" in str(error("objects: {O1: [blue]}\n"))


runner = CliRunner()


def test_cli_check_valid_and_invalid(tmp_path):
    result = runner.invoke(app, ["plan", "check", str(FIG1)])
    assert result.exit_code == 0
    assert "[transport] [blue donut] [on top of green plate]" in result.output
    assert "A2 after A1" in result.output and "orders allowed: 6" in result.output
    bad = tmp_path / "bad.yaml"
    bad.write_text(HEAD + "  A1: {action: transport, target: O9, reference: {on_top_of: O2}}\n")
    result = runner.invoke(app, ["plan", "check", str(bad)])
    assert result.exit_code == 1 and "unknown object 'O9'" in result.output


def test_cli_rehearse_json():
    import json

    result = runner.invoke(app, ["plan", "rehearse", str(FIG1), "--seeds", "2", "--json"])
    assert result.exit_code == 0, result.output
    records = json.loads(result.stdout)
    assert [r["seed"] for r in records] == [0, 1]
    for r in records:
        assert r["complete"] and sorted(r["order"]) == ["A1", "A2", "A3", "A4"]
        assert r["sim_time_ms"] > 1000
    result = runner.invoke(app, ["plan", "rehearse", str(FIG1), "--seeds", "1"])
    assert "mental simulation" in result.output and "1/1 complete" in result.output


def test_cli_rehearse_reports_an_incomplete_run():
    import json

    result = runner.invoke(
        app, ["plan", "rehearse", str(FIG1), "--seeds", "1", "--json", "--time-limit", "500"]
    )
    assert result.exit_code == 1, result.output  # an incomplete run is a failure
    (record,) = json.loads(result.stdout)
    assert not record["complete"] and record["order"] == []
    assert len(record["active_actions"]) == 1 and record["active_actions"][0] in ("A1", "A3")
    assert len(record["searched_objects"]) == 1, result.output
