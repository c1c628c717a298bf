"""Named parameters of the agent's sub-networks, one dataclass per sub-network.

Values start from the reconstruction in ``shared/docs/MODEL.md`` section 3.3 (simulated there,
behaving as the paper describes); changes and additions are noted next to the value.
"""

from __future__ import annotations

from dataclasses import dataclass, field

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
    # beyond the paper: anchors first (see concepts.py docstring)
    # FOUND_o -> KNOWN_o (tau_fast): -5 + 8 crosses 0 ~20 ms into a match that lasts ~100 ms;
    # self-excitation latches it
    known_gain: float = 8.0
    need_gain: float = 6.0  # relative_to_a -> NEED_a: -5 + 6 > 0 while a is unknown ...
    need_release: float = 10.0  # ... KNOWN_a holds it at -5 + 6 - 10 (and releases a latch)
    # NEED_a into a's bound OC nodes: -5 + 3 (plan) + 8 - 5 (the selected location inhibits)
    # = +1, so the anchor wins over the location that asked for it
    need_support: float = 8.0
    # beyond the paper: an action that cannot go on is put off (see concepts.py docstring).
    # The dissatisfaction (0-D, ~1) AND the action's index into ACOD (-5 + 3 + 3), which
    # latches DEFER; DEFER holds the action down as an open precondition does, until another
    # action's CoS (-5 + 6 - 10) lets it compete again
    cod_gain: float = 3.0
    defer_block: float = 8.0
    defer_release: float = 10.0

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
    # gate (homogeneous); 2.2 each reaches -5 + 6.6 = +1.6 only where all three coincide (two
    # give -0.6). 2.0 (+1) needed the three together for ~100 ms, longer than a match holds
    # the attended object in the closed loop (the FVF is released ~40 ms after the match);
    # 2.2 writes in 60 ms (scripted test: sigma 2.5 spot, 60 ms of index + location first)
    write_gain: float = 2.2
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


# -- motor behaviours (Transport > Grab {Reach, Close}, Place {Reach, Open}) ------------------
@dataclass(frozen=True)
class BehaviourParameters:
    """One elementary behaviour (MODEL.md 2.2/2.3): intention, CoS and CoS-memory nodes and the
    precondition / competition nodes between behaviours. Gains in activation units, times in
    ms. Node weights follow Richter's variant (separate CoS memory) with cedar's +6 task drive;
    the threshold arithmetic is in each comment (h = -5)."""

    resting_level: float = -5.0
    beta: float = 100.0  # AbsSigmoid steepness (cedar nodes)
    noise: float = 0.1  # cedar's default input noise gain; nodes need no symmetry breaking
    # 50 ms instead of cedar's 100: a transport has 7 switches, each costs ~2 tau
    tau_intention: float = 50.0
    tau_cos: float = 50.0
    # memory decays within ~1 tau of losing its task: short, so that a gap of ~100 ms between
    # two consecutive Transports already resets it (the restart hazard of MODEL.md 2.4)
    tau_memory: float = 20.0
    # the start-up hazard of MODEL.md 2.3: a precondition node must be on before the gated
    # intention node crosses threshold; 20 ms vs 50 ms gives it ~40 ms head start
    tau_precondition: float = 20.0
    tau_competition: float = 10.0
    # the top behaviour's task node: the production node's output (0..1) x 6 puts it at +1
    tau_task: float = 20.0
    task_node_gain: float = 6.0
    task_to_intention: float = 6.0  # -5 + 6 + self = +2 with the task on
    intention_self: float = 1.0  # holds the intention through noise
    memory_to_intention: float = 7.0  # done: -5 + 6 + 1 - 7 = -5, off
    task_to_cos: float = 1.0  # CoS node primed at -5 + 1 + 3 = -1 while intending ...
    intention_to_cos: float = 3.0
    condition_to_cos: float = 2.0  # ... and on (+1) once its condition is sensed
    task_to_memory: float = 2.5  # CoS memory primed at -2.5 inside its task ...
    cos_to_memory: float = 3.0  # ... switched on by the CoS (+0.5) ...
    memory_self: float = 4.5  # ... and latched (-5 + 2.5 + 4.5 = +2); without task -0.5: off
    precondition_task: float = 5.5  # precondition on at +0.5 (+2.5 self) inside the task
    precondition_self: float = 2.5
    precondition_release: float = 5.5  # predecessor's CoS memory: -5 + 5.5 - 5.5 = -5, off
    precondition_block: float = 6.5  # held intention: -5 + 6 + 1 - 6.5 = -4.5
    competition_task: float = 2.5  # competition node on only with task AND A's intention
    competition_intention: float = 2.5
    competition_self: float = 1.5
    competition_block: float = 6.0

    def __post_init__(self) -> None:
        h = self.resting_level
        if not h + self.task_to_intention > 0 > h + self.task_to_cos + self.intention_to_cos:
            raise ValueError(
                "BehaviourParameters: the task must switch the intention on while the CoS node "
                "stays primed below threshold (h + task_to_intention > 0 > h + task_to_cos + "
                "intention_to_cos)"
            )
        if h + self.task_to_memory + self.memory_self <= 0 or h + self.memory_self >= 0:
            raise ValueError(
                "BehaviourParameters: the CoS memory must latch only inside its task "
                "(h + task_to_memory + memory_self > 0 > h + memory_self)"
            )


