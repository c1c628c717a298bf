"""The simulated world: objects render in their colours, the camera geometry is exact, camera
and arm obey their commands and speed limits, grasps work, runs are deterministic."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from layouts import random_layout
from matplotlib.colors import rgb_to_hsv

from intentio.world import (
    COLOURS,
    SHAPES,
    World,
    hue_degrees,
    load_scene,
    pan_tilt_towards,
    parse_scene_text,
    pixel_to_world,
    world_to_pixel,
)
from intentio.world.assets import CAMERA_MAST
from intentio.world.demo import pick_and_place

FIG1 = Path(__file__).resolve().parents[2] / "examples" / "fig1" / "scene.yaml"
SPOTS = [
    (-0.2, -0.15),
    (0.0, -0.15),
    (0.2, -0.15),
    (-0.2, 0.03),
    (0.0, 0.03),
    (0.2, 0.03),
    (0.0, 0.17),
]


def look_at(world: World, point, settle_ms: float = 1500.0) -> None:
    world.command(camera=pan_tilt_towards(point, CAMERA_MAST))
    world.step(settle_ms)


def mean_hue(rgb_pixels: np.ndarray) -> float:
    hue = rgb_to_hsv(rgb_pixels.astype(float) / 255.0)[:, 0] * 2 * np.pi
    return math.degrees(math.atan2(np.sin(hue).mean(), np.cos(hue).mean())) % 360


@pytest.mark.parametrize("colour", list(COLOURS))
def test_every_shape_renders_in_its_colour(colour):
    objects = ", ".join(
        f"{{shape: {shape}, color: {colour}, position: [{x}, {y}]}}"
        for shape, (x, y) in zip(SHAPES, SPOTS)
    )
    world = World(parse_scene_text(f"objects: [{objects}]"))
    for state in world.ground_truth():
        look_at(world, state.position)
        seg, rgb = world.render("segmentation"), world.render("rgb")
        mask = np.isin(seg, world.object_geoms(state.name))
        assert mask.sum() > 20, state.name
        difference = (mean_hue(rgb[mask]) - hue_degrees(colour) + 180) % 360 - 180
        assert abs(difference) <= 15, (state.name, difference)
    world.close()


def test_depth_of_table_pixels_lies_on_the_table_and_round_trips():
    world = World(load_scene(FIG1))
    table = world.model.geom("table").id
    for point in ((0.0, 0.0, 0.0), (0.15, -0.1, 0.0), (-0.2, 0.12, 0.0)):
        look_at(world, point)
        obs = world.observe()
        seg = world.render("segmentation")
        v, u = np.nonzero(seg == table)
        assert len(u) > 1000
        points = pixel_to_world(u, v, obs.depth[v, u], obs.intrinsics, obs.camera_pose)
        top = (np.abs(points[:, 0]) < 0.295) & (np.abs(points[:, 1]) < 0.245)  # not the sides
        assert top.mean() > 0.9
        points, u, v = points[top], u[top], v[top]
        assert np.sqrt(np.mean(points[:, 2] ** 2)) < 0.002  # rms distance to the plane
        back_u, back_v, back_d = world_to_pixel(points, obs.intrinsics, obs.camera_pose)
        again = pixel_to_world(back_u, back_v, back_d, obs.intrinsics, obs.camera_pose)
        assert np.max(np.linalg.norm(again - points, axis=1)) < 0.002
        assert np.allclose(back_u, u, atol=1e-6) and np.allclose(back_v, v, atol=1e-6)
    # an object's top, projected, is where the depth image sees it
    state = next(s for s in world.ground_truth() if s.name == "red_cube")
    top = state.position + [0.0, 0.0, 0.0225]
    look_at(world, top)
    obs = world.observe()
    u, v, d = world_to_pixel(top, obs.intrinsics, obs.camera_pose)
    seen = pixel_to_world(
        round(float(u)),
        round(float(v)),
        obs.depth[round(float(v)), round(float(u))],
        obs.intrinsics,
        obs.camera_pose,
    )
    assert np.linalg.norm(seen - top) < 0.006  # within a pixel's footprint at ~0.9 m


def test_camera_reaches_its_target_under_the_speed_limit_and_centres_points():
    world = World(load_scene(FIG1))
    target = (0.4, 0.7)
    world.command(camera=target)
    pans = []
    for _ in range(100):
        world.step(20)
        pans.append(world.observe().pan)
    speed = np.max(np.abs(np.diff(pans))) / 0.020
    assert speed <= math.radians(120) * 1.05  # the servo's speed limit
    assert abs(world.observe().pan - target[0]) < math.radians(0.5)
    assert abs(world.observe().tilt - target[1]) < math.radians(0.5)
    for point in ((0.1, -0.1, 0.02), (-0.25, 0.2, 0.0), (0.25, 0.15, 0.05)):
        look_at(world, point, settle_ms=2500)
        obs = world.observe()
        u, v, _ = world_to_pixel(point, obs.intrinsics, obs.camera_pose)
        assert abs(u - (obs.intrinsics.width / 2 - 0.5)) <= 1.0
        assert abs(v - (obs.intrinsics.height / 2 - 0.5)) <= 1.0


def test_default_view_shows_at_most_about_half_the_table():
    world = World(load_scene(FIG1))
    obs = world.observe()
    seg = world.render("segmentation")
    v, u = np.nonzero(seg >= 0)
    points = pixel_to_world(u, v, obs.depth[v, u], obs.intrinsics, obs.camera_pose)
    on_table = points[
        (np.abs(points[:, 0]) < 0.3) & (np.abs(points[:, 1]) < 0.25) & (np.abs(points[:, 2]) < 0.08)
    ]
    covered = np.zeros((30, 25), bool)  # 2 cm cells of the 0.6 x 0.5 m table
    cells = ((on_table[:, :2] + [0.3, 0.25]) / 0.02).astype(int)
    covered[np.clip(cells[:, 0], 0, 29), np.clip(cells[:, 1], 0, 24)] = True
    assert 0.2 < covered.mean() <= 0.55


@pytest.mark.parametrize("z", [0.03, 0.12])
def test_end_effector_reaches_targets_all_over_the_table(z):
    world = World(load_scene(FIG1))
    for x in (-0.28, 0.0, 0.28):
        for y in (-0.23, 0.0, 0.23):
            world.command(ee_target=(x, y, z))
            world.step(4000)
            obs = world.observe()
            assert np.linalg.norm(obs.ee_position - (x, y, z)) < 0.005, (x, y, z)
            rotation = world.data.site_xmat[world._ee].reshape(3, 3)
            assert rotation[2, 2] < -0.99  # pointing down


def test_end_effector_moves_under_its_speed_limit_and_comes_from_above():
    world = World(load_scene(FIG1))
    world.step(300)
    positions = []
    world.command(ee_target=(0.2, 0.15, 0.03))
    for _ in range(200):
        world.step(20)
        positions.append(world.observe().ee_position)
    positions = np.array(positions)
    speeds = np.linalg.norm(np.diff(positions, axis=0), axis=1) / 0.020
    assert speeds.max() < 0.30 * 1.25
    far = np.linalg.norm(positions[:, :2] - [0.2, 0.15], axis=1) > 0.03
    assert positions[far, 2].min() > 0.10  # travels high, descends only above the target


@pytest.mark.parametrize("shape", ["cube", "block", "sphere", "cylinder", "donut", "banana"])
def test_scripted_pick_and_place_succeeds(shape):
    placed = 0
    for seed in range(20):
        world = World(random_layout(shape, seed), seed=seed)
        result = pick_and_place(world, f"red_{shape}", "green_plate")
        placed += result.placed and result.offset < 0.02
        world.close()
    assert placed >= 19


def test_holding_and_gripper_opening():
    world = World(parse_scene_text("objects: [{shape: cube, color: red, position: [0.1, 0.0]}]"))
    assert world.observe().gripper_opening > 0.1 and not world.holding()
    world.command(ee_target=(0.1, 0.0, 0.02), align_to_object=True)
    world.step(3000)
    world.command(gripper="closed")
    world.step(600)
    obs = world.observe()
    assert obs.holding and 0.04 < obs.gripper_opening < 0.05  # the 4.5 cm cube between pads


def test_same_seed_same_commands_bit_identical():
    observations = []
    for _ in range(2):
        world = World(load_scene(FIG1), seed=3)
        world.command(ee_target=(0.1, 0.1, 0.05), camera=(-0.3, 0.8))
        world.step(700)
        world.command(gripper="closed")
        world.step(300)
        observations.append(world.observe())
    a, b = observations
    assert np.array_equal(a.rgb, b.rgb) and np.array_equal(a.depth, b.depth)
    assert np.array_equal(a.ee_position, b.ee_position) and a.pan == b.pan


def test_an_observation_drawn_later_is_of_the_moment_it_was_taken():
    """``observe_later`` takes the scene at the call: stepping the world (the camera and the
    arm moving) while the camera thread draws changes nothing of the frame."""
    worlds = [World(load_scene(FIG1), seed=3) for _ in range(2)]
    for world in worlds:
        world.command(ee_target=(0.1, 0.1, 0.05), camera=(-0.3, 0.8))
        world.step(200)
    now = worlds[0].observe()
    later = worlds[1].observe_later()
    worlds[1].step(400)  # the camera turns on: a frame taken now would differ
    moved = worlds[1].observe()
    frame = later.result()
    assert np.array_equal(frame.rgb, now.rgb) and np.array_equal(frame.depth, now.depth)
    assert frame.pan == now.pan and frame.time_ms == now.time_ms
    assert not np.array_equal(moved.rgb, now.rgb)
    assert moved.time_ms == pytest.approx(now.time_ms + 400)
    for world in worlds:
        world.close()


def test_a_world_dropped_without_close_ends_its_camera_thread():
    """Its GL context is freed on the thread it is current on (freed from another thread it
    stayed allocated: ~80 MB per world)."""
    import gc
    import threading

    def cameras() -> int:
        return sum(t.name.startswith("intentio-camera") for t in threading.enumerate())

    before = cameras()
    world = World(load_scene(FIG1), seed=3)
    world.observe()
    eye = world._eye  # kept: without the finalizer its thread and context would stay
    assert cameras() == before + 1 and eye.camera is not None
    del world
    gc.collect()
    assert cameras() == before and eye.camera is None


def test_with_a_window_system_backend_the_camera_draws_in_line(monkeypatch):
    """GLFW's windows belong to the main thread: no camera thread then, the same images."""
    import threading

    threaded = World(load_scene(FIG1), seed=3)
    expected = threaded.observe()
    threaded.close()
    monkeypatch.setenv("MUJOCO_GL", "glfw")  # read when the camera is made (GL stays as loaded)
    before = {t.ident for t in threading.enumerate()}
    world = World(load_scene(FIG1), seed=3)
    got = world.observe_later().result()
    assert {t.ident for t in threading.enumerate()} <= before  # no new thread
    assert np.array_equal(got.rgb, expected.rgb) and np.array_equal(got.depth, expected.depth)
    world.close()


