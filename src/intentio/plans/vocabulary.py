"""The concepts a plan may use: colours, shapes, relations and action concepts.

Colours and shapes match the simulated world's palette and object shapes. A relation turns a
reference object into a location ("left of the green plate"); ``on_top_of`` is the plain
placement on the object itself, so it needs no location of its own.

Frame of the relations: as the robot sees the table from its base, it looks along +x of the
table frame. ``left_of`` = +y, ``right_of`` = -y, ``in_front_of`` = -x (toward the robot),
``behind`` = +x; ``next_to`` = beside the reference on any side, one to two object widths
away (centre to centre); ``on_top_of`` = on the reference itself. Their templates and the
geometry that judges a placement live in ``intentio.agent.relations``.
"""

from __future__ import annotations

from dataclasses import dataclass

COLOURS: tuple[str, ...] = ("red", "orange", "yellow", "green", "cyan", "blue", "purple", "magenta")
SHAPES: tuple[str, ...] = ("cube", "block", "sphere", "cylinder", "plate", "donut", "banana")
RELATIONS: tuple[str, ...] = (
    "on_top_of",
    "left_of",
    "right_of",
    "in_front_of",
    "behind",
    "next_to",
)
PLACE_ON_OBJECT = "on_top_of"  # the relation whose location is the reference object itself


@dataclass(frozen=True)
class ActionConcept:
    """An action concept and the roles its phrases must fill."""

    name: str
    needs_reference: bool = True
    description: str = ""


ACTIONS: dict[str, ActionConcept] = {
    "transport": ActionConcept("transport", True, "grab the target, place it at the reference"),
}


def object_concepts() -> tuple[str, ...]:
    """All object/relation concepts, in the order of the conceptual structure's OC rows."""
    return COLOURS + SHAPES + RELATIONS


def action_concepts() -> tuple[str, ...]:
    """All action concepts, in the order of the AC rows."""
    return tuple(ACTIONS)
