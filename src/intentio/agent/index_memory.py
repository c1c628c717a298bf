"""Index memory: object indices anchored at table locations (MODEL.md 4.4).

``field`` (N_O, rows, cols) holds one self-sustained peak per written object index, at that
object's table location. A write is the AND of three inputs: the object index being written
(``index``, N_O, e.g. the conceptual structure's ``searched`` output), the location
(``location``, rows x cols, the attended object's allocentric position or a relational location)
and a gate (``gate``, 0-D, the search CoS / match). Reading: every reader (e.g. ``reach``,
``relation``) has its own read-out field, so two readers may recall two objects at once;
boosting an index through ``read.<reader>`` (N_O, e.g. the active action's ``target``) brings
that slice's stored peak through ``recall.<reader>`` (N_O, rows, cols); contract it over the
index with :func:`recall_over_indices` to get a 2-D location (Reach's target input).
"""

from __future__ import annotations

from dataclasses import dataclass

from intentio.dft import AbsSigmoid, Architecture, GaussKernel, NeuralField, Projection, StaticGain

from .parameters import IndexMemoryParameters
from .ports import InputPort, OutputPort
from .table_grid import TableGrid


@dataclass(frozen=True)
class IndexMemory:
    """Handle of an index memory inside an architecture."""

    prefix: str
    grid: TableGrid
    max_objects: int
    inputs: dict[str, InputPort]
    outputs: dict[str, OutputPort]


def recall_over_indices(max_objects: int, grid: TableGrid) -> Projection:
    """The coupling that turns ``recall`` (N_O, rows, cols) into a 2-D location."""
    return Projection((None, 0, 1), grid.shape, "max")


def build_index_memory(
    arch: Architecture,
    grid: TableGrid,
    max_objects: int,
    params: IndexMemoryParameters | None = None,
    prefix: str = "index_memory.",
    readers: tuple[str, ...] = ("reach",),
) -> IndexMemory:
    """Add the index memory under ``prefix``; return its ports."""
    p = params or IndexMemoryParameters()
    shape = (max_objects, *grid.shape)
    sigmoid = AbsSigmoid(beta=p.beta)
    arch.add(
        NeuralField(
            prefix + "field",
            sizes=shape,
            tau=p.tau,
            resting_level=p.resting_level,
            sigmoid=sigmoid,
            lateral_kernels=[
                GaussKernel(p.excitation, sigmas=(0.0, p.excitation_sigma, p.excitation_sigma)),
                GaussKernel(-p.inhibition, sigmas=(0.0, p.inhibition_sigma, p.inhibition_sigma)),
            ],
            input_noise_gain=p.noise,
        )
    )
    slice_total = Projection((0, None, None), (max_objects,), "sum")
    arch.connect(
        prefix + "field",
        prefix + "field",
        slice_total,
        Projection((0,), shape),
        StaticGain(-p.slice_inhibition),
    )
    write = StaticGain(p.write_gain)
    inputs = {
        "index": InputPort(
            prefix + "field", couplings=(Projection((0,), shape), write), shape=(max_objects,)
        ),
        "location": InputPort(
            prefix + "field", couplings=(Projection((1, 2), shape), write), shape=grid.shape
        ),
        "gate": InputPort(prefix + "field", couplings=(Projection((), shape), write), shape=()),
    }
    outputs = {"memory": OutputPort(prefix + "field", shape=shape)}
    for reader in readers:
        recall = f"{prefix}recall.{reader}"
        arch.add(
            NeuralField(
                recall,
                sizes=shape,
                tau=p.readout_tau,
                resting_level=p.resting_level,
                sigmoid=sigmoid,
                input_noise_gain=p.noise,
            )
        )
        arch.connect(prefix + "field", recall, StaticGain(p.readout_memory_gain))
        inputs[f"read.{reader}"] = InputPort(
            recall,
            couplings=(Projection((0,), shape), StaticGain(p.readout_index_gain)),
            shape=(max_objects,),
        )
        outputs[f"recall.{reader}"] = OutputPort(recall, shape=shape)
    return IndexMemory(prefix, grid, max_objects, inputs, outputs)
