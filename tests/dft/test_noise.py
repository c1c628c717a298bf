"""The normal stream: the same numbers from numba and numpy, block by block, and the right
distribution (moments, Kolmogorov-Smirnov, Anderson-Darling, tails, independence)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from intentio.dft import Architecture, NeuralField
from intentio.dft.noise import TAIL, NormalStream
from intentio.dft.numba_stepper import numba_available

N = 1_000_000


@pytest.fixture(scope="module")
def samples() -> np.ndarray:
    return NormalStream(12345).fill(np.empty(N))


def test_numpy_and_numba_give_the_same_stream_in_any_blocks():
    if not numba_available():
        pytest.skip("numba is not installed")
    whole = NormalStream(7).fill(np.empty(300_000))
    by_numpy = NormalStream(7, use_numba=False).fill(np.empty(300_000))
    np.testing.assert_array_equal(whole, by_numpy)
    stream, parts, rng = NormalStream(7, use_numba=False), [], np.random.default_rng(0)
    while sum(p.size for p in parts) < 300_000:
        parts.append(
            stream.fill(
                np.empty(min(int(rng.integers(1, 5000)), 300_000 - sum(p.size for p in parts)))
            )
        )
    np.testing.assert_array_equal(np.concatenate(parts), whole)


def test_seeded_and_reproducible():
    a, b = NormalStream(3), NormalStream(3)
    first = a.fill(np.empty(1000)).copy()
    np.testing.assert_array_equal(first, b.fill(np.empty(1000)))
    a.reset()
    np.testing.assert_array_equal(first, a.fill(np.empty(1000)))
    other = NormalStream(4).fill(np.empty(1000))
    assert abs(np.corrcoef(first, other)[0, 1]) < 0.15


def test_moments(samples):
    se = 1 / math.sqrt(N)
    assert abs(samples.mean()) < 5 * se
    assert abs(samples.var() - 1) < 5 * math.sqrt(2) * se
    assert abs(stats.skew(samples)) < 5 * math.sqrt(6) * se
    assert abs(stats.kurtosis(samples)) < 5 * math.sqrt(24) * se


def test_kolmogorov_smirnov_and_anderson_darling(samples):
    assert stats.kstest(samples, "norm").pvalue > 0.01
    try:  # scipy >= 1.17 gives a p-value
        assert stats.anderson(samples[:200_000], "norm", method="interpolate").pvalue > 0.01
    except TypeError:
        ad = stats.anderson(samples[:200_000], "norm")
        assert ad.statistic < ad.critical_values[list(ad.significance_level).index(1.0)]


def test_tails_have_the_normal_weight(samples):
    """The ziggurat's base layer hands |x| > 3.654 to an exact tail method; beyond 4.5 the
    weight is 6.8e-6."""
    for bound in (2.0, TAIL, 4.5):
        expected = N * 2 * stats.norm.sf(bound)
        count = int(np.sum(np.abs(samples) > bound))
        assert abs(count - expected) < 5 * math.sqrt(expected) + 1, (bound, count, expected)
    assert np.abs(samples).max() > 4.0


def test_successive_samples_are_independent(samples):
    for lag in (1, 2, 3, 100):
        r = np.corrcoef(samples[:-lag], samples[lag:])[0, 1]
        assert abs(r) < 5 / math.sqrt(N), lag
    # pairs fill the plane as two independent normals do: chi-square over 8 x 8 quantile bins
    edges = stats.norm.ppf(np.linspace(0, 1, 9))
    pairs = samples[: (N // 2) * 2].reshape(-1, 2)
    counts, _, _ = np.histogram2d(pairs[:, 0], pairs[:, 1], bins=[edges, edges])
    assert stats.chisquare(counts.ravel()).pvalue > 0.001


def test_noise_of_fields_and_steps_is_independent():
    """Drive two noisy fields with no dynamics to speak of: increments are uncorrelated across
    fields, across positions and across steps, with cedar's scale sqrt(dt)/tau * q."""
    arch = Architecture(dt=1.0, seed=5)
    fields = [
        arch.add(NeuralField(name, sizes=(200,), tau=1e9, resting_level=0.0, input_noise_gain=1e9))
        for name in ("a", "b")
    ]
    rows = []
    for _ in range(400):
        before = [f.activation.copy() for f in fields]
        arch.run(steps=1)
        rows.append(np.concatenate([f.activation - b for f, b in zip(fields, before)]))
    increments = np.array(rows)  # steps x (2 * 200)
    assert abs(increments.std() - 1.0) < 0.01
    a, b = increments[:, :200].ravel(), increments[:, 200:].ravel()
    assert abs(np.corrcoef(a, b)[0, 1]) < 5 / math.sqrt(a.size)
    assert abs(np.corrcoef(increments[:-1].ravel(), increments[1:].ravel())[0, 1]) < 0.01
    assert abs(np.corrcoef(increments[:, :-1].ravel(), increments[:, 1:].ravel())[0, 1]) < 0.01


def test_drawing_ahead_and_in_halves_gives_the_stream_in_order():
    """``fill_ahead`` (a worker thread) and a large ``fill`` (half of it on a worker) give
    the samples that one draw in turn gives, and later draws follow them."""
    if not numba_available():
        pytest.skip("numba is not installed")
    whole = NormalStream(11, use_numba=False).fill(np.empty(400_000))
    stream = NormalStream(11)
    first = np.empty(1_000)
    wait = stream.fill_ahead(first)
    assert stream.position == 1_000  # moved on at once: the next draw follows
    large = stream.fill(np.empty(300_000))  # >= SPLIT_FILL: two halves, two threads
    wait()
    rest = stream.fill(np.empty(99_000))
    np.testing.assert_array_equal(np.concatenate([first, large, rest]), whole)


@pytest.mark.parametrize("use_numba", [True, False])
def test_columns_drawn_apart_are_the_columns_of_the_whole_block(use_numba):
    """Threads that each draw their own columns of a block of noise rows together draw the
    block one fill gives, and the stream does not move."""
    if use_numba and not numba_available():
        pytest.skip("numba is not installed")
    whole = NormalStream(4, use_numba=use_numba)
    whole.position = 1_000
    expected = whole.fill(np.empty((5, 37)))
    apart, out = NormalStream(4, use_numba=use_numba), np.full((5, 37), np.nan)
    apart.fill_columns(1_000, out, np.array([[0, 10], [20, 5]]))
    assert np.isnan(out[:, 10:20]).all() and np.isnan(out[:, 25:]).all()
    apart.fill_columns(1_000, out, np.array([[10, 10], [25, 12]]))
    np.testing.assert_array_equal(out, expected)
    assert apart.position == 0


def _draw_in_child(queue) -> None:
    queue.put(NormalStream(11).fill(np.empty(200_000))[-5:])


def test_a_forked_child_draws_on_a_helper_of_its_own():
    """The parent's helper thread does not survive a fork; a child's large fill (half on the
    helper) must not wait for it for ever."""
    if not numba_available():
        pytest.skip("numba is not installed")
    import multiprocessing

    NormalStream(11).fill(np.empty(200_000))  # the parent's helper is running
    context = multiprocessing.get_context("fork")
    queue = context.Queue()
    child = context.Process(target=_draw_in_child, args=(queue,))
    child.start()
    tail = queue.get(timeout=120)
    child.join(timeout=60)
    assert child.exitcode == 0
    np.testing.assert_array_equal(
        tail, NormalStream(11, use_numba=False).fill(np.empty(200_000))[-5:]
    )
