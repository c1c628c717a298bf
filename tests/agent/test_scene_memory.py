"""Scene memory (MODEL.md 5.3), driven through its ports with scripted perception outputs."""

from __future__ import annotations

import numpy as np
import pytest

from intentio.agent.io.vacancy import vacancy_evidence
from intentio.agent.parameters import SceneMemoryParameters
from intentio.agent.ports import InputPort, OutputPort, wire
from intentio.agent.scene_memory import (
    build_scene_memory,
    cyclic_resample,
    memory_grid_for,
    recall_on_table_grid,
)
from intentio.agent.table_grid import TableGrid
from intentio.dft import Architecture, ExternalInput, NeuralField
from intentio.world.palette import COLOURS, hue_degrees

GRID = TableGrid.over_table((0.6, 0.5), resolution=0.01)
N_HUE = 72  # perception's hue sampling (PerceptionParameters.hue_samples, 5 deg)
PORTS = {
    "attended_location": GRID.shape,
    "attended_hue": (N_HUE,),
    "attending": (),
    "empty": GRID.shape,
    "cue_hue": (N_HUE,),
}
OBJECTS = {"red": (0.12, 0.14), "green": (-0.02, -0.05), "blue": (0.20, -0.12)}
CELL = SceneMemoryParameters().resolution
DT = 5.0  # ms; the tests also pass at 2 and 10 (checked by hand)


class Scripted:
    """A scene memory whose ports are fed by ExternalInputs (perception's stand-in)."""

    def __init__(
        self, backend: str, seed: int = 1, params: SceneMemoryParameters | None = None
    ) -> None:
        self.arch = Architecture(dt=DT, seed=seed, backend=backend)
        self.memory = build_scene_memory(self.arch, params, GRID, N_HUE)
        for name, shape in PORTS.items():
            self.arch.add(ExternalInput(f"test.{name}", shape))
            wire(self.arch, OutputPort(f"test.{name}"), self.memory.inputs[name])
        self.arch.add(NeuralField("test.priority", sizes=GRID.shape, tau=20.0, input_noise_gain=0))
        wire(
            self.arch,
            self.memory.outputs["recall"],
            InputPort("test.priority"),
            recall_on_table_grid(self.memory),
        )

    def set(self, name: str, value) -> None:
        self.arch[f"test.{name}"].value = np.broadcast_to(value, PORTS[name])

    def attend(self, colour: str, xy, duration: float = 600.0) -> dict[str, float]:
        """Attend an object for ``duration`` ms, then release attention for 400 ms; return the
        highest CF activation and change-node activation seen while attending."""
        self.set("attended_location", disc(*xy))
        self.set("attended_hue", hue_peak(colour))
        self.set("attending", 1.0)
        seen = {"contrast": -np.inf, "change": -np.inf}
        for _ in range(int(duration / 50)):
            self.arch.run(duration=50.0)
            seen["contrast"] = max(seen["contrast"], self.field("contrast").activation.max())
            seen["change"] = max(seen["change"], float(self.field("change").activation))
        for name in ("attended_location", "attended_hue", "attending"):
            self.set(name, 0.0)
        self.arch.run(duration=400.0)
        return seen

    def field(self, name: str):
        return self.arch[self.memory.prefix + name]

    def hue_at(self, xy) -> float | None:
        """The remembered hue (degrees, circular mean of the supra-threshold memory) at a table
        point, or None when nothing is remembered there."""
        row, col = self.memory.memory_grid.to_samples(*xy)
        column = self.field("memory").output[int(round(float(row))), int(round(float(col)))]
        weights = np.where(column > 0.5, column, 0.0)
        if weights.sum() == 0:
            return None
        angles = np.arange(column.size) * 2 * np.pi / column.size
        mean = np.angle(np.sum(weights * np.exp(1j * angles)))
        return float(np.degrees(mean) % 360.0)

    def remembers(self, xy, colour: str) -> bool:
        """A memory peak at the point whose hue is nearer to the colour's than to any other
        palette colour's (the palette's hues are 24 deg or more apart)."""
        hue = self.hue_at(xy)
        if hue is None:
            return False

        def distance(other: str) -> float:
            error = abs(hue - hue_degrees(other)) % 360.0
            return min(error, 360.0 - error)

        return min(COLOURS, key=distance) == colour


