"""A labelled stand-in for the vision front end, for perception tests in the world.

Colour, saliency, height and table position come from the pixels and depth of the
observation (HSV of the image, the camera model); the SHAPE map is scripted: each object pixel
gets the shape of the nearest ground-truth object (``World.ground_truth``, tests only). The
product uses ``intentio.agent.io.encode_observation`` instead.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from matplotlib.colors import rgb_to_hsv

from intentio.world import SHAPES, depth_image_points


@dataclass
class ScriptedFeatures:
    hue: np.ndarray
    saliency: np.ndarray
    height: np.ndarray
    shape: np.ndarray
    table_xy: np.ndarray


def _blocks(image: np.ndarray, rows: int, cols: int) -> np.ndarray:
    h, w = image.shape[:2]
    return image.reshape(rows, h // rows, cols, w // cols, *image.shape[2:]).mean(axis=(1, 3))


class ScriptedEncoder:
    """``encoder(observation) -> ScriptedFeatures`` with ground-truth shapes (labelled)."""

    def __init__(self, world, grid=(48, 64), n_hue=72, hue_sigma=1.5) -> None:
        self.world, self.grid, self.n_hue, self.hue_sigma = world, grid, n_hue, hue_sigma

    def __call__(self, obs) -> ScriptedFeatures:
        rows, cols = self.grid
        hsv = rgb_to_hsv(obs.rgb.astype(float) / 255.0)
        points = depth_image_points(obs.depth, obs.intrinsics, obs.camera_pose)
        points = _blocks(points, rows, cols)
        sat = _blocks(hsv[..., 1], rows, cols)
        hue = _blocks(np.stack([np.cos(2 * np.pi * hsv[..., 0]),
                                np.sin(2 * np.pi * hsv[..., 0])], -1), rows, cols)  # fmt: skip
        hue_frac = (np.arctan2(hue[..., 1], hue[..., 0]) / (2 * np.pi)) % 1.0
        height = np.clip(points[..., 2], 0.0, None)
        on_table = (np.abs(points[..., 0]) < 0.5) & (np.abs(points[..., 1]) < 0.5)
        saliency = np.clip((sat - 0.3) / 0.2, 0.0, 1.0) * on_table
        centres = np.arange(self.n_hue)
        d = np.abs(hue_frac[..., None] * self.n_hue - centres)
        d = np.minimum(d, self.n_hue - d)
        hue_code = np.exp(-(d**2) / (2 * self.hue_sigma**2)) * saliency[..., None]
        shape = np.zeros((rows, cols, len(SHAPES)))
        truth = self.world.ground_truth()
        if truth:
            centres_xy = np.array([t.position[:2] for t in truth])
            dist = np.linalg.norm(points[..., None, :2] - centres_xy, axis=-1)
            nearest = np.argmin(dist, axis=-1)
            kinds = np.array([SHAPES.index(t.shape) for t in truth])[nearest]
            shape[np.indices((rows, cols))[0], np.indices((rows, cols))[1], kinds] = 1.0
            shape *= (saliency * (dist.min(axis=-1) < 0.1))[..., None]
        return ScriptedFeatures(hue_code, saliency, height, shape, points[..., :2])
