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