def disc(x: float, y: float, radius: float = 0.025) -> np.ndarray:
    """Perception's attended-location peak: an object-sized disc on the 1 cm table grid."""
    gx, gy = GRID.to_metres(*np.indices(GRID.shape))
    return ((gx - x) ** 2 + (gy - y) ** 2 <= radius**2).astype(float)


def hue_peak(colour: str) -> np.ndarray:
    """Perception's attended-hue peak (+-10 deg) on its cyclic hue axis."""
    angles = np.arange(N_HUE) * 360.0 / N_HUE
    distance = np.abs(angles - hue_degrees(colour))
    return (np.minimum(distance, 360.0 - distance) <= 10.0).astype(float)


@pytest.fixture
def memorised(fast_backend):
    """Three objects memorised by attending each in turn."""
    scripted = Scripted(fast_backend)
    for colour, xy in OBJECTS.items():
        scripted.attend(colour, xy)
    return scripted


def test_three_attended_objects_are_memorised_at_their_places_and_hues(memorised):
    for colour, xy in OBJECTS.items():
        assert memorised.remembers(xy, colour), (colour, memorised.hue_at(xy))
    memorised.arch.run(duration=2000.0)  # held without input
    for colour, xy in OBJECTS.items():
        assert memorised.remembers(xy, colour), (colour, memorised.hue_at(xy))
    assert memorised.hue_at((-0.2, 0.15)) is None  # nothing away from the objects
    assert (memorised.field("memory").output > 0.5).sum(axis=2).max() <= 3  # one peak a place


@pytest.mark.parametrize("recoloured,colour", [("red", "cyan"), ("blue", "purple")])
def test_recoloured_object_changes_memory_at_its_place_only(memorised, recoloured, colour):
    # blue -> purple: neighbouring palette hues, 43 deg apart (2 hue samples)
    seen = memorised.attend(colour, OBJECTS[recoloured])
    assert seen["contrast"] > 0 and seen["change"] > 0  # change detected
    place = OBJECTS[recoloured]
    assert memorised.remembers(place, colour), memorised.hue_at(place)
    for other in set(OBJECTS) - {recoloured}:
        assert memorised.remembers(OBJECTS[other], other)


NEIGHBOURS = list(zip(COLOURS, [*list(COLOURS)[1:], "red"]))  # palette order: hue order


@pytest.mark.parametrize("old,new", NEIGHBOURS)
def test_every_neighbouring_palette_hue_is_a_change(fast_backend, old, new):
    scripted = Scripted(fast_backend)
    scripted.attend(old, OBJECTS["red"])
    assert scripted.attend(old, OBJECTS["red"])["change"] < 0  # familiar
    assert scripted.attend(new, OBJECTS["red"])["change"] > 0
    assert scripted.remembers(OBJECTS["red"], new), scripted.hue_at(OBJECTS["red"])


def test_unchanged_object_makes_no_contrast_peak_and_no_memory_change(memorised):
    before = memorised.field("memory").output.copy()
    seen = memorised.attend("green", OBJECTS["green"])
    assert seen["contrast"] < 0 and seen["change"] < 0
    after = memorised.field("memory").output
    assert np.array_equal(before > 0.5, after > 0.5)


def test_a_new_object_is_a_change(fast_backend):
    scripted = Scripted(fast_backend)
    seen = scripted.attend("yellow", (-0.15, 0.1))
    assert seen["contrast"] > 0 and seen["change"] > 0
    assert scripted.remembers((-0.15, 0.1), "yellow"), scripted.hue_at((-0.15, 0.1))