def test_a_frame_that_failed_does_not_break_the_next_one(monkeypatch):
    world = World(load_scene(FIG1), seed=3)
    good = world.observe()
    camera = world._eye.camera
    draw = camera.draw

    def broken():
        raise RuntimeError("GL lost")

    monkeypatch.setattr(camera, "draw", broken)
    with pytest.raises(RuntimeError, match="GL lost"):
        world.observe()
    monkeypatch.setattr(camera, "draw", draw)
    assert np.array_equal(world.observe().rgb, good.rgb)
    world.close()


def test_the_ik_orientation_error_is_numpys_cross_product_bit_for_bit():
    from intentio.world.robot import rotation_error

    rng = np.random.default_rng(0)
    for _ in range(2000):
        a, b = rng.normal(size=(3, 3)), rng.normal(size=(3, 3))
        assert np.array_equal(rotation_error(a, b), 0.5 * np.cross(a.T, b.T).sum(axis=0))


def test_step_needs_whole_physics_steps():
    world = World(load_scene(FIG1))
    with pytest.raises(ValueError, match="multiple of 2.0 ms"):
        world.step(3.0)


@pytest.mark.parametrize("turn", [90.0, -90.0])
def test_a_gripper_yaw_beyond_the_wrist_range_is_taken_the_other_way_round(turn):
    # the wrist roll at the end of its range (as after earlier grasps): a yaw a quarter turn
    # further that way is out of reach, but the fingers are alike, so the controller turns
    # the other way to the same finger axis (yaw + 180 deg)
    import mujoco

    from intentio.world.robot import ARM_JOINTS

    world = World(load_scene(FIG1), width=64, height=48)
    arm, ik = world.arm, world.arm.ik
    roll = ARM_JOINTS.index("wrist_roll")
    arm.joint_targets[roll] = world.model.joint("wrist_roll").range[1] - 0.05
    ik.data.qpos[ik.qadr] = arm.joint_targets
    mujoco.mj_kinematics(world.model, ik.data)
    target = ik.data.site_xpos[ik.site].copy()
    axis = ik.data.site_xmat[ik.site].reshape(3, 3)[:, 0]
    now = math.atan2(axis[1], axis[0])
    arm.setpoint, arm.yaw, arm.target_yaw = target, now, now
    yaw = now + math.radians(turn)
    arm.command(target, yaw)
    for _ in range(100):
        joints = arm.update(0.02)
    ik.data.qpos[ik.qadr] = joints
    mujoco.mj_kinematics(world.model, ik.data)
    axis = ik.data.site_xmat[ik.site].reshape(3, 3)[:, 0]
    error = abs(math.atan2(axis[1], axis[0]) - yaw) % math.pi  # the finger axis, either way
    assert min(error, math.pi - error) < math.radians(3.0)


def test_a_jittering_yaw_request_keeps_the_wrist_where_it_is():
    # a perceived axis varies by a degree from step to step: the controller keeps its choice
    # of the way round (it swung half a turn back and forth, and knocked a donut over)
    world = World(load_scene(FIG1), width=64, height=48)
    arm = world.arm
    rng = np.random.default_rng(0)
    chosen = []
    for _ in range(50):
        arm.command(arm.setpoint, math.radians(-90.0 + rng.uniform(-1.5, 1.5)))
        arm.update(0.02)
        chosen.append(arm.target_yaw)
    assert max(chosen) - min(chosen) < 1e-12
    assert abs(abs(math.degrees(chosen[0])) - 90.0) < 1.5
