"""The engine refuses what would compute garbage silently: non-finite parameters where they
enter, unusable run/recorder/seed arguments, oversized architectures; it warns where the Euler
step is unstable and stops a run that diverged, naming the element and the time."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from intentio.dft import (
    AbsSigmoid,
    Architecture,
    Boost,
    GaussInput,
    GaussKernel,
    NeuralField,
    ParameterError,
    Preshape,
    Recorder,
    StaticGain,
    TimedBoost,
)
from intentio.dft.errors import DivergenceError, MemoryLimitError, UnstableTimeStepWarning

NAN, INF = float("nan"), float("inf")


@pytest.mark.parametrize(
    ("make", "key"),
    [
        (lambda: NeuralField("f", (10,), resting_level=NAN), "resting_level"),
        (lambda: NeuralField("f", (10,), input_noise_gain=INF), "input_noise_gain"),
        (lambda: NeuralField("f", (10,), global_inhibition=-INF), "global_inhibition"),
        (lambda: NeuralField("f", (10,), tau=NAN), "tau"),
        (lambda: GaussKernel(amplitude=NAN), "amplitude"),
        (lambda: GaussKernel(sigmas=(3.0, NAN)), "sigmas"),
        (lambda: StaticGain(INF), "gain"),
        (lambda: GaussInput("g", (10,), centers=NAN), "centers"),
        (lambda: GaussInput("g", (10,), amplitude=INF), "amplitude"),
        (lambda: Boost("b", strength=NAN), "strength"),
        (lambda: AbsSigmoid(beta=NAN), "beta"),
        (lambda: Preshape("p", (5,), tau_build=NAN), "tau_build"),
        (lambda: TimedBoost("t", strength=1.0, start=NAN), "start"),
    ],
)
def test_non_finite_parameter_is_refused_naming_the_key(make, key):
    with pytest.raises(ParameterError, match=f"parameter '{key}' is (nan|inf|-inf)"):
        make()


def test_non_finite_value_set_later_is_refused_and_the_old_one_kept():
    field = NeuralField("memory", (10,), resting_level=-5.0)
    with pytest.raises(ParameterError, match="NeuralField 'memory': parameter 'resting_level'"):
        field.resting_level = NAN
    assert field.resting_level == -5.0
    kernel = GaussKernel(5.0, sigmas=(2.0,))
    with pytest.raises(ParameterError, match="GaussKernel: parameter 'amplitude'"):
        kernel.amplitude = np.float64("inf")
    assert TimedBoost("forever", 1.0).end == INF  # a boost that never ends is allowed


@pytest.mark.parametrize(
    ("call", "words"),
    [
        (lambda a: a.run(steps=NAN), "steps"),
        (lambda a: a.run(steps=2.5), "steps"),
        (lambda a: a.run(steps="10"), "steps"),
        (lambda a: a.run(duration=INF), "duration"),
        (lambda a: a.run(duration=-10.0), "duration"),
        (lambda a: Recorder(a, ["f"], interval=NAN), "interval"),
        (lambda a: Recorder(a, ["f"], interval="5"), "interval"),
        (lambda a: setattr(a, "dt", NAN), "dt"),
    ],
)
def test_unusable_run_and_recorder_arguments_are_refused(call, words):
    arch = Architecture()
    arch.add(NeuralField("f", (5,)))
    with pytest.raises(ParameterError, match=words):
        call(arch)
    assert arch.step_count == 0


@pytest.mark.parametrize("seed", [-1, 1.5, "3", True])
def test_unusable_seed_is_refused(seed):
    with pytest.raises(ParameterError, match="seed must be a non-negative integer"):
        Architecture(seed=seed)
    assert Architecture(seed=np.int64(3)).seed == 3 and Architecture(seed=None).seed is None


def test_recorder_keeps_each_element_once():
    arch = Architecture()
    field = arch.add(NeuralField("f", (5,)))
    recorder = Recorder(arch, ["f", field, "f"])
    arch.run(steps=4)
    recording = recorder.recording()
    assert recording.names == ["f"]
    assert recording["f"].shape == (5, 5) and len(recording.times) == 5


def _fast_field(tau: float) -> Architecture:
    arch = Architecture(dt=1.0)
    arch.add(NeuralField("fast", (30,), tau=tau, lateral_kernels=GaussKernel(5.0, (3.0,))))
    arch.add(GaussInput("in", (30,), amplitude=6.0, centers=15.0))
    arch.connect("in", "fast")
    return arch


def test_euler_step_above_tau_warns_at_compile_time():
    with pytest.warns(UnstableTimeStepWarning, match=r"'fast'.*dt/tau = 2.5 > 1"):
        _fast_field(tau=0.4).compile()
    with warnings.catch_warnings():
        warnings.simplefilter("error", UnstableTimeStepWarning)
        _fast_field(tau=1.0).compile()  # dt/tau = 1 is stable


def test_divergence_stops_the_run_naming_the_element_and_time():
    arch = _fast_field(tau=0.4)
    with pytest.warns(UnstableTimeStepWarning), pytest.raises(DivergenceError) as info:
        arch.run(steps=300)
    message = str(info.value)
    assert "'fast' diverged by t = 300 ms" in message and "tau = 0.4 ms" in message
    # a stable field is never stopped, whatever its length of run
    stable = _fast_field(tau=10.0)
    stable.run(steps=1500)
    assert np.isfinite(stable["fast"].activation).all() and stable.time == 1500.0


def test_divergence_in_a_host_loop_is_found_within_the_check_interval():
    from intentio.dft.guards import DIVERGENCE_CHECK_STEPS

    arch = _fast_field(tau=0.4)
    with pytest.warns(UnstableTimeStepWarning), pytest.raises(DivergenceError, match="'fast'"):
        for _ in range(DIVERGENCE_CHECK_STEPS + 1):
            arch.run(steps=1)
    assert arch.step_count == DIVERGENCE_CHECK_STEPS


def test_memory_limit_at_construction_and_at_compile(monkeypatch):
    with pytest.raises(MemoryLimitError, match=r"field 'huge': 10,000,000,000 neurons"):
        NeuralField("huge", (100_000, 100_000))
    monkeypatch.setenv("INTENTIO_MEMORY_LIMIT", "2M")
    arch = Architecture()
    arch.add(NeuralField("wide", (120, 120)))  # 230 kB itself, about 1.8 MB compiled
    arch.add(NeuralField("small", (10,)))
    arch.compile()
    arch.add(NeuralField("second", (120, 120)))
    with pytest.raises(MemoryLimitError, match=r"largest elements: 'wide' \(120, 120\)"):
        arch.compile()
    arch.memory_limit = math.inf  # overridden per architecture
    arch.compile()
    monkeypatch.setenv("INTENTIO_MEMORY_LIMIT", "lots")
    with pytest.raises(ParameterError, match="INTENTIO_MEMORY_LIMIT='lots'"):
        Architecture(memory_limit=None).add(NeuralField("x", (3,)))


def test_a_large_field_connected_to_itself_compiles_without_a_dense_matrix():
    """Only a 1-D field's self-connection can become part of its lateral matrix; a 3-D field of
    8,000 samples once got an 8,000 x 8,000 identity (512 MB) built for nothing (the agent's
    36,000-sample index memory: 9.7 GiB)."""
    import tracemalloc

    arch = Architecture(dt=1.0, backend="numpy")
    field = arch.add(NeuralField("cube", sizes=(20, 20, 20), tau=20.0))
    arch.connect(field, field, StaticGain(0.5))
    tracemalloc.start()
    arch.compile()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert peak < 50e6
    arch.run(steps=3)
    assert np.all(np.isfinite(field.activation))
