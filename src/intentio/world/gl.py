"""Headless OpenGL for MuJoCo: chosen before mujoco is imported (it reads MUJOCO_GL then)."""

from __future__ import annotations

import ctypes.util
import os

HELP = (
    "MuJoCo needs an OpenGL backend to render. Without a display intentio uses EGL "
    "(Debian/Ubuntu: apt-get install libegl1 libgl1-mesa-dri) or OSMesa (apt-get install "
    "libosmesa6, then MUJOCO_GL=osmesa). With a display, MUJOCO_GL=glfw."
)


def configure() -> str:
    """Pick MUJOCO_GL (egl, else osmesa) unless the user chose one or a display exists.
    Mesa's software rasteriser gets one thread unless the user chose otherwise: the small
    images of the robot's camera gain nothing from more, and its threads would take the
    cores from the engine and the vision encoder that run beside the camera."""
    os.environ.setdefault("LP_NUM_THREADS", "1")
    if "MUJOCO_GL" in os.environ:
        return os.environ["MUJOCO_GL"]
    if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
        return "default"
    if ctypes.util.find_library("EGL"):
        os.environ["MUJOCO_GL"] = "egl"
    elif ctypes.util.find_library("OSMesa"):
        os.environ["MUJOCO_GL"] = "osmesa"
        os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")
    else:
        os.environ["MUJOCO_GL"] = "egl"  # fails with HELP when a renderer is made
    return os.environ["MUJOCO_GL"]


configure()
