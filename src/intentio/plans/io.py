"""Reading plan files (YAML) with errors that name the file, line, key and valid choices."""

from __future__ import annotations

import os
from typing import NoReturn

from pydantic import ValidationError

from ..yamlfile import YamlError, parse_yaml, read_text_file
from .models import ActionSpec, ObjectSpec, Plan, RawPlan
from .vocabulary import ACTIONS, COLOURS, PLACE_ON_OBJECT, RELATIONS, SHAPES

DEFAULT_MAX_ACTIONS = 8
DEFAULT_MAX_OBJECTS = 12


class PlanError(ValueError):
    """A plan file is invalid. ``str()`` reads ``file:line: key: what is wrong``."""

    def __init__(self, source: str, line: int | None, key: str, message: str) -> None:
        self.source, self.line, self.key, self.message = source, line, key, message
        where = f"{source}:{line}" if line else source
        super().__init__(f"{where}: {key}: {message}")


def _choices(values) -> str:
    return ", ".join(sorted(values))


def parse_plan_text(
    text: str,
    source: str = "<plan>",
    max_actions: int = DEFAULT_MAX_ACTIONS,
    max_objects: int = DEFAULT_MAX_OBJECTS,
) -> Plan:
    """Validate a plan given as YAML text."""
    try:
        data, lines = parse_yaml(text)
    except YamlError as exc:
        raise PlanError(source, exc.line, exc.key, exc.message) from None
    if data is None:
        raise PlanError(
            source, None, "plan", "the file is empty; a plan needs 'objects' and 'actions'"
        )
    actions = data.get("actions") if isinstance(data, dict) else None
    if isinstance(actions, dict) and len(actions) > max_actions:  # before building models
        _too_many_actions(source, lines, len(actions), max_actions)
    try:
        raw = RawPlan.model_validate(data)
    except ValidationError as exc:
        error = exc.errors()[0]
        loc = tuple(str(p) for p in error["loc"])
        key = ".".join(loc) or "plan"
        message = error["msg"]
        if error["type"] == "extra_forbidden":
            message = (
                "unknown key; valid keys are 'objects' and 'actions' at the top, and "
                "'action', 'target', 'reference', 'after' in an action"
            )
        elif error["type"] == "missing":
            message = f"'{loc[-1]}' is required"
        raise PlanError(source, lines(*loc), key, message) from None
    return _resolve(raw, source, lines, max_objects)


