"""The simulated table-top world (MuJoCo): commands in, observations out, no neurons."""

from __future__ import annotations

import math
import os
import weakref
from concurrent.futures import Future
from dataclasses import dataclass, replace
from pathlib import Path

import mujoco
import numpy as np

from .assets import ARM_JOINTS, CAMERA_FOVY, CAMERA_MAST, FINGER_TRAVEL, HOME, build_mjcf
from .camera import CameraPose, Intrinsics, pan_tilt_towards
from .palette import COLOURS
from .rendering import CameraThread
from .robot import ArmController, ArmLimits
from .scene import Scene, load_scene

PHYSICS_STEP_MS = 2.0
CONTROL_PERIOD_MS = 20.0
CAMERA_SPEED = math.radians(120.0)  # rad/s of the pan/tilt set-points
DEFAULT_VIEW = pan_tilt_towards((0.0, 0.0, 0.0), CAMERA_MAST)


@dataclass
class Observation:
    """What the robot senses at one moment."""

    rgb: np.ndarray  # H x W x 3 uint8
    depth: np.ndarray  # H x W float32, metres along the optical axis
    pan: float  # radians
    tilt: float  # radians (positive looks down)
    camera_pose: CameraPose
    intrinsics: Intrinsics
    ee_position: np.ndarray  # metres, world frame (table top at z = 0)
    gripper_opening: float  # metres between the finger pads
    holding: bool  # both finger pads touch the same object
    time_ms: float


@dataclass
class ObjectState:
    """Ground truth of one object (for evaluation and tests only)."""

    name: str
    shape: str
    color: str
    position: np.ndarray
    yaw: float  # radians


