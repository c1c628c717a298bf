"""The conceptual structure holds a plan as attractors and sequences it by its own dynamics.

Perception and motor are played by the neural stand-ins of ``intentio.agent.rehearsal``: the
searched object index is "found" ~0.36 s after it is selected, and the motor CoS comes ~0.24 s
after the target and the reference of the active action were both found.
"""

from __future__ import annotations

import random
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from plan_generator import random_plan

from intentio.agent import ConceptParameters, build_conceptual_structure
from intentio.agent.concepts import PREFIX
from intentio.agent.rehearsal import Rehearsal, add_stand_ins, rehearsal_architecture, rehearse
from intentio.dft import Architecture
from intentio.plans import load_plan

FIG1 = load_plan(Path(__file__).resolve().parents[2] / "examples" / "fig1" / "plan.yaml")
PLAN_ARRAYS = ("AC", "AT", "AR", "OC", "DR")


def check_performance(plan, r: Rehearsal) -> list[str]:
    """Every property a performance must have; returns the violations."""
    problems = []
    if not r.complete:
        problems.append("not complete")
    if not plan.is_linear_extension(r.order):
        problems.append(f"order {r.order} is not a linear extension")
    if len(r.order) != len(set(r.order)):
        problems.append("an action completed twice")
    if r.max_simultaneous_actions != 1:
        problems.append(f"{r.max_simultaneous_actions} actions active at once")
    found: set[str] = set()  # objects whose place index memory holds, action by action
    for a in r.order:
        spec = plan.actions[a]
        expected = [spec.target, spec.reference]
        anchor = plan.objects[spec.reference].anchor if spec.reference else None
        if anchor is not None and anchor not in found:
            expected.append(anchor)  # an unknown anchor is searched when its location is asked
        if r.objects[a] != expected:
            problems.append(f"{a} selected {r.objects[a]}, expected {expected}")
        found.update(expected)
    for location, anchor in r.anchors.items():
        if plan.objects[location].anchor != anchor:
            problems.append(f"{location} read at {anchor}")
    if r.active_at_end:
        problems.append(f"still active at the end: {r.active_at_end}")
    return problems


def test_without_a_plan_nothing_is_ever_supra_threshold(fast_backend):
    arch = Architecture(dt=2.0, seed=0, backend=fast_backend)
    structure = build_conceptual_structure(arch)
    add_stand_ins(structure)
    for _ in range(60):
        arch.run(duration=50.0)
        for element in arch:
            if hasattr(element, "activation"):
                assert element.activation.max() < 0, (element.name, arch.time)


def test_a_plan_without_start_stays_sub_threshold(fast_backend):
    structure = rehearsal_architecture(FIG1, seed=1, backend=fast_backend)
    structure["start"].strength = 0.0
    arch = structure.architecture
    for _ in range(40):
        arch.run(duration=50.0)
        for name in PLAN_ARRAYS:
            assert structure[name].activation.max() < -1.0, (name, arch.time)
    # the bound nodes carry the plan at the memory level (about -2); unbound ones rest at -5
    ac = structure["AC"].activation[0]
    assert np.all(np.abs(ac[:4] + 2.0) < 0.5) and np.all(ac[4:] < -4.5)


@pytest.fixture(scope="module")
def fig1_runs(fast_backend):
    return [rehearse(FIG1, seed, backend=fast_backend) for seed in range(50)]


def test_fig1_orders_are_the_plans_and_both_branches_go_first(fig1_runs):
    orders = Counter(tuple(r.order) for r in fig1_runs)
    assert set(orders) <= {("A1", "A2", "A3", "A4"), ("A3", "A4", "A1", "A2")}, orders
    assert min(orders.values()) >= 10 and len(orders) == 2  # each branch first in >= 20 %
    for r in fig1_runs:
        assert r.order.index("A2") == r.order.index("A1") + 1  # A2 immediately follows A1
        assert r.order.index("A4") == r.order.index("A3") + 1


def test_fig1_every_performance_is_valid(fig1_runs):
    for r in fig1_runs:
        assert check_performance(FIG1, r) == [], r.seed
        assert r.anchors == {"left_of:O2": "O2", "right_of:O2": "O2"}  # O2 keeps its index


def test_random_plans_zero_violations(fast_backend):
    rng = random.Random(2024)
    violations = []
    for i in range(20):
        plan = random_plan(rng, ("branches", "chain", "diamond", "dag")[i % 4])
        for seed in range(10):
            r = rehearse(plan, seed, backend=fast_backend)
            violations += [f"{plan.source} seed {seed}: {p}" for p in check_performance(plan, r)]
    assert violations == []


def test_joins_wait_for_every_predecessor(fast_backend):
    rng = random.Random(7)
    plan = random_plan(rng, "diamond")
    for seed in range(5):
        r = rehearse(plan, seed, backend=fast_backend)
        assert r.complete and r.order.index("D") > max(r.order.index("B"), r.order.index("C"))


