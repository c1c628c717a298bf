"""Other plans on other tables, performed by the same agent with the same parameters (slow)."""

from __future__ import annotations

from pathlib import Path

import pytest

from intentio.plans import load_plan

ROOT = Path(__file__).resolve().parents[2]


def _perform(name: str, seed: int = 0):
    from intentio.agent.run import run_plan

    folder = ROOT / "examples" / name
    result = run_plan(folder / "plan.yaml", folder / "scene.yaml", seed=seed, max_time_s=200.0)
    return load_plan(folder / "plan.yaml"), result


@pytest.mark.slow
@pytest.mark.parametrize("name", ["chain", "join", "reuse"])
def test_plan_succeeds_in_an_order_it_allows(name):
    plan, result = _perform(name)
    assert result.success, (name, result.order, result.stall)
    assert sorted(result.order) == sorted(plan.actions)
    assert plan.is_linear_extension(result.order)
    assert all(record.satisfied for record in result.actions.values())
