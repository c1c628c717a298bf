"""cedar's JSON architecture files: ``load_cedar`` and ``save_cedar``.

cedar stores an architecture as ``steps`` (one JSON key per step *type*, repeated for every
instance, so objects are read as lists of pairs), nested ``groups`` (older files: ``networks``)
with ``connectors``, ``connections`` between ``"step.slot"`` strings, and ``triggers`` whose
Euler step becomes ``dt``. All numbers are strings.

What each step type becomes is one row of the table in :mod:`.steps`: fields and traces,
sources, couplings for linear steps (every path from an element through them to an element is
one :class:`~intentio.dft.Connection`), and processing elements for non-linear and
multi-operand steps. Steps not in the table are refused in one :class:`UnsupportedStepError`
that lists them all, or, with ``unknown="external"``, replaced by an
:class:`~intentio.dft.ExternalInput` per output slot in use, sized from the step's parameters
or its consumers (see ``architecture.metadata["placeholders"]``), and written back unchanged by
``save_cedar``. ``compare.differences(a, b)`` names what a save and a second load changed
(nothing, for every file of the public corpus that loads: ``benchmarks/cedar_corpus.py``).
"""

from .format import CedarFormatError, UnsupportedStepError
from .loading import load_cedar
from .writing import save_cedar

__all__ = ["CedarFormatError", "UnsupportedStepError", "load_cedar", "save_cedar"]
