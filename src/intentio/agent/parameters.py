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


# -- relations ------------------------------------------------------------------------------
@dataclass(frozen=True)
class RelationParameters:
    """Spatial relations (MODEL.md 6): templates, the coordinate transform, the location
    field and the geometry that judges a placement. Times in ms, lengths in metres of the table
    frame (converted to samples by the table grid), angles in radians, gains in activation
    units."""

    # -- template geometry (cedar SpatialTemplate: Gaussian over angle and log distance) -----
    # centre-to-centre distance of a placement beside the reference: 1.5 object widths, so a
    # banana (footprint radius 6.3 cm) beside a plate (7 cm) still leaves a gap of ~2 cm
    object_width: float = 0.10
    preferred_distance: float = 0.15
    angular_sigma: float = 0.35  # MODEL.md 6.2 simulated check: one peak within ~10 deg
    # log units: the cone's weight halves at 0.6x and 1.7x the distance; 0.3 was too narrow
    # for a placement to move past an object lying at the preferred place (no peak formed)
    radial_sigma: float = 0.45
    # on_top_of: a spot at zero offset; 5 cm makes its overlap with a recalled reference peak
    # (radius ~5 cm) as strong as the cones' (equal transform peaks)
    spot_sigma: float = 0.05
    # offsets covered by the template field (61 x 61 at 1 cm); the cones fall to 0.3 there
    template_radius: float = 0.30
    # -- input-driven fields: template (the selected template, what the transform convolves),
    # reference (the recalled reference location) and occupancy --------------------------------
    input_tau: float = 20.0
    template_resting_level: float = -5.0
    template_gain: float = 8.0  # a template's peak reaches -5 + 8 = +3 (logistic 0.95)
    template_beta: float = 1.0  # logistic steepness: graded, so the best offset stays marked
    reference_gain: float = 6.0  # a recalled peak (output ~1) reaches -5 + 6 = +1
    # -- location field: selective, one peak (MODEL.md 6.2 check: h -5, kernel 6 sigma 3
    # samples, global -0.05, tau 50) -----------------------------------------------------
    resting_level: float = -5.0
    tau: float = 50.0
    beta: float = 100.0
    noise: float = 1.0  # breaks the symmetry of next_to's ring
    excitation: float = 6.0
    excitation_sigma: float = 0.03  # m (3 samples of the 1 cm grid)
    global_inhibition: float = -0.05
    # the transform's peak for a recalled reference peak of `reference_radius`: below threshold
    # alone; the Place boost (3.5) lifts it to +3 so only an intended placement forms a peak
    transform_amplitude: float = 4.5
    reference_radius: float = 0.05  # a recalled index-memory peak: ~90 output samples (measured)
    boost_gain: float = 3.5
    # occupied places (input-driven field): an object's footprint (output ~1) reaches
    # -5 + 6 = +1, the reference's own footprint is cancelled by its recalled location (-6);
    # the output, blurred so the placed object's centre keeps its radius away, inhibits
    occupancy_gain: float = 6.0
    occupancy_inhibition: float = 12.0
    occupancy_sigma: float = 0.025
    # -- CoS node: on while the location field holds a peak --------------------------------
    # slow: the CoS rises ~125 ms after the first peak, when the competition between places
    # on next_to's ring (up to ~125 ms with several peaks) is over, so one place is written
    cos_tau: float = 100.0
    cos_gain: float = 7.0  # max output of a peak (~1) reaches -5 + 7 = +2; rest (1e-3) cannot
    # -- evaluation from ground truth (report), not used by the network --------------------
    angular_tolerance: float = 0.5236  # 30 deg around the relation's axis (MODEL.md 6.3)
    on_top_tolerance: float = 0.03  # target centre this close to the reference's centre

    def __post_init__(self) -> None:
        if not 0 < self.object_width <= self.preferred_distance <= 2 * self.object_width:
            raise ValueError(
                "RelationParameters: preferred_distance must lie between one and two "
                f"object widths ({self.object_width} .. {2 * self.object_width} m), got "
                f"{self.preferred_distance}"
            )
        if self.template_radius <= self.preferred_distance:
            raise ValueError(
                "RelationParameters: template_radius must exceed preferred_distance "
                f"({self.template_radius} <= {self.preferred_distance}); the templates "
                "would be cut off before their preferred distance"
            )
        peak = self.resting_level + self.transform_amplitude
        if peak >= 0 or peak + self.boost_gain <= 0:
            raise ValueError(
                "RelationParameters: the transform alone must stay below threshold and reach "
                f"it with the boost (resting {self.resting_level}, transform "
                f"{self.transform_amplitude}, boost {self.boost_gain})"
            )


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
