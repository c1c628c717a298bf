"""Plans that used to hang or overflow the stack: wide plans (n! orders), long chains, and
rehearsals interrupted by Ctrl-C."""

from __future__ import annotations

import itertools
import random
from pathlib import Path

from typer.testing import CliRunner

from intentio.cli import app
from intentio.plans import parse_plan_text
from intentio.plans.models import ORDER_COUNT_LIMIT

FIG1_PLAN = Path(__file__).resolve().parents[2] / "examples" / "fig1" / "plan.yaml"
HEAD = "objects: {O1: [blue, donut], O2: [green, plate]}\nactions:\n"
runner = CliRunner()


def plan_text(after: dict[str, list[str]]) -> str:
    lines = [
        f"  {a}: {{action: transport, target: O1, reference: {{on_top_of: O2}}, "
        f"after: [{', '.join(p)}]}}\n"
        for a, p in after.items()
    ]
    return HEAD + "".join(lines)


def test_order_count_matches_brute_force_on_random_small_plans():
    rng = random.Random(12)
    for _ in range(60):
        names = [f"A{i}" for i in range(rng.randint(1, 6))]
        after = {a: [b for b in names[:i] if rng.random() < 0.35] for i, a in enumerate(names)}
        plan = parse_plan_text(plan_text(after), max_actions=8)
        truth = sum(plan.is_linear_extension(list(o)) for o in itertools.permutations(names))
        assert plan.count_orders() == truth
        assert plan.count_orders(limit=2) == min(truth, 3)
        orders = list(plan.orders(limit=10_000))
        assert len({tuple(o) for o in orders}) == truth
        assert all(plan.is_linear_extension(o) for o in orders)


def test_fifty_independent_actions_are_counted_with_a_bound(tmp_path):
    path = tmp_path / "wide.yaml"
    path.write_text(plan_text({f"A{i}": [] for i in range(50)}))
    result = runner.invoke(app, ["plan", "check", str(path), "--max-actions", "50"])
    assert result.exit_code == 0, result.output
    assert f"orders allowed: more than {ORDER_COUNT_LIMIT:,}; a sample:" in result.stdout
    sample = [line for line in result.stdout.splitlines() if line.startswith("  A0 -> ")]
    assert len(sample) == 5 and all(line.count(" -> ") == 49 for line in sample)


def test_a_chain_of_1500_actions_needs_no_recursion():
    chain = {f"A{i}": ([f"A{i - 1}"] if i else []) for i in range(1500)}
    plan = parse_plan_text(plan_text(chain), max_actions=1500)
    assert plan.count_orders() == 1
    (order,) = plan.orders()
    assert order[:3] == ["A0", "A1", "A2"] and len(order) == 1500
    cyclic = {**chain, "A0": ["A1499"]}
    try:
        parse_plan_text(plan_text(cyclic), max_actions=1500)
    except ValueError as exc:
        assert "form a cycle" in str(exc) and "A1499 -> A0" in str(exc)
    else:  # pragma: no cover
        raise AssertionError("cycle not found")


def test_rehearse_reports_each_seed_and_keeps_them_on_ctrl_c(monkeypatch):
    import json

    from intentio.agent import rehearsal

    real = rehearsal.rehearse
    calls = []

    def interrupted_at_second_seed(*args, **kwargs):
        calls.append(args[1])
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(rehearsal, "rehearse", interrupted_at_second_seed)
    args = ["plan", "rehearse", str(FIG1_PLAN), "--seeds", "5", "--json", "--time-limit", "300"]
    result = runner.invoke(app, args)
    assert result.exit_code == 130, result.output
    assert [r["seed"] for r in json.loads(result.stdout)] == [0]  # the finished seed is kept
    assert "seed 0 (1/5)" in result.stderr and "seed 1 (2/5)" in result.stderr
    assert "after 1 of 5 seeds" in result.stderr
