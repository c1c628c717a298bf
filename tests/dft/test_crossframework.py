"""Cross-framework equivalence: the 100 simulations of the public 1-D validation study.

cosivina / cosivina-python (logistic, float64) to 1e-9 using cosivina's kernel range;
dnf-composer to its 6 printed significant digits (it shares cosivina's kernel range); cedar
(AbsSigmoid, Heaviside, logistic; OpenCV and FFTW engines, float32) within 2e-4 using cedar's
own width rule with the study's limit.
"""

from __future__ import annotations

from functools import cache

import pytest
from crossframework import SIGMOIDS, load_reference, simulate

REFERENCE = load_reference()
FIXED = REFERENCE["fixed"]
SIMS = {sim["id"]: sim for sim in REFERENCE["sims"]}
PHASES = ("with_stimulus", "without_stimulus")


@cache
def peaks(sim_id: str, activation: str, convention: str, backend: str) -> dict[str, float]:
    return simulate(SIMS[sim_id], activation, convention, FIXED)


def test_reference_has_all_simulations():
    assert len(SIMS) == 100
    assert {s["type"] for s in SIMS.values()} == {
        "detection",
        "selection",
        "memory",
        "insufficient",
        "multi_peak",
    }


@pytest.mark.parametrize("phase", PHASES)
@pytest.mark.parametrize("sim_id", sorted(SIMS))
def test_matches_every_framework(sim_id: str, phase: str, backend: str):
    reported = SIMS[sim_id]["peaks"]
    checked = 0
    for key, values in reported.items():
        framework, activation = key.split("_", 1)
        if framework == "cpy":  # cpy_numba_sigmoid_b100 / cpy_nonumba_sigmoid_b100
            variant, activation = activation.split("_", 1)
            framework = f"cpy_{variant}"
        elif framework == "cedar":  # cedar_opencv_<act> / cedar_fftw_<act>
            engine, activation = activation.split("_", 1)
            framework = f"cedar_{engine}"
        assert activation in SIGMOIDS, key
        expected = values[phase]
        if framework.startswith("cedar"):
            got = peaks(sim_id, activation, "cedar", backend)[phase]
            assert abs(got - expected) <= 2e-4, (key, got, expected)
        elif framework == "dnfc":
            got = peaks(sim_id, activation, "cosivina", backend)[phase]
            assert float(f"{got:.6g}") == expected, (key, got, expected)
        else:
            got = peaks(sim_id, activation, "cosivina", backend)[phase]
            assert abs(got - expected) <= 1e-9, (key, got, expected)
        checked += 1
    assert checked == 12  # 6 cedar, 3 dnfc, cosivina, 2 cosivina-python
