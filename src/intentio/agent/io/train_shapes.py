"""Training data of the shape classifier, rendered by the world.

``python -m intentio.agent.io.train_shapes [--out PATH] [--layouts N] [--seed S]`` renders
seeded random layouts (all shapes and colours, sizes scaled by up to +-15 %, random positions
and yaws, valid by the scene rules) from the robot's camera: the default view, views of random
table points and a fixation of every object. Each blob is measured as the product measures it
(:func:`intentio.agent.io.shapes.measure_blobs`) and labelled from the renderer's segmentation
image: labels only, the features never see it. The file keeps features, labels and metadata;
``train`` marks the clean samples (one whole object, fully in view) the classifier fits on.

Layout seeds: training uses ``seed .. seed + N - 1`` (default 0..); the tests and the
benchmark use seeds from :data:`TEST_SEEDS` and :data:`BENCHMARK_SEEDS`, never trained on.
"""

from __future__ import annotations

import argparse
import math
import random
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from intentio.atomic import atomic_path
from intentio.world import (
    COLOURS,
    DEFAULT_SIZES,
    SHAPES,
    Observation,
    Scene,
    SceneError,
    SceneObject,
    World,
    pan_tilt_towards,
)
from intentio.world.assets import CAMERA_MAST
from intentio.world.scene import check_scene

from .blob_batch import BlobMeasurements
from .blob_features import FEATURE_NAMES
from .segmentation import segment
from .shapes import TRAINING_DATA, measure_blobs

DEFAULT_SIZE = (256, 192)  # the recommended camera resolution (width, height)
TEST_SEEDS = range(20_000, 20_100)  # layouts of tests/agent/test_vision.py
BENCHMARK_SEEDS = range(10_000, 10_500)  # layouts of benchmarks/shapes.py
SIZE_SPREAD = 0.15  # sizes scaled by 1 +- 15 %
SETTLE_MS = 600.0  # camera motion between views (pan/tilt at 120 deg/s)
CLEAN_PURITY = 0.95  # a training blob is >= 95 % one object ...
CLEAN_COMPLETENESS = 0.75  # ... and holds >= 75 % of that object's visible pixels
VIEW_KINDS = ("default", "random", "fixation")


def random_layout(
    seed: int, n_objects: tuple[int, int] = (3, 6), items: list[tuple[str, str]] | None = None
) -> Scene:
    """A valid scene of random shapes, colours, sizes, positions and yaws; or of the given
    (shape, colour) ``items`` at random sizes, positions and yaws (those that fit)."""
    rng = random.Random(seed)
    if items is None:
        count = rng.randint(*n_objects)
        items = [(rng.choice(SHAPES), rng.choice(list(COLOURS))) for _ in range(count)]
    objects: list[SceneObject] = []
    for shape, colour in items:
        for attempt in range(200):
            size = DEFAULT_SIZES[shape] * rng.uniform(1 - SIZE_SPREAD, 1 + SIZE_SPREAD)
            candidate = SceneObject(
                shape=shape,
                color=colour,
                position=(round(rng.uniform(-0.27, 0.27), 4), round(rng.uniform(-0.22, 0.22), 4)),
                yaw=round(rng.uniform(-180.0, 180.0), 1),
                size=round(size, 4),
            )
            try:
                check_scene(Scene(objects=[*objects, candidate], source=f"<{seed}.{attempt}>"))
            except SceneError:
                continue
            objects.append(candidate)
            break
    return Scene(objects=objects, source=f"<random layout {seed}>")


def look(world: World, point) -> Observation:
    """Turn the camera to ``point`` (table frame), let it move, observe."""
    world.command(camera=pan_tilt_towards(point, CAMERA_MAST))
    world.step(SETTLE_MS)
    return world.observe()


@dataclass
class Sample:
    """One measured blob with its true object."""

    features: np.ndarray
    label: int  # index into SHAPES
    colour: int  # index into COLOURS
    layout: int
    view: int  # index into VIEW_KINDS
    purity: float
    completeness: float
    clipped: bool
    centre_offset: float  # blob centroid's distance from the image centre (pixels)


@dataclass
class LabelledView:
    """The product's blob measurements of one view with the true object of every blob."""

    measured: BlobMeasurements  # the product's measurements (measure_blobs)
    owner: np.ndarray  # per measured blob: index of its majority object (-1: none)
    purity: np.ndarray  # per measured blob: fraction of its pixels on that object
    completeness: np.ndarray  # per measured blob: fraction of that object's pixels it holds
    visible: np.ndarray  # per object: pixels in view
    at_border: set  # objects touching the image border
    image_size: tuple[int, int]  # (height, width)


