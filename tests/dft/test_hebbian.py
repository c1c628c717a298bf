"""cedar's HebbianConnection against closed forms of its weight update.

The learnt read-out goes into a field ``out`` with ``tau = dt = 1 ms`` and resting level 0, so
after each step ``out`` holds exactly the read-out of that step (weights updated first)."""

from __future__ import annotations

import numpy as np
import pytest
from cedar_files import cedar_file, field

from intentio.dft import CedarFormatError, ParameterError, load_cedar, save_cedar
from intentio.dft.learning import HebbianConnection, cedar_gauss_matrix

HEBB = "cedar.dynamics.HebbianConnection"
GAUSS = "cedar.processing.sources.GaussInput"
BOOST = "cedar.processing.sources.Boost"
LINEAR = {"type": "cedar.aux.math.LinearTransferFunction", "factor": "1", "offset": "0"}


def gauss(name, sizes, amplitude, centers, sigmas):
    return GAUSS, {
        "name": name,
        "dimensionality": str(len(sizes)),
        "sizes": [str(s) for s in sizes],
        "amplitude": repr(amplitude),
        "centers": [str(c) for c in centers],
        "sigma": [repr(s) for s in sigmas],
    }


def boost(name, strength=1.0, active=True):
    return BOOST, {"name": name, "strength": repr(strength), "active": str(active).lower()}


def hebb(source=(), target=(10,), **params):
    step = {
        "name": "X",
        "source dimension": str(len(source)),
        "source sizes": [str(s) for s in source] or "",
        "target dimension": str(len(target)),
        "target sizes": [str(s) for s in target] or "",
    }
    step.update(params)
    return HEBB, step


def out(sizes):
    return field("out", sizes=sizes, **{"time scale": "1", "resting level": "0"})


def profile(n, amplitude, center, sigma):
    x = np.arange(n, dtype=float)
    return amplitude * np.exp(-((x - center) ** 2) / (2 * sigma**2))


WIRING = [
    ("t.Gauss input", "X.target field"),
    ("s.boost", "X.source node"),
    ("r.boost", "X.reward signal"),
    ("X.learned output", "out.input"),
]
OUTSTAR = dict(
    **{"manual weights": "true", "weight centers": ["5"], "weight sigmas": ["2"]},
    **{"weight amplitude": "1", "learning rate": "0.1"},
)


def outstar(tmp_path, reward=1.0, dt=None, **params):
    steps = [
        gauss("t", (10,), 0.8, (3,), (2.0,)),
        boost("s"),
        boost("r", reward),
        hebb(**{**OUTSTAR, **params}),
        out((10,)),
    ]
    return load_cedar(cedar_file(tmp_path, steps, WIRING), dt=dt)


H = profile(10, 0.8, 3, 2.0)
W0 = profile(10, 1.0, 5, 2.0)  # centre 5 of 10: cedar's cyclic Gauss does not wrap here


def test_outstar_weights_relax_to_the_target_per_step(tmp_path):
    arch = outstar(tmp_path)
    arch.run(steps=7)
    expected = H + (W0 - H) * 0.9**7  # dW = 0.1 * f(1) * g(1) * (h - W), seven times
    np.testing.assert_allclose(arch["X"].weights, expected, rtol=1e-12)
    np.testing.assert_allclose(arch["out"].activation, expected, rtol=1e-12)  # W * f(s)


def test_time_scale_makes_the_rate_per_ms_and_decay_scales_by_the_target(tmp_path):
    arch = outstar(tmp_path, **{"time scale": "4"}, dt=0.5)
    arch.run(steps=6)
    np.testing.assert_allclose(arch["X"].weights, H + (W0 - H) * (1 - 0.1 * 0.5 / 4) ** 6)
    arch = outstar(tmp_path, **{"time scale": "4", "time scale decay": "20"})
    arch.run(steps=6)
    k = H / 4 + (1 - H) / 20  # dt/tau h + dt/tau_decay (1 - h)
    np.testing.assert_allclose(arch["X"].weights, H + (W0 - H) * (1 - 0.1 * k) ** 6)


