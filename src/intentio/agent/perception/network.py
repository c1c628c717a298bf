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
  objects are while the camera moves, and a remembered object outside the view can win. It
  selects one candidate also among small objects (per-sample global inhibition, balanced for a
  peak's own samples by a broad excitation). The
  host moves retinal maps onto the table each control tick through the camera model
  (``table.saliency``, ``table.guidance``, ``attended_location``, and ``attended_place``: the
  attended object's footprint centre, index memory's write location; a per-sample coordinate
  transform of a sensor map or of a field output into an ExternalInput, see
  :mod:`.interface`).
* **features**: ``cue_colour`` / ``attended_colour`` (cyclic hue), ``cue_shape`` /
  ``attended_shape`` (one node per shape), ``attended_height`` (1-D), ``attended_orientation``
  (the footprint axis of a long object, cyclic over 180 deg; round objects give none).

The saccade EB (MODEL.md 2.2 template): ``search`` (the search intention, from the ``task``
port) drives ``saccade.intention``, which boosts ``saccade.target`` where the priority peak is;
the read-out turns that peak into a pan/tilt command. ``saccade.cos_field`` is pre-shaped by the
target and receives the sensed gaze point (``table.gaze``); with the camera still
(``camera_motion``) ``saccade.cos`` fires, holds, inhibits the intention and boosts the FVF,
which forms at the fovea. A target that the camera reaches but cannot fixate for ~0.5 s
(``saccade.stall``, beyond the paper) is inhibited like an inspected one. Attended features
are the FVF-gated sums of the retinal maps. Match
nodes multiply attended and cued features; both matching fire ``search_cos`` (port ``match``).
A fixation without a match fires ``mismatch``: IOR at the attended object, FVF and
saccade CoS released, the next saccade follows. ``failure`` rises when the search is on and the
priority map holds no candidate for ~0.4 s: the search ends not found.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from intentio.dft import Architecture, ExternalInput, GaussInput, WeightMatrix
from intentio.plans import vocabulary
from intentio.world.palette import SHAPES, hue_degrees

from ..parameters import PerceptionParameters
from ..ports import InputPort, OutputPort
from ..table_grid import TableGrid
from .features import add_attention, add_cues, add_match
from .parts import Parts, gain
from .spatial import add_outcome, add_priority, add_saccade

SENSORS = (
    "periphery.hue",
    "periphery.shape",
    "fovea.saliency",
    "fovea.hue",
    "fovea.shape",
    "fovea.height",
    "fovea.orientation",
    "table.saliency",
    "table.guidance",
    "table.gaze",
    "table.view",
    "attended_location",
    "attended_place",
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
    b = Parts(arch, prefix, p, grid)
    periphery, fovea, table = p.periphery, b.fovea, grid.shape
    n_hue, n_shape, n_height = p.hue_samples, len(SHAPES), p.height_samples
    sensor_shapes = {
        "periphery.hue": (*periphery, n_hue),
        "periphery.shape": (*periphery, n_shape),
        "fovea.saliency": fovea,
        "fovea.hue": (*fovea, n_hue),
        "fovea.shape": (*fovea, n_shape),
        "fovea.height": (*fovea, n_height),
        "fovea.orientation": (*fovea, p.orientation_samples),
        "table.saliency": table,
        "table.guidance": table,
        "table.gaze": table,
        "table.view": table,
        "attended_location": table,
        "attended_place": table,
        "camera_motion": (),
    }
    for sensor in SENSORS:
        arch.add(ExternalInput(b.name(sensor), sensor_shapes[sensor]))
    centre = ((fovea[0] - 1) / 2, (fovea[1] - 1) / 2)
    arch.add(GaussInput(b.name("fovea.centre"), fovea, p.fovea_amplitude, centre, p.fovea_sigma))
    add_cues(b)
    add_priority(b)
    add_saccade(b)
    add_attention(b)
    add_match(b)
    add_outcome(b)

    n_concepts = len(vocabulary.object_concepts())
    inputs = {
        "task": InputPort(b.name("search"), couplings=(gain(p.task_gain),), shape=()),
        "cue_colour": InputPort(
            b.name("cue_colour"), couplings=(WeightMatrix(concept_to_hue(p)),), shape=(n_concepts,)
        ),
        "cue_shape": InputPort(
            b.name("cue_shape"),
            couplings=(WeightMatrix(concept_to_shape(p)),),
            shape=(n_concepts,),
        ),
        "recall": InputPort(b.name("priority"), couplings=(gain(p.recall_gain),), shape=table),
    }
    ports = {
        "match": ("search_cos", ()),
        "failure": ("failure", ()),
        "attended_location": ("attended_location", table),
        "attended_place": ("attended_place", table),  # one spot per attended object
        "attended_colour": ("attended_colour", (n_hue,)),
        "attended_shape": ("attended_shape", (n_shape,)),
        "attended_height": ("attended_height", (n_height,)),
        "attended_orientation": ("attended_orientation", (p.orientation_samples,)),
        "priority": ("priority", table),
        "last_view": ("last_view", table),  # the relation network's occupied places
        "saccade_target": ("saccade.target", table),
        "fixation": ("saccade.cos", ()),
        "mismatch": ("mismatch", ()),
        "attention": ("fvf", fovea),  # the attentional foreground (scene memory's "attending")
        "cue_colour": ("cue_colour", (n_hue,)),  # the searched hue (scene memory's recall cue)
    }
    outputs = {k: OutputPort(b.name(e), shape=s) for k, (e, s) in ports.items()}
    return Perception(prefix, grid, p, inputs, outputs, {s: b.name(s) for s in SENSORS})
