"""Ports: how the agent's sub-networks name what they offer and what they take.

A sub-network builder (``build_perception(arch, params, prefix=...)``) returns a frozen handle
whose ``outputs`` and ``inputs`` map port names to :class:`OutputPort` / :class:`InputPort`.
Ports are names of elements, not relay fields: a relay would add a time constant of delay.
:func:`wire` is the one way sub-networks are connected to each other (``agent.py``); an error
names both ports.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from intentio.dft import Architecture, Connection, Coupling, WiringError


@dataclass(frozen=True)
class OutputPort:
    """What a sub-network offers: an element and what is read from it."""

    element: str
    read: str = "output"  # "output" (sigmoided) or "activation"
    shape: tuple[int, ...] = ()  # documented shape of the read-out


@dataclass(frozen=True)
class InputPort:
    """What a sub-network takes: an element's slot and the receiver's own couplings
    (gains, projections) that every incoming connection passes through last."""

    element: str
    slot: str = "input"
    couplings: tuple[Coupling, ...] = field(default_factory=tuple)
    shape: tuple[int, ...] = ()  # documented shape the source must have after its couplings


def wire(
    arch: Architecture, source: OutputPort, target: InputPort, *couplings: Coupling
) -> Connection:
    """Connect ``source`` to ``target``: the sender's ``couplings`` first (shape adaptation),
    then the receiver's own ones."""
    try:
        return arch.connect(
            source.element,
            target.element,
            *couplings,
            *target.couplings,
            read=source.read,
            slot=target.slot,
        )
    except WiringError as exc:
        raise WiringError(
            f"cannot wire port {source.element!r} ({source.read}) -> port {target.element!r} "
            f"({target.slot}): {exc}"
        ) from exc
