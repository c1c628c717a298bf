"""Visual search in the world: the perception sub-network coupled to the camera.

:func:`run_search` builds an architecture with perception and index memory, feeds the cue as the
conceptual structure's production would (a labelled stand-in: a fixed ``standin.production``
input with the cued colour and shape concepts on, a fixed search task and a fixed object index
for the index-memory write), and runs the loop per control period: observation -> retinal
features -> sensor inputs (:class:`PerceptionInterface`), ``arch.run(period)``, the saccade
target peak -> ``World.command(camera=...)``, ``world.step``. The search ends when the search
CoS (found) or the condition-of-failure node (not found) is on; both are nodes of the network,
the loop only observes them. ``max_time_ms`` only bounds a run that reached neither.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from intentio.dft import Architecture, ExternalInput, Projection, Recorder
from intentio.dft.numba_stepper import numba_available
from intentio.plans import vocabulary

from .index_memory import IndexMemory, build_index_memory
from .io.vacancy import vacancy_evidence
from .parameters import IndexMemoryParameters, PerceptionParameters, SearchParameters
from .perception import Perception, PerceptionInterface, build_perception
from .ports import OutputPort, wire
from .scene_memory import SceneMemory, build_scene_memory, recall_on_table_grid
from .table_grid import TableGrid


@dataclass
class Fixation:
    """One saccade and what was attended at its end."""

    time_ms: float  # when the saccade CoS fired (camera settled on the target)
    pan: float  # radians
    tilt: float
    target: tuple[float, float]  # table (x, y) of the saccade target peak, m
    hue: float | None = None  # attended colour (deg), shape and height (m), when they formed
    shape: str | None = None
    height: float | None = None
    match: bool | None = None  # search CoS (True) or mismatch (False) during this fixation


@dataclass
class SearchResult:
    """How a search ended: ``found`` (search CoS) or not (failure node or time out)."""

    found: bool
    ended: bool  # the search CoS or the failure node fired (False: max_time_ms ran out)
    location: tuple[float, float] | None  # index-memory peak, table (x, y) m
    saccades: list[Fixation]
    time_ms: float
    events: list[dict] = field(default_factory=list)
    frames: list[dict] = field(default_factory=list)  # camera frames at fixations (figures)
    recorder: Recorder | None = None
    network: SearchNetwork | None = None  # the architecture, for read-outs and figures


@dataclass
class SearchNetwork:
    """The architecture of a search run and its parts."""

    arch: Architecture
    perception: Perception
    index_memory: IndexMemory
    interface: PerceptionInterface
    params: SearchParameters
    scene_memory: SceneMemory | None = None


def cue_vector(colour: str | None, shape: str | None, strength: float = 1.0) -> np.ndarray:
    """The production pattern of a cue over the object concepts (stand-in for C_O)."""
    concepts = vocabulary.object_concepts()
    vector = np.zeros(len(concepts))
    for concept, known in ((colour, vocabulary.COLOURS), (shape, vocabulary.SHAPES)):
        if concept is None:
            continue
        if concept not in known:
            raise ValueError(f"unknown cue concept {concept!r}; known: {', '.join(known)}")
        vector[concepts.index(concept)] = strength
    return vector


def build_search(
    grid: TableGrid,
    cue: tuple[str | None, str | None],
    seed: int = 0,
    params: SearchParameters | None = None,
    perception_params: PerceptionParameters | None = None,
    memory_params: IndexMemoryParameters | None = None,
    backend: str | None = None,
    scene_memory: bool = False,
) -> SearchNetwork:
    """Perception + index memory (+ scene memory) + the labelled stand-ins for the
    conceptual structure."""
    s = params or SearchParameters()
    if backend is None:
        backend = "numba" if numba_available() else "numpy"
    arch = Architecture(dt=s.dt, seed=seed, backend=backend)
    perception = build_perception(arch, grid, perception_params)
    memory = build_index_memory(arch, grid, s.max_objects, memory_params, readers=("reach",))
    # stand-ins for the conceptual structure (labelled): the production of the cue concepts,
    # the search task, the searched object index
    production = arch.add(ExternalInput("standin.production", (len(vocabulary.object_concepts()),)))
    production.value = cue_vector(*cue, strength=s.standin_production)
    arch.add(ExternalInput("standin.task")).value = s.standin_production
    index = arch.add(ExternalInput("standin.index", (s.max_objects,)))
    index.value = np.eye(s.max_objects)[s.standin_index]
    arch.add(ExternalInput("standin.read", (s.max_objects,)))  # nothing read during a search
    wire(arch, OutputPort("standin.production"), perception.inputs["cue_colour"])
    wire(arch, OutputPort("standin.production"), perception.inputs["cue_shape"])
    wire(arch, OutputPort("standin.task"), perception.inputs["task"])
    wire(arch, OutputPort("standin.index"), memory.inputs["index"])
    wire(arch, OutputPort("standin.read"), memory.inputs["read.reach"])
    wire(arch, perception.outputs["attended_place"], memory.inputs["location"])
    wire(arch, perception.outputs["match"], memory.inputs["gate"])
    scene = _add_scene_memory(arch, grid, perception) if scene_memory else None
    interface = PerceptionInterface(arch, perception, fixation_height=s.fixation_height)
    return SearchNetwork(arch, perception, memory, interface, s, scene)


def _add_scene_memory(arch: Architecture, grid: TableGrid, perception: Perception) -> SceneMemory:
    """Scene memory fed by what perception attends; its recall of cued hues into the priority
    map. ``sensors.empty`` (bare table seen, host-set each tick) lets it forget moved objects."""
    scene = build_scene_memory(arch, None, grid, perception.params.hue_samples)
    arch.add(ExternalInput("sensors.empty", grid.shape))
    out = perception.outputs
    wire(arch, out["attended_location"], scene.inputs["attended_location"])
    wire(arch, out["attended_colour"], scene.inputs["attended_hue"])
    wire(arch, out["attention"], scene.inputs["attending"], Projection((None, None), (), "max"))
    wire(arch, out["cue_colour"], scene.inputs["cue_hue"])
    wire(arch, OutputPort("sensors.empty"), scene.inputs["empty"])
    wire(arch, scene.outputs["recall"], perception.inputs["recall"], recall_on_table_grid(scene))
    return scene


def memory_location(network: SearchNetwork) -> tuple[float, float] | None:
    """Table (x, y) of the index-memory peak in the searched slice (an observation)."""
    memory = network.arch[network.index_memory.outputs["memory"].element].output
    index = int(np.argmax(network.arch["standin.index"].value))  # the slice being written
    return network.index_memory.grid.centroid(memory[index])


def default_encoder(params: PerceptionParameters | None = None) -> Callable:
    """The vision front end at the perception fields' resolution."""
    from intentio.agent.io import encode_observation

    p = params or PerceptionParameters()

    def encoder(obs):
        return encode_observation(obs, grid=tuple(p.retina), n_hue=p.hue_samples)

    return encoder


