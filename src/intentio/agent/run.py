"""One closed-loop run of a plan in the world: :func:`run_plan` -> :class:`RunResult`.

The loop only steps the :class:`~intentio.agent.agent.Agent` and observes: probes turn node
crossings into events, a recorder keeps the concept arrays, DR, the priority map, the arm
target and the grasp yaw, snapshots are taken after each match and at each Reach start. The
run ends when the plan's ``complete`` node has been on for ``settle_ms``, at ``max_time_s``,
at a stall (no progress event for ``stall_ms`` of simulated time) or on Ctrl-C.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from intentio.dft import Recorder
from intentio.plans import load_plan
from intentio.world import World, load_scene

from .agent import Agent
from .concepts import PREFIX
from .evaluation import judge
from .events import EventLog, Probe
from .motor import SEQUENCE
from .parameters import AgentParameters
from .run_result import ActionRecord, RunResult, Snapshot, Stall

VIDEO_FRAME_MS = 100.0  # simulated ms per frame of video.mp4 (10 frames per second)

CAMERA_SIZE = (256, 192)  # the vision front end's recommended render size
PROGRESS = {"action_done", "match", "relation_cos", "cos", "index_memory_write", "saccade"}


def _probes(agent: Agent) -> list[Probe]:
    net, plan = agent.network, agent.plan
    actions, objects = list(plan.actions), list(plan.objects)
    na, no = len(actions), len(objects)
    pe = net.perception.outputs
    probes = [
        Probe("action_selected", PREFIX + "AC", actions, lambda o: o.max(axis=0)[:na],
              falling_kind="action_deselected"),
        Probe("object_searched", PREFIX + "OC", objects, lambda o: o.max(axis=0)[:no]),
        Probe("saccade", pe["fixation"].element, ["fixation"]),
        Probe("match", pe["match"].element, ["search"]),
        Probe("mismatch", pe["mismatch"].element, ["search"]),
        Probe("search_failure", pe["failure"].element, ["search"]),
        Probe("relation_cos", net.relations.outputs["cos"].element, ["relation"]),
        Probe("index_memory_write", net.index_memory.outputs["memory"].element, objects,
              lambda o: o.max(axis=(1, 2))[:no]),
        Probe("object_found", PREFIX + "MATCH", objects, lambda o: o.max(axis=0)[:no]),
        Probe("action_done", PREFIX + "DONE", actions, lambda o: o[1 : na + 1]),
        Probe("action_deferred", PREFIX + "DEFER", actions, lambda o: o[:na]),
        Probe("relation_failure", net.relations.outputs["failure"].element, ["relation"]),
        Probe("plan_complete", PREFIX + "complete", ["complete"]),
    ]  # fmt: skip
    for b in SEQUENCE:
        probes.append(Probe("cos", net.motor.behaviours[b].memory, [b]))
        probes.append(Probe("intention", net.motor.behaviours[b].intention, [b]))
    return probes


def _on(agent: Agent, element: str) -> np.ndarray:
    return np.asarray(agent.arch[element].output)


PUT_OFF = {  # why an action was put off (the failure event before it) -> its stall behaviour
    "search": "put off: the search found nothing that matches",
    "relation": "put off: no place for its relational location",
}


def stage_of(agent: Agent, put_off: dict[str, str] | None = None) -> tuple[str | None, str, str]:
    """(active action, stage, behaviour) read off the nodes (for progress and stalls);
    ``put_off`` maps an action put off to the stage that gave up (``search``, ``relation``)."""
    net = agent.network
    structure = net.concepts
    active = structure.active_actions()
    action = active[0] if active else None
    deepest_first = sorted(SEQUENCE, key=lambda b: -b.count("."))
    for b in deepest_first:
        if float(_on(agent, net.motor.behaviours[b].intention)) > 0.5:
            stage = "grasp" if b.startswith("grab") else "place"
            return action, stage, b
    searched = structure.selected_objects()
    if searched:
        spec = agent.plan.objects[searched[0]]
        return action, ("relation" if spec.is_location else "search"), f"search {searched[0]}"
    deferred = structure.deferred_actions()
    if action is None and deferred:  # put off, and nothing else can start
        stage = (put_off or {}).get(deferred[0], "relation")
        return deferred[0], stage, PUT_OFF[stage]
    return action, "stall", "nothing"


def describe(agent: Agent) -> str:
    """'A1 transport blue donut on_top_of green plate · Grab · Reach' style."""
    action, stage, behaviour = stage_of(agent)
    if action is None:
        return "no action"
    phrase = agent.plan.phrase(action).replace("[", "").replace("]", "")
    parts = behaviour.split(".") if stage in ("grasp", "place") else [behaviour]
    return " · ".join([f"{action} {phrase}".strip(), *(w[:1].upper() + w[1:] for w in parts)])


def _snapshot(agent: Agent, label: str) -> Snapshot:
    net = agent.network
    obs = agent.observation
    grid = agent.grid
    x0, y0 = grid.to_metres(0, 0)
    x1, y1 = grid.to_metres(grid.rows - 1, grid.cols - 1)
    memory = agent.arch[net.index_memory.outputs["memory"].element].activation
    return Snapshot(
        agent.arch.time,
        label,
        obs.rgb.copy() if obs is not None else np.zeros((1, 1, 3), np.uint8),
        (obs.rgb.shape[1] / 2, obs.rgb.shape[0] / 2) if obs is not None else None,
        agent.arch[net.perception.outputs["priority"].element].activation.copy(),
        memory.copy(),
        agent.arch[net.motor.outputs["arm_target"].element].activation.copy(),
        (float(x0), float(x1), float(y0), float(y1)),
        tuple(agent.plan.objects),
    )


def run_plan(
    plan_path: str | Path,
    scene_path: str | Path,
    seed: int = 0,
    max_time_s: float = 240.0,
    video: bool = False,
    progress: Callable[[float, str, float], None] | None = None,
    params: AgentParameters | None = None,
    stall_ms: float = 30000.0,
    settle_ms: float = 500.0,
    failure_ms: float = 5000.0,
    camera_size: tuple[int, int] = CAMERA_SIZE,
    harness: Callable[[World, Agent, float], None] | None = None,
) -> RunResult:
    """Perform ``plan_path`` on ``scene_path``; see the module docstring. A search whose
    failure node (nothing left that could match) stays on for ``failure_ms``, or
    ``failure_ms`` with no action active and one put off (nothing else could start), ends the
    run as a stall too. ``harness(world, agent, now_ms)`` (evaluation only, e.g. ``intentio
    trials --perturb``) is called after every control step; it may change the world, never
    the agent."""
    plan, scene = load_plan(Path(plan_path)), load_scene(Path(scene_path))
    world = World(scene, seed=seed, width=camera_size[0], height=camera_size[1])
    try:  # the agent's vision thread and the world's camera end whatever happens
        agent = Agent(world, plan, params, seed=seed)
        try:
            return _perform(
                plan_path, scene_path, plan, scene, seed, world, agent, max_time_s, video,
                progress, stall_ms, settle_ms, failure_ms, harness,
            )  # fmt: skip
        finally:
            agent.close()
    finally:
        world.close()


def _perform(
    plan_path, scene_path, plan, scene, seed, world, agent, max_time_s, video, progress,
    stall_ms, settle_ms, failure_ms, harness,
) -> RunResult:  # fmt: skip
    net = agent.network
    log = EventLog()
    probes = _probes(agent)
    recorded = [PREFIX + n for n in ("AC", "AT", "AR", "OC", "DR", "complete")]
    recorded += [net.perception.outputs["priority"].element,
                 net.motor.outputs["arm_target"].element,
                 net.grasp.outputs["yaw"].element]  # fmt: skip
    recorder = Recorder(agent.arch, recorded, interval=100.0)
    snapshots: list[Snapshot] = []
    frames: list[np.ndarray] = []
    actions = {a: ActionRecord() for a in plan.actions}
    order: list[str] = []
    start = time.perf_counter()
    last_progress = 0.0
    complete_since = failed_since = idle_since = None
    gave_up, put_off = "relation", {}  # the last failure event; why each action was put off
    failure = net.perception.outputs["failure"].element
    stall = None
    interrupted = False
    next_frame_ms = 0.0
    try:
        while agent.arch.time < max_time_s * 1000.0:
            agent.step()
            now = agent.arch.time
            if harness is not None:
                harness(world, agent, now)
            for probe in probes:
                for event in probe.check(agent.arch, log):
                    name = event.detail.get("name")
                    if event.kind in PROGRESS:
                        last_progress = now
                    if event.kind in ("search_failure", "relation_failure"):
                        gave_up = event.kind.split("_")[0]
                    elif event.kind == "action_deferred":
                        put_off[name] = gave_up
                    if event.kind == "action_selected":
                        actions[name].start_ms = actions[name].start_ms or now
                    elif event.kind == "action_done":
                        actions[name].end_ms = now
                        order.append(name)
                    elif event.kind == "match":
                        snapshots.append(_snapshot(agent, f"{describe(agent)} · match"))
                    elif event.kind == "intention" and name.endswith("reach"):
                        snapshots.append(_snapshot(agent, f"{describe(agent)}"))
                    elif event.kind == "saccade" and agent.observation is not None:
                        target = agent.interface.saccade_target()
                        event.detail.update(
                            pan=round(agent.observation.pan, 4),
                            tilt=round(agent.observation.tilt, 4),
                            target=None if target is None else [round(v, 3) for v in target],
                        )
                    if event.kind in ("match", "mismatch"):
                        io = agent.interface
                        hue, height = io.attended_hue(), io.attended_height()
                        event.detail.update(
                            hue=None if hue is None else round(hue),
                            shape=io.attended_shape(),
                            height=None if height is None else round(height, 3),
                        )
            if video and now >= next_frame_ms - 1e-9:  # one frame per VIDEO_FRAME_MS
                frames.append(agent.observation.rgb.copy())
                next_frame_ms += VIDEO_FRAME_MS * (1 + (now - next_frame_ms) // VIDEO_FRAME_MS)
            if progress is not None:
                elapsed = time.perf_counter() - start
                progress(now, describe(agent), now / 1000.0 / max(elapsed, 1e-9))
            if net.concepts.is_complete():
                complete_since = now if complete_since is None else complete_since
                if now - complete_since >= settle_ms:
                    break
            else:
                complete_since = None
            if float(agent.arch[failure].output) > 0.5:
                failed_since = now if failed_since is None else failed_since
            else:
                failed_since = None
            structure = net.concepts
            if structure.deferred_actions() and not structure.active_actions():
                idle_since = now if idle_since is None else idle_since
            else:
                idle_since = None
            for since in (failed_since, idle_since):
                if since is not None and now - since >= failure_ms:
                    stall = _stall(agent, now, now - since, put_off)
                    break
            if stall is None and now - last_progress > stall_ms:
                stall = _stall(agent, now, stall_ms, put_off)
            if stall is not None:
                log.add(now, "stall", action=stall.action, stage=stall.stage)
                break
    except KeyboardInterrupt:
        interrupted = True
    wall = time.perf_counter() - start
    truth = {s.name: [round(float(v), 5) for v in s.position] for s in world.ground_truth()}
    complete = net.concepts.is_complete()
    satisfied, success = judge(plan, scene, truth, order, complete)
    for name, ok in satisfied.items():
        actions[name].satisfied = ok
    agent.close()  # its thread done: the timing is final
    timing = {k: round(v, 3) for k, v in agent.timing.items()}
    timing["rest"] = round(wall - sum(agent.timing[k] for k in agent.loop_parts), 3)
    try:
        overview = world.render_overview() if hasattr(world, "render_overview") else None
    except Exception:  # noqa: BLE001 - the overview is a picture, never a reason to fail
        overview = None
    from intentio import __version__

    return RunResult(
        str(plan_path), str(scene_path), seed, log, recorder.recording(), snapshots, overview,
        order, actions, truth, complete, success and not interrupted, agent.arch.time, wall,
        timing, tuple(k for k in timing if k not in (*agent.loop_parts, "rest")), stall,
        interrupted, __version__, agent.arch.backend, frames, precision=str(agent.arch.dtype),
    )  # fmt: skip


def _stall(agent: Agent, now: float, stall_ms: float, put_off: dict[str, str]) -> Stall:
    net = agent.network
    action, stage, behaviour = stage_of(agent, put_off)
    fields = {
        "priority": net.perception.outputs["priority"].element,
        "saccade_target": net.perception.outputs["saccade_target"].element,
        "relations.location": net.relations.outputs["location"].element,
        "arm_target": net.motor.outputs["arm_target"].element,
        "index_memory": net.index_memory.outputs["memory"].element,
        "search_failure": net.perception.outputs["failure"].element,
    }
    maxima = {k: round(float(agent.arch[e].activation.max()), 3) for k, e in fields.items()}
    message = (
        f"no progress for {stall_ms / 1000:.0f} s: action {action or '-'}, {stage} ({behaviour})"
    )
    if maxima["search_failure"] > 0:
        message += "; the search found nothing that matches (search failure node on)"
    return Stall(now, action, stage, behaviour, maxima, message)


def write_minimal_report(result: RunResult, out_dir: str | Path) -> Path:
    """``report.json`` + ``events.jsonl`` (until the run-directory writer replaces it)."""
    from intentio.atomic import atomic_path

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    result.events.write(out / "events.jsonl")
    report = {
        "success": result.success,
        "complete": result.complete,
        "order": result.order,
        "actions": {k: vars(v) for k, v in result.actions.items()},
        "objects": result.objects,
        "sim_time_ms": result.sim_time_ms,
        "wall_time_s": round(result.wall_time_s, 3),
        "real_time_factor": round(result.real_time_factor, 3),
        "timing_s": result.timing_s,
        "timing_beside_the_loop": list(result.timing_beside),
        "seed": result.seed,
        "plan": result.plan_path,
        "scene": result.scene_path,
        "interrupted": result.interrupted,
        "stall": vars(result.stall) if result.stall else None,
        "version": result.version,
        "backend": result.backend,
    }
    with atomic_path(out / "report.json") as tmp, open(tmp, "w", encoding="utf-8") as f:
        json.dump(report, f, indent=2)
    return out
