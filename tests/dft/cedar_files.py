"""Small cedar architecture files written from Python, with cedar's repeated step keys."""

from __future__ import annotations

import json
from pathlib import Path

FIELD = "cedar.dynamics.NeuralField"


def _encode(value) -> str:
    if isinstance(value, Pairs):
        return "{" + ", ".join(f"{json.dumps(k)}: {_encode(v)}" for k, v in value) + "}"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{json.dumps(k)}: {_encode(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list):
        return "[" + ", ".join(_encode(v) for v in value) + "]"
    return json.dumps(value)


class Pairs(list):
    """An object written with repeated keys: a list of (key, value)."""


def field(name: str, sizes=(10,), **params) -> tuple[str, dict]:
    """A NeuralField step (cedar defaults unless given; no noise so tests are exact)."""
    step = {
        "name": name,
        "dimensionality": str(len(sizes)),
        "sizes": [str(s) for s in sizes],
        "input noise gain": "0",
        "global inhibition": "0",
        "lateral kernels": "",
    }
    step.update({k.replace("_", " "): v for k, v in params.items()})
    return FIELD, step


def cedar_file(
    tmp_path: Path,
    steps: list[tuple[str, dict]],
    connections: list[tuple[str, str]] = (),
    name: str = "arch.json",
    **top,
) -> Path:
    """Write a cedar file with ``steps`` (type, params) and ``connections`` (source, target)."""
    document = Pairs([("steps", Pairs(steps))])
    document.append(
        ("connections", [{"source": s, "target": t} for s, t in connections]),
    )
    for key, value in top.items():
        document.append((key, value))
    path = tmp_path / name
    path.write_text(_encode(document), encoding="utf-8")
    return path


def trigger(**params) -> Pairs:
    """A triggers object with one LoopedTrigger."""
    return Pairs([("cedar.processing.LoopedTrigger", {"name": "t", **params})])