def test_no_learning_without_reward_but_the_read_out_goes_on(tmp_path):
    arch = outstar(tmp_path, reward=0.2)  # g = Heaviside(0.2 > 0.5) = 0
    arch.run(steps=5)
    np.testing.assert_array_equal(arch["X"].weights, W0)
    np.testing.assert_allclose(arch["out"].activation, W0)
    steps = [gauss("t", (10,), 0.8, (3,), (2.0,)), boost("s"), hebb(**OUTSTAR), out((10,))]
    arch = load_cedar(cedar_file(tmp_path, steps, [w for w in WIRING if w[0] != "r.boost"]))
    arch.run(steps=5)  # cedar learns only while all three slots are connected
    np.testing.assert_array_equal(arch["X"].weights, W0)


def test_fixed_reward_duration_stops_learning_until_the_reward_comes_again(tmp_path):
    arch = outstar(tmp_path, **{"fixed reward duration": "true", "reward duration": "5"})
    arch.run(steps=10)  # the clock reads 1..10 ms; cedar learns while it is below 5 ms
    np.testing.assert_allclose(arch["X"].weights, H + (W0 - H) * 0.9**4)
    arch["r"].active = False
    arch.run(steps=1)
    arch["r"].active = True
    arch.run(steps=10)
    np.testing.assert_allclose(arch["X"].weights, H + (W0 - H) * 0.9**8)


def test_instar_learns_the_source_pattern_scaled_by_the_target_node(tmp_path):
    steps = [
        gauss("s", (8,), 0.9, (2,), (1.5,)),
        boost("t", 0.5),
        boost("r"),
        hebb(source=(8,), target=(), **{"learning rate": "0.2", "f (source sigmoid)": LINEAR}),
        out(()),
    ]
    wiring = [
        ("t.boost", "X.target field"),
        ("s.Gauss input", "X.source node"),
        ("r.boost", "X.reward signal"),
        ("X.learned output", "out.input"),
    ]
    arch = load_cedar(cedar_file(tmp_path, steps, wiring), seed=4)
    w0 = arch["X"].weights.copy()  # uniform in [0, 0.001], drawn from the seed
    assert w0.shape == (8,) and np.all((w0 >= 0) & (w0 <= 0.001)) and np.ptp(w0) > 0
    arch.run(steps=9)
    f = profile(8, 0.9, 2, 1.5)
    expected = f + (w0 - f) * (1 - 0.2 * 0.5) ** 9  # dW = 0.2 * h(0.5) * g * (f - W)
    np.testing.assert_allclose(arch["X"].weights, expected)
    assert float(arch["out"].activation) == pytest.approx(np.sum(expected * f), rel=1e-12)


def test_between_two_fields_the_weights_learn_the_outer_product(tmp_path):
    steps = [
        gauss("s", (6,), 1.0, (1,), (1.0,)),
        gauss("t", (5,), 0.7, (3,), (1.0,)),
        boost("r", 0.0),  # the reward only has to be connected in this case
        hebb(source=(6,), target=(5,), **{"learning rate": "0.05", "f (source sigmoid)": LINEAR}),
        out((5,)),
    ]
    wiring = [
        ("t.Gauss input", "X.target field"),
        ("s.Gauss input", "X.source node"),
        ("r.boost", "X.reward signal"),
        ("X.learned output", "out.input"),
    ]
    arch = load_cedar(cedar_file(tmp_path, steps, wiring))
    w0 = arch["X"].weights.copy()
    arch.run(steps=12)
    s, t = profile(6, 1.0, 1, 1.0), profile(5, 0.7, 3, 1.0)
    expected = np.outer(s, t) + (w0 - np.outer(s, t)) * 0.95**12
    np.testing.assert_allclose(arch["X"].weights, expected)
    np.testing.assert_allclose(arch["out"].activation, s @ expected)  # read-out s^T W


