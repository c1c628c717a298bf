"""Learnt connections: cedar's ``cedar.dynamics.HebbianConnection`` as a processing element.

cedar defines the step in ``cedar/dynamics/steps/HebbianConnection.cpp`` (class
``cedar::dyn::steps::HebbianConnection``, a looped step). It has three input slots,
``source node`` (s), ``target field`` (t) and ``reward signal`` (r, 0-D), and learns a weight
matrix ``W`` each Euler step, but only while all three are connected. With ``f``, ``g``, ``h``
its source, reward and target transfer functions, learning rate ``lambda`` (1/step) and the
time factor ``k``:

- Oja's rule, source a node (outstar; W has the target's shape):
  ``dW = k lambda f(s) g(r) (h(t) - W)``, read out ``W f(s)``;
- Oja's rule, target a node (instar; W has the source's shape):
  ``dW = k lambda h(t) g(r) (f(s) - W)``, read out ``sum(W f(s))``;
- Oja's rule, both 1-D (W is source x target; the reward only has to be connected):
  ``dW = k lambda (f(s) h(t)^T - W)``, read out ``s^T W`` (the raw source, as cedar does);
- the BCM rule (Law & Cooper 1994; 3-D source (x, y, feature) and target (x, y, d)):
  ``dW[x,y,f,d] = dt/tau_w lambda h (h - theta) f(s)[x,y,f] / theta`` while ``g(r) > 0.5``,
  ``theta <- max(theta + dt/tau_theta (h^2 - theta), theta_min)`` unless theta is fixed, read
  out ``out[x,y,d] = sum_f s[x,y,f] W[x,y,f,d]``.

``k = dt / tau`` for a time scale ``tau > 0`` (ms), ``k = dt/tau c + dt/tau_decay (1 - c)``
with a decay time scale as well (``c`` the learnt value: h(t), f(s) or f(s) h(t)), and ``k = 1``
(per step, whatever dt) when ``tau = 0``, cedar's default. With a fixed reward duration (ms),
learning stops once the reward signal has been on (``g(r) > 0``) for that long and resumes
after it went off. Weights start from cedar's "manual weights" Gauss (cyclic, over the target)
or else uniform in ``[weight init value, weight init noise]``, drawn from the architecture's
seed (cedar draws from the clock). The weights are updated before the read-out of the step.
"""

from __future__ import annotations

import zlib
from collections.abc import Sequence

import numpy as np

from .element import normalise_sizes
from .errors import ParameterError, ShapeMismatchError
from .processing import Inputs, Processing
from .sigmoids import HeavisideSigmoid, LinearSigmoid, Sigmoid

RULES = ("oja", "bcm")
BCM_REWARD_ON = 0.5  # cedar's fixed threshold on g(r) for a BCM update


def cedar_gauss_matrix(
    sizes: Sequence[int], amplitude: float, centers: Sequence[float], sigmas: Sequence[float]
) -> np.ndarray:
    """cedar's ``gaussMatrix(..., cyclic=true)``: a product of unnormalised Gaussians whose
    distances wrap round the side the centre is shifted away from (as cedar computes them)."""
    value = np.array(float(amplitude))
    for d, (n, c, s) in enumerate(zip(sizes, centers, sigmas)):
        rows = np.arange(n, dtype=float)
        position = rows - c
        shift = c - n / 2.0
        if shift > 0:
            position = np.where(rows - shift < 0, position + n, position)
        elif shift < 0:
            position = np.where(rows - shift >= n, position - n, position)
        g = np.exp(-(position**2) / (2.0 * s * s))
        value = value[..., None] * g.reshape((1,) * d + (n,))
    return value.reshape(tuple(sizes))


def _squeezed(shape: Sequence[int]) -> tuple[int, ...]:
    """A shape without its 1s (cedar's 1x1 and 0-D, n x 1 and n are one thing)."""
    return tuple(int(n) for n in shape if n != 1)


