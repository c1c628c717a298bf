"""The canonical dynamic regimes and instabilities of DFT, with cosivina's presets."""

from __future__ import annotations

import numpy as np
import pytest

from intentio.dft import Architecture, Boost, GaussInput, NeuralField
from intentio.dft.demos import add_regime, regime_field, remove_stimuli


def peak_positions(u: np.ndarray) -> list[int]:
    """Centres of the supra-threshold regions of a 1-D activation."""
    above = u > 0
    peaks, start = [], None
    for i, on in enumerate(np.append(above, False)):
        if on and start is None:
            start = i
        elif not on and start is not None:
            peaks.append(start + int(np.argmax(u[start:i])))
            start = None
    return peaks


def test_detection_instability_with_hysteresis():
    arch = Architecture(dt=1.0, seed=0)
    field = arch.add(regime_field("field", "detection", noise=0.0))
    stim = arch.add(GaussInput("stim", sizes=(100,), amplitude=0.0, centers=(50,), sigmas=(5,)))
    stim >> field
    amplitudes = np.round(np.arange(0.0, 8.01, 0.25), 2)
    detected_at = released_at = None
    for a in amplitudes:  # ramp up slowly: each level held 10 tau
        stim.amplitude = float(a)
        arch.run(duration=200.0)
        if field.activation.max() > 0 and detected_at is None:
            detected_at = a
    for a in amplitudes[::-1]:
        stim.amplitude = float(a)
        arch.run(duration=200.0)
        if field.activation.max() <= 0:
            released_at = a
            break
    assert detected_at is not None and 3.0 <= detected_at <= 6.0
    assert released_at is not None and released_at <= detected_at - 1.5  # hysteresis
    stim.amplitude = 0.0
    arch.run(duration=400.0)
    assert field.activation.max() < 0  # stabilised, not self-sustained


def test_selection_picks_exactly_one_of_two_equal_inputs():
    winners = []
    single = 0
    for seed in range(40):
        arch = Architecture(dt=1.0, seed=seed)
        field = add_regime(arch, "field", "selection", noise=1.0)
        arch.run(duration=400.0)
        peaks = peak_positions(field.activation)
        if len(peaks) == 1:
            single += 1
            winners.append(peaks[0] < 50)
    assert single >= 38  # >= 95 % of 40 seeds
    assert 0 < sum(winners) < len(winners)  # each side wins sometimes


def test_working_memory_holds_three_items_for_20_tau():
    arch = Architecture(dt=1.0, seed=3)
    field = add_regime(arch, "field", "multi_peak", noise=1.0)
    arch.run(duration=300.0)
    before = peak_positions(field.activation)
    remove_stimuli(arch, "field")
    arch.run(duration=20 * field.tau)
    after = peak_positions(field.activation)
    assert len(before) == 3 and len(after) == 3
    assert all(abs(a - b) <= 2 for a, b in zip(before, after))


def test_stabilised_field_forgets_but_memory_field_remembers():
    for regime, remembers in (("detection", False), ("memory", True)):
        arch = Architecture(dt=1.0, seed=0)
        field = add_regime(arch, "field", regime, noise=0.5)
        arch.run(duration=300.0)
        assert field.activation.max() > 0, regime
        remove_stimuli(arch, "field")
        arch.run(duration=500.0)
        assert (field.activation.max() > 0) == remembers, regime


@pytest.mark.parametrize("boost_on", [False, True])
def test_boost_lifts_a_preshaped_location_through_threshold(boost_on):
    arch = Architecture(dt=1.0, seed=0)
    field = arch.add(regime_field("field", "detection", noise=0.2))
    preshape = arch.add(
        GaussInput("preshape", sizes=(100,), amplitude=2.0, centers=(30,), sigmas=(5,))
    )
    boost = arch.add(Boost("boost", strength=3.5, active=boost_on))
    preshape >> field
    boost >> field
    arch.run(duration=400.0)
    peaks = peak_positions(field.activation)
    if boost_on:
        assert len(peaks) == 1 and abs(peaks[0] - 30) <= 2
        boost.active = False
        preshape.amplitude = 1.0  # below the 1.5 that sustains a peak in this regime
        arch.run(duration=400.0)
        assert field.activation.max() < 0  # reverse detection
    else:
        assert peaks == []


def test_node_with_self_excitation_is_bistable():
    from intentio.dft import GaussKernel, TimedBoost

    arch = Architecture(dt=1.0, seed=0)
    node = arch.add(
        NeuralField(
            "node",
            tau=20.0,
            resting_level=-2.0,
            lateral_kernels=GaussKernel(4.0, sigmas=()),
            input_noise_gain=0.0,
        )
    )
    kick = arch.add(TimedBoost("kick", strength=3.0, start=50.0, end=150.0))
    kick >> node
    arch.run(duration=40.0)
    assert node.activation < 0
    arch.run(duration=200.0)
    assert node.activation > 1.0 and node.output > 0.99  # stays on after the kick
