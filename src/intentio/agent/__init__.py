"""The intentional agent of Sehring et al. (2024), built from :mod:`intentio.dft` parts."""

from .concepts import ConceptualStructure, build_conceptual_structure
from .parameters import ConceptParameters

__all__ = ["ConceptParameters", "ConceptualStructure", "build_conceptual_structure"]
