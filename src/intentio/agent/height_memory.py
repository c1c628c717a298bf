"""Height memory: the perceived height of each object index (MODEL.md 8, grasp and place
heights from perception, not from the scene file).

``field`` (N_O, height samples of the arm) holds one self-sustained peak per written index at
the object's perceived height. A write is the AND of the searched index (``index``), the
attended height (``height``: perception's attended-height output, resampled onto the arm's
height axis by the coupling of the port) and the search CoS (``gate``). Readers ``target`` and
``reference`` (N_O: the conceptual structure's role indices) each have a read-out field; contract
it with :func:`recall_over_objects` to drive the motor's ``target_height`` / ``place_height``.
A relational location ("left of the plate") is never written here: its height reads as the
table surface (no peak).

:func:`build_feature_memory` is the same memory for any feature (the agent's orientation
memory: the attended footprint axis per object index, read for the grasp yaw).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from intentio.dft import (
    AbsSigmoid,
    Architecture,
    BoxKernel,
    NeuralField,
    Projection,
    StaticGain,
    WeightMatrix,
)

from .parameters import ArmParameters, HeightMemoryParameters, PerceptionParameters
from .ports import InputPort, OutputPort

READERS = ("target", "reference")


@dataclass(frozen=True)
class HeightMemory:
    """Handle of the height memory (ports: see the module docstring)."""

    prefix: str
    max_objects: int
    samples: int
    inputs: dict[str, InputPort]
    outputs: dict[str, OutputPort]


def height_resampling(
    perception: PerceptionParameters, arm: ArmParameters, sigma: float
) -> np.ndarray:
    """(arm samples, perception samples): each perception height sample as a Gaussian (sigma
    in arm samples) at the same height in metres on the arm's height axis, scaled so that a
    code at output 1 arrives at 1 (interpolation: the Gaussians of neighbouring samples
    overlap, and unscaled they gave 1.9, so the height and the gate alone wrote every row)."""
    src = (np.arange(perception.height_samples) + 0.5) * (
        perception.height_range / perception.height_samples
    )
    dst_step = arm.height_range / arm.height_samples
    dst = (np.arange(arm.height_samples) + 0.5) * dst_step
    d = (dst[:, None] - src[None, :]) / dst_step
    weights = np.exp(-0.5 * (d / sigma) ** 2)
    return weights / weights.sum(axis=1).max()


def recall_over_objects(max_objects: int, samples: int) -> Projection:
    """The coupling that turns a read-out (N_O, samples) into one height code (samples)."""
    return Projection((None, 0), (samples,), "max")


def build_height_memory(
    arch: Architecture,
    max_objects: int,
    perception: PerceptionParameters,
    arm: ArmParameters,
    params: HeightMemoryParameters | None = None,
    prefix: str = "heights.",
) -> HeightMemory:
    """Add the height memory under ``prefix``; return its ports."""
    p = params or HeightMemoryParameters()
    resample = height_resampling(perception, arm, p.height_sigma)
    return build_feature_memory(arch, max_objects, resample, p, prefix, "height", READERS)


def build_feature_memory(
    arch: Architecture,
    max_objects: int,
    resample: np.ndarray,
    p: HeightMemoryParameters,
    prefix: str,
    feature: str,
    readers: tuple[str, ...],
) -> HeightMemory:
    """A memory of one feature per object index: (N_O, samples) with ``samples`` the rows of
    ``resample`` (memory samples x the feature port's samples). Ports: ``index``, ``gate`` and
    ``feature`` (the attended feature) write; ``read.<reader>`` select rows for
    ``recall.<reader>``."""
    n = resample.shape[0]
    shape = (max_objects, n)
    sigmoid = AbsSigmoid(beta=p.beta)
    arch.add(
        NeuralField(
            prefix + "field",
            sizes=shape,
            tau=p.tau,
            resting_level=p.resting_level,
            sigmoid=sigmoid,
            lateral_kernels=[BoxKernel(p.excitation, widths=(1, 1))],
            input_noise_gain=p.noise,
        )
    )
    write = StaticGain(p.write_gain)
    inputs = {
        "index": InputPort(
            prefix + "field", couplings=(Projection((0,), shape), write), shape=(max_objects,)
        ),
        feature: InputPort(
            prefix + "field",
            couplings=(WeightMatrix(resample), Projection((1,), shape), write),
            shape=(resample.shape[1],),
        ),
        "gate": InputPort(prefix + "field", couplings=(Projection((), shape), write), shape=()),
    }
    outputs = {"memory": OutputPort(prefix + "field", shape=shape)}
    for reader in readers:
        recall = f"{prefix}recall.{reader}"
        arch.add(
            NeuralField(
                recall,
                sizes=shape,
                tau=p.readout_tau,
                resting_level=p.resting_level,
                sigmoid=sigmoid,
                input_noise_gain=p.noise,
            )
        )
        arch.connect(prefix + "field", recall, StaticGain(p.readout_memory_gain))
        inputs[f"read.{reader}"] = InputPort(
            recall,
            couplings=(Projection((0,), shape), StaticGain(p.readout_index_gain)),
            shape=(max_objects,),
        )
        outputs[f"recall.{reader}"] = OutputPort(recall, shape=shape)
    return HeightMemory(prefix, max_objects, n, inputs, outputs)