def test_bcm_rule_against_a_loop_over_every_weight(tmp_path):
    source, target = (2, 2, 3), (2, 2, 2)
    steps = [
        gauss("s", source, 1.0, (0, 1, 1), (1.0, 1.0, 1.0)),
        gauss("t", target, 0.9, (1, 0, 0), (1.0, 1.0, 1.0)),
        boost("r"),
        hebb(
            source=source,
            target=target,
            **{"learning rule": "BCM Rule", "learning rate": "0.5"},
            **{"f (source sigmoid)": LINEAR, "BCM Parameters": {"tau theta": "10"}},
        ),
        out(target),
    ]
    wiring = [
        ("t.Gauss input", "X.target field"),
        ("s.Gauss input", "X.source node"),
        ("r.boost", "X.reward signal"),
        ("X.learned output", "out.input"),
    ]
    arch = load_cedar(cedar_file(tmp_path, steps, wiring))
    arch.run(steps=4)
    s, h = arch["s"].output, arch["t"].output
    w, theta = np.zeros((2, 2, 3, 2)), np.full(target, 0.5)
    for _ in range(4):  # weights with the old theta, then theta; tau_w = 1 ms = dt
        for x, y, f, d in np.ndindex(w.shape):
            w[x, y, f, d] += (
                0.5 * h[x, y, d] * (h[x, y, d] - theta[x, y, d]) * s[x, y, f] / (theta[x, y, d])
            )
        theta = np.maximum(theta + (h * h - theta) / 10, 0.0)
    np.testing.assert_allclose(arch["X"].weights, w, rtol=1e-12)
    np.testing.assert_allclose(arch["X"].theta, theta, rtol=1e-12)
    readout = np.array(
        [[[s[x, y] @ w[x, y, :, d] for d in range(2)] for y in range(2)] for x in range(2)]
    )
    np.testing.assert_allclose(arch["out"].activation, readout, rtol=1e-12)


def test_learning_in_a_closed_loop_agrees_on_both_backends_and_replays_after_reset(tmp_path):
    steps = [
        gauss("g", (20,), 5.0, (12,), (2.0,)),
        boost("s"),
        boost("r"),
        field("f", sizes=(20,), **{"input noise gain": "0.5", "resting level": "-2"}),
        hebb(target=(20,), **{"learning rate": "0.02", "time scale": "5"}),
    ]
    wiring = [
        ("g.Gauss input", "f.input"),
        ("f.sigmoided activation", "X.target field"),
        ("s.boost", "X.source node"),
        ("r.boost", "X.reward signal"),
        ("X.learned output", "f.input"),
    ]
    path = cedar_file(tmp_path, steps, wiring)
    runs = []
    for backend in ("numpy", "numba"):
        arch = load_cedar(path, seed=7)
        arch.backend = backend
        arch.run(steps=300)
        runs.append((arch["f"].activation.copy(), arch["X"].weights.copy()))
    np.testing.assert_allclose(runs[0][0], runs[1][0], atol=1e-9, rtol=0)
    np.testing.assert_allclose(runs[0][1], runs[1][1], atol=1e-9, rtol=0)
    assert runs[0][1][12] > 0.5 > runs[0][1][2]  # it learnt the peak, not the flanks
    arch.reset()
    arch.run(steps=300)
    np.testing.assert_array_equal(arch["X"].weights, runs[1][1])


def test_round_trip_keeps_every_parameter(tmp_path):
    params = {
        **{"learning rule": "Oja's Rule", "time scale": "3", "time scale decay": "30"},
        **{"learning rate": "0.25", "fixed reward duration": "true", "reward duration": "50"},
        **{"manual weights": "false", "weight init value": "0.1", "weight init noise": "0.2"},
        "g (reward sigmoid)": {
            "type": "cedar.aux.math.AbsSigmoid",
            "beta": "10",
            "threshold": "0.2",
        },
        "h (target sigmoid)": LINEAR,
        "BCM Parameters": {"tau weights": "2", "tau theta": "500", "min theta value": "0.1"},
    }
    steps = [
        gauss("t", (10,), 0.8, (3,), (2.0,)),
        boost("s"),
        boost("r"),
        hebb(**params),
        out((10,)),
    ]
    first = load_cedar(cedar_file(tmp_path, steps, WIRING), seed=2)
    second = load_cedar(save_cedar(first, tmp_path / "again.json"), seed=2)
    assert first["X"].describe() == second["X"].describe()
    assert first["X"].reward_duration == 50 and first["X"].tau_theta == 500
    np.testing.assert_array_equal(first["X"].weights, second["X"].weights)
    assert np.all((first["X"].weights >= 0.1) & (first["X"].weights <= 0.2))
    first.run(steps=20)
    second.run(steps=20)
    np.testing.assert_array_equal(first["out"].activation, second["out"].activation)
    other = load_cedar(cedar_file(tmp_path, steps, WIRING), seed=3)
    assert not np.array_equal(other["X"].weights, second["X"].weights)


