"""Readers and writers of cedar's processing steps that become processing elements (rows of
the step table): non-linear steps and multi-operand ones."""

from __future__ import annotations

from ..operations import Product
from .format import Step


def multiply_needs_element(ctx, step: Step) -> bool:
    """A ComponentMultiply with more than one processed operand cannot ride on one path."""
    return ctx.multiply_carrier(step.name, ctx.operands(step.name, None)) is None


def read_product(step: Step, path: str) -> Product:
    """cedar's ComponentMultiply as an element (see :func:`multiply_needs_element`)."""
    return Product(step.name)


def write_product(e: Product) -> dict:
    return {"name": e.name}
