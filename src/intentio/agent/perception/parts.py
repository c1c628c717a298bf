"""Shorthands for building one perception sub-network: names under its prefix, fields and
nodes with the sub-network's defaults, and the few couplings used again and again."""

from __future__ import annotations

from dataclasses import dataclass

from intentio.dft import AbsSigmoid, Architecture, GaussKernel, NeuralField, Projection, StaticGain

from ..parameters import PerceptionParameters
from ..table_grid import TableGrid


@dataclass
class Parts:
    """The architecture, prefix, parameters and spaces one builder call works in."""

    arch: Architecture
    prefix: str
    p: PerceptionParameters
    grid: TableGrid

    @property
    def table(self) -> tuple[int, int]:
        return self.grid.shape

    @property
    def fovea(self) -> tuple[int, int]:
        return tuple(self.p.fovea_window)

    def name(self, inner: str) -> str:
        return self.prefix + inner

    def field(self, inner, sizes=(), tau=None, kernels=(), glob=0.0, noise=None,
              resting_level=None, sigmoid=None, border="zero") -> NeuralField:  # fmt: skip
        """A field (or node, ``sizes=()``) with the sub-network's defaults."""
        p = self.p
        return self.arch.add(
            NeuralField(
                self.name(inner),
                sizes=sizes,
                tau=p.tau if tau is None else tau,
                resting_level=p.resting_level if resting_level is None else resting_level,
                sigmoid=sigmoid or AbsSigmoid(beta=p.beta),
                lateral_kernels=kernels,
                global_inhibition=glob,
                input_noise_gain=p.noise if noise is None else noise,
                border=border,
            )
        )

    def node(self, inner, tau=None, self_excitation=0.0) -> NeuralField:
        kernels = [GaussKernel(self_excitation, sigmas=())] if self_excitation else []
        return self.field(inner, tau=tau, kernels=kernels)

    def link(self, source: str, target: str, *couplings) -> None:
        self.arch.connect(self.name(source), self.name(target), *couplings)


def gauss(amplitude: float, sigma: float, dims: int) -> GaussKernel:
    """A normalised Gaussian with one sigma for all ``dims`` dimensions."""
    return GaussKernel(amplitude, sigmas=(sigma,) * dims)


def gain(g: float) -> StaticGain:
    return StaticGain(g)


def expand(shape) -> Projection:
    """A node's output spread homogeneously over a field (a boost)."""
    return Projection((), shape)


def peak(dims: int) -> Projection:
    """The maximum over a field: "is there a peak"."""
    return Projection((None,) * dims, (), "max")