def test_cyclic_manual_weights_wrap_as_cedar_computes_them():
    wrapped = cedar_gauss_matrix((10,), 2.0, (8,), (1.5,))
    distance = np.array([2, 3, 4, 5, 4, 3, 2, 1, 0, 1])  # rows below 8 - 10/2 = 3 wrap
    np.testing.assert_allclose(wrapped, 2.0 * np.exp(-(distance**2) / (2 * 1.5**2)))


def test_sizes_that_do_not_match_the_connected_field_are_named(tmp_path):
    steps = [
        gauss("t", (12,), 0.8, (3,), (2.0,)),
        boost("s"),
        boost("r"),
        hebb(**OUTSTAR),
        out((10,)),
    ]
    with pytest.raises(CedarFormatError, match=r"HebbianConnection 'X'.*target field.*\(12,\)"):
        load_cedar(cedar_file(tmp_path, steps, WIRING))
    with pytest.raises(ParameterError, match="Oja's rule connects a node to a field of up to 2-D"):
        HebbianConnection("bad", source_sizes=(5,), target_sizes=(5, 5))


CAREN_INSTANCE = {  # "Hebbian Connection 7" of Sehrispk/webots_templates' CAREN architecture
    **{"learning rule": "Oja's Rule", "time scale": "1", "time scale decay": "0"},
    **{"learning rate": "0.01", "fixed reward duration": "false", "reward duration": "200"},
    **{"manual weights": "true", "weight centers": ["4"], "weight sigmas": ["0.01"]},
    **{"weight amplitude": "1", "weight init value": "0", "weight init noise": "0.001"},
    "f (source sigmoid)": {"type": "cedar.aux.math.HeavisideSigmoid", "threshold": "0.5"},
    "g (reward sigmoid)": {"type": "cedar.aux.math.HeavisideSigmoid", "threshold": "0.5"},
    "h (target sigmoid)": LINEAR,
}


def test_a_real_instance_projects_its_node_onto_one_colour_until_it_learns(tmp_path):
    steps = [
        gauss("t", (10,), 1.0, (7,), (1.0,)),
        boost("s"),
        boost("r", active=False),
        hebb(**CAREN_INSTANCE),
        out((10,)),
    ]
    arch = load_cedar(cedar_file(tmp_path, steps, WIRING))
    arch.run(steps=3)  # no reward yet: the node lights sample 4 (sigma 0.01 ~ one sample)
    np.testing.assert_allclose(arch["out"].activation, np.eye(10)[4], atol=1e-300)
    arch["r"].active = True
    arch.run(steps=50)  # then W -> h(t) with dt/tau * rate = 0.01 per ms
    h = profile(10, 1.0, 7, 1.0)
    np.testing.assert_allclose(arch["X"].weights, h + (np.eye(10)[4] - h) * 0.99**50)


def test_hebbian_connection_is_exported_from_intentio_dft():
    """Built from intentio.dft's own names (no cedar file), the outstar learns as above."""
    import intentio.dft as dft
    from intentio.dft import HebbianConnection as Exported

    assert Exported is HebbianConnection and "HebbianConnection" in dft.__all__
    arch = dft.Architecture(dt=1.0, seed=0)
    arch.add(dft.GaussInput("t", sizes=(10,), amplitude=0.8, centers=(3,), sigmas=(2.0,)))
    arch.add(dft.Boost("s"))
    arch.add(dft.Boost("r"))
    learner = arch.add(
        Exported(
            "X",
            target_sizes=(10,),
            learning_rate=0.1,
            manual_weights=True,
            weight_amplitude=1.0,
            weight_centers=(5,),
            weight_sigmas=(2,),
        )
    )
    for source, slot in (("t", "target field"), ("s", "source node"), ("r", "reward signal")):
        arch.connect(source, learner, slot=slot)
    arch.run(steps=7)
    np.testing.assert_allclose(learner.weights, H + (W0 - H) * 0.9**7, rtol=1e-12)