def test_recall_of_a_cue_hue_peaks_at_the_matching_object_only(memorised):
    cue = memorised.memory.outputs["recall"].element
    assert memorised.arch[cue].output.max() < 0.5  # no cue, no recall
    memorised.set("cue_hue", hue_peak("green"))
    memorised.arch.run(duration=300.0)
    recall = memorised.arch[cue].output
    x, y = memorised.memory.memory_grid.centroid(recall)
    assert np.hypot(x - OBJECTS["green"][0], y - OBJECTS["green"][1]) <= CELL
    for colour in ("red", "blue"):
        row, col = memorised.memory.memory_grid.to_samples(*OBJECTS[colour])
        assert recall[int(round(float(row))), int(round(float(col)))] < 0.5
    # on the 1 cm grid of perception's priority map, through the provided coupling
    priority = memorised.arch["test.priority"]
    x, y = GRID.centroid(priority.activation - priority.resting_level, threshold=0.5)
    assert np.hypot(x - OBJECTS["green"][0], y - OBJECTS["green"][1]) <= CELL


def test_moved_object_is_remembered_only_at_its_new_place(memorised):
    new_place = (-0.18, 0.15)
    seen = memorised.attend("blue", new_place)  # the blue object was moved here
    assert seen["change"] > 0
    assert memorised.remembers(new_place, "blue")
    assert memorised.remembers(OBJECTS["blue"], "blue")  # not yet looked at its old place
    # the robot looks at the old place: bare table there (objects elsewhere are not bare)
    bare = disc(*OBJECTS["blue"], radius=0.08) * (1 - disc(*OBJECTS["green"], radius=0.05))
    memorised.set("empty", bare)
    memorised.arch.run(duration=400.0)
    memorised.set("empty", 0.0)
    memorised.arch.run(duration=1000.0)
    assert memorised.hue_at(OBJECTS["blue"]) is None
    assert memorised.remembers(new_place, "blue")
    for colour in ("red", "green"):
        assert memorised.remembers(OBJECTS[colour], colour)


def test_nothing_is_written_without_attention(fast_backend):
    scripted = Scripted(fast_backend)
    scripted.set("attended_location", disc(0.1, 0.1))
    scripted.set("attended_hue", hue_peak("red"))  # lingering inputs, attention node off
    scripted.set("cue_hue", hue_peak("red"))  # a cue with nothing remembered
    scripted.arch.run(duration=800.0)
    assert scripted.field("contrast").activation.max() < 0
    assert scripted.field("memory").activation.max() < 0
    assert float(scripted.field("change").activation) < 0
    assert scripted.field("recall").activation.max() < 0


def test_two_scene_memories_coexist_under_their_prefixes():
    arch = Architecture(dt=5.0)
    one = build_scene_memory(arch, None, GRID, N_HUE, prefix="a.")
    two = build_scene_memory(arch, None, GRID, N_HUE, prefix="b.")
    names = [e.name for e in arch]
    assert all(n.startswith(("a.", "b.")) for n in names)
    for handle in (one, two):
        for port in (*handle.inputs.values(), *handle.outputs.values()):
            assert port.element in arch


def test_grid_and_hue_mappings():
    coarse = memory_grid_for(GRID, 0.05)
    assert coarse.shape == (12, 10) and coarse.x_min == GRID.x_min
    with pytest.raises(ValueError, match="does not divide"):
        memory_grid_for(GRID, 0.035)
    with pytest.raises(ValueError, match="n_hue"):
        build_scene_memory(Architecture(), None, GRID, 1)
    weights = cyclic_resample(36, 16)  # any two samplings
    np.testing.assert_allclose(weights.sum(axis=1), 1.0)
    assert weights[0, 35] > 0 and weights[0, 1] > 0  # cyclic around 0 deg


def test_vacancy_evidence_is_the_bare_table_fraction_where_the_camera_sees():
    # a retina seeing the table patch x in [0, 0.2], y in [-0.1, 0.1] with one object at
    # (0.1, 0): the object's cells are salient
    rows, cols = np.mgrid[0:40, 0:40]
    xy = np.stack([rows * 0.005, cols * 0.005 - 0.1], axis=-1)
    saliency = (np.hypot(xy[..., 0] - 0.1, xy[..., 1]) < 0.03).astype(float)
    xy[0, :] = np.nan  # rays that miss the table
    empty = vacancy_evidence(xy, saliency, GRID)
    assert empty.shape == GRID.shape
    at = {
        p: empty[tuple(int(round(float(v))) for v in GRID.to_samples(*p))]
        for p in [(0.05, 0.05), (0.1, 0.0), (-0.2, 0.1)]
    }
    assert at[(0.05, 0.05)] > 0.9  # bare table in view
    assert at[(0.1, 0.0)] < 0.1  # the object
    assert at[(-0.2, 0.1)] == 0.0  # not in view: no evidence


