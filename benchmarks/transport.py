"""Transport in the world: success over random (shape, relation, layout) cases, simulated time
per transport, wall time per simulated second; and the motor sub-network's own cost.

Run: ``python benchmarks/transport.py [--cases 30] [--seed 0]``. Each case is a random table
(the target of a random graspable shape, a green plate as the reference, two distractors),
laid out so that the relation's ideal place lies on the table and is free and the open
fingers can descend beside the target without landing on a neighbour; ``intentio agent
transport``'s runner (labelled stand-in perception) moves the target. A case succeeds when
Transport's CoS fired, the target lies where the relation says (``relations.relation_holds``
from ground truth) within 2 cm of the written relational location, upright, not held, and no
other object moved by 1 cm or more. One thread, numba backend when installed.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np

from intentio.agent.motor import build_motor
from intentio.agent.parameters import RelationParameters
from intentio.agent.ports import OutputPort, wire
from intentio.agent.relations import RELATION_TABLE, relation_holds
from intentio.agent.table_grid import TableGrid
from intentio.agent.transport import build_transport, run_transport
from intentio.agent.transport_stand_ins import finger_clearance, grasp_yaw
from intentio.dft import Architecture, ExternalInput
from intentio.dft.numba_stepper import numba_available
from intentio.plans import RELATIONS
from intentio.world import Scene, SceneError, SceneObject
from intentio.world.scene import Table, check_scene

SHAPES = ("cube", "block", "sphere", "cylinder", "donut", "banana")
DISTRACTORS = ("cube", "cylinder", "sphere", "donut")
TABLE = (0.6, 0.5)
EDGE = 0.08  # m: the relation's ideal place keeps this far from the table's edge


def _ideal_places(relation: str, plate: np.ndarray) -> list[np.ndarray]:
    p = RelationParameters()
    spec = RELATION_TABLE[relation]
    if not spec.beside:
        return [plate]
    angles = [spec.direction] if spec.direction is not None else [0, math.pi / 2, math.pi]
    return [plate + p.preferred_distance * np.array([math.cos(a), math.sin(a)]) for a in angles]


def random_case(rng: np.random.Generator) -> tuple[Scene, str, str]:
    """A valid scene in which the relation's ideal place is on the table and free."""
    shape, relation = str(rng.choice(SHAPES)), str(rng.choice(RELATIONS))
    while True:
        objects = [
            SceneObject(
                shape=shape,
                color="red",
                position=tuple(rng.uniform((-0.2, -0.18), (0.22, 0.18))),
                yaw=float(rng.uniform(-90, 90)),
            ),
            SceneObject(
                shape="plate",
                color="green",
                position=tuple(rng.uniform((-0.15, -0.12), (0.15, 0.12))),
            ),
        ]
        for colour in ("blue", "yellow"):
            objects.append(
                SceneObject(
                    shape=str(rng.choice(DISTRACTORS)),
                    color=colour,
                    position=tuple(rng.uniform((-0.25, -0.2), (0.25, 0.2))),
                )
            )
        scene = Scene(table=Table(size=TABLE), objects=objects, source="<benchmark>")
        try:
            check_scene(scene)
        except SceneError:
            continue
        plate = np.array(objects[1].position)
        # 8 cm from the table's edge: the object must fit there, and index memory's peaks
        # spread along the border when they touch it
        free = any(
            abs(place[0]) < TABLE[0] / 2 - EDGE
            and abs(place[1]) < TABLE[1] / 2 - EDGE
            and all(math.dist(place, o.position) > o.footprint_radius + 0.06 for o in objects[2:])
            for place in _ideal_places(relation, plate)
        )
        # the target must be graspable: some grasp yaw keeps the open fingers off the others
        yaw = grasp_yaw(scene, "red_" + shape)
        if free and finger_clearance(scene, "red_" + shape, yaw) > 0:
            return scene, shape, relation


def upright(world, name: str) -> bool:
    q = world.data.xquat[world.model.body(f"obj:{name}").id]
    return 1 - 2 * (q[1] ** 2 + q[2] ** 2) > 0.9


