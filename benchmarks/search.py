"""Visual search benchmark: the Figure-1 scene and random layouts, every object as the cue,
plus absent cues. Prints success rate, false matches, saccades and simulated time to find,
and the wall time per simulated second (rendering, vision front end, fields, physics).

Run: ``python benchmarks/search.py [--layouts 20] [--objects 6] [--absent 1] [--seed 0]
[--prior-memory] [--first-layout K --no-fig1]`` (the last two run the layouts in parts).
Pixels go through the vision front end (``intentio.agent.io``); ground truth
is used only to score. Without ``--prior-memory`` every search starts with no memory of the
scene, at the world's default view (which covers about half of the table), so some targets
start out of view (column "in view"). With it, scene memory is on and one free-viewing pass
(no cue, until the failure node ends it) precedes the searches, which then run one after the
other in the same network (:func:`intentio.agent.search.next_search`).
"""

from __future__ import annotations

import argparse
import math
import random
import statistics
import time
from pathlib import Path

from intentio.agent.parameters import SearchParameters
from intentio.agent.search import next_search, run_search
from intentio.plans.vocabulary import COLOURS, SHAPES
from intentio.world import Scene, SceneError, SceneObject, World, load_scene, world_to_pixel
from intentio.world.scene import check_scene

FIG1 = Path(__file__).resolve().parents[1] / "examples" / "fig1" / "scene.yaml"


def random_layout(seed: int, count: int) -> Scene:
    """``count`` objects of distinct (colour, shape), at least 12 cm apart, on the table."""
    rng = random.Random(seed)
    while True:
        kinds = rng.sample([(c, s) for c in COLOURS for s in SHAPES], count)
        objects = []
        for colour, shape in kinds:
            for _ in range(200):
                p = (rng.uniform(-0.22, 0.22), rng.uniform(-0.18, 0.18))
                if all(math.dist(p, o.position) > 0.12 for o in objects):
                    break
            objects.append(SceneObject(shape=shape, color=colour, position=p,
                                       yaw=rng.uniform(-90, 90)))  # fmt: skip
        scene = Scene(objects=objects, source=f"<layout {seed}>")
        try:
            check_scene(scene)
            return scene
        except SceneError:
            continue


def in_view(world: World, point) -> bool:
    """Whether a table point is inside the current camera image (scoring only)."""
    obs = world.observe()
    u, v, depth = world_to_pixel(point, obs.intrinsics, obs.camera_pose)
    return bool(depth > 0 and 0 <= u < obs.intrinsics.width and 0 <= v < obs.intrinsics.height)


