"""The engine's normal noise: an exact ziggurat over a counter-based generator.

Sample ``n`` of a stream depends only on the seed and ``n``: its 64 random bits are the
SplitMix64 output ``mix(key + (n + 1) * golden)`` (a strong 64-bit hash of a counter; the
SplitMix64 sequence passes BigCrush). The ziggurat (Marsaglia and Tsang, 256 layers) turns
them into a standard normal: 8 bits pick the layer, 1 the sign, 52 the position; about 99 % of
samples are accepted at once. The rare wedge and tail samples draw further bits from a second
counter stream keyed by ``n``, so every sample is a pure function of ``(seed, n)``.

So the stream is the same whichever code draws it and however it is cut into blocks: the numba
kernel (:mod:`intentio.dft.noise_kernels`) and the vectorised numpy code below implement the
same definition and agree to the last bit in practice (a 1-ulp difference of ``exp`` could only
flip a wedge test exactly on its boundary), so both backends agree to rounding error.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from .workers import worker_pool

LAYERS = 256
TAIL = 3.6541528853610088  # where the base layer's tail starts (256 layers)
AREA = 0.00492867323399  # the area of every layer
MANTISSA = float(1 << 52)
GOLDEN = np.uint64(0x9E3779B97F4A7C15)
MIX1, MIX2 = np.uint64(0xBF58476D1CE4E5B9), np.uint64(0x94D049BB133111EB)
SLOW_SALT = np.uint64(0xD1B54A32D192ED03)  # keys the second stream (wedge and tail draws)
EXTRA_PER_SAMPLE = np.uint64(64)  # counters of the second stream reserved per sample
U53 = 1.0 / 9007199254740992.0  # 2**-53


def _tables() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Acceptance bounds ``k`` (against the 52-bit position), widths ``w`` (per unit of
    position) and densities ``f`` at the layer edges."""
    k = np.zeros(LAYERS, dtype=np.uint64)
    w = np.zeros(LAYERS)
    f = np.zeros(LAYERS)
    edge = TAIL
    base = AREA / math.exp(-0.5 * edge * edge)  # the base strip's width, tail included
    k[0] = int(edge / base * MANTISSA)
    w[0] = base / MANTISSA
    w[-1] = edge / MANTISSA
    f[0] = 1.0
    f[-1] = math.exp(-0.5 * edge * edge)
    for i in range(LAYERS - 2, 0, -1):
        inner = math.sqrt(-2.0 * math.log(AREA / edge + math.exp(-0.5 * edge * edge)))
        k[i + 1] = int(inner / edge * MANTISSA)
        edge = inner
        f[i] = math.exp(-0.5 * edge * edge)
        w[i] = edge / MANTISSA
    return k, w, f


K_TABLE, W_TABLE, F_TABLE = _tables()
K_SIGNED = K_TABLE.astype(np.int64)  # the kernel compares signed positions (all < 2**52)
# the kernel's fast path indexes by the 9 low bits (layer, then sign): +-w and k per index
SIGNED_W = np.concatenate([W_TABLE, -W_TABLE])
SIGNED_K = np.concatenate([K_SIGNED, K_SIGNED])


def seed_key(seed: int | None) -> np.uint64:
    """The 64-bit key of a seed (None: from the operating system's entropy)."""
    if seed is None:
        seed = int(np.random.SeedSequence().entropy) & ((1 << 63) - 1)
    state = np.random.SeedSequence(int(seed)).generate_state(1, dtype=np.uint64)
    return np.uint64(state[0])


def _mix(z: np.ndarray) -> np.ndarray:
    with np.errstate(over="ignore"):
        z = (z ^ (z >> np.uint64(30))) * MIX1
        z = (z ^ (z >> np.uint64(27))) * MIX2
    return z ^ (z >> np.uint64(31))


def _counter(key: np.uint64, n: np.ndarray) -> np.ndarray:
    with np.errstate(over="ignore"):
        return key + (n + np.uint64(1)) * GOLDEN


def _extra_bits(key: np.uint64, n: np.ndarray, extra: np.ndarray) -> np.ndarray:
    with np.errstate(over="ignore"):
        return _mix(_counter(key ^ SLOW_SALT, n * EXTRA_PER_SAMPLE + extra))


def _uniform(bits: np.ndarray) -> np.ndarray:
    """53 bits as a uniform in (0, 1]."""
    return ((bits >> np.uint64(11)) + np.uint64(1)).astype(np.float64) * U53


def _fast(bits: np.ndarray):
    """The fast path of every sample: value, layer, sign and whether it is accepted."""
    layer = (bits & np.uint64(0xFF)).astype(np.intp)
    position = (bits >> np.uint64(9)) & np.uint64(0xFFFFFFFFFFFFF)
    x = position.astype(np.float64)
    x *= np.take(W_TABLE, layer)
    negative = (bits >> np.uint64(8)) & np.uint64(1)
    sign = negative.astype(np.float64)
    sign *= -2.0
    sign += 1.0
    x *= sign
    return x, layer, negative.astype(bool), position < np.take(K_TABLE, layer)


