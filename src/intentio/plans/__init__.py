"""Plans as files: objects described by concepts, actions as phrases with a partial order.

>>> from intentio.plans import parse_plan_text
>>> plan = parse_plan_text('''
... objects: {O1: [blue, donut], O2: [green, plate]}
... actions:
...   A1: {action: transport, target: O1, reference: {on_top_of: O2}}
... ''')
>>> plan.phrase("A1")
'[transport] [blue donut] [on top of green plate]'
"""

from .io import DEFAULT_MAX_ACTIONS, DEFAULT_MAX_OBJECTS, PlanError, load_plan, parse_plan_text
from .models import ActionSpec, ObjectSpec, Plan
from .vocabulary import (
    ACTIONS,
    COLOURS,
    RELATIONS,
    SHAPES,
    ActionConcept,
    action_concepts,
    object_concepts,
)

__all__ = [
    "ACTIONS",
    "COLOURS",
    "DEFAULT_MAX_ACTIONS",
    "DEFAULT_MAX_OBJECTS",
    "RELATIONS",
    "SHAPES",
    "ActionConcept",
    "ActionSpec",
    "ObjectSpec",
    "Plan",
    "PlanError",
    "action_concepts",
    "load_plan",
    "object_concepts",
    "parse_plan_text",
]
