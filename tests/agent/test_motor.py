"""Motor behaviours (MODEL.md 2.7 tests 1-4, 7.3 tests 1-4), driven through their ports with
scripted inputs and a kinematic stand-in body (no world)."""

from __future__ import annotations

import numpy as np
import pytest

from intentio.agent.index_memory import build_index_memory
from intentio.agent.motor import (
    SEQUENCE,
    add_competition,
    add_precondition,
    build_behaviour,
    build_motor,
)
from intentio.agent.motor.interface import (
    encode_aperture,
    encode_end_effector,
    encode_height,
    encode_motion,
    encode_offsets,
    gaussian_on_grid,
    motor_command,
)
from intentio.agent.parameters import BehaviourParameters
from intentio.agent.ports import OutputPort, wire
from intentio.agent.table_grid import TableGrid
from intentio.dft import Architecture, ExternalInput

GRID = TableGrid.over_table((0.6, 0.5), resolution=0.01)
N_O = 3
P = BehaviourParameters()
PERIOD = 20.0  # ms per sense-think-act cycle, as the world's control period


# -- the EB template ------------------------------------------------------------------------
def _behaviours(fast_backend, precondition: bool = False, competition: bool = False):
    arch = Architecture(dt=2.0, seed=4, backend=fast_backend)
    a = build_behaviour(arch, P, "test.a.")
    b = build_behaviour(arch, P, "test.b.", task=a.task)
    for name in ("task", "condition_a", "condition_b"):
        arch.add(ExternalInput(f"test.{name}"))
    wire(arch, OutputPort("test.task"), a.inputs["task"])
    wire(arch, OutputPort("test.condition_a"), a.inputs["condition"])
    wire(arch, OutputPort("test.condition_b"), b.inputs["condition"])
    if precondition:
        add_precondition(arch, P, "test.a_before_b", a.task, a, b)
    if competition:
        add_competition(arch, P, "test.a_suppresses_b", a.task, a, b)
    return arch, a, b


def _u(arch, name: str) -> float:
    return float(arch[name].activation)


def test_task_switches_intention_on_and_keeps_cos_primed(fast_backend):
    arch, a, _ = _behaviours(fast_backend)
    arch.run(duration=200.0)
    assert _u(arch, a.intention) < -4  # nothing without a task
    arch["test.task"].value = 1.0
    arch.run(duration=3 * P.tau_intention + P.tau_task)
    assert _u(arch, a.intention) > 0
    arch.run(duration=300.0)
    assert -2 < _u(arch, a.cos) < 0
    assert _u(arch, a.memory) < 0


def test_condition_fires_cos_which_ends_the_intention_and_is_remembered(fast_backend):
    arch, a, _ = _behaviours(fast_backend)
    arch["test.task"].value = 1.0
    arch.run(duration=400.0)
    arch["test.condition_a"].value = 1.0
    peak = -10.0
    for _ in range(int(5 * P.tau_intention / 10)):
        arch.run(duration=10.0)
        peak = max(peak, _u(arch, a.cos))
    assert peak > 0
    assert _u(arch, a.intention) < -3
    arch["test.condition_a"].value = 0.0  # the condition goes away: still done
    arch.run(duration=1000.0)
    assert _u(arch, a.memory) > 0 and _u(arch, a.intention) < -3


def test_removing_the_task_resets_the_behaviour(fast_backend):
    arch, a, _ = _behaviours(fast_backend)
    arch["test.task"].value = 1.0
    arch["test.condition_a"].value = 1.0
    arch.run(duration=800.0)
    assert _u(arch, a.memory) > 0
    arch["test.task"].value = 0.0
    arch["test.condition_a"].value = 0.0
    arch.run(duration=500.0)
    for name in (a.task, a.intention, a.cos, a.memory):
        assert _u(arch, name) < -4, name


def test_precondition_holds_the_successor_until_the_predecessor_is_done(fast_backend):
    arch, a, b = _behaviours(fast_backend, precondition=True)
    arch["test.task"].value = 1.0  # switched on at t = 0: the start-up hazard of MODEL.md 2.3
    for _ in range(300):  # every step of the first 600 ms, from the very first ones
        arch.run(steps=1)
        assert _u(arch, b.intention) < 0, f"B started at {arch.time} ms before A was done"
    assert _u(arch, a.intention) > 0
    arch["test.condition_a"].value = 1.0
    a_done = None
    for _ in range(100):
        arch.run(duration=10.0)
        if a_done is None and _u(arch, a.memory) > 0:
            a_done = arch.time
        if a_done is None:
            assert _u(arch, b.intention) < 0
    assert a_done is not None and _u(arch, b.intention) > 0