def fill_numpy(key: np.uint64, start: int, out: np.ndarray) -> None:
    """Samples ``start .. start + out.size - 1`` of the stream into ``out`` (numpy)."""
    flat = out.reshape(-1)
    n = np.arange(start, start + flat.size, dtype=np.uint64)
    x, layer, negative, accepted = _fast(_mix(_counter(key, n)))
    flat[...] = x
    pending = np.flatnonzero(~accepted)
    if pending.size:
        flat[pending] = _slow_numpy(key, n[pending], x[pending], layer[pending], negative[pending])


def _slow_numpy(key, n, x, layer, negative) -> np.ndarray:
    """Wedge and tail samples, all pending ones at once, draw for draw as the kernel does."""
    result = np.empty(n.size)
    extra = np.zeros(n.size, dtype=np.uint64)
    one = np.uint64(1)
    todo = np.arange(n.size)
    while todo.size:
        t = todo[layer[todo] == 0]  # the base layer's tail (Marsaglia's method)
        while t.size:
            a = -np.log(_uniform(_extra_bits(key, n[t], extra[t]))) / TAIL
            b = -np.log(_uniform(_extra_bits(key, n[t], extra[t] + one)))
            extra[t] += np.uint64(2)
            ok = b + b > a * a
            value = TAIL + a[ok]
            result[t[ok]] = np.where(negative[t[ok]], -value, value)
            t = t[~ok]
        w = todo[layer[todo] != 0]  # the wedge of the other layers
        u = _uniform(_extra_bits(key, n[w], extra[w]))
        extra[w] += one
        lw, xw = layer[w], x[w]
        ok = F_TABLE[lw] + u * (F_TABLE[lw - 1] - F_TABLE[lw]) < np.exp(-0.5 * xw * xw)
        result[w[ok]] = xw[ok]
        retry = w[~ok]  # rejected: fresh bits from the second stream, fast test first
        bits = _extra_bits(key, n[retry], extra[retry])
        extra[retry] += one
        xr, lr, nr, fast = _fast(bits)
        result[retry[fast]] = xr[fast]
        x[retry], layer[retry], negative[retry] = xr, lr, nr
        todo = retry[~fast]
    return result


SPLIT_FILL = 1 << 16  # from this many samples on, ``fill`` draws half of them on a worker


def _nothing() -> None:
    return None


class NormalStream:
    """A seeded stream of standard normal samples; ``fill(out)`` writes the next ``out.size``
    of them. The numba kernel is used when numba is installed, numpy otherwise; both give the
    same samples. ``reset()`` starts over. ``fill_ahead(out)`` draws the next samples on a
    worker thread while the caller goes on; every way of drawing gives the same samples."""

    def __init__(self, seed: int | None, use_numba: bool | None = None) -> None:
        self.key = seed_key(seed)
        self.position = 0
        self._kernel = None
        if use_numba is not False:
            try:
                from .noise_kernels import fill_kernel

                self._kernel = fill_kernel
            except ImportError:
                if use_numba:
                    raise
        self._tables = (K_SIGNED, W_TABLE, F_TABLE, SIGNED_W, SIGNED_K)

    def reset(self) -> None:
        """Back to the first sample."""
        self.position = 0

    def fill(self, out: np.ndarray) -> np.ndarray:
        """The next ``out.size`` samples into the C-contiguous array ``out`` (float64, or
        float32: the same samples rounded; large blocks: half on a worker thread, as the two
        halves do not depend on each other)."""
        flat = out.reshape(-1)
        if self._kernel is None:
            fill_numpy(self.key, self.position, out)
        elif flat.size >= SPLIT_FILL:
            half = flat.size // 2
            second = self._on_worker(self.position + half, flat[half:])
            self._kernel(self.key, np.uint64(self.position), flat[:half], *self._tables)
            second()
        else:
            self._kernel(self.key, np.uint64(self.position), flat, *self._tables)
        self.position += flat.size
        return out

    def fill_ahead(self, out: np.ndarray) -> Callable[[], None]:
        """Start drawing the next ``out.size`` samples into ``out`` on a worker thread and
        return the function that waits for them; ``out`` must not be touched before that.
        The position moves on at once, so later draws follow these. Without numba the
        samples are drawn at once."""
        if self._kernel is None:
            self.fill(out)
            return _nothing
        wait = self._on_worker(self.position, out.reshape(-1))
        self.position += out.size
        return wait

    def fill_columns(self, start: int, out: np.ndarray, columns: np.ndarray) -> None:
        """Write into some columns of the 2-D block ``out`` the samples that one ``fill`` of the
        whole block from sample ``start`` on would put there, leaving the other columns as they
        are; ``columns`` holds one ``(first column, count)`` per run. The position does not
        move: the caller that shares a block out between threads moves it past the block once."""
        if self._kernel is None:
            width = out.shape[1]
            for r in range(out.shape[0]):
                for c, n in columns:
                    fill_numpy(self.key, start + r * width + int(c), out[r, c : c + n])
            return
        from .noise_kernels import fill_columns_kernel

        fill_columns_kernel(self.key, np.uint64(start), out, columns, *self._tables)

    def _on_worker(self, start: int, flat: np.ndarray) -> Callable[[], None]:
        """Draw samples ``start ..`` into the 1-D ``flat`` on a worker thread."""
        job = worker_pool().submit(self._kernel, self.key, np.uint64(start), flat, *self._tables)
        return job.result
