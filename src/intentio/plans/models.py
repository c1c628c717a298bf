"""Validated plans: objects described by concepts, actions as phrases, a partial order."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

from pydantic import BaseModel, ConfigDict

ORDER_COUNT_LIMIT = 10_000  # orders are counted up to this; beyond it only "more than" is said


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

    def count_orders(self, limit: int = ORDER_COUNT_LIMIT) -> int:
        """How many orders (linear extensions) the plan allows, counted up to ``limit``:
        ``limit + 1`` means "more than ``limit``" (the exact number grows like n! for
        independent actions and takes exponential time to find)."""
        names = list(self.actions)
        index = {a: i for i, a in enumerate(names)}
        needs = [sum(1 << index[p] for p in self.predecessors(a)) for a in names]
        followers: list[list[int]] = [[] for _ in names]
        for i, a in enumerate(names):
            for p in self.predecessors(a):
                followers[index[p]].append(i)
        full, cap = (1 << len(names)) - 1, limit + 1
        known: dict[int, int] = {full: 1}
        # depth-first over sets of done actions (bit masks), without recursion; each frame is
        # [done, actions now possible, next of them to try, orders counted so far]
        start = tuple(i for i, n in enumerate(needs) if n == 0)
        stack = [[0, start, 0, 0]]
        while stack:
            frame = stack[-1]
            done, possible, k, total = frame
            if k == len(possible) or total >= cap:
                known[done] = min(total, cap)
                stack.pop()
                if stack:
                    stack[-1][3] += known[done]
                continue
            frame[2] = k + 1
            i = possible[k]
            after = done | (1 << i)
            if after in known:
                frame[3] += known[after]
                continue
            now = [j for j in possible if j != i]
            now += [j for j in followers[i] if needs[j] & ~after == 0]
            stack.append([after, tuple(now), 0, 0])
        return min(known[0], cap)

    def orders(self, limit: int = 1000) -> Iterator[list[str]]:
        """The allowed orders, at most ``limit`` of them (depth-first, without recursion)."""
        names = list(self.actions)
        missing = {a: len(set(self.predecessors(a))) for a in names}
        followers: dict[str, list[str]] = {a: [] for a in names}
        for a in names:
            for p in set(self.predecessors(a)):
                followers[p].append(a)
        prefix: list[str] = []
        # per position of the prefix: the actions then possible and the next one to try
        levels = [[tuple(a for a in names if missing[a] == 0), 0]]
        produced = 0
        while levels and produced < limit:
            level = levels[-1]
            possible, k = level
            if prefix and len(prefix) == len(levels):  # back from the level above: undo
                for f in followers[prefix.pop()]:
                    missing[f] += 1
            if k == len(possible):
                levels.pop()
                continue
            level[1] = k + 1
            a = possible[k]
            prefix.append(a)
            ready = []
            for f in followers[a]:
                missing[f] -= 1
                if missing[f] == 0:
                    ready.append(f)
            if len(prefix) == len(names):
                produced += 1
                yield list(prefix)
            levels.append([tuple(b for b in possible if b != a) + tuple(ready), 0])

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
