"""Cost of the spatial-relation sub-network (``intentio.agent.relations``) per step.

Run: ``python benchmarks/relations.py [--steps N]``. Builds the sub-network on the table grid
of the Figure-1 scene (60 x 50 samples of 1 cm) with scripted inputs (reference recalled,
left_of selected, Place boost on, two objects on the table) and prints the wall and CPU time
per step and per simulated second (dt 5 and 10 ms) for both backends. One thread, float64.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from intentio.agent.parameters import RelationParameters
from intentio.agent.ports import OutputPort, wire
from intentio.agent.relations import build_relations
from intentio.agent.table_grid import TableGrid
from intentio.dft import Architecture, ExternalInput
from intentio.dft.numba_stepper import numba_available
from intentio.plans import RELATIONS


def footprint(grid: TableGrid, x: float, y: float, radius: float) -> np.ndarray:
    rows, cols = np.indices(grid.shape)
    r, c = grid.to_samples(x, y)
    return (np.hypot(rows - r, cols - c) <= radius / grid.resolution).astype(float)


def scripted(backend: str, dt: float) -> tuple[Architecture, int]:
    """The sub-network with its inputs set; returns it and its neuron count."""
    grid = TableGrid.over_table((0.6, 0.5), 0.01)
    params = RelationParameters()
    arch = Architecture(dt=dt, seed=0, backend=backend)
    relations = build_relations(arch, grid, params)
    neurons = sum(int(np.prod(e.shape)) for e in arch.elements.values())
    for name, port in relations.inputs.items():
        arch.add(ExternalInput(f"bench.{name}", port.shape))
        wire(arch, OutputPort(f"bench.{name}"), port)
    arch["bench.reference"].value = footprint(grid, -0.02, -0.05, params.reference_radius)
    arch["bench.occupied"].value = footprint(grid, -0.02, -0.05, 0.07) + footprint(
        grid, 0.2, -0.12, 0.035
    )
    arch["bench.relation"].value = np.eye(len(RELATIONS))[RELATIONS.index("left_of")]
    arch["bench.boost"].value = 1.0
    return arch, neurons


def per_step(arch: Architecture, steps: int, repeats: int = 5) -> tuple[float, float]:
    """Median wall and CPU seconds per step (after a warm-up that compiles and forms the
    peak). CPU time is the better estimate on a shared machine: it leaves out the time slices
    other processes take."""
    arch.run(steps=100)
    wall, cpu = [], []
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        arch.run(steps=steps)
        wall.append((time.perf_counter() - start) / steps)
        cpu.append((time.process_time() - start_cpu) / steps)
    return statistics.median(wall), statistics.median(cpu)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=200)
    args = parser.parse_args()
    backends = ["numpy"] + (["numba"] if numba_available() else [])
    print("## Spatial relations sub-network (60 x 50 table grid, 61 x 61 templates)\n")
    print(
        "| backend | neurons | wall µs / step | CPU µs / step | CPU ms / simulated s (dt 5) "
        "| CPU ms / simulated s (dt 10) |"
    )
    print("|---|---:|---:|---:|---:|---:|")
    for backend in backends:
        arch, neurons = scripted(backend, dt=5.0)
        wall, cpu = per_step(arch, args.steps)
        print(
            f"| {backend} | {neurons} | {wall * 1e6:.0f} | {cpu * 1e6:.0f} | "
            f"{cpu * 200 * 1e3:.0f} | {cpu * 100 * 1e3:.0f} |"
        )


if __name__ == "__main__":
    main()
