"""What differs between two architectures read from cedar files: used to check that
``load_cedar(save_cedar(load_cedar(f)))`` is the architecture ``load_cedar(f)`` gave."""

from __future__ import annotations

from collections import Counter
from typing import Any

import numpy as np

from ..architecture import Architecture
from .format import Obj
from .values import encode


def _plain(value: Any) -> Any:
    """``value`` as comparable plain data: arrays as lists, -0.0 as 0.0 (the same number to
    every sum), parametrised objects as their type and parameters."""
    if hasattr(value, "parameter_values"):
        return (type(value).__name__, _plain(value.parameter_values()))
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, (float, np.floating)):
        return float(value) + 0.0
    return value


def _element_facts(arch: Architecture) -> dict[str, tuple[str, str]]:
    facts = {}
    for e in arch:
        try:
            described = e.describe()
        except Exception as exc:  # a shape that cannot be resolved still has to compare equal
            described = {"type": type(e).__name__, "shape": f"unresolved: {exc}"}
            described["parameters"] = repr(e.parameter_values())
        facts[e.name] = (described["type"], repr(_plain(described)))
    return facts


def _connection_facts(arch: Architecture) -> Counter:
    return Counter(
        (c.source.name, c.target.name, c.slot, c.read, repr(_plain(c.couplings)))
        for c in arch.connections
    )


def _original_steps(arch: Architecture) -> dict[str, Any]:
    """The unsupported steps kept for writing back: type, parameters (but the name, which a
    flat file qualifies with the group) and what feeds them."""
    originals = arch.metadata.get("cedar_steps") or {}
    return {
        name: (
            info["type"],
            encode(Obj([(k, v) for k, v in info["params"].items() if k != "name"])),
            sorted(
                (i["source"], i["slot"], i["read"], repr(_plain(i["couplings"])))
                for i in info["inputs"]
            ),
            sorted(info["outputs"].items()),
        )
        for name, info in originals.items()
    }


def differences(first: Architecture, second: Architecture, limit: int = 10) -> list[str]:
    """Up to ``limit`` sentences naming what differs: elements (names, types, shapes,
    parameters), connections (source, target, slot, read and couplings with their
    parameters, as a multiset), dt, and the unsupported steps kept for writing back.
    Empty when the two are the same architecture."""
    found: list[str] = []
    if first.dt != second.dt:
        found.append(f"dt {first.dt} != {second.dt}")
    a, b = _element_facts(first), _element_facts(second)
    found += [f"element '{n}' ({a[n][0]}) is missing" for n in a if n not in b]
    found += [f"element '{n}' ({b[n][0]}) is new" for n in b if n not in a]
    found += [f"element '{n}': {a[n][1]} != {b[n][1]}" for n in a if n in b and a[n] != b[n]]
    ca, cb = _connection_facts(first), _connection_facts(second)
    found += [f"connection {c} is missing" for c in sorted((ca - cb).elements())]
    found += [f"connection {c} is new" for c in sorted((cb - ca).elements())]
    oa, ob = _original_steps(first), _original_steps(second)
    found += [f"unsupported step '{n}' is missing" for n in oa if n not in ob]
    found += [f"unsupported step '{n}' is new" for n in ob if n not in oa]
    found += [f"unsupported step '{n}' differs" for n in oa if n in ob and oa[n] != ob[n]]
    return found[:limit]
