"""cedar's JSON architecture files: ``load_cedar`` and ``save_cedar``.

cedar stores an architecture as ``steps`` (one JSON key per step *type*, repeated for every
instance, so objects are read as lists of pairs), nested ``groups`` with ``connectors``,
``connections`` between ``"step.slot"`` strings, and ``triggers`` whose Euler step becomes
``dt``. All numbers are strings. In cedar, gains, projections and convolutions are steps of
their own; the engine treats them as couplings, so every path from a field or source through
processing steps to a field becomes one :class:`~intentio.dft.Connection`.

Steps the engine cannot run are refused in one :class:`UnsupportedStepError` that lists them
all, or, with ``unknown="external"``, replaced by an :class:`~intentio.dft.ExternalInput` of
the shape their consumer expects (listed in ``architecture.metadata["placeholders"]``).
"""

from .format import CedarFormatError, UnsupportedStepError
from .loading import load_cedar
from .writing import save_cedar

__all__ = ["CedarFormatError", "UnsupportedStepError", "load_cedar", "save_cedar"]