def label_view(world: World, obs: Observation) -> LabelledView:
    """Measure ``obs`` as the product does; label blobs from the segmentation image (now)."""
    ids = world.render("segmentation")
    owner = np.full(world.model.ngeom + 1, -1, dtype=int)
    for k, name in enumerate(world.names):
        owner[world.object_geoms(name)] = k
    objects = np.where(ids >= 0, owner[np.clip(ids, 0, None)], -1)
    n = len(world.names)
    visible = np.bincount(objects[objects >= 0], minlength=n)
    border = np.zeros_like(objects, dtype=bool)
    border[[0, -1], :] = border[:, [0, -1]] = True
    seg = segment(obs)
    measured = measure_blobs(seg, obs.intrinsics.focal)
    owners, purity, completeness = [], [], []
    for index in measured.labels:
        inside = objects[seg.labels == index]
        counts = np.bincount(inside[inside >= 0], minlength=n)
        k = int(np.argmax(counts)) if counts.sum() else -1
        owners.append(k)
        purity.append(counts[k] / inside.size if k >= 0 else 0.0)
        completeness.append(counts[k] / visible[k] if k >= 0 else 0.0)
    return LabelledView(
        measured,
        np.array(owners, dtype=int),
        np.array(purity),
        np.array(completeness),
        visible,
        set(np.unique(objects[border & (objects >= 0)]).tolist()),
        seg.labels.shape,
    )


def labelled_blobs(world: World, obs: Observation, layout: int, view: int) -> Iterator[Sample]:
    """Training samples of one view: every blob that lies mostly on one object."""
    labelled = label_view(world, obs)
    height, width = labelled.image_size
    found = labelled.measured
    for j, (k, purity, completeness) in enumerate(
        zip(labelled.owner, labelled.purity, labelled.completeness)
    ):
        if k < 0:
            continue
        obj = world.scene.objects[k]
        u, v = found.centroid_px[j]
        yield Sample(
            features=found.features[j],
            label=SHAPES.index(obj.shape),
            colour=list(COLOURS).index(obj.color),
            layout=layout,
            view=view,
            purity=float(purity),
            completeness=float(completeness),
            clipped=bool(found.clipped[j]) or k in labelled.at_border,
            centre_offset=math.hypot(u + 0.5 - width / 2, v + 0.5 - height / 2),
        )


def layout_samples(
    seed: int, size: tuple[int, int] = DEFAULT_SIZE, random_views: int = 2
) -> Iterator[Sample]:
    """Samples of one layout: default view, random views, a fixation of every object."""
    scene = random_layout(seed)
    world = World(scene, seed=seed, width=size[0], height=size[1])
    rng = random.Random(seed + 1)
    try:
        world.step(SETTLE_MS)
        # each view is labelled before the camera moves on (the segmentation renders now)
        yield from labelled_blobs(world, world.observe(), seed, 0)
        for _ in range(random_views):
            point = (rng.uniform(-0.25, 0.25), rng.uniform(-0.2, 0.2), 0.0)
            yield from labelled_blobs(world, look(world, point), seed, 1)
        for obj in scene.objects:
            yield from labelled_blobs(world, look(world, (*obj.position, 0.0)), seed, 2)
    finally:
        world.close()


def collect(seeds, size: tuple[int, int] = DEFAULT_SIZE) -> dict[str, np.ndarray]:
    """Arrays of all samples of the given layout seeds."""
    samples = [s for seed in seeds for s in layout_samples(seed, size)]
    clean = np.array(
        [
            s.purity >= CLEAN_PURITY and s.completeness >= CLEAN_COMPLETENESS and not s.clipped
            for s in samples
        ]
    )
    return {
        "features": np.stack([s.features for s in samples]).astype(np.float64),
        "labels": np.array([s.label for s in samples], dtype=np.int8),
        "colours": np.array([s.colour for s in samples], dtype=np.int8),
        "layouts": np.array([s.layout for s in samples], dtype=np.int32),
        "views": np.array([s.view for s in samples], dtype=np.int8),
        "purity": np.array([s.purity for s in samples], dtype=np.float32),
        "completeness": np.array([s.completeness for s in samples], dtype=np.float32),
        "clipped": np.array([s.clipped for s in samples]),
        "centre_offset": np.array([s.centre_offset for s in samples], dtype=np.float32),
        "train": clean,
        "feature_names": np.array(FEATURE_NAMES),
        "shapes": np.array(SHAPES),
        "image_size": np.array(size),
    }


def main(argv: list[str] | None = None) -> int:
    """Command line: render, measure, label, write the training file."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    default_out = Path(__file__).with_name(TRAINING_DATA)
    parser.add_argument("--out", type=Path, default=default_out, help="the .npz to write")
    parser.add_argument("--layouts", type=int, default=160, help="number of random layouts")
    parser.add_argument("--seed", type=int, default=0, help="first layout seed")
    parser.add_argument("--width", type=int, default=DEFAULT_SIZE[0])
    parser.add_argument("--height", type=int, default=DEFAULT_SIZE[1])
    args = parser.parse_args(argv)
    seeds = range(args.seed, args.seed + args.layouts)
    held_out = set(TEST_SEEDS) | set(BENCHMARK_SEEDS)
    if held_out & set(seeds):
        print("train_shapes: those seeds overlap the test/benchmark layouts", file=sys.stderr)
        return 2
    start = time.perf_counter()
    data = collect(seeds, (args.width, args.height))
    with atomic_path(args.out) as tmp, open(tmp, "wb") as handle:
        np.savez_compressed(handle, **data)
    counts = np.bincount(data["labels"][data["train"]], minlength=len(SHAPES))
    print(
        f"{args.out}: {len(data['labels'])} blobs, {int(data['train'].sum())} clean "
        f"({', '.join(f'{s} {c}' for s, c in zip(SHAPES, counts))}) "
        f"in {time.perf_counter() - start:.0f} s"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
