"""Scenario tests of the agent run on the numba backend when it is installed (same results as
the numpy reference, ~10x faster for these small networks)."""

from __future__ import annotations

import importlib.util

import pytest

FAST = "numba" if importlib.util.find_spec("numba") else "numpy"


@pytest.fixture(scope="session")
def fast_backend() -> str:
    return FAST
