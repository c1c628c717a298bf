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

from intentio.dft import Architecture, Boost, ExternalInput, Recorder
from intentio.dft.numba_stepper import numba_available
from intentio.plans import vocabulary

from .index_memory import IndexMemory, build_index_memory
from .parameters import IndexMemoryParameters, PerceptionParameters, SearchParameters
from .perception import Perception, PerceptionInterface, build_perception
from .ports import OutputPort, wire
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

    def as_dict(self) -> dict:
        """JSON-ready form (the CLI's saccade entries)."""
        return {
            "time_ms": self.time_ms,
            "pan": self.pan,
            "tilt": self.tilt,
            "match": bool(self.match),
            "target": list(self.target),
            "hue": self.hue,
            "shape": self.shape,
            "height": self.height,
        }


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
) -> SearchNetwork:
    """Perception + index memory + the labelled stand-ins for the conceptual structure."""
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
    arch.add(Boost("standin.task", strength=s.standin_production))
    index = arch.add(ExternalInput("standin.index", (s.max_objects,)))
    index.value = np.eye(s.max_objects)[s.standin_index]
    arch.add(ExternalInput("standin.read", (s.max_objects,)))  # nothing read during a search
    wire(arch, OutputPort("standin.production"), perception.inputs["cue_colour"])
    wire(arch, OutputPort("standin.production"), perception.inputs["cue_shape"])
    wire(arch, OutputPort("standin.task"), perception.inputs["task"])
    wire(arch, OutputPort("standin.index"), memory.inputs["index"])
    wire(arch, OutputPort("standin.read"), memory.inputs["read.reach"])
    wire(arch, perception.outputs["attended_location"], memory.inputs["location"])
    wire(arch, perception.outputs["match"], memory.inputs["gate"])
    interface = PerceptionInterface(arch, perception, fixation_height=s.fixation_height)
    return SearchNetwork(arch, perception, memory, interface, s)


def memory_location(network: SearchNetwork) -> tuple[float, float] | None:
    """Table (x, y) of the index-memory peak in the searched slice (an observation)."""
    memory = network.arch[network.index_memory.outputs["memory"].element].output
    return network.index_memory.grid.centroid(memory[network.params.standin_index])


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
) -> SearchResult:
    """Search the world for the cued object; see the module docstring."""
    if encoder is None:
        from intentio.agent.io import encode_observation

        p = perception_params or PerceptionParameters()

        def encoder(obs):
            return encode_observation(obs, grid=tuple(p.retina), n_hue=p.hue_samples)

    grid = TableGrid.over_table(world.scene.table.size, 0.01)
    net = build_search(grid, cue, seed, params, perception_params, backend=backend)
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
        obs = world.observe()
        io.sense(encoder(obs), obs)
        arch.run(duration=s.control_period)
        elapsed += s.control_period
        command = io.saccade_command()
        if command is not None:
            world.command(camera=command)
        world.step(s.control_period)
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