def search_all(scene: Scene, label: str, seed: int, absent: int, rows: list, prior: bool) -> None:
    truth = World(scene).ground_truth()
    present = {(t.color, t.shape) for t in truth}
    cues = [(t.color, t.shape, t) for t in truth]
    rng = random.Random(seed)
    others = [(c, s) for c in COLOURS for s in SHAPES if (c, s) not in present]
    cues += [(c, s, None) for c, s in rng.sample(others, absent)]
    network = world = None
    if prior:  # one free-viewing pass fills scene memory; the searches follow in that network
        world = World(scene, seed=seed)
        params = SearchParameters(max_objects=len(cues))  # one index slice per search
        network = run_search(world, (None, None), seed=seed, max_time_ms=30000.0,
                             params=params, scene_memory=True).network  # fmt: skip
    for k, (colour, shape, target) in enumerate(cues):
        if prior:
            next_search(world, network, (colour, shape), index=k)
        else:
            world = World(scene, seed=seed)
        visible = target is not None and in_view(world, target.position)
        start = time.perf_counter()
        result = run_search(world, (colour, shape), seed=seed, max_time_ms=20000.0,
                            network=network)  # fmt: skip
        wall = time.perf_counter() - start
        # the fixated point at the search CoS; correct when the object nearest to it is the
        # target (a gaze on the end of a 15 cm banana is > 5 cm from its centre)
        final = result.saccades[-1].target if result.found and result.saccades else None
        nearest = min(truth, key=lambda t: math.dist(final, t.position[:2])) if final else None
        correct = target is not None and nearest is target
        error = (
            math.dist(result.location, target.position[:2])
            if correct and result.location is not None
            else None
        )
        rows.append({
            "layout": label, "cue": f"{colour} {shape}", "present": target is not None,
            "found": result.found, "correct": correct, "ended": result.ended,
            "saccades": len(result.saccades), "time_ms": result.time_ms, "wall": wall,
            "error_cm": None if error is None else error * 100, "in_view": visible,
        })  # fmt: skip
        r = rows[-1]
        verdict = "found" if r["found"] else ("not found" if r["ended"] else "NO END")
        if r["found"] and not r["correct"]:
            verdict = "FALSE MATCH"
        seen = "-" if target is None else ("yes" if visible else "no")
        print(f"| {label} | {r['cue']} | {'yes' if r['present'] else 'no'} | {seen} | "
              f"{verdict} | {r['saccades']} | {r['time_ms']:.0f} | "
              f"{'-' if error is None else f'{error * 100:.1f}'} | "
              f"{wall / (r['time_ms'] / 1000):.2f} |", flush=True)  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--layouts", type=int, default=20)
    parser.add_argument("--objects", type=int, default=6)
    parser.add_argument("--absent", type=int, default=1, help="absent cues per layout")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--prior-memory", action="store_true", help="scene memory, free view")
    parser.add_argument("--first-layout", type=int, default=0, help="run in parts: first index")
    parser.add_argument("--no-fig1", action="store_true", help="skip the Figure-1 scene")
    args = parser.parse_args()
    rows: list[dict] = []
    print("| layout | cue | present | in view | result | saccades | sim ms | loc. error cm "
          "| wall s / sim s |")  # fmt: skip
    print("|---|---|---|---|---|---:|---:|---:|---:|")
    if not args.no_fig1:
        search_all(load_scene(FIG1), "fig1", args.seed, args.absent, rows, args.prior_memory)
    for k in range(args.first_layout, args.first_layout + args.layouts):
        search_all(random_layout(1000 + k, args.objects), f"random {k}", args.seed, args.absent,
                   rows, args.prior_memory)  # fmt: skip
    present = [r for r in rows if r["present"]]
    absent = [r for r in rows if not r["present"]]
    correct = [r for r in present if r["correct"]]
    false = [r for r in rows if r["found"] and not r["correct"]]
    print("\n| measure | value |\n|---|---:|")
    print(f"| searches (present / absent cues) | {len(present)} / {len(absent)} |")
    print(f"| success rate (present cues) | {len(correct) / max(1, len(present)):.1%} |")
    print(f"| false matches | {len(false)} |")
    print(f"| absent cues ended not found | {sum(r['ended'] and not r['found'] for r in absent)}"
          f" / {len(absent)} |")  # fmt: skip
    print(f"| searches that did not end | {sum(not r['ended'] for r in rows)} |")
    out_of_view = [r for r in present if not r["in_view"]]
    print(f"| success, targets starting out of view | "
          f"{sum(r['correct'] for r in out_of_view)} / {len(out_of_view)} |")  # fmt: skip
    if correct:
        print(f"| median saccades to find | {statistics.median(r['saccades'] for r in correct)} |")
        print(f"| median simulated time to find | "
              f"{statistics.median(r['time_ms'] for r in correct):.0f} ms |")  # fmt: skip
        errors = [r["error_cm"] for r in correct if r["error_cm"] is not None]
        if errors:
            print(f"| median / max index-memory error | {statistics.median(errors):.1f} / "
                  f"{max(errors):.1f} cm |")  # fmt: skip
    wall = sum(r["wall"] for r in rows) / (sum(r["time_ms"] for r in rows) / 1000)
    print(f"| wall time per simulated second (all searches) | {wall:.2f} s |")


if __name__ == "__main__":
    main()
