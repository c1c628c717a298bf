"""Readers and writers of cedar's linear processing steps, which become couplings on every path
through them (rows of the step table).

A reader gets the step, the file path and the input and output slots the path takes, and gives
the coupling (None: the step passes its input on). A writer gives the step's parameters, its
input and output slot, and the other elements it reads (``(element, cedar input slot)``).
"""

from __future__ import annotations

from ..couplings import (
    DROPPED,
    ComponentMultiply,
    Convolution,
    Coupling,
    FieldConvolution,
    Flip,
    Projection,
    StaticGain,
)
from ..reshaping import MatrixPadding, MatrixSlice, Resize, VectorComponent, VectorEntry
from .format import CedarFormatError, Obj, Step
from .values import (
    COMPRESSION_IN,
    COMPRESSION_OUT,
    Pairs,
    _border,
    _convolution_json,
    _flag,
    _kernels,
    _kernels_json,
    _list,
    _number,
    _numbers,
    _s,
)

Written = tuple[dict, str, str, list[tuple[str, str]]]


def read_static_gain(step: Step, path: str, in_slot: str, out_slot: str) -> Coupling:
    """cedar.processing.StaticGain: ``gain factor * x``."""
    return StaticGain(_number(step, "gain factor", 1, path))


def write_static_gain(c: StaticGain, name: str) -> Written:
    return {"name": name, "gain factor": _s(c.gain)}, "input", "output", []


def read_projection(step: Step, path: str, in_slot: str, out_slot: str) -> Coupling:
    """cedar.processing.Projection: compress, reorder and expand dimensions."""
    where = f"{path}: step '{step.name}'"
    p = step.params
    raw = p.get("dimension mapping")
    mapping: list[int | None] = []
    if isinstance(raw, Obj):
        pairs = sorted(((int(k), int(float(v))) for k, v in raw.items()))
        if [k for k, _ in pairs] != list(range(len(pairs))):
            raise CedarFormatError(f"{where}: 'dimension mapping' keys must be 0, 1, ...")
        mapping = [None if v == DROPPED else v for _, v in pairs]
    compression = p.get("compression type", "SUM")
    if compression not in COMPRESSION_IN:
        raise CedarFormatError(
            f"{where}: 'compression type' {compression!r} is not one of {sorted(COMPRESSION_IN)}"
        )
    sizes = [int(s) for s in _numbers(p.get("output dimension sizes"), where)]
    _check_mapping(mapping, len(sizes), where)
    return Projection(mapping, sizes, COMPRESSION_IN[compression])


def _check_mapping(mapping: list[int | None], outputs: int, where: str) -> None:
    """cedar's rule: fewer input than output dimensions drop none; more inputs drop exactly
    the excess; no two inputs go to one output."""
    kept = [m for m in mapping if m is not None]
    drops = len(mapping) - len(kept)
    excess = max(len(mapping) - outputs, 0)
    if drops != excess or len(set(kept)) != len(kept) or any(m >= outputs for m in kept):
        raise CedarFormatError(
            f"{where}: the dimension mapping {['drop' if m is None else m for m in mapping]} "
            f"does not fit {len(mapping)} input and {outputs} output dimensions (cedar refuses "
            f"it too): drop exactly {excess} input dimension(s) and send the others to "
            "distinct output dimensions"
        )


def write_projection(c: Projection, name: str) -> Written:
    mapping = Pairs(
        (str(i), str(DROPPED if m is None else m)) for i, m in enumerate(c.dimension_mapping)
    )
    params = {
        "name": name,
        "dimension mapping": mapping if mapping else "",
        "output dimensionality": str(len(c.output_sizes)),
        "output dimension sizes": _list(c.output_sizes),
        "compression type": COMPRESSION_OUT[c.compression],
    }
    return params, "input", "output", []


def read_convolution(step: Step, path: str, in_slot: str, out_slot: str) -> Coupling:
    """cedar.processing.steps.Convolution with its own kernels (the kernel-slot form is routed
    by :func:`route_convolution`)."""
    where = f"{path}: step '{step.name}'"
    p = step.params
    return Convolution(
        _kernels(p.get("kernels"), f"{where} 'kernels'"),
        border=_border(p.get("convolution"), where),
    )


def route_convolution(ctx, step: Step, in_slot: str, out_slot: str) -> list[Coupling] | None:
    """A Convolution whose 'kernel' slot is connected convolves with that element's output."""
    if in_slot == "kernel":
        return None  # the path through the matrix slot carries the result
    kernels = ctx.operands(step.name, "kernel")
    if not kernels:
        return [read_convolution(step, ctx.path, in_slot, out_slot)]
    source, slot = kernels[0]
    if not ctx.is_element_output(source, slot):
        raise CedarFormatError(
            f"{ctx.path}: the kernel of convolution '{step.name}' must come directly from a "
            "field or source"
        )
    options = step.params.get("convolution") or Obj([])
    return [
        FieldConvolution(
            ctx.element_name(source, slot),
            mode="full" if options.get("mode", "Same") == "Full" else "same",
            border=_border(step.params.get("convolution"), f"step '{step.name}'"),
        )
    ]


def write_convolution(c: Convolution, name: str) -> Written:
    borders = {c.border} if isinstance(c.border, str) else set(c.border)
    params = {
        "name": name,
        "kernels": _kernels_json(c.kernels),
        "convolution": _convolution_json(borders.pop()),
    }
    return params, "matrix", "result", []


def write_field_convolution(c: FieldConvolution, name: str) -> Written:
    mode = "Full" if c.mode == "full" else "Same"
    params = {"name": name, "kernels": "", "convolution": _convolution_json(c.border, mode)}
    return params, "matrix", "result", [(c.kernel, "kernel")]


