"""Objects whose constructor parameters stay settable attributes.

Every element, coupling, kernel and sigmoid of the engine derives from :class:`Parametrised`.
Setting one of its declared parameters bumps a revision counter; an architecture compares the
revisions of its parts before each ``run()`` and recompiles (keeping the state) when one changed.
This is what makes ``arch["stimulus"].amplitude = 0.0`` between two runs just work.
"""

from __future__ import annotations

import itertools
from typing import Any, ClassVar

# One process-wide counter: an architecture only has to look at its own parts' revisions when
# this moved since it last compiled, which keeps ``run(steps=1)`` in a host loop cheap.
_modification_clock = itertools.count(1)
_last_modification = 0


def modification_stamp() -> int:
    """The value of the process-wide modification clock (increases on every parameter change)."""
    return _last_modification


class Parametrised:
    """Base class of objects whose declared ``parameters`` can be changed after construction."""

    parameters: ClassVar[tuple[str, ...]] = ()

    def __setattr__(self, name: str, value: Any) -> None:
        global _last_modification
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
