"""Exceptions and warnings of the engine.

Every error names the element(s) involved, the offending values and how to fix them, so that a
researcher never has to read a stack trace to find out which of two hundred fields is wrong.
"""

from __future__ import annotations


class DFTError(Exception):
    """Base class of every error the engine raises on purpose."""


class ParameterError(DFTError, ValueError):
    """A parameter has a value the dynamics cannot use (negative time scale, wrong length...)."""


class ShapeMismatchError(DFTError, ValueError):
    """A coupling produces an array whose shape does not fit the element it feeds."""


class UnknownElementError(DFTError, KeyError):
    """An element was addressed by a name the architecture does not contain."""

    def __str__(self) -> str:  # KeyError would print the message with quotes around it
        return str(self.args[0]) if self.args else ""


class DuplicateElementError(DFTError, ValueError):
    """Two elements were given the same name."""


class KernelSizeError(DFTError, ValueError):
    """A kernel is wider than the field it acts on along a zero-padded dimension."""


class WiringError(DFTError, ValueError):
    """A connection is not allowed (e.g. into a source, or between architectures)."""


class UnconnectedSourceWarning(UserWarning):
    """A source element feeds nothing: it has no effect on the dynamics."""


class MemoryLimitError(DFTError, MemoryError):
    """An architecture would need more memory than the limit allows (see
    :func:`intentio.dft.budget.memory_limit`)."""


class DivergenceError(DFTError, ArithmeticError):
    """A state became non-finite or exploded during a run (usually dt too large for a tau)."""


class UnstableTimeStepWarning(UserWarning):
    """The Euler step is larger than an element's time scale: the dynamics will oscillate or
    diverge."""
