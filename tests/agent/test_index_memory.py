"""Index memory (MODEL.md 4.4 tests 1-3), driven through its ports with scripted inputs."""

from __future__ import annotations

import numpy as np
import pytest

from intentio.agent.index_memory import build_index_memory, recall_over_indices
from intentio.agent.ports import OutputPort, wire
from intentio.agent.table_grid import TableGrid
from intentio.dft import Architecture, ExternalInput, NeuralField

GRID = TableGrid.over_table((0.6, 0.5), resolution=0.01)
N_O = 4


@pytest.fixture
def memory():
    arch = Architecture(dt=2.0, seed=3)
    memory = build_index_memory(arch, GRID, N_O)
    for name, shape in [
        ("index", (N_O,)),
        ("location", GRID.shape),
        ("gate", ()),
        ("read", (N_O,)),
    ]:
        arch.add(ExternalInput(f"test.{name}", shape))
    for name in ("index", "location", "gate"):
        wire(arch, OutputPort(f"test.{name}"), memory.inputs[name])
    wire(arch, OutputPort("test.read"), memory.inputs["read.reach"])
    arch.add(NeuralField("test.reach", sizes=GRID.shape, tau=20.0, input_noise_gain=0.0))
    arch.connect(
        memory.outputs["recall.reach"].element, "test.reach", recall_over_indices(N_O, GRID)
    )
    return arch, memory


def blob(x: float, y: float) -> np.ndarray:
    rows, cols = np.indices(GRID.shape)
    r, c = GRID.to_samples(x, y)
    return np.exp(-((rows - r) ** 2 + (cols - c) ** 2) / (2 * 1.5**2))


def write(arch, index: int, x: float, y: float) -> None:
    one_hot = np.zeros(N_O)
    one_hot[index] = 1.0
    arch["test.index"].value = one_hot
    arch["test.location"].value = blob(x, y)
    arch["test.gate"].value = 1.0
    arch.run(duration=400.0)
    for name in ("index", "location", "gate"):
        arch[f"test.{name}"].value = 0.0 * arch[f"test.{name}"].value
    arch.run(duration=1000.0)


def peak(arch, index: int):
    return GRID.centroid(arch["index_memory.field"].output[index])


def test_write_one_index_one_peak_that_persists(memory):
    arch, _ = memory
    write(arch, 1, 0.12, 0.14)
    x, y = peak(arch, 1)
    assert abs(x - 0.12) <= 0.01 and abs(y - 0.14) <= 0.01
    for other in (0, 2, 3):
        assert peak(arch, other) is None
    arch.run(duration=3000.0)  # inputs gone for 4 s: the location is held
    x, y = peak(arch, 1)
    assert abs(x - 0.12) <= 0.01 and abs(y - 0.14) <= 0.01


def test_two_of_three_write_inputs_write_nothing(memory):
    arch, _ = memory
    arch["test.index"].value = np.eye(N_O)[2]
    arch["test.location"].value = blob(-0.1, 0.05)  # no gate
    arch.run(duration=800.0)
    assert arch["index_memory.field"].activation.max() < 0


def test_read_boost_recalls_only_the_boosted_location(memory):
    arch, _ = memory
    write(arch, 1, 0.12, 0.14)
    write(arch, 2, -0.02, -0.05)
    x, y = peak(arch, 1)  # writing O2 left O1 alone
    assert abs(x - 0.12) <= 0.01 and abs(y - 0.14) <= 0.01
    assert arch["index_memory.recall.reach"].output.max() < 0.5  # nothing read yet
    arch["test.read"].value = np.eye(N_O)[2]
    arch.run(duration=300.0)
    recalled = arch["index_memory.recall.reach"].output
    assert recalled[2].max() > 0.5 and recalled[1].max() < 0.5
    reach_input = arch["test.reach"].activation - arch["test.reach"].resting_level
    x, y = GRID.centroid(reach_input, threshold=0.5)
    assert abs(x + 0.02) <= 0.015 and abs(y + 0.05) <= 0.015


def test_a_write_held_on_for_seconds_stays_one_object_wide(memory):
    arch, _ = memory
    arch["test.index"].value = np.eye(N_O)[1]
    arch["test.location"].value = blob(0.12, 0.14)
    arch["test.gate"].value = 1.0
    arch.run(duration=3000.0)
    slice_1 = arch["index_memory.field"].activation[1]
    assert (slice_1 > 0).sum() < 150  # about an object's footprint of 1 cm samples
    x, y = peak(arch, 1)
    assert abs(x - 0.12) <= 0.01 and abs(y - 0.14) <= 0.01
