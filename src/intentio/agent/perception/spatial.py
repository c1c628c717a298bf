"""The table-plane half of perception: priority map, memory of what was seen, inhibition of
return, and the saccade behaviour that turns the priority peak into a fixation. See
:mod:`.network` for the whole picture and ``PerceptionParameters`` for the arithmetic."""

from __future__ import annotations

import numpy as np

from intentio.dft import ComponentMultiply, Convolution, ExternalInput, Preshape

from ..table_grid import TableGrid
from .parts import Parts, expand, gain, gauss, peak


def spot_lattice(grid: TableGrid, spacing: float, sigma: float) -> np.ndarray:
    """Unit Gaussian spots (``sigma`` in samples) on a square lattice of ``spacing`` metres
    over the table grid, the lattice centred on the table."""
    rows, cols = np.indices(grid.shape)
    out = np.zeros(grid.shape)
    step = spacing / grid.resolution
    centres_r = _centred(grid.rows, step)
    centres_c = _centred(grid.cols, step)
    for r in centres_r:
        for c in centres_c:
            out = np.maximum(out, np.exp(-((rows - r) ** 2 + (cols - c) ** 2) / (2 * sigma**2)))
    return out


def _centred(n: int, step: float) -> np.ndarray:
    count = max(1, int(n // step))
    return (n - 1) / 2 + (np.arange(count) - (count - 1) / 2) * step


def _add_selective(b: Parts, name: str) -> None:
    """A table-plane field that selects one candidate, also among small objects (per-sample
    global inhibition balanced for a peak's own samples by a broad excitation)."""
    p = b.p
    b.field(
        name,
        b.table,
        kernels=[
            gauss(p.priority_excitation, p.priority_sigma, 2),
            gauss(p.priority_broad_excitation, p.priority_broad_sigma, 2),
        ],
        glob=p.priority_global_inhibition,
        noise=p.priority_noise,
    )


def add_priority(b: Parts) -> None:
    """Priority map, the last view with its ``seen`` objects, the explore field and the IOR
    field with its trace (table plane)."""
    p, table = b.p, b.table
    _add_selective(b, "priority")
    # the table as it looked when last in view (beyond the paper): a trace that follows the
    # view (bare table -> ``last_view_bare``, an object -> 1 + that) and holds out of view, so
    # an object stays there after the camera has turned away, also one seen only in passing
    # (the placements' occupancy), and a place seen bare since is free again
    b.arch.add(Preshape(b.name("last_view"), table, p.trace_build, p.trace_decay))
    b.link("table.saliency", "last_view")
    b.link("table.view", "last_view", gain(p.last_view_bare))
    # where objects were when last seen (MODEL.md 4.1's spatial memory, minimal): the last
    # view's objects, an input-driven field, are the priority map's candidates. A trace of
    # the saliency alone never forgot: after a few transports it held every place an object
    # had passed through, and the priority map, its inhibition spread over all of them,
    # formed no peak (the search failed with the red cube in view: layout 3 of the trials)
    b.field("seen", table)
    b.link("last_view", "seen", gain(p.seen_gain))
    b.link("seen", "priority", gain(p.saliency_gain))
    # where the camera has never looked (beyond the paper): a lattice of spots over the table,
    # minus the trace of the table seen in view, selected one at a time by the explore field;
    # its peak is a weak candidate of the priority map, so with every visible candidate
    # inspected the search looks where it has not looked yet, and fails only when the whole
    # table has been in view
    b.arch.add(Preshape(b.name("viewed"), table, p.trace_build, p.viewed_decay))
    b.link("table.view", "viewed")
    lattice = b.arch.add(ExternalInput(b.name("explore.lattice"), table))
    lattice.value = spot_lattice(b.grid, p.explore_spacing, p.explore_sigma)
    _add_selective(b, "explore")  # as selective as the priority map
    b.link("explore.lattice", "explore", gain(p.explore_lattice_gain))
    b.link("viewed", "explore", gain(-p.explore_viewed_inhibition))
    b.link("explore", "priority", gain(p.explore_gain))
    b.link("table.guidance", "priority", gain(p.guidance_gain))
    b.field(
        "ior", table, tau=p.ior_tau, kernels=[gauss(p.ior_excitation, p.ior_excitation_sigma, 2)]
    )
    b.link("table.saliency", "ior", gain(p.ior_saliency_gain))
    b.arch.add(Preshape(b.name("ior.trace"), table, p.trace_build, p.ior_trace_decay))
    b.link("ior", "ior.trace")
    b.link("ior.trace", "ior", ComponentMultiply(b.name("search")), gain(p.ior_memory_gain))
    b.link("ior", "priority", Convolution([gauss(-p.ior_gain, p.ior_sigma, 2)]))
    b.link("attended_location", "ior", gain(p.ior_attended_gain))
    b.field("ior.near", table, tau=p.near_tau)
    b.link("attended_location", "ior.near", Convolution([gauss(p.near_gain, p.near_sigma, 2)]))


def add_saccade(b: Parts) -> None:
    """The saccade EB: intention node, target (intention) field, CoS field and node, and the
    stall field (a target the camera cannot fixate is inhibited)."""
    p, table = b.p, b.table
    b.node("saccade.intention")
    b.field(
        "saccade.target",
        table,
        tau=p.target_tau,
        kernels=[gauss(p.target_excitation, p.priority_sigma, 2)],
    )
    b.field(
        "saccade.cos_field", table, kernels=[gauss(p.cos_field_excitation, p.priority_sigma, 2)]
    )
    b.node("saccade.cos", self_excitation=p.cos_self_excitation)
    b.link("search", "saccade.intention", gain(p.task_gain))
    b.link("saccade.cos", "saccade.intention", gain(-p.cos_inhibition))
    b.link("priority", "saccade.target", gain(p.target_priority_gain))
    b.link("saccade.intention", "saccade.target", expand(table), gain(p.target_boost))
    b.link(
        "saccade.target",
        "saccade.cos_field",
        Convolution([gauss(p.cos_preshape_gain, p.cos_preshape_sigma, 2)]),
    )
    b.link("table.gaze", "saccade.cos_field", gain(p.gaze_amplitude))
    b.link("search", "saccade.cos", gain(p.cos_task_gain))
    b.link("saccade.intention", "saccade.cos", gain(p.cos_intention_gain))
    b.link("saccade.cos_field", "saccade.cos", peak(2), gain(p.cos_field_gain))
    b.link("camera_motion", "saccade.cos", gain(-p.motion_inhibition))
    b.field("saccade.stall", table, tau=p.stall_tau)
    b.link("saccade.target", "saccade.stall", gain(p.stall_target_gain))
    b.link("saccade.intention", "saccade.stall", expand(table), gain(p.stall_intention_gain))
    b.link("camera_motion", "saccade.stall", expand(table), gain(-p.motion_inhibition))
    b.link("saccade.stall", "ior", gain(p.stall_ior_gain))


def add_outcome(b: Parts) -> None:
    """What a mismatch does on the table (IOR grown over the attended object, attention and
    fixation released) and how the search ends (failure node; both ends stop saccading)."""
    p, table = b.p, b.table
    b.link(
        "mismatch",
        "ior",
        expand(table),
        ComponentMultiply(b.name("table.saliency")),
        ComponentMultiply(b.name("ior.near")),
        gain(p.ior_mismatch_gain),
    )
    b.link(
        "mismatch",
        "ior",
        expand(table),
        ComponentMultiply(b.name("table.gaze")),
        gain(p.ior_gaze_gain),
    )
    # a found object ends the search: its IOR is cleared (the trace decays while the IOR is
    # held down), so the next search may inspect every object again (closed loop)
    b.link("search_cos", "ior", expand(table), gain(-p.found_ior_reset))
    b.link("mismatch", "fvf", expand(b.fovea), gain(-p.release_inhibition))
    b.link("mismatch", "saccade.cos", gain(-p.release_inhibition))
    b.node("failure", tau=p.failure_tau, self_excitation=p.failure_self_excitation)
    b.link("search", "failure", gain(p.failure_task_gain))
    b.link("priority", "failure", peak(2), gain(-p.failure_candidate_inhibition))
    for done in ("search_cos", "failure"):
        b.link(done, "saccade.intention", gain(-p.done_inhibition))
