"""The perception & attention sub-network: cues, guidance, priority, the saccade behaviour,
attention at the fovea, attended features, match and the search's CoS / condition of failure.

Spaces (MODEL.md 4.2, 4.3; sizes from :class:`PerceptionParameters`):

* **retina** (camera image space), in two parts: the **periphery**, the whole image at half
  resolution (``periphery.hue`` x hue, ``periphery.shape`` x shape,
  host-set ExternalInputs, and ``guidance``: cue x features, summed over the feature), and the
  **fovea**, the central window at full resolution (``fovea.saliency`` / ``.hue`` / ``.shape``
  / ``.height`` and the ``fvf``, the attentional foreground / functional visual field).
* **table plane** (the shared :class:`TableGrid`): ``priority`` (selective), ``ior``,
  ``saccade.target`` (intention field), ``saccade.cos_field``. The priority map lives on the
  table, not on the retina, so that inhibition of return and scene-memory recall stay where the
  objects are while the camera moves, and a remembered object outside the view can win. The
  host moves retinal maps onto the table each control tick through the camera model
  (``table.saliency``, ``table.guidance``, ``attended_location``: a per-sample coordinate
  transform of a sensor map or of a field output into an ExternalInput, see
  :mod:`.interface`).
* **features**: ``cue_colour`` / ``attended_colour`` (cyclic hue), ``cue_shape`` /
  ``attended_shape`` (one node per shape), ``attended_height`` (1-D).

The saccade EB (MODEL.md 2.2 template): ``search`` (the search intention, from the ``task``
port) drives ``saccade.intention``, which boosts ``saccade.target`` where the priority peak is;
the read-out turns that peak into a pan/tilt command. ``saccade.cos_field`` is pre-shaped by the
target and receives the sensed gaze point (``table.gaze``); with the camera still
(``camera_motion``) ``saccade.cos`` fires, holds, inhibits the intention and boosts the FVF,
which forms at the fovea. A target that the camera reaches but cannot fixate for ~0.5 s
(``saccade.stall``, beyond the paper) is inhibited like an inspected one. Attended features
are the FVF-gated sums of the retinal maps. Match
nodes multiply attended and cued features; both matching fire ``search_cos`` (port ``match``).
Attention without a match fires ``mismatch``: IOR at the attended location, FVF and
saccade CoS released, the next saccade follows. ``failure`` rises when the search is on and the
priority map holds no candidate for ~0.4 s: the search ends not found.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from intentio.dft import (
    AbsSigmoid,
    Architecture,
    ComponentMultiply,
    Convolution,
    ExpSigmoid,
    ExternalInput,
    GaussInput,
    GaussKernel,
    NeuralField,
    Preshape,
    Projection,
    StaticGain,
    WeightMatrix,
)
from intentio.plans import vocabulary
from intentio.world.palette import SHAPES, hue_degrees

from ..parameters import PerceptionParameters
from ..ports import InputPort, OutputPort
from ..table_grid import TableGrid

SENSORS = (
    "periphery.hue",
    "periphery.shape",
    "fovea.saliency",
    "fovea.hue",
    "fovea.shape",
    "fovea.height",
    "table.saliency",
    "table.guidance",
    "table.gaze",
    "attended_location",
    "camera_motion",
)


@dataclass(frozen=True)
class Perception:
    """Handle of the perception sub-network: ports, and the host-set sensor elements
    (``sensors``: name in :data:`SENSORS` -> element name) that :mod:`.interface` writes."""

    prefix: str
    grid: TableGrid
    params: PerceptionParameters
    inputs: dict[str, InputPort]
    outputs: dict[str, OutputPort]
    sensors: dict[str, str]

    def element(self, name: str) -> str:
        """Full element name of an inner element (for recording and read-outs)."""
        return self.prefix + name


def concept_to_hue(p: PerceptionParameters) -> np.ndarray:
    """(hue samples, object concepts): each colour concept's hue as a cyclic Gaussian."""
    concepts = vocabulary.object_concepts()
    matrix = np.zeros((p.hue_samples, len(concepts)))
    samples = np.arange(p.hue_samples)
    for i, concept in enumerate(concepts):
        if concept in vocabulary.COLOURS:
            centre = hue_degrees(concept) / 360.0 * p.hue_samples
            d = np.abs(samples - centre)
            d = np.minimum(d, p.hue_samples - d)
            matrix[:, i] = p.cue_hue_amplitude * np.exp(-(d**2) / (2 * p.cue_hue_sigma**2))
    return matrix


