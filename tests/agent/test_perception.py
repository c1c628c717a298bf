"""Perception & attention driven through its sensor inputs with scripted values (no world):
one object on the table, seen at the fovea once the saccade CoS fires (MODEL.md 4.3 test 5,
match / mismatch, the condition of failure, the builder's contract)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from intentio.agent.parameters import PerceptionParameters
from intentio.agent.perception import build_perception
from intentio.agent.ports import OutputPort, wire
from intentio.agent.search import cue_vector
from intentio.agent.table_grid import TableGrid
from intentio.dft import Architecture, Boost, ExternalInput
from intentio.plans import vocabulary
from intentio.world import SHAPES, hue_degrees

GRID = TableGrid.over_table((0.6, 0.5), 0.01)
P = PerceptionParameters()


def network(cue=(None, None), task=True, prefix="perception.", backend="numpy"):
    arch = Architecture(dt=5.0, seed=2, backend=backend)
    perception = build_perception(arch, GRID, P, prefix=prefix)
    production = arch.add(ExternalInput(prefix + "test.production", (len(cue_vector(None, None)),)))
    production.value = cue_vector(*cue)
    arch.add(Boost(prefix + "test.task", strength=1.0 if task else 0.0))
    wire(arch, OutputPort(prefix + "test.production"), perception.inputs["cue_colour"])
    wire(arch, OutputPort(prefix + "test.production"), perception.inputs["cue_shape"])
    wire(arch, OutputPort(prefix + "test.task"), perception.inputs["task"])
    arch.add(ExternalInput(prefix + "test.recall", GRID.shape))
    wire(arch, OutputPort(prefix + "test.recall"), perception.inputs["recall"])
    arch[perception.sensors["table.view"]].value = np.ones(GRID.shape)  # all of it seen
    return arch, perception


def blob(shape, centre, radius):
    rows, cols = np.indices(shape)
    return ((rows - centre[0]) ** 2 + (cols - centre[1]) ** 2 <= radius**2).astype(float)


def show_object(arch, perception, colour, shape, at=(0.1, 0.05), seen=True):
    """Script the sensors: one object of ``colour`` and ``shape`` at table point ``at``, the
    camera resting on it (gaze there, no motion) and the object at the fovea."""
    s = perception.sensors
    r, c = GRID.to_samples(*at)
    if seen:
        arch[s["table.saliency"]].value = blob(GRID.shape, (r, c), 3)
    rows, cols = np.indices(GRID.shape)
    arch[s["table.gaze"]].value = np.exp(-((rows - r) ** 2 + (cols - c) ** 2) / (2 * 1.5**2))
    fovea = tuple(P.fovea_window)
    mask = blob(fovea, ((fovea[0] - 1) / 2, (fovea[1] - 1) / 2), 5)
    arch[s["fovea.saliency"]].value = mask
    hue = np.arange(P.hue_samples)
    d = np.abs(hue - hue_degrees(colour) / 360 * P.hue_samples)
    code = np.exp(-(np.minimum(d, P.hue_samples - d) ** 2) / (2 * 1.5**2))
    arch[s["fovea.hue"]].value = mask[..., None] * code
    arch[s["fovea.shape"]].value = mask[..., None] * np.eye(len(SHAPES))[SHAPES.index(shape)]
    heights = (np.arange(P.height_samples) + 0.5) * P.height_range / P.height_samples
    arch[s["fovea.height"]].value = mask[..., None] * np.exp(-((heights - 0.045) ** 2) / 2e-4)
    periphery_hue = np.zeros((*P.periphery, P.hue_samples))
    arch[s["periphery.hue"]].value = periphery_hue


def out(arch, perception, name):
    return arch[perception.element(name)].output


@pytest.mark.parametrize("colour", ["orange", "yellow", "blue", "magenta"])
def test_attended_colour_has_one_peak_at_the_object_hue(colour):
    arch, perception = network(cue=(colour, "cube"))  # found: attention stays on it
    show_object(arch, perception, colour, "cube")
    arch.run(duration=600.0)
    assert out(arch, perception, "saccade.cos") > 0.5  # fixated
    colour_out = out(arch, perception, "attended_colour")
    above = colour_out > 0.5
    runs = int(np.sum(above & ~np.roll(above, 1)))
    assert runs == 1
    hues = np.flatnonzero(above) * 360 / P.hue_samples
    error = (hues.mean() - hue_degrees(colour) + 180) % 360 - 180
    assert abs(error) <= 360 / P.hue_samples
    shape_out = out(arch, perception, "attended_shape")
    assert np.flatnonzero(shape_out > 0.5).tolist() == [SHAPES.index("cube")]
    height_peak = np.flatnonzero(out(arch, perception, "attended_height") > 0.5)
    assert height_peak.size and abs(height_peak.mean() - 4) <= 1  # 4.5 cm in 1 cm samples


@pytest.mark.parametrize(
    "shown, found",
    [(("orange", "cube"), True), (("yellow", "cube"), False), (("orange", "sphere"), False)],
)
def test_search_cos_only_when_colour_and_shape_match(shown, found):
    arch, perception = network(cue=("orange", "cube"))
    show_object(arch, perception, *shown)
    match = mismatch = False
    for _ in range(40):
        arch.run(duration=20.0)
        match |= bool(out(arch, perception, "search_cos") > 0.5)
        mismatch |= bool(out(arch, perception, "mismatch") > 0.5)
    assert match is found
    assert mismatch is not found


def test_mismatch_inhibits_the_attended_object_only():
    arch, perception = network(cue=("orange", "cube"))
    show_object(arch, perception, "yellow", "cube", at=(0.1, 0.05))
    other = blob(GRID.shape, GRID.to_samples(-0.1, -0.1), 3)
    s = perception.sensors
    arch.run(duration=200.0)  # the cube (cued shape) is selected first ...
    # ... then a second, merely salient object appears elsewhere
    arch[s["table.saliency"]].value = arch[s["table.saliency"]].value + other
    # the FVF's table footprint: what the host's remap gives while the object is attended
    for _ in range(40):
        arch[s["attended_location"]].value = blob(GRID.shape, GRID.to_samples(0.1, 0.05), 2) * (
            out(arch, perception, "fvf").max() > 0.5
        )
        arch.run(duration=20.0)
    ior = out(arch, perception, "ior")
    assert ior[blob(GRID.shape, GRID.to_samples(0.1, 0.05), 2) > 0].min() > 0.5
    assert ior[other > 0].max() < 0.5
    # the priority map moves on to the other object
    assert GRID.centroid(out(arch, perception, "priority")) == pytest.approx((-0.1, -0.1), abs=0.02)


def test_failure_node_ends_a_search_with_nothing_to_find():
    arch, perception = network(cue=("orange", "cube"))
    times = []
    for step in range(60):
        arch.run(duration=20.0)
        if out(arch, perception, "failure") > 0.5:
            times.append((step + 1) * 20)
    assert times and 200 <= times[0] <= 800
    arch.run(duration=200.0)
    assert out(arch, perception, "saccade.intention") < 0.5
    assert out(arch, perception, "failure") > 0.5  # stays: the search is over


def test_a_search_with_nothing_in_view_looks_where_it_has_not_looked():
    # the far third of the table was never in view: the search does not fail, it saccades
    # there; once that part has been in view too, it fails
    arch, perception = network(cue=("orange", "cube"))
    view = np.ones(GRID.shape)
    view[GRID.to_samples(0.1, 0.0)[0].astype(int) :, :] = 0.0
    arch[perception.sensors["table.view"]].value = view
    arch.run(duration=800.0)
    assert out(arch, perception, "failure") < 0.5
    target = out(arch, perception, "saccade.target")
    assert target.max() > 0.5
    x, _ = GRID.centroid(target)
    assert x > 0.1
    arch[perception.sensors["table.view"]].value = np.ones(GRID.shape)
    arch.run(duration=1000.0)
    assert out(arch, perception, "failure") > 0.5


def test_the_last_view_holds_what_each_place_showed_until_it_is_seen_again():
    # an object seen at A and bare table at B; the camera turns away (nothing in view): both
    # are held; B seen with an object now and A bare: the trace follows
    arch, perception = network(task=False)
    s = perception.sensors
    a, b = GRID.to_samples(0.1, 0.1), GRID.to_samples(-0.1, -0.1)
    a, b = tuple(int(v) for v in a), tuple(int(v) for v in b)
    arch[s["table.saliency"]].value = blob(GRID.shape, a, 3)
    arch.run(duration=300.0)
    arch[s["table.view"]].value = np.zeros(GRID.shape)
    arch[s["table.saliency"]].value = np.zeros(GRID.shape)
    arch.run(duration=2000.0)
    last = out(arch, perception, "last_view")
    bare = P.last_view_bare
    # held (cedar's Preshape leaks through its sigmoid at ~1/1000 of the build rate: -5 %)
    assert last[a] == pytest.approx(1 + bare, rel=0.06)
    assert last[b] == pytest.approx(bare, rel=0.06)
    assert last[b] < 1.0 < last[a]
    arch[s["table.view"]].value = np.ones(GRID.shape)
    arch[s["table.saliency"]].value = blob(GRID.shape, b, 3)
    arch.run(duration=300.0)
    last = out(arch, perception, "last_view")
    assert last[a] == pytest.approx(bare, abs=0.02)
    assert last[b] == pytest.approx(1 + bare, abs=0.02)


def test_a_place_where_an_object_was_is_no_candidate_once_seen_bare():
    # an object seen at A is the priority map's candidate, also with the camera turned away;
    # seen again without it (carried off), A is no candidate any more
    arch, perception = network(task=False)
    s = perception.sensors
    a = tuple(int(v) for v in GRID.to_samples(0.1, 0.1))
    arch[s["table.saliency"]].value = blob(GRID.shape, a, 3)
    arch.run(duration=400.0)
    assert out(arch, perception, "priority")[a] > 0.5
    arch[s["table.view"]].value = np.zeros(GRID.shape)
    arch[s["table.saliency"]].value = np.zeros(GRID.shape)
    arch.run(duration=600.0)
    assert out(arch, perception, "priority")[a] > 0.5  # out of view: still there
    arch[s["table.view"]].value = np.ones(GRID.shape)
    arch.run(duration=600.0)
    assert out(arch, perception, "priority").max() < 0.5


def test_a_place_seen_long_ago_is_explored_again():
    # the whole table was in view, then all of it but one patch: the failure node is on at
    # first, but the memory of having seen the patch fades and the explore field (and so the
    # priority map) offers a place there again
    arch, perception = network(cue=("orange", "cube"))
    arch.run(duration=1000.0)
    assert out(arch, perception, "explore").max() < 0.5
    assert out(arch, perception, "failure") > 0.5
    view = np.ones(GRID.shape)
    rows, cols = (int(v) for v in GRID.to_samples(0.15, 0.1))
    view[rows - 6 : rows + 6, cols - 6 : cols + 6] = 0.0
    arch[perception.sensors["table.view"]].value = view
    arch.run(duration=P.viewed_decay * 0.5)
    assert out(arch, perception, "explore").max() < 0.5
    arch.run(duration=P.viewed_decay * 2.5)
    explore = out(arch, perception, "explore")
    assert explore.max() > 0.5
    x, y = GRID.centroid(explore)
    assert abs(x - 0.15) < 0.06 and abs(y - 0.1) < 0.06


def test_builder_contract_prefixes_ports_and_rest():
    arch, first = network(task=False, prefix="a.")
    second = build_perception(arch, GRID, P, prefix="b.")
    for handle in (first, second):
        names = [e.name for e in arch if e.name.startswith(handle.prefix)]
        assert names and all(n.startswith(handle.prefix) for n in names)
        for port in (*handle.inputs.values(), *handle.outputs.values()):
            assert port.element in arch and port.element.startswith(handle.prefix)
    assert second.inputs["cue_colour"].shape == (len(vocabulary.object_concepts()),)
    arch.run(duration=500.0)
    fields = [e for e in arch if e.kind == "field" and e.name.startswith("a.")]
    assert max(float(f.output.max()) for f in fields) < 0.5  # nothing without input


def test_a_recalled_location_outside_the_view_becomes_the_saccade_target():
    # scene memory's recall (table plane) alone, nothing in view: the saccade target forms
    # there, and the read-out turns it into the pan/tilt that centres it
    from intentio.agent.perception import PerceptionInterface
    from intentio.world.assets import CAMERA_MAST
    from intentio.world.camera import pan_tilt_towards

    arch, perception = network(cue=("orange", "cube"))
    where = (0.2, 0.15)
    arch["perception.test.recall"].value = blob(GRID.shape, GRID.to_samples(*where), 3)
    arch.run(duration=300.0)
    interface = PerceptionInterface(arch, perception, fixation_height=0.03)
    assert interface.saccade_target() == pytest.approx(where, abs=0.01)
    pan, tilt = interface.saccade_command()
    assert (pan, tilt) == pytest.approx(pan_tilt_towards((*where, 0.03), CAMERA_MAST), abs=0.02)
    assert out(arch, perception, "failure") < 0.5  # a remembered candidate keeps it going


@pytest.mark.parametrize("degrees", [5.0, 60.0, 175.0])
def test_attended_orientation_peaks_at_the_long_objects_axis(degrees):
    from intentio.agent.perception import PerceptionInterface
    from intentio.agent.perception.interface import orientation_of

    arch, perception = network(cue=("yellow", "banana"))
    show_object(arch, perception, "yellow", "banana")
    interface = PerceptionInterface(arch, perception)
    fovea = tuple(P.fovea_window)
    mask = arch[perception.sensors["fovea.saliency"]].value
    axis = np.full(fovea, math.radians(degrees))
    long = interface.orientation_code(axis, np.full(fovea, 0.95), mask)
    round_ = interface.orientation_code(axis, np.full(fovea, 0.3), mask)
    assert round_.max() == 0.0  # a round footprint has no axis
    arch[perception.sensors["fovea.orientation"]].value = long
    arch.run(duration=600.0)
    seen = orientation_of(out(arch, perception, "attended_orientation"))
    error = (seen - math.radians(degrees) + math.pi / 2) % math.pi - math.pi / 2
    assert abs(math.degrees(error)) < 6.0


def _yellow_banana_after_red(mismatch_level):
    """The cue yellow banana; a red banana fixated until the mismatch node's activation
    reaches ``mismatch_level``, then 40 ms of a yellow banana at the fovea (the gaze passing
    over it), then nothing: the search CoS over that time."""
    arch, perception = network(cue=("yellow", "banana"))
    show_object(arch, perception, "red", "banana")
    for _ in range(300):
        arch.run(duration=5.0)
        if float(arch[perception.element("mismatch")].activation) > mismatch_level:
            break
    else:
        pytest.fail("the conjunction red banana was not rejected")
    show_object(arch, perception, "yellow", "banana")
    values = _search_cos_over(arch, perception, 40.0)
    s = perception.sensors
    for sensor in ("fovea.saliency", "fovea.hue", "fovea.shape", "fovea.height"):
        arch[s[sensor]].value = np.zeros_like(arch[s[sensor]].value)
    return values + _search_cos_over(arch, perception, 300.0)


def test_a_fixation_rejected_by_a_mismatch_cannot_match_as_the_gaze_leaves():
    # layout 7 of the trials: a fixation between a red cube and the banana read "red banana";
    # as the mismatch rose, the fovea passed over the banana's yellow and the search CoS
    # latched with attention already released: no place was written, Grab reached for nothing
    assert max(_yellow_banana_after_red(mismatch_level=-0.1)) < 0.5
    # the same sight earlier in the fixation, before the mismatch is near, is a match
    assert max(_yellow_banana_after_red(mismatch_level=-0.6)) > 0.5


def _search_cos_over(arch, perception, duration):
    values = []
    for _ in range(int(duration / 5.0)):
        arch.run(duration=5.0)
        values.append(float(out(arch, perception, "search_cos")))
    return values