class HebbianConnection(Processing):
    """cedar's HebbianConnection (see the module docstring for the rules). Sizes are the
    declared ``source sizes``/``target sizes`` (``()`` for a node); times in ms; the
    ``learning_rate`` is per step when ``time_scale`` is 0, else per ``time_scale``."""

    input_slots = ("target field", "reward signal", "source node")
    required_slots = ()
    shape_slot = None
    # fmt: off
    parameters = (
        "source_sizes", "target_sizes", "rule", "learning_rate", "time_scale",
        "decay_time_scale", "source_sigmoid", "reward_sigmoid", "target_sigmoid",
        "fixed_reward_duration", "reward_duration", "manual_weights", "weight_amplitude",
        "weight_centers", "weight_sigmas", "weight_init_value", "weight_init_noise",
        "tau_weights", "tau_theta", "min_theta", "use_fixed_theta", "fixed_theta",
    )
    # fmt: on

    def __init__(
        self,
        name: str,
        source_sizes: Sequence[int] = (),
        target_sizes: Sequence[int] = (50,),
        rule: str = "oja",
        learning_rate: float = 0.01,
        time_scale: float = 0.0,
        decay_time_scale: float = 0.0,
        source_sigmoid: Sigmoid | None = None,
        reward_sigmoid: Sigmoid | None = None,
        target_sigmoid: Sigmoid | None = None,
        fixed_reward_duration: bool = False,
        reward_duration: float = 200.0,
        manual_weights: bool = False,
        weight_amplitude: float = 6.0,
        weight_centers: Sequence[float] = (),
        weight_sigmas: Sequence[float] = (),
        weight_init_value: float = 0.0,
        weight_init_noise: float = 0.001,
        tau_weights: float = 1.0,
        tau_theta: float = 10000.0,
        min_theta: float = 0.0,
        use_fixed_theta: bool = False,
        fixed_theta: float = 0.5,
    ) -> None:
        super().__init__(name)
        owner = f"HebbianConnection '{name}'"
        self.source_sizes = normalise_sizes(source_sizes, owner)
        self.target_sizes = normalise_sizes(target_sizes, owner)
        self.rule = rule
        self.learning_rate, self.time_scale = float(learning_rate), float(time_scale)
        self.decay_time_scale = float(decay_time_scale)
        self.source_sigmoid = source_sigmoid or HeavisideSigmoid(threshold=0.5)
        self.reward_sigmoid = reward_sigmoid or HeavisideSigmoid(threshold=0.5)
        self.target_sigmoid = target_sigmoid or LinearSigmoid()
        self.fixed_reward_duration = bool(fixed_reward_duration)
        self.reward_duration = float(reward_duration)
        self.manual_weights, self.weight_amplitude = bool(manual_weights), float(weight_amplitude)
        self.weight_centers = tuple(float(c) for c in weight_centers)
        self.weight_sigmas = tuple(float(s) for s in weight_sigmas)
        self.weight_init_value, self.weight_init_noise = (
            float(weight_init_value),
            float(weight_init_noise),
        )
        self.tau_weights, self.tau_theta = float(tau_weights), float(tau_theta)
        self.min_theta, self.use_fixed_theta = float(min_theta), bool(use_fixed_theta)
        self.fixed_theta = float(fixed_theta)
        object.__setattr__(self, "_weights", None)
        object.__setattr__(self, "_initial", None)
        object.__setattr__(self, "_theta", None)
        self._clear_reward_clock()
        self.validate()

    # -- shapes ------------------------------------------------------------------------------
    def validate(self) -> None:
        owner = f"HebbianConnection '{self.name}'"
        if self.rule not in RULES:
            raise ParameterError(f"{owner}: rule must be one of {RULES}, got {self.rule!r}")
        src, tgt = len(self.source_sizes), len(self.target_sizes)
        if self.rule == "oja" and src + tgt > 2:
            raise ParameterError(
                f"{owner}: Oja's rule connects a node to a field of up to 2-D or two 1-D fields "
                f"(cedar runs nothing else), got a {src}-D source and a {tgt}-D target"
            )
        if self.rule == "bcm" and not (
            src == tgt == 3 and self.source_sizes[:2] == self.target_sizes[:2]
        ):
            raise ParameterError(
                f"{owner}: the BCM rule needs a 3-D source and a 3-D target with the same first "
                f"two sizes, got {self.source_sizes} and {self.target_sizes}"
            )
        for key in ("time_scale", "decay_time_scale", "tau_weights", "tau_theta"):
            if getattr(self, key) < 0 or (key.startswith("tau") and getattr(self, key) == 0):
                raise ParameterError(f"{owner}: {key} must be > 0 (ms), got {getattr(self, key)}")

    @property
    def weight_shape(self) -> tuple[int, ...]:
        """Shape of W: target (outstar), source (instar), source x target, or (x, y, f, d)."""
        src, tgt = self.source_sizes, self.target_sizes
        if self.rule == "bcm":
            return (*src, tgt[2])
        if not src:
            return tgt
        if not tgt:
            return src
        return (*src, *tgt)

    def output_shape(self, shapes):
        for slot, sizes in (
            ("target field", self.target_sizes),
            ("source node", self.source_sizes),
        ):
            for arriving in shapes[slot]:
                if _squeezed(arriving) != _squeezed(sizes):
                    raise ShapeMismatchError(
                        f"HebbianConnection '{self.name}': its '{slot}' receives shape "
                        f"{tuple(arriving)} but its sizes are {sizes}; set the sizes to the "
                        "connected field's"
                    )
        if self.rule == "oja" and self.source_sizes and not self.target_sizes:
            return ()
        return self.target_sizes

    def input_shape_for(self, slot, output_shape):
        return {"target field": self.target_sizes, "source node": self.source_sizes}.get(slot, ())

    # -- state ---------------------------------------------------------------------------------
    @property
    def weights(self) -> np.ndarray:
        """The current weight matrix (cedar's ``weights`` buffer)."""
        if self._weights is None:
            self._initialise()
        return self._weights

    @property
    def theta(self) -> np.ndarray | None:
        """The BCM sliding thresholds (None for Oja's rule)."""
        return self._theta

    def _initial_weights(self) -> np.ndarray:
        shape = self.weight_shape
        if self.rule == "bcm":
            return np.zeros(shape)
        if not self.manual_weights:
            arch = self.architecture
            seed = None if arch is None or arch.seed is None else arch.seed
            name_key = zlib.crc32(self.name.encode("utf-8"))
            rng = np.random.default_rng(None if seed is None else [seed, name_key])
            drawn = rng.uniform(self.weight_init_value, self.weight_init_noise, size=shape)
            return np.array(drawn, dtype=float)
        tgt = self.target_sizes
        if tgt and len(self.weight_centers) == len(self.weight_sigmas) == len(tgt):
            if self.source_sizes:
                raise ParameterError(
                    f"HebbianConnection '{self.name}': manual Gauss weights between two 1-D "
                    "fields need one centre and sigma per weight dimension (cedar builds a "
                    "matrix of the wrong shape from target-sized ones)"
                )
            if any(s <= 0 for s in self.weight_sigmas):
                raise ParameterError(f"HebbianConnection '{self.name}': weight sigmas must be > 0")
            return cedar_gauss_matrix(
                tgt, self.weight_amplitude, self.weight_centers, self.weight_sigmas
            )
        weights = np.zeros(shape)
        weights.flat[0] = self.weight_amplitude  # cedar sets W(0, 0) otherwise
        return weights

    def _initialise(self) -> None:
        initial = self._initial_weights()
        object.__setattr__(self, "_initial", initial)
        object.__setattr__(self, "_weights", initial.copy())
        theta = None
        if self.rule == "bcm":
            theta = np.full(self.target_sizes, self.fixed_theta if self.use_fixed_theta else 0.5)
        object.__setattr__(self, "_theta", theta)
        self._clear_reward_clock()

    def _clear_reward_clock(self) -> None:
        object.__setattr__(self, "_rewarded", False)
        object.__setattr__(self, "_elapsed", 0)

    def prepare(self, dt: float) -> None:
        super().prepare(dt)
        if self._weights is None or self._weights.shape != self.weight_shape:
            self._initialise()  # a recompile keeps what was learnt

    def reset(self) -> None:
        object.__setattr__(self, "_weights", None)
        self._initialise()

    # -- one step ------------------------------------------------------------------------------
    def compute(self, inputs: Inputs, out: np.ndarray, dt: float) -> None:
        source = (
            inputs["source node"][0].reshape(self.source_sizes) if inputs["source node"] else None
        )
        target = (
            inputs["target field"][0].reshape(self.target_sizes) if inputs["target field"] else None
        )
        reward = (
            float(inputs["reward signal"][0].reshape(-1)[0]) if inputs["reward signal"] else None
        )
        connected = source is not None and target is not None and reward is not None
        if connected and self._learns_now(source, target, reward, dt):
            self._learn(source, target, reward, dt)
        if source is None:
            if not self.source_sizes and self.rule == "oja":
                out[...] = 0.0
                return
            source = np.zeros(self.source_sizes)
        out[...] = self._read_out(source).reshape(out.shape)

    def _learns_now(self, source, target, reward, dt) -> bool:
        """cedar's fixed-reward-duration clock (an int of ms, as cedar keeps it)."""
        if not self.fixed_reward_duration:
            return True
        if float(self.reward_sigmoid(np.array(reward))) > 0:
            if not self._rewarded:
                object.__setattr__(self, "_elapsed", 0)
                object.__setattr__(self, "_rewarded", True)
                both_nodes = not self.source_sizes and not self.target_sizes
                if (
                    both_nodes
                    and float(self.source_sigmoid(source)) < 0.5
                    and float(self.target_sigmoid(target)) < 0.5
                ):
                    object.__setattr__(self, "_rewarded", False)  # wait for either to be on
            object.__setattr__(self, "_elapsed", int(self._elapsed + dt))
        else:
            object.__setattr__(self, "_rewarded", False)
        return self._rewarded and self._elapsed < self.reward_duration

    def _time_factor(self, learnt: np.ndarray, dt: float):
        if self.time_scale > 0 and self.decay_time_scale > 0:
            return dt / self.time_scale * learnt + dt / self.decay_time_scale * (1.0 - learnt)
        if self.time_scale > 0:
            return dt / self.time_scale
        return 1.0

    def _learn(self, source, target, reward, dt) -> None:
        w, rate = self._weights, self.learning_rate
        f, h = self.source_sigmoid(source), self.target_sigmoid(target)
        g = float(self.reward_sigmoid(np.array(reward)))
        if self.rule == "bcm":
            theta = self._theta
            if g > BCM_REWARD_ON:
                hd, td = h[:, :, None, :], theta[:, :, None, :]
                w += dt / self.tau_weights * rate * hd * (hd - td) * (f[:, :, :, None] / td)
            if not self.use_fixed_theta:
                theta += dt / self.tau_theta * (h * h - theta)
                np.maximum(theta, self.min_theta, out=theta)
            return
        if not self.source_sizes:  # outstar (and node to node)
            w += self._time_factor(h, dt) * (rate * float(f) * g * (h - w))
        elif not self.target_sizes:  # instar
            w += self._time_factor(f, dt) * (rate * float(h) * g * (f - w))
        else:
            combined = np.multiply.outer(f, h)
            w += self._time_factor(combined, dt) * (rate * (combined - w))

    def _read_out(self, source: np.ndarray) -> np.ndarray:
        w = self._weights
        if self.rule == "bcm":
            return np.matmul(source[:, :, None, :], w)[:, :, 0, :]  # per (x, y): s^T W
        if not self.source_sizes:
            return w * float(self.source_sigmoid(source))
        if not self.target_sizes:
            return np.array(np.sum(w * self.source_sigmoid(source)))
        return source @ w

    def nested_parts(self):
        return [self.source_sigmoid, self.reward_sigmoid, self.target_sigmoid]
