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

``collections`` names the input slots cedar declares as collections (several connections,
each kept); every other cedar slot takes one connection, so the writer sums several through a
``Sum`` step.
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
from ..learning import HebbianConnection
from ..memory import Preshape
from ..operations import (
    AddConstant,
    Clamp,
    IterativeBoost,
    KernelConvolution,
    Norm,
    Normalization,
    Product,
    ScalarDivision,
    TransferFunction,
)
from ..reshaping import MatrixPadding, MatrixSlice, Resize, VectorComponent, VectorEntry
from ..sources import Boost, GaussInput
from ..space_codes import RateMatrixToSpaceCode, RateToSpaceCode, SpaceToRateCode
from ..templates import BoxInput, ConstantInput, SpatialTemplate, UniformInput
from . import couplings as c
from . import elements as e
from . import learning as hebb
from . import processing as p
from . import sources as s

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
    aliases: tuple[str, ...] = ()
    written_as: str | None = None  # the cedar type written for this row's engine type
    collections: tuple[str, ...] = ()  # input slots that take several connections in cedar
    # as an element, a slot 'operand i' per connection into cedar's 'operands' (in file order)
    operand_slots: bool = False

    @property
    def short_name(self) -> str:
        """The type name without cedar's namespace."""
        return self.name.rsplit(".", 1)[-1]


def _row(name: str, role: str, outputs, inputs, read, engine_type=None, write=None, **more):
    return CedarStepType(
        name, role, tuple(outputs), read, tuple(inputs), engine_type, write, **more
    )


FIELD_OUTPUTS = ("activation", "sigmoided activation")
MULTIPLY = dict(
    route=c.route_multiply,
    as_element=p.multiply_needs_element,
    read_element=p.read_product,
    operand_slots=True,
)

