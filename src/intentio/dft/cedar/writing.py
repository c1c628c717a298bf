"""Writing an Architecture as a cedar file: elements and couplings are looked up in the step
table along their type's MRO; each coupling becomes a processing step; placeholders of
unsupported steps are written back as the steps they stand for."""

from __future__ import annotations

import os
from collections import Counter
from pathlib import Path

from ...atomic import atomic_path
from ..architecture import Architecture
from ..element import Element
from ..field import NeuralField
from .format import CedarFormatError, Obj
from .steps import SUM, input_collections, writer_for, written_slot
from .values import Pairs, encode


def _element_step(e: Element) -> tuple[str, dict, tuple[str, ...]]:
    found = writer_for(e)
    if found is None:
        raise CedarFormatError(
            f"element '{e.name}' ({type(e).__name__}) has no cedar step type; see "
            "intentio.dft.cedar.steps for the types cedar files can hold"
        )
    step_type, write, outputs = found
    return step_type, write(e), outputs


class _Writer:
    """Collects steps and connections of one file."""

    def __init__(self, architecture: Architecture) -> None:
        self.arch = architecture
        self.steps = Pairs()
        self.connections: list[dict] = []
        originals = architecture.metadata.get("cedar_steps") or {}
        self.placeholder_of = {
            element: (step, slot)
            for step, info in originals.items()
            for element, slot in info["outputs"].items()
        }
        self.originals = originals
        self.names: set[str] = set()

    def endpoint(self, name: str, read: str = "output") -> str:
        """'step.slot' of an element's output (or of a field's activation)."""
        if name in self.placeholder_of:
            step, slot = self.placeholder_of[name]
            return f"{step}.{slot}"
        element = self.arch[name]
        if isinstance(element, NeuralField):
            return f"{name}.{'activation' if read == 'activation' else 'sigmoided activation'}"
        return f"{name}.{_element_step(element)[2][0]}"

    def chain(self, label: str, source: str, read: str, couplings) -> str:
        """Steps for ``couplings`` from ``source``; the endpoint of what comes out."""
        current = self.endpoint(source, read)
        for k, coupling in enumerate(couplings):
            name = f"{label} [{k}] {type(coupling).__name__}"
            found = writer_for(coupling)
            if found is None:
                raise CedarFormatError(
                    f"coupling {type(coupling).__name__} on {label} has no cedar step type"
                )
            step_type, write, _ = found
            params, in_slot, out_slot, reads = write(coupling, name)
            self.add_step(step_type, params)
            self.connections.append({"source": current, "target": f"{name}.{in_slot}"})
            for other, slot in reads:
                self.connections.append(
                    {"source": self.endpoint(other), "target": f"{name}.{slot}"}
                )
            current = f"{name}.{out_slot}"
        return current

    def add_step(self, step_type: str, params) -> None:
        name = params.get("name")
        if name in self.names:
            raise CedarFormatError(
                f"two steps would be named '{name}' in the cedar file; rename the element"
            )
        self.names.add(name)
        self.steps.append((step_type, params))

    def target_of(self, step: str, slot: str, cedar_slot: str, summed: bool) -> str:
        """Where a path into ``step.slot`` ends: the cedar slot itself, or when ``summed``
        (several paths into a slot that takes one connection in cedar, or into one operand
        of a product) the terms of a Sum step that feeds it, which is what the engine does
        with them."""
        if not summed:
            return f"{step}.{cedar_slot}"
        name = f"{step} [{slot}] Sum"
        if name not in self.names:
            self.add_step(SUM, {"name": name})
            self.connections.append({"source": f"{name}.sum", "target": f"{step}.{cedar_slot}"})
        return f"{name}.terms"


def _operand_index(slot: str) -> int:
    """i of a Product's slot 'operand i'; 0 for any other slot."""
    head, _, number = slot.rpartition(" ")
    return int(number) if head == "operand" and number.isdigit() else 0


def save_cedar(architecture: Architecture, path: str | os.PathLike) -> Path:
    """Write ``architecture`` as a cedar file (atomically). Each coupling becomes a processing
    step named ``<source> -> <target> [i] [k] <Type>``; placeholders of unsupported steps are
    written back as those steps with their parameters and inputs. Several connections into a
    slot that takes one in cedar (all but a field's input, Sum's terms and ComponentMultiply's
    operands) arrive through a Sum step ``<target> [<slot>] Sum``. ``load_cedar`` reads the
    file back to the same architecture."""
    w = _Writer(architecture)
    for e in architecture.elements.values():
        if e.name in w.placeholder_of:
            continue
        step_type, params, _ = _element_step(e)
        w.add_step(step_type, params)
    for step, info in w.originals.items():
        # a step inside a group is known by its qualified name; the file written is flat
        w.add_step(
            info["type"], Obj([(k, step if k == "name" else v) for k, v in info["params"].items()])
        )
    paths = [
        (c.source.name, c.read, c.couplings, c.target.name, c.slot, f"[{index}]")
        for index, c in enumerate(architecture.connections)
    ] + [
        (i["source"], i["read"], i["couplings"], step, i["slot"], f"[in {k}]")
        for step, info in w.originals.items()
        for k, i in enumerate(info["inputs"])
    ]
    # a product's operands are numbered by the order of cedar's connections into it
    paths.sort(key=lambda path: _operand_index(path[4]))
    arriving = Counter((step, slot) for *_, step, slot, _ in paths)
    for source, read, couplings, step, slot, index in paths:
        if step in w.originals:
            collection = slot in w.originals[step].get("collections", (slot,))
            cedar_slot = slot
        else:
            collection = slot in input_collections(architecture[step])
            cedar_slot = written_slot(architecture[step], slot)
        end = w.chain(f"{source} -> {step} {index}", source, read, couplings)
        summed = arriving[(step, slot)] > 1 and not collection
        target = w.target_of(step, slot, cedar_slot, summed)
        w.connections.append({"source": end, "target": target})
    document = {
        "meta": {"format": "1"},
        "steps": w.steps,
        "triggers": {
            "cedar.processing.LoopedTrigger": {
                "name": "default trigger",
                "step size": f"{architecture.dt / 1000.0!r} s",
                "idle time": "1e-05 s",
                "simulated time": f"{architecture.dt / 1000.0!r} s",
                "loop mode": "Fixed",
                "listeners": [e.name for e in architecture.elements.values() if e.has_state],
            }
        },
        "connections": w.connections,
        "name": "root",
        "connectors": "",
        "is looped": "false",
    }
    target = Path(path)
    with atomic_path(target) as tmp:
        tmp.write_text(encode(document) + "\n", encoding="utf-8")
    return target
