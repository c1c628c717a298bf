"""intentio: dynamic neural fields for cognitive robotics.

Sub-packages, from the bottom up: :mod:`intentio.dft` (the neural field engine),
:mod:`intentio.viz` (figures). See DESIGN.md for the layering rules.
"""

__version__ = "0.1.0"
