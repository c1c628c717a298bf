"""Validated plans: objects described by concepts, actions as phrases, a partial order."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from functools import cache

from pydantic import BaseModel, ConfigDict


class RawAction(BaseModel):
    """An action entry as written in the file (checked for structure only)."""

    model_config = ConfigDict(extra="forbid")
    action: str
    target: str
    reference: dict[str, str] | str | None = None
    after: list[str] = []


class RawPlan(BaseModel):
    """A plan file's top level (checked for structure only)."""

    model_config = ConfigDict(extra="forbid")
    objects: dict[str, list[str]]
    actions: dict[str, RawAction]


@dataclass(frozen=True)
class ObjectSpec:
    """An object (colour and/or shape) or a relational location ("left of O2")."""

    name: str
    colour: str | None = None
    shape: str | None = None
    relation: str | None = None
    anchor: str | None = None  # the object a relational location is relative to

    @property
    def concepts(self) -> tuple[str, ...]:
        """The concepts bound to this object's index."""
        return tuple(c for c in (self.colour, self.shape, self.relation) if c)

    @property
    def is_location(self) -> bool:
        """True for a relational location rather than a physical object."""
        return self.relation is not None


@dataclass(frozen=True)
class ActionSpec:
    """One action phrase: concept, target object and reference (object or location)."""

    name: str
    concept: str
    target: str
    reference: str | None
    after: tuple[str, ...] = ()


@dataclass
class Plan:
    """A validated plan; ``objects`` includes the relational locations the actions use."""

    objects: dict[str, ObjectSpec]
    actions: dict[str, ActionSpec]
    source: str = "<plan>"
    _order_cache: dict = field(default_factory=dict, repr=False)

    # -- the partial order ------------------------------------------------------------------
    def predecessors(self, action: str) -> tuple[str, ...]:
        """Actions that must be completed before ``action``."""
        return self.actions[action].after

    def successors(self, action: str) -> tuple[str, ...]:
        """Actions that name ``action`` in their ``after`` list."""
        return tuple(a for a, spec in self.actions.items() if action in spec.after)

    def first_actions(self) -> tuple[str, ...]:
        """Actions that may start the plan."""
        return tuple(a for a, spec in self.actions.items() if not spec.after)

    def last_actions(self) -> tuple[str, ...]:
        """Actions no other action waits for (the ends of branches)."""
        return tuple(a for a in self.actions if not self.successors(a))

    def is_linear_extension(self, order: list[str]) -> bool:
        """True if ``order`` runs every action once and respects every ``after``."""
        if sorted(order) != sorted(self.actions):
            return False
        seen: set[str] = set()
        for a in order:
            if any(p not in seen for p in self.predecessors(a)):
                return False
            seen.add(a)
        return True

    def count_orders(self) -> int:
        """How many orders (linear extensions) the plan allows."""
        names = list(self.actions)
        preds = [frozenset(names.index(p) for p in self.predecessors(a)) for a in names]

        @cache
        def count(done: frozenset) -> int:
            if len(done) == len(names):
                return 1
            return sum(
                count(done | {i}) for i in range(len(names)) if i not in done and preds[i] <= done
            )

        return count(frozenset())

    def orders(self, limit: int = 1000) -> Iterator[list[str]]:
        """The allowed orders, at most ``limit`` of them."""
        names = list(self.actions)
        produced = 0

        def extend(prefix: list[str]) -> Iterator[list[str]]:
            nonlocal produced
            if produced >= limit:
                return
            if len(prefix) == len(names):
                produced += 1
                yield list(prefix)
                return
            for a in names:
                if a not in prefix and all(p in prefix for p in self.predecessors(a)):
                    yield from extend([*prefix, a])

        yield from extend([])

    # -- words --------------------------------------------------------------------------------
    def describe_object(self, name: str) -> str:
        """'blue donut', or 'left of green plate' for a location."""
        spec = self.objects[name]
        if spec.is_location:
            return f"{spec.relation.replace('_', ' ')} {self.describe_object(spec.anchor)}"
        return " ".join(spec.concepts)

    def phrase(self, action: str) -> str:
        """'[transport] [blue donut] [on top of green plate]'."""
        spec = self.actions[action]
        words = [f"[{spec.concept}]", f"[{self.describe_object(spec.target)}]"]
        if spec.reference is not None:
            ref = self.objects[spec.reference]
            if ref.is_location:
                words.append(f"[{self.describe_object(spec.reference)}]")
            else:
                words.append(f"[on top of {self.describe_object(spec.reference)}]")
        return " ".join(words)
