"""Figures of field activity (matplotlib, headless)."""

from .fields import plot_recording

__all__ = ["plot_recording"]
