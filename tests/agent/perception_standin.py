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


class ScriptedEncoder:
    """``encoder(observation) -> ScriptedFeatures`` with ground-truth shapes (labelled)."""

    def __init__(self, world, grid=(48, 64), n_hue=72, hue_sigma=1.5) -> None:
        self.world, self.grid, self.n_hue, self.hue_sigma = world, grid, n_hue, hue_sigma

    def __call__(self, obs) -> ScriptedFeatures:
        rows, cols = self.grid
        # one pixel per retinal sample: colour, depth and position of the same pixel
        step = (obs.depth.shape[0] // rows, obs.depth.shape[1] // cols)
        points = depth_image_points(obs.depth, obs.intrinsics, obs.camera_pose)
        points = points[:: step[0], :: step[1]]
        hsv = rgb_to_hsv(obs.rgb[:: step[0], :: step[1]].astype(float) / 255.0)
        sat = hsv[..., 1]
        hue_frac = hsv[..., 0]
        height = np.clip(points[..., 2], 0.0, None)
        half = np.asarray(self.world.scene.table.size) / 2 - 0.01
        on_table = (
            (np.abs(points[..., 0]) < half[0])
            & (np.abs(points[..., 1]) < half[1])
            & (points[..., 2] > -0.005)
        )
        saliency = np.clip((sat - 0.3) / 0.2, 0.0, 1.0) * on_table
        centres = np.arange(self.n_hue)
        d = np.abs(hue_frac[..., None] * self.n_hue - centres)
        d = np.minimum(d, self.n_hue - d)
        hue_code = np.zeros(d.shape)
        salient = saliency > 0
        hue_code[salient] = np.exp(-(d[salient] ** 2) / (2 * self.hue_sigma**2))
        hue_code *= saliency[..., None]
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
