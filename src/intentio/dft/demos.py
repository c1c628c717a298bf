"""Small ready-made architectures of the canonical DFT regimes (Dynamic Thinking presets).

Used by ``intentio dft demo``, the tests and the benchmarks. Parameters are cosivina's one-layer
presets (100 samples, tau 20, h -5, logistic beta 4, sigma_exc 5, sigma_inh 10, input sigma 5),
with time in ms and dt = 1 ms.
"""

from __future__ import annotations

from .architecture import Architecture
from .field import NeuralField
from .kernels import GaussKernel
from .sigmoids import ExpSigmoid
from .sources import GaussInput

SIZE = 100
TAU = 20.0

REGIMES = {
    # name: (c_exc, c_inh, c_glob)
    "detection": (17.5, 15.0, 0.0),
    "selection": (17.5, 0.0, -0.9),
    "memory": (30.0, 27.5, 0.0),
    "multi_peak": (30.0, 27.5, 0.0),
}


def regime_field(
    name: str, regime: str, size: int = SIZE, noise: float = 1.0, tau: float = TAU
) -> NeuralField:
    """A 1-D field with the interaction preset of ``regime`` (see :data:`REGIMES`)."""
    c_exc, c_inh, c_glob = REGIMES[regime]
    kernels = [GaussKernel(c_exc, sigmas=(5.0,))]
    if c_inh:
        kernels.append(GaussKernel(-c_inh, sigmas=(10.0,)))
    return NeuralField(
        name,
        sizes=(size,),
        tau=tau,
        resting_level=-5.0,
        sigmoid=ExpSigmoid(beta=4.0),
        lateral_kernels=kernels,
        global_inhibition=c_glob,
        input_noise_gain=noise,
    )


def stimuli_for(regime: str, size: int = SIZE) -> list[tuple[float, float]]:
    """(centre, amplitude) of the inputs that show a regime's behaviour."""
    if regime == "selection":
        return [(0.25 * size, 7.0), (0.75 * size, 7.0)]
    if regime == "multi_peak":
        return [(0.2 * size, 8.0), (0.5 * size, 8.0), (0.8 * size, 8.0)]
    return [(0.5 * size, 8.0)]


def add_regime(
    arch: Architecture, name: str, regime: str, size: int = SIZE, noise: float = 1.0
) -> NeuralField:
    """Add a regime field and its stimuli (named ``{name}.stimulus{i}``) to ``arch``."""
    field = arch.add(regime_field(name, regime, size, noise))
    for i, (centre, amplitude) in enumerate(stimuli_for(regime, size)):
        stim = arch.add(
            GaussInput(
                f"{name}.stimulus{i}",
                sizes=(size,),
                amplitude=amplitude,
                centers=(centre,),
                sigmas=(5.0,),
            )
        )
        arch.connect(stim, field)
    return field


def demo_architecture(seed: int = 0) -> Architecture:
    """A selection field (two equal inputs) and a working-memory field (three items)."""
    arch = Architecture(dt=1.0, seed=seed)
    add_regime(arch, "selection", "selection")
    add_regime(arch, "memory", "multi_peak")
    return arch


def remove_stimuli(arch: Architecture, field_name: str) -> None:
    """Switch off the stimuli added by :func:`add_regime` for ``field_name``."""
    for element in arch:
        if element.name.startswith(f"{field_name}.stimulus"):
            element.amplitude = 0.0


