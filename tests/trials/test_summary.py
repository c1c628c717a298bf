"""summary.md and trials.csv from synthetic rows: the interval, orders, times, failures."""

from __future__ import annotations

import csv
import io
import math

import pytest

from intentio.trials import csv_text, success_rate, summary_markdown, write_summary

CONFIG = {"plan": "examples/fig1/plan.yaml", "scene": "examples/fig1/scene.yaml",
          "max_time_s": 240.0, "perturb": False, "jitter_cm": None}  # fmt: skip


def wilson(k: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """The Wilson score interval by its formula (Wilson 1927), to check the library call."""
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return centre - half, centre + half


@pytest.mark.parametrize("k, n", [(19, 20), (18, 20), (0, 4), (20, 20), (7, 13)])
def test_success_rate_is_the_95_percent_wilson_interval(k, n):
    rate = success_rate(k, n)
    low, high = wilson(k, n)
    assert rate.value == pytest.approx(k / n)
    assert (rate.low, rate.high) == (pytest.approx(low, abs=1e-9), pytest.approx(high, abs=1e-9))


def test_19_of_20_is_not_yet_evidence_of_95_percent():
    assert success_rate(19, 20).low == pytest.approx(0.7639, abs=1e-4)


def row(seed, layout, success, order, stage=None, status="done", message=""):
    run = f"{'scene' if layout == 0 else f'layout{layout:02d}'}-seed{seed}"
    return {
        "key": f"k{seed}-{layout}", "run": run, "seed": seed, "layout": layout,
        "run_dir": f"runs/{run}", "status": status, "success": success,
        "ended": "crash" if status == "crash" else ("complete" if success else "stall"),
        "order": order,
        "actions": {a: {"start_s": 1.0, "end_s": 1.0 + 10 * (i + 1) + seed,
                        "duration_s": 10.0 * (i + 1) + seed, "satisfied": True}
                    for i, a in enumerate(order)},
        "failure_stage": stage, "failure_action": None, "failure_message": message,
        "sim_time_s": 40.0, "wall_time_s": 90.0, "perturbation": None,
        "error": "Traceback\nRuntimeError: boom" if status == "crash" else None,
    }  # fmt: skip


ROWS = [
    row(0, 0, True, ["A1", "A2", "A3", "A4"]),
    row(1, 0, True, ["A3", "A4", "A1", "A2"]),
    row(2, 0, True, ["A1", "A2", "A3", "A4"]),
    row(0, 1, False, ["A3"], "relation", message="no progress for 30 s: action A4, relation"),
    row(1, 1, False, [], "grasp", message="no progress for 30 s: action A1, grasp (grab.close)"),
    row(2, 1, False, [], "crash", status="crash", message="RuntimeError: boom"),
]


def test_summary_counts_orders_and_groups_failures_by_stage(tmp_path):
    write_summary(tmp_path, ROWS, CONFIG, "this invocation: 6 runs")
    text = (tmp_path / "summary.md").read_text()
    low, high = wilson(3, 6)
    assert f"| all | 6 | 3 | 50.0 % | {100 * low:.1f} – {100 * high:.1f} % |" in text
    assert "| scene file | 3 | 3 | 100.0 % |" in text
    assert "| random layouts | 3 | 0 | 0.0 % |" in text
    assert "| A1 A2 A3 A4 | 2 | 33 % | 2 |" in text
    assert "| A3 A4 A1 A2 | 1 | 17 % | 1 |" in text
    assert "| (none completed) | 2 | 33 % | 0 |" in text
    assert "### relation (1)\n\n- [layout01-seed0](runs/layout01-seed0/report.md) (stall)" in text
    assert "### grasp (1)\n\n- [layout01-seed1](runs/layout01-seed1/report.md)" in text
    assert "### crash (1)\n\n- layout01-seed2 (crash): RuntimeError: boom" in text
    assert text.index("### grasp") < text.index("### relation") < text.index("### crash")
    # A1 completed in 3 runs: 10 s (seed 0, first), 31 s (seed 1, third), 12 s (seed 2, first)
    assert "| A1 | 3 | 12.0 | 10.0 | 31.0 |" in text
    assert "| A3 | 4 | 20.5 | 10.0 | 32.0 |" in text
    assert (tmp_path / "figures" / "action_times.png").stat().st_size > 1000
    assert "![time per action](figures/action_times.png)" in text


def test_csv_has_one_row_per_run_with_the_action_times():
    table = list(csv.DictReader(io.StringIO(csv_text(ROWS))))
    assert len(table) == len(ROWS)
    assert table[1]["order"] == "A3 A4 A1 A2" and table[1]["A1_duration_s"] == "31.0"
    assert table[5]["status"] == "crash" and table[5]["error"] == "RuntimeError: boom"
    assert table[4]["A1_start_s"] == ""


def test_a_summary_without_completed_actions_has_no_figure(tmp_path):
    rows = [row(0, 0, False, [], "search", message="time limit")]
    write_summary(tmp_path, rows, CONFIG)
    text = (tmp_path / "summary.md").read_text()
    assert not (tmp_path / "figures" / "action_times.png").exists()
    assert "| A1 |" not in text and "### search (1)" in text
    assert summary_markdown(rows, CONFIG, figure=False) == text
