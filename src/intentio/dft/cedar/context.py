"""What the step table's hooks may ask about a cedar file while it loads (:class:`Context`),
and the role each step takes: element, coupling, group connector or unsupported."""

from __future__ import annotations

from dataclasses import dataclass, field

from .format import CedarFormatError, Graph, Step
from .steps import CedarStepType, lookup


@dataclass
class Context:
    """What the readers and routing hooks may ask about the file being loaded."""

    path: str
    graph: Graph
    element_steps: set[str] = field(default_factory=set)
    arriving: tuple[str, str] = ("", "")

    def row(self, name: str) -> CedarStepType | None:
        return lookup(self.graph.steps[name].type)

    def operands(self, name: str, slot: str | None) -> list[tuple[str, str]]:
        """(step, output slot) feeding ``name`` (on ``slot``, or on any slot)."""
        return [(s, ss) for s, ss, d, ds in self.graph.edges if d == name and slot in (None, ds)]

    def through_connectors(self, name: str, slot: str) -> tuple[str, str]:
        """The step output that reaches ``name.slot`` through group connectors, each fed by
        one connection (a connector passes its input on unchanged)."""
        seen = set()
        while self.graph.steps[name].kind == "connector" and name not in seen:
            seen.add(name)
            feeding = self.operands(name, None)
            if len(feeding) != 1:
                break
            name, slot = feeding[0]
        return name, slot

    def is_element_output(self, name: str, slot: str) -> bool:
        """True when ``name.slot`` is an element's output (what couplings may read each step),
        directly or through group connectors."""
        name, slot = self.through_connectors(name, slot)
        return name in self.element_steps and slot != "activation"

    def multiply_carrier(self, name: str, operands: list[tuple[str, str]]) -> int | None:
        """Which operand carries a product along its path (None: none can; see as_element)."""
        indirect = [i for i, o in enumerate(operands) if not self.is_element_output(*o)]
        if len(indirect) > 1:
            return None
        # all read each step: the first carries (0-D operands are scalars on either side),
        # which is the operand save_cedar writes first, so a round trip keeps the carrier
        return indirect[0] if indirect else 0

    def element_name(self, name: str, slot: str) -> str:
        """The element an output slot is read from: the step itself, or for an unsupported
        step with several output slots in use, its placeholder ``'step.slot'`` (seen through
        group connectors)."""
        name, slot = self.through_connectors(name, slot)
        if lookup(self.graph.steps[name].type) is None and len(out_slots(self.graph, name)) > 1:
            return f"{name}.{slot}"
        return name


def _role(ctx: Context, step: Step) -> str:
    """'element', 'coupling', 'connector' or 'unsupported'."""
    if step.kind == "connector":
        return "connector"
    row = lookup(step.type)
    if row is None:
        return "unsupported"
    if row.role in ("dynamic", "source") or row.element:
        return "element"
    if row.as_element is not None and row.as_element(ctx, step):
        return "element"
    return "coupling"


def decide_roles(ctx: Context) -> dict[str, str]:
    """The role of every step. A step whose row decides per instance (``as_element``) asks
    whether its operands are elements' outputs, so it is decided after the steps that are
    elements anyway, and again until no decision changes: an upstream step that becomes an
    element makes its output an element's output, whatever the order of steps in the file."""
    roles = {step.name: _role(ctx, step) for step in ctx.graph.steps.values()}
    ctx.element_steps |= {name for name, role in roles.items() if role == "element"}
    deciding = [
        step
        for step in ctx.graph.steps.values()
        if step.kind != "connector"
        and (row := lookup(step.type)) is not None
        and row.as_element is not None
        and row.role == "processing"
        and not row.element
    ]
    for _ in range(len(deciding) + 1):
        changed = False
        for step in deciding:
            role = _role(ctx, step)
            if role != roles[step.name]:
                roles[step.name], changed = role, True
                if role == "element":
                    ctx.element_steps.add(step.name)
                else:
                    ctx.element_steps.discard(step.name)
        if not changed:
            return roles
    raise CedarFormatError(f"{ctx.path}: processing steps decide their roles in a loop")


def out_slots(graph: Graph, name: str) -> list[str]:
    return list(dict.fromkeys(ss for s, ss, _, _ in graph.edges if s == name))


def element_slot(ctx: Context, name: str, slot: str, arriving: tuple[str, str]) -> str:
    """The element's input slot a path reaches: the cedar slot, or for a step with a slot per
    operand, ``operand i`` of the connection ``arriving`` (step, output slot) into it."""
    row = ctx.row(name)
    if row is None or not row.operand_slots:
        return slot
    return f"operand {ctx.operands(name, None).index(arriving)}"
