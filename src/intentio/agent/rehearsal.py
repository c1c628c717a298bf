"""Mental simulation of a plan: the conceptual structure with neural stand-ins for perception
and motor (the paper's discussion asks for such "acting out" without a body).

The stand-ins are node arrays too: ``rehearsal.search`` (N_O) rises while an object index is
searched and reports its match after ~0.35 s; ``rehearsal.execute`` (0-D) reports the motor CoS
~0.25 s after the target and the reference of the active action were both found. The Python
loop only runs the dynamics and watches read-outs to report what happened.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from intentio.dft import AbsSigmoid, Architecture, NeuralField, Projection, StaticGain
from intentio.plans import Plan

from .concepts import PREFIX, ConceptualStructure, build_conceptual_structure
from .parameters import ConceptParameters

OBSERVE_EVERY = 10.0  # ms between looks at the read-outs


@dataclass
class RehearsalParameters:
    """Timing of the stand-ins."""

    search_tau: float = 200.0  # match ~0.36 s after an object index is selected
    execute_tau: float = 100.0  # motor CoS ~0.24 s after both roles were found
    noise: float = 0.5


@dataclass
class Rehearsal:
    """What one simulated performance did."""

    seed: int
    order: list[str]  # actions in the order they were completed
    complete: bool
    sim_time_ms: float
    objects: dict[str, list[str]] = field(default_factory=dict)  # per action, selection order
    started_ms: dict[str, float] = field(default_factory=dict)
    finished_ms: dict[str, float] = field(default_factory=dict)
    max_simultaneous_actions: int = 0
    anchors: dict[str, str] = field(default_factory=dict)  # location -> object it was read at
    active_at_end: list[str] = field(default_factory=list)
    searched_at_end: list[str] = field(default_factory=list)

    def as_json(self) -> dict:
        """The record printed by ``intentio plan rehearse --json``."""
        out = {
            "seed": self.seed,
            "order": self.order,
            "complete": self.complete,
            "sim_time_ms": round(self.sim_time_ms, 3),
        }
        if not self.complete:
            out["active_actions"] = self.active_at_end
            out["searched_objects"] = self.searched_at_end
        return out


def add_stand_ins(
    structure: ConceptualStructure, parameters: RehearsalParameters | None = None
) -> None:
    """Wire the neural stand-ins for perception and motor to ``structure``."""
    r = parameters or RehearsalParameters()
    arch = structure.architecture
    p = structure.parameters
    no = p.max_objects
    search = arch.add(
        NeuralField(
            "rehearsal.search",
            sizes=(no,),
            tau=r.search_tau,
            sigmoid=AbsSigmoid(beta=p.beta),
            input_noise_gain=r.noise,
        )
    )
    execute = arch.add(
        NeuralField(
            "rehearsal.execute",
            tau=r.execute_tau,
            sigmoid=AbsSigmoid(beta=p.beta),
            input_noise_gain=r.noise,
        )
    )
    arch.connect(PREFIX + "OC", search, Projection((None, 0), (no,), "max"), StaticGain(6.0))
    structure.connect_match(search)  # one match signal per object index
    # -5 + 2 per found role + 1.5 while an action concept is produced: on only with both roles
    arch.connect(
        PREFIX + "MATCH",
        execute,
        Projection((None, 0), (no,), "max"),
        Projection((None,), (), "sum"),
        StaticGain(2.0),
    )
    arch.connect(
        PREFIX + "production.action", execute, Projection((None,), (), "max"), StaticGain(1.5)
    )
    structure.connect_motor_cos(execute)


def rehearsal_architecture(
    plan: Plan,
    seed: int = 0,
    parameters: ConceptParameters | None = None,
    stand_ins: RehearsalParameters | None = None,
    backend: str | None = None,
) -> ConceptualStructure:
    """An architecture with the conceptual structure, ``plan`` loaded, and the stand-ins."""
    p = parameters or ConceptParameters()
    arch = Architecture(dt=p.dt, seed=seed, backend=backend)
    structure = build_conceptual_structure(arch, p)
    add_stand_ins(structure, stand_ins)
    structure.load_plan(plan)
    return structure


def rehearse(
    plan: Plan,
    seed: int = 0,
    parameters: ConceptParameters | None = None,
    stand_ins: RehearsalParameters | None = None,
    time_limit_ms: float | None = None,
    backend: str | None = None,
) -> Rehearsal:
    """Run the plan once; stop when the 'complete' node is on or at ``time_limit_ms``."""
    structure = rehearsal_architecture(plan, seed, parameters, stand_ins, backend)
    return watch(structure, seed, time_limit_ms)


def watch(
    structure: ConceptualStructure, seed: int = 0, time_limit_ms: float | None = None
) -> Rehearsal:
    """Run an architecture holding a plan and report what the dynamics did."""
    arch, plan = structure.architecture, structure.plan
    limit = time_limit_ms or 3000.0 + 4000.0 * len(plan.actions)
    result = Rehearsal(seed, [], False, 0.0, {a: [] for a in plan.actions})
    settle = 0.0
    while arch.time < limit:
        arch.run(duration=OBSERVE_EVERY)
        active = structure.active_actions()
        result.max_simultaneous_actions = max(result.max_simultaneous_actions, len(active))
        for a in active:
            result.started_ms.setdefault(a, arch.time)
            for o in structure.selected_objects():
                if o not in result.objects[a]:
                    result.objects[a].append(o)
                if plan.objects[o].is_location and o not in result.anchors:
                    anchor = structure.relative_object()
                    if anchor is not None:
                        result.anchors[o] = anchor
        for a in structure.done_actions():
            if a not in result.finished_ms:
                result.finished_ms[a] = arch.time
                result.order.append(a)
        if structure.is_complete():
            settle += OBSERVE_EVERY
            if settle >= 200.0:  # watch a little longer: nothing may start after the end
                result.complete = True
                break
    result.sim_time_ms = arch.time
    result.active_at_end = structure.active_actions()
    result.searched_at_end = structure.selected_objects()
    return result
