"""The MJCF model of the world, generated from a scene: table, arm, camera head, objects.

Everything is built from primitives so that collisions are exact (a donut is a ring of
capsules, a banana a curved chain of capsules) and rendering takes a few milliseconds.
"""

from __future__ import annotations

import math

from .palette import COLOURS
from .scene import ARM_BASE, Scene, SceneObject

UPPER_ARM, FOREARM, WRIST, HAND = 0.42, 0.40, 0.06, 0.13  # link lengths (m)
SHOULDER_HEIGHT = 0.18
FINGER_TRAVEL = 0.055  # each finger; the opening is twice the joint value
CAMERA_MAST = (-0.55, 0.30, 0.80)  # pan axis position
CAMERA_FOVY = 17.0  # the default view covers about half of the table
ARM_JOINTS = ("shoulder_yaw", "shoulder_pitch", "elbow", "wrist_pitch", "wrist_yaw", "wrist_roll")
HOME = (
    0.0,
    -0.35,
    2.0,
    1.49,
    0.0,
    0.0,
)  # gripper above the table, pointing down (sum of pitches = pi)
DENSITY = 500.0


def _rgba(colour: tuple[float, float, float]) -> str:
    return f"{colour[0]:.3f} {colour[1]:.3f} {colour[2]:.3f} 1"


def object_geoms(obj: SceneObject, rgba: str) -> tuple[list[str], float]:
    """Geoms (in the object's frame) and the height of its centre above the table."""
    e = obj.extent
    density = 1500.0 if obj.shape == "plate" else DENSITY
    # condim 3 against the table (cheaper); pads have condim 4, which wins in a grasp
    common = f'rgba="{rgba}" friction="1.0 0.02 0.0005" condim="3" density="{density}"'
    if obj.shape == "cube":
        return [f'<geom type="box" size="{e / 2} {e / 2} {e / 2}" {common}/>'], e / 2
    if obj.shape == "block":
        return [f'<geom type="box" size="{e / 2} {e / 4} {e / 4}" {common}/>'], e / 4
    if obj.shape == "sphere":  # rolling friction (condim 6) so it stays where it is put
        rolling = common.replace(
            'friction="1.0 0.02 0.0005" condim="3"', 'friction="1.0 0.02 0.002" condim="6"'
        )
        return [f'<geom type="sphere" size="{e / 2}" {rolling}/>'], e / 2
    if obj.shape == "cylinder":
        return [f'<geom type="cylinder" size="{e / 3.2} {e / 2}" {common}/>'], e / 2
    if obj.shape == "plate":
        return [f'<geom type="cylinder" size="{e / 2} 0.006" {common}/>'], 0.006
    if obj.shape == "donut":
        tube = e / 8
        ring = e / 2 - tube
        geoms = []
        n = 8
        for k in range(n):
            a0, a1 = 2 * math.pi * k / n, 2 * math.pi * (k + 1) / n
            p0 = (ring * math.cos(a0), ring * math.sin(a0))
            p1 = (ring * math.cos(a1), ring * math.sin(a1))
            geoms.append(
                f'<geom type="capsule" size="{tube}" fromto="{p0[0]:.5f} {p0[1]:.5f} 0 '
                f'{p1[0]:.5f} {p1[1]:.5f} 0" {common}/>'
            )
        return geoms, tube
    if obj.shape == "banana":
        radius, tube, n = e * 0.6, e / 11, 5
        span = math.radians(100.0)
        points = []
        for k in range(n + 1):
            a = -span / 2 + span * k / n
            # the arc bulges towards -y, its chord along x, centred on the middle capsule
            points.append(
                (
                    radius * math.sin(a),
                    radius * (1 - math.cos(a)) - radius * (1 - math.cos(span / 2)) / 2,
                )
            )
        geoms = [
            f'<geom type="capsule" size="{tube}" fromto="{a[0]:.5f} {a[1]:.5f} 0 '
            f'{b[0]:.5f} {b[1]:.5f} 0" {common}/>'
            for a, b in zip(points, points[1:])
        ]
        return geoms, tube
    raise ValueError(obj.shape)


