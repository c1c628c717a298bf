"""The Resize coupling (cedar's Resize): separable linear / area resampling."""

from __future__ import annotations

import numpy as np
import pytest

from intentio.dft import Architecture, ExternalInput, NeuralField, Resize, ShapeMismatchError
from intentio.dft.couplings import resize_matrix
from intentio.dft.errors import ParameterError


def arrives(value: np.ndarray, target_shape, coupling) -> np.ndarray:
    arch = Architecture(dt=1.0)
    src = arch.add(ExternalInput("src", sizes=value.shape))
    tgt = arch.add(
        NeuralField("tgt", sizes=target_shape, tau=1.0, resting_level=0.0, input_noise_gain=0.0)
    )
    arch.connect(src, tgt, coupling)
    src.value = value
    arch.run(steps=1)
    return tgt.activation.copy()


def test_area_resize_averages_blocks_and_keeps_the_mean():
    x = np.random.default_rng(1).standard_normal((6, 4, 3))
    got = arrives(x, (3, 2, 3), Resize((3, 2, 3), "area"))
    expected = x.reshape(3, 2, 2, 2, 3).mean(axis=(1, 3))
    np.testing.assert_allclose(got, expected, atol=1e-12)


def test_linear_resize_interpolates_between_sample_centres():
    ramp = np.arange(10.0)
    got = arrives(np.outer(ramp, np.ones(4)), (25, 4), Resize((25, 4), "linear"))
    centres = np.clip((np.arange(25) + 0.5) * 10 / 25 - 0.5, 0, 9)  # borders replicated
    np.testing.assert_allclose(got[:, 0], centres, atol=1e-12)


def test_area_rows_sum_to_one_for_fractional_scales():
    matrix = resize_matrix(50, 20, "area")
    np.testing.assert_allclose(matrix.sum(axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(matrix.sum(axis=0), 20 / 50, atol=1e-12)


def test_bad_resize_arguments_are_named():
    with pytest.raises(ParameterError, match="interpolation"):
        Resize((3,), "cubic")
    with pytest.raises(ShapeMismatchError, match="one size per input dimension"):
        Resize((3, 3)).output_shape((4,))
