"""The table of cedar step types the engine runs: one row per cedar type.

Loading asks this table what a step is; writing looks an engine object's type up along its MRO;
a step is *unsupported* exactly when its type is not in the table. Roles:

- ``dynamic``: an element with state (field, memory trace);
- ``source``: an element without inputs;
- ``processing``: a step on the way between elements. ``read`` gives the coupling it stands
  for on each path through it (linear steps), or, with ``element=True``, a processing element
  that sees all its inputs at once (non-linear and multi-operand steps). ``route`` replaces
  ``read`` for steps whose coupling depends on their other inputs; ``as_element`` decides per
  instance that a coupling step must be an element after all.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..couplings import (
    ComponentMultiply,
    Convolution,
    FieldConvolution,
    Flip,
    Projection,
    StaticGain,
)
from ..field import NeuralField
from ..memory import Preshape
from ..sources import Boost, GaussInput
from . import couplings as c
from . import elements as e
from . import processing as p

ROLES = ("dynamic", "source", "processing")


@dataclass(frozen=True)
class CedarStepType:
    """One cedar step type: how to read it and how to write the engine type it becomes."""

    name: str
    role: str
    outputs: tuple[str, ...]
    read: Callable[..., Any]
    inputs: tuple[str, ...] = ()
    engine_type: type | None = None
    write: Callable[..., Any] | None = None
    element: bool = False
    route: Callable[..., Any] | None = None
    as_element: Callable[..., bool] | None = None
    read_element: Callable[..., Any] | None = None

    @property
    def short_name(self) -> str:
        """The type name without cedar's namespace."""
        return self.name.rsplit(".", 1)[-1]


T = CedarStepType
FIELD_OUTPUTS = ("activation", "sigmoided activation")

TABLE: tuple[CedarStepType, ...] = (
    # -- dynamics -----------------------------------------------------------------------------
    T(
        "cedar.dynamics.NeuralField",
        "dynamic",
        FIELD_OUTPUTS,
        e.read_field,
        ("input",),
        NeuralField,
        e.write_field,
    ),
    T(
        "cedar.dynamics.Preshape",
        "dynamic",
        ("activation",),
        e.read_preshape,
        ("input", "peak detector"),
        Preshape,
        e.write_preshape,
    ),
    # -- sources ------------------------------------------------------------------------------
    T(
        "cedar.processing.sources.GaussInput",
        "source",
        ("Gauss input",),
        e.read_gauss_input,
        (),
        GaussInput,
        e.write_gauss_input,
    ),
    T(
        "cedar.processing.sources.Boost",
        "source",
        ("boost",),
        e.read_boost,
        (),
        Boost,
        e.write_boost,
    ),
    # -- linear processing: couplings ----------------------------------------------------------
    T(
        "cedar.processing.StaticGain",
        "processing",
        ("output",),
        c.read_static_gain,
        ("input",),
        StaticGain,
        c.write_static_gain,
    ),
    T(
        "cedar.processing.Projection",
        "processing",
        ("output",),
        c.read_projection,
        ("input",),
        Projection,
        c.write_projection,
    ),
    T(
        "cedar.processing.steps.Convolution",
        "processing",
        ("result",),
        c.read_convolution,
        ("matrix", "kernel"),
        Convolution,
        c.write_convolution,
        route=c.route_convolution,
    ),
    T(
        "cedar.processing.Flip",
        "processing",
        ("output",),
        c.read_flip,
        ("input",),
        Flip,
        c.write_flip,
    ),
    T("cedar.processing.steps.Sum", "processing", ("sum",), c.read_identity, ("terms",)),
    T(
        "cedar.processing.steps.ComponentMultiply",
        "processing",
        ("product",),
        c.read_identity,
        ("operands",),
        ComponentMultiply,
        c.write_multiply,
        route=c.route_multiply,
        as_element=p.multiply_needs_element,
        read_element=p.read_product,
    ),
    T(
        "cedar.processing.ComponentMultiply",
        "processing",
        ("product",),
        c.read_identity,
        ("operands",),
        route=c.route_multiply,
        as_element=p.multiply_needs_element,
        read_element=p.read_product,
    ),
)
# couplings without a step of their own in the table, written as the step they come from
EXTRA_WRITERS: dict[type, tuple[str, Callable[..., Any]]] = {
    FieldConvolution: ("cedar.processing.steps.Convolution", c.write_field_convolution),
}


def _index(
    table: tuple[CedarStepType, ...],
) -> tuple[dict[str, CedarStepType], dict[type, CedarStepType]]:
    by_name: dict[str, CedarStepType] = {}
    by_engine_type: dict[type, CedarStepType] = {}
    for row in table:
        if row.name in by_name:
            raise ValueError(f"cedar step table: '{row.name}' appears twice")
        if row.role not in ROLES:
            raise ValueError(f"cedar step table: '{row.name}' has an unknown role {row.role!r}")
        by_name[row.name] = row
        if row.engine_type is not None and row.write is not None:
            if row.engine_type in by_engine_type:
                raise ValueError(
                    f"cedar step table: {row.engine_type.__name__} is written by two rows"
                )
            by_engine_type[row.engine_type] = row
    return by_name, by_engine_type


STEPS, _BY_ENGINE_TYPE = _index(TABLE)


def lookup(step_type: str) -> CedarStepType | None:
    """The table row of a cedar type, or None when the engine cannot run it."""
    return STEPS.get(step_type)


def writer_for(obj: object) -> tuple[str, Callable[..., Any], tuple[str, ...]] | None:
    """(cedar type, writer, output slots) for an engine element or coupling, found along the
    type's MRO so that subclasses are written as their base."""
    for cls in type(obj).__mro__:
        row = _BY_ENGINE_TYPE.get(cls)
        if row is not None:
            return row.name, row.write, row.outputs
        if cls in EXTRA_WRITERS:
            name, write = EXTRA_WRITERS[cls]
            return name, write, STEPS[name].outputs
    return None


def supported_types() -> list[CedarStepType]:
    """Every row, in table order (for the README list and the round-trip test)."""
    return list(TABLE)
