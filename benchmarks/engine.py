"""Engine benchmarks: the public cross-framework design and single-element step costs.

Run: ``python benchmarks/engine.py [--quick]``. Prints tables of steps/s and neuron-updates/s.
One thread (BLAS pinned by the engine, scipy.fft workers=1), float64.

Public design (Jgocunha et al. cross-platform benchmark): N independent 1-D fields of size 100
or 500 in one architecture, in four regimes, 2000 steps, median of 5 runs.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from intentio.dft import Architecture, GaussInput, GaussKernel, NeuralField, WeightMatrix
from intentio.dft.demos import REGIMES, regime_field, robotics_shaped_architecture, stimuli_for
from intentio.dft.numba_stepper import numba_available


def timed_run(arch: Architecture, steps: int, repeats: int) -> float:
    """Median seconds per step over ``repeats`` runs of ``steps`` (after a warm-up)."""
    arch.run(steps=10)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        arch.run(steps=steps)
        times.append((time.perf_counter() - start) / steps)
    return statistics.median(times)


def independent_fields(count: int, size: int, regime: str, noise: float) -> Architecture:
    """The public design on one thread (``benchmarks/engine_noise.py`` also shares the fields
    out between the cores)."""
    arch = Architecture(dt=1.0, seed=0, threads=1)
    for i in range(count):
        field = arch.add(regime_field(f"field{i}", regime, size=size, noise=noise))
        for j, (centre, amplitude) in enumerate(stimuli_for(regime, size)):
            stim = arch.add(
                GaussInput(
                    f"field{i}.stim{j}",
                    sizes=(size,),
                    amplitude=amplitude,
                    centers=(centre,),
                    sigmas=(5.0,),
                )
            )
            arch.connect(stim, field)
    return arch


def single(kind: str) -> tuple[Architecture, int]:
    """One element as in ENGINE_NOTES' table, with noise (q = 0.1, cedar's default)."""
    arch = Architecture(dt=1.0, seed=0)
    if kind == "50 nodes all-to-all":
        nodes = arch.add(
            NeuralField(
                "nodes", sizes=(50,), tau=20.0, lateral_kernels=[GaussKernel(2.0, sigmas=(0.0,))]
            )
        )
        weights = -0.2 * (np.ones((50, 50)) - np.eye(50))
        arch.connect(nodes, nodes, WeightMatrix(weights))
        return arch, 50
    shape = {
        "1-D 100": (100,),
        "1-D 360": (360,),
        "2-D 100x100": (100, 100),
        "2-D 200x200": (200, 200),
        "3-D 50x50x20": (50, 50, 20),
    }[kind]
    narrow, wide = ((3.0, 3.0, 2.0), (6.0, 6.0, 3.0))  # kernels must fit the 20-sample axis
    kernels = [
        GaussKernel(5.0, sigmas=narrow[: len(shape)]),
        GaussKernel(-2.0, sigmas=wide[: len(shape)]),
    ]
    arch.add(
        NeuralField(
            "field",
            sizes=shape,
            tau=20.0,
            lateral_kernels=kernels,
            global_inhibition=-0.01,
            border="cyclic" if len(shape) == 1 else "zero",
        )
    )
    return arch, int(np.prod(shape))


REFERENCE_US = {
    "50 nodes all-to-all": 6.6,
    "1-D 100": 8.2,
    "1-D 360": 26.0,
    "2-D 100x100": 252.0,
    "2-D 200x200": 1000.0,
    "3-D 50x50x20": 1460.0,
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer steps and repeats")
    parser.add_argument(
        "--noise",
        type=float,
        default=0.0,
        help="noise gain of the public-design fields (the study used 0)",
    )
    parser.add_argument("--backends", default="numpy,numba", help="comma-separated")
    args = parser.parse_args()
    steps, repeats = (400, 3) if args.quick else (2000, 5)
    backends = [b for b in args.backends.split(",") if b]
    if "numba" in backends and not numba_available():
        print("(numba not installed: numpy only)\n")
        backends = [b for b in backends if b != "numba"]
    columns = " | ".join(f"{b} µs" for b in backends)

    print(f"## Single elements (one step, float64, one thread, noise 0.1, {repeats} runs)\n")
    print(f"| element | neurons | {columns} | ENGINE_NOTES µs | numpy ratio |")
    print("|---|---:|" + "---:|" * len(backends) + "---:|---:|")
    for kind, ref in REFERENCE_US.items():
        cells = []
        for backend in backends:
            arch, neurons = single(kind)
            arch.backend = backend
            cells.append(timed_run(arch, steps if neurons < 10**4 else steps // 4, repeats))
        print(
            f"| {kind} | {neurons} | "
            + " | ".join(f"{c * 1e6:.1f}" for c in cells)
            + f" | {ref:.1f} | {cells[0] * 1e6 / ref:.2f} |"
        )

    print(
        f"\n## Public design: N independent 1-D fields, {steps} steps, median of {repeats}"
        f" (noise gain {args.noise}), steps/s\n"
    )
    print(f"| regime | size | N | {' | '.join(backends)} | neuron-updates/s (fastest) |")
    print("|---|---:|---:|" + "---:|" * len(backends) + "---:|")
    for regime in REGIMES:
        for size in (100, 500):
            for count in (5, 10, 50, 100):
                rates = []
                for backend in backends:
                    arch = independent_fields(count, size, regime, args.noise)
                    arch.backend = backend
                    rates.append(1 / timed_run(arch, steps, repeats))
                print(
                    f"| {regime} | {size} | {count} | "
                    + " | ".join(f"{r:,.0f}" for r in rates)
                    + f" | {max(rates) * count * size:,.3g} |"
                )

    print("\n## 2-D fields (noise 0.1), steps/s\n")
    print(f"| field | {' | '.join(backends)} |")
    print("|---|" + "---:|" * len(backends))
    for kind in ("2-D 100x100", "2-D 200x200"):
        rates = []
        for backend in backends:
            arch, neurons = single(kind)
            arch.backend = backend
            rates.append(1 / timed_run(arch, steps // 4, repeats))
        print(f"| {kind} | " + " | ".join(f"{r:,.0f}" for r in rates) + " |")

    print("\n## DFT-robotics-shaped architecture, steps/s\n")
    arch = robotics_shaped_architecture()
    sizes = (
        f"{len(arch.elements)} elements, {len(arch.connections)} connections, "
        f"{sum(int(np.prod(e.shape)) for e in arch if e.has_state)} neurons"
    )
    print(f"({sizes}; dt = {arch.dt} ms)\n")
    print("| backend | steps/s | speed-up over numpy |")
    print("|---|---:|---:|")
    base = None
    for backend in backends:
        arch = robotics_shaped_architecture()
        arch.backend = backend
        rate = 1 / timed_run(arch, steps // 4, repeats)
        base = base or rate
        print(f"| {backend} | {rate:,.0f} | {rate / base:.2f} |")


if __name__ == "__main__":
    main()
