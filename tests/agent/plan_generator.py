"""Random valid plans of given shapes, for property tests."""

from __future__ import annotations

import random

from intentio.plans import COLOURS, SHAPES, Plan, parse_plan_text


def random_plan(rng: random.Random, kind: str) -> Plan:
    """A plan of ``kind``: 'branches' (3), 'chain' (5), 'diamond' (a join), 'dag' (random)."""
    objects = {
        f"O{i + 1}": [rng.choice(COLOURS), rng.choice(SHAPES)] for i in range(rng.randint(4, 6))
    }
    if kind == "branches":
        actions = [
            (f"B{b}S{k}", [f"B{b}S{k - 1}"] if k else [])
            for b in range(3)
            for k in range(rng.randint(1, 2))
        ]
    elif kind == "chain":
        actions = [(f"C{k}", [f"C{k - 1}"] if k else []) for k in range(5)]
    elif kind == "diamond":
        actions = [("A", []), ("B", ["A"]), ("C", ["A"]), ("D", ["B", "C"])]
        if rng.random() < 0.5:
            actions.append(("E", []))
    else:
        actions = []
        for k in range(rng.randint(3, 6)):
            actions.append((f"R{k}", [f"R{j}" for j in range(k) if rng.random() < 0.35]))
    lines = ["objects:"] + [f"  {o}: [{', '.join(c)}]" for o, c in objects.items()]
    lines.append("actions:")
    names = list(objects)
    for name, after in actions:
        target, reference = rng.sample(names, 2)
        relation = rng.choice(["on_top_of", "left_of", "right_of", "on_top_of", "next_to"])
        tail = f", after: [{', '.join(after)}]" if after else ""
        lines.append(
            f"  {name}: {{action: transport, target: {target}, "
            f"reference: {{{relation}: {reference}}}{tail}}}"
        )
    return parse_plan_text("\n".join(lines), source=f"<random {kind}>")
