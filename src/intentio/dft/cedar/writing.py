"""Writing an Architecture as a cedar file: elements and couplings are looked up in the step
table along their type's MRO; each coupling becomes a processing step; placeholders of
unsupported steps are written back as the steps they stand for."""

from __future__ import annotations

import os
from pathlib import Path

from ...atomic import atomic_path
from ..architecture import Architecture
from ..element import Element
from ..field import NeuralField
from .format import CedarFormatError
from .steps import writer_for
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

    def endpoint(self, name: str, read: str = "output") -> str:
        """'step.slot' of an element's output (or of a field's activation)."""
        if name in self.placeholder_of:
            step, slot = self.placeholder_of[name]
            return f"{step}.{slot}"
        element = self.arch[name]
        if isinstance(element, NeuralField):
            return f"{name}.{'activation' if read == 'activation' else 'sigmoided activation'}"
        return f"{name}.{_element_step(element)[2][0]}"

    def chain(self, label: str, source: str, read: str, couplings, target: str) -> None:
        """Steps for ``couplings`` from ``source`` to the endpoint ``target``."""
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
            self.steps.append((step_type, params))
            self.connections.append({"source": current, "target": f"{name}.{in_slot}"})
            for other, slot in reads:
                self.connections.append(
                    {"source": self.endpoint(other), "target": f"{name}.{slot}"}
                )
            current = f"{name}.{out_slot}"
        self.connections.append({"source": current, "target": target})


def save_cedar(architecture: Architecture, path: str | os.PathLike) -> Path:
    """Write ``architecture`` as a cedar file (atomically). Each coupling becomes a processing
    step named ``<source> -> <target> [i] [k] <Type>``; placeholders of unsupported steps are
    written back as those steps with their parameters and inputs. ``load_cedar`` reads the
    file back to the same architecture."""
    w = _Writer(architecture)
    for e in architecture.elements.values():
        if e.name in w.placeholder_of:
            continue
        step_type, params, _ = _element_step(e)
        w.steps.append((step_type, params))
    for info in w.originals.values():
        w.steps.append((info["type"], info["params"]))
    for index, c in enumerate(architecture.connections):
        label = f"{c.source.name} -> {c.target.name} [{index}]"
        w.chain(label, c.source.name, c.read, c.couplings, f"{c.target.name}.{c.slot}")
    for step, info in w.originals.items():
        for k, i in enumerate(info["inputs"]):
            label = f"{i['source']} -> {step} [in {k}]"
            w.chain(label, i["source"], i["read"], i["couplings"], f"{step}.{i['slot']}")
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
