"""The whole agent: one neural architecture performing a plan in the world (MODEL.md 3.5, 8).

:func:`build_agent` calls the sub-network builders and then wires them, grouped by the arrows
of the paper's figure; nothing else connects across sub-networks. :class:`Agent` runs the
loop per control period: observation -> sensor encodings -> ``arch.run`` -> gated read-outs ->
``World.command`` -> ``World.step``.

What the stand-ins of the single-sub-network runners did, and the wire that replaces each:

* **search cue**: the conceptual structure's ``object`` production (colour and shape concepts
  of the searched object) is perception's cue; perception's search task is the same production
  summed over the *perceptual* concepts only, so perception searches only while the searched
  object has colours or shapes.
* **relational objects** ("left_of:O2") are found by the relation network: the production's
  relation concepts select the template and, summed, boost the location field; the anchor is
  recalled from index memory through the ``relation`` reader (``relative_to``); the relation
  CoS is the object's match. ``on_top_of`` references are the reference object itself in plans,
  searched by perception like any object.
* **index-memory write** = ``searched`` x (perception's attended location + the relational
  location) x (search CoS + relation CoS).
* **heights**: a height memory per object index (:mod:`.height_memory`) is written with the
  attended height on the match; the target's row drives the motor's carried height, the
  reference's row its place-surface height (a relational place has none: the table).
* **Transport's task** waits for both roles (``roles`` node array, one node per action concept:
  the produced action AND two found roles, as the paper's "target searched, then reference,
  then Transport"); Transport's CoS is the conceptual structure's ``motor_cos``.
* **occupied places** for the relation network: perception's last view of the table (every
  object that was in view, attended or not; a place seen bare since is free).
* **grasp yaw**: an orientation memory per object index (the same builder as the heights) is
  written with perception's attended orientation (the footprint axis of a long object) on the
  match; the target's row and the free space round the arm's target in the last view drive
  the grasp network's yaw field (:mod:`.grasp`) while Grab reaches, Transport holds its peak;
  :meth:`Agent.grasp_yaw` reads it out (no peak: the default yaw). A long target's place
  axis (where its body clears the neighbours at the relation's place) is written into the
  same memory at the relational object's index by the relation's CoS; read at the
  reference, it turns the yaw field during the Place.
* **putting off**: the relation network's condition of failure (a relational location searched
  for seconds without a place) and a search given up (perception's condition of failure held
  for seconds: ``agent.give_up``) are the conceptual structure's dissatisfaction: the action is
  put off (``DEFER``) until another action is done, which may clear the place or the view.
* **anchors**: the relation network reads the anchor's place from index memory; an anchor not
  yet found (Figure 1 in the order A3 first: A4's "right of O2" before any search of O2) is
  searched first, selected by the conceptual structure's ``NEED`` nodes (see concepts.py).
* **rest**: while no Transport intention is on and the arm target holds no peak, the read-out
  sends the arm to where it started (out of the camera's view): a body's rest posture, gated
  by the Transport node, not a decision (a parked arm hid the objects of the next search).
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from intentio.dft import (
    AbsSigmoid,
    Architecture,
    ExternalInput,
    NeuralField,
    Projection,
    StaticGain,
    WeightMatrix,
)
from intentio.plans import Plan, action_concepts, object_concepts, vocabulary
from intentio.threads import lower_priority

from .concepts import PREFIX, ConceptualStructure, build_conceptual_structure
from .grasp import Grasp, build_grasp, yaw_of
from .height_memory import (
    HeightMemory,
    build_feature_memory,
    build_height_memory,
    recall_over_objects,
)
from .index_memory import IndexMemory, build_index_memory, recall_over_indices
from .motor import Motor, build_motor
from .motor.interface import BODY_SENSORS
from .parameters import AgentParameters
from .perception import Perception, build_perception, concept_to_hue
from .perception.interface import RetinalFeatures, RetinalInputs
from .ports import InputPort, OutputPort, wire
from .relations import Relations, build_relations, relation_selection
from .scene_memory import SceneMemory, build_scene_memory, recall_on_table_grid
from .table_grid import TableGrid

DEFAULT_YAW = 0.0  # rad: the gripper's yaw at the start (fingers closing along the table's x)


@dataclass(frozen=True)
class EncodedImage:
    """One camera image as the fields take it: the retinal features, the bare-table
    evidence for scene memory, and perception's image-only inputs."""

    features: RetinalFeatures
    vacancy: np.ndarray
    inputs: RetinalInputs


