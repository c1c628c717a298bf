"""Couplings against expectations written directly in numpy."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.signal

from intentio.dft import (
    Architecture,
    ComponentMultiply,
    Convolution,
    ExternalInput,
    FieldConvolution,
    Flip,
    GaussKernel,
    NeuralField,
    Projection,
    StaticGain,
    WeightMatrix,
)
from intentio.dft.couplings import DROPPED

RNG = np.random.default_rng(5)


def transmitted(source_shape, target_shape, *couplings, extra=()):
    """What arrives at a target (its input sum) for a random source value."""
    arch = Architecture(dt=1.0)
    src = arch.add(ExternalInput("src", sizes=source_shape))
    for name, shape, value in extra:
        e = arch.add(ExternalInput(name, sizes=shape))
        e.value = value
    # tau = dt and h = 0, no noise: after one step u equals the input exactly
    tgt = arch.add(
        NeuralField("tgt", sizes=target_shape, tau=1.0, resting_level=0.0, input_noise_gain=0.0)
    )
    arch.connect(src, tgt, *couplings)
    value = RNG.standard_normal(source_shape)
    src.value = value
    arch.run(steps=1)
    return value, tgt.activation.copy()


@pytest.mark.parametrize(
    "compression,reduce", [("sum", np.sum), ("max", np.max), ("mean", np.mean), ("min", np.min)]
)
def test_projection_contracts(compression, reduce):
    x, got = transmitted((6, 5, 4), (4, 6), Projection((1, None, 0), (4, 6), compression))
    np.testing.assert_allclose(got, reduce(x, axis=1).T, atol=1e-14)
    x, got = transmitted((7, 3), (), Projection((DROPPED, DROPPED), (), compression))
    np.testing.assert_allclose(got, reduce(x), atol=1e-14)


def test_projection_expands_by_repetition():
    x, got = transmitted((5,), (3, 5, 2), Projection((1,), (3, 5, 2)))
    np.testing.assert_allclose(got, np.broadcast_to(x[None, :, None], (3, 5, 2)), atol=0)
    x, got = transmitted((), (4, 4), Projection((), (4, 4)))
    np.testing.assert_allclose(got, np.full((4, 4), x), atol=0)


def test_static_gain_flip_and_chain():
    x, got = transmitted((4, 6), (4, 6), Flip((False, True)), StaticGain(-2.5))
    np.testing.assert_allclose(got, -2.5 * x[:, ::-1], atol=1e-14)


def test_weight_matrix():
    matrix = RNG.standard_normal((6, 12))
    x, got = transmitted((3, 4), (2, 3), WeightMatrix(matrix, output_sizes=(2, 3)))
    np.testing.assert_allclose(got, (matrix @ x.ravel()).reshape(2, 3), atol=1e-13)


def test_fixed_convolution_matches_direct_sum():
    kernel = GaussKernel(2.0, sigmas=(1.5,))
    x, got = transmitted((30,), (30,), Convolution(kernel, border="cyclic"))
    weights, (anchor,) = kernel.dense(), kernel.anchors()
    expected = sum(w * np.roll(x, r - anchor) for r, w in enumerate(weights))
    np.testing.assert_allclose(got, expected, atol=1e-12)


def test_field_convolution_with_another_elements_output():
    k = RNG.standard_normal((5, 4))

    def full_convolution(x, kernel):
        full = np.zeros((13, 11))
        for i in range(5):
            for j in range(4):
                full[i : i + 9, j : j + 8] += kernel[i, j] * x
        return full

    x, got = transmitted(
        (9, 8), (13, 11), FieldConvolution("k", mode="full"), extra=[("k", (5, 4), k)]
    )
    np.testing.assert_allclose(got, full_convolution(x, k), atol=1e-12)
    x, got = transmitted(
        (9, 8), (9, 8), FieldConvolution("k", mode="same"), extra=[("k", (5, 4), k)]
    )
    np.testing.assert_allclose(got, full_convolution(x, k)[2:11, 2:10], atol=1e-12)
    x, got = transmitted(
        (9, 8), (13, 11), FieldConvolution("k", mode="full", flip=True), extra=[("k", (5, 4), k)]
    )
    np.testing.assert_allclose(got, full_convolution(x, k[::-1, ::-1]), atol=1e-12)


def test_field_convolution_same_with_a_kernel_wider_than_the_input():
    """'same' pads only as far as the crop needs (a coordinate transform's template is wider
    than the table field); odd and even kernels, flipped or not."""
    for kshape, flip in (((11, 13), False), ((12, 10), True)):
        k = RNG.standard_normal(kshape)
        x, got = transmitted(
            (9, 7), (9, 7), FieldConvolution("k", flip=flip), extra=[("k", kshape, k)]
        )
        kernel = k[::-1, ::-1] if flip else k
        a0, a1 = kshape[0] // 2, kshape[1] // 2
        expected = scipy.signal.convolve(x, kernel, mode="full")[a0 : a0 + 9, a1 : a1 + 7]
        np.testing.assert_allclose(got, expected, atol=1e-12)


def test_field_convolution_cyclic_same():
    k = RNG.standard_normal(5)
    x, got = transmitted(
        (12,), (12,), FieldConvolution("k", border="cyclic"), extra=[("k", (5,), k)]
    )
    expected = sum(w * np.roll(x, r - 2) for r, w in enumerate(k))
    np.testing.assert_allclose(got, expected, atol=1e-12)


def test_component_multiply():
    other = RNG.standard_normal((3, 5))
    x, got = transmitted(
        (3, 5), (3, 5), ComponentMultiply("other"), extra=[("other", (3, 5), other)]
    )
    np.testing.assert_allclose(got, x * other, atol=1e-14)


def test_node_input_is_added_everywhere():
    x, got = transmitted((), (4,))
    np.testing.assert_allclose(got, np.full(4, x))
