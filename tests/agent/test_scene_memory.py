"""Scene memory (MODEL.md 5.3), driven through its ports with scripted perception outputs."""

from __future__ import annotations

import numpy as np
import pytest

from intentio.agent.parameters import SceneMemoryParameters
from intentio.agent.ports import InputPort, OutputPort, wire
from intentio.agent.scene_memory import (
    build_scene_memory,
    cyclic_resample,
    memory_grid_for,
    recall_on_table_grid,
    vacancy_evidence,
)
from intentio.agent.table_grid import TableGrid
from intentio.dft import Architecture, ExternalInput, NeuralField
from intentio.world.palette import hue_degrees

GRID = TableGrid.over_table((0.6, 0.5), resolution=0.01)
N_HUE = 36  # perception's hue sampling (vision front end default)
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
        """A memory peak at the point, at the colour's hue (within half a hue sample)."""
        hue = self.hue_at(xy)
        if hue is None:
            return False
        error = abs(hue - hue_degrees(colour)) % 360.0
        return min(error, 360.0 - error) <= 180.0 / self.memory.hue_samples


def disc(x: float, y: float, radius: float = 0.025) -> np.ndarray:
    """Perception's attended-location peak: an object-sized disc on the 1 cm table grid."""
    gx, gy = GRID.to_metres(*np.indices(GRID.shape))
    return ((gx - x) ** 2 + (gy - y) ** 2 <= radius**2).astype(float)


def hue_peak(colour: str) -> np.ndarray:
    """Perception's attended-hue peak (+-15 deg) on its 36-sample cyclic hue axis."""
    angles = np.arange(N_HUE) * 360.0 / N_HUE
    distance = np.abs(angles - hue_degrees(colour))
    return (np.minimum(distance, 360.0 - distance) <= 15.0).astype(float)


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
    scripted.arch.run(duration=800.0)
    assert scripted.field("contrast").activation.max() < 0
    assert scripted.field("memory").activation.max() < 0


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
    weights = cyclic_resample(36, 16)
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
