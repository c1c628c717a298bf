"""The conceptual structure: an action plan held as neural attractors (Sehring et al., 2024).

Built only from :mod:`intentio.dft` parts, following the reconstruction of MODEL.md section 3.3.
All element names start with ``concepts.``; sizes use N_A = max_actions, N_O = max_objects,
C_A = number of action concepts, C_O = number of object/relation concepts.

Plan memory (sub-threshold patterns set by :meth:`ConceptualStructure.load_plan`)
    ``plan.AC`` (C_A, N_A), ``plan.AT`` / ``plan.AR`` (N_A, N_O), ``plan.OC`` (C_O, N_O),
    ``plan.GR`` (N_A+1, N_A+1, the graph representation), ``plan.PRE`` (N_A+1, N_A),
    ``plan.REL`` (N_O, N_O), ``plan.complete_bias`` (0-D).

Node arrays (all AbsSigmoid, resting level -5)
    ``AC`` action concept x action, ``AT`` / ``AR`` action x target / reference object,
    ``OC`` object concept x object, ``DR`` dependency relation (row = predecessor, column =
    successor; row 0 = start, column 0 = end), ``DONE`` / ``LAST`` (N_A+1) memory of finished
    and of the most recently finished action (``LAST_0`` = at the start), ``ACOS`` (N_A) action
    condition of satisfaction, ``MATCH`` (N_A, N_O) role object found during an action, ``FOUND``
    (N_O) the perceptual match of the selected object, ``REL`` (N_O, N_O) which object a
    relational location is relative to.

Outputs for the rest of the agent (read their ``output``)
    ``production.action`` (C_A): the intended action concept (task input of the motor EB);
    ``production.object`` (C_O): the concepts of the searched object (colour/shape cues for
    perception, a relation selects its spatial template); ``target`` / ``reference`` (N_O): the
    object indices of the active action's roles (index-memory read-out); ``searched`` (N_O): the
    object index being searched; ``relative_to`` (N_O): the object a selected relational
    location is anchored at; ``complete`` (0-D): the plan is done.

Inputs from the rest of the agent (see :meth:`connect_match`, :meth:`connect_motor_cos`)
    the perceptual *match* (0-D; ANDed with the searched object index into ``FOUND``) and the
    motor *CoS* (0-D; ANDed with the active action index into ``ACOS``).

Beyond the paper: anchors first. ``KNOWN`` (N_O) remembers which objects were found (so index
memory holds their place); ``NEED`` (N_O) latches when a selected relational location is
anchored at an object not yet known, and selects that anchor for a search of its own (it is
not a role of the action, so its match does not count in ``MATCH``); once the anchor is known,
``NEED`` releases it and the relational location is selected again. Without it, "right of O2"
in an action performed before any action that searched O2 has no place to be read at.

Beyond the paper: general partial orders. A precondition node ``PRE[p, a]`` per plan edge
(MODEL.md 2.3) stays on until ``DONE_p``, and holds action ``a`` below threshold, so an action
after two others (a join) waits for both. When no action can start for a while (a branch waits
for another one), ``STALL`` rises and re-boosts (``RECALL``) the DR rows of all finished actions
and of the start, so every action whose predecessors are done becomes a candidate again.
Successors of the action that just finished keep their advantage (the row boost of ``LAST``),
which gives the paper's "A2 immediately follows A1".

Beyond the paper: putting off an action that cannot go on. A condition of dissatisfaction
(input ``dissatisfaction``, 0-D: in the agent, the relation network finding no place for a
relational location, or a search given up) AND the active action's index switch on ``ACOD``
(N_A), which latches ``DEFER`` (N_A). ``DEFER`` holds its action below threshold as an open
precondition does; with no action active, ``STALL`` re-boosts the rows of the finished actions
and another candidate starts. The next action's CoS releases every ``DEFER``, and the action put
off competes again on a table that action changed (layouts 10 and 16 of the trials: a red cube
the first search never inspected, found by the second; a place left of the plate found on the
second try).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from intentio.dft import (
    AbsSigmoid,
    Architecture,
    BoxKernel,
    ComponentMultiply,
    Element,
    ExternalInput,
    NeuralField,
    Projection,
    StaticGain,
    TimedBoost,
    WeightMatrix,
)
from intentio.plans import Plan, action_concepts, object_concepts

from .parameters import ConceptParameters
from .ports import InputPort, OutputPort

PREFIX = "concepts."


@dataclass
class ConceptualStructure:
    """The conceptual structure inside an architecture, with its plan-loading interface."""

    architecture: Architecture
    parameters: ConceptParameters
    action_concepts: tuple[str, ...]
    object_concepts: tuple[str, ...]
    plan: Plan | None = None
    action_index: dict[str, int] = field(default_factory=dict)  # name -> 0..N_A-1
    object_index: dict[str, int] = field(default_factory=dict)  # name -> 0..N_O-1

    def __getitem__(self, name: str) -> Element:
        return self.architecture[PREFIX + name]

    # -- plans ------------------------------------------------------------------------------
    def load_plan(self, plan: Plan) -> None:
        """Write ``plan`` into the plan memory as sub-threshold patterns."""
        p = self.parameters
        if len(plan.actions) > p.max_actions or len(plan.objects) > p.max_objects:
            raise ValueError(
                f"the plan needs {len(plan.actions)} actions and {len(plan.objects)} object "
                f"indices; this structure holds {p.max_actions} and {p.max_objects}"
            )
        self.plan = plan
        self.action_index = {a: i for i, a in enumerate(plan.actions)}
        self.object_index = {o: i for i, o in enumerate(plan.objects)}
        na, no = p.max_actions, p.max_objects
        m = p.plan_memory
        ac = np.zeros((len(self.action_concepts), na))
        at, ar = np.zeros((na, no)), np.zeros((na, no))
        oc = np.zeros((len(self.object_concepts), no))
        gr = np.zeros((na + 1, na + 1))
        pre = np.zeros((na + 1, na))
        rel = np.zeros((no, no))
        for name, spec in plan.objects.items():
            o = self.object_index[name]
            for concept in spec.concepts:
                oc[self.object_concepts.index(concept), o] = m
            if spec.anchor is not None:
                rel[o, self.object_index[spec.anchor]] = m
        for name, spec in plan.actions.items():
            a = self.action_index[name]
            ac[self.action_concepts.index(spec.concept), a] = m
            at[a, self.object_index[spec.target]] = m
            if spec.reference is not None:
                ar[a, self.object_index[spec.reference]] = m
            if not spec.after:
                gr[0, a + 1] = m
            for before in spec.after:
                gr[self.action_index[before] + 1, a + 1] = m
                pre[self.action_index[before] + 1, a] = p.precondition_gain
            if not plan.successors(name):
                gr[a + 1, 0] = m
        for key, value in (
            ("AC", ac),
            ("AT", at),
            ("AR", ar),
            ("OC", oc),
            ("GR", gr),
            ("PRE", pre),
            ("REL", rel),
        ):
            self[f"plan.{key}"].value = value
        self["plan.complete_bias"].value = 8.0 - 6.0 * len(plan.actions)
        self["plan.loaded"].value = self.parameters.start_strength

    # -- wiring to the rest of the agent ----------------------------------------------------
    @property
    def outputs(self) -> dict[str, OutputPort]:
        """Ports for the rest of the agent (see the module docstring for their meaning)."""
        ca, co = len(self.action_concepts), len(self.object_concepts)
        n_o = self.parameters.max_objects
        shapes = {
            "action": ("production.action", (ca,)),
            "object": ("production.object", (co,)),
            "target": ("target", (n_o,)),
            "reference": ("reference", (n_o,)),
            "searched": ("searched", (n_o,)),
            "relative_to": ("relative_to", (n_o,)),
            "complete": ("complete", ()),
        }
        return {k: OutputPort(PREFIX + name, shape=s) for k, (name, s) in shapes.items()}

    @property
    def inputs(self) -> dict[str, InputPort]:
        """``match`` (0-D perceptual match of the searched object), ``motor_cos`` (0-D
        motor condition of satisfaction of the active action) and ``dissatisfaction`` (0-D: the
        active action cannot go on)."""
        p = self.parameters
        return {
            "match": InputPort(PREFIX + "FOUND", couplings=(StaticGain(p.match_gain),)),
            "motor_cos": InputPort(PREFIX + "ACOS", couplings=(StaticGain(p.cos_gain),)),
            "dissatisfaction": InputPort(PREFIX + "ACOD", couplings=(StaticGain(p.cod_gain),)),
        }

    def connect_match(self, source: Element | str, *couplings) -> None:
        """The perceptual match for the searched object: a 0-D signal (the feature-match
        node) or one per object index (N_O); ``couplings`` shape it."""
        p = self.parameters
        self.architecture.connect(source, PREFIX + "FOUND", *couplings, StaticGain(p.match_gain))

    def connect_motor_cos(self, source: Element | str, *couplings) -> None:
        """The motor condition of satisfaction (0-D) for the active action."""
        p = self.parameters
        self.architecture.connect(source, PREFIX + "ACOS", *couplings, StaticGain(p.cos_gain))

    # -- read-outs (observation only) -------------------------------------------------------
    def active_actions(self) -> list[str]:
        """Actions whose index is supra-threshold now."""
        on = self["AC"].output.max(axis=0) > 0.5
        return [a for a, i in self.action_index.items() if on[i]]

    def selected_objects(self) -> list[str]:
        """Object indices supra-threshold in OC now."""
        on = self["OC"].output.max(axis=0) > 0.5
        return [o for o, i in self.object_index.items() if on[i]]

    def relative_object(self) -> str | None:
        """The object the selected relational location is anchored at (None if none)."""
        out = self["relative_to"].output
        names = [o for o, i in self.object_index.items() if out[i] > 0.5]
        return names[0] if len(names) == 1 else None

    def deferred_actions(self) -> list[str]:
        """Actions whose DEFER node is on (put off until another action completes)."""
        on = self["DEFER"].output > 0.5
        return [a for a, i in self.action_index.items() if on[i]]

    def done_actions(self) -> list[str]:
        """Actions whose DONE node is on."""
        on = self["DONE"].output[1:] > 0.5
        return [a for a, i in self.action_index.items() if on[i]]

    def produced_concepts(self) -> tuple[list[str], list[str]]:
        """(action concepts, object concepts) whose production nodes are on."""
        acts = [
            c for c, v in zip(self.action_concepts, self["production.action"].output) if v > 0.5
        ]
        objs = [
            c for c, v in zip(self.object_concepts, self["production.object"].output) if v > 0.5
        ]
        return acts, objs

    def is_complete(self) -> bool:
        """The 'plan complete' node is on."""
        return float(self["complete"].output) > 0.5


def build_conceptual_structure(
    architecture: Architecture,
    parameters: ConceptParameters | None = None,
) -> ConceptualStructure:
    """Add the conceptual structure to ``architecture`` (which it does not run)."""
    p = parameters or ConceptParameters()
    p.validate()
    na, no = p.max_actions, p.max_objects
    acts, objs = action_concepts(), object_concepts()
    ca, co = len(acts), len(objs)
    arch = architecture

    def node_array(name, sizes, tau=p.tau, self_excitation=0.0, noise=p.noise):
        kernels = []
        if self_excitation:
            kernels = [BoxKernel(self_excitation, widths=(1,) * len(sizes))]
        return arch.add(
            NeuralField(
                PREFIX + name,
                sizes=sizes,
                tau=tau,
                resting_level=p.resting_level,
                sigmoid=AbsSigmoid(beta=p.beta),
                lateral_kernels=kernels,
                input_noise_gain=noise,
            )
        )

    def plan_input(name, sizes):
        return arch.add(ExternalInput(PREFIX + "plan." + name, sizes=sizes))

    def connect(source, target, *couplings):
        arch.connect(PREFIX + source, PREFIX + target, *couplings)

    eye_a, eye_o = np.eye(na), np.eye(no)
    select_actions = np.hstack([np.zeros((na, 1)), eye_a])  # DR/DONE index a+1 -> action a
    to_rows = np.vstack([np.zeros((1, na)), eye_a])  # action a -> DONE/LAST index a+1
    first_only = np.zeros((na + 1, na + 1))
    first_only[0, 0] = 1.0

    # plan memory ------------------------------------------------------------------------------
    for name, sizes in (
        ("AC", (ca, na)),
        ("AT", (na, no)),
        ("AR", (na, no)),
        ("OC", (co, no)),
        ("GR", (na + 1, na + 1)),
        ("PRE", (na + 1, na)),
        ("REL", (no, no)),
    ):
        plan_input(name, sizes)
    plan_input("complete_bias", ()).value = -10.0  # no plan: never complete
    loaded = plan_input("loaded", ())
    # concept node arrays ----------------------------------------------------------------------
    node_array("AC", (ca, na))
    node_array("AT", (na, no))
    node_array("AR", (na, no))
    node_array("OC", (co, no))
    node_array("DR", (na + 1, na + 1))
    node_array("PRE", (na + 1, na), tau=p.tau_fast)
    node_array("REL", (no, no))
    node_array("DONE", (na + 1,), self_excitation=p.memory_self_excitation)
    node_array("LAST", (na + 1,), self_excitation=p.memory_self_excitation)
    node_array("RECALL", (na + 1,), tau=p.tau_fast)
    node_array("ACOS", (na,), tau=p.tau_fast)
    node_array("ACOD", (na,), tau=p.tau_fast)
    node_array("DEFER", (na,), self_excitation=p.memory_self_excitation)
    node_array("MATCH", (na, no), self_excitation=p.match_self_excitation)
    node_array("FOUND", (no,), tau=p.tau_fast)
    node_array("KNOWN", (no,), tau=p.tau_fast, self_excitation=p.memory_self_excitation)
    node_array("NEED", (no,), self_excitation=p.memory_self_excitation)
    node_array("START", (), self_excitation=p.memory_self_excitation)
    node_array("STALL", (), tau=p.stall_tau)
    node_array("complete", (), tau=p.tau_fast)
    node_array("production.action", (ca,), tau=p.tau_fast)
    node_array("production.object", (co,), tau=p.tau_fast)
    for name in ("target", "reference", "searched", "relative_to"):
        node_array(name, (no,), tau=p.tau_fast)
    start = arch.add(
        TimedBoost(
            PREFIX + "start",
            strength=p.start_strength,
            start=p.start_time,
            end=p.start_time + p.start_duration,
        )
    )
    recall_base = arch.add(ExternalInput(PREFIX + "recall_base", sizes=(na + 1,)))
    recall_base.value = np.eye(na + 1)[0] * p.recall_gain  # the start row counts as done
    for name in ("AC", "AT", "AR", "OC", "GR", "PRE", "REL"):
        target = "DR" if name == "GR" else name
        arch.connect(PREFIX + "plan." + name, PREFIX + target)

    # action index: excite own nodes, inhibit other actions' nodes, DR support, DONE, PRE ------
    index_weights = p.index_excitation * eye_a - p.index_inhibition * (1.0 - eye_a)
    action_max = Projection((None, 0), (na,), "max")  # P_a = max_c f(AC[c, a])
    column_max = Projection((None, 0), (na + 1,), "max")  # Col_c = max_r f(DR[r, c])
    for target, expand in (
        ("AC", Projection((1,), (ca, na))),
        ("AT", Projection((0,), (na, no))),
        ("AR", Projection((0,), (na, no))),
    ):
        connect("AC", target, action_max, WeightMatrix(index_weights), expand)
        connect("DONE", target, WeightMatrix(-p.done_inhibition * select_actions), expand)
        connect(
            "PRE",
            target,
            Projection((None, 0), (na,), "max"),
            StaticGain(-p.precondition_block),
            expand,
        )
        connect("DEFER", target, StaticGain(-p.defer_block), expand)
    # DR support reaches only the action concept bound to the index (gated by the plan
    # pattern): support plus index excitation would otherwise lift unbound concept nodes of
    # the candidate to threshold (-5 + 3 + 3); the roles follow through the index (AT, AR)
    connect(
        "DR",
        "AC",
        column_max,
        WeightMatrix(select_actions),
        Projection((1,), (ca, na)),
        ComponentMultiply(PREFIX + "plan.AC"),
        StaticGain(p.dr_support / p.plan_memory),
    )

    # objects: index competition, role support, found objects released ------------------------
    object_max = Projection((None, 0), (no,), "max")  # Q_o = max_k f(OC[k, o])
    object_weights = p.object_excitation * eye_o - p.object_inhibition * (1.0 - eye_o)
    spread_objects = Projection((1,), (co, no))
    connect("OC", "OC", object_max, WeightMatrix(object_weights), spread_objects)
    connect("AT", "OC", object_max, StaticGain(p.target_support), spread_objects)
    connect("AR", "OC", object_max, StaticGain(p.reference_support), spread_objects)
    connect("MATCH", "OC", object_max, StaticGain(-p.match_inhibition), spread_objects)

    # dependency relation: row boosts, persistent column inhibition -----------------------------
    rows = Projection((0,), (na + 1, na + 1))
    columns = Projection((1,), (na + 1, na + 1))
    connect("LAST", "DR", StaticGain(p.row_boost), rows)
    connect("RECALL", "DR", StaticGain(p.row_boost), rows)
    connect("DONE", "DR", StaticGain(-p.column_inhibition), columns)

    # memory of finished actions, and who finished last --------------------------------------
    connect("ACOS", "DONE", WeightMatrix(p.memory_self_excitation * to_rows))
    connect("ACOS", "LAST", WeightMatrix(p.memory_self_excitation * to_rows))
    others = -p.last_inhibition * np.vstack([np.ones((1, na)), 1.0 - eye_a])
    connect("AC", "LAST", action_max, WeightMatrix(others))
    # the start pulse and a loaded plan together switch on LAST_0 (the start row) and START
    for source in (start, loaded):
        arch.connect(source, PREFIX + "LAST", Projection((), (na + 1,)), WeightMatrix(first_only))
        arch.connect(source, PREFIX + "START")
    connect("DR", "LAST", column_max, WeightMatrix(p.memory_self_excitation * first_only))

    # conditions of satisfaction and found objects (ANDs) -------------------------------------
    connect("AC", "ACOS", action_max, StaticGain(p.cos_gain))
    connect("OC", "FOUND", object_max, StaticGain(p.match_gain))
    connect("FOUND", "MATCH", StaticGain(p.match_gain), Projection((1,), (na, no)))
    # only a role of the action counts as its match: an anchor searched on the way (below)
    # must not stand in for the relational reference it anchors
    connect("AT", "MATCH", StaticGain(p.match_gain))
    connect("AR", "MATCH", StaticGain(p.match_gain))
    connect(
        "DONE",
        "MATCH",
        WeightMatrix(-p.done_inhibition * select_actions),
        Projection((0,), (na, no)),
    )

    # putting off an action that cannot go on (beyond the paper)
    connect("AC", "ACOD", action_max, StaticGain(p.cod_gain))
    connect("ACOD", "DEFER", StaticGain(p.memory_self_excitation))
    connect("ACOS", "DEFER", Projection((None,), (), "sum"), Projection((), (na,)),
            StaticGain(-p.defer_release))  # fmt: skip

    # anchors first (beyond the paper): a relational location is read off its anchor's place
    # in index memory, which holds it only once the anchor was found. KNOWN_o latches the
    # first match of o; NEED_a latches while a location anchored at an unknown a is selected,
    # and selects a itself (through a's plan pattern only) until a is known.
    connect("FOUND", "KNOWN", StaticGain(p.known_gain))
    connect("relative_to", "NEED", StaticGain(p.need_gain))
    connect("KNOWN", "NEED", StaticGain(-p.need_release))
    connect(
        "NEED",
        "OC",
        spread_objects,
        ComponentMultiply(PREFIX + "plan.OC"),
        StaticGain(p.need_support / p.plan_memory),
    )

    # joins and waiting branches (beyond the paper) --------------------------------------------
    connect("START", "PRE", StaticGain(p.precondition_gain))
    connect("DONE", "PRE", StaticGain(-p.precondition_release), Projection((0,), (na + 1, na)))
    connect("START", "STALL", StaticGain(p.stall_drive))
    connect(
        "AC", "STALL", action_max, Projection((None,), (), "sum"), StaticGain(-p.stall_inhibition)
    )
    connect("STALL", "RECALL", StaticGain(p.recall_gain))
    connect("DONE", "RECALL", StaticGain(p.recall_gain))
    arch.connect(recall_base, PREFIX + "RECALL")

    # production and read-out nodes ------------------------------------------------------------
    g = p.production_gain
    connect("AC", "production.action", Projection((0, None), (ca,), "max"), StaticGain(g))
    connect("OC", "production.object", Projection((0, None), (co,), "max"), StaticGain(g))
    connect("AT", "target", object_max, StaticGain(g))
    connect("AR", "reference", object_max, StaticGain(g))
    connect("OC", "searched", object_max, StaticGain(g))
    connect("OC", "REL", object_max, StaticGain(3.0), Projection((0,), (no, no)))
    connect("REL", "relative_to", object_max, StaticGain(g))
    connect("DONE", "complete", Projection((None,), (), "sum"), StaticGain(6.0))
    arch.connect(PREFIX + "plan.complete_bias", PREFIX + "complete")
    return ConceptualStructure(arch, p, acts, objs)
