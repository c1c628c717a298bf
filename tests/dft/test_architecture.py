"""Architecture API: determinism, continuing runs, parameter changes, recording, errors."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from intentio.dft import (
    Architecture,
    Boost,
    DuplicateElementError,
    ExternalInput,
    GaussInput,
    GaussKernel,
    NeuralField,
    ParameterError,
    Projection,
    Recorder,
    ShapeMismatchError,
    StaticGain,
    TimedBoost,
    UnconnectedSourceWarning,
    UnknownElementError,
    WiringError,
    load_recording,
)
from intentio.dft.demos import demo_architecture


def final_states(seed: int) -> list[np.ndarray]:
    arch = demo_architecture(seed)
    arch.run(duration=200.0)
    return [arch["selection"].activation.copy(), arch["memory"].activation.copy()]


def test_same_seed_same_run_different_seed_different_run():
    a, b, c = final_states(4), final_states(4), final_states(5)
    for x, y in zip(a, b):
        assert np.array_equal(x, y)
    assert not np.array_equal(a[0], c[0])


def test_run_continues_and_splits_equal_one_long_run():
    one = demo_architecture(2)
    one.run(steps=300)
    split = demo_architecture(2)
    split.run(steps=100)
    split.run(duration=150.0)
    split.run(steps=50)
    assert split.time == one.time == 300.0
    assert np.array_equal(one["selection"].activation, split["selection"].activation)


def test_reset_reproduces_the_first_run():
    arch = demo_architecture(9)
    arch.run(steps=150)
    first = arch["memory"].activation.copy()
    arch.reset()
    assert arch.time == 0.0
    assert np.all(arch["memory"].activation == arch["memory"].resting_level)
    arch.run(steps=150)
    assert np.array_equal(first, arch["memory"].activation)


def test_parameter_change_between_runs_takes_effect_and_keeps_state():
    arch = Architecture(dt=1.0, seed=0)
    field = arch.add(NeuralField("f", sizes=(20,), tau=10.0, input_noise_gain=0.0))
    stim = arch.add(GaussInput("stimulus", sizes=(20,), amplitude=4.0, centers=(10,)))
    stim >> field
    arch.run(steps=100)
    assert field.activation[10] == pytest.approx(-1.0, abs=1e-3)
    arch["stimulus"].amplitude = 0.0
    field.tau = 20.0
    before = field.activation.copy()
    arch.run(steps=1)
    np.testing.assert_allclose(field.activation, before + 1 / 20 * (-before - 5.0), atol=1e-12)


def test_operator_syntax_and_lookup():
    arch = Architecture()
    a = arch.add(NeuralField("perception.a", sizes=(5,)))
    b = arch.add(NeuralField("perception.b", sizes=(5,)))
    c1 = a >> b
    c2 = a >> StaticGain(2.0) >> b
    assert c1.couplings == () and isinstance(c2.couplings[0], StaticGain)
    assert arch["perception.a"] is a and "perception.b" in arch and len(arch) == 2
    assert list(arch.elements) == ["perception.a", "perception.b"]


def test_timed_boost_acts_only_in_its_window():
    arch = Architecture(dt=1.0)
    node = arch.add(NeuralField("n", tau=1.0, resting_level=0.0, input_noise_gain=0.0))
    arch.add(TimedBoost("tb", strength=3.0, start=5.0, end=8.0)) >> node
    values = []
    for _ in range(10):
        arch.run(steps=1)
        values.append(float(node.activation))
    assert values == [0, 0, 0, 0, 0, 3, 3, 3, 0, 0]


def test_recorder_roundtrip_through_hdf5(tmp_path):
    arch = demo_architecture(1)
    rec = Recorder(arch, ["selection", "memory.stimulus0"], interval=10.0)
    arch.run(duration=100.0)
    path = rec.save(tmp_path / "sub" / "rec.h5")
    assert not [p for p in path.parent.iterdir() if p.name.endswith(".tmp")]
    loaded = load_recording(path)
    assert loaded.names == ["selection", "memory.stimulus0"]
    np.testing.assert_array_equal(loaded.times, np.arange(0.0, 101.0, 10.0))
    assert loaded["selection"].shape == (11, 100)
    np.testing.assert_array_equal(loaded["selection"][-1], arch["selection"].activation)
    assert loaded.seed == 1 and loaded.dt == 1.0
    assert loaded.parameters["selection"]["parameters"]["tau"] == 20.0
    assert Recorder.load(path).names == loaded.names


def test_failed_save_leaves_no_file(tmp_path, monkeypatch):
    import h5py

    arch = demo_architecture(1)
    rec = Recorder(arch, ["selection"])
    arch.run(steps=3)

    def broken(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(h5py.Group, "create_dataset", broken)
    with pytest.raises(OSError):
        rec.save(tmp_path / "rec.h5")
    assert list(tmp_path.iterdir()) == []


# -- errors -----------------------------------------------------------------------------------
def test_shape_mismatch_names_both_elements_and_the_fix():
    arch = Architecture()
    arch.add(NeuralField("colour", sizes=(30,)))
    arch.add(NeuralField("space", sizes=(20, 20)))
    with pytest.raises(ShapeMismatchError) as info:
        arch.connect("colour", "space")
    message = str(info.value)
    assert "'colour'" in message and "'space'" in message
    assert "(30,)" in message and "(20, 20)" in message and "Projection" in message


def test_projection_with_wrong_sizes_is_refused():
    arch = Architecture()
    arch.add(NeuralField("a", sizes=(30, 10)))
    arch.add(NeuralField("b", sizes=(20,)))
    # a kept dimension keeps its size (cedar's rule), so 30 samples arrive where 20 fit
    with pytest.raises(ShapeMismatchError, match=r"arrives with shape \(30,\).*'b' has shape"):
        arch.connect("a", "b", Projection((0, None), (20,)))


def test_unknown_name_suggests_close_names():
    arch = Architecture()
    arch.add(NeuralField("perception.priority", sizes=(5,)))
    with pytest.raises(UnknownElementError, match="perception.priority"):
        arch["perception.priorty"]


def test_negative_tau_is_refused_at_construction_and_before_a_run():
    with pytest.raises(ParameterError, match="tau must be > 0"):
        NeuralField("f", tau=-1.0)
    arch = Architecture()
    field = arch.add(NeuralField("f", sizes=(3,)))
    field.tau = -5.0
    with pytest.raises(ParameterError, match="field 'f'"):
        arch.run(steps=1)
    assert arch.time == 0.0


@pytest.mark.parametrize("method", ["dense", "separable", "fft", "direct"])
@pytest.mark.parametrize("border", ["zero", "cyclic"])
def test_kernel_wider_than_the_field_acts_as_in_cedar(method, border):
    """cedar's default 10x10 field has a 15-wide kernel: a zero border crops the full
    convolution, a cyclic border wraps the kernel around as often as it needs (OpenCV's
    BORDER_WRAP)."""
    from intentio.dft.convolution import ConvolutionOperator

    shape = (10,) if method == "dense" else (10, 7)
    kernel = GaussKernel(1.0, sigmas=(3.0,) * len(shape))
    rng = np.random.default_rng(3)
    x = rng.random(shape)
    dense, anchors = kernel.dense(), kernel.anchors()
    expected = np.zeros(shape)
    for index in np.ndindex(shape):  # y[i] = sum_r K[r] x[i - (r - anchor)], by hand
        for r in np.ndindex(dense.shape):
            j = [i - (rr - a) for i, rr, a in zip(index, r, anchors)]
            if border == "cyclic":
                j = [jj % n for jj, n in zip(j, shape)]
            elif any(jj < 0 or jj >= n for jj, n in zip(j, shape)):
                continue
            expected[index] += dense[r] * x[tuple(j)]
    op = ConvolutionOperator(shape, [kernel], (border,) * len(shape), method)
    out = np.empty((1, *shape))
    op.apply(x[None], out)
    np.testing.assert_allclose(out[0], expected, atol=1e-12)


def test_cedar_default_field_runs():
    arch = Architecture()
    arch.add(NeuralField("default", sizes=(10, 10), lateral_kernels=[GaussKernel(1.0, (3, 3))]))
    arch.run(steps=5)
    assert np.all(np.isfinite(arch["default"].activation))


def test_unconnected_source_warns():
    arch = Architecture()
    arch.add(NeuralField("f", sizes=(3,)))
    arch.add(Boost("lonely"))
    with pytest.warns(UnconnectedSourceWarning, match="lonely"):
        arch.run(steps=1)


def test_duplicates_and_connections_into_sources_are_refused():
    arch = Architecture()
    arch.add(NeuralField("f"))
    src = arch.add(ExternalInput("x"))
    with pytest.raises(DuplicateElementError):
        arch.add(NeuralField("f"))
    with pytest.raises(WiringError, match="takes no input"):
        arch.connect("f", src)


def test_run_needs_a_whole_number_of_steps():
    arch = Architecture(dt=2.0)
    arch.add(NeuralField("f"))
    with pytest.raises(ParameterError, match="multiple of dt"):
        arch.run(duration=3.0)
    with pytest.raises(ParameterError, match="exactly one"):
        arch.run()


def test_external_input_rejects_wrong_shape():
    ext = ExternalInput("cam", sizes=(4, 3))
    with pytest.raises(ParameterError, match=r"\(4, 3\)"):
        ext.value = np.zeros((3, 4))


def test_no_warnings_in_a_clean_architecture():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        demo_architecture(0).run(steps=5)
