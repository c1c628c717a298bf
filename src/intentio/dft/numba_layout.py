"""How the numba backend lays an architecture out: which lateral interactions and convolution
couplings its interpreter runs (the rest stay numpy code between interpreter calls), the stacks
of fields of the reference stepper, and where each field's noise sits in a step's noise row."""

from __future__ import annotations

import math
from collections import defaultdict

import numpy as np

from .convolution import ConvolutionOperator, normalise_borders
from .couplings import Convolution, StaticGain
from .field import NeuralField
from .processing import Processing
from .stepper import _group_key, _is_constant


def stacked_form(operator: ConvolutionOperator, count: int):
    """``(fields, rows, cols, [(left band | None, right band)])`` when a separable operator on
    a stack of ``count`` arrays acts on the last two (or one) dimensions only (every kernel has
    sigma 0 along the leading ones): a stack of 2-D or 1-D convolutions; else None."""
    if operator.method != "separable":
        return None
    shape = operator.shape
    if any(b is not None for bands in operator._bands for b in bands[: len(shape) - 2]):
        return None
    fields = count * int(np.prod(shape[:-2]))
    rows = shape[-2] if len(shape) >= 2 else 1
    bands = [(bands[-2] if len(shape) >= 2 else None, bands[-1]) for bands in operator._bands]
    return fields, rows, shape[-1], bands


def interpreted_convolution(c) -> tuple[ConvolutionOperator, float] | None:
    """(operator, gain) for a connection made of one fixed-kernel :class:`Convolution` and
    gains that the interpreter can run (scalar, dense or stacked separable); else None."""
    first, *rest = c.couplings or (None,)
    if not isinstance(first, Convolution) or not all(isinstance(g, StaticGain) for g in rest):
        return None
    if c.slot != "input" or isinstance(c.target, Processing) or c.target.shape != c.source.shape:
        return None
    if _is_constant(c):  # summed once into the constant inputs
        return None
    shape = tuple(c.source.shape)
    if not shape:
        return None
    borders = normalise_borders(first.border, len(shape), "Convolution")
    operator = ConvolutionOperator(shape, first.kernels, borders, first.method,
                                   owner="Convolution coupling")  # fmt: skip
    if operator.method not in ("scalar", "dense") and stacked_form(operator, 1) is None:
        return None
    return operator, math.prod(g.gain for g in rest)


def lateral_operator(field: NeuralField) -> ConvolutionOperator | None:
    """The operator of a field's lateral interaction (None without one)."""
    if not (field.sizes and field.lateral_kernels):
        return None
    return ConvolutionOperator(
        field.sizes,
        field.lateral_kernels,
        field.borders(),
        field.convolution,
        owner=f"field '{field.name}'",
    )


def runs_in_numpy(operator: ConvolutionOperator | None) -> bool:
    """True for a lateral interaction the interpreter does not run: FFT-sized ones and fully
    3-D ones stay numpy code between interpreter calls (scalar, dense and separable ones that
    act on at most two dimensions, stacks of 2-D or 1-D convolutions, run in it with BLAS)."""
    return operator is not None and not (
        operator.method in ("scalar", "dense") or stacked_form(operator, 1) is not None
    )


def reference_groups(fields: list[NeuralField]) -> list[list[NeuralField]]:
    """The stacks of fields of the reference stepper (same shape, sigmoid type, kernels...)."""
    by_key: dict[tuple, list[NeuralField]] = defaultdict(list)
    for f in fields:
        by_key[_group_key(f)].append(f)
    return list(by_key.values())


def noise_layout(groups: list[list[NeuralField]]) -> tuple[dict[str, int], int]:
    """Where each noisy field's samples sit in a step's noise row, and the row's length: stack
    after stack of :func:`reference_groups`, as the reference stepper draws them, so both
    backends read the same samples."""
    offsets, column = {}, 0
    for group in groups:
        if group[0].input_noise_gain > 0:
            for f in group:
                offsets[f.name] = column
                column += int(np.prod(f.sizes))
    return offsets, column
