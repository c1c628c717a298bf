"""How much memory an architecture needs, and how much it may take.

The limit is a fraction of the memory available when it is asked for
(:data:`DEFAULT_FRACTION`), or what ``INTENTIO_MEMORY_LIMIT`` says: a number of bytes with an
optional unit (``500M``, ``8G``, ``1.5T``) or ``none`` for no limit. ``Architecture`` takes a
``memory_limit`` (bytes, or ``math.inf``) that overrides both.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Iterable

from .errors import MemoryLimitError, ParameterError

DEFAULT_FRACTION = 0.5  # leave room for the host program, plots and the rest of the machine
ENVIRONMENT = "INTENTIO_MEMORY_LIMIT"
# Arrays of an element's size a stepper holds for a stateful element: activation, output,
# input sum, noise, scratch, lateral interaction, complex FFT buffers (two floats each), and
# temporaries; 16 matches the 12.7 GB measured for a 10^8-neuron field.
STATE_ARRAYS = 16
SOURCE_ARRAYS = 2  # its value and the coupled copy arriving at the target
ALWAYS_ALLOWED = 64e6  # bytes; below this no limit is asked for (reading it costs ~30 us)
_UNITS = {"": 1, "k": 1e3, "m": 1e6, "g": 1e9, "t": 1e12}


def available_memory() -> float:
    """Bytes of memory available now (``inf`` if the system does not say)."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return float(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return math.inf


def parse_size(text: str) -> float:
    """``'8G'`` -> 8e9 bytes; ``'none'`` -> ``inf``."""
    text = text.strip().lower()
    if text in ("none", "inf", "unlimited"):
        return math.inf
    match = re.fullmatch(r"([0-9]*\.?[0-9]+)\s*([kmgt]?)b?", text)
    if not match:
        raise ParameterError(f"{ENVIRONMENT}={text!r} is not a size; write e.g. 500M, 8G or none")
    return float(match.group(1)) * _UNITS[match.group(2)]


def memory_limit(override: float | None = None) -> float:
    """The limit in bytes: ``override``, else ``INTENTIO_MEMORY_LIMIT``, else a fraction of
    the available memory."""
    if override is not None:
        return float(override)
    text = os.environ.get(ENVIRONMENT)
    if text:
        return parse_size(text)
    return DEFAULT_FRACTION * available_memory()


def format_bytes(count: float) -> str:
    """``1.6e9`` -> ``'1.6 GB'``."""
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if count >= scale:
            return f"{count / scale:.1f} {unit}"
    return f"{count:.0f} B"


def check_allocation(owner: str, sizes: Iterable[int], arrays: int, itemsize: int = 8) -> None:
    """Refuse an element of ``sizes`` before it allocates ``arrays`` arrays of that size."""
    count = math.prod(sizes)
    needed = float(count) * arrays * itemsize
    if needed < ALWAYS_ALLOWED and ENVIRONMENT not in os.environ:
        return
    limit = memory_limit()
    if needed > limit:
        raise MemoryLimitError(
            f"{owner}: {count:,} neurons need about {format_bytes(needed)}, more than the "
            f"memory limit of {format_bytes(limit)}; make it smaller or raise the limit "
            f"with {ENVIRONMENT} (e.g. {ENVIRONMENT}=64G)"
        )


def element_bytes(element, itemsize: int = 8) -> float:
    """About how many bytes a compiled stepper holds for ``element``."""
    count = float(math.prod(element.shape))
    if element.has_state:
        total = STATE_ARRAYS * count * itemsize
        if getattr(element, "convolution", None) == "dense":
            total += count * count * itemsize  # the N x N interaction matrix
        return total
    return SOURCE_ARRAYS * count * itemsize


def check_architecture(architecture, override: float | None = None) -> None:
    """Refuse to compile an architecture whose estimated memory exceeds the limit, naming its
    largest elements."""
    itemsize = architecture.dtype.itemsize
    sizes = {e.name: element_bytes(e, itemsize) for e in architecture}
    coupled = sum(2.0 * math.prod(c.target.shape) * itemsize for c in architecture.connections)
    needed = sum(sizes.values()) + coupled
    if needed < ALWAYS_ALLOWED and override is None and ENVIRONMENT not in os.environ:
        return
    limit = memory_limit(override)
    if needed <= limit:
        return
    largest = sorted(sizes, key=sizes.get, reverse=True)[:3]
    names = ", ".join(f"'{n}' {architecture[n].shape} ({format_bytes(sizes[n])})" for n in largest)
    raise MemoryLimitError(
        f"the architecture needs about {format_bytes(needed)} to run, more than the memory "
        f"limit of {format_bytes(limit)}; largest elements: {names}; make them smaller or "
        f"raise the limit with {ENVIRONMENT} (e.g. {ENVIRONMENT}=64G) or "
        "Architecture(memory_limit=...)"
    )
