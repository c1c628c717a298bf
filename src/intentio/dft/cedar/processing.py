"""Readers and writers of cedar's processing steps that become processing elements (rows of
the step table): non-linear steps and multi-operand ones."""

from __future__ import annotations

from ..operations import (
    AddConstant,
    Clamp,
    IterativeBoost,
    KernelConvolution,
    Norm,
    Normalization,
    Product,
    ScalarDivision,
    TransferFunction,
)
from ..sigmoids import AbsSigmoid
from ..space_codes import RateMatrixToSpaceCode, RateToSpaceCode, SpaceToRateCode
from .format import CedarFormatError, Step
from .values import (
    _border,
    _convolution_json,
    _flag,
    _list,
    _number,
    _numbers,
    _s,
    _sigmoid,
    _sigmoid_json,
    _sizes,
)


def convolution_needs_element(ctx, step: Step) -> bool:
    """A Convolution whose kernel comes through other steps (or is the sum of several
    connections, as files written before the kernel's Sum step have it) convolves two
    signals."""
    kernels = ctx.operands(step.name, "kernel")
    return len(kernels) > 1 or (bool(kernels) and not ctx.is_element_output(*kernels[0]))


def read_kernel_convolution(step: Step, path: str) -> KernelConvolution:
    """cedar's Convolution as an element (see :func:`convolution_needs_element`)."""
    where = f"{path}: step '{step.name}'"
    options = step.params.get("convolution")
    if options is not None and options.get("mode", "Same") != "Same":
        raise CedarFormatError(f"{where}: a processed kernel needs the 'Same' mode")
    return KernelConvolution(step.name, _border(options, where))


def write_kernel_convolution(e: KernelConvolution) -> dict:
    return {"name": e.name, "kernels": "", "convolution": _convolution_json(e.border)}


def multiply_needs_element(ctx, step: Step) -> bool:
    """A ComponentMultiply with more than one processed operand cannot ride on one path."""
    return ctx.multiply_carrier(step.name, ctx.operands(step.name, None)) is None


def read_product(step: Step, path: str, operands: int = 0) -> Product:
    """cedar's ComponentMultiply as an element (see :func:`multiply_needs_element`): one slot
    per connection into its ``operands`` (the loader routes each path to the slot of the
    connection it arrives through), so an operand fed by several paths is their sum."""
    return Product(step.name, operands)


def write_product(e: Product) -> dict:
    return {"name": e.name}


def read_transfer_function(step: Step, path: str) -> TransferFunction:
    """cedar.processing.TransferFunction: its "function" (default AbsSigmoid, beta 100)."""
    where = f"{path}: step '{step.name}' 'function'"
    return TransferFunction(
        step.name, _sigmoid(step.params.get("function"), where, AbsSigmoid(beta=100.0))
    )


def write_transfer_function(e: TransferFunction) -> dict:
    return {"name": e.name, "function": _sigmoid_json(e.sigmoid)}


def read_add_constant(step: Step, path: str) -> AddConstant:
    """cedar.processing.steps.AddConstant."""
    return AddConstant(step.name, _number(step, "constant", 0, path))


def write_add_constant(e: AddConstant) -> dict:
    return {"name": e.name, "constant": _s(e.constant)}


def read_clamp(step: Step, path: str) -> Clamp:
    """cedar.processing.steps.Clamp."""
    p = step.params
    return Clamp(
        step.name,
        lower=_number(step, "lower limit", 0, path),
        upper=_number(step, "upper limit", 1, path),
        apply_lower=_flag(p.get("apply lower limit", "true")),
        apply_upper=_flag(p.get("apply upper limit", "true")),
        lower_replacement=(
            _number(step, "lower replacement", 0, path)
            if _flag(p.get("replace lower limit", "false"))
            else None
        ),
        upper_replacement=(
            _number(step, "upper replacement", 1, path)
            if _flag(p.get("replace upper limit", "false"))
            else None
        ),
    )


def write_clamp(e: Clamp) -> dict:
    def flag(v: bool) -> str:
        return "true" if v else "false"

    return {
        "name": e.name,
        "apply lower limit": flag(e.apply_lower),
        "apply upper limit": flag(e.apply_upper),
        "lower limit": _s(e.lower),
        "upper limit": _s(e.upper),
        "replace lower limit": flag(e.lower_replacement is not None),
        "replace upper limit": flag(e.upper_replacement is not None),
        "lower replacement": _s(e.lower_replacement or 0.0),
        "upper replacement": _s(1.0 if e.upper_replacement is None else e.upper_replacement),
    }


def read_norm(step: Step, path: str) -> Norm:
    """cedar.processing.Norm (L2)."""
    return Norm(step.name)


def write_norm(e: Norm) -> dict:
    return {"name": e.name}


