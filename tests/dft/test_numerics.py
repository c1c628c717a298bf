"""Noise scaling, lateral-interaction paths, the memory-trace rule and Euler steps."""

from __future__ import annotations

import numpy as np
import pytest

from intentio.dft import (
    Architecture,
    BoxKernel,
    ExternalInput,
    GaussKernel,
    NeuralField,
    Preshape,
)
from intentio.dft.convolution import ConvolutionOperator


@pytest.mark.parametrize("dt", [1.0, 5.0, 20.0])
def test_stationary_noise_std_matches_cedar_scaling(dt):
    tau, q = 100.0, 2.0
    arch = Architecture(dt=dt, seed=11)
    field = arch.add(
        NeuralField("f", sizes=(4000,), tau=tau, resting_level=-5.0, input_noise_gain=q)
    )
    arch.run(duration=10 * tau)  # burn in
    samples = []
    for _ in range(40):
        arch.run(duration=2 * tau)
        samples.append(field.activation - field.resting_level)
    std = float(np.std(samples))
    assert abs(std / (q / np.sqrt(2 * tau)) - 1) <= 0.10


def test_euler_step_is_cedars():
    arch = Architecture(dt=2.0, seed=0)
    field = arch.add(
        NeuralField(
            "f",
            sizes=(3,),
            tau=10.0,
            resting_level=-1.0,
            input_noise_gain=0.0,
            global_inhibition=-0.5,
        )
    )
    ext = arch.add(ExternalInput("ext", sizes=(3,)))
    ext >> field
    ext.value = [0.0, 2.0, 4.0]
    u = field.activation.copy()
    arch.run(steps=1)
    f = field.sigmoid(u)
    expected = u + 2.0 / 10.0 * (-u - 1.0 + np.array([0, 2, 4.0]) - 0.5 * f.sum())
    np.testing.assert_allclose(field.activation, expected, rtol=0, atol=1e-14)
    np.testing.assert_allclose(field.output, field.sigmoid(field.activation), atol=1e-15)


CASES = [((61,), 3.0), ((40, 33), 2.5), ((14, 15, 16), 1.3)]


@pytest.mark.parametrize("shape,sigma", CASES)
@pytest.mark.parametrize("border", ["zero", "cyclic"])
def test_fft_separable_and_direct_lateral_paths_agree(shape, sigma, border):
    ndim = len(shape)
    kernels = [
        GaussKernel(5.0, sigmas=(sigma,) * ndim, shifts=(1.0,) * ndim),
        GaussKernel(-2.0, sigmas=(sigma * 1.7,) * ndim, limit=3.0),
        BoxKernel(0.3, widths=(4,) * ndim),
    ]
    x = np.random.default_rng(0).standard_normal((3, *shape))
    results = {}
    methods = ["fft", "direct", "separable"] + (["dense"] if ndim == 1 else [])
    for method in methods:
        op = ConvolutionOperator(shape, kernels, (border,) * ndim, method)
        out = np.empty_like(x)
        results[method] = op.apply(x, out).copy()
    for method in methods[1:]:
        np.testing.assert_allclose(results[method], results["fft"], rtol=0, atol=1e-10)
    # and against a brute-force sum over kernel taps
    if ndim == 1:
        n = shape[0]
        brute = np.zeros_like(x)
        for k in kernels:
            dense, (anchor,) = k.dense(), k.anchors()
            for r, w in enumerate(dense):
                for i in range(n):
                    j = i - (r - anchor)
                    if border == "cyclic":
                        brute[:, i] += w * x[:, j % n]
                    elif 0 <= j < n:
                        brute[:, i] += w * x[:, j]
        np.testing.assert_allclose(results["fft"], brute, rtol=0, atol=1e-10)


def test_cedar_kernel_width_rule():
    # width = ceil(limit * sigma), made odd; each factor sums to 1, amplitude applied once
    k = GaussKernel(3.0, sigmas=(3.0, 2.0), limit=5.0)
    assert k.widths() == (15, 11)
    assert GaussKernel(1.0, sigmas=(2.2,)).widths() == (11,)
    np.testing.assert_allclose(k.dense().sum(), 3.0)
    np.testing.assert_allclose(k.factors()[1].sum(), 1.0)
    assert GaussKernel(1.0, sigmas=(0.0,)).widths() == (1,)
    # shifted kernel moves activation towards higher indices
    op = ConvolutionOperator(
        (30,), [GaussKernel(1.0, sigmas=(1.0,), shifts=(2.0,), limit=9.0)], ("zero",)
    )
    x = np.zeros((1, 30))
    x[0, 10] = 1.0
    assert int(np.argmax(op.apply(x, np.empty_like(x)))) == 12


def test_node_uses_kernel_centre_value_like_cedar():
    k = GaussKernel(1.0, sigmas=(3.0,))  # 15 samples, -7..7
    taps = np.exp(-0.5 * np.arange(-7, 8) ** 2 / 9.0)
    assert k.centre_value() == pytest.approx(1.0 / taps.sum(), rel=1e-12)
    assert 0.13 < k.centre_value() < 0.14  # the 'only ~0.13 self-excitation' pitfall


