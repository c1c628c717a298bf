"""Separable convolution with sigma-0 dimensions (a stack of 1-D fields) equals the reference."""

from __future__ import annotations

import numpy as np

from intentio.dft import GaussKernel
from intentio.dft.convolution import ConvolutionOperator


def test_sigma_zero_dimensions_are_skipped_and_the_result_unchanged():
    shape = (6, 5, 16)
    kernels = [GaussKernel(15.0, sigmas=(0.0, 0.0, 0.7)), GaussKernel(-3.0, sigmas=(0.0, 1.0, 2))]
    borders = ("zero", "zero", "cyclic")
    stack = np.random.default_rng(2).standard_normal((2, *shape))
    fast = ConvolutionOperator(shape, kernels, borders, "separable")
    reference = ConvolutionOperator(shape, kernels, borders, "direct")
    assert fast._bands[0][0] is None and fast._bands[0][1] is None  # no identity matmuls
    got, expected = np.empty_like(stack), np.empty_like(stack)
    fast.apply(stack, got)
    reference.apply(stack, expected)
    np.testing.assert_allclose(got, expected, atol=1e-12)
