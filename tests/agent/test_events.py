"""Events read off the dynamics: rising and falling crossings, written as JSON lines."""

from __future__ import annotations

import numpy as np

from intentio.agent.events import EventLog, Probe, read_events
from intentio.dft import Architecture, ExternalInput, NeuralField


def test_probe_reports_each_crossing_once_with_its_label_and_time(tmp_path):
    arch = Architecture(dt=2.0, seed=0)
    drive = arch.add(ExternalInput("drive", (3,)))
    arch.add(NeuralField("nodes", sizes=(3,), tau=10.0, input_noise_gain=0.0))
    arch.connect(drive, "nodes")
    log = EventLog()
    probe = Probe("on", "nodes", ["a", "b", "c"], falling_kind="off")

    def run(values, duration=100.0):
        drive.value = np.array(values, float)
        for _ in range(int(duration // 10)):
            arch.run(duration=10.0)
            probe.check(arch, log, phase=len(log.events))

    run([0, 0, 0])
    run([0, 8, 0])  # b comes on
    run([0, 8, 0])  # stays on: no new event
    run([8, 0, 0])  # a on, b off
    kinds = [(e.kind, e.detail["name"]) for e in log.events]
    assert kinds == [("on", "b"), ("on", "a"), ("off", "b")]
    assert 100.0 < log.events[0].time_ms < 200.0
    assert 300.0 < log.events[1].time_ms < 400.0
    written = read_events(log.write(tmp_path / "events.jsonl"))
    assert [line["event"] for line in written] == ["on", "on", "off"]
    assert written[0]["name"] == "b" and "phase" in written[0]


def test_probe_with_a_reduction_watches_any_row():
    arch = Architecture(dt=2.0, seed=0)
    drive = arch.add(ExternalInput("drive", (2, 2)))
    arch.add(NeuralField("array", sizes=(2, 2), tau=10.0, input_noise_gain=0.0))
    arch.connect(drive, "array")
    log = EventLog()
    probe = Probe("selected", "array", ["A1", "A2"], reduce=lambda out: out.max(axis=0))
    drive.value = np.array([[0.0, 0.0], [0.0, 9.0]])
    arch.run(duration=200.0)
    probe.check(arch, log)
    assert [e.detail["name"] for e in log.of_kind("selected")] == ["A2"]
