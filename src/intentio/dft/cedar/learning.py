"""Reader and writer of cedar's ``cedar.dynamics.HebbianConnection`` (a row of the step
table; the element is :class:`intentio.dft.learning.HebbianConnection`)."""

from __future__ import annotations

from ..learning import HebbianConnection
from ..sigmoids import HeavisideSigmoid, LinearSigmoid
from .format import CedarFormatError, Obj, Step
from .values import _flag, _list, _numbers, _s, _sigmoid, _sigmoid_json

RULE_IN = {"Oja's Rule": "oja", "BCM Rule": "bcm"}
RULE_OUT = {v: k for k, v in RULE_IN.items()}
# cedar's current key, then the names it still reads (addDeprecatedName)
SIZE_KEYS = {
    "source": (("source dimension", "input dimension"), ("source sizes", "input sizes")),
    "target": (
        ("target dimension", "association dimension"),
        ("target sizes", "association sizes"),
    ),
}
DEFAULT_SIZES = {"source": (50,), "target": (50, 50)}  # cedar's constructor defaults


def _first(params: Obj, keys: tuple[str, ...]):
    for key in keys:
        if key in params:
            return params.get(key)
    return None


def _side_sizes(step: Step, side: str, where: str) -> tuple[int, ...]:
    dim_keys, size_keys = SIZE_KEYS[side]
    dims, sizes = _first(step.params, dim_keys), _first(step.params, size_keys)
    if dims is None and sizes is None:
        return DEFAULT_SIZES[side]
    values = tuple(int(v) for v in _numbers(sizes, f"{where} '{size_keys[0]}'"))
    if dims is not None and int(float(dims)) != len(values):
        raise CedarFormatError(
            f"{where}: '{dim_keys[0]}' is {dims} but '{size_keys[0]}' has {len(values)} "
            "entries; give one size per dimension"
        )
    return values


def _float(params: Obj, key: str, default: float, where: str) -> float:
    value = params.get(key, default)
    try:
        return float(value)
    except (TypeError, ValueError):
        raise CedarFormatError(f"{where}: '{key}' should be a number, got {value!r}") from None


def read_hebbian_connection(step: Step, path: str) -> HebbianConnection:
    """cedar.dynamics.HebbianConnection with every parameter cedar writes."""
    where = f"{path}: step '{step.name}'"
    p = step.params
    rule = p.get("learning rule", "Oja's Rule")
    if rule not in RULE_IN:
        raise CedarFormatError(
            f"{where}: learning rule {rule!r} is not known; use one of {sorted(RULE_IN)}"
        )
    bcm = p.get("BCM Parameters")
    bcm = bcm if isinstance(bcm, Obj) else Obj([])
    return HebbianConnection(
        step.name,
        source_sizes=_side_sizes(step, "source", where),
        target_sizes=_side_sizes(step, "target", where),
        rule=RULE_IN[rule],
        learning_rate=_float(p, "learning rate", 0.01, where),
        time_scale=_float(p, "time scale", 0.0, where),
        decay_time_scale=_float(p, "time scale decay", 0.0, where),
        source_sigmoid=_sigmoid(
            p.get("f (source sigmoid)"),
            f"{where} 'f (source sigmoid)'",
            HeavisideSigmoid(threshold=0.5),
        ),
        reward_sigmoid=_sigmoid(
            p.get("g (reward sigmoid)"),
            f"{where} 'g (reward sigmoid)'",
            HeavisideSigmoid(threshold=0.5),
        ),
        target_sigmoid=_sigmoid(
            p.get("h (target sigmoid)"), f"{where} 'h (target sigmoid)'", LinearSigmoid()
        ),
        fixed_reward_duration=_flag(p.get("fixed reward duration", "false")),
        reward_duration=_float(p, "reward duration", 200.0, where),
        manual_weights=_flag(p.get("manual weights", "false")),
        weight_amplitude=_float(p, "weight amplitude", 6.0, where),
        weight_centers=_numbers(p.get("weight centers"), f"{where} 'weight centers'"),
        weight_sigmas=_numbers(p.get("weight sigmas"), f"{where} 'weight sigmas'"),
        weight_init_value=_float(p, "weight init value", 0.0, where),
        weight_init_noise=_float(p, "weight init noise", 0.001, where),
        tau_weights=_float(bcm, "tau weights", 1.0, where),
        tau_theta=_float(bcm, "tau theta", 10000.0, where),
        min_theta=_float(bcm, "min theta value", 0.0, where),
        use_fixed_theta=_flag(bcm.get("use fixed theta", "false")),
        fixed_theta=_float(bcm, "fixed theta value", 0.5, where),
    )


def write_hebbian_connection(e: HebbianConnection) -> dict:
    def flag(v: bool) -> str:
        return "true" if v else "false"

    return {
        "name": e.name,
        "learning rule": RULE_OUT[e.rule],
        "time scale": _s(e.time_scale),
        "time scale decay": _s(e.decay_time_scale),
        "source dimension": str(len(e.source_sizes)),
        "source sizes": _list(e.source_sizes),
        "target dimension": str(len(e.target_sizes)),
        "target sizes": _list(e.target_sizes),
        "learning rate": _s(e.learning_rate),
        "f (source sigmoid)": _sigmoid_json(e.source_sigmoid),
        "g (reward sigmoid)": _sigmoid_json(e.reward_sigmoid),
        "h (target sigmoid)": _sigmoid_json(e.target_sigmoid),
        "fixed reward duration": flag(e.fixed_reward_duration),
        "reward duration": _s(e.reward_duration),
        "manual weights": flag(e.manual_weights),
        "weight centers": _list(e.weight_centers),
        "weight sigmas": _list(e.weight_sigmas),
        "weight amplitude": _s(e.weight_amplitude),
        "weight init value": _s(e.weight_init_value),
        "weight init noise": _s(e.weight_init_noise),
        "BCM Parameters": {
            "tau weights": _s(e.tau_weights),
            "tau theta": _s(e.tau_theta),
            "min theta value": _s(e.min_theta),
            "use fixed theta": flag(e.use_fixed_theta),
            "fixed theta value": _s(e.fixed_theta),
        },
    }
