"""Guards of a run: valid run() arguments and seeds, a warning where the Euler step is
unstable, and an error naming the element whose state diverged."""

from __future__ import annotations

import math
import warnings

import numpy as np

from .errors import DivergenceError, ParameterError, UnstableTimeStepWarning

# States are checked for divergence once per this many steps (a reduction over every state,
# about as cheap as one step, so it costs ~0.1 % of a run); a long run() goes in such chunks.
DIVERGENCE_CHECK_STEPS = 1000
DIVERGENCE_CHECK_MIN_RUN = 100  # a run() of at least this many steps is checked at its end
DIVERGENCE_BOUND = 1e6  # |u| beyond this is an explosion, not a dynamics of a field
TIME_SCALES = ("tau", "tau_build", "tau_decay")  # parameters the Euler step must not exceed


def check_seed(seed) -> int | None:
    """``seed`` as an int (or None), refusing negative and non-integer seeds."""
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ParameterError(
            f"Architecture: seed must be a non-negative integer or None, got {seed!r}"
        )
    return int(seed)


def whole_steps(steps, duration, dt: float) -> int:
    """Validated ``run()`` arguments as a number of steps."""
    if (steps is None) == (duration is None):
        raise ParameterError("run() needs exactly one of steps=... or duration=... (ms)")
    if duration is not None:
        if isinstance(duration, bool) or not isinstance(duration, (int, float, np.number)):
            raise ParameterError(f"run(duration={duration!r}): duration must be a number of ms")
        if not math.isfinite(duration) or duration < 0:
            raise ParameterError(f"run(duration={duration}): duration must be finite and >= 0")
        exact = duration / dt
        steps = round(exact)
        if not math.isclose(exact, steps, rel_tol=0, abs_tol=1e-9):
            raise ParameterError(
                f"run(duration={duration}) is not a whole number of "
                f"steps of dt={dt} ms; use a multiple of dt"
            )
    if (
        isinstance(steps, bool)
        or not isinstance(steps, (int, float, np.number))
        or not math.isfinite(steps)
        or int(steps) != steps
        or steps < 0
    ):
        raise ParameterError(f"run(steps={steps!r}): steps must be a non-negative integer")
    return int(steps)


def warn_unstable(architecture) -> None:
    """Warn for every element whose time scale is shorter than the Euler step."""
    dt = architecture.dt
    for element in architecture:
        for key in TIME_SCALES:
            tau = getattr(element, key, None) if key in element.parameters else None
            if tau is not None and dt > tau:
                warnings.warn(
                    f"'{element.name}': dt = {dt} ms is larger than its {key} = {tau} ms "
                    f"(dt/{key} = {dt / tau:.3g} > 1); the Euler step is unstable and the "
                    f"state will oscillate or diverge; use dt <= {tau} ms or a larger {key}",
                    UnstableTimeStepWarning,
                    stacklevel=4,
                )


def check_states(architecture, since: int) -> None:
    """Raise :class:`DivergenceError` if a state is non-finite or beyond the bound."""
    bad = []
    for element in architecture:
        state = element.__dict__.get("_activation") if element.has_state else None
        if state is None or not np.size(state):
            continue
        high, low = float(np.max(state)), float(np.min(state))
        if not (high <= DIVERGENCE_BOUND and -low <= DIVERGENCE_BOUND):  # NaN fails both
            bad.append((element, low if -low > high else high))
    if not bad:
        return
    element, value = bad[0]
    others = f" (and {len(bad) - 1} more element(s))" if len(bad) > 1 else ""
    scales = [f"{k} = {getattr(element, k)} ms" for k in TIME_SCALES if k in element.parameters]
    raise DivergenceError(
        f"'{element.name}'{others} diverged by t = {architecture.time:g} ms (between steps "
        f"{since} and {architecture.step_count}): its state reached {value:.3g} (|u| > "
        f"{DIVERGENCE_BOUND:g} or not finite) with dt = {architecture.dt} ms"
        + (f" and {', '.join(scales)}" if scales else "")
        + "; use a dt smaller than every time scale, or check the gains and inputs"
    )