def robotics_shaped_architecture(seed: int = 0, dt: float = 2.0) -> Architecture:
    """An architecture shaped like a DFT robotics model (for benchmarks and backend tests):
    200 nodes and 10 node arrays, 20 one-dimensional and 4 two-dimensional fields, a few
    hundred couplings of every kind, constant, timed and host-fed sources."""
    import numpy as np

    from .couplings import ComponentMultiply, Projection, StaticGain, WeightMatrix
    from .kernels import BoxKernel
    from .memory import Preshape
    from .sigmoids import AbsSigmoid
    from .sources import Boost, ExternalInput, TimedBoost

    rng = np.random.default_rng(seed)
    arch = Architecture(dt=dt, seed=seed)
    nodes = [
        arch.add(
            NeuralField(
                f"node{i}",
                tau=50.0,
                resting_level=-3.0,
                lateral_kernels=[BoxKernel(3.5, widths=())],
                input_noise_gain=0.3,
            )
        )
        for i in range(200)
    ]
    arrays = [
        arch.add(
            NeuralField(
                f"array{i}",
                sizes=(10,),
                tau=40.0,
                lateral_kernels=[BoxKernel(4.0, widths=(1,))],
                global_inhibition=-1.0,
                input_noise_gain=0.3,
            )
        )
        for i in range(10)
    ]
    lines = [
        arch.add(
            NeuralField(
                f"line{i}",
                sizes=(50 if i % 2 else 100,),
                tau=60.0,
                lateral_kernels=[GaussKernel(6.0, sigmas=(3.0,)), GaussKernel(-3.0, sigmas=(6.0,))],
                global_inhibition=-0.02,
                input_noise_gain=0.5,
                border="cyclic" if i % 3 == 0 else "zero",
            )
        )
        for i in range(20)
    ]
    maps = [
        arch.add(
            NeuralField(
                f"map{i}",
                sizes=(50, 50),
                tau=80.0,
                sigmoid=AbsSigmoid(beta=100),
                lateral_kernels=[GaussKernel(8.0, sigmas=(3.0, 3.0))],
                global_inhibition=-0.01,
                input_noise_gain=0.5,
            )
        )
        for i in range(4)
    ]
    trace = arch.add(Preshape("map0.trace", sizes=(50, 50), tau_build=200.0, tau_decay=2000.0))
    camera = arch.add(ExternalInput("camera", sizes=(50, 50)))
    camera.value = 4.0 * np.exp(
        -0.5 * ((np.arange(50)[:, None] - 20) ** 2 + (np.arange(50)[None, :] - 30) ** 2) / 9.0
    )
    task = arch.add(Boost("task", strength=2.0))
    start = arch.add(TimedBoost("start", strength=4.0, start=0.0, end=200.0))
    for i, a in enumerate(arrays):
        (
            arch.add(
                GaussInput(f"array{i}.cue", sizes=(10,), amplitude=2.0, centers=(i,), sigmas=(1.0,))
            )
            >> a
        )
    for i, line in enumerate(lines):
        n = line.sizes[0]
        (
            arch.add(
                GaussInput(
                    f"line{i}.input",
                    sizes=(n,),
                    amplitude=5.0,
                    centers=(n * (0.2 + 0.03 * i),),
                    sigmas=(4.0,),
                )
            )
            >> line
        )
    for m in maps:
        arch.connect(camera, m, StaticGain(1.5))
    arch.connect(maps[0], trace)
    arch.connect(trace, maps[1], StaticGain(2.0))
    # node network: sparse random excitation and inhibition, task and start inputs
    for _ in range(220):
        a, b = rng.choice(200, size=2, replace=False)
        arch.connect(nodes[a], nodes[b], StaticGain(float(rng.choice([-2.0, 1.5]))))
    for i in range(0, 200, 5):
        arch.connect(task, nodes[i], StaticGain(1.0))
        arch.connect(start, nodes[i + 1])
    # nodes gate node arrays and fields (expansion), fields report to nodes (max)
    for i, a in enumerate(arrays):
        arch.connect(nodes[i], a, Projection((), (10,)), StaticGain(2.0))
        arch.connect(a, nodes[20 + i], Projection((None,), (), "max"), StaticGain(3.0))
        arch.connect(a, a, WeightMatrix(-0.5 * (np.ones((10, 10)) - np.eye(10))))
    for i, line in enumerate(lines):
        n = line.sizes[0]
        arch.connect(nodes[40 + i], line, Projection((), (n,)), StaticGain(2.5))
        arch.connect(line, nodes[60 + i], Projection((None,), (), "max"), StaticGain(2.0))
        arch.connect(line, nodes[80 + i], Projection((None,), (), "sum"), StaticGain(0.1))
        partner = lines[(i + 2) % 20]
        if partner.sizes == line.sizes:
            arch.connect(line, partner, StaticGain(0.5))
    for i, m in enumerate(maps):
        arch.connect(nodes[100 + i], m, Projection((), (50, 50)), StaticGain(3.0))
        arch.connect(m, nodes[110 + i], Projection((None, None), (), "max"), StaticGain(2.0))
        arch.connect(m, lines[2 * i + 1], Projection((None, 0), (50,), "max"), StaticGain(1.0))
        arch.connect(
            m,
            lines[2 * i],
            Projection((0, None), (50,), "max"),
            WeightMatrix(rng.uniform(0, 0.05, (100, 50))),
            StaticGain(1.0),
        )
        arch.connect(
            lines[2 * i + 1],
            m,
            Projection((1,), (50, 50)),
            Projection((1, 0), (50, 50)),
            StaticGain(0.5),
        )
        arch.connect(m, lines[2 * i + 1], Projection((0, None), (50,), "mean"), StaticGain(4.0))
        arch.connect(maps[(i + 1) % 4], m, ComponentMultiply(camera.name), StaticGain(0.2))
    return arch
