"""The motor side's interface to a body: sensor values -> field inputs, field peaks -> commands.

Encodings are pure functions (an end-effector position becomes a Gaussian on the table grid,
the aperture a Gaussian on the aperture axis, the speed a normalised scalar). The read-out
(:func:`motor_command`) observes: the arm target field's supra-threshold centroid is the
end-effector target only while a peak exists (no peak, no command), at the height of the Reach
whose intention is on; the aperture field's peak is the gripper command.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from intentio.dft import Architecture

from ..parameters import ArmParameters, GripperParameters, MotorParameters
from ..table_grid import TableGrid
from . import Motor

ON = 0.5  # an output above this counts as "on" for a read-out


@dataclass(frozen=True)
class MotorCommand:
    """What the motor fields ask of the body now (None: keep what was asked before)."""

    ee_target: tuple[float, float, float] | None
    gripper: str | None  # "open" / "closed"


def gaussian_on_grid(grid: TableGrid, x: float, y: float, sigma: float) -> np.ndarray:
    """A unit Gaussian blob at table point (x, y), ``sigma`` in samples."""
    row, col = grid.to_samples(x, y)
    r = np.arange(grid.rows)[:, None] - row
    c = np.arange(grid.cols)[None, :] - col
    return np.exp(-0.5 * (r * r + c * c) / (sigma * sigma))


def encode_end_effector(grid: TableGrid, p: ArmParameters, position) -> np.ndarray:
    """The sensed end-effector position (table x, y) as the Reach CoS field's input."""
    return gaussian_on_grid(grid, float(position[0]), float(position[1]), p.sensed_sigma)


def encode_offsets(grid: TableGrid, position) -> tuple[np.ndarray, np.ndarray]:
    """The sensed end effector as two ramps over the grid, (row - row_ee) and (col - col_ee)
    in samples: summed against the arm target's output they give its centroid's offset."""
    row, col = grid.to_samples(float(position[0]), float(position[1]))
    rows = np.broadcast_to(np.arange(grid.rows, dtype=float)[:, None] - row, grid.shape)
    cols = np.broadcast_to(np.arange(grid.cols, dtype=float)[None, :] - col, grid.shape)
    return rows, cols


def encode_motion(p: ArmParameters, speed: float) -> float:
    """A speed (m/s, arm and fingers) as the motion node's input: 1 at the stop speed."""
    return float(min(speed / p.stop_speed, p.motion_clip))


def encode_aperture(p: GripperParameters, opening: float) -> np.ndarray:
    """The sensed gripper opening (m) as a Gaussian on the aperture axis."""
    fraction = np.clip(opening / p.max_opening, 0.0, 1.0)
    sample = p.closed_sample + fraction * (p.open_sample - p.closed_sample)
    x = np.arange(p.samples)
    return np.exp(-0.5 * ((x - sample) / p.sensed_sigma) ** 2)


def encode_height(p: ArmParameters, height: float) -> np.ndarray:
    """A height (m above the table) as a Gaussian on the height axis."""
    sample = height / p.height_range * p.height_samples - 0.5
    x = np.arange(p.height_samples)
    return np.exp(-0.5 * ((x - sample) / p.height_sigma) ** 2)


# the motor sub-network's sensor input ports, the keys of :func:`encode_body`
BODY_SENSORS = (
    "end_effector",
    "end_effector_rows",
    "end_effector_cols",
    "motion",
    "aperture",
    "holding",
)


def encode_body(
    grid: TableGrid,
    p: MotorParameters,
    ee_position,
    opening: float,
    holding: bool,
    previous: tuple[np.ndarray, float] | None,
    period_ms: float,
) -> dict[str, np.ndarray | float]:
    """All sensor inputs of the motor sub-network, by input port name, from the body's state
    (end effector m, gripper opening m, holding flag) and its state one control period ago
    (None at the start: no motion)."""
    ee = np.asarray(ee_position, float)
    speed = 0.0
    if previous is not None:
        moved = np.linalg.norm(ee - previous[0]) + abs(opening - previous[1])
        speed = float(moved) / (period_ms / 1000.0)
    rows, cols = encode_offsets(grid, ee)
    return {
        "end_effector": encode_end_effector(grid, p.arm, ee),
        "end_effector_rows": rows,
        "end_effector_cols": cols,
        "motion": encode_motion(p.arm, speed),
        "aperture": encode_aperture(p.gripper, opening),
        "holding": float(holding),
    }


def decode_height(p: ArmParameters, output: np.ndarray) -> float | None:
    """The height (m) at the centroid of a height field's supra-threshold output."""
    weights = np.where(output > ON, output, 0.0)
    total = float(weights.sum())
    if total <= 0.0:
        return None
    sample = float((weights * np.arange(len(output))).sum() / total)
    return (sample + 0.5) * p.height_range / p.height_samples


def grasp_height(p: ArmParameters, object_height: float) -> float:
    """End-effector height (m) that grasps an object of ``object_height``."""
    return max(p.grasp_min, p.grasp_fraction * object_height - p.grasp_offset)


def motor_command(arch: Architecture, motor: Motor) -> MotorCommand:
    """Read the motor fields (observation only)."""
    p = motor.parameters
    out = motor.outputs
    xy = motor.grid.centroid(arch[out["arm_target"].element].output, ON)
    ee = None
    if xy is not None:
        carried = decode_height(p.arm, arch[out["target_height"].element].output) or 0.0
        surface = decode_height(p.arm, arch[out["place_height"].element].output) or 0.0
        grasp = grasp_height(p.arm, carried)
        placing = float(arch[motor.behaviours["place.reach"].intention].output)
        grabbing = float(arch[motor.behaviours["grab.reach"].intention].output)
        z = surface + grasp + p.arm.place_margin if placing > grabbing else grasp
        ee = (xy[0], xy[1], z)
    aperture = arch[out["aperture"].element].output
    gripper = None
    if aperture.max() > ON:
        weights = np.where(aperture > ON, aperture, 0.0)
        centre = float((weights * np.arange(len(aperture))).sum() / weights.sum())
        middle = (p.gripper.closed_sample + p.gripper.open_sample) / 2
        gripper = "open" if centre > middle else "closed"
    return MotorCommand(ee, gripper)
