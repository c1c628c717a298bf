"""cedar's ``cedar.processing.steps.Component`` is the interface to a robot (cedar's
``cedar/processing/steps/Component.cpp``: "Start here! The interface to your robot."): its
outputs are the device's measurements, its inputs the commands sent to it. The engine has no
robot, so it stays an external step: each measurement slot in use becomes an ExternalInput the
host feeds, each command input is listed as a sink, and saving writes the step back."""

from __future__ import annotations

import numpy as np
import pytest
from cedar_files import cedar_file, field

from intentio.dft import UnsupportedStepError, load_cedar, save_cedar

COMPONENT = "cedar.processing.steps.Component"


def robot_file(tmp_path):
    steps = [
        (COMPONENT, {"name": "sensors", "component": "epuck.sensors", "command group": ""}),
        field("ir", sizes=(8,), **{"time scale": "1", "resting level": "0"}),
        (COMPONENT, {"name": "wheels", "component": "epuck.drive", "command group": "drive"}),
    ]
    wiring = [("sensors.IR values", "ir.input"), ("ir.activation", "wheels.Wheel Speed")]
    return cedar_file(tmp_path, steps, wiring)


def test_component_measurements_are_fed_by_the_host_and_commands_are_sinks(tmp_path):
    path = robot_file(tmp_path)
    with pytest.raises(UnsupportedStepError, match="cedar.processing.steps.Component"):
        load_cedar(path)
    arch = load_cedar(path, unknown="external")
    (placeholder,) = arch.metadata["placeholders"]
    assert (placeholder["step"], placeholder["slot"], placeholder["shape"]) == (
        "sensors",
        "IR values",
        [8],
    )
    assert arch.metadata["sinks"] == ["wheels"]
    arch["sensors"].value = np.linspace(0.0, 0.7, 8)  # what the robot would measure
    arch.run(steps=2)
    np.testing.assert_allclose(arch["ir"].activation, np.linspace(0.0, 0.7, 8))
    again = load_cedar(save_cedar(arch, tmp_path / "again.json"), unknown="external")
    kept = again.metadata["cedar_steps"]
    assert kept["wheels"]["params"].get("component") == "epuck.drive"
    assert kept["sensors"]["params"].get("command group") == ""
