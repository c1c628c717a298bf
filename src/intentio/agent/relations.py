"""Spatial relations: "left of the green plate" as one place on the table (MODEL.md 6).

Frame: as the robot sees the table from its base, looking along +x: ``left_of`` = +y,
``right_of`` = -y, ``in_front_of`` = -x (toward the robot), ``behind`` = +x; ``next_to`` =
beside the reference on any side, one to two object widths away; ``on_top_of`` = on the
reference itself.

:data:`RELATION_TABLE` has one entry per relation concept of the vocabulary. Each entry gives
its spatial template (cedar's ``SpatialTemplate``: a Gaussian over the direction angle and the
log distance of an offset from the reference, zero at zero offset, here cut off by logistic
edges at a window inside the geometry that judges it; a flat angle makes a ring;
``on_top_of`` is a Gaussian spot at zero offset) and the geometry that judges a placement from
ground truth (:func:`relation_holds`, :func:`distance_to_ideal`).

The sub-network (:func:`build_relations`), all on one :class:`TableGrid`:

``template`` (K x K offsets, input-driven, logistic)
    The relation concepts (input ``relation``, one value per relation in vocabulary order:
    the conceptual structure's ``object`` production through :func:`relation_selection`)
    drive it through a weight matrix whose columns are the templates, so the active relation
    node gates its own template in. Its output is the kernel of the coordinate transform.
``reference`` (rows x cols, input-driven)
    The reference object's location (input ``reference``: index memory's ``recall.relation``
    contracted with ``recall_over_indices``).
``occupancy`` (rows x cols, input-driven)
    The footprints of the objects on the table (input ``occupied``, ~1 over each object) less
    the reference's own place, so ``on_top_of`` is not blocked by the object it names.
``location`` (rows x cols, selective: local excitation, global inhibition)
    reference * template (``FieldConvolution``, the neural coordinate transform: the template
    moved to the reference, "the region left of the plate"), minus the blurred occupancy (the
    placed object's centre keeps its radius away from other objects) and the table's edge,
    plus the Place boost
    (input ``boost``, 0-D). The transform alone stays below threshold; with the boost one
    peak forms.
``cos`` (node)
    On while ``location`` holds a peak (its output blurred, so it must cover a few cm^2).
    Meant to gate the index-memory write of the relational object (``gate`` = cos,
    ``location`` = location, ``index`` = its object index) and to be that object's match for
    the conceptual structure.
``failure`` (node, slow)
    The condition of failure: a relational location searched (input ``searching``, 0-D) for
    seconds without a CoS, so the table has no place for it now (crowded by other objects).
    Meant as the conceptual structure's dissatisfaction: the action is put off.
``urgency`` (node, graded)
    Driven by the same search (input ``urgency``), it rises over a second or two and adds a
    growing boost to ``location``: a place that the transform leaves just short of threshold
    (at the window's rim, beside an object or the edge) forms a peak a second or two into the
    search, before the condition of failure gives the place up. It boosts ``template`` too,
    where the templates keep a floor of their preference outside the relation's window: with
    the window blocked or off the table, the place that forms is the free one nearest the
    ideal place, not one that noise picks anywhere on the table.

Wire ``occupied`` from the objects on the table (in the agent: perception's last view), not
from index memory's relational slices: the written location would then inhibit itself.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.signal

from intentio.dft import (
    AbsSigmoid,
    Architecture,
    Convolution,
    ExpSigmoid,
    ExternalInput,
    FieldConvolution,
    GaussKernel,
    NeuralField,
    Projection,
    StaticGain,
    WeightMatrix,
)
from intentio.plans import RELATIONS, object_concepts

from .parameters import RelationParameters
from .ports import InputPort, OutputPort
from .table_grid import TableGrid


def _wrapped(angle):
    """An angle (array) wrapped into (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(angle, float), 2 * np.pi)


def _inside(value, limit, softness):
    """A logistic step from 0 below ``limit`` to 1 above it, ``softness`` wide."""
    with np.errstate(over="ignore"):
        return 1.0 / (1.0 + np.exp((limit - np.asarray(value, float)) / softness))


