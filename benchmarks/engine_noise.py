"""Noise benchmarks: the normal generator alone, and the public design (100 independent 1-D
fields of 100 samples) with noise on and off, on both backends.

Run: ``python benchmarks/engine_noise.py [--quick]``. Prints Markdown tables. Wall time: the
stream draws large blocks and the steppers draw the next block's noise on a second thread.
The machine is shared: the table also reports numpy's own generator measured in the same run,
so ratios stay meaningful when the absolute numbers suffer from other jobs.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from intentio.dft.noise import NormalStream
from intentio.dft.numba_stepper import numba_available


def per_sample(fill, size: int, repeats: int) -> float:
    """Best ns per sample of ``fill(out)`` over ``repeats`` calls into one buffer."""
    out = np.empty(size)
    fill(out)
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fill(out)
        best = min(best, time.perf_counter() - start)
    return best / size * 1e9


def generator_table(repeats: int) -> None:
    print(f"## Normal generator alone (best of {repeats}, ns per sample)\n")
    print("| generator | block 10,000 | block 640,000 |")
    print("|---|---:|---:|")
    sfc64 = np.random.Generator(np.random.SFC64(0))
    pcg64 = np.random.Generator(np.random.PCG64(0))
    one_thread = None
    if numba_available():
        stream = NormalStream(0)

        def one_thread(out, stream=stream):  # the kernel alone, never split between threads
            stream._kernel(stream.key, np.uint64(0), out, *stream._tables)

    rows = [
        ("intentio numba kernel, one thread", one_thread),
        (
            "intentio NormalStream.fill (numba; from 65,536 samples half on a worker thread)",
            NormalStream(0).fill if numba_available() else None,
        ),
        ("intentio NormalStream (numpy code, no numba)", NormalStream(0, use_numba=False).fill),
        ("numpy SFC64 standard_normal(out=) float64", lambda o: sfc64.standard_normal(out=o)),
        ("numpy PCG64 standard_normal(out=) float64", lambda o: pcg64.standard_normal(out=o)),
    ]
    for name, fill in rows:
        if fill is None:
            continue
        small = per_sample(fill, 10_000, repeats * 20)
        big = per_sample(fill, 640_000, repeats)
        print(f"| {name} | {small:.2f} | {big:.2f} |")
    out32 = np.empty(640_000, dtype=np.float32)
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        sfc64.standard_normal(out=out32, dtype=np.float32)
        best = min(best, time.perf_counter() - start)
    print(f"| numpy SFC64 standard_normal(out=) float32 | | {best / out32.size * 1e9:.2f} |")
    print()


def cpu_rate(arch, steps: int, repeats: int) -> tuple[float, float]:
    """Median steps per wall second and per CPU second of this process (its threads summed:
    worker threads draw noise or step fields beside the caller, so read the wall figure)."""
    arch.run(steps=10)
    wall, cpu = [], []
    for _ in range(repeats):
        w, c = time.perf_counter(), time.process_time()
        arch.run(steps=steps)
        wall.append(steps / (time.perf_counter() - w))
        cpu.append(steps / max(time.process_time() - c, 1e-9))
    return sorted(wall)[len(wall) // 2], sorted(cpu)[len(cpu) // 2]


def design_table(steps: int, repeats: int) -> None:
    from benchmarks_engine import independent_fields

    print(f"## 100 independent 1-D fields of 100 (detection), {steps} steps, median of {repeats}\n")
    print(
        "| noise gain | numpy | numba, one thread | numba, the fields shared out between threads |"
    )
    print("|---:|---:|---:|---:|")
    for noise in (0.0, 0.1, 1.0):
        cells = []
        for backend, threads in (("numpy", 1), ("numba", 1), ("numba", None)):
            if backend == "numba" and not numba_available():
                cells.append("n/a")
                continue
            arch = independent_fields(100, 100, "detection", noise)
            arch.backend, arch.threads = backend, threads
            wall, cpu = cpu_rate(arch, steps, repeats)
            cells.append(f"{wall:,.0f} / {cpu:,.0f}")
        print(f"| {noise} | {' | '.join(cells)} |")
    print("\n(steps per wall second / per CPU second of the process, all its threads summed)\n")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer steps and repeats")
    args = parser.parse_args()
    repeats = 3 if args.quick else 7
    before = os.getloadavg()[0]
    generator_table(repeats)
    design_table(500 if args.quick else 2000, 3 if args.quick else 5)
    after = os.getloadavg()[0]
    print(f"load average (1 min) {before:.2f} before, {after:.2f} after, on {os.cpu_count()} cores")


if __name__ == "__main__":
    import importlib.util
    import pathlib
    import sys

    # the design is the one of benchmarks/engine.py; load it as a module
    spec = importlib.util.spec_from_file_location(
        "benchmarks_engine", pathlib.Path(__file__).with_name("engine.py")
    )
    module = importlib.util.module_from_spec(spec)
    sys.modules["benchmarks_engine"] = module
    spec.loader.exec_module(module)
    main()
