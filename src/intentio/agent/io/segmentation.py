"""Per-pixel sensing of one observation: hue, saturation, height above the table from depth and
the camera model, the object foreground, and its connected components (blobs).

Everything here is whole-array numpy / scikit-image; no loop runs over pixels. The robot is
excluded by colour alone: its links, pads and camera mast are grey (HSV saturation <= 0.17),
the palette's objects are saturated (> 0.8), so a foreground pixel must be both above the
table plane (depth) and saturated (colour).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from skimage.measure import label

from intentio.agent.parameters import VisionParameters
from intentio.world import Intrinsics, Observation

from .kernels import compiled


@dataclass(frozen=True)
class Segmentation:
    """Pixel maps of one observation (H x W each)."""

    foreground: np.ndarray  # bool: object pixel (above the table and saturated)
    behind_robot: np.ndarray  # bool: foreground pixel next to a nearer robot pixel
    labels: np.ndarray  # int32: blob index 1..n_blobs, 0 = no blob
    n_blobs: int
    height: np.ndarray  # float32 m above the table top; 0 on the table, the floor, the robot
    hue: np.ndarray  # float32 degrees 0..360 (0 at or below the table plane)
    saturation: np.ndarray  # float32 0..1 (0 at or below the table plane)
    depth: np.ndarray  # float32 metres along the optical axis
    rays: np.ndarray  # (H, W, 3) camera-frame direction of each pixel per metre of depth
    rotation: np.ndarray  # camera orientation (columns: x right, y up, z backward)
    origin: np.ndarray  # camera position (world frame)

    def points(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """World (= table frame) points of the given pixels, shape (N, 3)."""
        local = self.rays[rows, cols] * self.depth[rows, cols, None]
        return self.origin + local @ self.rotation.T


@lru_cache(maxsize=8)
def _camera_rays(intrinsics: Intrinsics) -> np.ndarray:
    """Per-pixel camera-frame directions (x right, y up, z backward) per metre of depth; the
    same pinhole model as :func:`intentio.world.pixel_to_world`."""
    f = intrinsics.focal
    v, u = np.mgrid[0 : intrinsics.height, 0 : intrinsics.width].astype(np.float64)
    x = (u + 0.5 - intrinsics.width / 2.0) / f
    y = -(v + 0.5 - intrinsics.height / 2.0) / f
    rays = np.stack([x, y, -np.ones_like(x)], axis=-1).astype(np.float32)
    rays.setflags(write=False)
    return rays


def hue_saturation_value(rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """HSV of 8-bit RGB pixels (..., 3) (hue in degrees), as skimage's ``rgb2hsv`` but in
    float32 on whole arrays (about 10x faster, which the per-tick budget needs)."""
    r, g, b = np.moveaxis(rgb, -1, 0).astype(np.float32)  # contiguous planes: fast
    value = np.maximum(np.maximum(r, g), b)
    chroma = value - np.minimum(np.minimum(r, g), b)
    scale = np.float32(60.0) / np.maximum(chroma, np.float32(1.0))
    hue = np.where(
        value == r,
        (g - b) * scale,
        np.where(
            value == g, (b - r) * scale + np.float32(120.0), (r - g) * scale + np.float32(240.0)
        ),
    )
    hue[hue < 0] += np.float32(360.0)
    hue[chroma == 0] = 0.0
    saturation = chroma / np.maximum(value, np.float32(1.0))
    return hue, saturation, value * np.float32(1.0 / 255.0)


def _edges(
    depth: np.ndarray, hue: np.ndarray, foreground: np.ndarray, params: VisionParameters
) -> np.ndarray:
    """Pixels on the far side of an occluding (depth) edge, or on the right/lower side of a
    colour (hue) edge between two foreground pixels, with a 4-neighbour; removing them splits
    touching or overlapping objects into their own blobs."""
    edges = np.zeros(depth.shape, dtype=bool)
    for axis in (0, 1):
        lead = [slice(None), slice(None)]
        trail = [slice(None), slice(None)]
        lead[axis], trail[axis] = slice(0, -1), slice(1, None)
        lead, trail = tuple(lead), tuple(trail)
        d = depth[trail] - depth[lead]
        h = np.abs(hue[trail] - hue[lead])
        colour_edge = (np.minimum(h, 360.0 - h) > params.hue_jump) & foreground[lead]
        edges[trail] |= (d > params.depth_jump) | colour_edge  # the second pixel is farther
        edges[lead] |= d < -params.depth_jump  # the first pixel is farther
    return edges


def _behind_robot(
    depth: np.ndarray, robot: np.ndarray, foreground: np.ndarray, jump: float
) -> np.ndarray:
    """Foreground pixels with a 4-neighbour on the robot (above the table, not foreground)
    that is nearer to the camera by more than ``jump``: the robot hides part of that object."""
    out = np.zeros(depth.shape, dtype=bool)
    for axis in (0, 1):
        lead = [slice(None), slice(None)]
        trail = [slice(None), slice(None)]
        lead[axis], trail[axis] = slice(0, -1), slice(1, None)
        lead, trail = tuple(lead), tuple(trail)
        d = depth[trail] - depth[lead]
        out[trail] |= foreground[trail] & robot[lead] & (d > jump)
        out[lead] |= foreground[lead] & robot[trail] & (d < -jump)
    return out


def segment_pixels(
    rgb: np.ndarray, depth: np.ndarray, z: np.ndarray, params: VisionParameters
) -> tuple[np.ndarray, ...]:
    """The per-pixel maps of :func:`segment` from the image, depth and height ``z`` of each
    pixel above the table plane: (hue, saturation, height, foreground, cut = foreground
    without edge pixels, behind_robot). The reference of the compiled loop
    (:func:`intentio.agent.io.pixel_kernels.segment_pixels`)."""
    # colour only where depth says "above the table" (a fraction of the image): half the cost
    above = np.flatnonzero(z > params.foreground_height)
    hue = np.zeros(depth.shape, dtype=np.float32)
    saturation = np.zeros(depth.shape, dtype=np.float32)
    h, sat, value = hue_saturation_value(rgb.reshape(-1, 3)[above])
    hue.ravel()[above], saturation.ravel()[above] = h, sat
    foreground = np.zeros(depth.shape, dtype=bool)
    foreground.ravel()[above] = (sat > params.min_saturation) & (value > params.min_value)
    height = np.where(foreground, z, np.float32(0.0)).astype(np.float32)
    cut = foreground & ~_edges(depth, hue, foreground, params)
    robot = np.zeros(depth.shape, dtype=bool)
    robot.ravel()[above] = ~foreground.ravel()[above]  # above the table and grey
    behind = _behind_robot(depth, robot, foreground, params.depth_jump)
    return hue, saturation, height, foreground, cut, behind


def segment(obs: Observation, params: VisionParameters | None = None) -> Segmentation:
    """Foreground, height above the table and blobs of one observation."""
    params = params or VisionParameters()
    depth = np.asarray(obs.depth, dtype=np.float32)
    if depth.shape != obs.rgb.shape[:2] or obs.rgb.shape[2:] != (3,):
        raise ValueError(
            f"observation: rgb {obs.rgb.shape} and depth {depth.shape} must be H x W x 3 and "
            "H x W of the same size"
        )
    if depth.shape != (obs.intrinsics.height, obs.intrinsics.width):
        raise ValueError(
            f"observation: images are {depth.shape[1]}x{depth.shape[0]} but the intrinsics say "
            f"{obs.intrinsics.width}x{obs.intrinsics.height}"
        )
    rotation = np.asarray(obs.camera_pose.rotation, dtype=np.float64)
    origin = np.asarray(obs.camera_pose.position, dtype=np.float64)
    rays = _camera_rays(obs.intrinsics)
    z = np.float32(origin[2]) + (rays @ rotation[2].astype(np.float32)) * depth
    kernels = compiled()
    if kernels is None:
        pixels = segment_pixels(obs.rgb, depth, z, params)
    else:
        thresholds = (params.foreground_height, params.min_saturation, params.min_value,
                      params.depth_jump, params.hue_jump)  # fmt: skip
        pixels = kernels.segment_pixels(
            np.ascontiguousarray(obs.rgb), depth, z, *(np.float32(t) for t in thresholds)
        )
    hue, saturation, height, foreground, cut, behind = pixels
    labels, n_blobs = label(cut, connectivity=1, return_num=True)
    return Segmentation(
        foreground=foreground,
        behind_robot=behind,
        labels=labels.astype(np.int32, copy=False),
        n_blobs=int(n_blobs),
        height=height,
        hue=hue,
        saturation=saturation,
        depth=depth,
        rays=rays,
        rotation=rotation,
        origin=origin,
    )
