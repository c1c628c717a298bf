"""The sensor front end: field inputs (hue, saliency, height, table location, shape) from the
robot's camera, checked against the world's ground truth (used here, never in the product)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from skimage.color import rgb2hsv

from intentio.agent.io import ShapeClassifier, classify_blobs, encode_observation
from intentio.agent.io.blob_features import FEATURE_NAMES, blob_features
from intentio.agent.io.segmentation import hue_saturation_value, segment
from intentio.agent.io.shapes import measure_blobs
from intentio.agent.io.train_shapes import TEST_SEEDS, look, random_layout
from intentio.world import (
    COLOURS,
    SHAPES,
    World,
    depth_image_points,
    hue_degrees,
    parse_scene_text,
    world_to_pixel,
)

SIZE = (256, 192)  # the recommended camera resolution
GRID = (48, 64)
N_HUE = 36
# one object of every colour, spread over the table
ALL_COLOURS = [
    ("cube", "red", (-0.20, -0.12)),
    ("block", "orange", (-0.05, -0.14)),
    ("sphere", "yellow", (0.10, -0.14)),
    ("cylinder", "green", (0.22, -0.12)),
    ("donut", "cyan", (-0.20, 0.10)),
    ("banana", "blue", (-0.03, 0.12)),
    ("cube", "purple", (0.12, 0.12)),
    ("sphere", "magenta", (0.22, 0.04)),
]


def table_world(objects, yaw_step: float = 17.0) -> World:
    """A world with these (shape, colour, (x, y)) objects, the k-th turned by k * yaw_step."""
    listed = ", ".join(
        f"{{shape: {s}, color: {c}, position: [{x}, {y}], yaw: {yaw_step * k}}}"
        for k, (s, c, (x, y)) in enumerate(objects)
    )
    return World(parse_scene_text(f"objects: [{listed}]"), width=SIZE[0], height=SIZE[1])


@pytest.fixture(scope="module")
def fixations():
    """(object, ground truth, observation, features) for a fixation of every object."""
    world = table_world(ALL_COLOURS)
    out = []
    for state in world.ground_truth():
        obs = look(world, (*state.position[:2], 0.0))
        out.append((state, obs, encode_observation(obs, GRID, N_HUE)))
    world.close()
    return out


def blob_of(state, obs, features):
    """The blob nearest to the object's projected centre."""
    u, v, _ = world_to_pixel(state.position, obs.intrinsics, obs.camera_pose)
    return min(features.blobs, key=lambda b: math.dist(b.centroid_px, (u, v)))


