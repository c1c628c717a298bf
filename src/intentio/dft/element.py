"""The base class of everything that lives in an architecture under a name."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .budget import check_allocation
from .errors import ParameterError
from .parameters import Parametrised

if TYPE_CHECKING:
    from .architecture import Architecture, Connection
    from .couplings import Coupling

MAX_DIMENSIONS = 3


def normalise_sizes(sizes: Sequence[int] | int | None, owner: str) -> tuple[int, ...]:
    """Turn ``sizes`` into a tuple of positive ints (``()`` for a node)."""
    if sizes is None:
        return ()
    if np.isscalar(sizes):
        sizes = (sizes,)
    try:
        out = tuple(int(s) for s in sizes)
    except (TypeError, ValueError) as exc:
        raise ParameterError(
            f"{owner}: sizes must be a sequence of integers, got {sizes!r}"
        ) from exc
    if any(s < 1 for s in out) or any(int(s) != s for s in sizes):
        raise ParameterError(f"{owner}: sizes must be positive integers, got {tuple(sizes)}")
    if len(out) > MAX_DIMENSIONS:
        raise ParameterError(
            f"{owner}: {len(out)} dimensions requested; the engine supports 0 to {MAX_DIMENSIONS}"
        )
    check_allocation(owner, out, arrays=2)  # before the constructor allocates u and f(u)
    return out


class Element(Parametrised):
    """A named part of an architecture with an output array of shape ``shape``.

    ``a >> b`` connects element ``a`` to element ``b`` of the same architecture;
    ``a >> StaticGain(2) >> b`` connects through couplings.
    """

    kind = "element"
    has_state = False  # True for elements with their own dynamics (fields, memory traces)
    accepts_input = False
    input_slots: tuple[str, ...] = ()

    def __init__(self, name: str) -> None:
        if not isinstance(name, str) or not name:
            raise ParameterError(f"an element needs a non-empty string name, got {name!r}")
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "architecture", None)

    @property
    def shape(self) -> tuple[int, ...]:
        """The shape of this element's output."""
        raise NotImplementedError

    @property
    def output(self) -> np.ndarray:
        """The element's current output (what couplings transform)."""
        raise NotImplementedError

    def validate(self) -> None:
        """Raise :class:`ParameterError` if a parameter has an unusable value."""

    def describe(self) -> dict[str, Any]:
        """Type, name, shape and parameters, as plain data."""
        values = {}
        for key, value in self.parameter_values().items():
            if hasattr(value, "parameter_values"):
                value = {"type": type(value).__name__, **value.parameter_values()}
            elif isinstance(value, tuple) and value and hasattr(value[0], "parameter_values"):
                value = [{"type": type(v).__name__, **v.parameter_values()} for v in value]
            values[key] = value
        return {
            "type": type(self).__name__,
            "name": self.name,
            "shape": list(self.shape),
            "parameters": values,
        }

    def nested_parts(self) -> list[Parametrised]:
        """Parametrised objects held by this element (kernels, sigmoids) whose changes matter."""
        return []

    def __rshift__(self, other: Element | Coupling) -> Connection | _PendingConnection:
        from .couplings import Coupling

        if isinstance(other, Coupling):
            return _PendingConnection(self, (other,))
        if isinstance(other, Element):
            return self._owner().connect(self, other)
        return NotImplemented

    def _owner(self) -> Architecture:
        if self.architecture is None:
            raise ParameterError(
                f"element '{self.name}' is not part of an architecture yet; "
                "call architecture.add(element) before connecting it"
            )
        return self.architecture

    def __repr__(self) -> str:
        return f"<{type(self).__name__} '{self.name}' shape={self.shape}>"


class _PendingConnection:
    """The left part of ``a >> coupling >> ... >> b`` until the target arrives."""

    def __init__(self, source: Element, couplings: tuple[Coupling, ...]) -> None:
        self.source = source
        self.couplings = couplings

    def __rshift__(self, other):
        from .couplings import Coupling

        if isinstance(other, Coupling):
            return _PendingConnection(self.source, (*self.couplings, other))
        if isinstance(other, Element):
            return self.source._owner().connect(self.source, other, *self.couplings)
        return NotImplemented
