"""The simulated table-top world: a MuJoCo arm with a gripper, a pan/tilt RGB-D camera and
coloured objects. It takes commands and returns observations; it knows nothing of neurons."""

# chooses the OpenGL backend (EGL when headless) before anything imports mujoco
from . import gl  # noqa: F401

# isort: split

# MuJoCo's warnings go to logging instead of a MUJOCO_LOG.TXT in the current directory
from . import mujoco_log  # noqa: F401

# isort: split

from .camera import (
    CameraPose,
    Intrinsics,
    depth_image_points,
    pan_tilt_towards,
    pixel_to_world,
    world_to_pixel,
)
from .palette import COLOURS, DEFAULT_SIZES, SHAPES, hue_degrees
from .scene import Scene, SceneError, SceneObject, load_scene, parse_scene_text
from .world import ObjectState, Observation, World

__all__ = [
    "COLOURS",
    "DEFAULT_SIZES",
    "SHAPES",
    "CameraPose",
    "Intrinsics",
    "ObjectState",
    "Observation",
    "Scene",
    "SceneError",
    "SceneObject",
    "World",
    "depth_image_points",
    "hue_degrees",
    "load_scene",
    "pan_tilt_towards",
    "parse_scene_text",
    "pixel_to_world",
    "world_to_pixel",
]