@dataclass(frozen=True)
class AgentNetwork:
    """The sub-network handles of one agent architecture."""

    arch: Architecture
    grid: TableGrid
    params: AgentParameters
    concepts: ConceptualStructure
    perception: Perception
    scene_memory: SceneMemory
    index_memory: IndexMemory
    heights: HeightMemory
    orientations: HeightMemory
    relations: Relations
    motor: Motor
    grasp: Grasp
    roles: str  # element: the action concept whose roles are both found
    vacancy: str  # sensor element: scene memory's bare-table evidence
    motor_sensors: dict[str, str]


def _concept_mask(names) -> np.ndarray:
    concepts = object_concepts()
    return np.array([[1.0 if c in names else 0.0 for c in concepts]])


def build_agent(
    arch: Architecture, params: AgentParameters, plan: Plan | None, grid: TableGrid
) -> AgentNetwork:
    """Build every sub-network, wire them (the figure's arrows), load ``plan`` if given."""
    p = params
    n_o = p.concepts.max_objects
    concepts = build_conceptual_structure(arch, p.concepts)
    perception = build_perception(arch, grid, p.perception)
    scene = build_scene_memory(arch, p.scene_memory, grid, n_hue=p.perception.hue_samples)
    memory = build_index_memory(arch, grid, n_o, p.index_memory, readers=("reach", "relation"))
    heights = build_height_memory(arch, n_o, p.perception, p.motor.arm, p.heights)
    n_axis = p.perception.orientation_samples
    orientations = build_feature_memory(
        arch, n_o, np.eye(n_axis), p.orientations, "orientations.", "orientation",
        ("target", "reference"),
    )  # fmt: skip
    relations = build_relations(arch, grid, p.relations)
    motor = build_motor(arch, grid, n_o, p.motor)
    grasp = build_grasp(arch, grid, n_axis, p.grasp, DEFAULT_YAW)
    roles = _add_roles(arch, p, n_o)
    vacancy = arch.add(ExternalInput("sensor.vacancy", grid.shape)).name
    sensors = {}
    for name in BODY_SENSORS:
        sensors[name] = arch.add(ExternalInput(f"sensor.{name}", motor.inputs[name].shape)).name

    c, ci = concepts.outputs, concepts.inputs
    pe, pi = perception.outputs, perception.inputs
    perceptual = _concept_mask((*vocabulary.COLOURS, *vocabulary.SHAPES))
    relational = _concept_mask(relations.relations)

    # conceptual structure -> search: cue, task (perceptual objects only), relation template
    wire(arch, c["object"], pi["cue_colour"])
    wire(arch, c["object"], pi["cue_shape"])
    wire(arch, c["object"], pi["task"], WeightMatrix(perceptual, ()))
    wire(arch, c["object"], relations.inputs["relation"], relation_selection())
    wire(arch, c["object"], relations.inputs["boost"], WeightMatrix(relational, ()))
    wire(arch, c["object"], relations.inputs["searching"], WeightMatrix(relational, ()))
    wire(arch, c["object"], relations.inputs["urgency"], WeightMatrix(relational, ()))
    wire(arch, c["relative_to"], memory.inputs["read.relation"])
    wire(arch, memory.outputs["recall.relation"], relations.inputs["reference"],
         recall_over_indices(n_o, grid))  # fmt: skip

    # scene memory <-> perception: what was attended where; the cue's hue recalls places
    wire(arch, pe["attended_location"], scene.inputs["attended_location"])
    wire(arch, pe["attended_colour"], scene.inputs["attended_hue"])
    wire(arch, pe["fixation"], scene.inputs["attending"])
    wire(arch, OutputPort(vacancy), scene.inputs["empty"])
    hue_cue = concept_to_hue(p.perception) / max(p.perception.cue_hue_amplitude, 1e-9)
    wire(arch, c["object"], scene.inputs["cue_hue"], WeightMatrix(hue_cue))
    wire(arch, scene.outputs["recall"], pi["recall"], recall_on_table_grid(scene),
         StaticGain(p.recall_gain))  # fmt: skip
    # occupied places: the table as last seen, every object that was in view (attended or
    # not; scene memory holds attended objects only, and a banana was put onto a donut seen
    # in passing but never attended: layouts 19 and 20 of the trials)
    wire(arch, pe["last_view"], relations.inputs["occupied"], StaticGain(p.occupied_gain))

    # found: the search CoS or the relation CoS is the match of the searched object
    for found in (pe["match"], relations.outputs["cos"]):
        wire(arch, found, ci["match"])
        wire(arch, found, memory.inputs["gate"])
    wire(arch, c["searched"], memory.inputs["index"])
    wire(arch, pe["attended_place"], memory.inputs["location"])
    wire(arch, relations.outputs["location"], memory.inputs["location"])
    wire(arch, c["searched"], heights.inputs["index"])
    wire(arch, pe["attended_height"], heights.inputs["height"])
    wire(arch, pe["match"], heights.inputs["gate"])
    wire(arch, c["searched"], orientations.inputs["index"])
    wire(arch, pe["attended_orientation"], orientations.inputs["orientation"])
    wire(arch, pe["match"], orientations.inputs["gate"])
    wire(arch, c["target"], orientations.inputs["read.target"])
    wire(arch, c["reference"], orientations.inputs["read.reference"])

    # grasp yaw: the target's remembered axis and the free space round the arm's target
    wire(arch, orientations.outputs["recall.target"], grasp.inputs["axis"],
         recall_over_objects(n_o, n_axis))  # fmt: skip
    wire(arch, motor.outputs["arm_target"], grasp.inputs["target"])
    wire(arch, pe["last_view"], grasp.inputs["occupied"])
    behaviours = motor.behaviours
    wire(arch, OutputPort(behaviours["grab.reach"].intention), grasp.inputs["reaching"])
    wire(arch, OutputPort(behaviours["transport"].intention), grasp.inputs["holding"])
    # a long target's place axis: chosen with the relation's place, remembered at its index
    # (the relation's CoS writes it as it writes the place), turned to during the Place
    for port in ("long", "keep_axis"):
        wire(arch, orientations.outputs["recall.target"], grasp.inputs[port],
             recall_over_objects(n_o, n_axis))  # fmt: skip
    wire(arch, relations.outputs["location"], grasp.inputs["place"])
    wire(arch, grasp.outputs["place_axis"], orientations.inputs["orientation"])
    wire(arch, relations.outputs["cos"], orientations.inputs["gate"])
    wire(arch, orientations.outputs["recall.reference"], grasp.inputs["place_recall"],
         recall_over_objects(n_o, n_axis))  # fmt: skip
    wire(arch, OutputPort(behaviours["place"].intention), grasp.inputs["placing"])

    # conceptual structure -> motor: the task once both roles are found, the role indices
    wire(arch, OutputPort(roles), motor.inputs["task"])
    wire(arch, c["target"], motor.inputs["target_index"])
    wire(arch, c["reference"], motor.inputs["reference_index"])
    wire(arch, motor.outputs["read.target"], memory.inputs["read.reach"])
    wire(arch, motor.outputs["read.reference"], memory.inputs["read.reach"])
    wire(arch, memory.outputs["recall.reach"], motor.inputs["recall"])
    wire(arch, c["target"], heights.inputs["read.target"])
    wire(arch, c["reference"], heights.inputs["read.reference"])
    h = heights.samples
    wire(arch, heights.outputs["recall.target"], motor.inputs["target_height"],
         recall_over_objects(n_o, h))  # fmt: skip
    wire(arch, heights.outputs["recall.reference"], motor.inputs["place_height"],
         recall_over_objects(n_o, h))  # fmt: skip
    for name, element in sensors.items():
        wire(arch, OutputPort(element), motor.inputs[name])

    # motor -> conceptual structure: Transport's CoS is the action's condition of satisfaction
    wire(arch, motor.outputs["cos"], ci["motor_cos"])
    # no place for a relational location, or a search given up: the action is put off until
    # another one is done
    wire(arch, relations.outputs["failure"], ci["dissatisfaction"])
    wire(arch, OutputPort(_add_give_up(arch, p, pe["failure"])), ci["dissatisfaction"])

    if plan is not None:
        concepts.load_plan(plan)
    return AgentNetwork(
        arch, grid, p, concepts, perception, scene, memory, heights, orientations, relations,
        motor, grasp, roles, vacancy, sensors,
    )  # fmt: skip


