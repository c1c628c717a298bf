"""intentio.dft: dynamic neural fields with cedar's semantics.

Build an :class:`Architecture`, ``add`` fields, nodes, sources and memory traces, ``connect``
them through couplings, ``run``. Time is in ms; ``tau du/dt = -u + h + inputs + lateral``,
Euler-Maruyama with cedar's noise scaling ``sqrt(dt)/tau * q``.

>>> from intentio.dft import Architecture, NeuralField, GaussInput, GaussKernel
>>> arch = Architecture(dt=1.0, seed=1)
>>> field = arch.add(NeuralField("field", sizes=(50,), tau=20.0,
...                              lateral_kernels=[GaussKernel(6.0, sigmas=(3.0,))]))
>>> stim = arch.add(GaussInput("stimulus", sizes=(50,), amplitude=8.0, centers=(25,)))
>>> _ = stim >> field
>>> _ = arch.run(duration=300.0)
>>> bool(field.activation.max() > 0)
True
"""

from .architecture import Architecture, Connection
from .cedar import CedarFormatError, UnsupportedStepError, load_cedar, save_cedar
from .couplings import (
    ComponentMultiply,
    Convolution,
    Coupling,
    FieldConvolution,
    Flip,
    Projection,
    StaticGain,
    WeightMatrix,
)
from .element import Element
from .errors import (
    DFTError,
    DuplicateElementError,
    KernelSizeError,
    ParameterError,
    ShapeMismatchError,
    UnconnectedSourceWarning,
    UnknownElementError,
    WiringError,
)
from .field import NeuralField
from .kernels import BoxKernel, GaussKernel, Kernel
from .learning import HebbianConnection
from .memory import Preshape
from .noise import NormalStream
from .operations import (
    AddConstant,
    Clamp,
    KernelConvolution,
    Norm,
    Normalization,
    Product,
    ScalarDivision,
    TransferFunction,
)
from .processing import Processing
from .recording import Recorder, Recording, load_recording, save_recording
from .reshaping import MatrixPadding, MatrixSlice, Resize, VectorComponent, VectorEntry
from .sigmoids import (
    AbsSigmoid,
    ExpSigmoid,
    HeavisideSigmoid,
    LinearSigmoid,
    SemiLinearSigmoid,
    Sigmoid,
)
from .sources import Boost, ExternalInput, GaussInput, Source, TimedBoost
from .space_codes import RateMatrixToSpaceCode, RateToSpaceCode, SpaceToRateCode
from .templates import BoxInput, ConstantInput, SpatialTemplate, UniformInput

__all__ = [
    "AbsSigmoid",
    "AddConstant",
    "BoxInput",
    "Clamp",
    "ConstantInput",
    "KernelConvolution",
    "LinearSigmoid",
    "MatrixPadding",
    "MatrixSlice",
    "Norm",
    "Normalization",
    "NormalStream",
    "Processing",
    "Product",
    "RateMatrixToSpaceCode",
    "RateToSpaceCode",
    "Resize",
    "ScalarDivision",
    "SemiLinearSigmoid",
    "SpaceToRateCode",
    "SpatialTemplate",
    "TransferFunction",
    "UniformInput",
    "VectorComponent",
    "VectorEntry",
    "CedarFormatError",
    "UnsupportedStepError",
    "load_cedar",
    "save_cedar",
    "Architecture",
    "Boost",
    "BoxKernel",
    "ComponentMultiply",
    "Connection",
    "Convolution",
    "Coupling",
    "DFTError",
    "DuplicateElementError",
    "Element",
    "ExpSigmoid",
    "ExternalInput",
    "FieldConvolution",
    "Flip",
    "GaussInput",
    "GaussKernel",
    "HebbianConnection",
    "HeavisideSigmoid",
    "Kernel",
    "KernelSizeError",
    "NeuralField",
    "ParameterError",
    "Preshape",
    "Projection",
    "Recorder",
    "Recording",
    "ShapeMismatchError",
    "Sigmoid",
    "Source",
    "StaticGain",
    "TimedBoost",
    "UnconnectedSourceWarning",
    "UnknownElementError",
    "WeightMatrix",
    "WiringError",
    "load_recording",
    "save_recording",
]