# One row per cedar type: name, role, output slots, input slots, reader, engine type, writer.
# Output slots ending in '*' stand for numbered slots ('scalar 0', 'scalar 1', ...).
# fmt: off
TABLE: tuple[CedarStepType, ...] = (
    # -- dynamics
    _row("cedar.dynamics.NeuralField", "dynamic", FIELD_OUTPUTS, ["input"],
         e.read_field, NeuralField, e.write_field, collections=("input",)),
    _row("cedar.dynamics.Preshape", "dynamic", ["activation"], ["input", "peak detector"],
         e.read_preshape, Preshape, e.write_preshape),
    # -- sources
    _row("cedar.processing.sources.GaussInput", "source", ["Gauss input"], [],
         e.read_gauss_input, GaussInput, e.write_gauss_input,
         aliases=("cedar.processing.source.GaussInput",)),
    _row("cedar.processing.sources.Boost", "source", ["boost"], [],
         e.read_boost, Boost, e.write_boost),
    _row("cedar.processing.sources.BoxInput", "source", ["box input"], [],
         s.read_box_input, BoxInput, s.write_box_input,
         aliases=("cedar.processing.source.BoxInput",)),
    _row("cedar.processing.sources.ConstMatrix", "source", ["matrix"], [],
         s.read_const_matrix, UniformInput, s.write_const_matrix,
         aliases=("cedar.processing.source.ConstMatrix",)),
    _row("cedar.processing.ConstVector", "source", ["vector"], [],
         s.read_const_vector, ConstantInput, s.write_const_vector),
    _row("cedar.processing.sources.SpatialTemplate", "source", ["spatial pattern"], [],
         s.read_spatial_template, SpatialTemplate, s.write_spatial_template),
    # -- linear processing: a coupling on every path through the step
    _row("cedar.processing.StaticGain", "processing", ["output"], ["input"],
         c.read_static_gain, StaticGain, c.write_static_gain),
    _row("cedar.processing.Projection", "processing", ["output"], ["input"],
         c.read_projection, Projection, c.write_projection),
    _row("cedar.processing.steps.Convolution", "processing", ["result"], ["matrix", "kernel"],
         c.read_convolution, Convolution, c.write_convolution, route=c.route_convolution,
         as_element=p.convolution_needs_element, read_element=p.read_kernel_convolution),
    _row("cedar.processing.Flip", "processing", ["output"], ["input"],
         c.read_flip, Flip, c.write_flip),
    _row("cedar.processing.steps.Sum", "processing", ["sum"], ["terms"], c.read_identity,
         collections=("terms",)),
    _row("cedar.processing.steps.MatrixTypeConverter", "processing", ["converted matrix"],
         ["matrix"], c.read_identity),
    _row("cedar.processing.ComponentMultiply", "processing", ["product"], ["operands"],
         c.read_identity, ComponentMultiply, c.write_multiply,
         aliases=("cedar.processing.steps.ComponentMultiply",), collections=("operands",),
         **MULTIPLY),
    _row("cedar.processing.Resize", "processing", ["output"], ["input"],
         c.read_resize, Resize, c.write_resize),
    _row("cedar.processing.MatrixSlice", "processing", ["slice"], ["matrix"],
         c.read_matrix_slice, MatrixSlice, c.write_matrix_slice),
    _row("cedar.processing.MatrixPadding", "processing", ["padded"], ["input"],
         c.read_matrix_padding, MatrixPadding, c.write_matrix_padding),
    _row("cedar.processing.ScalarsToVector", "processing", ["vector"], ["scalar *"],
         c.read_scalars_to_vector, VectorEntry, c.write_vector_entry),
    _row("cedar.processing.VectorToScalars", "processing", ["scalar *"], ["input vector"],
         c.read_vector_to_scalars, VectorComponent, c.write_vector_component),
    # -- non-linear processing: an element that sees all its inputs
    _row("cedar.processing.TransferFunction", "processing", ["sigmoided output"], ["input"],
         p.read_transfer_function, TransferFunction, p.write_transfer_function, element=True,
         aliases=("cedar.processing.Sigmoid",)),
    _row("cedar.processing.steps.AddConstant", "processing", ["output"], ["input"],
         p.read_add_constant, AddConstant, p.write_add_constant, element=True),
    _row("cedar.processing.steps.Clamp", "processing", ["thresholded input"], ["input"],
         p.read_clamp, Clamp, p.write_clamp, element=True),
    _row("cedar.processing.Norm", "processing", ["output"], ["input"],
         p.read_norm, Norm, p.write_norm, element=True),
    _row("cedar.processing.Normalization", "processing", ["normalized input"], ["input"],
         p.read_normalization, Normalization, p.write_normalization, element=True),
    _row("cedar.processing.ScalarDivision", "processing", ["result"], ["matrix", "divisor"],
         p.read_scalar_division, ScalarDivision, p.write_scalar_division, element=True),
    _row("cedar.dynamics.RateToSpaceCode", "processing", ["output"], ["input"],
         p.read_rate_to_space, RateToSpaceCode, p.write_rate_to_space, element=True),
    _row("cedar.dynamics.SpaceToRateCode", "processing", ["output"], ["input"],
         p.read_space_to_rate, SpaceToRateCode, p.write_space_to_rate, element=True),
    _row("cedar.dynamics.RateMatrixToSpaceCode", "processing", ["output"], ["bin map", "values"],
         p.read_rate_matrix_to_space, RateMatrixToSpaceCode, p.write_rate_matrix_to_space,
         element=True),
    _row("cedar.dynamics.HebbianConnection", "processing", ["learned output"],
         ["target field", "reward signal", "source node"], hebb.read_hebbian_connection,
         HebbianConnection, hebb.write_hebbian_connection, element=True),
    # plugins (their class id is the C++ class name)
    _row("IterativeBoost", "processing", ["boost"], ["peak stop", "ready"],
         p.read_iterative_boost, IterativeBoost, p.write_iterative_boost, element=True),
    # elements written as the cedar step they came from
    _row("intentio.KernelConvolution", "processing", ["result"], ["matrix", "kernel"],
         p.read_kernel_convolution, KernelConvolution, p.write_kernel_convolution,
         element=True, written_as="cedar.processing.steps.Convolution"),
    _row("intentio.Product", "processing", ["product"], ["operands"],
         p.read_product, Product, p.write_product, element=True,
         written_as="cedar.processing.ComponentMultiply", collections=("operands",),
         operand_slots=True),
)
# fmt: on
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
        for name in (row.name, *row.aliases):
            if name in by_name:
                raise ValueError(f"cedar step table: '{name}' appears twice")
            by_name[name] = row
        if row.role not in ROLES:
            raise ValueError(f"cedar step table: '{row.name}' has an unknown role {row.role!r}")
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
            return row.written_as or row.name, row.write, row.outputs
        if cls in EXTRA_WRITERS:
            name, write = EXTRA_WRITERS[cls]
            return name, write, STEPS[name].outputs
    return None


def _engine_row(obj: object) -> CedarStepType | None:
    for cls in type(obj).__mro__:
        row = _BY_ENGINE_TYPE.get(cls)
        if row is not None:
            return row
    return None


def input_collections(obj: object) -> tuple[str, ...]:
    """The input slots of an engine element's cedar step that take several connections."""
    row = _engine_row(obj)
    return row.collections if row is not None else ()


def written_slot(obj: object, slot: str) -> str:
    """The cedar input slot an engine element's ``slot`` is written to: a Product's numbered
    operands are all cedar's ``operands``."""
    row = _engine_row(obj)
    if row is not None and row.operand_slots and slot.startswith("operand "):
        return "operands"
    return slot


SUM = "cedar.processing.steps.Sum"


def supported_types() -> list[CedarStepType]:
    """Every row for a cedar type, in table order (for the README list and the round-trip
    test); rows of engine elements written as another step are left out."""
    return [row for row in TABLE if row.written_as is None]


def markdown_list() -> str:
    """The supported cedar step types as the Markdown list in the README."""
    roles = {"dynamic": "dynamics", "source": "sources", "processing": "processing"}
    lines = []
    for role, title in roles.items():
        names = []
        for row in supported_types():
            if row.role == role:
                names.append(f"`{row.short_name}`")
        lines.append(f"- {title}: {', '.join(names)}")
    return "\n".join(lines)
