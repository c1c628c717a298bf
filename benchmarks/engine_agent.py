"""Where one engine step of the whole agent goes (numba backend, Figure-1 architecture).

    python benchmarks/engine_agent.py [--ticks 25] [--reps 50] [--dtype float32|float64]

Builds the agent for the Figure-1 plan, runs ``--ticks`` control periods of the closed loop
(so the fields hold a realistic state), then prints Markdown tables: neurons per sub-network,
CPU ms per step of each interpreter op kind (each op timed alone, so the per-call overhead of
~1 us per op is included), of the numpy parts between interpreter calls (lateral
interactions and coupling chains the interpreter does not run), of the noise draw, and of a
whole step. CPU time (``time.process_time``): on a shared machine wall time also counts the
waits for a core.
"""

from __future__ import annotations

import argparse
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

from intentio.agent.agent import Agent
from intentio.agent.parameters import AgentParameters
from intentio.dft import numba_kernels
from intentio.dft.numba_kernels import run_program
from intentio.plans import load_plan
from intentio.world import World, load_scene

ROOT = Path(__file__).resolve().parents[1]
OPCODES = [
    "COPY", "ADD", "ADD_SCALAR", "SCALE_ADD", "SCALE", "FILL", "CONV1D", "GLOBAL", "MATVEC",
    "GATHER", "SCATTER", "MULTIPLY", "FIELD_UPDATE", "TRACE_UPDATE", "SIGMOID", "TIMED",
    "SPARSE", "REDUCE_ALL", "MATMUL_ADD", "SEPARABLE2D", "REDUCE_AXIS", "BROADCAST",
]  # fmt: skip


def cpu_ms(f, reps: int) -> float:
    f()
    start = time.process_time()
    for _ in range(reps):
        f()
    return (time.process_time() - start) / reps * 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=25)
    parser.add_argument("--reps", type=int, default=50)
    parser.add_argument("--dtype", choices=("float32", "float64"), default=AgentParameters.dtype)
    args = parser.parse_args()
    plan = load_plan(ROOT / "examples/fig1/plan.yaml")
    world = World(load_scene(ROOT / "examples/fig1/scene.yaml"), seed=1)
    agent = Agent(world, plan, AgentParameters(dtype=args.dtype), seed=1, backend="numba")
    for _ in range(args.ticks):
        agent.step()
    arch, st = agent.arch, agent.arch._stepper

    neurons: dict[str, int] = defaultdict(int)
    for e in arch:
        if e.has_state:
            neurons[e.name.split(".")[0]] += int(np.prod(e.shape or (1,)))
    print(f"dt {arch.dt} ms, {arch.dtype}, {sum(neurons.values())} neurons\n")
    print("| sub-network | neurons |\n|---|---:|")
    for name, n in sorted(neurons.items(), key=lambda kv: -kv[1]):
        print(f"| {name} | {n} |")

    opcode_name = {getattr(numba_kernels, name): name for name in OPCODES}
    saved = st.M.copy()
    noise = st.noise_buffers[0][:1]
    per_kind: dict[str, list[float]] = defaultdict(lambda: [0.0, 0])
    for k in range(len(st.ops)):
        ops, fops = st.ops[k : k + 1], st.fops[k : k + 1]
        ms = cpu_ms(
            lambda ops=ops, fops=fops: run_program(
                st.M, ops, fops, st.idx, st.mats, noise, 1, 0.0, 0, arch.dt
            ),
            args.reps,
        )
        entry = per_kind[opcode_name[int(ops[0, 0])]]
        entry[0] += ms
        entry[1] += 1
        st.M[:] = saved
    print("\n| interpreter op | ops | CPU ms per step |\n|---|---:|---:|")
    for kind, (ms, count) in sorted(per_kind.items(), key=lambda kv: -kv[1][0]):
        print(f"| {kind} | {count} | {ms:.3f} |")

    rows = []
    for operator, outputs, ext in st.lateral_views:
        ms = cpu_ms(lambda o=operator, x=outputs, y=ext: o.apply(x, y), args.reps)
        rows.append((f"lateral {tuple(outputs.shape)} ({operator.method})", ms))
    for c, (source, chain, target) in zip(st.numpy_plans, st.numpy_closures):

        def closure(source=source, chain=chain, target=target):
            x = source
            for apply in chain:
                x = apply(x)
            np.add(target, x, out=target)

        kinds = "+".join(type(k).__name__ for k in c.couplings)
        rows.append((f"{c.source.name} -> {c.target.name} ({kinds})", cpu_ms(closure, args.reps)))
    st.M[:] = saved
    rows.append(("noise draw", cpu_ms(lambda: arch.noise.fill(st.noise_buffers[0][:1]), args.reps)))
    rows.append(("interpreter, one whole step", cpu_ms(lambda: st._interpret(noise, 1), args.reps)))
    st.M[:] = saved
    rows.append(("numpy phase, one whole step", cpu_ms(st._numpy_phase, args.reps)))
    st.M[:] = saved
    rows.append(("engine step (arch.run)", cpu_ms(lambda: arch.run(steps=1), args.reps)))
    print("\n| part | CPU ms per step |\n|---|---:|")
    for name, ms in rows:
        print(f"| {name} | {ms:.3f} |")


if __name__ == "__main__":
    main()