def test_competition_suppresses_the_loser_while_the_winner_intends(fast_backend):
    arch, a, b = _behaviours(fast_backend, competition=True)
    arch["test.task"].value = 1.0
    arch.run(duration=600.0)
    assert _u(arch, a.intention) > 0 and _u(arch, b.intention) < 0
    arch["test.condition_a"].value = 1.0  # A done: its intention falls, B is released
    arch.run(duration=600.0)
    assert _u(arch, a.intention) < 0 and _u(arch, b.intention) > 0


def test_a_short_gap_in_the_task_restarts_the_behaviour(fast_backend):
    """The restart hazard of MODEL.md 2.4: two consecutive transports, ~150 ms apart."""
    arch, a, _ = _behaviours(fast_backend)
    arch["test.task"].value = 1.0
    arch["test.condition_a"].value = 1.0
    arch.run(duration=800.0)
    arch["test.condition_a"].value = 0.0
    arch["test.task"].value = 0.0
    arch.run(duration=150.0)
    arch["test.task"].value = 1.0
    arch.run(duration=400.0)
    assert _u(arch, a.memory) < 0 and _u(arch, a.intention) > 0


# -- arm and gripper with a kinematic body ---------------------------------------------------
class Body:
    """A stand-in for the arm: the end effector moves straight to the commanded target at
    0.3 m/s; the fingers move at 0.25 m/s and stop on an object of ``width`` at ``grasp``."""

    def __init__(self, ee=(-0.2, 0.0, 0.25), grasp=None, width=0.045):
        self.ee = np.array(ee, float)
        self.target = None
        self.opening, self.gripper = 0.11, "open"
        self.grasp, self.width = grasp, width
        self.path = [self.ee.copy()]

    @property
    def holding(self) -> bool:
        if self.grasp is None or self.gripper != "closed":
            return False
        near = np.linalg.norm(self.ee[:2] - np.asarray(self.grasp)) < 0.02
        return near and self.opening <= self.width + 1e-9

    def step(self, command) -> float:
        if command.ee_target is not None:
            self.target = np.array(command.ee_target)
        if command.gripper is not None:
            self.gripper = command.gripper
        before, opening = self.ee.copy(), self.opening
        if self.target is not None:
            delta = self.target - self.ee
            distance, reach = float(np.linalg.norm(delta)), 0.3 * PERIOD / 1000
            step = delta if distance <= reach else delta * reach / distance
            self.ee = self.ee + step
        stop = self.width if self.grasp is not None else 0.0
        rate = 0.25 * PERIOD / 1000
        if self.gripper == "closed":
            self.opening = max(stop, self.opening - rate)
        else:
            self.opening = min(0.11, self.opening + rate)
        self.path.append(self.ee.copy())
        return (np.linalg.norm(self.ee - before) + abs(self.opening - opening)) / (PERIOD / 1000)


def disk(x: float, y: float, radius: float = 4.4) -> np.ndarray:
    """The shape of a recalled index-memory peak (~60 samples)."""
    return (gaussian_on_grid(GRID, x, y, 1.0) >= np.exp(-0.5 * radius**2)).astype(float)


def _motor(fast_backend, with_memory: bool = False):
    arch = Architecture(dt=5.0, seed=2, backend=fast_backend)
    motor = build_motor(arch, GRID, N_O)
    scripted = [n for n in motor.inputs if not (with_memory and n == "recall")]
    for name in scripted:
        arch.add(ExternalInput(f"test.{name}", motor.inputs[name].shape))
        wire(arch, OutputPort(f"test.{name}"), motor.inputs[name])
    memory = None
    if with_memory:
        memory = build_index_memory(arch, GRID, N_O)
        for name, shape in (("index", (N_O,)), ("location", GRID.shape), ("gate", ())):
            arch.add(ExternalInput(f"test.write_{name}", shape))
            wire(arch, OutputPort(f"test.write_{name}"), memory.inputs[name])
        wire(arch, memory.outputs["recall.reach"], motor.inputs["recall"])
        wire(arch, motor.outputs["read.target"], memory.inputs["read.reach"])
        wire(arch, motor.outputs["read.reference"], memory.inputs["read.reach"])
    arm = motor.parameters.arm
    arch["test.target_height"].value = encode_height(arm, 0.045)
    arch["test.place_height"].value = encode_height(arm, 0.012)
    arch["test.target_index"].value = np.eye(N_O)[0]
    arch["test.reference_index"].value = np.eye(N_O)[2]
    return arch, motor


