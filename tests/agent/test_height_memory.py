"""Height memory: a write is the AND of index, height and gate; each row keeps its own height."""

from __future__ import annotations

import numpy as np

from intentio.agent.height_memory import build_height_memory, height_resampling
from intentio.agent.motor.interface import decode_height
from intentio.agent.parameters import AgentParameters
from intentio.agent.ports import OutputPort, wire
from intentio.dft import Architecture, ExternalInput

P = AgentParameters()
N_O = 4


def _height_code(height: float) -> np.ndarray:
    """Perception's attended-height output for ``height`` (m): a peak at output 1, 3 samples
    wide (as the attended field's selected peak)."""
    n = P.perception.height_samples
    centre = height / P.perception.height_range * n - 0.5
    return (np.abs(np.arange(n) - centre) <= 1.0).astype(float)


def _memory():
    arch = Architecture(dt=5.0, seed=0, backend="numpy")
    memory = build_height_memory(arch, N_O, P.perception, P.motor.arm, P.heights)
    inputs = {}
    for port, shape in (("index", (N_O,)), ("height", (P.perception.height_samples,)),
                        ("gate", ()), ("read.target", (N_O,))):  # fmt: skip
        inputs[port] = arch.add(ExternalInput(f"test.{port}", shape))
        wire(arch, OutputPort(inputs[port].name), memory.inputs[port])
    return arch, memory, inputs


def _write(arch, inputs, row: int, height: float) -> None:
    inputs["index"].value = np.eye(N_O)[row]
    inputs["height"].value = _height_code(height)
    inputs["gate"].value = 1.0
    arch.run(duration=300.0)
    for port in ("index", "height", "gate"):
        inputs[port].value = np.zeros_like(np.asarray(inputs[port].value, float))
    arch.run(duration=300.0)


def _stored_rows(arch, memory) -> list[int]:
    field = np.asarray(arch[memory.outputs["memory"].element].output)
    return [i for i in range(N_O) if field[i].max() > 0.5]


def _recalled(arch, memory, inputs, row: int) -> float | None:
    inputs["read.target"].value = np.eye(N_O)[row]
    arch.run(duration=200.0)
    recall = np.asarray(arch[memory.outputs["recall.target"].element].output).max(axis=0)
    inputs["read.target"].value = np.zeros(N_O)
    arch.run(duration=200.0)
    return decode_height(P.motor.arm, recall)


def test_a_height_code_at_output_one_arrives_at_one():
    weights = height_resampling(P.perception, P.motor.arm, P.heights.height_sigma)
    arrived = weights @ _height_code(0.04)  # 3 samples: 0.83 (a wide plateau: 1.0)
    assert 0.75 <= arrived.max() <= 1.0  # unscaled: 1.6, and the height and gate wrote alone


def test_only_the_indexed_row_is_written_and_each_row_keeps_its_height():
    arch, memory, inputs = _memory()
    inputs["height"].value = _height_code(0.04)  # a height attended without a match: nothing
    inputs["gate"].value = 0.0
    arch.run(duration=300.0)
    assert _stored_rows(arch, memory) == []
    inputs["height"].value = np.zeros(P.perception.height_samples)
    _write(arch, inputs, 1, 0.04)
    assert _stored_rows(arch, memory) == [1]  # the height and the gate alone write no row
    _write(arch, inputs, 3, 0.015)
    assert _stored_rows(arch, memory) == [1, 3]
    assert abs(_recalled(arch, memory, inputs, 1) - 0.04) <= 0.005
    assert abs(_recalled(arch, memory, inputs, 3) - 0.015) <= 0.005
    assert _recalled(arch, memory, inputs, 2) is None  # never written: no height (the table)