@dataclass(frozen=True)
class ArmParameters:
    """Arm target field (Reach's intention field on the table grid), Reach CoS field, the
    motion node and the height fields. Widths in samples (1 cm on the default grid), heights
    in metres, gains in activation units, times in ms."""

    resting_level: float = -5.0
    beta: float = 100.0
    noise: float = 0.1
    tau_target: float = 40.0
    # logistic output with thin tails: the boosted field rests at -2 over ~3000 samples, and
    # the offset nodes sum its output times ramps of up to 60 samples (AbsSigmoid's tails
    # would add ~0.0025 x 3000 x 30 there; logistic beta 10 adds ~1e-4)
    target_beta: float = 10.0
    # the recalled location (index memory read-out, ~4 cm across) -5 + 3 stays below threshold
    # until a Reach intention boosts the field by 3 (MODEL.md 2.2 step 3)
    recall_gain: float = 3.0
    intention_boost: float = 3.0
    # a compact peak (~1.5 cm radius) whatever the size of the recalled blob: local excitation,
    # surround inhibition; the centroid is the end-effector target
    target_excitation: float = 3.0
    target_excitation_sigma: float = 1.5
    target_inhibition: float = 3.0
    target_inhibition_sigma: float = 4.0
    # Reach CoS field: pre-shaped by the blurred intention field (cedar: G(2.5, 1.2) x 3),
    # sensed end effector as a Gaussian; tolerance tuned to <= 1.5 cm (tests/agent/test_motor)
    tau_cos_field: float = 20.0
    preshape_gain: float = 3.6
    preshape_sigma: float = 1.0
    sensed_amplitude: float = 3.0
    sensed_sigma: float = 0.8  # samples (0.8 cm)
    # the metric tolerance: offset nodes compare the arm target's centroid with the sensed
    # end effector along +-rows and +-cols, sum_x f(x) (x - x_ee - tolerance) > 0 being "too
    # far" whatever the peak's size (a box of +-1 cm: <= 1.45 cm in any direction); the CoS
    # field alone matches within its peak's radius (~3 cm), too coarse for grasping
    tolerance: float = 0.01  # m
    tau_offset: float = 20.0
    offset_gain: float = 2.0  # per sample of excess x peak mass (~60): far nodes switch hard
    offset_veto: float = 4.0
    # "the arm has stopped": a motion node fed by the end-effector speed (|dee|/dt, plus the
    # finger speed) in units of stop_speed; on above stop_speed, it vetoes Reach and Close CoS
    tau_motion: float = 20.0
    stop_speed: float = 0.01  # m/s
    motion_gain: float = 6.0  # -5 + 6 x speed/stop_speed: on above stop_speed
    motion_clip: float = 4.0  # the encoded speed saturates: the node needs no more
    motion_veto: float = 3.0  # CoS node with its condition: -5 + 1 + 3 + 2 - 3 = -2
    # height fields (0 .. height_range m): remembered target height and place-surface height,
    # held while the Transport intention is on (-5 + 3 + 3 = +1)
    height_samples: int = 30
    height_range: float = 0.15
    # a peak of 3-4 samples (-5 + 3 + 4 G > 0 within 1.2 sigma): a one-sample peak would
    # let noise flip its centroid between samples, 5 mm apart
    height_sigma: float = 1.5  # samples of the input Gaussian
    tau_height: float = 40.0
    height_input_gain: float = 4.0
    height_boost: float = 3.0
    # grasp height = max(grasp_min, grasp_fraction x height - grasp_offset): the world's pads
    # reach below the end-effector site; 0.6 and 1 cm are the world demo's values for boxes
    grasp_fraction: float = 0.6
    grasp_offset: float = 0.01
    grasp_min: float = 0.008
    place_margin: float = 0.006  # release just above the surface (world demo: 6 mm)


@dataclass(frozen=True)
class GripperParameters:
    """The 1-D aperture intention field shared by Open and Close, its CoS field and the
    holding node. Aperture samples run from closed (0) to open (samples - 1)."""

    resting_level: float = -5.0
    beta: float = 100.0
    noise: float = 0.1
    samples: int = 15  # Richter's gripper field
    max_opening: float = 0.11  # m between the pads, fully open (world: 2 x 55 mm)
    tau_field: float = 30.0
    intention_boost: float = 3.0  # homogeneous boost by Open or Close ...
    intention_input: float = 4.0  # ... plus its end of the aperture axis: -5 + 3 + 4 = +2
    input_sigma: float = 1.0  # samples
    # Richter: Close at sample 1, Open at 14 (of 15). The sensed aperture maps closed..open
    # onto the same two samples, so the Open peak and a wide-open gripper overlap; one
    # sample of margin keeps both peaks off the zero border
    closed_sample: int = 1
    open_sample: int = 13
    tau_cos_field: float = 20.0
    preshape_gain: float = 3.0
    preshape_sigma: float = 1.0
    sensed_amplitude: float = 3.0
    sensed_sigma: float = 1.0
    tau_holding: float = 30.0
    holding_gain: float = 6.0  # -5 + 6 = +1 while the pads hold an object
    holding_veto: float = 3.0  # Open is done only when nothing is held


