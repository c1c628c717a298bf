"""The architecture: a graph of named elements and couplings, compiled into a fast stepper."""

from __future__ import annotations

import difflib
import math
import warnings
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np

from .budget import check_architecture
from .couplings import Coupling
from .element import Element
from .errors import (
    DuplicateElementError,
    ParameterError,
    ShapeMismatchError,
    UnconnectedSourceWarning,
    UnknownElementError,
    WiringError,
)
from .guards import (
    DIVERGENCE_CHECK_MIN_RUN,
    DIVERGENCE_CHECK_STEPS,
    check_seed,
    check_states,
    warn_unstable,
    whole_steps,
)
from .noise import NormalStream
from .parameters import Parametrised, modification_stamp

if TYPE_CHECKING:
    from .recording import Recorder

BACKENDS = ("numpy", "numba")
DEFAULT_BACKEND = "numpy"  # the reference; tests switch it to run the engine suite on both


@dataclass(frozen=True)
class Connection:
    """``source`` feeds ``target`` through ``couplings`` (applied in order).

    ``read`` is the source quantity that enters the couplings: its ``output`` (f(u) for a
    field; the default) or its ``activation`` (u). ``slot`` is the target's input slot:
    ``"input"``, or ``"peak detector"`` for a Preshape (cedar's gate of the trace update).
    """

    source: Element
    target: Element
    couplings: tuple[Coupling, ...] = ()
    read: str = "output"
    slot: str = "input"

    def describe(self) -> str:
        """``'a' -> StaticGain -> 'b'``."""
        steps = [
            repr(self.source.name),
            *(type(c).__name__ for c in self.couplings),
            repr(self.target.name),
        ]
        return " -> ".join(steps)


