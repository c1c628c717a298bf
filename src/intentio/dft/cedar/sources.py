"""Readers and writers of cedar's constant sources beyond GaussInput and Boost (rows of the
step table)."""

from __future__ import annotations

import numpy as np

from ..templates import BoxInput, ConstantInput, SpatialTemplate, UniformInput
from .format import CedarFormatError, Step
from .values import _list, _number, _numbers, _s, _sizes


def read_box_input(step: Step, path: str) -> BoxInput:
    """cedar.processing.sources.BoxInput."""
    where = f"{path}: step '{step.name}'"
    p = step.params
    return BoxInput(
        step.name,
        sizes=_sizes(step, path),
        amplitude=_number(step, "amplitude", 1, path),
        widths=[int(v) for v in _numbers(p.get("widths", ["10"]), f"{where} 'widths'")],
        left=[int(v) for v in _numbers(p.get("left bounds", ["0"]), f"{where} 'left bounds'")],
        reference=_number(step, "reference level", 0, path),
    )


def write_box_input(e: BoxInput) -> dict:
    return {
        "name": e.name,
        "amplitude": _s(e.amplitude),
        "reference level": _s(e.reference),
        "dimensionality": str(len(e.sizes)),
        "widths": _list(e.widths),
        "left bounds": _list(e.left),
        "sizes": _list(e.sizes),
    }


def read_const_matrix(step: Step, path: str) -> UniformInput:
    """cedar.processing.sources.ConstMatrix: ``value`` over ``sizes`` (rows, columns)."""
    sizes = _sizes(step, path) if "sizes" in step.params else (50, 50)
    return UniformInput(step.name, sizes, _number(step, "value", 1, path))


def write_const_matrix(e: UniformInput) -> dict:
    return {"name": e.name, "sizes": _list(e.sizes), "value": _s(e.value)}


def read_const_vector(step: Step, path: str) -> ConstantInput:
    """cedar.processing.ConstVector: its ``entries`` (missing ones are 0) as a vector of
    ``number of vector entries``."""
    where = f"{path}: step '{step.name}'"
    count = int(_number(step, "number of vector entries", 1, path))
    entries = _numbers(step.params.get("entries", ["0"]), f"{where} 'entries'")
    if len(entries) > count:
        raise CedarFormatError(f"{where}: {len(entries)} entries for a vector of {count}")
    values = np.zeros(count)
    values[: len(entries)] = entries
    return ConstantInput(step.name, values)


def write_const_vector(e: ConstantInput) -> dict:
    values = np.array(e.values).reshape(e.sizes)
    if values.ndim == 1:
        return {
            "name": e.name,
            "number of vector entries": str(values.size),
            "entries": _list(values),
        }
    raise CedarFormatError(
        f"ConstantInput '{e.name}': only vectors are written (as cedar's ConstVector)"
    )


def read_spatial_template(step: Step, path: str) -> SpatialTemplate:
    """cedar.processing.sources.SpatialTemplate."""
    return SpatialTemplate(
        step.name,
        size_x=int(_number(step, "size x", 50, path)),
        size_y=int(_number(step, "size y", 50, path)),
        mu_th=_number(step, "mu th", 0, path),
        sigma_th=_number(step, "sigma th hor", 0.25, path),
        mu_r=_number(step, "mu r", 15, path),
        sigma_r=_number(step, "sigma r", 100, path),
    )


def write_spatial_template(e: SpatialTemplate) -> dict:
    return {
        "name": e.name,
        "size x": str(e.size_x),
        "size y": str(e.size_y),
        "mu th": _s(e.mu_th),
        "sigma th hor": _s(e.sigma_th),
        "mu r": _s(e.mu_r),
        "sigma r": _s(e.sigma_r),
    }