def _resolve(raw: RawPlan, source: str, lines, max_objects: int) -> Plan:
    objects: dict[str, ObjectSpec] = {}
    for name, concepts in raw.objects.items():
        colours = [c for c in concepts if c in COLOURS]
        shapes = [c for c in concepts if c in SHAPES]
        for c in concepts:
            if c not in COLOURS and c not in SHAPES:
                raise PlanError(
                    source,
                    lines("objects", name),
                    f"objects.{name}",
                    f"unknown concept '{c}'; colours: {_choices(COLOURS)}; "
                    f"shapes: {_choices(SHAPES)}",
                )
        if not concepts or len(colours) > 1 or len(shapes) > 1:
            raise PlanError(
                source,
                lines("objects", name),
                f"objects.{name}",
                "describe an object by one colour, one shape, or one of each",
            )
        objects[name] = ObjectSpec(
            name, colours[0] if colours else None, shapes[0] if shapes else None
        )
    actions: dict[str, ActionSpec] = {}
    for name, a in raw.actions.items():
        key = f"actions.{name}"
        if a.action not in ACTIONS:
            raise PlanError(
                source,
                lines("actions", name, "action"),
                f"{key}.action",
                f"unknown action concept '{a.action}'; known: {_choices(ACTIONS)}",
            )
        if a.target not in objects:
            raise PlanError(
                source,
                lines("actions", name, "target"),
                f"{key}.target",
                f"unknown object '{a.target}'; objects: {_choices(objects)}",
            )
        reference = None
        if a.reference is None:
            if ACTIONS[a.action].needs_reference:
                raise PlanError(
                    source,
                    lines("actions", name),
                    f"{key}.reference",
                    f"'{a.action}' needs a reference, e.g. reference: "
                    f"{{{PLACE_ON_OBJECT}: <object>}}",
                )
        elif isinstance(a.reference, str) or len(a.reference) != 1:
            raise PlanError(
                source,
                lines("actions", name, "reference"),
                f"{key}.reference",
                "a reference is one relation and one object, e.g. "
                f"{{left_of: O2}}; relations: {_choices(RELATIONS)}",
            )
        else:
            ((relation, anchor),) = a.reference.items()
            if relation not in RELATIONS:
                raise PlanError(
                    source,
                    lines("actions", name, "reference", relation),
                    f"{key}.reference",
                    f"unknown relation '{relation}'; relations: {_choices(RELATIONS)}",
                )
            if anchor not in objects:
                raise PlanError(
                    source,
                    lines("actions", name, "reference", relation),
                    f"{key}.reference",
                    f"unknown object '{anchor}'; objects: {_choices(objects)}",
                )
            if anchor == a.target:
                raise PlanError(
                    source,
                    lines("actions", name, "reference"),
                    f"{key}.reference",
                    "an object cannot be its own reference",
                )
            if relation == PLACE_ON_OBJECT:
                reference = anchor
            else:
                reference = f"{relation}:{anchor}"
                objects.setdefault(
                    reference, ObjectSpec(reference, relation=relation, anchor=anchor)
                )
        for p in a.after:
            if p not in raw.actions:
                raise PlanError(
                    source,
                    lines("actions", name, "after"),
                    f"{key}.after",
                    f"unknown action '{p}'; actions: {_choices(raw.actions)}",
                )
            if p == name:
                raise PlanError(
                    source,
                    lines("actions", name, "after"),
                    f"{key}.after",
                    "an action cannot come after itself",
                )
        if len(set(a.after)) != len(a.after):
            raise PlanError(
                source, lines("actions", name, "after"), f"{key}.after", "an action is listed twice"
            )
        actions[name] = ActionSpec(name, a.action, a.target, reference, tuple(a.after))
    _check_cycles(actions, source, lines)
    if len(objects) > max_objects:
        raise PlanError(
            source,
            lines("objects"),
            "objects",
            f"the plan needs {len(objects)} object indices (objects plus "
            f"relational locations) but the conceptual structure holds "
            f"{max_objects}; raise it with --max-objects {len(objects)} "
            f"(Python: ConceptParameters(max_objects={len(objects)}))",
        )
    if not actions:
        raise PlanError(source, lines("actions"), "actions", "a plan needs at least one action")
    return Plan(objects, actions, source)


def _too_many_actions(source: str, lines, count: int, max_actions: int) -> NoReturn:
    raise PlanError(
        source,
        lines("actions"),
        "actions",
        f"the plan has {count} actions but the conceptual structure "
        f"holds {max_actions}; raise it with --max-actions {count} "
        f"(Python: ConceptParameters(max_actions={count}))",
    )


def _check_cycles(actions: dict[str, ActionSpec], source: str, lines) -> None:
    """Refuse a cycle of 'after' relations (iteratively: a chain of thousands of actions must
    not exhaust Python's recursion limit)."""
    state: dict[str, int] = {}  # 1 = on the current path, 2 = finished
    for root in actions:
        if root in state:
            continue
        state[root] = 1
        path, pending = [root], [iter(actions[root].after)]
        while pending:
            p = next(pending[-1], None)
            if p is None:
                state[path.pop()] = 2
                pending.pop()
            elif state.get(p) == 1:
                cycle = path[path.index(p) :] + [p]
                raise PlanError(
                    source,
                    lines("actions", cycle[0], "after"),
                    f"actions.{cycle[0]}.after",
                    "the 'after' relations form a cycle: "
                    + " -> ".join(reversed(cycle))
                    + "; a plan must be acyclic",
                )
            elif p not in state:
                state[p] = 1
                path.append(p)
                pending.append(iter(actions[p].after))


def load_plan(
    path: str | os.PathLike,
    max_actions: int = DEFAULT_MAX_ACTIONS,
    max_objects: int = DEFAULT_MAX_OBJECTS,
) -> Plan:
    """Read and validate a plan file."""
    try:
        text = read_text_file(path)
    except YamlError as exc:
        raise PlanError(str(path), exc.line, exc.key, exc.message) from None
    return parse_plan_text(text, str(path), max_actions, max_objects)
