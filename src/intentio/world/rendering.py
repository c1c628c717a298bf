"""One render pass per observation: colour and metric depth from the same frame.

The scene is captured from the state (:meth:`RGBDCamera.capture`, no GL) apart from drawing
it (:meth:`RGBDCamera.draw`), so that a camera thread can draw while the physics goes on.

``mujoco.Renderer`` renders colour and depth in two passes; reading both buffers after a
single ``mjr_render`` halves the cost (the model disables multisampling, which would corrupt
the depth buffer).
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from typing import TypeVar

import mujoco
import numpy as np

from intentio.threads import lower_priority

Result = TypeVar("Result")


class RGBDCamera:
    """Renders a model camera to an RGB image and a depth image (metres along the axis)."""

    def __init__(self, model: mujoco.MjModel, camera: str, width: int, height: int) -> None:
        self.model = model
        self.width, self.height = width, height
        self.gl = mujoco.GLContext(width, height)
        self.gl.make_current()
        self.scene = mujoco.MjvScene(model, maxgeom=2000)
        self.context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self.context)
        self.viewport = mujoco.MjrRect(0, 0, width, height)
        self.option = mujoco.MjvOption()
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self.camera.fixedcamid = model.camera(camera).id
        self._rgb = np.empty((height, width, 3), dtype=np.uint8)
        self._depth = np.empty((height, width), dtype=np.float32)
        extent = model.stat.extent
        self.near = model.vis.map.znear * extent
        self.far = model.vis.map.zfar * extent

    def render(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """(rgb uint8 H x W x 3, depth float32 H x W) of the current state."""
        self.capture(data)
        return self.draw()

    def capture(self, data: mujoco.MjData) -> None:
        """Take the scene from ``data`` now (no GL: any thread); :meth:`draw` renders it."""
        mujoco.mjv_updateScene(
            self.model, data, self.option, None, self.camera, mujoco.mjtCatBit.mjCAT_ALL, self.scene
        )

    def draw(self) -> tuple[np.ndarray, np.ndarray]:
        """(rgb, depth) of the scene last captured, on the thread that made this camera."""
        self.gl.make_current()
        mujoco.mjr_render(self.viewport, self.scene, self.context)
        mujoco.mjr_readPixels(self._rgb, self._depth, self.viewport, self.context)
        rgb = np.flipud(self._rgb).copy()
        buffer = np.flipud(self._depth)
        depth = (self.near / (1.0 - buffer * (1.0 - self.near / self.far))).astype(np.float32)
        return rgb, depth

    def close(self) -> None:
        """Release the GL resources."""
        self.context.free()
        self.gl.free()


class CameraThread:
    """An :class:`RGBDCamera` made, drawn and freed on one thread of its own, so that frames
    are drawn while the caller goes on (a GL context belongs to the thread it is current on).
    With a window-system backend (GLFW: ``MUJOCO_GL`` unset with a display, or ``glfw``),
    whose windows belong to the main thread, everything runs in line instead."""

    def __init__(self, model: mujoco.MjModel, camera: str, width: int, height: int) -> None:
        in_line = os.environ.get("MUJOCO_GL") not in ("egl", "osmesa")
        self._thread = None
        if not in_line:  # drawing waits for the loop's own work (a lower priority)
            self._thread = ThreadPoolExecutor(1, "intentio-camera", initializer=lower_priority)
        self._ident = self.submit(threading.get_ident).result()
        try:
            self.camera = self.submit(RGBDCamera, model, camera, width, height).result()
        except BaseException:
            self.close()
            raise

    def submit(self, job: Callable[..., Result], *args) -> Future[Result]:
        """Run ``job(*args)`` on the camera's thread (in line: now)."""
        if self._thread is not None:
            return self._thread.submit(job, *args)
        done: Future[Result] = Future()
        try:
            done.set_result(job(*args))
        except Exception as exc:  # noqa: BLE001 - handed to the caller as the thread would
            done.set_exception(exc)
        return done

    def close(self) -> None:
        """Free the GL resources on their thread and end the thread (idempotent)."""
        camera, self.camera = getattr(self, "camera", None), None
        on_it = threading.get_ident() == self._ident  # e.g. a garbage collection it ran
        if camera is not None:
            camera.close() if on_it else self.submit(camera.close).result()
        if self._thread is not None:
            self._thread.shutdown(wait=not on_it)
            self._thread = None