def _add_give_up(arch: Architecture, p: AgentParameters, failure: OutputPort) -> str:
    """A slow node: the search's condition of failure held for seconds (a search given up)."""
    name = "agent.give_up"
    c = p.concepts
    arch.add(
        NeuralField(
            name, tau=p.give_up_tau, resting_level=c.resting_level,
            sigmoid=AbsSigmoid(beta=c.beta), input_noise_gain=0.0,
        )
    )  # fmt: skip
    wire(arch, failure, InputPort(name, couplings=(StaticGain(p.give_up_gain),)))
    return name


def _add_roles(arch: Architecture, p: AgentParameters, n_o: int) -> str:
    """One node per action concept: on while that concept is produced and two object roles
    of the active action are found (-5 + 1.5 + 2 x 2 > 0; one role: -1.5)."""
    name = "agent.roles"
    ca = len(action_concepts())
    c = p.concepts
    arch.add(
        NeuralField(
            name,
            sizes=(ca,),
            tau=p.roles_tau,
            resting_level=c.resting_level,
            sigmoid=AbsSigmoid(beta=c.beta),
            input_noise_gain=c.noise,
        )
    )
    arch.connect(PREFIX + "production.action", name, StaticGain(p.roles_action_gain))
    found = InputPort(name, couplings=(StaticGain(p.roles_match_gain),), shape=(ca,))
    arch.connect(
        PREFIX + "MATCH",
        found.element,
        Projection((None, 0), (n_o,), "max"),
        Projection((None,), (), "sum"),
        Projection((), (ca,)),
        *found.couplings,
    )
    return name


