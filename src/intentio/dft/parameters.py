"""Objects whose constructor parameters stay settable attributes.

Every element, coupling, kernel and sigmoid of the engine derives from :class:`Parametrised`.
Setting one of its declared parameters bumps a revision counter; an architecture compares the
revisions of its parts before each ``run()`` and recompiles (keeping the state) when one changed.
This is what makes ``arch["stimulus"].amplitude = 0.0`` between two runs just work.
"""

from __future__ import annotations

import itertools
import math
from numbers import Number
from typing import Any, ClassVar

import numpy as np

from .errors import ParameterError

# One process-wide counter: an architecture only has to look at its own parts' revisions when
# this moved since it last compiled, which keeps ``run(steps=1)`` in a host loop cheap.
_modification_clock = itertools.count(1)
_last_modification = 0


def modification_stamp() -> int:
    """The value of the process-wide modification clock (increases on every parameter change)."""
    return _last_modification


def _non_finite(value: Any, allow_infinity: bool) -> Any:
    """The first NaN/infinite number in ``value`` (a number, array or nested sequence), or
    None. Strings, booleans and objects are not numbers and pass."""
    if isinstance(value, (bool, str, bytes)) or value is None:
        return None
    if isinstance(value, Number):
        x = complex(value)
        bad = math.isnan(x.real) or math.isnan(x.imag)
        if not allow_infinity:
            bad = bad or math.isinf(x.real) or math.isinf(x.imag)
        return value if bad else None
    if isinstance(value, np.ndarray):
        if value.dtype.kind not in "fc":
            return None
        ok = ~np.isnan(value) if allow_infinity else np.isfinite(value)
        return None if ok.all() else value[~ok].flat[0]
    if isinstance(value, (tuple, list)):
        for item in value:
            bad = _non_finite(item, allow_infinity)
            if bad is not None:
                return bad
    return None


class Parametrised:
    """Base class of objects whose declared ``parameters`` can be changed after construction.

    Every declared parameter is checked where it enters, on construction and on every later
    assignment: NaN and infinities are refused (``unbounded`` names the parameters that may be
    ``inf``, such as the end of a boost that never ends), so no run computes NaN silently.
    """

    parameters: ClassVar[tuple[str, ...]] = ()
    unbounded: ClassVar[tuple[str, ...]] = ()

    def __setattr__(self, name: str, value: Any) -> None:
        global _last_modification
        if name in type(self).parameters:
            bad = _non_finite(value, name in type(self).unbounded)
            if bad is not None:
                owner = type(self).__name__
                label = self.__dict__.get("name")
                owner = f"{owner} '{label}'" if isinstance(label, str) else owner
                raise ParameterError(f"{owner}: parameter '{name}' is {bad}; give a finite number")
        object.__setattr__(self, name, value)
        if name in type(self).parameters:
            object.__setattr__(self, "_revision", self.__dict__.get("_revision", 0) + 1)
            _last_modification = next(_modification_clock)

    @property
    def revision(self) -> int:
        """How often a declared parameter of this object has been set."""
        return self.__dict__.get("_revision", 0)

    def parameter_values(self) -> dict[str, Any]:
        """The declared parameters and their current values (for records and file export)."""
        return {name: getattr(self, name) for name in type(self).parameters}

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.parameter_values().items())
        return f"{type(self).__name__}({args})"