def _sense(arch, motor, body: Body, speed: float) -> None:
    p = motor.parameters
    arch["test.end_effector"].value = encode_end_effector(GRID, p.arm, body.ee)
    rows, cols = encode_offsets(GRID, body.ee)
    arch["test.end_effector_rows"].value = rows
    arch["test.end_effector_cols"].value = cols
    arch["test.motion"].value = encode_motion(p.arm, speed)
    arch["test.aperture"].value = encode_aperture(p.gripper, body.opening)
    arch["test.holding"].value = float(body.holding)


def _cycle(arch, motor, body: Body, speed: float, act: bool = True) -> float:
    _sense(arch, motor, body, speed)
    arch.run(duration=PERIOD)
    command = motor_command(arch, motor)
    return body.step(command) if act else 0.0


def _on(arch, name: str) -> bool:
    return float(arch[name].output) > 0.5


def _start(arch, recall: np.ndarray | None = None) -> None:
    if recall is not None:
        arch["test.recall"].value = recall
    arch["test.task"].value = [1.0]


def test_a_peak_moves_the_end_effector_there_and_no_peak_moves_nothing(fast_backend):
    arch, motor = _motor(fast_backend)
    recall = np.zeros((N_O, *GRID.shape))
    recall[0] = disk(0.12, 0.1)
    _start(arch, recall)
    body, speed, distances = Body(), 0.0, []
    for _ in range(int(3000 / PERIOD)):
        speed = _cycle(arch, motor, body, speed)
        distances.append(float(np.linalg.norm(body.ee[:2] - (0.12, 0.1))))
    assert distances[-1] < 0.005  # settled within tolerance in < 3 s
    # monotonic (to 0.5 mm: the centroid of a decaying peak wobbles by < 0.1 mm)
    assert all(b <= a + 5e-4 for a, b in zip(distances, distances[1:]))
    assert motor_command(arch, motor).ee_target is None  # reached: Reach's intention is off
    held = body.ee.copy()
    arch["test.recall"].value = 0.0 * recall  # no peak at all: no command, no drift
    for _ in range(int(1000 / PERIOD)):
        speed = _cycle(arch, motor, body, speed)
        assert motor_command(arch, motor).ee_target is None
    assert np.linalg.norm(body.ee - held) < 1e-9


@pytest.mark.parametrize("offset_cm", [(0.5, 0.0), (0.0, -0.8), (1.6, 0.0), (0.0, 2.0), (1.2, 1.2)])
def test_reach_cos_only_within_tolerance(fast_backend, offset_cm):
    """The end effector is held still at an offset from the target (tolerance <= 1.5 cm)."""
    arch, motor = _motor(fast_backend)
    recall = np.zeros((N_O, *GRID.shape))
    recall[0] = disk(0.103, 0.1)
    _start(arch, recall)
    body = Body(ee=(0.103 + offset_cm[0] / 100, 0.1 + offset_cm[1] / 100, 0.017))
    reach = motor.behaviours["grab.reach"]
    fired = False
    for _ in range(int(2000 / PERIOD)):
        _cycle(arch, motor, body, 0.0, act=False)
        fired |= _on(arch, reach.cos)
    assert fired == (np.hypot(*offset_cm) <= 1.0)


def test_reach_cos_within_half_a_second_of_arrival_and_not_before(fast_backend):
    arch, motor = _motor(fast_backend)
    recall = np.zeros((N_O, *GRID.shape))
    recall[0] = disk(0.05, -0.12)
    _start(arch, recall)
    body, speed, arrived, fired = Body(), 0.0, None, None
    reach = motor.behaviours["grab.reach"]
    for _ in range(int(4000 / PERIOD)):
        speed = _cycle(arch, motor, body, speed)
        distance = np.linalg.norm(body.ee[:2] - (0.05, -0.12))
        if arrived is None and speed < 0.005 and distance < 0.015:
            arrived = arch.time
        if fired is None and _on(arch, reach.cos):
            fired = arch.time
            assert distance <= 0.015 and arrived is not None
    assert fired is not None and fired - arrived <= 500.0