def _look_at(eye, target) -> str:
    """MJCF xyaxes of a camera at ``eye`` looking at ``target`` with z up."""
    f = [t - e for t, e in zip(target, eye)]
    n = math.sqrt(sum(c * c for c in f))
    f = [c / n for c in f]
    right = [f[1], -f[0], 0.0]
    n = math.hypot(right[0], right[1])
    right = [c / n for c in right]
    up = [
        right[1] * f[2] - right[2] * f[1],
        right[2] * f[0] - right[0] * f[2],
        right[0] * f[1] - right[1] * f[0],
    ]
    return " ".join(f"{c:.5f}" for c in (*right, *up))


def build_mjcf(scene: Scene, timestep: float = 0.002) -> str:
    """The model as MJCF XML text."""
    tx, ty = scene.table.size
    bx, by = ARM_BASE
    cx, cy, cz = CAMERA_MAST
    link = 'rgba="0.35 0.37 0.42 1"'
    pad = 'rgba="0.15 0.15 0.15 1" friction="1.6 0.03 0.001" condim="4"'
    objects = []
    for name, obj in zip(scene.names(), scene.objects):
        geoms, z = object_geoms(obj, _rgba(COLOURS[obj.color]))
        yaw = math.radians(obj.yaw)
        quat = f"{math.cos(yaw / 2):.6f} 0 0 {math.sin(yaw / 2):.6f}"
        objects.append(
            f'<body name="obj:{name}" pos="{obj.position[0]} {obj.position[1]} '
            f'{z + 0.0005}" quat="{quat}"><freejoint name="obj:{name}"/>'
            + "".join(geoms)
            + "</body>"
        )
    actuators = []
    gains = {
        "shoulder_yaw": 400,
        "shoulder_pitch": 900,
        "elbow": 600,
        "wrist_pitch": 250,
        "wrist_yaw": 120,
        "wrist_roll": 120,
    }
    for j in ARM_JOINTS:
        actuators.append(
            f'<position name="{j}" joint="{j}" kp="{gains[j]}" dampratio="1" ctrlrange="-3.2 3.2"/>'
        )
    for f in ("finger_left", "finger_right"):
        actuators.append(
            f'<position name="{f}" joint="{f}" kp="400" dampratio="1" '
            f'ctrlrange="0 {FINGER_TRAVEL}" forcerange="-12 12"/>'
        )
    for j, kp in (("camera_pan", 40), ("camera_tilt", 40)):
        actuators.append(
            f'<position name="{j}" joint="{j}" kp="{kp}" dampratio="1" ctrlrange="-3.2 3.2"/>'
        )
    return f"""<mujoco model="intentio table-top">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{timestep}" integrator="implicitfast" cone="elliptic" impratio="5"/>
  <visual><quality offsamples="0"/><global offwidth="640" offheight="480"/>
    <headlight ambient="0.45 0.45 0.45" diffuse="0.5 0.5 0.5" specular="0 0 0"/></visual>
  <default><joint armature="0.02" damping="0.5"/><geom solref="0.004 1"/></default>
  <worldbody>
    <light directional="true" pos="0 0 3" dir="0 0.2 -1" diffuse="0.35 0.35 0.35"
           specular="0 0 0" castshadow="false"/>
    <geom name="floor" type="plane" pos="0 0 -0.75" size="3 3 0.1" rgba="0.45 0.47 0.5 1"/>
    <geom name="table" type="box" pos="0 0 -0.02" size="{tx / 2} {ty / 2} 0.02"
          rgba="{_rgba(scene.table.colour)}" friction="0.8 0.02 0.0005"/>
    <camera name="overview" pos="0.55 -0.75 0.65" xyaxes="{
        _look_at((0.55, -0.75, 0.65), (-0.08, 0.0, 0.08))
    }" fovy="45"/>
    <body name="arm_base" pos="{bx} {by} 0">
      <geom type="cylinder" size="0.07 0.05" pos="0 0 0.05" {link}/>
      <body name="shoulder" pos="0 0 0.1" gravcomp="1">
        <joint name="shoulder_yaw" axis="0 0 1" range="-3.1 3.1" damping="6"/>
        <geom type="cylinder" size="0.045 0.04" pos="0 0 0.04" {link}/>
        <body name="upper_arm" pos="0 0 {SHOULDER_HEIGHT - 0.1}" gravcomp="1">
          <joint name="shoulder_pitch" axis="0 1 0" range="-2.0 2.0" damping="8"/>
          <geom type="capsule" size="0.032" fromto="0 0 0 0 0 {UPPER_ARM}" {link}
                contype="0" conaffinity="0"/>
          <body name="forearm" pos="0 0 {UPPER_ARM}" gravcomp="1">
            <joint name="elbow" axis="0 1 0" range="-2.95 2.95" damping="6"/>
            <geom type="capsule" size="0.026" fromto="0 0 0 0 0 {FOREARM}" {link}
                  contype="0" conaffinity="0"/>
            <body name="wrist" pos="0 0 {FOREARM}" gravcomp="1">
              <joint name="wrist_pitch" axis="0 1 0" range="-2.2 2.2" damping="3"/>
              <geom type="capsule" size="0.022" fromto="0 0 0 0 0 {WRIST}" {link}
                    contype="0" conaffinity="0"/>
              <body name="wrist2" pos="0 0 {WRIST}" gravcomp="1">
                <joint name="wrist_yaw" axis="1 0 0" range="-1.6 1.6" damping="2"/>
                <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>
                <body name="hand" pos="0 0 0" gravcomp="1">
                  <joint name="wrist_roll" axis="0 0 1" range="-3.1 3.1" damping="2"/>
                  <geom type="box" size="0.065 0.02 0.015" pos="0 0 0.02" {link}/>
                  <site name="ee" pos="0 0 {HAND}" size="0.005" rgba="1 0 0 0"/>
                  <body name="finger_left" pos="0 0 0.035" gravcomp="1">
                    <joint name="finger_left" type="slide" axis="1 0 0" range="0 {FINGER_TRAVEL}"
                           damping="3"/>
                    <geom name="pad_left" type="box" size="0.006 0.012 0.05" pos="0.006 0 0.05"
                          {pad}/>
                  </body>
                  <body name="finger_right" pos="0 0 0.035" gravcomp="1">
                    <joint name="finger_right" type="slide" axis="-1 0 0"
                           range="0 {FINGER_TRAVEL}" damping="3"/>
                    <geom name="pad_right" type="box" size="0.006 0.012 0.05"
                          pos="-0.006 0 0.05" {pad}/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="camera_mast" pos="{cx} {cy} 0">
      <geom type="cylinder" size="0.02 {cz / 2}" pos="0 0 {cz / 2}" {link}/>
      <body name="camera_pan" pos="0 0 {cz}" gravcomp="1">
        <joint name="camera_pan" axis="0 0 1" range="-3.1 3.1" damping="0.3"/>
        <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>
        <body name="camera_tilt" gravcomp="1">
          <joint name="camera_tilt" axis="0 1 0" range="-0.3 1.5" damping="0.3"/>
          <geom type="box" size="0.03 0.04 0.025" {link} contype="0" conaffinity="0"/>
          <camera name="eye" pos="0.035 0 0" xyaxes="0 -1 0 0 0 1" fovy="{CAMERA_FOVY}"/>
        </body>
      </body>
    </body>
    {"".join(objects)}
  </worldbody>
  <contact><exclude body1="finger_left" body2="finger_right"/>
    <exclude body1="hand" body2="finger_left"/><exclude body1="hand" body2="finger_right"/>
  </contact>
  <actuator>{"".join(actuators)}</actuator>
</mujoco>"""
