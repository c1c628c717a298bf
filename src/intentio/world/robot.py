"""The arm: damped-least-squares IK for a gripper pointing down, and a servo-like controller
that moves the end-effector set-point under a speed limit, approaching targets from above."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from .assets import ARM_JOINTS, HOME


@dataclass
class ArmLimits:
    """Speed limits and the approach height."""

    speed: float = 0.30  # m/s of the end-effector set-point
    yaw_speed: float = math.radians(180.0)  # rad/s
    safe_height: float = 0.16  # above the table: travel height between distant targets
    close_enough: float = 0.008  # horizontal distance (m) at which the descent starts


def target_rotation(yaw: float) -> np.ndarray:
    """Gripper frame pointing down (approach = -z), fingers closing along (cos, sin, 0)."""
    x = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    z = np.array([0.0, 0.0, -1.0])
    return np.column_stack([x, np.cross(z, x), z])


def rotation_error(current: np.ndarray, wanted: np.ndarray) -> np.ndarray:
    """Half the sum of the cross products of the frames' corresponding axes (columns): the
    orientation error of damped-least-squares IK. The same floating-point operations in the
    same order as ``0.5 * np.cross(current.T, wanted.T).sum(axis=0)``, on Python floats:
    ~15x faster for one 3 x 3 pair, and this runs every IK iteration."""
    a, b = current.tolist(), wanted.tolist()  # a[k][i]: component k of axis i
    total = []
    for j, k in ((1, 2), (2, 0), (0, 1)):
        terms = [a[j][i] * b[k][i] - a[k][i] * b[j][i] for i in range(3)]
        total.append(0.5 * ((terms[0] + terms[1]) + terms[2]))
    return np.array(total)


def _wrapped(angle: float) -> float:
    """``angle`` wrapped into [-pi, pi)."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


class ArmIK:
    """Damped least squares on position and orientation of the 'ee' site, with a pull to the
    home posture in the null space."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model = model
        self.data = mujoco.MjData(model)
        self.site = model.site("ee").id
        self.qadr = np.array([model.joint(j).qposadr[0] for j in ARM_JOINTS])
        self.dofs = np.array([model.joint(j).dofadr[0] for j in ARM_JOINTS])
        self.lower = np.array([model.joint(j).range[0] for j in ARM_JOINTS])
        self.upper = np.array([model.joint(j).range[1] for j in ARM_JOINTS])
        self.home = np.array(HOME)
        self.jacp = np.zeros((3, model.nv))
        self.jacr = np.zeros((3, model.nv))

    def solve(
        self,
        q: np.ndarray,
        position: np.ndarray,
        yaw: float,
        iterations: int = 8,
        damping: float = 0.02,
    ) -> np.ndarray:
        """Joint angles near ``q`` that put the gripper at ``position`` pointing down."""
        d, m = self.data, self.model
        q = np.array(q, dtype=float)
        rotation = target_rotation(yaw)
        for iteration in range(iterations):
            d.qpos[self.qadr] = q
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            current = d.site_xmat[self.site].reshape(3, 3)
            error_p = position - d.site_xpos[self.site]
            error_r = rotation_error(current, rotation)
            if error_p @ error_p < 4e-8 and error_r @ error_r < 4e-6 and iteration:
                break
            mujoco.mj_jacSite(m, d, self.jacp, self.jacr, self.site)
            jac = np.vstack([self.jacp[:, self.dofs], 0.5 * self.jacr[:, self.dofs]])
            error = np.concatenate([error_p, 0.5 * error_r])
            gram = jac @ jac.T + damping**2 * np.eye(6)
            step = jac.T @ np.linalg.solve(gram, error)
            if iteration == 0:  # drift towards the home posture once per solve, in null space
                pull = 0.05 * (self.home - q)
                step += pull - jac.T @ np.linalg.solve(gram, jac @ pull)
            q = np.clip(q + step, self.lower, self.upper)
        return q

    def yaw_error(self, q: np.ndarray, yaw: float) -> float:
        """Angle (rad) between the finger axis of the solution ``q`` and that of ``yaw``."""
        self.data.qpos[self.qadr] = q
        mujoco.mj_kinematics(self.model, self.data)
        axis = self.data.site_xmat[self.site].reshape(3, 3)[:, 0]
        return abs(_wrapped(math.atan2(axis[1], axis[0]) - yaw))

    def position_error(self, q: np.ndarray, position: np.ndarray) -> float:
        """How far the solution's gripper is from ``position`` (m)."""
        self.data.qpos[self.qadr] = q
        mujoco.mj_kinematics(self.model, self.data)
        return float(np.linalg.norm(self.data.site_xpos[self.site] - position))