# -- in the world, through the vision front end ---------------------------------------------
WORLD_SCENE = """
table: {size: [0.6, 0.5]}
objects:
  - {shape: cube, color: red, position: [0.12, 0.14]}
  - {shape: cylinder, color: green, position: [-0.02, -0.08]}
  - {shape: sphere, color: blue, position: [0.18, -0.12]}
"""


def foveal_object(features) -> tuple[np.ndarray, np.ndarray]:
    """Scripted perception (a labelled stand-in for perception's FVF and attended colour):
    the salient retinal cells connected to the image centre, as a table-grid location
    (1 cm samples they fall on) and a hue peak (their summed hue input above half its max)."""
    from scipy.ndimage import binary_dilation, label

    labels, _ = label(features.saliency > 0.5)
    rows, cols = features.saliency.shape
    centre = labels[rows // 2 - 3 : rows // 2 + 4, cols // 2 - 3 : cols // 2 + 4]
    assert centre.max() > 0, "no object at the fovea"
    cells = labels == np.bincount(centre[centre > 0]).argmax()
    xy = features.table_xy[cells]
    xy = xy[np.isfinite(xy).all(axis=1)]
    row, col = GRID.to_samples(xy[:, 0], xy[:, 1])
    location = np.zeros(GRID.shape)
    location[np.round(row).astype(int), np.round(col).astype(int)] = 1.0
    location = binary_dilation(location, iterations=1).astype(float)
    hue = features.hue[cells].sum(axis=0)
    return location, (hue > 0.5 * hue.max()).astype(float)


def fixate(world, scripted: Scripted, name: str, duration: float = 600.0) -> dict[str, float]:
    """Point the camera at an object (scripted gaze), let the scene memory attend it."""
    from intentio.agent.io import encode_observation
    from intentio.world import pan_tilt_towards
    from intentio.world.assets import CAMERA_MAST

    position = next(s.position for s in world.ground_truth() if s.name == name)
    world.command(camera=pan_tilt_towards(position, CAMERA_MAST))
    world.step(1200.0)
    features = encode_observation(world.observe(), n_hue=N_HUE)
    location, hue = foveal_object(features)
    scripted.set("empty", vacancy_evidence(features.table_xy, features.saliency, GRID))
    scripted.set("attended_location", location)
    scripted.set("attended_hue", hue)
    scripted.set("attending", 1.0)
    seen = {"contrast": -np.inf, "change": -np.inf}
    for _ in range(int(duration / 50)):
        scripted.arch.run(duration=50.0)
        seen["contrast"] = max(seen["contrast"], scripted.field("contrast").activation.max())
        seen["change"] = max(seen["change"], float(scripted.field("change").activation))
    for port in ("attended_location", "attended_hue", "attending", "empty"):
        scripted.set(port, 0.0)
    scripted.arch.run(duration=400.0)
    return seen


def test_in_the_world_a_recoloured_object_is_a_change_and_memory_follows(fast_backend):
    from intentio.world import World, parse_scene_text

    world = World(parse_scene_text(WORLD_SCENE))
    scripted = Scripted(fast_backend)
    truth = {s.name: (s.color, s.position[:2]) for s in world.ground_truth()}
    for name in truth:
        assert fixate(world, scripted, name)["change"] > 0  # new objects
    for name, (colour, xy) in truth.items():
        assert scripted.remembers(xy, colour), (name, scripted.hue_at(xy))
    world.recolour_object("green_cylinder", "magenta")
    seen = fixate(world, scripted, "green_cylinder")
    assert seen["contrast"] > 0 and seen["change"] > 0
    assert scripted.remembers(truth["green_cylinder"][1], "magenta")
    seen = fixate(world, scripted, "red_cube")  # unchanged
    assert seen["contrast"] < 0 and seen["change"] < 0
    for name in ("red_cube", "blue_sphere"):
        assert scripted.remembers(truth[name][1], truth[name][0])
    scripted.set("cue_hue", hue_peak("magenta"))  # recall follows the change
    scripted.arch.run(duration=300.0)
    x, y = scripted.memory.memory_grid.centroid(scripted.field("recall").output)
    assert np.hypot(x - truth["green_cylinder"][1][0], y - truth["green_cylinder"][1][1]) <= CELL
    world.close()


OTHER_SCENE = """
table: {size: [0.6, 0.5]}
objects:
  - {shape: banana, color: yellow, position: [0.15, 0.12], yaw: 40}
  - {shape: donut, color: orange, position: [-0.05, -0.10]}
  - {shape: plate, color: purple, position: [0.18, -0.14]}
  - {shape: block, color: cyan, position: [-0.12, 0.12], yaw: 20}
"""


def test_in_the_world_a_recolouring_to_the_neighbouring_hue_is_a_change(fast_backend):
    from intentio.world import World, parse_scene_text

    world = World(parse_scene_text(OTHER_SCENE))
    scripted = Scripted(fast_backend)
    truth = {s.name: (s.color, s.position[:2]) for s in world.ground_truth()}
    for name in truth:
        fixate(world, scripted, name)
    world.recolour_object("orange_donut", "yellow")  # 25 deg of hue
    assert fixate(world, scripted, "orange_donut")["change"] > 0
    assert scripted.remembers(truth["orange_donut"][1], "yellow")
    for name, (colour, xy) in truth.items():
        if name != "orange_donut":
            assert scripted.remembers(xy, colour), name
    world.close()


def look_at_table(world, scripted: Scripted, xy, duration: float = 400.0) -> None:
    """Scripted gaze at a table point without attending anything: only the vacancy input."""
    from intentio.agent.io import encode_observation
    from intentio.world import pan_tilt_towards
    from intentio.world.assets import CAMERA_MAST

    world.command(camera=pan_tilt_towards((*xy, 0.0), CAMERA_MAST))
    world.step(1200.0)
    features = encode_observation(world.observe(), n_hue=N_HUE)
    scripted.set("empty", vacancy_evidence(features.table_xy, features.saliency, GRID))
    scripted.arch.run(duration=duration)
    scripted.set("empty", 0.0)
    scripted.arch.run(duration=400.0)


def test_in_the_world_a_moved_object_is_remembered_at_its_new_place_only(fast_backend):
    from intentio.world import World, parse_scene_text

    world = World(parse_scene_text(WORLD_SCENE))
    scripted = Scripted(fast_backend)
    truth = {s.name: (s.color, s.position[:2]) for s in world.ground_truth()}
    for name in truth:
        fixate(world, scripted, name)
    old, new = truth["blue_sphere"][1], np.array([-0.15, 0.12])
    world.move_object("blue_sphere", new)
    world.step(300.0)
    assert fixate(world, scripted, "blue_sphere")["change"] > 0  # a new entry at the new place
    assert scripted.remembers(old, "blue")  # not looked at the old place yet
    look_at_table(world, scripted, old)  # bare table where the sphere was
    assert scripted.hue_at(old) is None
    assert scripted.remembers(new, "blue")
    for name in ("red_cube", "green_cylinder"):  # in view while looking, but not bare
        assert scripted.remembers(truth[name][1], truth[name][0]), name
    world.close()


def test_the_cheaper_5_cm_grid_memorises_and_detects_a_recolouring(fast_backend):
    scripted = Scripted(fast_backend, params=SceneMemoryParameters(resolution=0.05))
    assert scripted.field("memory").shape == (12, 10, 24)
    for colour, xy in OBJECTS.items():
        scripted.attend(colour, xy)
    assert scripted.attend("green", OBJECTS["green"])["change"] < 0
    assert scripted.attend("purple", OBJECTS["blue"])["change"] > 0
    assert scripted.remembers(OBJECTS["blue"], "purple")
    assert scripted.remembers(OBJECTS["red"], "red")
    assert scripted.remembers(OBJECTS["green"], "green")