class World:
    """The table, the arm with its gripper, the pan/tilt RGB-D camera and the objects.

    Physics and rendering use no random numbers: the same scene and commands give
    bit-identical observations. ``seed`` is kept with the world for the records of a run.
    """

    def __init__(
        self,
        scene: Scene,
        seed: int = 0,
        width: int = 128,
        height: int = 96,
        limits: ArmLimits | None = None,
    ) -> None:
        self.scene = scene
        self.seed = seed
        self.model = mujoco.MjModel.from_xml_string(build_mjcf(scene, PHYSICS_STEP_MS / 1000))
        self.data = mujoco.MjData(self.model)
        self.width, self.height = width, height
        self.names = scene.names()
        m = self.model
        self._arm_qadr = np.array([m.joint(j).qposadr[0] for j in ARM_JOINTS])
        self._arm_act = np.array([m.actuator(j).id for j in ARM_JOINTS])
        self._finger_act = [m.actuator("finger_left").id, m.actuator("finger_right").id]
        self._finger_q = [m.joint("finger_left").qposadr[0], m.joint("finger_right").qposadr[0]]
        self._cam_act = [m.actuator("camera_pan").id, m.actuator("camera_tilt").id]
        self._cam_q = [m.joint("camera_pan").qposadr[0], m.joint("camera_tilt").qposadr[0]]
        self._pad_left, self._pad_right = m.geom("pad_left").id, m.geom("pad_right").id
        self._object_bodies = {m.body(f"obj:{n}").id: n for n in self.names}
        self._is_object_body = np.zeros(m.nbody, bool)
        self._is_object_body[list(self._object_bodies)] = True
        self._ee = m.site("ee").id
        self._camera = m.camera("eye").id
        self.data.qpos[self._arm_qadr] = HOME
        self.data.qpos[self._cam_q] = DEFAULT_VIEW
        self.data.ctrl[self._arm_act] = HOME
        self.data.ctrl[self._cam_act] = DEFAULT_VIEW
        self.data.ctrl[self._finger_act] = FINGER_TRAVEL
        self.data.qpos[self._finger_q] = FINGER_TRAVEL
        mujoco.mj_forward(m, self.data)
        self.arm = ArmController(m, limits)
        self.camera_setpoint = np.array(DEFAULT_VIEW, dtype=float)
        self.camera_target = self.camera_setpoint.copy()
        self.gripper = "open"
        self._renderers: dict[str, mujoco.Renderer] = {}
        self._eye: CameraThread | None = None  # the robot's camera, on its own thread
        self._frame: Future[Observation] | None = None
        self._since_control = CONTROL_PERIOD_MS  # control runs on the first step

    @classmethod
    def from_scene(cls, scene: Scene | str | os.PathLike, seed: int = 0, **kwargs) -> World:
        """A world from a Scene or a scene file."""
        if not isinstance(scene, Scene):
            scene = load_scene(Path(scene))
        return cls(scene, seed=seed, **kwargs)

    # -- commands ---------------------------------------------------------------------------
    def command(
        self,
        ee_target=None,
        gripper: str | None = None,
        camera=None,
        align_to_object: bool = False,
        yaw: float | None = None,
    ) -> None:
        """Set targets: end effector (x, y, z in m), gripper 'open'/'closed', camera
        (pan, tilt in rad). ``align_to_object`` turns the gripper to grasp the object under
        the target across its narrow side; ``yaw`` sets the gripper yaw directly."""
        if ee_target is not None:
            target = np.asarray(ee_target, dtype=float)
            if align_to_object:
                yaw = self._grasp_yaw(target)
            self.arm.command(target, yaw)
        elif yaw is not None:
            self.arm.command(self.arm.target, yaw)
        if gripper is not None:
            if gripper not in ("open", "closed"):
                raise ValueError(f"gripper must be 'open' or 'closed', got {gripper!r}")
            self.gripper = gripper
        if camera is not None:
            self.camera_target = np.asarray(camera, dtype=float)

    def _grasp_yaw(self, target: np.ndarray) -> float:
        best, best_distance = None, 0.06
        for state in self.ground_truth():
            distance = float(np.linalg.norm(state.position[:2] - target[:2]))
            if distance < best_distance:
                best, best_distance = state, distance
        if best is None:
            return self.arm.target_yaw
        # fingers close along the gripper x axis: across the object's narrow side (its y)
        yaw = best.yaw + math.pi / 2 if best.shape in ("block", "banana") else best.yaw
        current = self.arm.yaw
        # the gripper is symmetric: pick the equivalent yaw closest to the current one
        candidates = [yaw + k * math.pi for k in range(-2, 3)]
        return min(candidates, key=lambda c: abs(c - current))

    # -- time -------------------------------------------------------------------------------
    def step(self, duration_ms: float) -> None:
        """Advance by ``duration_ms`` (a whole number of 2 ms physics steps)."""
        steps = round(duration_ms / PHYSICS_STEP_MS)
        if steps < 0 or abs(steps * PHYSICS_STEP_MS - duration_ms) > 1e-9:
            raise ValueError(f"step({duration_ms}): use a multiple of {PHYSICS_STEP_MS} ms")
        for _ in range(steps):
            if self._since_control >= CONTROL_PERIOD_MS:
                self._control(CONTROL_PERIOD_MS / 1000.0)
                self._since_control = 0.0
            mujoco.mj_step(self.model, self.data)
            self._since_control += PHYSICS_STEP_MS

    def _control(self, period: float) -> None:
        self.data.ctrl[self._arm_act] = self.arm.update(period)
        delta = self.camera_target - self.camera_setpoint
        self.camera_setpoint += np.clip(delta, -CAMERA_SPEED * period, CAMERA_SPEED * period)
        self.data.ctrl[self._cam_act] = self.camera_setpoint
        self.data.ctrl[self._finger_act] = FINGER_TRAVEL if self.gripper == "open" else 0.0

    @property
    def time_ms(self) -> float:
        """Simulated time in ms."""
        return self.data.time * 1000.0

    # -- sensing ----------------------------------------------------------------------------
    def _renderer(self, kind: str, width: int, height: int) -> mujoco.Renderer:
        key = f"{kind}:{width}x{height}"
        if key not in self._renderers:
            try:
                renderer = mujoco.Renderer(self.model, height, width)
            except Exception as exc:  # noqa: BLE001 - any GL failure gets the same advice
                from .gl import HELP

                raise RuntimeError(f"cannot create a renderer ({exc}). {HELP}") from exc
            if kind == "depth":
                renderer.enable_depth_rendering()
            elif kind == "segmentation":
                renderer.enable_segmentation_rendering()
            self._renderers[key] = renderer
        return self._renderers[key]

    def camera_pose(self) -> CameraPose:
        """Where the camera is and how it is turned, now."""
        return CameraPose(
            self.data.cam_xpos[self._camera].copy(),
            self.data.cam_xmat[self._camera].reshape(3, 3).copy(),
        )

    def intrinsics(self) -> Intrinsics:
        """The camera's pinhole parameters."""
        return Intrinsics(self.width, self.height, CAMERA_FOVY)

    def render(self, kind: str = "rgb") -> np.ndarray:
        """An image of the camera: 'rgb', 'depth' or 'segmentation' (geom ids)."""
        renderer = self._renderer(kind, self.width, self.height)
        renderer.update_scene(self.data, camera="eye")
        image = renderer.render()
        if kind == "depth":
            return image.astype(np.float32)
        if kind == "segmentation":
            return image[..., 0].copy()
        return image.copy()

    def observe(self, images: bool = True) -> Observation:
        """The robot's senses: colour and depth images, camera angles, end effector.
        ``images=False`` skips rendering (empty rgb and depth) for a body-only loop."""
        if not images:
            rgb, depth = np.zeros((0, 0, 3), np.uint8), np.zeros((0, 0), np.float32)
            return self._observation(rgb, depth)
        return self.observe_later().result()

    def observe_later(self) -> Future[Observation]:
        """The senses now, with the images drawn on the camera's own thread: the scene and
        every other sense are taken at the call (stepping the world afterwards changes
        nothing of them), the future gives the whole observation once the frame is drawn.
        One frame at a time: a call waits until the previous frame is drawn."""
        if self._eye is None:
            try:
                self._eye = CameraThread(self.model, "eye", self.width, self.height)
            except Exception as exc:  # noqa: BLE001 - any GL failure gets the same advice
                from .gl import HELP

                raise RuntimeError(f"cannot create a renderer ({exc}). {HELP}") from exc
            # a world dropped without close() frees its context on the camera's thread (freed
            # from another thread, the context stays allocated: ~80 MB per world)
            weakref.finalize(self, self._eye.close).atexit = False
        frame, self._frame = self._frame, None
        if frame is not None:
            frame.exception()  # wait for the previous frame (its error was its caller's)
        camera = self._eye.camera
        camera.capture(self.data)
        senses = self._observation(np.zeros((0, 0, 3), np.uint8), np.zeros((0, 0), np.float32))

        def develop() -> Observation:
            rgb, depth = camera.draw()
            return replace(senses, rgb=rgb, depth=depth)

        self._frame = self._eye.submit(develop)
        return self._frame

    def _observation(self, rgb: np.ndarray, depth: np.ndarray) -> Observation:
        return Observation(
            rgb=rgb,
            depth=depth,
            pan=float(self.data.qpos[self._cam_q[0]]),
            tilt=float(self.data.qpos[self._cam_q[1]]),
            camera_pose=self.camera_pose(),
            intrinsics=self.intrinsics(),
            ee_position=self.data.site_xpos[self._ee].copy(),
            gripper_opening=float(self.data.qpos[self._finger_q].sum()),
            holding=self.holding(),
            time_ms=self.time_ms,
        )

    def holding(self) -> bool:
        """Both finger pads touch the same object."""
        pairs = self.data.contact.geom  # (ncon, 2) geom ids
        if not len(pairs):
            return False
        bodies = self.model.geom_bodyid[pairs]
        on_object = self._is_object_body[bodies]
        # per pad: the object bodies the other geom of its contacts belongs to
        left = set(bodies[:, 1][(pairs[:, 0] == self._pad_left) & on_object[:, 1]])
        left |= set(bodies[:, 0][(pairs[:, 1] == self._pad_left) & on_object[:, 0]])
        right = set(bodies[:, 1][(pairs[:, 0] == self._pad_right) & on_object[:, 1]])
        right |= set(bodies[:, 0][(pairs[:, 1] == self._pad_right) & on_object[:, 0]])
        return bool(left & right)

    # -- evaluation only ----------------------------------------------------------------------
    def ground_truth(self) -> list[ObjectState]:
        """Object poses (for evaluation and tests; the agent never calls this)."""
        out = []
        for obj, name in zip(self.scene.objects, self.names):
            body = self.model.body(f"obj:{name}").id
            q = self.data.xquat[body]
            yaw = math.atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] ** 2 + q[3] ** 2))
            out.append(ObjectState(name, obj.shape, obj.color, self.data.xpos[body].copy(), yaw))
        return out

    def object_geoms(self, name: str) -> list[int]:
        """Geom ids of an object (to read it in segmentation images)."""
        body = self.model.body(f"obj:{name}").id
        return [g for g in range(self.model.ngeom) if self.model.geom_bodyid[g] == body]

    def render_overview(self, width: int = 640, height: int = 480) -> np.ndarray:
        """A fixed third-person view for reports."""
        renderer = self._renderer("rgb", width, height)
        renderer.update_scene(self.data, camera="overview")
        return renderer.render().copy()

    def close(self) -> None:
        """Free the renderers."""
        for r in self._renderers.values():
            r.close()
        self._renderers.clear()
        if self._eye is not None:
            self._eye.close()
            self._eye, self._frame = None, None

    # -- evaluation and test harness only (the agent never calls these) ----------------------
    def move_object(self, name: str, xy, yaw: float | None = None) -> None:
        """Put an object at table point ``xy`` (m), at rest, keeping its height, and its yaw
        unless ``yaw`` (radians) is given. For tests and evaluation of change detection."""
        if name not in self.names:
            raise KeyError(f"move_object: no object {name!r}; objects: {', '.join(self.names)}")
        joint = self.model.joint(f"obj:{name}")
        qpos, dof = joint.qposadr[0], joint.dofadr[0]
        self.data.qpos[qpos : qpos + 2] = np.asarray(xy, dtype=float)
        if yaw is not None:
            self.data.qpos[qpos + 3 : qpos + 7] = (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))
        self.data.qvel[dof : dof + 6] = 0.0
        mujoco.mj_forward(self.model, self.data)

    def recolour_object(self, name: str, colour: str) -> None:
        """Give every geom of an object a palette colour (rgba); ``ground_truth`` reports it.
        For tests and evaluation of change detection."""
        if colour not in COLOURS:
            raise KeyError(
                f"recolour_object: unknown colour {colour!r}; colours: {', '.join(COLOURS)}"
            )
        rgba = (*COLOURS[colour], 1.0)
        for geom in self.object_geoms(name):
            self.model.geom_rgba[geom] = rgba
        objects = list(self.scene.objects)  # a new scene: the caller's stays as it was
        index = self.names.index(name)
        objects[index] = objects[index].model_copy(update={"color": colour})
        self.scene = self.scene.model_copy(update={"objects": objects})
