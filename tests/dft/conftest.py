"""Every engine test runs on both steppers: the numpy reference and, where numba is installed,
the compiled backend (which must reproduce the reference's results)."""

from __future__ import annotations

import importlib.util

import pytest

import intentio.dft.architecture as architecture

HAVE_NUMBA = importlib.util.find_spec("numba") is not None


@pytest.fixture(autouse=True, params=["numpy", "numba"])
def backend(request, monkeypatch) -> str:
    """The default backend of every Architecture a test builds."""
    if request.param == "numba" and not HAVE_NUMBA:
        pytest.skip("numba is not installed (pip install 'intentio[fast]')")
    monkeypatch.setattr(architecture, "DEFAULT_BACKEND", request.param)
    return request.param