@dataclass(frozen=True)
class SpatialRelation:
    """One relation concept: where it puts a target relative to its reference."""

    name: str
    # axis in the table frame (rad from +x toward +y); None: any direction (a ring)
    direction: float | None
    beside: bool = True  # False: on the reference itself (a spot at zero offset)

    def template(self, dx: np.ndarray, dy: np.ndarray, p: RelationParameters) -> np.ndarray:
        """Template value (peak 1) at offsets (dx, dy) m from the reference."""
        distance = np.hypot(dx, dy)
        if not self.beside:
            return np.exp(-(distance**2) / (2 * p.spot_sigma**2))
        with np.errstate(divide="ignore"):
            log_ratio = np.log(distance / p.preferred_distance)
        radial = p.radial_sigma if self.direction is not None else p.ring_radial_sigma
        preference = np.exp(-(log_ratio**2) / (2 * radial**2))
        window = _inside(distance, p.object_width + p.window_margin, p.window_softness)
        window = window * _inside(
            -distance, -2 * p.object_width + p.window_margin, p.window_softness
        )
        if self.direction is not None:
            angle = _wrapped(np.arctan2(dy, dx) - self.direction)
            preference = preference * np.exp(-(angle**2) / (2 * p.angular_sigma**2))
            window = window * _inside(-np.abs(angle), -p.window_angle, p.window_angle_softness)
        value = preference * (p.window_floor + (1 - p.window_floor) * window)
        return np.where(distance > 0, value, 0.0)

    def distance_to_ideal(self, offset: np.ndarray, p: RelationParameters) -> float:
        """Distance (m) of a target at ``offset`` from the reference to the nearest ideal
        place: the reference itself, the circle at the preferred distance, or the point at
        the preferred distance along the axis."""
        distance = float(np.hypot(*offset))
        if not self.beside:
            return distance
        if self.direction is None:
            return abs(distance - p.preferred_distance)
        axis = p.preferred_distance * np.array([math.cos(self.direction), math.sin(self.direction)])
        return float(np.hypot(*(offset - axis)))

    def holds(self, offset: np.ndarray, p: RelationParameters) -> bool:
        """Whether a target at ``offset`` (m) from the reference satisfies the relation."""
        distance = float(np.hypot(*offset))
        if not self.beside:
            return distance <= p.on_top_tolerance
        if not p.object_width <= distance <= 2 * p.object_width:
            return False
        if self.direction is None:
            return True
        deviation = abs(float(_wrapped(math.atan2(offset[1], offset[0]) - self.direction)))
        return deviation <= p.angular_tolerance


RELATION_TABLE: dict[str, SpatialRelation] = {
    r.name: r
    for r in (
        SpatialRelation("on_top_of", None, beside=False),
        SpatialRelation("left_of", math.pi / 2),
        SpatialRelation("right_of", -math.pi / 2),
        SpatialRelation("in_front_of", math.pi),
        SpatialRelation("behind", 0.0),
        SpatialRelation("next_to", None),
    )
}
if tuple(RELATION_TABLE) != RELATIONS:  # pragma: no cover - guards the vocabulary's order
    raise RuntimeError(
        f"RELATION_TABLE {tuple(RELATION_TABLE)} must list the vocabulary's relations "
        f"{RELATIONS} in their order"
    )


def spatial_relation(name: str) -> SpatialRelation:
    """The registry entry of a relation concept (ValueError naming the known ones)."""
    try:
        return RELATION_TABLE[name]
    except KeyError:
        raise ValueError(
            f"unknown relation {name!r}; relations: {', '.join(RELATION_TABLE)}"
        ) from None


def _offset(target_xy: Sequence[float], reference_xy: Sequence[float]) -> np.ndarray:
    return np.asarray(target_xy[:2], float) - np.asarray(reference_xy[:2], float)


def relation_holds(
    relation: str,
    target_xy: Sequence[float],
    reference_xy: Sequence[float],
    params: RelationParameters | None = None,
) -> bool:
    """Whether a target at ``target_xy`` stands in ``relation`` to a reference at
    ``reference_xy`` (table metres): ``on_top_of`` within ``on_top_tolerance`` of its centre;
    the others one to two object widths away (centre to centre), the directional ones within
    ``angular_tolerance`` of their axis."""
    p = params or RelationParameters()
    return spatial_relation(relation).holds(_offset(target_xy, reference_xy), p)


