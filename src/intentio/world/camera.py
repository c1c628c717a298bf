"""Pinhole geometry of the pan/tilt camera: pixels and depth to world points and back, and
the pan/tilt that centres a point. Shared by tests and the agent's sensor interface."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Intrinsics:
    """MuJoCo's camera: square pixels, vertical field of view ``fovy``, centre at W/2, H/2."""

    width: int
    height: int
    fovy_deg: float

    @property
    def focal(self) -> float:
        """Focal length in pixels (fx = fy)."""
        return (self.height / 2.0) / math.tan(math.radians(self.fovy_deg) / 2.0)


@dataclass(frozen=True)
class CameraPose:
    """Camera position and orientation (columns: x right, y up, z backward), world frame."""

    position: np.ndarray
    rotation: np.ndarray


def pixel_to_world(u, v, depth, intrinsics: Intrinsics, pose: CameraPose) -> np.ndarray:
    """World points of pixels (column ``u``, row ``v``) at metric ``depth`` (along the axis)."""
    u, v, depth = np.asarray(u, float), np.asarray(v, float), np.asarray(depth, float)
    f = intrinsics.focal
    x = (u + 0.5 - intrinsics.width / 2.0) / f * depth
    y = -(v + 0.5 - intrinsics.height / 2.0) / f * depth
    local = np.stack([x, y, -depth], axis=-1)
    return pose.position + local @ pose.rotation.T


def world_to_pixel(points, intrinsics: Intrinsics, pose: CameraPose) -> tuple[np.ndarray, ...]:
    """(u, v, depth) of world points."""
    local = (np.asarray(points, float) - pose.position) @ pose.rotation
    depth = -local[..., 2]
    f = intrinsics.focal
    u = f * local[..., 0] / depth + intrinsics.width / 2.0 - 0.5
    v = -f * local[..., 1] / depth + intrinsics.height / 2.0 - 0.5
    return u, v, depth


def pan_tilt_towards(point, pivot) -> tuple[float, float]:
    """Pan and tilt (radians) that point the camera's optical axis at ``point``; the axis
    passes through the pan/tilt ``pivot``. Positive tilt looks down."""
    d = np.asarray(point, float) - np.asarray(pivot, float)
    return math.atan2(d[1], d[0]), math.atan2(-d[2], math.hypot(d[0], d[1]))


def depth_image_points(depth: np.ndarray, intrinsics: Intrinsics, pose: CameraPose) -> np.ndarray:
    """World points of every pixel of a depth image, shape (H, W, 3)."""
    v, u = np.mgrid[0 : depth.shape[0], 0 : depth.shape[1]]
    return pixel_to_world(u, v, depth, intrinsics, pose)
