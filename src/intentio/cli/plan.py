"""`intentio plan ...`: check and rehearse plan files."""

from __future__ import annotations

from pathlib import Path

import typer

from .apps import console, plan_app
from .common import fail


def _load_plan(path: Path, max_actions: int, max_objects: int):
    from intentio.plans import PlanError, load_plan

    try:
        return load_plan(path, max_actions=max_actions, max_objects=max_objects)
    except PlanError as exc:
        fail(str(exc))


MAX_ACTIONS = typer.Option(8, "--max-actions", help="Action indices of the structure.")
MAX_OBJECTS = typer.Option(12, "--max-objects", help="Object indices of the structure.")


@plan_app.command("check")
def plan_check(
    plan_file: Path = typer.Argument(..., help="A plan (.yaml)."),
    max_actions: int = MAX_ACTIONS,
    max_objects: int = MAX_OBJECTS,
) -> None:
    """Validate a plan; print its phrases, its partial order and how many orders it allows."""
    plan = _load_plan(plan_file, max_actions, max_objects)
    console.print(
        f"{plan_file}: valid plan, {len(plan.actions)} actions, {len(plan.objects)} object indices"
    )
    for name in plan.actions:
        console.print(f"  {name}: {plan.phrase(name)}", highlight=False, markup=False)
    console.print("partial order:")
    for name, spec in plan.actions.items():
        after = ", ".join(spec.after) if spec.after else "start"
        console.print(f"  {name} after {after}")
    count = plan.count_orders()
    console.print(f"orders allowed: {count}")
    if count <= 24:
        for order in plan.orders():
            console.print("  " + " -> ".join(order))


@plan_app.command("rehearse")
def plan_rehearse(
    plan_file: Path = typer.Argument(..., help="A plan (.yaml)."),
    seeds: int = typer.Option(10, help="Seeds 0..N-1 to run."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
    backend: str = typer.Option("auto", help="numpy, numba or auto."),
    time_limit: float = typer.Option(
        0.0, help="Simulated ms before a run counts as incomplete (0: 3 s + 4 s per action)."
    ),
    max_actions: int = MAX_ACTIONS,
    max_objects: int = MAX_OBJECTS,
) -> None:
    """Mental simulation: the conceptual structure alone, with neural stand-ins for
    perception and motor, performs the plan once per seed."""
    import json

    from intentio.agent.parameters import ConceptParameters
    from intentio.agent.rehearsal import rehearse
    from intentio.dft.numba_stepper import numba_available

    plan = _load_plan(plan_file, max_actions, max_objects)
    if backend == "auto":
        backend = "numba" if numba_available() else "numpy"
    parameters = ConceptParameters(max_actions=max_actions, max_objects=max_objects)
    results = [
        rehearse(plan, seed, parameters, backend=backend, time_limit_ms=time_limit or None)
        for seed in range(seeds)
    ]
    if as_json:
        print(json.dumps([r.as_json() for r in results], indent=1))
        return
    console.print(
        "mental simulation (conceptual structure with stand-ins for perception and motor)"
    )
    for r in results:
        status = (
            "complete"
            if r.complete
            else (
                f"INCOMPLETE (active: {', '.join(r.active_at_end) or 'none'}; searched: "
                f"{', '.join(r.searched_at_end) or 'none'})"
            )
        )
        console.print(
            f"  seed {r.seed}: {' -> '.join(r.order) or '-'}  {status}  "
            f"{r.sim_time_ms / 1000:.2f} s",
            highlight=False,
        )
    complete = sum(r.complete for r in results)
    console.print(f"{complete}/{len(results)} complete")