@dataclass(frozen=True)
class MotorParameters:
    """The motor sub-network: its behaviours, arm and gripper."""

    behaviour: BehaviourParameters = BehaviourParameters()
    arm: ArmParameters = ArmParameters()
    gripper: GripperParameters = GripperParameters()
    # a role index (N_O) is read from index memory only while its behaviour intends it:
    # -5 + 3 (index) + 3 (Grab or Place intention) = +1, an AND
    gate_tau: float = 20.0
    gate_index_gain: float = 3.0
    gate_intention_gain: float = 3.0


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
    # a broad preference for the axis and the preferred distance (log units for the latter) ...
    angular_sigma: float = 0.8
    radial_sigma: float = 1.0
    # ... within a window where the relation holds (the report's geometry with a margin):
    # logistic edges 1 cm inside one and two object widths and at 0.45 rad (26 deg) off the
    # axis. A placement moved aside by an object at the preferred place goes round it and
    # still holds; narrow cones (0.35 rad, 0.45) sent it past the object, 22 cm away, or
    # formed no peak (layouts 19, 20 of the trials); wider ones alone, 39 deg off the axis
    window_margin: float = 0.01
    window_softness: float = 0.008
    window_angle: float = 0.45
    window_angle_softness: float = 0.04
    # outside the window the preference stays at this fraction: the template field's output
    # there is at most ~0.05 of the window's (-5 + 8 x 0.25 = -3), so without the urgency
    # nothing forms there; with it (below) the place that forms is the free one nearest the
    # ideal place. Without a floor (the template field's resting output, ~0.007) the urgency
    # formed the place wherever noise put it, 48 cm from the ideal place in layout 13 of
    # the trials (the plate 14 cm from the table's edge), 33 cm in layout 34 (the window
    # blocked by a plate)
    window_floor: float = 0.25
    # next_to's ring stays narrow (the cones' old 0.45): a ring as broad as the window
    # holds so many places at once that two peaks formed on opposite sides (a cylinder's
    # transport went to their centroid, on the plate)
    ring_radial_sigma: float = 0.45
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
    # alone; the Place boost (4) lifts it to +3.8 so only an intended placement forms a peak,
    # also where an object covers the best places and only the window's rim is free (+0.5
    # short of threshold with 4.5 and 3.5: layout 19 of the trials stalled)
    transform_amplitude: float = 4.8
    reference_radius: float = 0.05  # a recalled index-memory peak: ~90 output samples (measured)
    boost_gain: float = 4.0
    # occupied places (input-driven field): an object's footprint (output ~1) reaches
    # -5 + 6 = +1, the reference's own footprint is cancelled by its recalled location (-6);
    # the output, blurred so the placed object's centre keeps its radius away, inhibits
    occupancy_gain: float = 6.0
    occupancy_inhibition: float = 12.0
    occupancy_sigma: float = 0.025
    # the table's edge inhibits placements near it, 10 x exp(-d^2 / 2 sigma^2) at distance d:
    # -10 at the edge, -2.5 at 2 cm, -0.4 at 3 cm: placements end 3-5 cm or more from it (3 cm
    # before, with nothing against it; a hard 6 cm band, or sigma 1.5 cm, left no place beside
    # a plate 14 cm from the edge, where the window leaves 4 cm)
    edge_sigma: float = 0.012
    edge_inhibition: float = 10.0
    # -- CoS node: on while the location field holds a peak --------------------------------
    # slow: the CoS rises ~125 ms after the first peak, when the competition between places
    # on next_to's ring (up to ~125 ms with several peaks) is over, so one place is written
    cos_tau: float = 100.0
    # the CoS reads the largest value of the location output blurred (sigma 1.5 cm): a peak of
    # >= ~8 samples (0.42 x 12 > 5) switches it on, a crossing of one sample (0.05 x 12) does
    # not; on the max alone (gain 7) a place that crossed by a hair fired the CoS with a peak
    # too small for index memory to hold (layout 5 of the trials: the Place reached for
    # nothing); the boosted field's floor (~0.005) cannot
    cos_gain: float = 12.0
    cos_sigma: float = 0.015
    # -- condition of failure: no place for the searched relational location ---------------
    # a slow node driven while a relational location is searched (~1): -5 + 6 crosses 0 after
    # tau ln 6 = 7.2 s (the relation's CoS came 0.28-0.52 s into the search in 128 of the 129
    # searches of the 20-seed and 20-layout sweeps, 3.2 s in one; after 4.5 s, the place of
    # that layout, 16, was given up twice); the CoS holds it down
    failure_tau: float = 4000.0
    failure_gain: float = 6.0
    failure_cos_inhibition: float = 10.0
    # -- urgency: a boost that grows while the search lasts (logistic node, -5 + 8 x searching,
    # tau 1.5 s): +0.09 at 0.5 s (the usual CoS), +0.5 at 1.2 s, +1.3 at 3 s. A place at the
    # window's rim held the location field 0.3-0.6 short of threshold for the whole 7.2 s
    # (layout 13 of the trials: both relational actions put off), another sat at -0.03 for a
    # second (layout 5); with the urgency both form 1-2 s into the search
    urgency_tau: float = 1500.0
    urgency_gain: float = 8.0
    urgency_beta: float = 1.0
    urgency_boost: float = 1.5
    # ... and lifts the template field, so the preference's floor outside the window
    # (``window_floor``) comes through: -5 + 2.5 + 8 x 0.25 x preference, output 0.15-0.3
    # where the preference is 0.4-0.8, against 0.02-0.05 without; on the table's near-uniform
    # boosted floor (held just below threshold by the global inhibition) that gradient
    # decides where the place forms
    urgency_template_boost: float = 2.5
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
        if not 0 <= self.window_floor < 1:
            raise ValueError(
                "RelationParameters: window_floor is the share of the preference kept outside "
                f"the relation's window and must lie in [0, 1), got {self.window_floor}"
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


# -- scene memory ---------------------------------------------------------------------------
@dataclass(frozen=True)
class SceneMemoryParameters:
    """Scene memory (MODEL.md 4.1, 5): space x hue working memory on the table plane with the
    three-layer change detection of Johnson et al. (2009): contrast field CF (u), shared
    inhibition (v), working memory WM (w), all (rows, cols, hue) on a coarse table grid.

    Times in ms (the cosivina preset's 20 / 5 steps become 60 / 20 ms, keeping tau_u / tau_v
    about 3); gains in activation units; widths in samples (hue samples of 360 / hue_samples
    degrees). Kernels have sigma 0 across space: every table sample is its own 1-D hue field
    with the preset's dynamics, so an object's memory peak does not depend on its size and two
    objects side by side do not interact; space enters through the inputs and through
    memory's inhibition of CF, which reaches the neighbouring samples.
    """

    # m per sample of the scene-memory grid: 3.3 cm, 18 x 15 on the 0.6 x 0.5 m table (27 k
    # neurons with 24 hues; 2.5 cm would be 48 k; 5 cm (12 k) merges neighbouring objects and
    # misses orange -> yellow)
    resolution: float = 0.1 / 3
    # 15 deg each: the palette's neighbours (24-46 deg apart) are 1.6-3 samples apart; with 16
    # samples orange -> yellow was no change, and blue -> purple failed with a narrow hue peak
    hue_samples: int = 24
    resting_level: float = -5.0
    beta: float = 4.0  # logistic, the preset's
    # -- gates: the attended place (2-D) and the attended hue (1-D), each the AND of the
    # perception port and the attention node: -5 + 4 + 4 = +3 with both, -1 with one
    gate_tau: float = 20.0
    gate_gain: float = 4.0
    gate_noise: float = 0.05
    attending_gain: float = 10.0  # the attention detector's output (0..1) into the node: -5 + 10
    # -- the three layers
    tau_contrast: float = 60.0
    tau_inhibition: float = 20.0
    tau_memory: float = 60.0
    noise_contrast: float = 0.5  # the preset's 2 / 1 / 2 per sqrt(step) would be ~4x larger
    noise_inhibition: float = 0.0  # in ms units; little noise keeps stored hues in place
    noise_memory: float = 0.5
    # Each ridge (place, hue) brings a stimulus of 9 (the preset's test amplitude 8-10); CF rests
    # at resting_level - stimulus, so one ridge alone leaves it at rest and only the
    # intersection (the attended object) is a stimulus
    stimulus: float = 9.0
    memory_input: float = 0.2  # a_w: WM takes a fifth of the stimulus directly
    hue_sigma_contrast: float = 0.7  # the preset's sigma 3 for a stimulus of sigma 3 ...
    hue_sigma_excitation: float = 1.2  # ... 5 (u -> w) ...
    # u -> v and w -> v (the preset's 5 too); 0 (pointwise, two fewer 3-D convolutions per
    # step) passed the scripted scans but lost a recolouring in the world
    hue_sigma_to_inhibition: float = 1.2
    # ... 10 (scaled: 2.3) narrowed to 1.2, so a hue 2 samples (30 deg) from a remembered one
    # breaks through CF (every neighbouring palette hue does)
    hue_sigma_local_inhibition: float = 1.2
    # w -> u (the preset has 0): memory inhibits contrast at its hue in its own and the
    # neighbouring places (as wm_s -> con_s -8 in Schneegans et al. 2016), so seeing an object
    # again from another angle (its outline falls on other samples) is no change; narrow in hue
    # so a neighbouring palette hue still is one (measured in the world: without it,
    # refixations were changes; through v instead, CF's own peaks became too brief)
    memory_to_contrast: float = 40.0
    space_sigma_memory_to_contrast: float = 1.0
    hue_sigma_memory_to_contrast: float = 0.5
    hue_sigma_memory_inhibition: float = 4.7  # ... 20, scaled to a hue peak of ~0.7 samples
    contrast_excitation: float = 15.0  # u -> u
    contrast_to_inhibition: float = 10.0  # u -> v
    # u -> w: a change writes memory (the preset has 20; 40 lets the new hue of a recoloured
    # object form against the erase and the old peak's inhibition; scanned on the palette's
    # neighbouring hues: 20-30 left red -> orange between the two)
    contrast_to_memory: float = 40.0
    inhibition_to_contrast: float = 20.0  # v -> u: what memory holds is no contrast
    inhibition_to_memory: float = 35.0  # v -> w
    memory_to_inhibition: float = 12.5  # w -> v
    memory_excitation: float = 25.0  # w -> w: self-sustained
    # one hue per place (Schneegans et al. 2016's wm_c): memory's output summed over hue at a
    # place inhibits every hue there, so the new hue of a recoloured object, driven by CF,
    # pushes out the old one
    hue_competition: float = 2.5  # scanned: 2-3 work; 4 breaks the peaks themselves
    # -- change node: peak detector on CF (the maximum of its output, so an object of any size
    # counts), no self-excitation: it follows the contrast peak and ends with it
    change_tau: float = 20.0
    # -5 + 15 f(u) > 0 once a CF sample reaches f > 1/3 (u > -0.2): contrast peaks of new
    # objects and of near hues are brief and small (memory takes them over and inhibits CF);
    # 7 missed some in the world, 12 orange -> yellow at dt = 2 ms. Familiar items keep CF
    # below -4 (f < 1e-7)
    change_gain: float = 15.0
    # -- erase: the AND of the change node and the attended place (2-D, gate_gain each) inhibits
    # memory at that place for every hue, as a pulse (MODEL.md 5.3: transient): erase_done
    # follows the change node and ends it after ~erase_duration_tau * ln(7 / 2) ~ 100 ms, so the
    # new hue, driven by CF, forms after the old one is gone even while CF still signals a
    # change at the object's rim. Scanned on every pair of neighbouring palette hues and on
    # recolourings in two world layouts: erase 8-10 with tau 60-100 ms work; erase 12 erased
    # new objects, a persistent (non-pulsed) erase lost a recoloured cyan block
    erase_inhibition: float = 9.0
    erase_duration_tau: float = 80.0
    erase_done_gain: float = 7.0  # -5 + 7 f(change): erase_done rises while a change lasts
    erase_done_inhibition: float = 10.0  # ... and then holds the erase down (-5 + 8 - 10 < 0)
    # -- vacancy: table seen without an object at a place (fraction of the place's pixels);
    # -5 + 7 * 0.75 > 0: three quarters of a place must be table to erase it
    vacancy_tau: float = 20.0
    vacancy_gain: float = 7.0
    vacancy_inhibition: float = 10.0
    # ... and takes the place out of the attended place: cells at an object's rim that show
    # mostly table must not make a contrast peak that memory may not take (measured in the
    # world: the change node then stayed on and its erase wiped the object itself)
    vacancy_to_place: float = 8.0
    # -- recall: cue hue AND memory (3-D, no interaction) -> place of a remembered match (2-D)
    recall_tau: float = 20.0
    recall_gain: float = 4.0  # -5 + 4 + 4 = +3 with both, -1 with one; a weak cue still passes
    recall_place_gain: float = 6.0  # summed over hue into the 2-D recall field
    recall_noise: float = 0.05

    def __post_init__(self) -> None:
        if not self.resolution > 0 or self.hue_samples < 4:
            raise ValueError(
                "SceneMemoryParameters: resolution must be > 0 m and hue_samples >= 4, got "
                f"{self.resolution} and {self.hue_samples}"
            )
        for name in ("gate_gain", "recall_gain"):
            gain = getattr(self, name)
            if not gain < -self.resting_level < 2 * gain:
                raise ValueError(
                    f"SceneMemoryParameters: {name} = {gain} must make only the AND of two "
                    f"inputs supra-threshold ({gain} < {-self.resting_level} < 2 x {gain})"
                )


# -- transport runner (after relations: it composes motor, index memory and relations) -------
@dataclass(frozen=True)
class TransportParameters:
    """The ``intentio agent transport`` runner: motor + index memory + relations in the
    world, with labelled stand-ins for perception, scene memory and the conceptual structure."""

    dt: float = 5.0  # ms Euler step; tau >= 20 ms everywhere (dt / tau <= 0.25)
    control_period: float = 20.0  # ms, the world's control period: sense, think, command
    # index slots: the target, the reference, the relational location (where Place reaches)
    max_objects: int = 3
    # stand-in perception: each write holds index, location and gate for write_ms, then
    # leaves settle_ms for the self-sustained peak. With index memory's slice inhibition a
    # written peak no longer overgrows (sigma 1: ~68 samples while writing, ~60 after), but it
    # ignites more slowly: 200 ms of writing no longer forms a peak, 400 ms does
    write_ms: float = 400.0
    settle_ms: float = 400.0
    write_sigma: float = 1.0  # samples: the attended location's blob
    # stand-in search of the relational object: its index is written while ``search`` is on
    # (-5 + 6 = +1) until ``found`` latches (relation CoS AND search: -5 + 3 + 3; self 6)
    # and switches it off (-8); found's 100 ms leave the write ~150 ms after the CoS
    search_tau: float = 20.0
    search_gain: float = 6.0
    found_tau: float = 100.0
    found_gain: float = 3.0
    found_self: float = 6.0
    found_inhibition: float = 8.0
    # stand-in grasp orientation: an open finger pad's centre lies 5.5 + 0.6 cm from the
    # grasp point (the world's gripper), 1.3 cm around it; 3 cm of clearance is enough,
    # beyond that the yaw nearest the object's own wins
    finger_reach: float = 0.061
    pad_radius: float = 0.013
    enough_clearance: float = 0.03
    after_cos_ms: float = 600.0  # watch on after Transport's CoS: the released object settles
    max_time_ms: float = 30000.0
    record_interval: float = 50.0  # ms between frames of recording.h5
    motor: MotorParameters = MotorParameters()
    index_memory: IndexMemoryParameters = IndexMemoryParameters()
    relations: RelationParameters = RelationParameters()


# -- perception & attention (visual search) -------------------------------------------------
@dataclass(frozen=True)
class PerceptionParameters:
    """Perception, attention and the saccade behaviour (MODEL.md 4.1-4.3, 2.2, 7.2).

    Times in ms; gains in activation units (resting level -5, AbsSigmoid unless noted); widths
    in samples: retina 48 x 64 (one sample = 2 image pixels, ~0.35 deg), hue 10 deg, height
    1 cm, table plane 1 cm (the shared :class:`TableGrid`). Threshold arithmetic is noted as
    ``-5 + a + b``; every AND is "each input alone stays below 0, the sum crosses it".
    """

    retina: tuple[int, int] = (48, 64)  # rows x cols of the vision front end's maps
    # the periphery (saliency, guidance) is the retina at half resolution (0.7 deg per sample,
    # still finer than the 1 cm table grid at the table's far edge); the fovea (FVF, attended
    # features) is the central window at full resolution, wide enough for the largest object
    # (a 15 cm banana, ~8 deg). Both cut the cost of the hue x space couplings ~4x each
    periphery_factor: int = 2
    fovea_window: tuple[int, int] = (24, 32)
    # cyclic hue, 5 deg per sample: the closest palette hues (orange, yellow) are 23 deg apart;
    # at 10 deg per sample a match tolerant to one sample of error could not tell them apart
    hue_samples: int = 72
    height_samples: int = 20  # attended height over 0 .. height_range
    height_range: float = 0.2  # m; the tallest palette object is ~0.09 m
    height_code_sigma: float = 1.0  # samples; population code of a pixel's height
    # attended orientation: the footprint's major axis over 0 .. 180 deg (cyclic), coded
    # only for long footprints (eccentricity: bananas 0.95, cubes, donuts, plates <= 0.45)
    orientation_samples: int = 18  # 10 deg per sample
    orientation_code_sigma: float = 1.0  # samples
    orientation_min_elongation: float = 0.8  # the code's weight rises from 0 here ...
    orientation_full_elongation: float = 0.9  # ... to 1 here
    # a retinal sample whose pixels are at least this fraction object counts as "object seen
    # here" on the table plane (vision's saliency is that fraction; edges are partial)
    object_fraction: float = 0.3
    resting_level: float = -5.0
    beta: float = 100.0  # AbsSigmoid steepness (cedar's default)
    tau: float = 20.0  # fast perceptual fields and switch nodes (MODEL.md 1.5: 20-50 ms)
    noise: float = 0.1  # cedar's default input noise gain
    # -- cues (fed by the conceptual structure's production.object through fixed maps)
    cue_hue_amplitude: float = 9.0  # concept -> hue Gaussian: +4 at the centre, a cue peak
    cue_hue_sigma: float = 1.5  # 3 samples (15 deg) wide (input > 5 within 1.6 sigma)
    cue_shape_gain: float = 6.0  # concept -> shape node: -5 + 6 = +1
    # -- guidance (retinal, logistic so one cued feature gives half, both give all)
    guidance_resting_level: float = -3.0
    guidance_beta: float = 1.5  # ExpSigmoid: f(-3) = 0.01, f(0) = 0.5, f(3) = 0.99
    guidance_colour_gain: float = 3.0  # per unit of sum_h cue(h) x hue map(h)
    guidance_shape_gain: float = 3.0  # per unit of sum_s cue(s) x shape probability(s)
    # -- priority map over the table plane (selective; MODEL.md 4.3: c_exc 6-8, sigma 2-3)
    # selective: one peak (~40 samples) lives on its input (-5 + 6 + 4 - 0.1 x 40 > 0), two
    # cannot (-5 + 6 + 4 - 0.1 x 80 < 0), a newcomer cannot rise next to it (-5 + 6 - 4 < 0)
    priority_excitation: float = 4.0
    priority_sigma: float = 2.0
    # per active sample: one object's peak costs -0.2 x its samples everywhere else. A cube's
    # peak is only 15-25 samples: at -0.1 per sample (-1.5 to -2.5) a second candidate with
    # half the guidance (-5 + 6 + 1.5 > 0) kept its own peak beside it, the saccade target had
    # two peaks, the camera aimed at the table between them and the stall inhibited both
    # objects uninspected (the Figure-1 green cube in the far corner, seeds 1 and 2). Limit:
    # two candidates of <= 16 samples rising at the same moment still both hold a peak (-0.3
    # separates them from 12 samples on, but changed the closed loop's course, see README)
    priority_global_inhibition: float = -0.2
    # ... and a broad excitation gives a peak back what its own samples cost it: a normalised
    # Gaussian of sigma 6 samples gives a peak of N samples ~amplitude x N / (2 pi 36) at its
    # centre, = 0.2 N for amplitude 45 (N up to ~40; a 60-sample plate keeps +2 net with the
    # local excitation), while an object 10 cm away still pays ~75 % of the inhibition
    priority_broad_excitation: float = 45.0
    priority_broad_sigma: float = 6.0
    priority_noise: float = 0.2  # breaks ties between equal objects; more lets a peak wander
    saliency_gain: float = 6.0  # a seen object alone: -5 + 6 = +1, free viewing picks it up
    # the table never in view: spots every 10 cm, -5 + 7 x 0.94 = +1.6 in the explore field
    # while not yet seen (5.5 stayed just below 0: ten equal spots held each other down),
    # -8.4 once seen; its one selected peak is a candidate of -5 + 5.5 = +0.5 in the priority
    # map, weaker than any object seen (+1)
    explore_spacing: float = 0.10
    explore_sigma: float = 2.0  # samples
    explore_lattice_gain: float = 7.0
    explore_viewed_inhibition: float = 10.0
    explore_gain: float = 5.5
    # ... and the memory of the table in view fades (beyond the paper): a spot seen ~11 s ago
    # (10 x e^(-t/6 s) < 1.6) is a candidate again, so an object moved into a part of the table
    # seen before it moved is found by looking again
    viewed_decay: float = 6000.0
    # the last view's level for bare table: just above the trace's threshold (0.5), so a
    # viewed place is followed whether it shows table (0.55) or an object (1.55)
    last_view_bare: float = 0.55
    # the last view into the ``seen`` field: an object (1.55) -5 + 7.75 > 0, bare table -2.25
    seen_gain: float = 5.0
    # memory traces (cedar's Preshape) hold what was seen and what was inspected while the
    # camera looks elsewhere: built within ~100 ms, no decay of their own (1e7 ms ~ 3 h); the
    # Preshape's sigmoid (0.001 for no input) still pulls an unfed trace down at 1/1000 of the
    # build rate (time constant ~40 s), which a search of a few seconds does not notice
    trace_build: float = 40.0
    trace_decay: float = 1e7
    # the IOR belongs to one search: its trace holds the IOR field only through the search
    # intention (a product), so when the task drops the field goes off and the trace decays
    ior_trace_decay: float = 200.0  # after a 400 ms task gap the trace is down to e^-2
    guidance_gain: float = 3.0  # a cued object gains up to +3 and wins the competition
    # scene memory recalls remembered objects that match the cue: alone (out of view) it forms
    # a peak (-5 + 8 > 0) that beats a plain seen object (6), as seen + guidance (9) would
    recall_gain: float = 8.0
    # IOR beats seen + guidance + recall (6 + 3 + 8) of one object, also where its blur covers
    # a small object only partly (~0.8 x 24)
    ior_gain: float = 24.0
    ior_sigma: float = 2.0  # samples; the inhibition reaches ~2 cm past the inspected object
    # -- inhibition of return on the table plane. The field fills the inspected object and
    # only it: local excitation 6 (an edge gets 3, a concave corner 4.5) never lets a region
    # grow over the table (-5 + 4.5 < 0); the seed is the attended location (the FVF on the
    # table) AND a mismatch on a salient sample (-5 + 1.5 + 3 + 2.5 > 0, any two <= -0.5;
    # not the priority peak: while the mismatch lasts the priority map re-selects, and every
    # candidate it touches would be inhibited); while the mismatch lasts the region grows
    # along the object (edge -5 + 3 + 1.5 + 2.5 > 0; the mismatch is gated by the saliency,
    # so it does not reach the table); a memory trace holds it (-5 + 6 > 0)
    ior_tau: float = 10.0  # fast: the region must cover a 15 cm banana within the mismatch
    ior_excitation: float = 6.0
    ior_excitation_sigma: float = 1.5
    ior_saliency_gain: float = 1.5
    ior_memory_gain: float = 6.0
    # closed loop: the search CoS holds the IOR down, so its trace decays (ior_trace_decay) and
    # the next search starts afresh even without a task gap (target, then reference)
    found_ior_reset: float = 20.0
    ior_attended_gain: float = 3.0
    # a mismatch also inhibits the fixated point itself (the sensed gaze, x 6: -5 + 6 > 0), so
    # a fixation on something without an attended object is not repeated
    ior_gaze_gain: float = 6.0
    # the growth is confined to the attended object's surroundings: ``ior.near`` is on within
    # ~6-9 cm of the attended location (its blur, sigma 4 cm, x 150 crosses 5 there for an
    # attended footprint of 10-40 cm^2) and decays slowly (tau 50 ms), so the region can grow
    # after attention has been released, but a neighbouring object touching it in the
    # saliency map is not swallowed
    near_tau: float = 50.0
    near_sigma: float = 4.0
    near_gain: float = 150.0
    ior_mismatch_gain: float = 2.5
    # -- saccade EB (MODEL.md 2.2 template weights)
    task_gain: float = 6.0  # task -> intention: -5 + 6 = +1
    cos_inhibition: float = 6.0  # CoS -> intention: back to -5
    target_priority_gain: float = 3.0  # priority peak + intention boost: -5 + 3 + 3 = +1
    target_boost: float = 3.0
    # local excitation smooths the target peak; with the boost everywhere, an edge gets
    # -5 + 3 + 2 / 2 < 0, so it cannot spread over the table. Slower than the priority map
    # (tau 80 ms): when the priority peak wanders along a long object while the camera moves,
    # the target follows smoothly and the camera can settle
    target_excitation: float = 2.0
    target_tau: float = 80.0
    # the target blurred (cedar: 3 x G(sigma 2.5, amp 1.2) = 3.6; 4 here, as the target peak
    # over a small object covers only part of the blur) + the sensed gaze (3): each alone < 0
    cos_preshape_gain: float = 4.0
    cos_preshape_sigma: float = 1.5  # narrower than cedar (2.5): small targets still reach ~3
    cos_field_excitation: float = 3.0  # cedar's CoS field kernel is 1 (sigma 3); 3 makes the
    # CoS robust to small targets (edge -5 + 1.5 < 0: it cannot spread)
    gaze_amplitude: float = 3.5  # sensed gaze point on the table: alone -1.5
    gaze_sigma: float = 1.5  # samples (cm): the CoS fires within ~2-3 cm
    cos_task_gain: float = 1.0  # -5 + 1 + 3 = -1: primed by the intention ...
    cos_intention_gain: float = 3.0
    cos_field_gain: float = 2.0  # ... and switched on by the CoS field: +1
    cos_self_excitation: float = 5.0  # -5 + 1 + 5 = +1: the fixation holds after the saccade
    motion_inhibition: float = 4.0  # per (rad/s) of sensed camera speed: no CoS while moving
    # beyond the paper: a saccade's condition of failure, a slow field over the table: the
    # target (+3) with the intention on (+3) and the camera still (minus 4 per rad/s) for
    # ~0.5 s without a CoS (tau 300 ms) means the target cannot be fixated (an image artefact,
    # a target beyond reach); there it seeds the IOR (-5 + 6 > 0), and the search moves on
    stall_tau: float = 300.0
    stall_target_gain: float = 3.0
    stall_intention_gain: float = 3.0
    stall_ior_gain: float = 6.0
    # -- attention at the fovea (FVF) and the attended features
    fovea_amplitude: float = 2.0
    fovea_sigma: float = 4.0  # samples (~1.4 deg): the FVF stays on the fixated object
    fvf_saliency_gain: float = 2.5  # object at the fovea with the CoS boost: -5+2.5+2+2 = +1.5
    fvf_boost: float = 2.0  # from the saccade CoS
    fvf_excitation: float = 4.0
    fvf_sigma: float = 2.0
    fvf_global_inhibition: float = -0.05  # one FVF peak (~40 samples) costs -2 elsewhere
    # the attended *place* (index memory's write location): where the attended object stands,
    # its footprint centre from depth, not the part of it the FVF covers (a plate is wider
    # than the fovea: the FVF's centroid lies towards the fixation). Each object at the fovea
    # gets the FVF's largest value on it times its share of the FVF, (mass / the largest
    # mass) ** 2: where the FVF spills onto a neighbour that touches the fixated object in the
    # image, a neighbour with 60 % of its mass gets 0.36, below the write's AND
    # (-5 + 2.2 x (2 + 0.36) < 0), and no place forms between the two
    place_contrast: float = 2.0
    # shares are relative to at least this mass (FVF output summed over ~3 samples, less than
    # any object's foreground): the sigmoid's tails alone, at rest, weigh nothing
    place_min_mass: float = 3.0
    # the spot at the footprint centre (samples of the 1 cm table grid): index memory writes
    # a spot of 2.5 within 60 ms (1.5 needed more than 200 ms)
    place_sigma: float = 2.5
    # per attended sample: an FVF peak covers ~15-80 samples, the vision front end's hue
    # code is ~0.4 per sample (saturation-weighted, split over two hue samples)
    feature_gain: float = 0.6
    colour_excitation: float = 4.0  # attended colour: selective (MODEL.md 4.3)
    colour_sigma: float = 1.0
    colour_global_inhibition: float = -1.0
    shape_self_excitation: float = 6.0  # attended shape node array: one winner
    shape_global_inhibition: float = -5.0
    height_excitation: float = 4.0
    height_sigma: float = 1.0
    height_global_inhibition: float = -1.0
    orientation_excitation: float = 4.0
    orientation_sigma: float = 1.0
    orientation_global_inhibition: float = -1.0
    # -- match, mismatch, search CoS and condition of failure
    # attended colour blurred (normalised Gaussian, sigma 1.5 samples = 7.5 deg) times the cue:
    # an attended peak on the cue's samples gives >= 0.35 x 20 - 5 = +2, one 4 samples
    # (20 deg) away <= 0.1 x 20 - 5 = -3
    colour_match_sigma: float = 1.5
    colour_match_gain: float = 20.0
    shape_match_gain: float = 6.0  # attended x cued shape: -5 + 6 = +1
    search_task_gain: float = 1.0  # -5 + 1 + 3 + 3 = +2 only with both matches
    search_match_gain: float = 3.0
    search_self_excitation: float = 4.5  # holds at +0.5 while the task is on, -0.5 without
    # a fixation (saccade CoS, -5 + 6 = +1) without a match: slower (crosses 0 ~230 ms after
    # the CoS) than the match chain (CoS -> FVF -> features -> match -> search CoS, ~120 ms);
    # it needs no attended feature, so an object whose colour or shape cannot be read, or a
    # fixation on nothing, is rejected too instead of holding the search forever
    mismatch_tau: float = 130.0
    # sub-sustaining self-excitation (-5 + 4.5 < 0): the mismatch outlasts the fixation by
    # ~150 ms, the time the IOR needs to grow over a whole plate
    mismatch_self_excitation: float = 4.5
    mismatch_fixation_gain: float = 6.0
    mismatch_cos_inhibition: float = 10.0  # a match vetoes the mismatch
    # ... and a mismatch vetoes a match of the same fixation (-5 + 1 + 3 + 3 - 4 < 0; a match
    # already held, +6.5, stays): a fixation between a red cube and the banana read as "red
    # banana" (a mismatch); as the gaze left, the fovea passed over the banana's yellow and the
    # search CoS latched with the attention already released, so no place was written and the
    # Grab reached for nothing (layout 7 of the trials)
    mismatch_match_inhibition: float = 4.0
    release_inhibition: float = 8.0  # mismatch -> FVF and saccade CoS: attention moves on
    done_inhibition: float = 8.0  # search CoS / failure -> saccade intention: no more looking
    failure_tau: float = 200.0  # the failure node crosses 0 ~360 ms after the last candidate
    failure_task_gain: float = 6.0
    failure_candidate_inhibition: float = 8.0  # any priority peak holds it at -7
    # once on, it stays while the task is on (-5 + 6 + 4.5 > 0) and releases without it
    failure_self_excitation: float = 4.5

    @property
    def periphery(self) -> tuple[int, int]:
        """Rows x cols of the peripheral fields."""
        return (self.retina[0] // self.periphery_factor, self.retina[1] // self.periphery_factor)

    def fovea_slices(self) -> tuple[slice, slice]:
        """Where the fovea window sits in the retina (centred)."""
        r0 = (self.retina[0] - self.fovea_window[0]) // 2
        c0 = (self.retina[1] - self.fovea_window[1]) // 2
        return slice(r0, r0 + self.fovea_window[0]), slice(c0, c0 + self.fovea_window[1])

    def __post_init__(self) -> None:
        if min(self.retina) < 8 or self.hue_samples < 12 or self.height_samples < 4:
            raise ValueError(
                "PerceptionParameters: retina needs >= 8 x 8 samples, hue >= 12, height >= 4"
            )
        if any(n % self.periphery_factor for n in self.retina) or any(
            w > n for w, n in zip(self.fovea_window, self.retina)
        ):
            raise ValueError(
                f"PerceptionParameters: retina {self.retina} must be a multiple of "
                f"periphery_factor {self.periphery_factor} and hold fovea_window "
                f"{self.fovea_window}"
            )
        h = -self.resting_level
        s, m, pr = self.ior_saliency_gain, self.ior_mismatch_gain, self.ior_attended_gain
        if s + max(m, pr) >= h or s + m + pr <= h or 0.75 * self.ior_excitation >= h:
            raise ValueError(
                "PerceptionParameters: IOR seed inputs must only act together (an AND) and its "
                "excitation must not let a region grow over the table (0.75 x excitation < 5)"
            )


@dataclass(frozen=True)
class SearchParameters:
    """The search runner (``intentio agent search``): loop timing and the labelled stand-ins
    for what the conceptual structure would feed (cue production, search task, object index)."""

    dt: float = 5.0  # ms; tau >= 20 ms keeps dt / tau <= 0.25
    control_period: float = 20.0  # ms; the world's control period
    fixation_height: float = 0.03  # m above the table: where a saccade aims (object middles)
    standin_production: float = 1.0  # output of a production node that is on
    standin_index: int = 0  # the object index the search writes to in index memory
    max_objects: int = 4  # index memory slices
    end_threshold: float = 0.5  # a CoS / failure node output above this ends the run
    task_gap: float = 400.0  # ms without the search task between two searches (next_search)


# -- closed loop: height memory and the agent (agent/height_memory.py, agent/agent.py) --------
@dataclass(frozen=True)
class HeightMemoryParameters:
    """Per object index, the perceived height of the object (MODEL.md 8: grasp and place
    heights from perception): (N_O, arm height samples), one self-sustained peak per written
    index. A write is the AND of the searched index, the attended height and the search CoS;
    the motor's height fields read the target's and the reference's rows."""

    tau: float = 40.0  # ms
    resting_level: float = -5.0
    noise: float = 0.02
    beta: float = 100.0
    # each (index, height) sample holds itself once written (-5 + 6 > 0), as the concept
    # nodes do: no lateral spread, so a written peak keeps its width (a Gaussian kernel
    # widened it over the axis within 0.2 s)
    excitation: float = 6.0
    write_gain: float = 2.0  # index + height + gate: -5 + 6 = +1 only with all three
    height_sigma: float = 1.5  # samples: perception's height code resampled to the arm's
    readout_tau: float = 20.0
    readout_memory_gain: float = 3.0  # -5 + 3 + 3 = +1 only where a read index has a peak
    readout_index_gain: float = 3.0


@dataclass(frozen=True)
class GraspParameters:
    """The grasp orientation (:mod:`intentio.agent.grasp`): a yaw field over the gripper's
    finger axis (0 .. 180 deg) that forms one peak while Grab reaches, where the open fingers
    land on bare table round the arm's target, and holds it until Transport ends."""

    yaw_samples: int = 18  # 10 deg per sample, as perception's orientation code
    # the open fingers (the world's gripper): a pad's centre 5.5 + 0.6 cm from the grasp
    # point, its footprint ~1.3 cm round it
    finger_reach: float = 0.061
    finger_sigma: float = 0.013
    # the table as last seen (perception's last view: object 1.55, bare 0.55) into an
    # input-driven occupancy field, times 4.8: object -5 + 7.4 > 0, bare -2.4
    occupancy_gain: float = 4.8
    # the grasp point: the arm target's peak (output ~1 over a disk of ~4.5 cm), blurred so
    # it is highest at its centre, AND Grab's reach; a selective field with narrow excitation
    # keeps a small peak at that centre (the disk itself would count objects 13 cm away)
    target_blur: float = 0.02
    target_gain: float = 6.0
    reaching_gain: float = 3.0
    target_excitation: float = 3.0
    target_excitation_sigma: float = 1.0  # samples
    target_global_inhibition: float = -0.3
    input_tau: float = 20.0
    # the occupied fraction under a finger's footprint, seen through the grasp point's peak
    # (~12 samples): a neighbour under one finger (fraction ~0.6) costs ~-6; the target's own
    # footprint (a cube ~0.04, a donut ~0.2) is the same at every yaw of a round object and
    # so only shifts the field
    clearance_gain: float = 10.0
    target_samples: float = 12.0  # the grasp point's peak (a 4.5 cm arm-target disk)
    # with nothing near the target the gripper keeps its start yaw (the fingers along x);
    # a remembered footprint axis (a long object) turns it across, much stronger
    default_amplitude: float = 1.0
    default_sigma: float = 0.25  # rad
    axis_gain: float = 4.0
    # the remembered axis (output ~1) AND the grasp point's peak (max ~1): -5 + 3 + 3 = +1;
    # with the axis straight into the yaw field, Transport's intention (~200 ms before Grab
    # reaches) and the axis formed a peak alone (-5 + 3.5 + 4), held against the neighbour
    # the reach then saw under a finger (layout 19 of the trials: the donut remembered with
    # the axis of the banana beside it)
    axis_input_gain: float = 3.0
    axis_sigma: float = 1.0  # samples: the orientation code resampled onto the yaw axis
    # yaw field: selective (one peak, cyclic over 180 deg). The target's peak (Grab reaching)
    # and Transport's intention lift it to -5 + 5 + 3.5 (+1 more at the start yaw): a peak
    # forms where the fingers' cost (the target's own footprint -0.4 to -2, a neighbour under
    # a finger ~-6) leaves the most, also beside a banana where every yaw costs ~-3 (with
    # +4 none formed, the gripper took its start yaw and put a finger on the banana: layout
    # 19 of the trials, recorded in tests/data/layout19_grasp.npz); Transport alone (-1.5,
    # -0.5 at the start yaw) forms none but holds one (its own excitation ~+2.8) through the
    # Place; without Transport the peak decays (-1.2)
    tau: float = 60.0
    resting_level: float = -5.0
    beta: float = 100.0
    noise: float = 0.05
    excitation: float = 6.0
    excitation_sigma: float = 1.5  # samples
    global_inhibition: float = -0.5
    reach_boost: float = 5.0
    hold_boost: float = 3.5
    # the place axis of a long carried object (the banana's tips 8.4 cm from its centre, its
    # middle ~1.5 cm wide): the body beyond 3 cm from the middle, to either side
    body_reach: tuple[float, float] = (0.03, 0.08)
    body_sigma: float = 0.012
    # the place: the relation's location peak AND the target's remembered axis (output ~1):
    # -5 + 6 (blurred place centre) + 3 > 0 only with both
    long_gain: float = 3.0
    place_samples: float = 6.0  # the place's peak (the relation's location peak, measured)
    # place axis field: -5 + 9 (the place's peak) + 1.5 at the target's own axis; a
    # neighbour under one end (an occupied fraction ~0.5 of a side) costs ~-5; in a crowded
    # place every axis costs something (layout 9: -3 at the best, -7 along the target's), so
    # the boost is high and the global inhibition strong (on bare table only the target's own
    # axis forms); fast enough to form while the relation's CoS writes it (~100 ms)
    place_boost: float = 9.0
    keep_axis_gain: float = 1.5
    body_clearance_gain: float = 10.0
    place_axis_tau: float = 20.0
    place_axis_global_inhibition: float = -1.5
    # the turn at the Place: the place's remembered axis AND Place's intention (-5 + 3 + 3, a
    # selective field); its peak inhibits every yaw by turn_reset (the held peak, -5 + 3.5 +
    # ~2.8 (its own excitation; the target's axis counted only while Grab reached), falls
    # below 0) and excites the fingers across the place's axis by turn_gain per sample (one
    # sample: -5 + 3.5 + 10 - 7)
    turn_input_gain: float = 3.0
    turn_gain: float = 10.0
    turn_reset: float = 7.0


@dataclass(frozen=True)
class AgentParameters:
    """The whole agent: the sub-networks' parameter sets, the Euler step, the control period
    and the seed. One seed drives every noise source of the run (and nothing else)."""

    # ms Euler step. 10 ms halves the engine's work per simulated second against 5 ms, with
    # the two fast taus (perception's IOR, the behaviours' competition) at 20 ms below, so
    # dt / tau <= 0.5 everywhere (the sub-networks' own defaults are for dt 5)
    dt: float = 10.0
    # ms: sense, think, act (the world servos the arm and camera every 20 ms in between):
    # 25 Hz, a camera's rate, with one image per period; 20 ms (50 Hz) costs ~15 % more real
    # time in the host's sensing and commands and gave the same Figure-1 runs (seeds 0-4)
    control_period: float = 40.0
    # ms between camera images (a multiple of control_period); between images the retinal
    # inputs are held and the body and camera angles are still sensed every period. 80 ms
    # (12.5 Hz) halves the drawing and encoding of 40 ms, which took a core's third beside
    # the engine on two cores (Figure 1: the same narrative, seeds 1-3 in 40.7-43.2 s)
    vision_period: float = 80.0
    # images drawn and encoded on a thread while the engine runs (a camera beside the
    # architecture, as on the robot): each reaches the fields one vision period after it was
    # taken. False: the loop waits for the image of this tick (one thread's order)
    pipelined_vision: bool = True
    # the world moves on its own thread while the engine integrates (a robot's controller
    # beside the architecture): the motor command of a period is read from the fields at
    # its start, so it acts one control period (40 ms) after the fields it comes from. False:
    # the command read at the end of a period drives the world over that same period (one
    # thread's order, no motor delay)
    pipelined_motor: bool = True
    # the fields' precision, as cedar's (its matrices are float32)
    dtype: str = "float32"
    seed: int = 0
    concepts: ConceptParameters = field(default_factory=ConceptParameters)
    # ... so the IOR must beat seen 6 + guidance 3 + recall 8 (17): perception's 24 does (at 12 a
    # remembered cued hue out-voted the IOR and the saccades returned to it for ever). The
    # sensed gaze at 4.3 (alone -0.7 < 0): the target peak over a thin object (the banana)
    # blurs to only ~1.2 in the CoS field, which with 3.5 stayed at -0.35 and the camera
    # waited on the banana for ever
    perception: PerceptionParameters = field(
        default_factory=lambda: PerceptionParameters(gaze_amplitude=4.3, ior_tau=20.0)
    )
    scene_memory: SceneMemoryParameters = field(default_factory=SceneMemoryParameters)
    index_memory: IndexMemoryParameters = field(default_factory=IndexMemoryParameters)
    heights: HeightMemoryParameters = field(default_factory=HeightMemoryParameters)
    # the footprint axis per object index, as the heights (one peak per written index)
    orientations: HeightMemoryParameters = field(default_factory=HeightMemoryParameters)
    relations: RelationParameters = field(default_factory=RelationParameters)
    motor: MotorParameters = field(
        default_factory=lambda: MotorParameters(behaviour=BehaviourParameters(tau_competition=20.0))
    )
    grasp: GraspParameters = field(default_factory=GraspParameters)
    # the Transport task waits for both roles: -5 + 2 per found role + 1.5 for the action
    roles_tau: float = 20.0
    roles_match_gain: float = 2.0
    roles_action_gain: float = 1.5
    # a search given up (beyond the paper): perception's condition of failure (nothing left
    # that could match, ~1) for tau ln 6 = 3.9 s into a slow node, the conceptual structure's
    # dissatisfaction: the action is put off. The failure node came on for 2-3 s in searches
    # that then found their object on the table's unexplored parts (layouts 6 and 16)
    give_up_tau: float = 2200.0
    give_up_gain: float = 6.0
    fixation_height: float = 0.03  # m: where a saccade aims (object middles)
    # scene-memory recall into perception, times its port gain (8): a remembered cued object
    # that is out of view is a candidate (-5 + 8 > 0; at 3 in all, the objects near the robot
    # were never looked at again and the search failed) ...
    recall_gain: float = 1.0
    # the last view into the relation network's occupancy (port gain 6): an object (1.55)
    # -5 + 7.4 > 0, bare table (0.55) -2.4, the reference's own place (less 6) -3.6
    occupied_gain: float = 0.8

    def __post_init__(self) -> None:
        for name, value, unit in (
            ("control_period", self.control_period, self.dt),
            ("vision_period", self.vision_period, self.control_period),
        ):
            ratio = value / unit
            if not (value > 0 and ratio >= 1 and abs(ratio - round(ratio)) < 1e-9):
                raise ValueError(
                    f"AgentParameters: {name} ({value} ms) must be a positive whole multiple "
                    f"of {'dt' if name == 'control_period' else 'control_period'} ({unit} ms)"
                )