REACH_ITERATIONS = 60  # IK iterations that tell whether a wrist yaw is within its range
YAW_SAME = math.radians(5.0)  # a requested finger axis this close to the last is the same
YAW_SLACK = math.radians(5.0)  # the IK reaching a yaw within this has it in range


class ArmController:
    """Moves a set-point towards the commanded target (up, across, down) and servos to it."""

    def __init__(self, model: mujoco.MjModel, limits: ArmLimits | None = None) -> None:
        self.ik = ArmIK(model)
        self.limits = limits or ArmLimits()
        self.joint_targets = np.array(HOME)
        d = self.ik.data
        d.qpos[self.ik.qadr] = self.joint_targets
        mujoco.mj_kinematics(model, d)
        self.setpoint = d.site_xpos[self.ik.site].copy()
        self.yaw = 0.0
        self.target = None
        self.target_yaw = 0.0
        self._requested_yaw = 0.0

    def command(self, target, yaw: float | None = None) -> None:
        """A new end-effector target (m, world frame) and gripper yaw (rad). The two fingers
        are alike, so ``yaw`` and ``yaw + pi`` grasp the same way: the one the wrist reaches
        from where it is (its joint range ends near the home posture's) is taken."""
        self.target = None if target is None else np.asarray(target, dtype=float)
        if yaw is None:
            return
        # the same finger axis as requested before (a perceived axis jitters by a degree or
        # two): keep the chosen way round, or the wrist would swing half a turn back and forth
        if abs(_wrapped(2 * (float(yaw) - self._requested_yaw))) / 2 < YAW_SAME:
            return
        self._requested_yaw = float(yaw)
        # the same finger axis nearest the present target (within a quarter turn of it)
        nearest = self.target_yaw + _wrapped(2 * (float(yaw) - self.target_yaw)) / 2
        if self._unreachable(nearest) > YAW_SLACK:  # beyond the wrist's range: the other way
            other = nearest + math.pi if nearest < self.target_yaw else nearest - math.pi
            nearest = min((nearest, other), key=self._unreachable)
        self.target_yaw = nearest

    def _unreachable(self, yaw: float) -> float:
        """How far (rad) the wrist stays from ``yaw`` here: the IK's remaining error."""
        q = self.ik.solve(self.joint_targets, self.setpoint, yaw, iterations=REACH_ITERATIONS)
        return self.ik.yaw_error(q, yaw)

    def update(self, period: float) -> np.ndarray:
        """Advance the set-point by one control period (s); return joint targets."""
        lim = self.limits
        if self.target is not None:
            goal = self._next_waypoint()
            delta = goal - self.setpoint
            distance = float(np.linalg.norm(delta))
            step = lim.speed * period
            self.setpoint = goal if distance <= step else self.setpoint + delta * step / distance
        dyaw = _wrapped(self.target_yaw - self.yaw)
        self.yaw += float(np.clip(dyaw, -lim.yaw_speed * period, lim.yaw_speed * period))
        self.joint_targets = self.ik.solve(self.joint_targets, self.setpoint, self.yaw)
        return self.joint_targets

    def _next_waypoint(self) -> np.ndarray:
        lim, s, g = self.limits, self.setpoint, self.target
        horizontal = float(np.linalg.norm(g[:2] - s[:2]))
        if horizontal <= lim.close_enough:
            return g
        travel = max(lim.safe_height, g[2])
        if s[2] < travel - 1e-4:  # lift first
            return np.array([s[0], s[1], travel])
        return np.array([g[0], g[1], travel])