def test_preshape_builds_and_decays_like_the_closed_form():
    dt, tau_build, tau_decay = 2.0, 50.0, 400.0
    arch = Architecture(dt=dt, seed=0)
    trace = arch.add(Preshape("trace", sizes=(2,), tau_build=tau_build, tau_decay=tau_decay))
    ext = arch.add(ExternalInput("ext", sizes=(2,)))
    ext >> trace
    ext.value = [1.0, 0.0]
    steps = 60
    arch.run(steps=steps)
    on = 0.5 * (1 + 1000 * 0.5 / (1 + 1000 * 0.5))  # AbsSigmoid(threshold .5, beta 1000)(1.0)
    rate = dt / tau_build * on + dt / tau_decay * (1 - on)
    fixed_point = dt / tau_build * on / rate
    expected = fixed_point * (1 - (1 - rate) ** steps)
    assert trace.activation[0] == pytest.approx(expected, rel=1e-12)
    assert trace.activation[1] == 0.0
    assert expected == pytest.approx(1 - np.exp(-steps * dt / tau_build), abs=0.02)
    start = trace.activation[0]
    ext.value = [0.0, 0.0]
    arch.run(steps=steps)
    off = 0.5 * (1 + 1000 * -0.5 / (1 + 1000 * 0.5))
    decay = 1 - dt / tau_decay * (1 - off) - dt / tau_build * off
    assert trace.activation[0] == pytest.approx(start * decay**steps, rel=1e-12)


def test_float32_runs_close_to_float64(backend):
    results = []
    for dtype in (np.float64, np.float32):
        arch = Architecture(dt=1.0, seed=0, dtype=dtype)
        f = arch.add(
            NeuralField(
                "f",
                sizes=(50, 40),
                tau=20.0,
                input_noise_gain=0.0,
                lateral_kernels=[GaussKernel(8.0, sigmas=(3, 3))],
            )
        )
        ext = arch.add(ExternalInput("x", sizes=(50, 40)))
        ext >> f
        ext.value = np.add.outer(np.linspace(0, 6, 50), np.zeros(40))
        arch.run(steps=200)
        results.append(f.activation.astype(np.float64))
        assert f.activation.dtype == dtype
    np.testing.assert_allclose(results[0], results[1], atol=1e-3)


def test_self_connection_folded_into_lateral_matrix_matches_plain_coupling(backend):
    if backend == "numba":
        pytest.skip("folding is a detail of the numpy stepper")
    from intentio.dft import StaticGain, WeightMatrix

    weights = -0.8 * (np.ones((6, 6)) - np.eye(6))
    drive = np.linspace(4.0, 6.0, 6)
    results = []
    for companions in (0, 1):  # a companion field of equal shape prevents the folding
        arch = Architecture(dt=1.0, seed=0)
        nodes = arch.add(
            NeuralField(
                "nodes",
                sizes=(6,),
                tau=10.0,
                input_noise_gain=0.0,
                lateral_kernels=[GaussKernel(2.0, sigmas=(0.0,))],
                global_inhibition=-0.1,
            )
        )
        for i in range(companions):
            arch.add(
                NeuralField(
                    f"other{i}",
                    sizes=(6,),
                    tau=10.0,
                    input_noise_gain=0.0,
                    lateral_kernels=[GaussKernel(2.0, sigmas=(0.0,))],
                    global_inhibition=-0.1,
                )
            )
        arch.connect(nodes, nodes, WeightMatrix(weights), StaticGain(1.5))
        ext = arch.add(ExternalInput("drive", sizes=(6,)))
        ext >> nodes
        ext.value = drive
        arch.run(steps=300)
        folded = len(arch._stepper.plans) == 1  # only the drive is left as a coupling
        results.append((nodes.activation.copy(), folded))
    assert results[0][1] and not results[1][1]
    np.testing.assert_allclose(results[0][0], results[1][0], rtol=0, atol=1e-12)
    assert (results[0][0] > 0).sum() == 1  # winner-take-all: only the strongest node is on


def test_preshape_peak_detector_gates_learning_and_activation_can_be_read():
    from intentio.dft import Boost

    arch = Architecture(dt=1.0, seed=0)
    trace = arch.add(Preshape("trace", sizes=(3,), tau_build=10.0))
    gate = arch.add(Boost("gate", strength=0.0))
    ext = arch.add(ExternalInput("ext", sizes=(3,)))
    ext >> trace
    arch.connect(gate, trace, slot="peak detector")
    ext.value = [1.0, 1.0, 0.0]
    arch.run(steps=50)
    assert np.all(trace.activation == 0.0)  # gate at 0: frozen
    gate.strength = 1.0
    arch.run(steps=50)
    assert trace.activation[0] > 0.9 and trace.activation[2] == 0.0
    # a field's activation (not its sigmoided output) can feed a coupling
    node = arch.add(NeuralField("node", resting_level=-3.0, input_noise_gain=0.0))
    copy = arch.add(NeuralField("copy", tau=1.0, resting_level=0.0, input_noise_gain=0.0))
    arch.connect(node, copy, read="activation")
    arch.run(steps=1)
    assert float(copy.activation) == pytest.approx(-3.0)