def test_moving_the_peak_mid_movement_bends_the_path(fast_backend):
    arch, motor = _motor(fast_backend)
    recall = np.zeros((N_O, *GRID.shape))
    recall[0] = disk(0.15, 0.15)
    _start(arch, recall)
    body, speed = Body(), 0.0
    for _ in range(int(800 / PERIOD)):
        speed = _cycle(arch, motor, body, speed)
    switch = len(body.path) - 1
    recall[0] = disk(0.15, -0.15)
    arch["test.recall"].value = recall
    for _ in range(int(2500 / PERIOD)):
        speed = _cycle(arch, motor, body, speed)
    path = np.array(body.path)
    before = path[switch] - path[switch - 5]
    after = path[-1] - path[switch]
    assert before[1] > 0 > after[1]  # it was heading left, then turned right
    assert np.linalg.norm(path[-1][:2] - (0.15, -0.15)) < 0.005


def _write(arch, slot: int, x: float, y: float) -> None:
    arch["test.write_index"].value = np.eye(N_O)[slot]
    arch["test.write_location"].value = gaussian_on_grid(GRID, x, y, 1.5)
    arch["test.write_gate"].value = 1.0
    arch.run(duration=400.0)
    for key in ("index", "location", "gate"):
        arch[f"test.write_{key}"].value = 0.0 * arch[f"test.write_{key}"].value
    arch.run(duration=200.0)


def _perform(fast_backend, holds: bool = True):
    arch, motor = _motor(fast_backend, with_memory=True)
    _write(arch, 0, 0.1, 0.1)  # target (slot 0) and the place location (slot 2)
    _write(arch, 2, -0.1, -0.1)
    _start(arch)
    body = Body(grasp=(0.1, 0.1) if holds else None)
    cos_names = {b: motor.behaviours[b].cos for b in SEQUENCE}
    memory_names = {b: motor.behaviours[b].memory for b in SEQUENCE}
    rises = {b: 0 for b in SEQUENCE}
    order, was = [], {b: False for b in SEQUENCE}
    speed, carried = 0.0, []
    for _ in range(int(8000 / PERIOD)):
        speed = _cycle(arch, motor, body, speed)
        for b in SEQUENCE:
            on = _on(arch, cos_names[b])
            rises[b] += on and not was[b]
            was[b] = on
            if _on(arch, memory_names[b]) and b not in order:
                order.append(b)
        if body.holding:
            carried.append(body.ee.copy())
    return order, rises, body, carried


def test_grab_then_place_each_cos_once_and_transport_last(fast_backend):
    order, rises, body, carried = _perform(fast_backend)
    assert order == list(SEQUENCE)  # Reach, Close, Grab, Reach, Open, Place, Transport
    assert all(count == 1 for count in rises.values()), rises
    assert np.linalg.norm(body.ee[:2] - (-0.1, -0.1)) < 0.005  # put down at the location
    assert carried and np.linalg.norm(carried[0][:2] - (0.1, 0.1)) < 0.005  # grasped there
    assert body.gripper == "open" and not body.holding
    # grasp height from the target height (4.5 cm), place height above the 1.2 cm surface
    assert carried[0][2] == pytest.approx(0.6 * 0.045 - 0.01, abs=0.003)
    assert body.ee[2] == pytest.approx(0.012 + 0.017 + 0.006, abs=0.003)


def test_close_is_not_done_while_nothing_is_held(fast_backend):
    order, _, body, _ = _perform(fast_backend, holds=False)
    assert order == ["grab.reach"]  # closed on nothing: Grab never completes, Place never runs
    assert body.gripper == "closed"


def test_two_motors_coexist_under_their_prefixes_and_rest_without_input(fast_backend):
    arch = Architecture(dt=5.0, seed=1, backend=fast_backend)
    for prefix in ("left.", "right."):
        motor = build_motor(arch, GRID, N_O, prefix=prefix)
        ports = [*motor.inputs.values(), *motor.outputs.values()]
        assert all(port.element.startswith(prefix) for port in ports)
    assert all(name.startswith(("left.", "right.")) for name in arch.elements)
    arch.run(duration=500.0)
    assert max(float(e.output.max()) for e in arch.elements.values()) < 0.5
