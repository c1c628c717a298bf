"""Readers and writers of cedar's constant sources beyond GaussInput and Boost (rows of the
step table)."""

from __future__ import annotations
