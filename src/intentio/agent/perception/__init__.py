"""Perception & attention: the visual search of Sehring et al. (2024), MODEL.md 4.1-4.3.

:func:`build_perception` adds the sub-network (see :mod:`.network` for its fields and ports);
:class:`PerceptionInterface` is its host side (sensor maps in, saccade target out).
"""

from .interface import PerceptionInterface, RetinalFeatures
from .network import SENSORS, Perception, build_perception, concept_to_hue, concept_to_shape

__all__ = [
    "SENSORS",
    "Perception",
    "PerceptionInterface",
    "RetinalFeatures",
    "build_perception",
    "concept_to_hue",
    "concept_to_shape",
]
