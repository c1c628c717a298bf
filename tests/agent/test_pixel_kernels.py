"""The vision front end's fast paths give the reference's numbers bit for bit: the compiled
loops against the numpy code on camera images of a table (objects of every shape, one partly
hidden by the gripper), on random images and on random top-view canvases with holes; the
shortcuts for ``np.unique`` of points and ``np.histogram2d`` on the table grid against those
functions."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from test_vision import ALL_COLOURS, table_world

from intentio.agent.io import blob_batch, encode_observation, kernels
from intentio.agent.io.segmentation import segment_pixels
from intentio.agent.io.train_shapes import look
from intentio.agent.io.vacancy import _cells, _count, vacancy_evidence
from intentio.agent.parameters import PerceptionParameters, VisionParameters
from intentio.agent.perception import PerceptionInterface, build_perception
from intentio.agent.perception.interface import _unique_points
from intentio.agent.table_grid import TableGrid
from intentio.dft import Architecture

needs_numba = pytest.mark.skipif(kernels.compiled() is None, reason="numba is not installed")

TABLE = TableGrid.over_table((0.6, 0.5), 0.01)
PERCEPTION = PerceptionParameters()
# the colours of test_vision, a plate, and a donut where the gripper hides part of it
OBJECTS = [*ALL_COLOURS[:6], ("plate", "purple", (0.14, 0.10)), ("donut", "magenta", (0.24, -0.2))]


def _arrays(value, name=""):
    """(name, array) of every array, number and flag in nested dataclasses and containers."""
    if isinstance(value, np.ndarray):
        yield name, value
    elif dataclasses.is_dataclass(value):
        for field in dataclasses.fields(value):
            yield from _arrays(getattr(value, field.name), f"{name}.{field.name}")
    elif isinstance(value, dict):
        for key in sorted(value):
            yield from _arrays(value[key], f"{name}[{key}]")
    elif isinstance(value, (tuple, list)):
        for k, item in enumerate(value):
            yield from _arrays(item, f"{name}[{k}]")
    elif value is not None:
        yield name, np.asarray(value)


def assert_same_bits(reference, compiled) -> None:
    expected, got = list(_arrays(reference)), list(_arrays(compiled))
    assert [n for n, _ in expected] == [n for n, _ in got]
    for (name, a), (_, b) in zip(expected, got):
        assert a.dtype == b.dtype and a.shape == b.shape, name
        assert a.tobytes() == b.tobytes(), f"{name} differs in {np.sum(a != b)} of {a.size}"


@pytest.fixture(scope="module")
def observations():
    world = table_world(OBJECTS, yaw_step=23.0)
    out = [look(world, (x, y, 0.0)) for _, _, (x, y) in OBJECTS]
    out.append(look(world, (0.0, 0.0, 0.0)))  # the whole table
    world.close()
    return out


def _encode_all(observations, grid, interface):
    """Features, bare-table evidence and (on the perception's retina) the retinal inputs of
    each observation, and a field output (random) carried onto the table."""
    rng = np.random.default_rng(1)
    out = []
    for obs in observations:
        features = encode_observation(obs, grid=grid, n_hue=PERCEPTION.hue_samples)
        vacancy = vacancy_evidence(features.table_xy, features.saliency, TABLE)
        inputs = None
        if grid == tuple(PERCEPTION.retina):
            inputs = interface.retinal_inputs(features)
            fovea = rng.random(inputs.fovea.inside.size)
            inputs = (inputs, interface.to_table(fovea, inputs.fovea))
        out.append((features, vacancy, inputs))
    return out


@needs_numba
@pytest.mark.parametrize("grid", [(48, 64), (30, 40)])  # whole blocks; cells of 6 or 7 pixels
def test_encoding_is_the_same_compiled_or_not(observations, grid, monkeypatch):
    arch = Architecture(dt=10.0, backend="numpy")
    interface = PerceptionInterface(arch, build_perception(arch, TABLE, PERCEPTION))
    compiled = _encode_all(observations, grid, interface)
    blobs = [b for features, _, _ in compiled for b in features.blobs]
    assert len(blobs) >= 3 * len(OBJECTS)
    assert any(b.occluded for b in blobs) and any(b.clipped for b in blobs)
    assert any(b.features[blob_batch.FEATURE_NAMES.index("euler")] == 0.0 for b in blobs)
    monkeypatch.setattr(kernels, "USE_COMPILED", False)
    assert kernels.compiled() is None
    assert_same_bits(_encode_all(observations, grid, interface), compiled)


@needs_numba
def test_segmentation_of_random_images_is_the_same_compiled_or_not():
    params = VisionParameters()
    thresholds = (params.foreground_height, params.min_saturation, params.min_value,
                  params.depth_jump, params.hue_jump)  # fmt: skip
    rng = np.random.default_rng(4)
    for _ in range(5):
        rgb = rng.integers(0, 256, (96, 128, 3), dtype=np.uint8)
        rgb[rng.random((96, 128)) < 0.2] = rng.integers(0, 256, 3, dtype=np.uint8)  # grey, flat
        depth = rng.uniform(0.3, 1.5, (96, 128)).astype(np.float32)
        z = rng.choice(np.float32([-0.01, 0.0, 0.005, 0.03, 0.08]), (96, 128))
        expected = segment_pixels(rgb, depth, z, params)
        got = kernels.compiled().segment_pixels(rgb, depth, z, *map(np.float32, thresholds))
        assert_same_bits(expected, got)


def _random_canvas(rng, n):
    """(flat, z, shape, column_owner, offset, top) of ``n`` blobs of random samples: rings,
    discs with several holes, scattered cells that closing joins, side by side as in
    ``measure``."""
    widths = rng.integers(8, 22, n)
    rows = int(rng.integers(10, 24))
    offset = np.r_[0, np.cumsum(widths)[:-1]]
    column_owner = np.repeat(np.arange(n), widths)
    shape = (rows, int(widths.sum()))
    flats, heights = [], []
    for k in range(n):
        i, j = np.mgrid[2 : rows - 2, 2 : widths[k] - 2]
        ci, cj = (rows - 1) / 2, (widths[k] - 1) / 2
        r = np.hypot(i - ci, j - cj)
        keep = (r < min(ci, cj) - 2) & (rng.random(r.shape) < 0.8)
        keep &= ~((r < rng.uniform(0, 3)) | (rng.random(r.shape) < 0.05))  # holes
        keep.flat[rng.integers(keep.size)] = True  # never an empty blob
        count = rng.integers(1, 3, keep.sum())
        flat = np.repeat((i[keep] * shape[1] + j[keep] + offset[k]), count)
        flats.append(flat)
        heights.append(rng.uniform(0.001, 0.08, flat.size))
    flat, z = np.concatenate(flats), np.concatenate(heights)
    blob = column_owner[flat % shape[1]]
    top = np.array([z[blob == k].max() for k in range(n)])
    return flat, z, shape, column_owner, offset, top


@needs_numba
def test_canvas_morphology_and_sums_are_the_same_compiled_or_not():
    rng = np.random.default_rng(7)
    holes = 0
    for _ in range(30):
        n = int(rng.integers(1, 5))
        args = (*_random_canvas(rng, n), n)
        expected = blob_batch._canvas(*args)
        got = kernels.compiled().blob_canvas(*args)
        holes += int(expected[4].sum())
        for name, a, b in zip(
            ("canvas", "occupied", "sums", "filled", "holes", "inner", "rim", "rim count"),
            expected,
            got,
        ):
            np.testing.assert_array_equal(np.asarray(a, float), np.asarray(b, float), name)
            assert np.asarray(a, float).tobytes() == np.asarray(b, float).tobytes(), name
        occupied = expected[1]
        mi, mj = rng.uniform(3, 8, n), rng.uniform(3, 8, n)
        angle = rng.uniform(-np.pi / 2, np.pi / 2, n)
        spans = (occupied, args[3], args[4], mi, mj, np.cos(angle), np.sin(angle), n)
        assert_same_bits(blob_batch._spans(*spans), kernels.compiled().blob_spans(*spans))
    assert holes >= 10  # the draws do exercise the hole count


def test_unique_points_are_numpys():
    rng = np.random.default_rng(2)
    for n in (1, 5, 300):
        points = rng.choice(np.linspace(-0.3, 0.3, 7), (n, 2))  # many repeats
        points[: n // 3] += rng.normal(0, 1e-3, (n // 3, 2))
        unique, inverse = _unique_points(points)
        expected, expected_inverse = np.unique(points, axis=0, return_inverse=True)
        assert unique.tobytes() == expected.tobytes()
        np.testing.assert_array_equal(inverse, expected_inverse.ravel())


def test_grid_counts_are_numpys_histogram():
    grid = TABLE
    rng = np.random.default_rng(3)
    row = rng.uniform(-3, grid.rows + 2, 4000)
    col = rng.uniform(-3, grid.cols + 2, 4000)
    row[:200] = rng.integers(-1, grid.rows + 1, 200) - 0.5  # on the edges, the last included
    col[100:300] = rng.integers(-1, grid.cols + 1, 200) - 0.5
    edges = (np.arange(grid.rows + 1) - 0.5, np.arange(grid.cols + 1) - 0.5)
    expected = np.histogram2d(row, col, bins=edges)[0]
    got = _count(_cells(row, col, grid), grid)
    assert got.dtype == expected.dtype and got.tobytes() == expected.tobytes()