def _tick(world, net: SearchNetwork, encoder: Callable):
    """One control period: sense, think, act. Returns the observation it started from."""
    arch, s = net.arch, net.params
    obs = world.observe()
    features = encoder(obs)
    net.interface.sense(features, obs)
    if net.scene_memory is not None:  # sensor encoding for scene memory: bare table seen
        arch["sensors.empty"].value = vacancy_evidence(
            features.table_xy, features.saliency, net.perception.grid
        )
    arch.run(duration=s.control_period)
    command = net.interface.saccade_command()
    if command is not None:
        world.command(camera=command)
    world.step(s.control_period)
    return obs


def next_search(world, net: SearchNetwork, cue, index: int, encoder: Callable | None = None):
    """Switch a network to a new cue and object index the way the conceptual structure's
    production would (labelled stand-in): the search task drops for ``task_gap`` ms (which ends
    the last search's CoS, failure and inhibition of return), then comes back with the new cue.
    Scene memory and the memory of what was seen stay."""
    encoder = encoder or default_encoder(net.perception.params)
    s = net.params
    net.arch["standin.task"].value = 0.0
    for _ in range(round(s.task_gap / s.control_period)):
        _tick(world, net, encoder)
    net.arch["standin.production"].value = cue_vector(*cue, strength=s.standin_production)
    net.arch["standin.index"].value = np.eye(s.max_objects)[index]
    net.arch["standin.task"].value = s.standin_production


