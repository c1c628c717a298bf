"""Real-time factor of the closed-loop Figure-1 run and where the wall time goes.

    python benchmarks/run.py [--seeds 0 1 ...] [--max-time 200]

Prints one row per seed (outcome, order, simulated s, wall s, real-time factor) and the split
of wall time: engine (``arch.run``), render (``World.observe``), encode (vision front end and
sensor encodings), physics (commands + ``World.step``), rest (probes, read-outs, recording).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from intentio.agent.run import run_plan

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--max-time", type=float, default=200.0)
    args = parser.parse_args()
    plan, scene = ROOT / "examples/fig1/plan.yaml", ROOT / "examples/fig1/scene.yaml"
    print(f"{'seed':>4} {'ok':>3} {'order':<12} {'sim s':>6} {'wall s':>7} {'RTF':>5}  "
          "engine render encode physics rest (% of wall)")  # fmt: skip
    for seed in args.seeds:
        r = run_plan(plan, scene, seed=seed, max_time_s=args.max_time)
        t = r.timing_s
        share = "  ".join(
            f"{100 * t.get(k, 0.0) / r.wall_time_s:5.1f}"
            for k in ("engine", "render", "encode", "physics", "rest")
        )
        print(f"{seed:>4} {'yes' if r.success else 'no':>3} {'-'.join(r.order):<12} "
              f"{r.sim_time_ms / 1000:6.1f} {r.wall_time_s:7.1f} {r.real_time_factor:5.2f}  "
              f"{share}  [{r.backend}]", flush=True)  # fmt: skip
        if r.stall is not None:
            print(f"     stall: {r.stall.message}")


if __name__ == "__main__":
    main()
