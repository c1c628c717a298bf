"""Spatial relations (MODEL.md 6.3): the registry's geometry, and the sub-network driven
through its ports with scripted inputs (and once through the index memory)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy import ndimage

from intentio.agent.index_memory import build_index_memory, recall_over_indices
from intentio.agent.parameters import RelationParameters
from intentio.agent.ports import OutputPort, wire
from intentio.agent.relations import (
    RELATION_TABLE,
    build_relations,
    distance_to_ideal,
    relation_holds,
    relation_selection,
    relation_templates,
    template_offsets,
)
from intentio.agent.table_grid import TableGrid
from intentio.dft import Architecture, ExternalInput
from intentio.plans import RELATIONS, object_concepts

GRID = TableGrid.over_table((0.6, 0.5), resolution=0.01)
PARAMS = RelationParameters()
REFERENCE = (-0.02, -0.05)  # the green plate of the Figure-1 scene
DT = 5.0
# where each relation must put the target, as the robot sees the table (it looks along +x)
AXES = {
    "left_of": (0.0, 1.0),
    "right_of": (0.0, -1.0),
    "in_front_of": (-1.0, 0.0),
    "behind": (1.0, 0.0),
}


# -- geometry -------------------------------------------------------------------------------
def test_registry_has_one_entry_per_vocabulary_relation_in_order():
    assert tuple(RELATION_TABLE) == RELATIONS


@pytest.mark.parametrize("relation", list(AXES))
def test_directional_relations_hold_on_their_side_of_the_table_frame(relation):
    ax, ay = AXES[relation]
    ref = np.array([0.05, -0.03])
    d = PARAMS.preferred_distance
    assert relation_holds(relation, ref + d * np.array([ax, ay]), ref)
    assert not relation_holds(relation, ref - d * np.array([ax, ay]), ref)  # opposite side
    assert not relation_holds(relation, ref + d * np.array([ay, ax]), ref)  # 90 deg off
    # 25 deg off the axis still holds, 35 deg does not
    for degrees, expected in ((25, True), (35, False)):
        angle = math.atan2(ay, ax) + math.radians(degrees)
        assert (
            relation_holds(relation, ref + d * np.array([math.cos(angle), math.sin(angle)]), ref)
            is expected
        )
    assert not relation_holds(relation, ref + 0.05 * np.array([ax, ay]), ref)  # too close
    assert not relation_holds(relation, ref + 0.3 * np.array([ax, ay]), ref)  # too far
    assert distance_to_ideal(relation, ref + d * np.array([ax, ay]), ref) == pytest.approx(0.0)
    assert distance_to_ideal(relation, ref + (d + 0.02) * np.array([ax, ay]), ref) == (
        pytest.approx(0.02)
    )


def test_frame_left_is_plus_y_in_front_is_toward_the_robot():
    assert relation_holds("left_of", (0.0, 0.15), (0.0, 0.0))
    assert relation_holds("right_of", (0.0, -0.15), (0.0, 0.0))
    assert relation_holds("in_front_of", (-0.15, 0.0), (0.0, 0.0))
    assert relation_holds("behind", (0.15, 0.0), (0.0, 0.0))


def test_next_to_holds_on_any_side_one_to_two_widths_away():
    w = PARAMS.object_width
    for angle in np.linspace(0, 2 * math.pi, 8, endpoint=False):
        unit = np.array([math.cos(angle), math.sin(angle)])
        assert relation_holds("next_to", 1.5 * w * unit, (0, 0))
        assert not relation_holds("next_to", 0.5 * w * unit, (0, 0))
        assert not relation_holds("next_to", 2.5 * w * unit, (0, 0))
        assert distance_to_ideal("next_to", 1.7 * w * unit, (0, 0)) == pytest.approx(
            1.7 * w - PARAMS.preferred_distance
        )


def test_on_top_of_holds_only_at_the_reference():
    assert relation_holds("on_top_of", (0.11, 0.02, 0.05), (0.1, 0.0))  # z is ignored
    assert not relation_holds("on_top_of", (0.15, 0.0), (0.1, 0.0))
    assert distance_to_ideal("on_top_of", (0.13, 0.04), (0.1, 0.0)) == pytest.approx(0.05)


def test_unknown_relation_names_the_known_ones():
    with pytest.raises(ValueError, match="left_of"):
        relation_holds("above", (0, 0), (0, 0))


@pytest.mark.parametrize("relation", RELATIONS)
def test_templates_peak_where_the_relation_says(relation):
    templates = relation_templates(GRID, PARAMS)
    dx, dy = template_offsets(GRID, PARAMS)
    t = templates[RELATIONS.index(relation)]
    best = np.unravel_index(np.argmax(t), t.shape)
    offset = np.array([dx[best], dy[best]])
    assert t.max() == pytest.approx(1.0, abs=0.05)
    if relation == "on_top_of":
        assert np.allclose(offset, 0.0)
    else:
        assert t[t.shape[0] // 2, t.shape[1] // 2] == 0.0  # nothing at zero offset (cedar)
        assert np.hypot(*offset) == pytest.approx(PARAMS.preferred_distance, abs=0.015)
        assert relation_holds(relation, offset, (0.0, 0.0))
    if relation == "next_to":  # a ring: as strong on every side
        angles = np.linspace(0, 2 * math.pi, 12, endpoint=False)
        d = PARAMS.preferred_distance
        ring = RELATION_TABLE["next_to"].template(d * np.cos(angles), d * np.sin(angles), PARAMS)
        assert np.allclose(ring, ring[0]) and ring[0] == pytest.approx(1.0, abs=0.02)


def test_relation_selection_picks_the_relation_concepts_in_order():
    concepts = object_concepts()
    production = np.zeros(len(concepts))
    production[concepts.index("green")] = 1.0
    production[concepts.index("behind")] = 1.0
    selection = relation_selection().build((len(concepts),), None, float)
    assert np.array_equal(selection(production), np.eye(len(RELATIONS))[RELATIONS.index("behind")])


# -- the sub-network through its ports ------------------------------------------------------
def disc(xy, radius: float) -> np.ndarray:
    """A footprint of output 1 (a recalled peak or an object in scene memory)."""
    rows, cols = np.indices(GRID.shape)
    r, c = GRID.to_samples(*xy)
    return (np.hypot(rows - r, cols - c) <= radius / GRID.resolution).astype(float)


def scripted(backend: str, seed: int = 1, prefix: str = "relations.", params=PARAMS):
    arch = Architecture(dt=DT, seed=seed, backend=backend)
    relations = build_relations(arch, GRID, params, prefix=prefix)
    for name, port in relations.inputs.items():
        arch.add(ExternalInput(f"test.{name}", port.shape))
        wire(arch, OutputPort(f"test.{name}"), port)
    return arch, relations


def select(arch, relation: str | None, boost: float = 1.0) -> None:
    arch["test.relation"].value = (
        np.eye(len(RELATIONS))[RELATIONS.index(relation)] if relation else 0.0
    )
    arch["test.boost"].value = boost


def peaks(output: np.ndarray) -> list[tuple[float, float]]:
    """Table (x, y) of every connected supra-threshold region."""
    labels, count = ndimage.label(output > 0.5)
    centres = ndimage.center_of_mass(output, labels, range(1, count + 1))
    return [tuple(float(v) for v in GRID.to_metres(r, c)) for r, c in centres]


def assert_placed(relation: str, place, reference) -> None:
    offset = np.subtract(place, reference)
    if relation == "on_top_of":
        assert np.hypot(*offset) <= GRID.resolution
        return
    if relation == "next_to":
        assert relation_holds(relation, place, reference)
        return
    axis = np.array(AXES[relation])
    assert offset @ axis > 0  # the correct half-plane
    deviation = math.degrees(math.acos(offset @ axis / np.hypot(*offset)))
    assert deviation <= 30.0


@pytest.mark.parametrize("relation", RELATIONS)
def test_each_relation_forms_one_peak_where_it_says(relation, fast_backend):
    arch, relations = scripted(fast_backend)
    arch["test.reference"].value = disc(REFERENCE, PARAMS.reference_radius)
    arch["test.occupied"].value = disc(REFERENCE, 0.07)  # the plate itself lies there
    select(arch, relation)
    arch.run(duration=800.0)
    found = peaks(arch[relations.outputs["location"].element].output)
    assert len(found) == 1
    assert_placed(relation, found[0], REFERENCE)
    assert arch[relations.outputs["cos"].element].output > 0.9


def test_occupied_place_is_skipped(fast_backend):
    arch, relations = scripted(fast_backend)
    obstacle = (REFERENCE[0], REFERENCE[1] + PARAMS.preferred_distance)  # just left of it
    arch["test.reference"].value = disc(REFERENCE, PARAMS.reference_radius)
    arch["test.occupied"].value = disc(REFERENCE, 0.07) + disc(obstacle, 0.035)
    select(arch, "left_of")
    arch.run(duration=1000.0)
    found = peaks(arch[relations.outputs["location"].element].output)
    assert len(found) == 1
    assert np.hypot(*np.subtract(found[0], obstacle)) >= 0.06  # not on the cube
    assert found[0][1] > REFERENCE[1] + 0.05  # still left of the plate
    # ... round the cube, not past it: the placement still holds (one to two object widths,
    # within 30 deg; the narrow cones of before put it 22 cm away)
    assert relation_holds("left_of", found[0], REFERENCE, PARAMS)
    assert arch[relations.outputs["cos"].element].output > 0.9


@pytest.mark.parametrize(
    "relation, reference, room",
    [("right_of", (0.05, -0.07), 0.045), ("left_of", (0.05, 0.11), 0.03)],
    ids=["18 cm from the edge", "14 cm from the edge"],
)
def test_a_place_beside_a_reference_near_the_edge_keeps_off_the_edge(
    relation, reference, room, fast_backend
):
    # the preferred place (15 cm beside the reference) lies 3 cm from the edge, or beyond it:
    # the placement moves in, and still holds (the window leaves 4 cm for the 14 cm case)
    arch, relations = scripted(fast_backend)
    arch["test.reference"].value = disc(reference, PARAMS.reference_radius)
    arch["test.occupied"].value = disc(reference, 0.07)
    select(arch, relation)
    arch.run(duration=1000.0)
    found = peaks(arch[relations.outputs["location"].element].output)
    assert len(found) == 1
    y_max = GRID.y_min + GRID.cols * GRID.resolution
    to_edge = found[0][1] - GRID.y_min if relation == "right_of" else y_max - found[0][1]
    assert to_edge >= room
    assert relation_holds(relation, found[0], reference, PARAMS)


@pytest.mark.parametrize(
    "relation, boost, reference",
    [(None, 1.0, True), ("left_of", 0.0, True), ("left_of", 1.0, False)],
    ids=["no relation", "no boost", "no reference"],
)
def test_no_peak_without_relation_boost_and_reference(relation, boost, reference, fast_backend):
    arch, relations = scripted(fast_backend)
    if reference:
        arch["test.reference"].value = disc(REFERENCE, PARAMS.reference_radius)
    arch["test.occupied"].value = disc((0.2, -0.12), 0.035)
    select(arch, relation, boost)
    arch.run(duration=1000.0)
    assert arch[relations.outputs["location"].element].output.max() < 0.5
    assert arch[relations.outputs["cos"].element].output < 0.1


@pytest.mark.parametrize("crowded", [False, True], ids=["a free place", "no free place"])
def test_the_condition_of_failure_comes_seconds_into_a_search_with_no_place(crowded, fast_backend):
    arch, relations = scripted(fast_backend)
    arch["test.reference"].value = disc(REFERENCE, PARAMS.reference_radius)
    left = (REFERENCE[0], REFERENCE[1] + 0.14)
    arch["test.occupied"].value = disc(REFERENCE, 0.07) + (disc(left, 0.16) if crowded else 0)
    select(arch, "left_of")
    arch["test.searching"].value = 1.0
    failure = relations.outputs["failure"].element
    crossed = None
    while arch.time < 10000.0 and (crossed is None or arch.time < crossed + 200.0):
        arch.run(duration=50.0)
        if crossed is None and arch[failure].output > 0.5:
            crossed = arch.time
    cos = float(arch[relations.outputs["cos"].element].output)
    if crowded:  # tau ln 6 = 7.2 s: far beyond the relation's CoS when there is a place
        assert cos < 0.1 and crossed is not None and 6000.0 <= crossed <= 8500.0
    else:
        assert cos > 0.9 and crossed is None
    # the action put off (~0.2 s in the agent): the search ends and the node resets before
    # the next action starts (~0.6 s), so it is not put off too
    arch["test.searching"].value = 0.0
    arch.run(duration=300.0)
    assert arch[failure].output < 0.1


def test_two_instances_coexist_under_their_prefixes(fast_backend):
    arch = Architecture(dt=DT, seed=1, backend=fast_backend)
    for prefix in ("left.", "right."):
        relations = build_relations(arch, GRID, PARAMS, prefix=prefix)
        ports = [*relations.inputs.values(), *relations.outputs.values()]
        assert all(port.element.startswith(prefix) for port in ports)
    assert all(name.startswith(("left.", "right.")) for name in arch.elements)
    arch.run(duration=200.0)
    fields = [e for e in arch.elements.values() if e.kind == "field"]
    assert max(float(e.output.max()) for e in fields) < 0.5  # nothing without input


def search_the_recorded_place(arch, urgency: bool) -> dict:
    """Set the relation inputs recorded in layout 13 of the trials (left of the green plate)
    and search the place; returns the recording."""
    recorded = np.load(Path(__file__).parent.parent / "data" / "layout13_relation.npz")
    # the occupancy field's recorded output is its own input where no reference cancels it
    arch["test.reference"].value = recorded["reference"]
    arch["test.occupied"].value = recorded["occupancy"]
    select(arch, "left_of")
    arch["test.searching"].value = 1.0
    arch["test.urgency"].value = 1.0 if urgency else 0.0
    return recorded


@pytest.mark.parametrize("urgency", [False, True], ids=["without urgency", "with urgency"])
def test_a_place_short_of_threshold_forms_seconds_into_the_search(urgency, fast_backend):
    """The relation inputs recorded while layout 13 of the trials searched a place left of the
    green plate: the plate recalled 4 cm off its footprint, so its uncancelled rim and the
    objects round it leave only the window's rim, 0.3-0.6 below threshold (the recorded
    search gave up after 7.2 s). The urgency's growing boost forms the peak a second or two
    into the search; index memory holds what the CoS writes."""
    arch, relations = scripted(fast_backend)
    memory = build_index_memory(arch, GRID, 2)
    arch.add(ExternalInput("test.index", (2,)))
    wire(arch, OutputPort("test.index"), memory.inputs["index"])
    wire(arch, relations.outputs["location"], memory.inputs["location"])
    wire(arch, relations.outputs["cos"], memory.inputs["gate"])
    recorded = search_the_recorded_place(arch, urgency)
    arch["test.index"].value = np.array([1.0, 0.0])
    cos = arch[relations.outputs["cos"].element]
    found = None
    while arch.time < 8000.0 and found is None:
        arch.run(duration=50.0)
        found = arch.time if cos.output > 0.5 else None
    if not urgency:
        assert found is None
        assert arch[relations.outputs["failure"].element].output > 0.5  # given up
        return
    assert found is not None and 800.0 <= found <= 3000.0  # the usual CoS: 0.3-0.5 s
    place = peaks(arch[relations.outputs["location"].element].output)
    assert len(place) == 1
    plate = tuple(GRID.to_metres(*ndimage.center_of_mass(recorded["reference"])))
    assert relation_holds("left_of", place[0], plate, PARAMS)
    arch.run(duration=100.0)  # the match; then the search ends, the location peak decays
    for name in ("boost", "searching", "urgency", "index"):
        arch[f"test.{name}"].value = 0.0
    arch.run(duration=2000.0)
    assert cos.output < 0.1
    written = peaks(arch[memory.outputs["memory"].element].output[0])
    assert len(written) == 1 and np.hypot(*np.subtract(written[0], place[0])) <= 0.02


def _peak_at_the_cos(params: RelationParameters, seed: int, backend: str) -> int:
    """Samples of the location peak above 0.5 when the CoS crosses 0.5, on the recorded inputs
    of layout 13 with the urgency on (the field is driven slowly through threshold)."""
    arch, relations = scripted(backend, seed=seed, params=params)
    search_the_recorded_place(arch, urgency=True)
    cos = arch[relations.outputs["cos"].element]
    while arch.time < 5000.0 and cos.output <= 0.5:
        arch.run(duration=DT)
    assert cos.output > 0.5
    return int((arch[relations.outputs["location"].element].output > 0.5).sum())


def test_the_cos_waits_for_a_peak_not_a_crossing_by_a_hair(fast_backend):
    """The CoS on the location's largest output (gain 7, as before) fired with as few as two
    samples above threshold (layout 5: the written spot was too small for index memory to
    hold); read through the blur it waits until the peak covers a dozen samples or more."""
    seeds = range(1, 5)
    blurred = [_peak_at_the_cos(PARAMS, s, fast_backend) for s in seeds]
    # driven slowly through threshold, as before the urgency also boosted the template
    on_the_max = RelationParameters(cos_sigma=0.0, cos_gain=7.0, urgency_template_boost=0.0)
    hair = [_peak_at_the_cos(on_the_max, s, fast_backend) for s in seeds]
    assert min(blurred) >= 12, blurred
    assert min(hair) < 8, hair


# -- the full chain with the index memory ----------------------------------------------------
def test_relational_location_is_written_into_index_memory(fast_backend):
    """The plate's location is written into slice 1; recalled through the ``relation`` reader
    it is the reference; the left_of peak's CoS writes that place into slice 2 (the
    relational object), which keeps it when the relation concept goes off (the conceptual
    structure moves on after the match) and the location peak decays."""
    n_o = 4
    arch = Architecture(dt=DT, seed=2, backend=fast_backend)
    memory = build_index_memory(arch, GRID, n_o, readers=("relation",))
    relations = build_relations(arch, GRID, PARAMS)
    for name, shape in [
        ("index", (n_o,)),
        ("location", GRID.shape),
        ("gate", ()),
        ("read", (n_o,)),
        ("production", (len(object_concepts()),)),
        ("boost", ()),
    ]:
        arch.add(ExternalInput(f"test.{name}", shape))
    wire(arch, OutputPort("test.index"), memory.inputs["index"])
    wire(arch, OutputPort("test.location"), memory.inputs["location"])
    wire(arch, OutputPort("test.gate"), memory.inputs["gate"])
    wire(arch, OutputPort("test.read"), memory.inputs["read.relation"])
    # as the conceptual structure's object production will be wired
    wire(arch, OutputPort("test.production"), relations.inputs["relation"], relation_selection())
    wire(arch, OutputPort("test.boost"), relations.inputs["boost"])
    wire(
        arch,
        memory.outputs["recall.relation"],
        relations.inputs["reference"],
        recall_over_indices(n_o, GRID),
    )
    wire(arch, relations.outputs["location"], memory.inputs["location"])
    wire(arch, relations.outputs["cos"], memory.inputs["gate"])
    # the search stand-in writes the plate into slice 1
    rows, cols = np.indices(GRID.shape)
    r, c = GRID.to_samples(*REFERENCE)
    arch["test.index"].value = np.eye(n_o)[1]
    arch["test.location"].value = np.exp(-((rows - r) ** 2 + (cols - c) ** 2) / (2 * 1.5**2))
    arch["test.gate"].value = 1.0
    arch.run(duration=400.0)
    for name in ("index", "location", "gate"):
        arch[f"test.{name}"].value = 0.0
    # Place: recall the reference, select left_of, boost; the relational object is index 2
    arch["test.read"].value = np.eye(n_o)[1]
    arch["test.index"].value = np.eye(n_o)[2]
    production = np.zeros(len(object_concepts()))
    production[[object_concepts().index(c) for c in ("green", "plate", "left_of")]] = 1.0
    arch["test.production"].value = production
    arch["test.boost"].value = 1.0
    cos = arch[relations.outputs["cos"].element]
    for _ in range(40):
        arch.run(duration=25.0)
        if cos.output > 0.5:
            break
    assert cos.output > 0.5
    location = peaks(arch[relations.outputs["location"].element].output)
    assert len(location) == 1
    assert_placed("left_of", location[0], REFERENCE)
    # the match lets the conceptual structure move on: the relation concept goes off
    arch.run(duration=150.0)
    arch["test.production"].value = 0.0  # Place is still on
    arch["test.index"].value = 0.0
    arch.run(duration=600.0)
    assert cos.output < 0.1  # the location peak is gone ...
    stored = arch["index_memory.field"].output
    written = peaks(stored[2])
    assert len(written) == 1  # ... but slice 2 holds it
    assert np.hypot(*np.subtract(written[0], location[0])) <= GRID.resolution
    reference = peaks(stored[1])
    assert np.hypot(*np.subtract(reference[0], REFERENCE)) <= GRID.resolution  # untouched
    assert peaks(stored[0]) == [] and peaks(stored[3]) == []


def test_parameters_refuse_a_transform_that_fires_without_the_boost():
    with pytest.raises(ValueError, match="below threshold"):
        RelationParameters(transform_amplitude=5.5)
    with pytest.raises(ValueError, match="object widths"):
        RelationParameters(preferred_distance=0.3)
    with pytest.raises(ValueError, match="window_floor"):
        RelationParameters(window_floor=1.0)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_with_the_window_blocked_the_urgency_places_near_the_ideal_place(seed, fast_backend):
    # a plate on the ideal place left of the reference (layout 34 of the trials): no place in
    # the window; the urgency forms one where the relation's preference is highest among the
    # free places, not wherever noise puts it (33 and 48 cm from the ideal place before)
    arch, relations = scripted(fast_backend, seed=seed)
    ideal = (REFERENCE[0], REFERENCE[1] + PARAMS.preferred_distance)
    arch["test.reference"].value = disc(REFERENCE, PARAMS.reference_radius)
    arch["test.occupied"].value = disc(REFERENCE, 0.07) + disc(ideal, 0.075)
    select(arch, "left_of")
    arch["test.searching"].value = 1.0
    location = arch[relations.outputs["location"].element]
    arch.run(duration=1000.0)
    assert location.output.max() < 0.5  # the window holds no place
    arch["test.urgency"].value = 1.0
    cos = arch[relations.outputs["cos"].element]
    while arch.time < 6000.0 and cos.output <= 0.5:
        arch.run(duration=50.0)
    assert cos.output > 0.5
    place = peaks(location.output)
    assert len(place) == 1
    assert np.subtract(place[0], REFERENCE)[1] > 0.05  # on the left, beside the plate
    assert np.hypot(*np.subtract(place[0], ideal)) <= 0.16