def distance_to_ideal(
    relation: str,
    target_xy: Sequence[float],
    reference_xy: Sequence[float],
    params: RelationParameters | None = None,
) -> float:
    """Distance (m) from a target at ``target_xy`` to the ideal place of ``relation`` to a
    reference at ``reference_xy`` (see :meth:`SpatialRelation.distance_to_ideal`)."""
    p = params or RelationParameters()
    return spatial_relation(relation).distance_to_ideal(_offset(target_xy, reference_xy), p)


def edge_nearness(grid: TableGrid, sigma: float) -> np.ndarray:
    """How near each table-grid sample is to the table's edge: exp(-d^2 / 2 sigma^2) of its
    distance d (m) to the nearest edge (1 at the edge)."""
    rows, cols = np.indices(grid.shape)
    x, y = grid.to_metres(rows, cols)
    x_max = grid.x_min + grid.rows * grid.resolution
    y_max = grid.y_min + grid.cols * grid.resolution
    room = np.minimum.reduce([x - grid.x_min, x_max - x, y - grid.y_min, y_max - y])
    return np.exp(-(room**2) / (2 * sigma**2))


def template_offsets(grid: TableGrid, params: RelationParameters) -> tuple[np.ndarray, np.ndarray]:
    """Offsets (dx, dy) m of the template field's samples; the centre sample is zero offset
    (rows along x, columns along y, as the table grid)."""
    half = round(params.template_radius / grid.resolution)
    steps = np.arange(-half, half + 1) * grid.resolution
    return np.meshgrid(steps, steps, indexing="ij")


def relation_templates(grid: TableGrid, params: RelationParameters) -> np.ndarray:
    """The templates of all relations, (n_relations, K, K), in vocabulary order."""
    dx, dy = template_offsets(grid, params)
    return np.stack([r.template(dx, dy, params) for r in RELATION_TABLE.values()])


def relation_selection(concepts: Sequence[str] | None = None) -> WeightMatrix:
    """The fixed map from object-concept nodes (``object_concepts()`` order) to the relation
    concepts in vocabulary order: wire the conceptual structure's ``object`` output through it
    into the ``relation`` input."""
    concepts = tuple(object_concepts() if concepts is None else concepts)
    missing = [r for r in RELATION_TABLE if r not in concepts]
    if missing:
        raise ValueError(f"relation_selection: concepts lack the relations {missing}")
    matrix = np.zeros((len(RELATION_TABLE), len(concepts)))
    for row, name in enumerate(RELATION_TABLE):
        matrix[row, concepts.index(name)] = 1.0
    return WeightMatrix(matrix)


def _mean_transform_peak(templates: np.ndarray, grid: TableGrid, p: RelationParameters) -> float:
    """Mean over the relations of the peak of a model reference peak (a disc of
    ``reference_radius``, output 1) convolved with the template field's output for that
    relation: the transform gain divides by it, so the transform peaks at about
    ``transform_amplitude`` whichever relation is selected."""
    outputs = ExpSigmoid(beta=p.template_beta)(
        p.template_resting_level + p.template_gain * templates
    )
    radius = p.reference_radius / grid.resolution
    half = math.ceil(radius)
    rows, cols = np.mgrid[-half : half + 1, -half : half + 1]
    disc = (np.hypot(rows, cols) <= radius).astype(float)
    return float(np.mean([scipy.signal.fftconvolve(disc, t).max() for t in outputs]))


@dataclass(frozen=True)
class Relations:
    """Handle of the spatial-relation sub-network inside an architecture."""

    prefix: str
    grid: TableGrid
    relations: tuple[str, ...]
    inputs: dict[str, InputPort]
    outputs: dict[str, OutputPort]