def cells_of(blob, obs, features) -> np.ndarray:
    """Cells (rows, cols) whose pixels belong mostly to the blob."""
    mask = features.labels == blob.label
    rows, cols = GRID
    h, w = mask.shape
    return mask.reshape(rows, h // rows, cols, w // cols).mean(axis=(1, 3)) > 0.5


def centroid_cell(pixel, obs) -> tuple[int, int]:
    u, v = pixel
    return int(v * GRID[0] / obs.depth.shape[0]), int(u * GRID[1] / obs.depth.shape[1])


def hue_error(a: float, b: float) -> float:
    return abs((a - b + 180.0) % 360.0 - 180.0)


def nearest_colour(hue: float) -> str:
    return min(COLOURS, key=lambda c: hue_error(hue, hue_degrees(c)))


def test_hue_map_peaks_at_each_palette_colour(fixations):
    for state, obs, features in fixations:
        blob = blob_of(state, obs, features)
        profile = features.hue[cells_of(blob, obs, features)].sum(axis=0)
        peak = np.argmax(profile) * 360.0 / N_HUE
        # lighting clips bright channels (yellow renders at ~58 deg, not 55): one sample
        assert hue_error(peak, hue_degrees(state.color)) <= 360.0 / N_HUE, (state.color, peak)
        assert nearest_colour(peak) == state.color
        assert nearest_colour(blob.hue) == state.color
        assert hue_error(blob.hue, hue_degrees(state.color)) < 6.0, (state.color, blob.hue)


def test_saliency_is_zero_off_and_high_over_objects(fixations):
    for state, obs, features in fixations:
        blob = blob_of(state, obs, features)
        assert features.saliency[cells_of(blob, obs, features)].min() > 0.5, state.name
        if state.shape not in ("donut", "banana"):  # their centre is table
            top = state.position + [0.0, 0.0, state.position[2]]
            u, v, _ = world_to_pixel(top, obs.intrinsics, obs.camera_pose)
            assert features.saliency[centroid_cell((u, v), obs)] > 0.5, state.name


def test_height_matches_the_true_top(fixations):
    for state, obs, features in fixations:
        blob = blob_of(state, obs, features)
        true_top = 2.0 * state.position[2]  # objects rest on the table
        assert abs(features.height[cells_of(blob, obs, features)].max() - true_top) < 0.01
        assert abs(blob.height - true_top) < 0.01, state.name
        assert np.all(features.blob_height[cells_of(blob, obs, features)] == blob.height)


def test_table_location_of_objects(fixations):
    for state, obs, features in fixations:
        blob = blob_of(state, obs, features)
        assert math.dist(blob.table_xy, state.position[:2]) < 0.015, state.name
        row, col = centroid_cell(blob.centroid_px, obs)
        assert math.dist(features.object_xy[row, col], state.position[:2]) < 0.015, state.name
        seen = features.table_xy[row, col]
        # the surface seen at the blob's centre: on the object, within its footprint
        assert math.dist(seen, state.position[:2]) < 0.035, (state.name, seen)


def test_long_footprints_carry_their_axis_and_round_ones_none(fixations):
    # the banana's and the block's footprint axis is their yaw (mod 180 deg; both lie along
    # their local x); cubes, spheres, cylinders and donuts are (nearly) round: eccentricity
    # below the attended orientation's threshold, so their axis means nothing
    ecc = FEATURE_NAMES.index("eccentricity")
    for state, obs, features in fixations:
        blob = blob_of(state, obs, features)
        row, col = centroid_cell(blob.centroid_px, obs)
        if state.shape in ("banana", "block"):
            error = (blob.axis - state.yaw + math.pi / 2) % math.pi - math.pi / 2
            assert abs(math.degrees(error)) < 5.0, state.name
            assert blob.features[ecc] > 0.8 and features.blob_elongation[row, col] > 0.8
            assert features.blob_axis[row, col] == pytest.approx(blob.axis)
        else:
            assert blob.features[ecc] < 0.6, state.name


def test_shapes_of_fixated_objects(fixations):
    shapes = [blob_of(s, o, f).shape for s, o, f in fixations]
    assert shapes == [s.shape for s, _, _ in fixations]
    for state, obs, features in fixations:
        blob = blob_of(state, obs, features)
        cells = cells_of(blob, obs, features)
        winner = features.shape[cells].sum(axis=0).argmax()
        assert SHAPES[winner] == state.shape


def test_empty_table_has_no_saliency_and_the_robot_is_ignored():
    world = World(parse_scene_text("objects: []"), width=SIZE[0], height=SIZE[1])
    # the gripper over the table, in view
    world.command(ee_target=(0.0, 0.05, 0.12))
    world.step(2000.0)
    obs = world.observe()
    above = depth_image_points(obs.depth, obs.intrinsics, obs.camera_pose)[..., 2] > 0.02
    assert above.sum() > 500  # the arm is in view, above the table
    features = encode_observation(obs, GRID, N_HUE)
    world.close()
    assert features.saliency.max() == 0.0
    assert features.hue.max() == 0.0 and features.height.max() == 0.0
    assert features.shape.max() == 0.0 and features.blobs == ()
    assert features.blob_height.max() == 0.0
    np.testing.assert_array_equal(features.object_xy, features.table_xy)  # NaN == NaN here
    table = features.table_xy[np.isfinite(features.table_xy[..., 0])]
    assert np.all(np.abs(table[:, 0]) <= 0.31) and np.all(np.abs(table[:, 1]) <= 0.26)


def test_objects_partly_hidden_by_the_robot_are_flagged():
    scene = parse_scene_text(
        "objects: [{shape: cube, color: blue, position: [0.24, -0.2]},"
        " {shape: sphere, color: red, position: [0.1, -0.1]}]"
    )
    world = World(scene, width=SIZE[0], height=SIZE[1])
    obs = look(world, (0.24, -0.2, 0.0))  # the cube stands behind the gripper's finger
    world.close()
    flags = {b.shape: b.occluded for b in classify_blobs(obs)}
    assert flags == {"cube": True, "sphere": False}


def test_shape_accuracy_on_held_out_layouts():
    hits = total = 0
    for seed in TEST_SEEDS[:4]:
        scene = random_layout(seed)
        world = World(scene, width=SIZE[0], height=SIZE[1])
        for state in world.ground_truth():
            obs = look(world, (*state.position[:2], 0.0))
            blobs = classify_blobs(obs)
            u, v, _ = world_to_pixel(state.position, obs.intrinsics, obs.camera_pose)
            blob = min(blobs, key=lambda b: math.dist(b.centroid_px, (u, v)))
            hits += blob.shape == state.shape
            total += 1
        world.close()
    assert total >= 12
    assert hits / total >= 0.9, f"{hits}/{total}"


def test_features_of_all_blobs_at_once_equal_the_one_blob_reference(fixations):
    _, obs, _ = fixations[0]
    seg = segment(obs)
    found = measure_blobs(seg, obs.intrinsics.focal)
    assert len(found) >= 2
    for k, label in enumerate(found.labels):
        rows, cols = np.nonzero(seg.labels == label)
        sample = (rows % found.stride == 0) & (cols % found.stride == 0)
        reference, _ = blob_features(seg.points(rows[sample], cols[sample]), found.cells[k])
        np.testing.assert_allclose(found.features[k], reference, rtol=1e-9, atol=1e-12)


def test_pixel_geometry_and_colour_agree_with_the_reference_functions(fixations):
    _, obs, _ = fixations[3]
    seg = segment(obs)
    rows, cols = np.nonzero(np.ones(obs.depth.shape, dtype=bool))
    points = seg.points(rows, cols).reshape(*obs.depth.shape, 3)
    expected = depth_image_points(obs.depth, obs.intrinsics, obs.camera_pose)
    np.testing.assert_allclose(points, expected, atol=1e-6)
    rgb = np.random.default_rng(0).integers(0, 256, (40, 50, 3), dtype=np.uint8)
    hue, saturation, value = hue_saturation_value(rgb)
    reference = rgb2hsv(rgb)
    np.testing.assert_allclose(saturation, reference[..., 1], atol=1e-5)
    np.testing.assert_allclose(value, reference[..., 2], atol=1e-5)
    difference = (hue - reference[..., 0] * 360.0 + 180.0) % 360.0 - 180.0
    assert np.abs(difference).max() < 1e-3


def test_any_grid_pools_the_same_saliency(fixations):
    _, obs, fine = fixations[1]
    coarse = encode_observation(obs, grid=(24, 32), n_hue=20)
    assert math.isclose(coarse.saliency.mean(), fine.saliency.mean(), rel_tol=1e-9)
    assert math.isclose(coarse.height.max(), fine.height.max())
    uneven = encode_observation(obs, grid=(30, 40), n_hue=20)  # cells of 6 or 7 pixels
    assert uneven.hue.shape == (30, 40, 20) and uneven.shape.shape == (30, 40, len(SHAPES))
    assert math.isclose(uneven.saliency.mean(), fine.saliency.mean(), rel_tol=0.02)
    assert np.all(uneven.hue.sum(axis=-1) <= uneven.saliency + 1e-9)
    assert np.all(uneven.shape.sum(axis=-1) <= uneven.saliency + 1e-9)
    assert math.isclose(uneven.height.max(), fine.height.max())


def test_bad_inputs_are_named():
    with pytest.raises(ValueError, match="features must be"):
        ShapeClassifier(np.zeros((10, 3)), np.zeros(10))
    with pytest.raises(ValueError, match="no training samples of"):
        ShapeClassifier(np.zeros((10, len(FEATURE_NAMES))), np.zeros(10))


def test_every_palette_colour_is_covered():
    assert sorted(c for _, c, _ in ALL_COLOURS) == sorted(COLOURS)


def test_shipped_training_data_is_reproduced_by_the_training_script():
    from importlib import resources

    from intentio.agent.io.train_shapes import collect, main

    with resources.as_file(resources.files("intentio.agent.io") / "shape_features.npz") as path:
        shipped = dict(np.load(path))
    again = collect([0], tuple(int(v) for v in shipped["image_size"]))
    mine = shipped["layouts"] == 0
    assert mine.sum() == len(again["labels"]) > 0
    np.testing.assert_array_equal(again["labels"], shipped["labels"][mine])
    np.testing.assert_allclose(again["features"], shipped["features"][mine], rtol=1e-9)
    assert tuple(shipped["feature_names"]) == FEATURE_NAMES
    assert set(shipped["labels"][shipped["train"]]) == set(range(len(SHAPES)))
    assert not set(shipped["layouts"].tolist()) & set(TEST_SEEDS)
    assert main(["--seed", str(TEST_SEEDS[0]), "--layouts", "1", "--out", "/dev/null"]) == 2
