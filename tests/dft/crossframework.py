"""Builds the simulations of the public cross-framework study with the engine."""

from __future__ import annotations

import json
import math
from pathlib import Path

from intentio.dft import (
    AbsSigmoid,
    Architecture,
    ExpSigmoid,
    GaussInput,
    GaussKernel,
    HeavisideSigmoid,
    NeuralField,
)

REFERENCE = Path(__file__).resolve().parents[1] / "data" / "dft_crossframework_1d.json"
SIGMOIDS = {
    "abssigmoid_b100": AbsSigmoid,
    "sigmoid_b100": ExpSigmoid,
    "heaviside": HeavisideSigmoid,
}


def load_reference() -> dict:
    """The reference file shipped in ``tests/data`` (provenance in its README)."""
    return json.loads(REFERENCE.read_text())


def cosivina_limit(sigma: float, range_sigma: float, size: int) -> float:
    """A GaussKernel limit whose width is cosivina's common kernel range (set by range_sigma)."""
    half_left = min(math.ceil(5 * range_sigma), (size - 1) // 2)
    half_right = min(math.ceil(5 * range_sigma), math.ceil((size - 1) / 2))
    assert half_left == half_right, "asymmetric cosivina range is not used by this suite"
    return (2 * half_left + 1 - 0.5) / sigma


def cedar_fair_limit(sigma: float) -> float:
    """The study's 'fair' cedar limit: cedar's width rule then gives cosivina's tap count."""
    taps = min(math.ceil(5 * sigma), 49) + min(math.ceil(5 * sigma), 50) + 1
    if taps % 2 == 0:
        taps -= 1
    return (taps - 0.5) / sigma


def kernels_for(sim: dict, convention: str, size: int) -> list[GaussKernel]:
    """Lateral kernels of a simulation, with cosivina's or cedar's kernel-range convention."""
    k = sim["kernel"]
    if k["type"] == "gauss":
        parts = [(k["amp"], k["sigma"])]
        range_sigma = k["sigma"]
    else:
        parts = [(k["amp_exc"], k["sigma_exc"]), (-k["amp_inh"], k["sigma_inh"])]
        range_sigma = max(k["sigma_exc"], k["sigma_inh"])
    out = []
    for amp, sigma in parts:
        limit = (
            cosivina_limit(sigma, range_sigma, size)
            if convention == "cosivina"
            else cedar_fair_limit(sigma)
        )
        out.append(GaussKernel(amp, sigmas=(sigma,), limit=limit))
    return out


def simulate(sim: dict, activation: str, convention: str, fixed: dict) -> dict[str, float]:
    """Run both phases; return the final peak activation of each."""
    size = fixed["field_size"]
    arch = Architecture(dt=fixed["deltaT_ms"], seed=0)
    field = arch.add(
        NeuralField(
            "field",
            sizes=(size,),
            tau=fixed["tau_ms"],
            resting_level=sim["h"],
            sigmoid=SIGMOIDS[activation](
                beta=fixed["sigmoid_beta"], threshold=fixed["sigmoid_threshold"]
            ),
            lateral_kernels=kernels_for(sim, convention, size),
            global_inhibition=sim["global_inhibition"],
            input_noise_gain=0.0,
            border="cyclic",
        )
    )
    stimuli = []
    for i, s in enumerate(sim["stimuli"]):
        stim = arch.add(
            GaussInput(
                f"stimulus{i}",
                sizes=(size,),
                amplitude=s["amp"],
                centers=(s["pos"] - 1,),
                sigmas=(s["sigma"],),
                cyclic=True,
            )
        )
        arch.connect(stim, field)
        stimuli.append(stim)
    arch.run(steps=fixed["steps_with_stimulus"])
    peaks = {"with_stimulus": float(field.activation.max())}
    for stim in stimuli:
        stim.amplitude = 0.0
    arch.run(steps=fixed["steps_without_stimulus"])
    peaks["without_stimulus"] = float(field.activation.max())
    return peaks