def one_case(scene: Scene, shape: str, relation: str, seed: int, backend: str) -> dict:
    target = f"red_{shape}"
    start = time.perf_counter()
    run = build_transport(scene, target, relation, "green_plate", seed, backend=backend)
    result = run_transport(run)
    wall = time.perf_counter() - start
    final = np.array(result.objects[target])
    plate = np.array(result.objects["green_plate"])
    selected = result.selected_location
    others = max(
        float(np.linalg.norm(np.array(result.objects[n]) - result.start_objects[n]))
        for n in result.objects
        if n != target
    )
    checks = {
        "done": result.done,
        "relation": relation_holds(relation, final[:2], plate[:2]),
        "at_selected": selected is not None and math.dist(final[:2], selected) < 0.02,
        "upright": shape == "sphere" or upright(run.world, target),
        "released": not run.world.holding(),
        "others_still": others < 0.01,
    }
    return {
        "shape": shape,
        "relation": relation,
        "success": all(checks.values()),
        "failed": [k for k, v in checks.items() if not v],
        "transport_ms": result.time_ms,
        "simulated_s": run.world.time_ms / 1000.0,
        "wall_s": wall,
    }


def motor_cost(backend: str, seconds: float = 5.0) -> tuple[int, float]:
    """Neurons of the motor sub-network and its wall time per simulated second (scripted
    inputs, a Reach peak on, dt 5 ms)."""
    grid = TableGrid.over_table(TABLE, 0.01)
    arch = Architecture(dt=5.0, seed=0, backend=backend)
    motor = build_motor(arch, grid, 3)
    neurons = sum(int(np.prod(e.shape)) for e in arch.elements.values())
    for name, port in motor.inputs.items():
        arch.add(ExternalInput(f"bench.{name}", port.shape))
        wire(arch, OutputPort(f"bench.{name}"), port)
    recall = np.zeros((3, *grid.shape))
    recall[0, 40:48, 30:38] = 1.0
    arch["bench.recall"].value = recall
    arch["bench.task"].value = [1.0]
    arch["bench.target_index"].value = [1.0, 0.0, 0.0]
    arch.run(duration=200.0)  # compile
    start = time.perf_counter()
    arch.run(duration=seconds * 1000.0)
    return neurons, (time.perf_counter() - start) / seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--cases", type=int, default=30)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    backend = "numba" if numba_available() else "numpy"
    rng = np.random.default_rng(args.seed)
    rows = []
    for case in range(args.cases):
        scene, shape, relation = random_case(rng)
        rows.append(one_case(scene, shape, relation, args.seed + case, backend))
        r = rows[-1]
        print(
            f"case {case:2d}: {r['shape']:8s} {r['relation']:11s} "
            f"{'ok' if r['success'] else 'FAILED ' + ','.join(r['failed'])} "
            f"{r['transport_ms'] / 1000:.2f} s sim, {r['wall_s']:.1f} s wall",
            flush=True,
        )
    successes = sum(r["success"] for r in rows)
    done = [r["transport_ms"] for r in rows if r["success"]]
    wall = sum(r["wall_s"] for r in rows) / sum(r["simulated_s"] for r in rows)
    print(f"\n## Transport in the world ({backend}, {args.cases} random cases, seed {args.seed})\n")
    print("| success | median simulated time per transport | wall s per simulated s |")
    print("|---:|---:|---:|")
    median = f"{statistics.median(done) / 1000:.2f} s" if done else "-"
    print(
        f"| {successes}/{len(rows)} ({100 * successes / len(rows):.0f} %) | {median} | {wall:.2f} |"
    )
    print("\n| shape | cases | success |\n|---|---:|---:|")
    for shape in SHAPES:
        mine = [r for r in rows if r["shape"] == shape]
        if mine:
            print(f"| {shape} | {len(mine)} | {sum(r['success'] for r in mine)} |")
    print("\n| relation | cases | success |\n|---|---:|---:|")
    for relation in RELATIONS:
        mine = [r for r in rows if r["relation"] == relation]
        if mine:
            print(f"| {relation} | {len(mine)} | {sum(r['success'] for r in mine)} |")
    neurons, cost = motor_cost(backend)
    print(f"\n## Motor sub-network alone ({backend}, dt 5 ms)\n")
    print("| neurons | wall s per simulated s |\n|---:|---:|")
    print(f"| {neurons} | {cost:.3f} |")


if __name__ == "__main__":
    main()