def concept_to_shape(p: PerceptionParameters) -> np.ndarray:
    """(shapes, object concepts): each shape concept onto its shape node."""
    concepts = vocabulary.object_concepts()
    matrix = np.zeros((len(SHAPES), len(concepts)))
    for i, concept in enumerate(concepts):
        if concept in SHAPES:
            matrix[SHAPES.index(concept), i] = p.cue_shape_gain
    return matrix


def build_perception(
    arch: Architecture,
    grid: TableGrid,
    params: PerceptionParameters | None = None,
    prefix: str = "perception.",
) -> Perception:
    """Add the perception sub-network under ``prefix``; return its ports."""
    p = params or PerceptionParameters()
    periphery, fovea, table = p.periphery, tuple(p.fovea_window), grid.shape
    n_hue, n_shape, n_height = p.hue_samples, len(SHAPES), p.height_samples
    sig = AbsSigmoid(beta=p.beta)

    def name(n: str) -> str:
        return prefix + n

    def field(n, sizes=(), tau=p.tau, kernels=(), glob=0.0, noise=p.noise,
              resting_level=p.resting_level, sigmoid=sig, border="zero"):  # fmt: skip
        return arch.add(
            NeuralField(
                name(n),
                sizes=sizes,
                tau=tau,
                resting_level=resting_level,
                sigmoid=sigmoid,
                lateral_kernels=kernels,
                global_inhibition=glob,
                input_noise_gain=noise,
                border=border,
            )
        )

    def node(n, tau=p.tau, self_excitation=0.0):
        kernels = [GaussKernel(self_excitation, sigmas=())] if self_excitation else []
        return field(n, tau=tau, kernels=kernels)

    def gauss(amplitude, sigma, dims):
        return GaussKernel(amplitude, sigmas=(sigma,) * dims)

    def link(source, target, *couplings):
        arch.connect(name(source), name(target), *couplings)

    def gain(g):
        return StaticGain(g)

    def expand(shape):
        return Projection((), shape)

    def peak(dims):  # max over a field: "is there a peak"
        return Projection((None,) * dims, (), "max")

    # -- sensors (host-set)
    sensor_shapes = {
        "periphery.hue": (*periphery, n_hue),
        "periphery.shape": (*periphery, n_shape),
        "fovea.saliency": fovea,
        "fovea.hue": (*fovea, n_hue),
        "fovea.shape": (*fovea, n_shape),
        "fovea.height": (*fovea, n_height),
        "table.saliency": table,
        "table.guidance": table,
        "table.gaze": table,
        "attended_location": table,
        "camera_motion": (),
    }
    for sensor, shape in sensor_shapes.items():
        arch.add(ExternalInput(name(sensor), shape))
    centre = ((fovea[0] - 1) / 2, (fovea[1] - 1) / 2)
    arch.add(GaussInput(name("fovea.centre"), fovea, p.fovea_amplitude, centre, p.fovea_sigma))

    # -- search intention, cues, guidance
    node("search")
    field("cue_colour", (n_hue,), border="cyclic")
    field("cue_shape", (n_shape,))
    field(
        "guidance",
        periphery,
        resting_level=p.guidance_resting_level,
        sigmoid=ExpSigmoid(beta=p.guidance_beta),
    )
    link(
        "cue_colour",
        "guidance",
        Projection((2,), (*periphery, n_hue)),
        ComponentMultiply(name("periphery.hue")),
        Projection((0, 1, None), periphery, "sum"),
        gain(p.guidance_colour_gain),
    )
    link(
        "cue_shape",
        "guidance",
        Projection((2,), (*periphery, n_shape)),
        ComponentMultiply(name("periphery.shape")),
        Projection((0, 1, None), periphery, "sum"),
        gain(p.guidance_shape_gain),
    )

    # -- priority and inhibition of return on the table plane
    field(
        "priority",
        table,
        kernels=[gauss(p.priority_excitation, p.priority_sigma, 2)],
        glob=p.priority_global_inhibition,
        noise=p.priority_noise,
    )
    # where salient things were seen: a trace of the table saliency, so an object stays a
    # candidate after the camera has turned away (MODEL.md 4.1's spatial memory, minimal)
    arch.add(Preshape(name("seen"), table, p.trace_build, p.trace_decay))
    link("table.saliency", "seen")
    link("seen", "priority", gain(p.saliency_gain))
    link("table.guidance", "priority", gain(p.guidance_gain))
    field(
        "ior",
        table,
        tau=p.ior_tau,
        kernels=[gauss(p.ior_excitation, p.ior_excitation_sigma, 2)],
    )
    link("table.saliency", "ior", gain(p.ior_saliency_gain))
    arch.add(Preshape(name("ior.trace"), table, p.trace_build, p.trace_decay))
    link("ior", "ior.trace")
    link("ior.trace", "ior", gain(p.ior_memory_gain))
    link("ior", "priority", Convolution([gauss(-p.ior_gain, p.ior_sigma, 2)]))
    link("attended_location", "ior", gain(p.ior_attended_gain))

    # -- saccade EB
    node("saccade.intention")
    field(
        "saccade.target",
        table,
        tau=p.target_tau,
        kernels=[gauss(p.target_excitation, p.priority_sigma, 2)],
    )
    field("saccade.cos_field", table, kernels=[gauss(p.cos_field_excitation, p.priority_sigma, 2)])
    node("saccade.cos", self_excitation=p.cos_self_excitation)
    link("search", "saccade.intention", gain(p.task_gain))
    link("saccade.cos", "saccade.intention", gain(-p.cos_inhibition))
    link("priority", "saccade.target", gain(p.target_priority_gain))
    link("saccade.intention", "saccade.target", expand(table), gain(p.target_boost))
    link(
        "saccade.target",
        "saccade.cos_field",
        Convolution([gauss(p.cos_preshape_gain, p.cos_preshape_sigma, 2)]),
    )
    link("table.gaze", "saccade.cos_field", gain(p.gaze_amplitude))
    link("search", "saccade.cos", gain(p.cos_task_gain))
    link("saccade.intention", "saccade.cos", gain(p.cos_intention_gain))
    link("saccade.cos_field", "saccade.cos", peak(2), gain(p.cos_field_gain))
    link("camera_motion", "saccade.cos", gain(-p.motion_inhibition))
    field("saccade.stall", table, tau=p.stall_tau)
    link("saccade.target", "saccade.stall", gain(p.stall_target_gain))
    link("saccade.intention", "saccade.stall", expand(table), gain(p.stall_intention_gain))
    link("camera_motion", "saccade.stall", expand(table), gain(-p.motion_inhibition))
    link("saccade.stall", "ior", gain(p.stall_ior_gain))

    # -- attention at the fovea and the attended features
    field(
        "fvf",
        fovea,
        kernels=[gauss(p.fvf_excitation, p.fvf_sigma, 2)],
        glob=p.fvf_global_inhibition,
    )
    link("fovea.saliency", "fvf", gain(p.fvf_saliency_gain))
    link("fovea.centre", "fvf")
    link("saccade.cos", "fvf", expand(fovea), gain(p.fvf_boost))
    field(
        "attended_colour",
        (n_hue,),
        kernels=[gauss(p.colour_excitation, p.colour_sigma, 1)],
        glob=p.colour_global_inhibition,
        border="cyclic",
    )
    field(
        "attended_height",
        (n_height,),
        kernels=[gauss(p.height_excitation, p.height_sigma, 1)],
        glob=p.height_global_inhibition,
    )
    field(
        "attended_shape",
        (n_shape,),
        kernels=[GaussKernel(p.shape_self_excitation, sigmas=(0.0,))],
        glob=p.shape_global_inhibition,
    )
    for n, sensor, size in (
        ("attended_colour", "fovea.hue", n_hue),
        ("attended_shape", "fovea.shape", n_shape),
        ("attended_height", "fovea.height", n_height),
    ):
        link(
            "fvf",
            n,
            Projection((0, 1), (*fovea, size)),
            ComponentMultiply(name(sensor)),
            Projection((None, None, 0), (size,), "sum"),
            gain(p.feature_gain),
        )

    # -- match, mismatch, search CoS, failure
    node("match_colour")
    node("match_shape")
    link(
        "attended_colour",
        "match_colour",
        Convolution([gauss(1.0, p.colour_match_sigma, 1)], border="cyclic"),
        ComponentMultiply(name("cue_colour")),
        Projection((None,), (), "sum"),
        gain(p.colour_match_gain),
    )
    link("attended_shape", "match_shape", ComponentMultiply(name("cue_shape")),
         Projection((None,), (), "sum"), gain(p.shape_match_gain))  # fmt: skip
    node("search_cos", self_excitation=p.search_self_excitation)
    link("search", "search_cos", gain(p.search_task_gain))
    link("match_colour", "search_cos", gain(p.search_match_gain))
    link("match_shape", "search_cos", gain(p.search_match_gain))
    node("mismatch", tau=p.mismatch_tau, self_excitation=p.mismatch_self_excitation)
    link("fvf", "mismatch", peak(2), gain(p.mismatch_attention_gain))
    link("search_cos", "mismatch", gain(-p.mismatch_cos_inhibition))
    field("ior.near", table, tau=p.near_tau)
    link("attended_location", "ior.near", Convolution([gauss(p.near_gain, p.near_sigma, 2)]))
    link(
        "mismatch",
        "ior",
        expand(table),
        ComponentMultiply(name("table.saliency")),
        ComponentMultiply(name("ior.near")),
        gain(p.ior_mismatch_gain),
    )
    link("mismatch", "fvf", expand(fovea), gain(-p.release_inhibition))
    link("mismatch", "saccade.cos", gain(-p.release_inhibition))
    node("failure", tau=p.failure_tau, self_excitation=p.failure_self_excitation)
    link("search", "failure", gain(p.failure_task_gain))
    link("priority", "failure", peak(2), gain(-p.failure_candidate_inhibition))
    for done in ("search_cos", "failure"):
        link(done, "saccade.intention", gain(-p.done_inhibition))

    n_concepts = len(vocabulary.object_concepts())
    inputs = {
        "task": InputPort(name("search"), couplings=(gain(p.task_gain),), shape=()),
        "cue_colour": InputPort(
            name("cue_colour"), couplings=(WeightMatrix(concept_to_hue(p)),), shape=(n_concepts,)
        ),
        "cue_shape": InputPort(
            name("cue_shape"), couplings=(WeightMatrix(concept_to_shape(p)),), shape=(n_concepts,)
        ),
        "recall": InputPort(name("priority"), couplings=(gain(p.recall_gain),), shape=table),
    }
    outputs = {
        "match": OutputPort(name("search_cos")),
        "failure": OutputPort(name("failure")),
        "attended_location": OutputPort(name("attended_location"), shape=table),
        "attended_colour": OutputPort(name("attended_colour"), shape=(n_hue,)),
        "attended_shape": OutputPort(name("attended_shape"), shape=(n_shape,)),
        "attended_height": OutputPort(name("attended_height"), shape=(n_height,)),
        "priority": OutputPort(name("priority"), shape=table),
        "saccade_target": OutputPort(name("saccade.target"), shape=table),
        "fixation": OutputPort(name("saccade.cos")),
        "mismatch": OutputPort(name("mismatch")),
    }
    sensors = {s: name(s) for s in SENSORS}
    return Perception(prefix, grid, p, inputs, outputs, sensors)