class Agent:
    """The agent in a world: builds the architecture for ``plan`` and runs the loop.

    :meth:`step` is one control period: sense (retinal features, vacancy, body) -> field
    inputs; the saccade target, arm target and aperture read out of the fields ->
    ``World.command``; then ``World.step`` on the motor thread while ``arch.run`` integrates
    the same period (``pipelined_motor``; in line: ``arch.run``, then the read-outs, command
    and ``World.step``). ``timing`` accumulates wall time per part."""

    def __init__(
        self,
        world,
        plan: Plan,
        params: AgentParameters | None = None,
        seed: int | None = None,
        backend: str | None = None,
    ) -> None:
        from dataclasses import replace

        from intentio.dft.numba_stepper import numba_available

        from .io import encode_observation
        from .io.vacancy import vacancy_evidence
        from .perception import PerceptionInterface
        from .vision_stream import VisionStream

        p = params or AgentParameters()
        if seed is not None:
            p = replace(p, seed=seed)
        # as many indices as the plan needs: index memory is N_O x table plane per reader
        sizes = {"max_actions": len(plan.actions), "max_objects": max(2, len(plan.objects))}
        p = replace(p, concepts=replace(p.concepts, **sizes))
        self.params, self.world, self.plan = p, world, plan
        backend = backend or ("numba" if numba_available() else "numpy")
        self.arch = Architecture(dt=p.dt, seed=p.seed, dtype=p.dtype, backend=backend)
        self.grid = TableGrid.over_table(world.scene.table.size, 0.01)
        self.network = build_agent(self.arch, p, plan, self.grid)
        self.interface = PerceptionInterface(
            self.arch, self.network.perception, fixation_height=p.fixation_height
        )
        retina, n_hue = tuple(p.perception.retina), p.perception.hue_samples
        grid, interface = self.grid, self.interface  # not self: no cycle through the stream

        def encode(obs) -> EncodedImage:  # on the vision thread: reads no field
            features = encode_observation(obs, grid=retina, n_hue=n_hue)
            vacancy = vacancy_evidence(features.table_xy, features.saliency, grid)
            return EncodedImage(features, vacancy, interface.retinal_inputs(features))

        self.vision = VisionStream(encode, delayed=p.pipelined_vision)
        self._previous_body = None
        self.yaw = 0.0  # the gripper yaw last commanded (rad; the arm starts at 0)
        self.rest = tuple(float(v) for v in world.observe(images=False).ee_position)
        self.observation = None
        self.features = None
        self._image: EncodedImage | None = None
        self.image_time_ms: float | None = None  # when the image the fields hold was taken
        self._seen_at: float | None = None  # simulated time of the last camera image (ms)
        self._timing = {"engine": 0.0, "sense": 0.0, "physics": 0.0, "physics_wait": 0.0}
        self._motor_thread = ThreadPoolExecutor(
            1, thread_name_prefix="intentio-motor", initializer=lower_priority
        )

    @property
    def timing(self) -> dict[str, float]:
        """Wall seconds per part: ``engine``, ``sense`` (host-side sensor encoding every
        tick), ``vision_wait`` (waiting for a frame) and ``physics_wait`` (for the world) on
        the loop's thread (:attr:`loop_parts`, whose sum is its busy time); ``physics`` on the
        motor thread (on the loop's without ``pipelined_motor``), ``render`` and ``encode`` on
        the camera and vision threads."""
        return {**self._timing, **self.vision.timing}

    @property
    def loop_parts(self) -> tuple[str, ...]:
        """The keys of :attr:`timing` measured on the loop's thread (their sum is its busy
        time); the others are beside it."""
        if self.params.pipelined_motor:
            return ("engine", "sense", "vision_wait", "physics_wait")
        return ("engine", "sense", "vision_wait", "physics")

    def close(self) -> None:
        """End the vision and motor threads (the world is the caller's to close)."""
        self.vision.close()
        self._motor_thread.shutdown(wait=True)

    def grasp_yaw(self) -> float:
        """The gripper yaw: the grasp network's yaw peak (across a long target, the fingers
        on bare table), as the equivalent yaw (the gripper is symmetric) nearest the last
        one. Without a peak (no Transport) the gripper takes its default yaw again, as it
        takes its rest posture (a donut grasped with the yaw left from a banana was put
        3.8 cm off its plate, Figure 1 seed 0)."""
        code = self.arch[self.network.grasp.outputs["yaw"].element].output
        wanted = yaw_of(code, DEFAULT_YAW)
        self.yaw = min((wanted + k * math.pi for k in range(-2, 3)),
                       key=lambda y: abs(y - self.yaw))  # fmt: skip
        return self.yaw

    def _vision_due(self) -> bool:
        if self._seen_at is None:
            return True
        return self.arch.time - self._seen_at >= self.params.vision_period - 1e-9

    def sense(self) -> None:
        """Observation -> every sensor input of the architecture. A camera image is taken
        every ``vision_period`` and reaches the fields then or, with ``pipelined_vision``,
        one vision period later (drawn and encoded on other threads meanwhile); between
        images the retinal features are held while the body and the camera angles (gaze,
        camera speed) are sensed every tick."""
        import time
        from dataclasses import replace

        from .motor.interface import encode_body

        t0 = time.perf_counter()
        obs = self.world.observe(images=False)
        if self._vision_due():
            self._seen_at = self.arch.time
            t1 = time.perf_counter()
            image_obs, self._image = self.vision.next(self.world)
            self.image_time_ms = image_obs.time_ms
            t0 += time.perf_counter() - t1  # the stream's own account (vision_wait)
            self.arch[self.network.vacancy].value = self._image.vacancy
        else:  # the last picture
            image_obs = self.observation
        obs = replace(obs, rgb=image_obs.rgb, depth=image_obs.depth)
        features = self._image.features
        self.interface.sense(features, obs, self._image.inputs)
        net, p = self.network, self.params
        values = encode_body(
            self.grid, p.motor, obs.ee_position, obs.gripper_opening, obs.holding,
            self._previous_body, p.control_period,
        )  # fmt: skip
        self._previous_body = (np.asarray(obs.ee_position, float), obs.gripper_opening)
        for name, element in net.motor_sensors.items():
            self.arch[element].value = values[name]
        self.observation, self.features = obs, features
        self._timing["sense"] += time.perf_counter() - t0

    def command(self) -> None:
        """Read the saccade target, arm target, aperture and yaw out of the fields and give
        them to the world (observation of the fields only)."""
        from .motor.interface import motor_command

        camera = self.interface.saccade_command()
        command = motor_command(self.arch, self.network.motor)
        ee_target = command.ee_target
        transport = self.network.motor.behaviours["transport"].intention
        if ee_target is None and float(self.arch[transport].output) < 0.5:
            ee_target = self.rest  # no behaviour holds the arm: it returns to rest, out of view
        self.world.command(
            ee_target=ee_target, gripper=command.gripper, camera=camera, yaw=self.grasp_yaw()
        )

    def _move(self) -> float:
        import time

        t0 = time.perf_counter()
        self.world.step(self.params.control_period)
        return time.perf_counter() - t0

    def step(self) -> None:
        """One control period of the closed loop."""
        import time

        if self.arch.needs_compile() and self._vision_due():
            # the first period: the engine is built while the first image is drawn and
            # encoded (loading the compiled vision kernels takes a second or more)
            self.vision.start(self.world)
            self.arch.compile()
        self.sense()
        period = self.params.control_period
        if self.params.pipelined_motor:
            self.command()
            moving = self._motor_thread.submit(self._move)
            t0 = time.perf_counter()
            try:
                self.arch.run(duration=period)
            finally:  # the world ends the period too, whatever the engine did
                t1 = time.perf_counter()
                self._timing["physics"] += moving.result()
            self._timing["engine"] += t1 - t0
            self._timing["physics_wait"] += time.perf_counter() - t1
        else:
            t0 = time.perf_counter()
            self.arch.run(duration=period)
            t1 = time.perf_counter()
            self.command()
            self._timing["physics"] += self._move()
            self._timing["engine"] += t1 - t0