def read_normalization(step: Step, path: str) -> Normalization:
    """cedar.processing.Normalization over all dimensions (the per-dimension form of 3-D
    inputs is refused with a message)."""
    where = f"{path}: step '{step.name}'"
    flags = step.params.get("normalized dimensions")
    if isinstance(flags, list) and len(flags) > 1 and not all(_flag(f) for f in flags):
        raise CedarFormatError(
            f"{where}: normalising along some dimensions only is not supported; normalise "
            "along all of them"
        )
    norm = step.params.get("normalization type", "L2Norm")
    try:
        return Normalization(step.name, norm)
    except ValueError as exc:
        raise CedarFormatError(f"{where}: {exc}") from None


def write_normalization(e: Normalization) -> dict:
    return {"name": e.name, "normalization type": e.norm, "normalized dimensions": ["true"]}


def read_scalar_division(step: Step, path: str) -> ScalarDivision:
    """cedar.processing.ScalarDivision."""
    return ScalarDivision(
        step.name,
        _flag(step.params.get("treat division by zero", "true")),
        _number(step, "zero divisor replacement", 1e-6, path),
    )


def write_scalar_division(e: ScalarDivision) -> dict:
    return {
        "name": e.name,
        "treat division by zero": "true" if e.treat_zero else "false",
        "zero divisor replacement": _s(e.zero_replacement),
    }


def read_rate_to_space(step: Step, path: str) -> RateToSpaceCode:
    """cedar.dynamics.RateToSpaceCode."""
    where = f"{path}: step '{step.name}'"
    p = step.params
    sizes = _sizes(step, path, "output sizes") if "output sizes" in p else (50, 50)
    dims = len(sizes)
    return RateToSpaceCode(
        step.name,
        sizes,
        amplitude=_number(step, "amplitude", 1, path),
        sigmas=_numbers(p.get("sigma", ["3"] * dims), f"{where} 'sigma'"),
        lower=_numbers(p.get("lower limits", ["0"] * dims), f"{where} 'lower limits'"),
        upper=_numbers(p.get("upper limits", ["1"] * dims), f"{where} 'upper limits'"),
        cyclic=_flag(p.get("cyclic", "false")),
    )


def write_rate_to_space(e: RateToSpaceCode) -> dict:
    return {
        "name": e.name,
        "dimensionality": str(len(e.sizes)),
        "output sizes": _list(e.sizes),
        "amplitude": _s(e.amplitude),
        "lower limits": _list(e.lower),
        "upper limits": _list(e.upper),
        "sigma": _list(e.sigmas),
        "cyclic": "true" if e.cyclic else "false",
    }


def read_space_to_rate(step: Step, path: str) -> SpaceToRateCode:
    """cedar.dynamics.SpaceToRateCode ("tau" is a time: '100 ms', or ms without unit)."""
    from .format import _parse_time

    tau = _parse_time(step.params.get("tau", "100 ms"), f"{path}: step '{step.name}' 'tau'")
    if _flag(step.params.get("use cyclic mean", "false")):
        raise CedarFormatError(
            f"{path}: step '{step.name}': 'use cyclic mean' is not supported; use the weighted mean"
        )
    return SpaceToRateCode(
        step.name,
        lower=_number(step, "lowerLimit", 0, path),
        upper=_number(step, "upperLimit", 1, path),
        tau=tau,
        jump=_flag(step.params.get("jump to fixed point", "false")),
    )


def write_space_to_rate(e: SpaceToRateCode) -> dict:
    return {
        "name": e.name,
        "tau": f"{_s(e.tau)} ms",
        "lowerLimit": _s(e.lower),
        "upperLimit": _s(e.upper),
        "jump to fixed point": "true" if e.jump else "false",
    }


def read_rate_matrix_to_space(step: Step, path: str) -> RateMatrixToSpaceCode:
    """cedar.dynamics.RateMatrixToSpaceCode."""
    return RateMatrixToSpaceCode(
        step.name,
        int(_number(step, "number of bins", 10, path)),
        _number(step, "lower limit", 0, path),
        _number(step, "upper limit", 1, path),
    )


def write_rate_matrix_to_space(e: RateMatrixToSpaceCode) -> dict:
    return {
        "name": e.name,
        "number of bins": str(e.bins),
        "lower limit": _s(e.lower),
        "upper limit": _s(e.upper),
    }


def read_iterative_boost(step: Step, path: str) -> IterativeBoost:
    """The IterativeBoost plugin (its class id is its C++ class name)."""
    return IterativeBoost(
        step.name, _number(step, "Boost Step", 0.005, path), _number(step, "Boost Limit", 1, path)
    )


def write_iterative_boost(e: IterativeBoost) -> dict:
    return {"name": e.name, "Boost Step": _s(e.step), "Boost Limit": _s(e.limit)}
