"""Real-time factor of the closed-loop Figure-1 run and where the wall time goes.

    python benchmarks/run.py [--seeds 1 ...] [--max-time 200] [--dt 10] [--control-period 40]
                             [--vision-period 80] [--in-line] [--camera 256 192]
                             [--dtype float32|float64]

Prints one row per seed (outcome, order, simulated s, wall s, real-time factor, CPU-time
real-time factor) and, per simulated second, the wall time of each part. On the loop's
thread (these and the rest sum to the wall time): engine (``arch.run``, with the step shared
with a worker thread), sense (host-side sensor encoding every period), wait (taking the scene
and waiting for a frame), physics wait (waiting for the world to finish the period), rest
(probes, read-outs, commands, recording). Beside it, on the motor, camera and vision threads
(``--in-line``: the loop does or waits for them): physics (``World.step``), render (drawing the
camera image) and encode (vision front end, image-only perception maps, bare-table evidence).
The load average is printed with every row: on a shared machine the wall numbers grow with it,
the CPU-time factor (process time, all threads) much less. So is the host's speed just before
each seed, to compare runs made while the host ran at different speeds: numpy's SFC64 normal
generator in ns per sample (one thread, best of seven; the same measure as in the noise
tables of ``benchmarks/README.md``, which record it from 8.4 to 14.0 on this machine).
"""

from __future__ import annotations

import argparse
import os
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from intentio.agent.parameters import AgentParameters
from intentio.agent.run import CAMERA_SIZE, run_plan

ROOT = Path(__file__).resolve().parents[1]
PARTS = ("engine", "sense", "vision_wait", "physics_wait", "rest", "physics", "render", "encode")
HEADINGS = ("engine", "sense", "wait", "physics wait", "rest", "physics*", "render*", "encode*")


def host_ns_per_sample() -> float:
    """ns per sample of numpy's SFC64 normal generator, best of seven: the host's speed now."""
    generator = np.random.Generator(np.random.SFC64(0))
    out = np.empty(10_000)
    best = float("inf")
    for _ in range(7):
        start = time.perf_counter()
        for _ in range(50):
            generator.standard_normal(out=out)
        best = min(best, time.perf_counter() - start)
    return best / (50 * out.size) * 1e9


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1])
    parser.add_argument("--max-time", type=float, default=200.0)
    defaults = AgentParameters()
    parser.add_argument("--vision-period", type=float, default=defaults.vision_period)
    parser.add_argument("--dt", type=float, default=defaults.dt)
    parser.add_argument("--control-period", type=float, default=defaults.control_period)
    parser.add_argument("--in-line", action="store_true", help="no vision and motor threads")
    parser.add_argument("--camera", type=int, nargs=2, default=list(CAMERA_SIZE))
    parser.add_argument("--dtype", choices=("float32", "float64"), default=defaults.dtype)
    args = parser.parse_args()
    params = replace(
        defaults, vision_period=args.vision_period, dt=args.dt,
        control_period=args.control_period, pipelined_vision=not args.in_line,
        pipelined_motor=not args.in_line, dtype=args.dtype,
    )  # fmt: skip
    plan, scene = ROOT / "examples/fig1/plan.yaml", ROOT / "examples/fig1/scene.yaml"
    camera = f"{args.camera[0]}x{args.camera[1]}"
    vision = "on its own thread, one image late" if params.pipelined_vision else "in line"
    motor = "on its own thread" if params.pipelined_motor else "in line"
    print(f"Figure-1 run, {params.dtype}, dt {params.dt} ms, "
          f"control period {params.control_period} ms, vision every {params.vision_period} ms "
          f"({vision}), world {motor}, camera {camera}; "
          "* = on the motor, camera and vision threads")  # fmt: skip
    print()
    print("| seed | ok | order | sim s | wall s | RTF | CPU RTF | load | host ns | "
          + " | ".join(f"{k} s/sim s" for k in HEADINGS) + " |")  # fmt: skip
    print("|" + "---:|" * (9 + len(PARTS)))
    for seed in args.seeds:
        host_ns = host_ns_per_sample()
        load0 = os.getloadavg()[0]
        cpu0 = time.process_time()
        r = run_plan(plan, scene, seed=seed, max_time_s=args.max_time, params=params,
                     camera_size=tuple(args.camera))  # fmt: skip
        cpu = time.process_time() - cpu0
        load = (load0 + os.getloadavg()[0]) / 2
        sim = r.sim_time_ms / 1000.0
        per_second = " | ".join(f"{r.timing_s.get(k, 0.0) / sim:.3f}" for k in PARTS)
        print(f"| {seed} | {'yes' if r.success else 'no'} | {'-'.join(r.order) or '-'} | "
              f"{sim:.1f} | {r.wall_time_s:.1f} | {r.real_time_factor:.2f} | {sim / cpu:.2f} | "
              f"{load:.1f} | {host_ns:.1f} | {per_second} |", flush=True)  # fmt: skip
        if r.stall is not None:
            print(f"|   stall: {r.stall.message} |")


if __name__ == "__main__":
    main()
