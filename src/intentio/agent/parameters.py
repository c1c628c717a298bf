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


# --- sensor front end (agent/io): pixels and depth to field inputs -------------------------
@dataclass(frozen=True)
class VisionParameters:
    """Thresholds of the sensor front end (agent/io). Lengths in metres, angles in degrees.

    Foreground is decided from depth first (height above the table plane) and then colour:
    the palette's colours have HSV saturation > 0.8, the table 0.08 and the robot's links,
    pads and camera mast are grey (saturation <= 0.17), so a saturation floor between them
    excludes the robot from pixels alone."""

    foreground_height: float = 0.005  # above the table top: object, not table (brief: ~5 mm)
    min_saturation: float = 0.35  # between the robot's grey (<= 0.17) and the palette (> 0.8)
    min_value: float = 0.08  # HSV value below which a pixel's saturation is noise
    table_tolerance: float = 0.005  # a ray hitting below z = -5 mm missed the table (floor)
    depth_jump: float = 0.015  # neighbours this far apart in depth: an occluding edge
    hue_jump: float = 12.0  # neighbours this far apart in hue: a colour edge (palette: >= 25)
    min_blob_area: float = 2e-4  # m^2 seen (2 cm^2): smaller fragments get no shape
    top_view_cell: float = 0.004  # cell of a blob's top-view height map (about 2 px at 320x240)

    def __post_init__(self) -> None:
        if not 0.0 < self.min_saturation < 1.0:
            raise ValueError("VisionParameters.min_saturation must lie in (0, 1)")
        if self.foreground_height <= 0 or self.top_view_cell <= 0 or self.depth_jump <= 0:
            raise ValueError("VisionParameters: heights, jumps and cells must be > 0")