def read_flip(step: Step, path: str, in_slot: str, out_slot: str) -> Coupling:
    """cedar.processing.Flip: current files give "flipped dimensions" (a flag per dimension),
    older ones "flip first/second dimension"."""
    p = step.params
    flags = p.get("flipped dimensions")
    if isinstance(flags, list):
        return Flip(tuple(_flag(f) for f in flags))
    return Flip(
        (
            _flag(p.get("flip first dimension", "true")),
            _flag(p.get("flip second dimension", "true")),
        )
    )


def write_flip(c: Flip, name: str) -> Written:
    count = max(2, max(c.dims, default=0) + 1)
    flags = ["true" if d in c.dims else "false" for d in range(count)]
    return {"name": name, "flipped dimensions": flags}, "input", "output", []


def read_identity(step: Step, path: str, in_slot: str, out_slot: str) -> None:
    """Steps that pass their input on: Sum (paths add up at the target anyway) and
    MatrixTypeConverter (the engine computes in one float type)."""
    return None


def route_multiply(ctx, step: Step, in_slot: str, out_slot: str) -> list[Coupling] | None:
    """cedar's ComponentMultiply as a coupling: the operand that is not an element's output
    (else the largest) carries the product, every other is read each step. 0-D operands are
    scalars in any order, as cedar multiplies them. Two processed operands need the
    processing element (see the loader)."""
    operands = ctx.operands(step.name, None)
    carrier = ctx.multiply_carrier(step.name, operands)
    if carrier is None or operands[carrier] != ctx.arriving:
        return None
    return [
        ComponentMultiply(ctx.element_name(o, slot))
        for i, (o, slot) in enumerate(operands)
        if i != carrier
    ]


def write_multiply(c: ComponentMultiply, name: str) -> Written:
    return {"name": name}, "operands", "product", [(c.other, "operands")]


def read_resize(step: Step, path: str, in_slot: str, out_slot: str) -> Coupling:
    """cedar.processing.Resize ('LINEAR' or 'NEAREST')."""
    where = f"{path}: step '{step.name}'"
    sizes = [int(v) for v in _numbers(step.params.get("output size", ["50", "50"]), where)]
    method = str(step.params.get("interpolation", "LINEAR")).lower()
    if method not in Resize.METHODS:
        raise CedarFormatError(
            f"{where}: interpolation {method.upper()!r} is not supported; use LINEAR or NEAREST"
        )
    return Resize(sizes, method)


def write_resize(c: Resize, name: str) -> Written:
    params = {
        "name": name,
        "output size": _list(c.output_sizes),
        "interpolation": c.interpolation.upper(),
    }
    return params, "input", "output", []


def read_matrix_slice(step: Step, path: str, in_slot: str, out_slot: str) -> Coupling:
    """cedar.processing.MatrixSlice."""
    where = f"{path}: step '{step.name}'"
    p = step.params
    return MatrixSlice(
        [int(v) for v in _numbers(p.get("range lower", ["0"]), f"{where} 'range lower'")],
        [int(v) for v in _numbers(p.get("range upper", ["1"]), f"{where} 'range upper'")],
        "center" if p.get("anchor type", "Absolute") == "Center" else "absolute",
    )


def write_matrix_slice(c: MatrixSlice, name: str) -> Written:
    params = {
        "name": name,
        "anchor type": "Center" if c.anchor == "center" else "Absolute",
        "range lower": _list(c.lower),
        "range upper": _list(c.upper),
    }
    return params, "matrix", "slice", []


def read_matrix_padding(step: Step, path: str, in_slot: str, out_slot: str) -> Coupling:
    """cedar.processing.MatrixPadding."""
    where = f"{path}: step '{step.name}'"
    p = step.params
    fill = _border(Obj([("borderType", p.get("border type", "Zero"))]), where)
    return MatrixPadding(
        [int(v) for v in _numbers(p.get("border size", ""), f"{where} 'border size'")],
        "size" if p.get("padding mode", "PadByBorder") == "PadToSize" else "border",
        fill,
    )


def write_matrix_padding(c: MatrixPadding, name: str) -> Written:
    params = {
        "name": name,
        "padding mode": "PadToSize" if c.mode == "size" else "PadByBorder",
        "border size": _list(c.border),
        "border type": "Cyclic" if c.fill == "cyclic" else "Zero",
    }
    return params, "input", "padded", []


def _slot_index(slot: str, prefix: str, where: str) -> int:
    try:
        return int(slot[len(prefix) :])
    except ValueError:
        raise CedarFormatError(f"{where}: slot '{slot}' is not '{prefix}<number>'") from None


def read_scalars_to_vector(step: Step, path: str, in_slot: str, out_slot: str) -> Coupling:
    """cedar.processing.ScalarsToVector: input slot 'scalar i' goes to entry i."""
    where = f"{path}: step '{step.name}'"
    size = int(_number(step, "number of vector entries", 1, path))
    return VectorEntry(_slot_index(in_slot, "scalar ", where), size)


def write_vector_entry(c: VectorEntry, name: str) -> Written:
    params = {"name": name, "number of vector entries": str(c.size)}
    return params, f"scalar {c.index}", "vector", []


def read_vector_to_scalars(step: Step, path: str, in_slot: str, out_slot: str) -> Coupling:
    """cedar.processing.VectorToScalars: output slot 'scalar i' is entry i."""
    size = int(_number(step, "number of vector entries", 3, path))
    return VectorComponent(_slot_index(out_slot, "scalar ", f"{path}: step '{step.name}'"), size)


def write_vector_component(c: VectorComponent, name: str) -> Written:
    params = {"name": name, "number of vector entries": str(c.size)}
    return params, "input vector", f"scalar {c.index}", []