def build_relations(
    arch: Architecture,
    grid: TableGrid,
    params: RelationParameters | None = None,
    prefix: str = "relations.",
) -> Relations:
    """Add the spatial-relation sub-network under ``prefix``; return its ports."""
    p = params or RelationParameters()
    templates = relation_templates(grid, p)
    count, size = templates.shape[0], templates.shape[1]
    template, reference = prefix + "template", prefix + "reference"
    occupancy, location, cos = prefix + "occupancy", prefix + "location", prefix + "cos"
    sigmoid = AbsSigmoid(beta=p.beta)

    def input_driven(name: str, sizes: tuple[int, ...], **options) -> None:
        settings = dict(tau=p.input_tau, resting_level=p.resting_level, sigmoid=sigmoid)
        settings.update(options)
        arch.add(NeuralField(name, sizes=sizes, input_noise_gain=0.0, **settings))

    input_driven(
        template,
        (size, size),
        resting_level=p.template_resting_level,
        sigmoid=ExpSigmoid(beta=p.template_beta),
    )
    input_driven(reference, grid.shape)
    input_driven(occupancy, grid.shape)
    input_driven(cos, (), tau=p.cos_tau)
    failure = prefix + "failure"
    input_driven(failure, (), tau=p.failure_tau)
    urgency = prefix + "urgency"
    input_driven(urgency, (), tau=p.urgency_tau, sigmoid=ExpSigmoid(beta=p.urgency_beta))
    arch.add(
        NeuralField(
            location,
            sizes=grid.shape,
            tau=p.tau,
            resting_level=p.resting_level,
            sigmoid=sigmoid,
            lateral_kernels=[
                GaussKernel(p.excitation, sigmas=(p.excitation_sigma / grid.resolution,) * 2)
            ],
            global_inhibition=p.global_inhibition,
            input_noise_gain=p.noise,
        )
    )
    transform_gain = p.transform_amplitude / _mean_transform_peak(templates, grid, p)
    arch.connect(reference, location, FieldConvolution(template), StaticGain(transform_gain))
    blur = Convolution(GaussKernel(1.0, sigmas=(p.occupancy_sigma / grid.resolution,) * 2))
    arch.connect(reference, occupancy, StaticGain(-p.occupancy_gain))
    arch.connect(occupancy, location, blur, StaticGain(-p.occupancy_inhibition))
    edge = arch.add(ExternalInput(prefix + "table_edge", grid.shape))
    edge.value = edge_nearness(grid, p.edge_sigma)
    arch.connect(edge, location, StaticGain(-p.edge_inhibition))
    # the CoS reads the peak blurred: a crossing by a hair (one sample) is not yet a place
    peak_size = Convolution(GaussKernel(1.0, sigmas=(p.cos_sigma / grid.resolution,) * 2))
    arch.connect(
        location, cos, peak_size, Projection((None, None), (), "max"), StaticGain(p.cos_gain)
    )
    arch.connect(cos, failure, StaticGain(-p.failure_cos_inhibition))
    arch.connect(urgency, location, Projection((), grid.shape), StaticGain(p.urgency_boost))
    arch.connect(
        urgency, template, Projection((), (size, size)), StaticGain(p.urgency_template_boost)
    )
    weights = p.template_gain * templates.reshape(count, -1).T
    inputs = {
        "relation": InputPort(
            template, couplings=(WeightMatrix(weights, (size, size)),), shape=(count,)
        ),
        "reference": InputPort(
            reference, couplings=(StaticGain(p.reference_gain),), shape=grid.shape
        ),
        "occupied": InputPort(
            occupancy, couplings=(StaticGain(p.occupancy_gain),), shape=grid.shape
        ),
        "boost": InputPort(
            location, couplings=(Projection((), grid.shape), StaticGain(p.boost_gain)), shape=()
        ),
        "searching": InputPort(failure, couplings=(StaticGain(p.failure_gain),), shape=()),
        "urgency": InputPort(urgency, couplings=(StaticGain(p.urgency_gain),), shape=()),
    }
    outputs = {
        "location": OutputPort(location, shape=grid.shape),
        "cos": OutputPort(cos),
        "failure": OutputPort(failure),
        "template": OutputPort(template, shape=(size, size)),
        "reference": OutputPort(reference, shape=grid.shape),
    }
    return Relations(prefix, grid, tuple(RELATION_TABLE), inputs, outputs)
