"""World benchmarks: physics real-time factor, ms per observation, a 20 Hz control loop.

Run: ``python benchmarks/world.py``. One thread, EGL (llvmpipe) rendering.
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

from intentio.world import World, load_scene

SCENE = Path(__file__).resolve().parents[1] / "examples" / "fig1" / "scene.yaml"


def median_time(function, repeats: int = 5) -> float:
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples)


def main() -> None:
    scene = load_scene(SCENE)
    world = World(scene)
    world.command(ee_target=(0.1, 0.1, 0.05))
    seconds = median_time(lambda: world.step(2000.0), 3)
    print("## Physics (Figure-1 scene, arm moving, 2 ms steps, 20 ms control period)\n")
    print(f"real-time factor: {2.0 / seconds:.1f}x  ({seconds * 1000:.0f} ms per simulated 2 s)\n")
    print("## Observation (RGB + depth render and read-back)\n")
    print("| resolution | ms per observation |")
    print("|---|---:|")
    for width, height in ((64, 48), (128, 96), (256, 192)):
        w = World(scene, width=width, height=height)
        w.observe()  # renderer creation
        per = median_time(lambda w=w: [w.observe() for _ in range(20)]) / 20
        print(f"| {width}x{height} | {per * 1000:.2f} |")
        w.close()
    print("\n## Closed loop: 20 Hz control, one 128x96 observation per tick\n")
    w = World(scene)
    w.observe()

    def loop():
        for k in range(100):  # 5 s simulated
            w.observe()
            w.command(ee_target=(0.1 - 0.002 * k, 0.1, 0.05), camera=(-0.5 + 0.005 * k, 0.9))
            w.step(50.0)

    seconds = median_time(loop, 3)
    print(f"real-time factor: {5.0 / seconds:.1f}x")


if __name__ == "__main__":
    main()
