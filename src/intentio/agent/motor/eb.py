"""The elementary-behaviour template (MODEL.md 2.1-2.3): one builder per behaviour, plus the
precondition and competition nodes that order behaviours.

A behaviour ``<prefix>`` has three nodes: ``<prefix>intention`` (on while the task is on and
the behaviour is not done), ``<prefix>cos`` (primed by the intention, on when its condition is
sensed) and ``<prefix>cos_memory`` (latched by the CoS for as long as the task stays on; it
switches the intention off). The task is the output of another element: the parent's intention
node, or, for a top behaviour, the behaviour's own ``<prefix>task`` node (input port ``task``).
What the intention does (boost a field) and what its condition is (a CoS field's maximum, a
child's CoS memory) is wired by the caller through the handle's ports.
"""

from __future__ import annotations

from dataclasses import dataclass

from intentio.dft import AbsSigmoid, Architecture, GaussKernel, NeuralField, StaticGain

from ..parameters import BehaviourParameters
from ..ports import InputPort, OutputPort


@dataclass(frozen=True)
class Behaviour:
    """Handle of one elementary behaviour.

    inputs: ``condition`` (0-D, the sensed condition of satisfaction, 0..1), ``veto`` (0-D,
    inhibits the CoS node; the sender gives the gain) and, for a top behaviour, ``task`` (0-D).
    outputs: ``intention``, ``cos``, ``cos_memory`` (0-D node outputs).
    """

    prefix: str
    task: str  # element whose output is this behaviour's task input
    inputs: dict[str, InputPort]
    outputs: dict[str, OutputPort]

    @property
    def intention(self) -> str:
        """Name of the intention node."""
        return self.prefix + "intention"

    @property
    def cos(self) -> str:
        """Name of the CoS node."""
        return self.prefix + "cos"

    @property
    def memory(self) -> str:
        """Name of the CoS memory node."""
        return self.prefix + "cos_memory"


def _node(arch: Architecture, p: BehaviourParameters, name: str, tau: float, self_exc: float):
    kernels = [GaussKernel(self_exc, sigmas=())] if self_exc else []
    return arch.add(
        NeuralField(
            name,
            tau=tau,
            resting_level=p.resting_level,
            sigmoid=AbsSigmoid(beta=p.beta),
            lateral_kernels=kernels,
            input_noise_gain=p.noise,
        )
    )


def build_behaviour(
    arch: Architecture,
    params: BehaviourParameters | None = None,
    prefix: str = "behaviour.",
    task: str | None = None,
) -> Behaviour:
    """Add one elementary behaviour under ``prefix``; ``task`` names the element whose output
    is its task input (None: a task node of its own, input port ``task``)."""
    p = params or BehaviourParameters()
    inputs: dict[str, InputPort] = {}
    if task is None:
        task = prefix + "task"
        _node(arch, p, task, p.tau_task, 0.0)
        inputs["task"] = InputPort(task, couplings=(StaticGain(p.task_node_gain),))
    intention = _node(arch, p, prefix + "intention", p.tau_intention, p.intention_self)
    cos = _node(arch, p, prefix + "cos", p.tau_cos, 0.0)
    memory = _node(arch, p, prefix + "cos_memory", p.tau_memory, p.memory_self)
    arch.connect(task, intention, StaticGain(p.task_to_intention))
    arch.connect(memory, intention, StaticGain(-p.memory_to_intention))
    arch.connect(task, cos, StaticGain(p.task_to_cos))
    arch.connect(intention, cos, StaticGain(p.intention_to_cos))
    arch.connect(task, memory, StaticGain(p.task_to_memory))
    arch.connect(cos, memory, StaticGain(p.cos_to_memory))
    inputs["condition"] = InputPort(cos.name, couplings=(StaticGain(p.condition_to_cos),))
    inputs["veto"] = InputPort(cos.name)
    outputs = {
        "intention": OutputPort(intention.name),
        "cos": OutputPort(cos.name),
        "cos_memory": OutputPort(memory.name),
    }
    return Behaviour(prefix, task, inputs, outputs)


def add_precondition(
    arch: Architecture,
    params: BehaviourParameters | None,
    name: str,
    task: str,
    before: Behaviour,
    after: Behaviour,
) -> str:
    """``before`` must be done before ``after`` starts (Richter's precondition node): the node
    is on inside ``task`` until ``before``'s CoS memory is on, and holds ``after``'s intention
    off meanwhile. Returns the node's name."""
    p = params or BehaviourParameters()
    node = _node(arch, p, name, p.tau_precondition, p.precondition_self)
    arch.connect(task, node, StaticGain(p.precondition_task))
    arch.connect(before.memory, node, StaticGain(-p.precondition_release))
    arch.connect(node, after.intention, StaticGain(-p.precondition_block))
    return node.name


def add_competition(
    arch: Architecture,
    params: BehaviourParameters | None,
    name: str,
    task: str,
    winner: Behaviour,
    loser: Behaviour,
) -> str:
    """``winner`` suppresses ``loser`` while it intends (Richter's competition node: on with
    the task AND the winner's intention). Returns the node's name."""
    p = params or BehaviourParameters()
    node = _node(arch, p, name, p.tau_competition, p.competition_self)
    arch.connect(task, node, StaticGain(p.competition_task))
    arch.connect(winner.intention, node, StaticGain(p.competition_intention))
    arch.connect(node, loser.intention, StaticGain(-p.competition_block))
    return node.name