def run_search(
    world,
    cue: tuple[str | None, str | None],
    seed: int = 0,
    max_time_ms: float = 30000.0,
    encoder: Callable | None = None,
    params: SearchParameters | None = None,
    perception_params: PerceptionParameters | None = None,
    record: tuple[str, ...] = (),
    keep_frames: bool = False,
    backend: str | None = None,
    scene_memory: bool = False,
    network: SearchNetwork | None = None,
) -> SearchResult:
    """Search the world for the cued object; see the module docstring. With ``network`` (set
    up for this cue by :func:`next_search`) the search continues in that architecture."""
    encoder = encoder or default_encoder(perception_params)
    if network is None:
        grid = TableGrid.over_table(world.scene.table.size, 0.01)
        net = build_search(
            grid, cue, seed, params, perception_params, backend=backend, scene_memory=scene_memory
        )
    else:
        net = network
    arch, io, s = net.arch, net.interface, net.params
    recorder = Recorder(arch, record, interval=s.control_period) if record else None

    def out(port) -> float:
        return float(arch[port.element].output.max())

    ports = net.perception.outputs
    fixations: list[Fixation] = []
    events: list[dict] = []
    frames: list[dict] = []
    fixated = mismatched = False
    elapsed = 0.0
    ended = found = False
    while elapsed < max_time_ms:
        obs = _tick(world, net, encoder)
        elapsed += s.control_period
        now_fixated = out(ports["fixation"]) > s.end_threshold
        now_mismatch = out(ports["mismatch"]) > s.end_threshold
        if now_fixated and not fixated:
            target = io.grid.centroid(arch[ports["priority"].element].output) or (np.nan,) * 2
            fixations.append(Fixation(elapsed, obs.pan, obs.tilt, tuple(map(float, target))))
            events.append({"time_ms": elapsed, "event": "fixation", "pan": obs.pan,
                           "tilt": obs.tilt})  # fmt: skip
            if keep_frames:
                priority = arch[ports["priority"].element].output.copy()
                frames.append({"time_ms": elapsed, "rgb": obs.rgb.copy(), "priority": priority})
        if fixations and fixations[-1].match is None:
            f = fixations[-1]
            f.hue = io.attended_hue() if f.hue is None else f.hue
            f.shape = io.attended_shape() if f.shape is None else f.shape
            f.height = io.attended_height() if f.height is None else f.height
            if now_mismatch and not mismatched:
                f.match = False
                events.append({"time_ms": elapsed, "event": "mismatch"})
        fixated, mismatched = now_fixated, now_mismatch
        if out(ports["match"]) > s.end_threshold:
            found = ended = True
            if fixations:
                fixations[-1].match = True
            events.append({"time_ms": elapsed, "event": "search_cos"})
        elif out(ports["failure"]) > s.end_threshold:
            ended = True
            events.append({"time_ms": elapsed, "event": "failure"})
        if ended:
            break
    for f in fixations:
        f.match = bool(f.match)
    location = None
    if found:  # let the index-memory write settle (its peak forms within ~100 ms of the CoS)
        for _ in range(10):
            arch.run(duration=s.control_period)
            elapsed += s.control_period
            location = memory_location(net)
            if location is not None:
                break
    return SearchResult(found, ended, location, fixations, elapsed, events, frames, recorder, net)
