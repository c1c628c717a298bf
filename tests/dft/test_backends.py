"""The numba backend reproduces the numpy reference (<= 1e-9) on architectures that use every
element and coupling type, including the parts it hands back to numpy (FFT, 3-D, convolution
couplings), recorders, parameter changes between runs and host-fed inputs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from intentio.dft import (
    Architecture,
    Convolution,
    ExternalInput,
    FieldConvolution,
    Flip,
    GaussInput,
    GaussKernel,
    NeuralField,
    Projection,
    Recorder,
    StaticGain,
    load_cedar,
)
from intentio.dft.demos import demo_architecture, robotics_shaped_architecture

pytest.importorskip("numba")
EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "dft"


@pytest.fixture(autouse=True)
def once(backend):
    if backend != "numpy":
        pytest.skip("this module compares both backends itself")


def mixed_architecture(backend: str, seed: int = 0, dtype=np.float64) -> Architecture:
    """Fields of every dimensionality and the couplings the interpreter leaves to numpy."""
    arch = Architecture(dt=2.0, seed=seed, backend=backend, dtype=dtype)
    line = arch.add(
        NeuralField(
            "line",
            sizes=(40,),
            tau=30.0,
            input_noise_gain=0.4,
            lateral_kernels=[GaussKernel(6.0, sigmas=(2.0,))],
        )
    )
    big = arch.add(
        NeuralField(
            "big",
            sizes=(500,),
            tau=30.0,
            input_noise_gain=0.4,
            lateral_kernels=[GaussKernel(6.0, sigmas=(2.0,))],
            global_inhibition=-0.01,
        )
    )
    plane = arch.add(
        NeuralField(
            "plane",
            sizes=(70, 80),
            tau=40.0,
            border=("zero", "cyclic"),
            lateral_kernels=[
                GaussKernel(5.0, sigmas=(2.0, 3.0)),
                GaussKernel(-1.0, sigmas=(5.0, 5.0)),
            ],
        )
    )
    volume = arch.add(
        NeuralField(
            "volume",
            sizes=(20, 18, 12),
            tau=40.0,
            lateral_kernels=[GaussKernel(5.0, sigmas=(2.0, 2.0, 1.0))],
        )
    )
    arch.add(NeuralField("kernel", sizes=(9, 9), tau=20.0, input_noise_gain=0.0))
    camera = arch.add(ExternalInput("camera", sizes=(70, 80)))
    camera.value = np.random.default_rng(1).uniform(0, 6, (70, 80))
    arch.add(GaussInput("cue", sizes=(40,), amplitude=6.0, centers=(12,), sigmas=(3,))) >> line
    (
        arch.add(GaussInput("k_in", sizes=(9, 9), amplitude=6.0, centers=(4, 4), sigmas=(2, 2)))
        >> arch["kernel"]
    )
    arch.connect(camera, plane, Convolution(GaussKernel(1.0, sigmas=(1.5, 1.5))))
    arch.connect(
        plane,
        line,
        Projection((0, None), (70,), "max"),
        Projection((0,), (70,)),
        Flip((0,)),
        Projection((None,), (), "sum"),
        StaticGain(0.01),
    )
    arch.connect(plane, plane, FieldConvolution("kernel", mode="same"), StaticGain(0.05))
    arch.connect(
        line, volume, Projection((0,), (40,)), Projection((None,), (), "max"), StaticGain(2.0)
    )
    arch.connect(volume, big, Projection((None, None, None), (), "mean"), StaticGain(3.0))
    arch.connect(line, big, Projection((None,), (), "max"), Projection((), (500,)), StaticGain(2.0))
    arch.connect(line, line, StaticGain(-0.01), read="activation")
    return arch


def run_both(build, steps: int, between=None):
    archs = [build("numpy"), build("numba")]
    for arch in archs:
        arch.run(steps=steps)
        if between is not None:
            between(arch)
            arch.run(steps=steps)
    return archs


def assert_same(reference: Architecture, fast: Architecture, tolerance: float = 1e-9):
    assert fast.time == reference.time
    for a, b in zip(reference, fast):
        if hasattr(a, "activation"):
            assert np.max(np.abs(a.activation - b.activation)) <= tolerance, a.name
        np.testing.assert_allclose(
            np.asarray(a.output), np.asarray(b.output), rtol=0, atol=tolerance, err_msg=a.name
        )


def test_demo_architecture():
    def build(backend):
        arch = demo_architecture(5)
        arch.backend = backend
        return arch

    assert_same(*run_both(build, 600))


def test_robotics_shaped_architecture_with_parameter_changes():
    def build(backend):
        arch = robotics_shaped_architecture(2)
        arch.backend = backend
        return arch

    def change(arch):
        arch["task"].strength = 0.0
        arch["line3"].tau = 20.0
        arch["camera"].value = np.zeros((50, 50))

    reference, fast = run_both(build, 300, change)
    assert_same(reference, fast)
    assert reference["map0.trace"].activation.max() > 0.1  # the trace did learn


def test_numpy_parts_fft_3d_and_convolution_couplings():
    reference, fast = run_both(mixed_architecture, 250)
    assert_same(reference, fast)
    assert fast._stepper.per_step  # this architecture needs numpy between interpreter calls


def test_float32_runs_on_both_backends_close_to_float64():
    """cedar's precision: every array of the numba backend in float32 (the interpreter's state,
    matrices and noise, the numpy parts), within float32 rounding of the numpy backend and
    near the float64 run, with the same peaks."""
    runs = {}
    for backend, dtype in (("numba", np.float32), ("numpy", np.float32), ("numba", np.float64)):
        arch = mixed_architecture(backend, dtype=dtype)
        arch.run(steps=250)
        runs[backend, np.dtype(dtype).name] = arch
    fast = runs["numba", "float32"]
    assert fast._stepper.M.dtype == np.float32 and fast._stepper.mats.dtype == np.float32
    for name in ("line", "big", "plane", "volume"):
        assert fast[name].activation.dtype == np.float32, name
        single = runs["numpy", "float32"][name].activation
        double = runs["numba", "float64"][name].activation
        np.testing.assert_allclose(fast[name].activation, single, atol=2e-3, err_msg=name)
        np.testing.assert_allclose(fast[name].activation, double, atol=2e-3, err_msg=name)
    line = fast["line"].activation
    assert line.max() > 0 and abs(int(np.argmax(line)) - 12) <= 1  # the cue's peak formed


def test_other_precisions_are_refused():
    from intentio.dft import ParameterError

    for wrong in (np.float16, "f16"):
        with pytest.raises(ParameterError, match="float32 or float64, got"):
            Architecture(dtype=wrong)


@pytest.mark.parametrize("example", sorted(EXAMPLES.glob("*.json")), ids=lambda p: p.stem)
def test_cedar_examples(example):
    reference, fast = load_cedar(example, seed=3), load_cedar(example, seed=3)
    fast.backend = "numba"
    for arch in (reference, fast):
        arch.run(steps=400)
    assert_same(reference, fast)


def test_recordings_are_identical():
    recordings = []
    for backend in ("numpy", "numba"):
        arch = demo_architecture(1)
        arch.backend = backend
        rec = Recorder(arch, ["selection", "memory"], interval=7.0)
        arch.run(steps=100)
        arch.run(steps=50)
        recordings.append(rec.recording())
    np.testing.assert_array_equal(recordings[0].times, recordings[1].times)
    for name in ("selection", "memory"):
        np.testing.assert_allclose(recordings[0][name], recordings[1][name], rtol=0, atol=1e-9)


def test_missing_numba_is_reported(monkeypatch):
    import intentio.dft.numba_stepper as numba_stepper
    from intentio.dft import ParameterError

    monkeypatch.setattr(numba_stepper, "numba_available", lambda: False)
    with pytest.raises(ParameterError, match=r"pip install 'intentio\[fast\]'"):
        Architecture(backend="numba")


def test_switching_backend_between_runs_keeps_the_state():
    switched = demo_architecture(2)
    switched.run(steps=150)
    switched.backend = "numba"
    switched.run(steps=150)
    reference = demo_architecture(2)
    reference.run(steps=300)
    assert_same(reference, switched)


def stacked_architecture(backend: str, seed: int = 0) -> Architecture:
    """3-D fields whose kernels act on the last two (index memory) or the last dimension only
    (scene memory), fixed-kernel convolution couplings with gains between them, and a 1-D
    convolution coupling: all run inside the interpreter."""
    arch = Architecture(dt=5.0, seed=seed, backend=backend)
    slices = arch.add(
        NeuralField(
            "slices",
            sizes=(4, 30, 25),
            tau=40.0,
            input_noise_gain=0.2,
            lateral_kernels=[
                GaussKernel(3.0, sigmas=(0.0, 2.0, 2.0)),
                GaussKernel(-1.0, sigmas=(0.0, 5.0, 4.0)),
            ],
        )
    )
    hues = arch.add(
        NeuralField(
            "hues",
            sizes=(6, 5, 12),
            tau=30.0,
            input_noise_gain=0.2,
            border=("zero", "zero", "cyclic"),
            lateral_kernels=[GaussKernel(2.0, sigmas=(0.0, 0.0, 1.0))],
        )
    )
    line = arch.add(NeuralField("line", sizes=(15,), tau=20.0))
    camera = arch.add(ExternalInput("camera", sizes=(4, 30, 25)))
    value = np.random.default_rng(2).uniform(0, 3, (4, 30, 25))
    value[1, 10:16, 8:14] = 8.0  # one supra-threshold patch
    camera.value = value
    arch.connect(camera, slices, Convolution(GaussKernel(1.0, sigmas=(0.0, 1.5, 1.5))),
                 StaticGain(0.8), StaticGain(1.5))  # fmt: skip
    arch.connect(slices, slices, Convolution(GaussKernel(1.0, sigmas=(0.0, 0.0, 2.0))))
    arch.connect(slices, hues, Projection((None, None, None), (), "max"), StaticGain(6.0))
    arch.connect(hues, hues, Convolution(GaussKernel(-2.0, sigmas=(0.0, 0.0, 1.5)),
                                         border=("zero", "zero", "cyclic")))  # fmt: skip
    arch.connect(
        arch.add(GaussInput("cue", sizes=(15,), amplitude=6.0, centers=(5,), sigmas=(2,))), line
    )
    arch.connect(line, line, Convolution(GaussKernel(2.0, sigmas=(1.5,))), StaticGain(0.5))
    # reductions over a block of neighbouring axes, and broadcasts along new axes
    totals = arch.add(NeuralField("totals", sizes=(4,), tau=20.0, input_noise_gain=0.1))
    arch.connect(slices, totals, Projection((0, None, None), (4,), "sum"), StaticGain(0.2))
    arch.connect(totals, slices, Projection((0,), (4, 30, 25)), StaticGain(-0.5))
    plane = arch.add(NeuralField("plane", sizes=(30, 25), tau=20.0, input_noise_gain=0.3))
    arch.connect(camera, plane, Projection((None, 0, 1), (30, 25), "max"))
    arch.connect(plane, slices, Projection((1, 2), (4, 30, 25)), StaticGain(0.5))
    hue_line = arch.add(NeuralField("hue_line", sizes=(12,), tau=20.0))
    arch.connect(hues, hue_line, Projection((None, None, 0), (12,), "mean"), StaticGain(3.0))
    arch.connect(hue_line, hues, Projection((2,), (6, 5, 12)), StaticGain(0.3))
    return arch


def test_stacked_laterals_and_convolution_couplings_run_in_the_interpreter():
    from intentio.dft import numba_kernels

    reference, fast = run_both(stacked_architecture, 300)
    assert_same(reference, fast, tolerance=1e-12)
    assert not fast._stepper.numpy_laterals and not fast._stepper.numpy_closures
    assert not fast._stepper.per_step  # many steps per interpreter call
    assert reference["slices"].output.max() > 0.5  # the dynamics did something
    assert reference["totals"].output.max() > 0.5 and reference["plane"].output.max() > 0.5
    kinds = set(fast._stepper.ops[:, 0])
    assert {numba_kernels.BROADCAST, numba_kernels.REDUCE_AXIS} <= kinds
    assert numba_kernels.SCATTER not in kinds and numba_kernels.GATHER not in kinds


def test_the_interpreters_logistic_matches_scipy_to_a_few_ulp():
    from scipy.special import expit

    from intentio.dft.numba_kernels import _logistic

    u = np.concatenate([np.linspace(-250.0, 250.0, 200_001), [-1e6, 1e6, 0.0]])
    fast = np.empty_like(u)
    _logistic(u, fast, 0.25, 3.0)
    exact = expit((u - 0.25) * 3.0)
    normal = exact > 1e-300
    assert np.max(np.abs(fast - exact)[normal] / exact[normal]) < 1e-15
    assert np.all(np.abs(fast - exact)[~normal] < 1e-300)
    assert fast[-3] < 1e-300 and fast[-2] == 1.0


def noisy_lines(seed: int = 3, threads: int | None = 1) -> Architecture:
    """Twelve independent noisy fields (``threads=None``: on both cores as two parts)."""
    arch = Architecture(dt=1.0, seed=seed, backend="numba", threads=threads)
    for i in range(12):
        field = arch.add(
            NeuralField(
                f"line{i}",
                sizes=(300,),
                tau=20.0,
                input_noise_gain=1.0,
                lateral_kernels=[GaussKernel(6.0, sigmas=(3.0,))],
            )
        )
        cue = GaussInput(f"cue{i}", sizes=(300,), amplitude=5.0, centers=(20 * i,), sigmas=(4,))
        arch.add(cue) >> field
    return arch


def test_noise_drawn_ahead_on_the_helper_thread_is_the_noise_drawn_in_turn():
    """One long run (each block's noise drawn on the helper while the block before runs; blocks
    cut by a recorder) ends in exactly the state of single steps."""
    ahead, in_turn = noisy_lines(), noisy_lines()
    rec = Recorder(ahead, ["line3"], interval=5.0)
    ahead.run(steps=57)
    assert len(ahead._stepper._block_sizes(57)) > 2  # several blocks, so some drawn ahead
    for _ in range(57):
        in_turn.run(steps=1)
    for a, b in zip(ahead, in_turn):
        np.testing.assert_array_equal(np.asarray(a.output), np.asarray(b.output), err_msg=a.name)
    assert ahead.noise.position == in_turn.noise.position == 57 * 12 * 300
    assert len(rec.recording().times) == 57 // 5 + 1


@pytest.mark.parametrize("threads", [1, 2])
def test_a_run_stopped_by_an_error_leaves_the_stream_where_its_steps_ended(monkeypatch, threads):
    arch = noisy_lines(threads=threads)
    arch.run(steps=1)
    stepper = arch._stepper
    assert stepper.parts == threads
    calls = {"n": 0}
    interpret = stepper._interpret

    def failing(noise, steps, **draw):
        calls["n"] += 1
        if calls["n"] == 2:  # the second block: its noise drawn, the third's being drawn
            raise KeyboardInterrupt
        interpret(noise, steps, **draw)

    monkeypatch.setattr(stepper, "_interpret", failing)
    assert len(stepper._block_sizes(200)) >= 3
    with pytest.raises(KeyboardInterrupt):
        arch.run(steps=200)
    assert arch.noise.position == arch.step_count * 12 * 300  # drawn, not used: given back
    monkeypatch.setattr(stepper, "_interpret", interpret)
    arch.run(steps=60)
    reference = noisy_lines(threads=1)
    reference.run(steps=arch.step_count)
    for a, b in zip(reference, arch):
        np.testing.assert_array_equal(np.asarray(a.output), np.asarray(b.output), err_msg=a.name)
