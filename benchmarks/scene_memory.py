"""Scene memory step cost: neurons and ms per step for both backends (dt = 5 ms).

Run: ``python benchmarks/scene_memory.py [--quick]``. Prints a Markdown table. The ports are fed
by ExternalInputs holding an attended object (all inputs active, so every coupling computes).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from intentio.agent.parameters import SceneMemoryParameters
from intentio.agent.ports import OutputPort, wire
from intentio.agent.scene_memory import build_scene_memory
from intentio.agent.table_grid import TableGrid
from intentio.dft import Architecture, ExternalInput
from intentio.dft.numba_stepper import numba_available

GRID = TableGrid.over_table((0.6, 0.5), 0.01)  # the Figure-1 table, the shared 1 cm grid
N_HUE = 36
DT = 5.0
CONFIGURATIONS = [(0.05, 24), (0.1 / 3, 16), (0.1 / 3, 24), (0.025, 24)]


def scripted_memory(params: SceneMemoryParameters, backend: str) -> tuple[Architecture, int]:
    arch = Architecture(dt=DT, seed=0, backend=backend)
    memory = build_scene_memory(arch, params, GRID, N_HUE)
    shapes = {
        "attended_location": GRID.shape,
        "attended_hue": (N_HUE,),
        "attending": (),
        "empty": GRID.shape,
        "cue_hue": (N_HUE,),
    }
    for name, shape in shapes.items():
        source = arch.add(ExternalInput(f"bench.{name}", shape))
        source.value = np.full(shape, 0.5)
        wire(arch, OutputPort(source.name), memory.inputs[name])
    neurons = sum(
        int(np.prod(e.shape))
        for e in arch
        if e.name.startswith(memory.prefix) and e.kind == "field"
    )
    return arch, neurons


def ms_per_step(arch: Architecture, steps: int, repeats: int) -> float:
    arch.run(steps=20)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        arch.run(steps=steps)
        times.append((time.perf_counter() - start) / steps * 1000.0)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer steps and repeats")
    args = parser.parse_args()
    steps, repeats = (100, 3) if args.quick else (400, 5)
    backends = ["numpy"] + (["numba"] if numba_available() else [])
    print(f"## Scene memory, dt = {DT:g} ms, median of {repeats} x {steps} steps\n")
    header = "| grid (cm) | memory grid | hue | neurons |"
    header += "".join(f" {b} ms/step | {b} s per simulated s |" for b in backends)
    print(header)
    print("|---|---|---:|---:|" + "---:|---:|" * len(backends))
    for resolution, hues in CONFIGURATIONS:
        params = SceneMemoryParameters(resolution=resolution, hue_samples=hues)
        row = None
        for backend in backends:
            arch, neurons = scripted_memory(params, backend)
            cost = ms_per_step(arch, steps, repeats)
            if row is None:
                shape = arch["scene_memory.memory"].shape
                row = f"| {resolution * 100:.2f} | {shape[0]}x{shape[1]} | {hues} | {neurons} |"
            row += f" {cost:.3f} | {cost / DT:.3f} |"
        print(row)


if __name__ == "__main__":
    main()
