"""What happened in a run, as timed events read off the dynamics (observation only).

A :class:`Probe` watches one element's output and reports the moments a node (or a labelled
index of a node array) crosses threshold; an :class:`EventLog` collects them with free-form
details and writes ``events.jsonl`` atomically. Nothing here feeds back into the architecture:
probes read, they never decide.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from intentio.atomic import atomic_path
from intentio.dft import Architecture

ON = 0.5  # output above which a node counts as on (AbsSigmoid/logistic outputs are 0..1)


@dataclass(frozen=True)
class Event:
    """One thing that happened: when (ms), what kind, and details (JSON-serialisable)."""

    time_ms: float
    kind: str
    detail: dict = field(default_factory=dict)

    def as_json(self) -> dict:
        """The line written to ``events.jsonl``."""
        return {"time_ms": round(self.time_ms, 3), "event": self.kind, **self.detail}


@dataclass
class EventLog:
    """Events in the order they were observed."""

    events: list[Event] = field(default_factory=list)

    def add(self, time_ms: float, kind: str, **detail) -> Event:
        """Record an event; returns it."""
        event = Event(float(time_ms), kind, detail)
        self.events.append(event)
        return event

    def of_kind(self, kind: str) -> list[Event]:
        """The events of one kind, in order."""
        return [e for e in self.events if e.kind == kind]

    def write(self, path: str | os.PathLike) -> Path:
        """Write one JSON object per line, atomically."""
        with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8") as out:
            for event in self.events:
                out.write(json.dumps(event.as_json()) + "\n")
        return Path(path)


def read_events(path: str | os.PathLike) -> list[dict]:
    """The events of an ``events.jsonl`` file."""
    with open(path, encoding="utf-8") as source:
        return [json.loads(line) for line in source if line.strip()]


@dataclass
class Probe:
    """Reports rising (and optionally falling) threshold crossings of an element's output.

    ``reduce`` turns the output into one value per label (default: the output itself, flattened;
    e.g. ``lambda out: out.max(axis=0)`` for "any concept of action a"); ``labels`` name the
    values (a single label for a node)."""

    kind: str
    element: str
    labels: Sequence[str]
    reduce: Callable[[np.ndarray], np.ndarray] | None = None
    falling_kind: str | None = None  # also report when a value drops below threshold
    threshold: float = ON
    _state: np.ndarray | None = None

    def check(self, arch: Architecture, log: EventLog, **detail) -> list[Event]:
        """Compare with the previous check; log and return the crossings."""
        output = np.asarray(arch[self.element].output, dtype=float)
        values = np.atleast_1d(self.reduce(output) if self.reduce else output.ravel())
        if len(values) != len(self.labels):
            raise ValueError(
                f"probe '{self.kind}' on '{self.element}': {len(values)} values for "
                f"{len(self.labels)} labels"
            )
        on = values > self.threshold
        before = np.zeros_like(on) if self._state is None else self._state
        self._state = on
        events = [
            log.add(arch.time, self.kind, name=self.labels[i], **detail)
            for i in np.flatnonzero(on & ~before)
        ]
        if self.falling_kind:
            events += [
                log.add(arch.time, self.falling_kind, name=self.labels[i], **detail)
                for i in np.flatnonzero(before & ~on)
            ]
        return events