def test_active_action_binds_its_phrase_and_production_carries_its_concepts(fast_backend):
    structure = rehearsal_architecture(FIG1, seed=3, backend=fast_backend)
    arch, checked, since = structure.architecture, 0, {}
    while arch.time < 8000 and not structure.is_complete():
        arch.run(duration=20.0)
        active = structure.active_actions()
        assert len(active) <= 1
        if not active:
            continue
        a = active[0]
        if arch.time - since.setdefault(a, arch.time) < 100.0:
            continue  # the first 0.1 s: production nodes (tau 20 ms) are still rising
        spec, i = FIG1.actions[a], structure.action_index[a]
        at, ar = structure["AT"].activation, structure["AR"].activation
        target, reference = (
            structure.object_index[spec.target],
            structure.object_index[spec.reference],
        )
        if structure["AC"].activation[0, i] < 0.5 or structure["DONE"].activation[i + 1] > 0:
            continue  # igniting or being released: a transition
        assert at[i, target] > 0 and ar[i, reference] > 0
        assert (at > 0).sum() == 1 and (ar > 0).sum() == 1
        actions, concepts = structure.produced_concepts()
        assert actions == ["transport"]
        selected = structure.selected_objects()
        if len(selected) == 1 and structure["production.object"].activation.max() > 0.5:
            expected = set(FIG1.objects[selected[0]].concepts)
            assert set(concepts) == expected, (arch.time, selected, concepts)
            checked += 1
    assert structure.is_complete() and checked > 50


def test_capacity_is_a_parameter():
    params = ConceptParameters(max_actions=2, max_objects=8)
    structure = build_conceptual_structure(Architecture(dt=2.0), params)
    with pytest.raises(ValueError, match="holds 2 and 8"):
        structure.load_plan(FIG1)


def test_an_unknown_anchor_is_searched_first_and_is_not_a_role(fast_backend):
    from intentio.plans.io import parse_plan_text

    plan = parse_plan_text(
        "objects: {X: [red, cube], Y: [green, plate]}\n"
        "actions: {A1: {action: transport, target: X, reference: {right_of: Y}}}\n"
    )
    structure = rehearsal_architecture(plan, seed=0, backend=fast_backend)
    arch = structure.architecture
    y, location = structure.object_index["Y"], structure.object_index["right_of:Y"]
    a1 = structure.action_index["A1"]
    selected, matched_y = [], 0.0
    while arch.time < 6000 and not structure.is_complete():
        arch.run(duration=10.0)
        now = structure.selected_objects()
        if len(now) == 1 and (not selected or selected[-1] != now[0]):
            selected.append(now[0])  # transitions (two on for a tick) are skipped
        matched_y = max(matched_y, float(structure["MATCH"].output[a1, y]))
    assert structure.is_complete()
    assert selected == ["X", "right_of:Y", "Y", "right_of:Y"]
    assert structure["KNOWN"].output[y] > 0.5 and structure["KNOWN"].output[location] > 0.5
    assert matched_y < 0.5  # the anchor's match does not count as a found role
    assert structure["NEED"].output.max() < 0.5  # released once the anchor is known


def _fig1_with_a_blocked_place(fast_backend, dissatisfied: bool):
    """Figure 1, A3 first (seed 0), with A4's place "right of O2" found only once A1 is done
    (scripted: held below threshold in the search stand-in until then), and, if
    ``dissatisfied``, the dissatisfaction on after 1 s of searching for it in vain."""
    from intentio.dft import ExternalInput, StaticGain

    structure = rehearsal_architecture(FIG1, seed=0, backend=fast_backend)
    arch = structure.architecture
    no = structure.parameters.max_objects
    blocked = arch.add(ExternalInput("test.blocked", (no,)))
    arch.connect(blocked, "rehearsal.search")
    dissatisfaction = arch.add(ExternalInput("test.dissatisfaction", ()))
    arch.connect(dissatisfaction, PREFIX + "ACOD", StaticGain(structure.parameters.cod_gain))
    place = structure.object_index["right_of:O2"]
    searched_since, deferred, order = None, set(), []
    while arch.time < 30000 and not structure.is_complete():
        arch.run(duration=10.0)
        a1_done = "A1" in structure.done_actions()
        blocked.value = np.where(np.arange(no) == place, 0.0 if a1_done else -20.0, 0.0)
        searching = "right_of:O2" in structure.selected_objects()
        if searching and searched_since is None:
            searched_since = arch.time
        searched_since = searched_since if searching else None
        waited = searched_since is not None and arch.time - searched_since > 1000.0
        dissatisfaction.value = 1.0 if (dissatisfied and waited and not a1_done) else 0.0
        deferred.update(structure.deferred_actions())
        order += [a for a in structure.done_actions() if a not in order]
    return structure, deferred, order


def test_an_action_with_no_place_is_put_off_until_another_one_is_done(fast_backend):
    structure, deferred, order = _fig1_with_a_blocked_place(fast_backend, dissatisfied=True)
    assert structure.is_complete()
    assert deferred == {"A4"}
    assert order[0] == "A3" and order.index("A1") < order.index("A4")
    assert FIG1.is_linear_extension(order), order
    assert structure["DEFER"].output.max() < 0.5  # released by the next action's CoS
    assert structure.active_actions() == []


def test_without_the_dissatisfaction_the_action_waits_for_its_place_forever(fast_backend):
    structure, deferred, order = _fig1_with_a_blocked_place(fast_backend, dissatisfied=False)
    assert not structure.is_complete() and deferred == set()
    assert order == ["A3"] and structure.active_actions() == ["A4"]