class Architecture:
    """A DFT architecture: add elements, connect them, ``run()``.

    Time is in milliseconds; ``dt`` is the Euler step. All elements are updated synchronously
    from the state of the previous step. One seeded normal stream (:mod:`intentio.dft.noise`)
    drives all noise, so the same ``seed`` gives the same run, bit for bit, on both backends.
    Parameters of any element or coupling may be changed between ``run()`` calls; the
    architecture recompiles and keeps its state.

    ``threads``: how many threads the numba backend may step independent sub-networks on
    (None: every usable core); results agree with one thread to rounding (README, "Faster").
    """

    def __init__(
        self,
        dt: float = 1.0,
        seed: int | None = 0,
        dtype=np.float64,
        backend: str | None = None,
        blas_threads: int | None = 1,
        memory_limit: float | None = None,
        threads: int | None = None,
    ) -> None:
        if not (isinstance(dt, (int, float, np.number)) and math.isfinite(dt) and dt > 0):
            raise ParameterError(f"Architecture: dt must be a finite number > 0 ms, got {dt!r}")
        try:
            self.dtype = np.dtype(dtype)
        except TypeError:
            self.dtype = None
        if self.dtype not in (np.float32, np.float64):
            shown = self.dtype.name if self.dtype is not None else repr(dtype)
            raise ParameterError(f"Architecture: dtype must be float32 or float64, got {shown}")
        self.backend = DEFAULT_BACKEND if backend is None else backend
        self._dt = float(dt)
        self.seed = check_seed(seed)
        self.memory_limit = memory_limit  # bytes; None: see intentio.dft.budget
        self.blas_threads = blas_threads
        self.threads = threads
        self._elements: dict[str, Element] = {}
        self.metadata: dict[str, object] = {}  # free-form facts, e.g. where a file came from
        self._connections: list[Connection] = []
        self._recorders: list[Recorder] = []
        self._stepper = None
        self._structure_changed = True
        self._compiled_stamp = -1
        self._compiled_fingerprint: tuple[int, ...] = ()
        self.noise = NormalStream(seed)
        self._time_base = 0.0
        self._step_base = 0
        self.step_count = 0
        self._checked_step = 0  # step_count at the last divergence check

    # -- building --------------------------------------------------------------------------
    def add(self, element: Element) -> Element:
        """Add ``element`` and return it."""
        if not isinstance(element, Element):
            raise WiringError(f"Architecture.add expects an element, got {element!r}")
        if element.name in self._elements:
            raise DuplicateElementError(
                f"an element named '{element.name}' already exists; element names must be unique"
            )
        if element.architecture is not None and element.architecture is not self:
            raise WiringError(f"element '{element.name}' already belongs to another architecture")
        object.__setattr__(element, "architecture", self)
        self._elements[element.name] = element
        self._structure_changed = True
        return element

    def connect(
        self,
        source: Element | str,
        target: Element | str,
        *couplings: Coupling,
        read: str = "output",
        slot: str = "input",
    ) -> Connection:
        """Feed ``source``'s output (or ``read="activation"``) through ``couplings`` into the
        ``slot`` of ``target``; return the connection."""
        source, target = self._resolve(source), self._resolve(target)
        if not target.accepts_input:
            raise WiringError(
                f"cannot connect '{source.name}' -> '{target.name}': '{target.name}' is a "
                f"{type(target).__name__}, which takes no input; connect into a field or preshape"
            )
        if read not in ("output", "activation") or (
            read == "activation" and not hasattr(source, "activation")
        ):
            raise WiringError(
                f"connection '{source.name}' -> '{target.name}': read must be 'output' or, for "
                f"fields and traces, 'activation'; got {read!r}"
            )
        if slot not in target.input_slots:
            raise WiringError(
                f"connection '{source.name}' -> '{target.name}': '{target.name}' has no input "
                f"slot {slot!r}; its slots are {list(target.input_slots)}"
            )
        for c in couplings:
            if not isinstance(c, Coupling):
                raise WiringError(
                    f"connection '{source.name}' -> '{target.name}': {c!r} is not a coupling"
                )
        connection = Connection(source, target, tuple(couplings), read, slot)
        self._check_shapes(connection)
        self._connections.append(connection)
        self._structure_changed = True
        return connection

    def _resolve(self, item: Element | str) -> Element:
        if isinstance(item, Element):
            if self._elements.get(item.name) is not item:
                raise UnknownElementError(
                    f"element '{item.name}' is not part of this architecture; add it first"
                )
            return item
        return self[item]

    def _check_shapes(self, connection: Connection) -> None:
        shape = connection.source.shape
        trail = [f"'{connection.source.name}' {shape}"]
        for c in connection.couplings:
            try:
                shape = tuple(c.resolve_shape(shape, self))
            except ShapeMismatchError as exc:
                raise ShapeMismatchError(f"connection {connection.describe()}: {exc}") from None
            trail.append(f"{type(c).__name__} {shape}")
        if connection.target.kind == "processing":
            return  # it takes the shape of its inputs; checked when it is compiled
        target_shape = connection.target.shape if connection.slot == "input" else ()
        single = int(np.prod(shape)) == 1 and target_shape == ()  # cedar's 1x1 is 0-D
        if shape != target_shape and shape != () and not single:
            raise ShapeMismatchError(
                f"connection {connection.describe()}: the input arrives with shape {shape} "
                f"({' -> '.join(trail)}) but '{connection.target.name}' has shape "
                f"{target_shape}; add a Projection(dimension_mapping=..., output_sizes="
                f"{target_shape}) or change the sizes"
            )

    # -- access ----------------------------------------------------------------------------
    def __getitem__(self, name: str) -> Element:
        try:
            return self._elements[name]
        except KeyError:
            close = difflib.get_close_matches(name, list(self._elements), n=3)
            hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
            raise UnknownElementError(
                f"no element named '{name}' in the architecture{hint}"
            ) from None

    def __contains__(self, name: object) -> bool:
        return name in self._elements

    def __iter__(self) -> Iterator[Element]:
        return iter(self._elements.values())

    def __len__(self) -> int:
        return len(self._elements)

    @property
    def elements(self) -> Mapping[str, Element]:
        """All elements by name (read-only view)."""
        return MappingProxyType(self._elements)

    @property
    def connections(self) -> tuple[Connection, ...]:
        """All connections in the order they were made."""
        return tuple(self._connections)

    @property
    def backend(self) -> str:
        """'numpy' (the reference) or 'numba'; may be switched between runs."""
        return self._backend

    @backend.setter
    def backend(self, value: str) -> None:
        if value not in BACKENDS:
            raise ParameterError(f"Architecture: backend must be one of {BACKENDS}, got {value!r}")
        if value == "numba":
            from .numba_stepper import numba_available

            if not numba_available():
                raise ParameterError(
                    "Architecture(backend='numba') needs numba: pip install 'intentio[fast]'"
                )
        self._backend = value
        self._structure_changed = True

    @property
    def threads(self) -> int | None:
        """Threads for independent sub-networks on the numba backend (None: every core)."""
        return self._threads

    @threads.setter
    def threads(self, value: int | None) -> None:
        if value is not None and not (isinstance(value, (int, np.integer)) and value >= 1):
            raise ParameterError(
                f"Architecture: threads must be a whole number >= 1 or None, got {value!r}"
            )
        self._threads = None if value is None else int(value)
        self._structure_changed = True

    @property
    def dt(self) -> float:
        """The Euler step in ms."""
        return self._dt

    @dt.setter
    def dt(self, value: float) -> None:
        if not (isinstance(value, (int, float, np.number)) and math.isfinite(value) and value > 0):
            raise ParameterError(f"Architecture: dt must be a finite number > 0 ms, got {value!r}")
        self._rebase_time()
        self._dt = float(value)
        self._structure_changed = True

    @property
    def time(self) -> float:
        """Simulated time in ms."""
        return self._time_base + (self.step_count - self._step_base) * self._dt

    def _rebase_time(self) -> None:
        self._time_base = self.time
        self._step_base = self.step_count

    # -- compiling and running -------------------------------------------------------------
    def _parts(self) -> Iterator[Parametrised]:
        for element in self._elements.values():
            yield element
            yield from element.nested_parts()
        for connection in self._connections:
            for c in connection.couplings:
                yield c
                yield from c.nested_parts()

    def _fingerprint(self) -> tuple[int, ...]:
        return tuple(p.revision for p in self._parts())

    def needs_compile(self) -> bool:
        """True when the structure or a parameter changed since the last compile."""
        if self._stepper is None or self._structure_changed:
            return True
        if modification_stamp() == self._compiled_stamp:
            return False
        return self._fingerprint() != self._compiled_fingerprint

    def compile(self) -> None:
        """Validate everything and build the stepper (done implicitly by ``run``)."""
        from .stepper import NumpyStepper

        for element in self._elements.values():
            element.validate()
        for connection in self._connections:
            self._check_shapes(connection)
        for element in self._elements.values():
            if element.kind == "processing":
                element.shape  # noqa: B018 - raises if its inputs do not fit
        self._warn_unconnected()
        warn_unstable(self)
        check_architecture(self, self.memory_limit)
        _limit_threads(self.blas_threads)
        if self.backend == "numba":
            from .numba_stepper import NumbaStepper

            self._stepper = NumbaStepper(self)
        else:
            self._stepper = NumpyStepper(self)
        self._structure_changed = False
        self._compiled_stamp = modification_stamp()
        self._compiled_fingerprint = self._fingerprint()

    def _warn_unconnected(self) -> None:
        used = {c.source.name for c in self._connections}
        for c in self._connections:
            for coupling in c.couplings:
                used.update(
                    e if isinstance(e, str) else e.name for e in coupling.referenced_elements()
                )
        for element in self._elements.values():
            if element.kind == "source" and element.name not in used:
                warnings.warn(
                    f"source '{element.name}' is connected to nothing and has no "
                    "effect; connect it or remove it",
                    UnconnectedSourceWarning,
                    stacklevel=3,
                )

    def run(self, steps: int | None = None, duration: float | None = None) -> Architecture:
        """Advance by ``steps`` Euler steps or by ``duration`` ms, from the current state.

        Raises :class:`DivergenceError` when a state became non-finite or exploded; states are
        checked every ``DIVERGENCE_CHECK_STEPS`` steps and at the end of a run of at least
        ``DIVERGENCE_CHECK_MIN_RUN`` steps (so a host loop of ``run(steps=1)`` stays cheap).
        """
        steps = whole_steps(steps, duration, self._dt)
        if self.needs_compile():
            self.compile()
        long_run = steps >= DIVERGENCE_CHECK_MIN_RUN
        while steps > 0:
            chunk = min(steps, DIVERGENCE_CHECK_STEPS)
            self._stepper.run(chunk)
            steps -= chunk
            unchecked = self.step_count - self._checked_step
            if unchecked >= DIVERGENCE_CHECK_STEPS or (steps == 0 and long_run):
                self.check_divergence()
        return self

    def check_divergence(self) -> None:
        """Raise :class:`DivergenceError` naming the elements whose state is non-finite or
        beyond ``DIVERGENCE_BOUND`` (``run`` does this; call it after stepping by hand)."""
        since, self._checked_step = self._checked_step, self.step_count
        check_states(self, since)

    def reset(self) -> None:
        """Return every element to its initial state, time to 0 and the generator to its seed."""
        for element in self._elements.values():
            if element.has_state:
                element._activation[...] = element.initial_activation()
            if hasattr(element, "_output") and element.kind == "field":
                element.sigmoid.apply(element._activation, out=element._output)
            if element.kind == "processing":
                element.reset()
        self.noise = NormalStream(self.seed)  # the seed may have changed since
        self.step_count = self._step_base = self._checked_step = 0
        self._time_base = 0.0
        for recorder in self._recorders:
            recorder.clear()

    def summary(self) -> str:
        """A few lines: elements with shapes, connections, dt."""
        lines = [
            f"Architecture: {len(self._elements)} elements, {len(self._connections)} "
            f"connections, dt = {self._dt} ms, seed = {self.seed}"
        ]
        for e in self._elements.values():
            lines.append(f"  {type(e).__name__:<16} {e.name:<32} {e.shape}")
        for c in self._connections:
            lines.append(f"  {c.describe()}")
        return "\n".join(lines)


_thread_limit = None


def _limit_threads(count: int | None) -> None:
    """Pin BLAS to ``count`` threads once per process (two threads on a busy two-core machine
    ran up to 1800x slower in measurements)."""
    global _thread_limit
    if count is None or _thread_limit is not None:
        return
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - declared dependency
        return
    _thread_limit = threadpool_limits(limits=count, user_api="blas")
