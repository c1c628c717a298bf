"""`intentio plan ...`: check and rehearse plan files."""

from __future__ import annotations

from pathlib import Path

import typer

from .apps import console, err_console, plan_app
from .common import INTERRUPTED, finite, one_of

SHOW_ALL_ORDERS = 24  # up to this many orders are all printed; beyond it, a sample
ORDER_SAMPLE = 5


def _load_plan(path: Path, max_actions: int, max_objects: int):
    from intentio.plans import load_plan

    return load_plan(path, max_actions=max_actions, max_objects=max_objects)


MAX_ACTIONS = typer.Option(8, "--max-actions", min=1, help="Action indices of the structure.")
MAX_OBJECTS = typer.Option(12, "--max-objects", min=1, help="Object indices of the structure.")


@plan_app.command("check")
def plan_check(
    plan_file: Path = typer.Argument(..., help="A plan (.yaml)."),
    max_actions: int = MAX_ACTIONS,
    max_objects: int = MAX_OBJECTS,
) -> None:
    """Validate a plan; print its phrases, its partial order and how many orders it allows."""
    from intentio.plans.models import ORDER_COUNT_LIMIT

    plan = _load_plan(plan_file, max_actions, max_objects)
    console.print(
        f"{plan_file}: valid plan, {len(plan.actions)} actions, {len(plan.objects)} object indices"
    )
    for name in plan.actions:
        console.print(f"  {name}: {plan.phrase(name)}")
    console.print("partial order:")
    for name, spec in plan.actions.items():
        after = ", ".join(spec.after) if spec.after else "start"
        console.print(f"  {name} after {after}")
    count = plan.count_orders()
    if count > ORDER_COUNT_LIMIT:
        console.print(f"orders allowed: more than {ORDER_COUNT_LIMIT:,}; a sample:")
    elif count > SHOW_ALL_ORDERS:
        console.print(f"orders allowed: {count}; a sample:")
    else:
        console.print(f"orders allowed: {count}")
    shown = count if count <= SHOW_ALL_ORDERS else ORDER_SAMPLE
    for order in plan.orders(limit=shown):
        console.print("  " + " -> ".join(order))


@plan_app.command("rehearse")
def plan_rehearse(
    plan_file: Path = typer.Argument(..., help="A plan (.yaml)."),
    seeds: int = typer.Option(10, min=1, help="Seeds 0..N-1 to run."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
    backend: str = typer.Option(
        "auto", callback=one_of("auto", "numpy", "numba"), help="numpy, numba or auto."
    ),
    time_limit: float = typer.Option(
        0.0,
        callback=finite(0.0),
        help="Simulated ms before a run counts as incomplete (0: 3 s + 4 s per action).",
    ),
    max_actions: int = MAX_ACTIONS,
    max_objects: int = MAX_OBJECTS,
) -> None:
    """Mental simulation: the conceptual structure alone, with neural stand-ins for
    perception and motor, performs the plan once per seed.

    Each seed is reported as soon as it is done (progress on stderr with --json); Ctrl-C
    stops after the finished seeds are reported. Exit status 1 if a run is incomplete.
    """
    import json

    from intentio.agent.parameters import ConceptParameters
    from intentio.agent.rehearsal import rehearse
    from intentio.dft.numba_stepper import numba_available

    plan = _load_plan(plan_file, max_actions, max_objects)
    if backend == "auto":
        backend = "numba" if numba_available() else "numpy"
    parameters = ConceptParameters(max_actions=max_actions, max_objects=max_objects)
    if not as_json:
        console.print(
            "mental simulation (conceptual structure with stand-ins for perception and motor)"
        )
    results = []
    interrupted = False
    try:
        for seed in range(seeds):
            if as_json:
                err_console.print(f"seed {seed} ({seed + 1}/{seeds}) ...")
            r = rehearse(plan, seed, parameters, backend=backend, time_limit_ms=time_limit or None)
            results.append(r)
            if not as_json:
                console.print(_describe(r))
    except KeyboardInterrupt:
        interrupted = True
    if as_json:
        print(json.dumps([r.as_json() for r in results], indent=1))
    else:
        complete = sum(r.complete for r in results)
        console.print(f"{complete}/{len(results)} complete")
    if interrupted:
        err_console.print(
            f"interrupted (Ctrl-C) after {len(results)} of {seeds} seeds; the finished ones "
            "are reported above"
        )
        raise typer.Exit(code=INTERRUPTED)
    if not all(r.complete for r in results):
        raise typer.Exit(code=1)


def _describe(r) -> str:
    status = (
        "complete"
        if r.complete
        else (
            f"INCOMPLETE (active: {', '.join(r.active_at_end) or 'none'}; searched: "
            f"{', '.join(r.searched_at_end) or 'none'})"
        )
    )
    return f"  seed {r.seed}: {' -> '.join(r.order) or '-'}  {status}  {r.sim_time_ms / 1000:.2f} s"
