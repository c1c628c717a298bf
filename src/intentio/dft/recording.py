"""Recording element states over time, and HDF5 files of recordings."""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..atomic import atomic_path
from .errors import ParameterError

if TYPE_CHECKING:
    from .architecture import Architecture
    from .element import Element

QUANTITIES = ("activation", "output")
FORMAT = "intentio-recording/1"


@dataclass
class Recording:
    """Recorded time series: ``times`` (ms) and ``data[name]`` of shape ``(T, *element_shape)``."""

    times: np.ndarray
    data: dict[str, np.ndarray]
    quantity: str = "activation"
    seed: int | None = None
    dt: float = 1.0
    parameters: dict[str, Any] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[name]

    @property
    def names(self) -> list[str]:
        """Recorded element names, in recording order."""
        return list(self.data)


class Recorder:
    """Records chosen elements every ``interval`` ms (default: every step) while the
    architecture runs; ``save(path)`` writes an HDF5 file atomically, ``load(path)`` reads one.

    ``quantity`` is 'activation' (u) or 'output' (f(u)); sources and traces record their output.
    """

    def __init__(
        self,
        architecture: Architecture,
        elements: Iterable[str | Element],
        interval: float | None = None,
        quantity: str = "activation",
    ) -> None:
        if quantity not in QUANTITIES:
            raise ParameterError(f"Recorder: quantity must be one of {QUANTITIES}")
        self.architecture = architecture
        # each element once: a name given twice would be recorded twice under one time axis
        self.names = list(dict.fromkeys(e if isinstance(e, str) else e.name for e in elements))
        for name in self.names:
            architecture[name]  # raises UnknownElementError with suggestions
        if interval is None:
            self.every = 1
        else:
            if isinstance(interval, bool) or not isinstance(interval, (int, float, np.number)):
                raise ParameterError(f"Recorder: interval must be a number of ms, got {interval!r}")
            if not math.isfinite(interval):
                raise ParameterError(
                    f"Recorder: interval {interval} ms is not finite; give a positive "
                    f"multiple of dt = {architecture.dt} ms"
                )
            ratio = interval / architecture.dt
            self.every = round(ratio)
            if self.every < 1 or abs(ratio - self.every) > 1e-9:
                raise ParameterError(
                    f"Recorder: interval {interval} ms is not a positive "
                    f"multiple of dt = {architecture.dt} ms"
                )
        self.quantity = quantity
        self.clear()
        architecture._recorders.append(self)

    def clear(self) -> None:
        """Forget everything recorded so far."""
        self._times: list[float] = []
        self._frames: dict[str, list[np.ndarray]] = {name: [] for name in self.names}

    def _read(self, name: str) -> np.ndarray:
        element = self.architecture[name]
        if self.quantity == "activation" and hasattr(element, "activation"):
            return element.activation
        return element.output

    def capture(self) -> None:
        """Record the current state now."""
        self._times.append(self.architecture.time)
        for name in self.names:
            self._frames[name].append(np.array(self._read(name), copy=True))

    def begin(self) -> None:
        """Called when a run starts: records the initial state once."""
        if not self._times:
            self.capture()

    def after_step(self) -> None:
        """Called after every step; records on the interval."""
        if self.architecture.step_count % self.every == 0:
            self.capture()

    def recording(self) -> Recording:
        """What was recorded so far."""
        arch = self.architecture
        params = {name: arch[name].describe() for name in self.names}
        data = {
            name: (np.stack(frames) if frames else np.empty((0, *arch[name].shape)))
            for name, frames in self._frames.items()
        }
        return Recording(np.asarray(self._times), data, self.quantity, arch.seed, arch.dt, params)

    def save(self, path: str | os.PathLike) -> Path:
        """Write the recording to an HDF5 file (temporary name, then rename)."""
        return save_recording(self.recording(), path)

    @staticmethod
    def load(path: str | os.PathLike) -> Recording:
        """Read a file written by :meth:`save`."""
        return load_recording(path)


def _json(value: Any) -> str:
    return json.dumps(value, default=lambda v: v.tolist() if hasattr(v, "tolist") else str(v))


def save_recording(recording: Recording, path: str | os.PathLike) -> Path:
    """Write ``recording`` to ``path`` atomically (an interrupted write leaves no file)."""
    import h5py

    path = Path(path)
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as f:
        f.attrs["format"] = FORMAT
        f.attrs["quantity"] = recording.quantity
        f.attrs["seed"] = -1 if recording.seed is None else int(recording.seed)
        f.attrs["dt"] = recording.dt
        f.attrs["names"] = _json(recording.names)
        f.create_dataset("time", data=recording.times)
        group = f.create_group("elements")
        for i, name in enumerate(recording.names):
            ds = group.create_dataset(
                f"{i:04d}", data=recording.data[name], compression="gzip", compression_opts=1
            )
            ds.attrs["name"] = name
            ds.attrs["shape"] = list(recording.data[name].shape[1:])
            ds.attrs["parameters"] = _json(recording.parameters.get(name, {}))
    return path


def load_recording(path: str | os.PathLike) -> Recording:
    """Read a file written by :func:`save_recording` / :meth:`Recorder.save`."""
    import h5py

    with h5py.File(path, "r") as f:
        if f.attrs.get("format") != FORMAT:
            raise ParameterError(
                f"{path}: not an intentio recording (format attribute is "
                f"{f.attrs.get('format')!r}, expected {FORMAT!r})"
            )
        data, params = {}, {}
        for key in sorted(f["elements"]):
            ds = f["elements"][key]
            name = str(ds.attrs["name"])
            data[name] = ds[()]
            params[name] = json.loads(ds.attrs["parameters"])
        seed = int(f.attrs["seed"])
        return Recording(
            f["time"][()],
            data,
            str(f.attrs["quantity"]),
            None if seed < 0 else seed,
            float(f.attrs["dt"]),
            params,
        )
