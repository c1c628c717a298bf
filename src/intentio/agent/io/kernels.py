"""Which implementation of the vision front end's pixel loops runs: the compiled kernels of
:mod:`.pixel_kernels` and :mod:`.blob_kernels` when numba is installed (the ``fast`` extra),
else the numpy code beside each call, which is their reference. Both give the same numbers
bit for bit; set ``USE_COMPILED = False`` to run the reference (the tests compare the two)."""

from __future__ import annotations

from functools import lru_cache
from types import SimpleNamespace

USE_COMPILED = True


@lru_cache(maxsize=1)
def _load() -> SimpleNamespace | None:
    try:
        from . import blob_kernels, pixel_kernels
    except ImportError:  # numba is an optional extra: the numpy code does the same
        return None
    modules = (pixel_kernels, blob_kernels)
    return SimpleNamespace(**{name: getattr(m, name) for m in modules for name in m.__all__})


def compiled() -> SimpleNamespace | None:
    """The compiled pixel loops, or None: numba is missing or ``USE_COMPILED`` is off."""
    return _load() if USE_COMPILED else None
