"""What a closed-loop run of the agent leaves behind, before it is written to a run directory.

The loop (``agent.py``) fills a :class:`RunResult`; ``intentio.viz.report`` writes it as the run
directory (``report.json``, ``report.md``, ``events.jsonl``, ``recording.h5``, ``figures/``).
Ground truth appears only in the evaluation fields (``objects``, ``satisfied``), never in what the
agent used.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from intentio.dft import Recording

from .events import EventLog

if TYPE_CHECKING:  # the report draws them; the agent layer does not import viz at run time
    from intentio.viz.timeline import TimelineRows


@dataclass
class Snapshot:
    """The state at one key moment (Figure-4 style): what the camera saw and the fields held.

    Field maps are on the table grid (``rows`` along x, ``cols`` along y, see ``table_extent``).
    """

    time_ms: float
    label: str  # e.g. "A1 · search O1 · fixation", "A1 · Grab · Reach"
    camera_rgb: np.ndarray  # H x W x 3 uint8, the robot's camera
    fixation_px: tuple[float, float] | None  # (column, row) of the fixated point in the image
    priority: np.ndarray | None  # 2-D activation of the priority map (table plane)
    index_memory: np.ndarray | None  # (N_O, rows, cols) activation, or its max over objects
    arm_target: np.ndarray | None  # 2-D activation of the arm-target field
    table_extent: tuple[float, float, float, float] = (-0.3, 0.3, -0.25, 0.25)  # x0, x1, y0, y1
    object_labels: tuple[str, ...] = ()  # plan object names in index order (for index_memory)


@dataclass
class ActionRecord:
    """One action of the plan: when its index was active, whether it was satisfied."""

    start_ms: float | None = None
    end_ms: float | None = None  # when its Transport CoS fired
    satisfied: bool = False  # judged from ground truth with the relation geometry


@dataclass
class Stall:
    """Where a run that made no progress stopped: the active action, the behaviour or search
    it was in, and what the relevant fields held (maxima of activation)."""

    time_ms: float
    action: str | None
    stage: str  # "search", "reach", "grasp", "place", "relation", "stall"
    behaviour: str
    fields: dict[str, float] = field(default_factory=dict)
    message: str = ""


@dataclass
class RunResult:
    """A finished (or interrupted) closed-loop run."""

    plan_path: str
    scene_path: str
    seed: int
    events: EventLog
    recording: Recording  # concept arrays, DR, priority map, arm target (downsampled)
    snapshots: list[Snapshot]
    overview_rgb: np.ndarray | None  # final overview image of the table
    order: list[str]  # actions in the order their Transport CoS fired
    actions: dict[str, ActionRecord]
    objects: dict[str, list[float]]  # scene object -> final [x, y, z] (ground truth)
    complete: bool  # the plan's `complete` node is on
    success: bool  # every action satisfied, in an allowed order, and complete
    sim_time_ms: float
    wall_time_s: float
    timing_s: dict[str, float] = field(default_factory=dict)  # Agent.timing and the rest
    # the parts of timing_s measured on threads beside the loop's (the rest sum to its time)
    timing_beside: tuple[str, ...] = ()
    stall: Stall | None = None
    interrupted: bool = False  # Ctrl-C
    version: str = ""
    backend: str = ""
    frames: list[np.ndarray] = field(default_factory=list)  # video frames (only with --video)
    precision: str = ""  # the fields' dtype (float32, float64)
    # rows of the timeline figure (TimelineRows.from_structure(structure)); None: derived from
    # the plan with the default concept vocabulary
    timeline_rows: TimelineRows | None = None

    @property
    def real_time_factor(self) -> float:
        """Simulated time over wall time."""
        return self.sim_time_ms / 1000.0 / self.wall_time_s if self.wall_time_s > 0 else 0.0
