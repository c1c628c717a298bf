"""Scene memory: what hue is where on the table, updated by change detection (MODEL.md 4.1, 5).

Three (rows, cols, hue) fields on a coarse table grid form the three-layer change detector of
Johnson et al. (2009): the contrast field CF (``contrast``) is driven by the attended object,
the shared inhibitory layer (``inhibition``) is driven by CF and by working memory, and working
memory (``memory``) holds one self-sustained peak per remembered object. Where memory already
holds the attended hue, the inhibitory layer and memory's own inhibition of CF (which reaches
the neighbouring places too, so an object seen again from another angle is familiar) keep CF
below threshold; a novel entry (a new object, or a known place with a new hue) makes a CF peak,
which writes memory.

Inputs (ports):

- ``attended_location`` (table grid, 1 cm): the attended object's place, e.g. perception's
  allocentric attention peak; ``attended_hue`` (n_hue, cyclic, sample k at k * 360 / n_hue):
  its hue; ``attending`` (0-D): the attention peak detector. Place and hue each pass an AND with
  ``attending`` (the ``place`` and ``hue`` gates), so only the attended object is written. Their
  ridges intersect in CF and memory.
- ``empty`` (table grid): evidence of table without an object, the fraction of the place's
  pixels that show bare table (:func:`intentio.agent.io.vacancy.vacancy_evidence` computes it
  from the retinal features).
- ``cue_hue`` (n_hue): the searched hue (perception's cue field).

Updates beyond the preset (MODEL.md 5.3): the ``change`` node detects a CF peak; its AND with
the attended place (``erase``) inhibits memory at that place for every hue, as a pulse of about
100 ms (``erase_done`` follows the change node and ends it), so a recoloured object's old hue
is gone when the new one, driven by CF, forms. Memory also holds one hue per place (its
output summed over hue inhibits every hue there, as ``wm_c`` of Schneegans et al. 2016), so the
CF-driven new hue pushes the old one out. A moved object is forgotten where the robot sees bare
table (``vacancy`` inhibits memory there for every hue, and removes the place
from the attended place, so an object's bare rim is no contrast); at its new place it is a novel
entry like any other.

Timing (measured with scripted inputs, dt 2-10 ms): attending an object for 150 ms writes a new
entry; rewriting a recoloured one takes 300 ms of attention.

Outputs (ports): ``memory`` (rows, cols, hue), ``contrast`` (rows, cols, hue), ``change``
(0-D), ``recall`` (rows, cols): places whose remembered hue matches the cue (memory AND cue
ridge, summed over hue). All are on :attr:`SceneMemory.memory_grid`; couple ``recall`` to a
1 cm table-grid field with :func:`recall_on_table_grid`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from intentio.dft import (
    Architecture,
    Convolution,
    ExpSigmoid,
    GaussKernel,
    NeuralField,
    Projection,
    Resize,
    StaticGain,
    WeightMatrix,
)

from .parameters import SceneMemoryParameters
from .ports import InputPort, OutputPort
from .table_grid import TableGrid

BORDERS = ("zero", "zero", "cyclic")  # table rows, table cols, hue


@dataclass(frozen=True)
class SceneMemory:
    """Handle of a scene memory inside an architecture."""

    prefix: str
    grid: TableGrid  # the shared table grid of the input ports
    memory_grid: TableGrid  # the coarser grid of the scene-memory fields
    hue_samples: int
    inputs: dict[str, InputPort]
    outputs: dict[str, OutputPort]


def memory_grid_for(grid: TableGrid, resolution: float) -> TableGrid:
    """The coarse grid over the same table extent as ``grid`` (raises if it does not fit)."""
    extent = (grid.rows * grid.resolution, grid.cols * grid.resolution)
    rows, cols = (max(1, round(e / resolution)) for e in extent)
    if not all(math.isclose(n * resolution, e, abs_tol=1e-9) for n, e in zip((rows, cols), extent)):
        raise ValueError(
            f"scene memory: resolution {resolution} m does not divide the table grid's extent "
            f"{extent[0]:g} x {extent[1]:g} m; choose a divisor (e.g. 0.025, 0.05)"
        )
    return TableGrid(grid.x_min, grid.y_min, rows, cols, resolution)


def cyclic_resample(n_in: int, n_out: int) -> np.ndarray:
    """``n_out x n_in`` weights from one cyclic hue sampling to another (sample k at
    k * 360 / n, covering half a sample either side): each output sample averages the input
    over its own footprint (area resampling around the circle; rows sum to one)."""
    half_in, half_out = 180.0 / n_in, 180.0 / n_out
    centres_in = np.arange(n_in) * 360.0 / n_in
    centres_out = np.arange(n_out) * 360.0 / n_out
    distance = np.abs(centres_out[:, None] - centres_in[None, :]) % 360.0
    distance = np.minimum(distance, 360.0 - distance)
    overlap = np.minimum(half_in + half_out - distance, 2 * min(half_in, half_out))
    return np.clip(overlap, 0.0, None) / (2 * half_out)


def recall_on_table_grid(memory: SceneMemory) -> Resize:
    """The coupling that brings ``recall`` (memory grid) onto the 1 cm table grid."""
    return Resize(memory.grid.shape, "linear")


@dataclass(frozen=True)
class _Builder:
    """What the parts of the builder share: where to add, the sizes and the parameters."""

    arch: Architecture
    prefix: str
    p: SceneMemoryParameters
    plane: tuple[int, int]
    n_h: int

    @property
    def space_hue(self) -> tuple[int, int, int]:
        return (*self.plane, self.n_h)

    def field(self, name, sizes, tau, noise, kernels=(), resting_level=None, border="zero"):
        level = self.p.resting_level if resting_level is None else resting_level
        self.arch.add(
            NeuralField(
                self.prefix + name,
                sizes=sizes,
                tau=tau,
                resting_level=level,
                sigmoid=ExpSigmoid(beta=self.p.beta),
                lateral_kernels=kernels,
                input_noise_gain=noise,
                border=border,
            )
        )

    def connect(self, source: str, target: str, *couplings) -> None:
        self.arch.connect(self.prefix + source, self.prefix + target, *couplings)

    def ridge_over_hue(self) -> Projection:
        return Projection((0, 1), self.space_hue)

    def ridge_over_space(self) -> Projection:
        return Projection((2,), self.space_hue)

    def over_hue(
        self, amplitude: float, sigma: float, space_sigma: float = 0.0
    ) -> Convolution | StaticGain:
        """A convolution along hue (and, with ``space_sigma``, across places); a plain gain for
        sigma 0 (cheaper: it runs inside the numba interpreter)."""
        if sigma == 0 and space_sigma == 0:
            return StaticGain(amplitude)
        sigmas = (space_sigma, space_sigma, sigma)
        return Convolution(GaussKernel(amplitude, sigmas=sigmas), border=BORDERS)


def _add_gates(b: _Builder) -> None:
    """The attended place and hue, each only while attending."""
    p = b.p
    b.field("attending", (), p.gate_tau, p.gate_noise)
    b.field("place", b.plane, p.gate_tau, p.gate_noise)
    b.field("hue", (b.n_h,), p.gate_tau, p.gate_noise, border="cyclic")
    b.connect("attending", "place", Projection((), b.plane), StaticGain(p.gate_gain))
    b.connect("attending", "hue", Projection((), (b.n_h,)), StaticGain(p.gate_gain))


def _add_layers(b: _Builder) -> None:
    """CF, the shared inhibitory layer and WM (MODEL.md 5.1), fed by the intersecting ridges."""
    p = b.p
    b.field(
        "contrast",
        b.space_hue,
        p.tau_contrast,
        p.noise_contrast,
        GaussKernel(p.contrast_excitation, sigmas=(0.0, 0.0, p.hue_sigma_contrast)),
        resting_level=p.resting_level - p.stimulus,  # one ridge alone: rest; both: stimulus
        border=BORDERS,
    )
    b.field("inhibition", b.space_hue, p.tau_inhibition, p.noise_inhibition, border=BORDERS)
    b.field(
        "memory",
        b.space_hue,
        p.tau_memory,
        p.noise_memory,
        GaussKernel(p.memory_excitation, sigmas=(0.0, 0.0, p.hue_sigma_contrast)),
        border=BORDERS,
    )
    for target, gain in (("contrast", p.stimulus), ("memory", p.stimulus * p.memory_input)):
        b.connect("place", target, b.ridge_over_hue(), StaticGain(gain))
        b.connect("hue", target, b.ridge_over_space(), StaticGain(gain))
    b.connect(
        "contrast", "inhibition", b.over_hue(p.contrast_to_inhibition, p.hue_sigma_to_inhibition)
    )
    b.connect("contrast", "memory", b.over_hue(p.contrast_to_memory, p.hue_sigma_excitation))
    b.connect(
        "inhibition",
        "contrast",
        b.over_hue(-p.inhibition_to_contrast, p.hue_sigma_local_inhibition),
    )
    b.connect(
        "inhibition", "memory", b.over_hue(-p.inhibition_to_memory, p.hue_sigma_memory_inhibition)
    )
    b.connect("memory", "inhibition", b.over_hue(p.memory_to_inhibition, p.hue_sigma_to_inhibition))
    b.connect(
        "memory",
        "contrast",
        b.over_hue(
            -p.memory_to_contrast,
            p.hue_sigma_memory_to_contrast,
            space_sigma=p.space_sigma_memory_to_contrast,
        ),
    )
    b.connect(  # one hue per place
        "memory",
        "memory",
        Projection((0, 1, None), b.plane),
        b.ridge_over_hue(),
        StaticGain(-p.hue_competition),
    )


def _add_updates(b: _Builder) -> None:
    """Change node and erase (a recoloured object), vacancy (a moved object's old place)."""
    p = b.p
    b.field("change", (), p.change_tau, p.gate_noise)
    everywhere = Projection((None, None, None), (), "max")
    b.connect("contrast", "change", everywhere, StaticGain(p.change_gain))
    b.field("erase", b.plane, p.gate_tau, p.gate_noise)
    b.connect("change", "erase", Projection((), b.plane), StaticGain(p.gate_gain))
    b.connect("place", "erase", StaticGain(p.gate_gain))
    # the erase is a pulse (MODEL.md 5.3: transient): a slower node follows the change node and
    # ends the erase, so the new hue forms even while a change is still signalled
    b.field("erase_done", (), p.erase_duration_tau, p.gate_noise)
    b.connect("change", "erase_done", StaticGain(p.erase_done_gain))
    b.connect("erase_done", "erase", Projection((), b.plane), StaticGain(-p.erase_done_inhibition))
    b.connect("erase", "memory", b.ridge_over_hue(), StaticGain(-p.erase_inhibition))
    b.field("vacancy", b.plane, p.vacancy_tau, p.gate_noise)
    b.connect("vacancy", "memory", b.ridge_over_hue(), StaticGain(-p.vacancy_inhibition))
    b.connect("vacancy", "place", StaticGain(-p.vacancy_to_place))


def _add_recall(b: _Builder) -> None:
    """Memory AND cue hue (``match``), summed over hue onto the plane (``recall``)."""
    p = b.p
    b.field("match", b.space_hue, p.recall_tau, 0.0, border=BORDERS)
    b.connect("memory", "match", StaticGain(p.recall_gain))
    b.field("recall", b.plane, p.recall_tau, p.recall_noise)
    b.connect("match", "recall", Projection((0, 1, None), b.plane), StaticGain(p.recall_place_gain))


def build_scene_memory(
    arch: Architecture,
    params: SceneMemoryParameters | None,
    grid: TableGrid,
    n_hue: int,
    prefix: str = "scene_memory.",
) -> SceneMemory:
    """Add the scene memory under ``prefix``; return its ports (see the module docstring).

    ``grid`` is the shared 1 cm table grid of the location ports, ``n_hue`` the hue sampling of
    perception's hue ports; the fields live on a coarser grid and hue (``params``)."""
    p = params or SceneMemoryParameters()
    if n_hue < 2:
        raise ValueError(
            f"build_scene_memory: n_hue = {n_hue}; give the number of samples (>= 2) of "
            "perception's cyclic hue ports"
        )
    coarse = memory_grid_for(grid, p.resolution)
    b = _Builder(arch, prefix, p, coarse.shape, p.hue_samples)
    for part in (_add_gates, _add_layers, _add_updates, _add_recall):
        part(b)
    hue_map = WeightMatrix(cyclic_resample(n_hue, b.n_h))
    gate = StaticGain(p.gate_gain)
    shrink = Resize(coarse.shape, "area")
    inputs = {
        "attended_location": InputPort(
            prefix + "place", couplings=(shrink, gate), shape=grid.shape
        ),
        "attended_hue": InputPort(prefix + "hue", couplings=(hue_map, gate), shape=(n_hue,)),
        "attending": InputPort(
            prefix + "attending", couplings=(StaticGain(p.attending_gain),), shape=()
        ),
        "empty": InputPort(
            prefix + "vacancy", couplings=(shrink, StaticGain(p.vacancy_gain)), shape=grid.shape
        ),
        "cue_hue": InputPort(
            prefix + "match",
            couplings=(hue_map, b.ridge_over_space(), StaticGain(p.recall_gain)),
            shape=(n_hue,),
        ),
    }
    outputs = {
        "memory": OutputPort(prefix + "memory", shape=b.space_hue),
        "contrast": OutputPort(prefix + "contrast", shape=b.space_hue),
        "change": OutputPort(prefix + "change", shape=()),
        "recall": OutputPort(prefix + "recall", shape=coarse.shape),
    }
    return SceneMemory(prefix, grid, coarse, b.n_h, inputs, outputs)
