"""The shape of a placeholder for an unsupported step: from the step's own parameters where
they give it, else read back from what its output slot feeds.

Reading back through couplings gives *exact* shapes (gains, flips, convolutions, products,
projections that only reorder), *minimum* shapes (a MatrixSlice needs at least its upper
bounds; a VectorToScalars entry its vector), *assumed* ones (a Resize takes any size: its
output size is assumed) and *guessed* ones (a compressed dimension: one sample). The best kind
found wins; exact shapes must agree, minimum shapes combine by their maximum."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..architecture import Architecture
from ..couplings import (
    ComponentMultiply,
    Convolution,
    FieldConvolution,
    Flip,
    Projection,
    StaticGain,
)
from ..reshaping import MatrixSlice, Resize, VectorComponent, VectorEntry
from .format import CedarFormatError, Step

if TYPE_CHECKING:
    from .loading import Route

KEEPS_SHAPE = (StaticGain, Flip, Convolution)
RANK = {"exact": 0, "minimum": 1, "assumed": 2, "guessed": 3}


def _from_parameters(step: Step) -> tuple[int, ...] | None:
    sizes = step.params.get("sizes")
    if isinstance(sizes, list):
        try:
            return tuple(int(float(s)) for s in sizes)
        except ValueError:
            return None
    if str(step.params.get("dimensionality", "")).strip() == "0":
        return ()
    return None


def _keeps(c, arch: Architecture, shape) -> bool:
    if isinstance(c, KEEPS_SHAPE) or (isinstance(c, FieldConvolution) and c.mode == "same"):
        return True
    if isinstance(c, ComponentMultiply):
        return shape is None or (c.other in arch and arch[c.other].shape in (shape, ()))
    return False


def _back(couplings, shape, arch: Architecture):
    """(input shape, kind, note) that delivers ``shape`` (None: unknown) through ``couplings``,
    or None."""
    kind, notes = "exact", []
    for c in reversed(couplings):
        if _keeps(c, arch, shape):
            continue
        if isinstance(c, VectorComponent):
            shape, kind = (c.size,), "minimum"
        elif isinstance(c, VectorEntry):
            shape = ()
        elif isinstance(c, MatrixSlice) and c.anchor == "absolute":
            shape, kind = tuple(max(lo, hi) for lo, hi in zip(c.lower, c.upper)), "minimum"
            notes.append("a MatrixSlice's upper bounds")
        elif shape is not None and isinstance(c, Projection):
            shape = tuple(1 if m is None else shape[m] for m in c.dimension_mapping)
            if None in c.dimension_mapping:
                kind = "guessed"
                notes.append("1 sample per dimension a Projection compresses")
        elif isinstance(c, Resize):
            shape = c.output_sizes if shape is None else shape
            kind = kind if RANK[kind] > RANK["assumed"] else "assumed"
            notes.append("the size a Resize resizes to")
        else:
            return None
    if shape is None:
        return None
    return tuple(shape), kind, (f" (assumed: {'; '.join(notes)})" if notes else "")


def _candidates(arch: Architecture, routes, all_routes, depth: int = 0) -> list[tuple]:
    """(shape, kind, target description) for every route, through processing elements whose
    output has the shape of one input."""
    found = []
    for r in routes:
        if r.target not in arch:
            continue
        target = arch[r.target]
        expected = []
        if target.kind != "processing":
            shape = tuple(target.shape if r.slot == "input" else ())
            expected = [(shape, "exact", f"'{r.target}.{r.slot}'")]
        elif depth < 8:
            onward = [o for o in all_routes if o.source == r.target]
            for s, k, d in _candidates(arch, onward, all_routes, depth + 1):
                needed = target.input_shape_for(r.slot, s)
                if needed is not None:
                    expected.append((needed, k, f"{d} via '{r.target}'"))
        expected = expected or [(None, "exact", f"'{r.target}.{r.slot}'")]
        for shape, inner, where in expected:
            back = _back(r.couplings, shape, arch)
            if back is None:  # the first coupling may still fix the input by itself
                back = _back(_up_to_first_fixing(r.couplings, arch), None, arch)
            if back is not None:
                kind = max(inner, back[1], key=RANK.get)
                found.append((back[0], kind, where + back[2]))
    return found


def _up_to_first_fixing(couplings, arch: Architecture) -> list:
    for i, c in enumerate(couplings):
        if not _keeps(c, arch, None):
            return list(couplings[: i + 1])
    return []


def placeholder_shape(
    path: str, arch: Architecture, step: Step, slot: str, routes: list[Route]
) -> tuple[tuple[int, ...], str]:
    """The shape of the placeholder for ``step``'s output ``slot`` and where it came from."""
    own = _from_parameters(step)
    if own is not None:
        return own, "its parameters"
    mine = [r for r in routes if r.source == step.name and r.source_slot == slot]
    found = _candidates(arch, mine, routes)
    if not found:
        return (), "nothing (no parameter or consumer gives a shape): 0-D assumed"
    best = min(RANK[k] for _, k, _ in found)
    found = [f for f in found if RANK[f[1]] == best]
    shapes = {s for s, _, _ in found}
    where = ", ".join(dict.fromkeys(w for _, _, w in found))
    if len(shapes) == 1:
        return shapes.pop(), f"its consumer(s) {where}"
    if best == RANK["minimum"] and len({len(s) for s in shapes}) == 1:
        return tuple(max(d) for d in zip(*shapes)), f"the largest of its consumers' needs ({where})"
    listing = "; ".join(f"{list(s)} for {w}" for s, _, w in found)
    raise CedarFormatError(
        f"{path}: unsupported step '{step.name}' ({step.type}) feeds, from its slot "
        f"'{slot}', targets that expect different shapes ({listing}); its placeholder "
        "cannot take one shape. Give the step a 'sizes' parameter or feed the targets "
        "through steps of their own"
    )
