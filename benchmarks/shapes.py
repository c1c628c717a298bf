"""Shape recognition from the robot's camera, on layouts never used for training, and the cost
of the sensor front end.

Run: ``python benchmarks/shapes.py [--passes N] [--width W --height H]``. Every pass places
all 7 shapes x 8 colours (4 per layout, random sizes +-15 %, positions and yaws, valid by the
scene rules) and looks at each layout from the default pose, from four poses aimed at the
table's quadrants and with a fixation of every object. An object counts when it is in view
and does not touch the image border; its prediction is the class of the blob holding most of
its pixels ('none' when no blob does). Labels come from the segmentation image (evaluation
only). Prints the confusion matrix, accuracy per view kind and the cost per render and per
``encode_observation``.
"""

from __future__ import annotations

import argparse
import random
import statistics
import time
from pathlib import Path

import numpy as np

from intentio.agent.io import encode_observation
from intentio.agent.io.shapes import default_classifier
from intentio.agent.io.train_shapes import BENCHMARK_SEEDS, label_view, look, random_layout
from intentio.world import COLOURS, SHAPES, World, load_scene

QUADRANTS = [(0.15, 0.12), (0.15, -0.12), (-0.15, 0.12), (-0.15, -0.12)]
MIN_PIXELS = 30  # an object with fewer visible pixels is not 'in view'
FIG1 = Path(__file__).resolve().parents[1] / "examples" / "fig1" / "scene.yaml"


def layouts(passes: int) -> list:
    """Layouts that together hold every shape x colour ``passes`` times."""
    out = []
    for p in range(passes):
        items = [(s, c) for s in SHAPES for c in COLOURS]
        random.Random(BENCHMARK_SEEDS[0] + p).shuffle(items)
        for k in range(0, len(items), 4):
            seed = BENCHMARK_SEEDS[0] + 100 * p + k // 4
            out.append(random_layout(seed, items=items[k : k + 4]))
    return out


def evaluate(world: World, obs, kind: str, records: list) -> None:
    """Append (kind, true shape, predicted shape or 'none', colour, hidden by the robot) of
    the objects in view."""
    labelled = label_view(world, obs)
    probabilities = default_classifier().predict_proba(labelled.measured.features)
    for k, obj in enumerate(world.scene.objects):
        if labelled.visible[k] < MIN_PIXELS or k in labelled.at_border:
            continue
        mine = np.flatnonzero(labelled.owner == k)
        occluded = False
        if mine.size == 0:
            predicted = "none"
        else:
            best = mine[np.argmax(labelled.completeness[mine])]
            predicted = SHAPES[int(np.argmax(probabilities[best]))]
            occluded = bool(labelled.measured.occluded[best])
        records.append((kind, obj.shape, predicted, obj.color, occluded))


def confusion(records) -> None:
    """Print the confusion matrix (rows: truth, columns: prediction)."""
    columns = [*SHAPES, "none"]
    print("| truth \\ predicted | " + " | ".join(columns) + " | recall |")
    print("|---|" + "---:|" * (len(columns) + 1))
    for truth in SHAPES:
        row = [sum(1 for r in records if r[1] == truth and r[2] == c) for c in columns]
        total = sum(row)
        recall = row[SHAPES.index(truth)] / total if total else float("nan")
        print(f"| {truth} | " + " | ".join(map(str, row)) + f" | {recall:.3f} |")


def accuracy(records) -> str:
    hits = sum(1 for r in records if r[1] == r[2])
    return f"{hits / len(records):.4f} ({hits}/{len(records)})" if records else "n/a"


def costs(width: int, height: int) -> None:
    """Wall and CPU ms per render and per encode_observation on the Figure-1 scene."""
    world = World(load_scene(FIG1), width=width, height=height)
    obs = world.observe()
    features = encode_observation(obs)
    samples: dict[str, list[float]] = {"render": [], "encode": []}
    for _ in range(30):
        for name, call in (("render", world.observe), ("encode", lambda: encode_observation(obs))):
            wall, cpu = time.perf_counter(), time.process_time()
            call()
            samples[name].append((time.perf_counter() - wall, time.process_time() - cpu))
    world.close()
    cells = [
        f"{statistics.median(s[i] for s in samples[name]) * 1e3:.2f}"
        for name in ("render", "encode")
        for i in (0, 1)
    ]
    print(f"| {width}x{height} | {len(features.blobs)} | " + " | ".join(cells) + " |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--passes", type=int, default=2, help="passes over 7 shapes x 8 colours")
    parser.add_argument("--width", type=int, default=256)
    parser.add_argument("--height", type=int, default=192)
    parser.add_argument("--costs-only", action="store_true", help="skip the accuracy part")
    args = parser.parse_args()
    if args.costs_only:
        return print_costs()
    default_classifier()
    records: list = []
    start = time.perf_counter()
    for scene in layouts(args.passes):
        world = World(scene, width=args.width, height=args.height)
        world.step(600.0)
        evaluate(world, world.observe(), "default", records)
        for x, y in QUADRANTS:
            evaluate(world, look(world, (x, y, 0.0)), "quadrant", records)
        for obj in scene.objects:
            evaluate(world, look(world, (*obj.position, 0.0)), "fixation", records)
        world.close()
    print(
        f"## Shape recognition, {args.width}x{args.height}, {args.passes} passes over "
        f"{len(SHAPES)} shapes x {len(COLOURS)} colours ({time.perf_counter() - start:.0f} s)\n"
    )
    confusion(records)
    print("\n| views | accuracy |\n|---|---:|")
    for kind in ("default", "quadrant", "fixation"):
        print(f"| {kind} | {accuracy([r for r in records if r[0] == kind])} |")
    print(f"| all | {accuracy(records)} |")
    free = [r for r in records if not r[4]]
    print(f"| all, not partly hidden by the robot | {accuracy(free)} |")
    wrong = [r for r in records if r[1] != r[2]]
    if wrong:
        print(
            "\nerrors (view, truth, predicted, colour, partly hidden by the robot):",
            ", ".join(map(str, wrong[:20])),
        )
    print_costs()


def print_costs() -> None:
    """The cost table at three camera resolutions."""
    print("\n## Cost per tick (Figure-1 scene, default view, median of 30; CPU time is what")
    print("the process itself used, robust to other jobs on the machine)\n")
    print(
        "| resolution | blobs | render wall ms | render CPU ms | encode wall ms | encode CPU ms |"
    )
    print("|---|---:|---:|---:|---:|---:|")
    for width, height in ((128, 96), (256, 192), (320, 240)):
        costs(width, height)


if __name__ == "__main__":
    main()
