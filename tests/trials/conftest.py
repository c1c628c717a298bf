"""Fixtures of the sweep tests: the Figure-1 files and a small real sweep, run once."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PLAN = ROOT / "examples" / "fig1" / "plan.yaml"
SCENE = ROOT / "examples" / "fig1" / "scene.yaml"
SHORT = 1.0  # simulated seconds per real run: unsuccessful, but deterministic and cheap


@pytest.fixture(scope="session")
def fig1() -> tuple[Path, Path]:
    return PLAN, SCENE
