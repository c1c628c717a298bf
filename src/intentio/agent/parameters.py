"""Named parameters of the agent's sub-networks, one dataclass per sub-network.

Values start from the reconstruction in ``shared/docs/MODEL.md`` section 3.3 (simulated there,
behaving as the paper describes); changes and additions are noted next to the value.
"""

from __future__ import annotations

from dataclasses import dataclass

from intentio.plans.io import DEFAULT_MAX_ACTIONS, DEFAULT_MAX_OBJECTS


@dataclass
class ConceptParameters:
    """The conceptual structure (MODEL.md 3.3). Times in ms, gains in activation units."""

    max_actions: int = DEFAULT_MAX_ACTIONS  # N_A action indices (DR is (N_A+1)^2)
    max_objects: int = DEFAULT_MAX_OBJECTS  # N_O object indices (objects + locations)
    dt: float = 2.0
    resting_level: float = -5.0
    tau: float = 50.0  # concept node arrays (AC, AT, AR, OC, DR, MATCH...)
    tau_fast: float = 20.0  # action CoS, production and read-out nodes
    noise: float = 0.5  # input noise gain; breaks the symmetry between equal candidates
    beta: float = 100.0  # AbsSigmoid steepness
    plan_memory: float = 3.0  # m: sub-threshold plan pattern (bound nodes rest at -2)
    index_excitation: float = 3.0  # w_idx: an active action index excites its own nodes
    index_inhibition: float = 6.0  # w_oth: ... and inhibits the nodes of other actions
    dr_support: float = 3.0  # w_dr: an active DR column pushes its action over threshold
    done_inhibition: float = 10.0  # w_done: a finished action never returns
    # w_oidx: MODEL.md had 2; with 2 the unbound concept nodes of the selected object sat at
    # -5 + 2 + 3 = 0 and noise produced concepts the object does not have; 0.5 keeps them
    # at -1.5 while the role support (3 or 2.5) still carries the bound ones
    object_excitation: float = 0.5
    object_inhibition: float = 5.0  # w_ooth
    target_support: float = 3.0  # w_t: the target object of the active action ...
    reference_support: float = 2.5  # w_r: ... wins over its reference (3 > 2.5)
    match_inhibition: float = 7.0  # w_m: a found object lets the next one be selected
    row_boost: float = 3.0  # LAST / RECALL rows into DR
    column_inhibition: float = 8.0  # DONE_c into DR column c (persistent)
    memory_self_excitation: float = 6.0  # DONE, LAST, START latches
    match_self_excitation: float = 5.0  # MATCH[a, o]
    last_inhibition: float = 8.0  # another action igniting clears LAST
    cos_gain: float = 3.0  # motor CoS and action index into ACOS (an AND)
    match_gain: float = 3.0  # perception match and object index into FOUND (an AND)
    production_gain: float = 6.0
    start_strength: float = 3.0  # start pulse and loaded plan, 3 each, switch on LAST_0/START
    start_time: float = 100.0
    start_duration: float = 200.0
    # beyond the paper: joins and waiting branches (see concepts.py docstring)
    precondition_gain: float = 3.0  # plan edge and START into PRE (an AND)
    precondition_release: float = 8.0  # DONE of the predecessor switches PRE off
    precondition_block: float = 8.0  # an active PRE holds its action below threshold
    stall_tau: float = 400.0  # STALL rises ~0.6 s after no action is active ...
    stall_drive: float = 7.0  # ... driven by START, ...
    stall_inhibition: float = 10.0  # ... held down while any action is active
    recall_gain: float = 3.0  # STALL and DONE_r re-boost row r (an AND)

    def validate(self) -> None:
        """Raise ValueError for unusable sizes."""
        if self.max_actions < 1 or self.max_objects < 2:
            raise ValueError("ConceptParameters: need max_actions >= 1 and max_objects >= 2")


# -- index memory ---------------------------------------------------------------------------
@dataclass(frozen=True)
class IndexMemoryParameters:
    """Index memory (MODEL.md 4.4): object index x table plane, one self-sustained peak per
    written index. Times in ms; gains in activation units; widths in samples (1 cm each on the
    default grid)."""

    resting_level: float = -5.0
    tau: float = 50.0
    noise: float = 0.05  # small: a stored location must not wander over a whole plan (~60 s)
    beta: float = 100.0  # AbsSigmoid steepness, as the concept nodes
    # Mexican hat within each slice (sigma 0 along the index: slices do not interact), plus an
    # inhibition by the slice's own total output, so that a write held on for seconds cannot
    # spread: with index and gate on, the whole slice sits at -1 and a kernel that is net
    # excitatory for wide peaks (the first choice, 20 / 15 without the slice term) spread over
    # the table within 2.4 s. Scanned on the 1 cm grid: 35 / 15 with 0.1 per sample of output
    # holds a ~60-sample peak (an object, 4 cm across) at its place (< 1 mm) for 3 s after a
    # write of 0.4 s or of 3 s; with the slice term, 20 / 15 let the peak decay.
    excitation: float = 35.0
    excitation_sigma: float = 2.0
    inhibition: float = 15.0
    inhibition_sigma: float = 5.0
    slice_inhibition: float = 0.1  # per unit of output summed over the slice
    # a write is a three-way AND: index (ridge over space) + location (ridge over indices) +
    # gate (homogeneous); 2 each reaches -5 + 6 = +1 only where all three coincide
    write_gain: float = 2.0
    # reading: the boosted slice's stored peak reaches -5 + 3 + 3 = +1 in the read-out
    readout_tau: float = 20.0
    readout_memory_gain: float = 3.0
    readout_index_gain: float = 3.0

    def __post_init__(self) -> None:
        if (
            self.write_gain * 3 + self.resting_level <= 0
            or self.write_gain * 2 + self.resting_level >= 0
        ):
            raise ValueError(
                "IndexMemoryParameters: write_gain must make only the AND of all three write "
                f"inputs supra-threshold (2 x gain < {-self.resting_level} < 3 x gain)"
            )
