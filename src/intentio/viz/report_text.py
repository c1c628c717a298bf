"""``report.md``: the run report for a person (the same facts as ``report.json``, with the
plan's phrases, the reasons of the judgement, where the time went and the figures inline)."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

from intentio.agent.evaluation import Evaluation
from intentio.agent.run_result import RunResult
from intentio.plans import Plan

from .snapshots import VIEW

LISTED_EVENTS = 60  # events listed in the report; all of them are in events.jsonl
FIGURES = (
    ("figures/timeline.png", "Timeline (Figure 3 style)",
     "Activation of the plan's nodes in the action concepts (AC), the action→target (AT) and "
     "action→reference (AR) bindings, the object concepts (OC) and the order (DR) over time; "
     "shaded: the intervals of the actions."),
    ("figures/snapshots.png", "Snapshots (Figure 4 style)",
     "Per key moment: the robot's camera image with the fixation (+), the priority map, the "
     f"index memory (max over objects, peaks labelled) and the arm target; fields {VIEW}."),
    ("figures/overview.png", "Final overview",
     "The overview camera at the end and the final object positions (ground truth)."),
)  # fmt: skip


def _seconds(ms: float | None) -> str:
    return "—" if ms is None else f"{ms / 1000:.2f}"


def _order(result: RunResult, plan: Plan, evaluation: Evaluation) -> str:
    if not result.order:
        return "no action completed"
    done = " → ".join(result.order)
    if evaluation.order_allowed:
        return f"{done} (an order the plan allows)"
    if sorted(set(result.order)) == sorted(plan.actions):
        return f"{done} (NOT an order the plan allows)"
    return f"{done} ({len(set(result.order))} of {len(plan.actions)} actions)"


def _status(result: RunResult) -> str:
    if result.success:
        return "SUCCESS"
    if result.interrupted:
        return "INTERRUPTED (Ctrl-C): no success"
    if result.stall is not None:
        return "STALLED: no success"
    return "NO SUCCESS"


def _stall_lines(result: RunResult) -> list[str]:
    s = result.stall
    if s is None:
        return []
    lines = [
        "## Where it stalled",
        "",
        f"At t = {s.time_ms / 1000:.2f} s the plan had made no progress: action "
        f"**{s.action or 'none'}**, stage **{s.stage}**, behaviour **{s.behaviour}**.",
        "",
    ]
    if s.message:
        lines += [s.message, ""]
    if s.fields:
        lines += ["| field | max activation |", "|---|---:|"]
        lines += [f"| {name} | {value:.2f} |" for name, value in s.fields.items()]
        lines.append("")
    return lines


def _event_lines(result: RunResult) -> list[str]:
    events = result.events.events
    if not events:
        return []
    counts = Counter(e.kind for e in events)
    lines = ["## Events", "", f"`events.jsonl` holds {len(events)} events: "]
    lines[-1] += ", ".join(f"{kind} × {n}" for kind, n in counts.items()) + "."
    lines += ["", "| t (s) | event | details |", "|---:|---|---|"]
    for event in events[:LISTED_EVENTS]:
        details = ", ".join(f"{k}: {v}" for k, v in event.detail.items()).replace("|", "\\|")
        lines.append(f"| {event.time_ms / 1000:.2f} | {event.kind} | {details} |")
    if len(events) > LISTED_EVENTS:
        lines.append(f"| … | {len(events) - LISTED_EVENTS} more in `events.jsonl` | |")
    return lines + [""]


def _timing_lines(result: RunResult) -> list[str]:
    if not result.timing_s:
        return []
    beside_names = result.timing_beside
    loop = {k: v for k, v in result.timing_s.items() if k not in beside_names}
    total = sum(loop.values()) or 1.0
    lines = ["## Where the time went", "", "| part | wall time (s) | share |", "|---|---:|---:|"]
    for part, seconds in sorted(loop.items(), key=lambda kv: -kv[1]):
        lines.append(f"| {part} | {seconds:.2f} | {100 * seconds / total:.0f} % |")
    beside = [(k, result.timing_s[k]) for k in beside_names if k in result.timing_s]
    for part, seconds in beside:
        lines.append(f"| {part} | {seconds:.2f} | own thread |")
    if beside:
        note = ("Shares are of the loop's thread. The camera image is drawn and encoded, and "
                "the world moved, on threads of their own beside the loop (`pipelined_vision` "
                "and `pipelined_motor`, the defaults; else the loop does it or waits for it: "
                "`vision_wait`, `physics`).")  # fmt: skip
        lines += ["", note]
    return lines + [""]


def report_markdown(
    result: RunResult,
    plan: Plan,
    evaluation: Evaluation,
    displaced: dict[str, float],
    present: list[str],
    notes: list[str],
) -> str:
    """The text of ``report.md``; ``present`` lists the files written, ``notes`` what was not
    (and why)."""
    lines = [
        f"# Run of {Path(result.plan_path).name} on {Path(result.scene_path).name}: "
        f"{_status(result)}",
        "",
        f"- plan: `{result.plan_path}`, scene: `{result.scene_path}`, seed {result.seed}",
        f"- simulated {result.sim_time_ms / 1000:.2f} s in {result.wall_time_s:.1f} s wall time "
        f"(real-time factor {result.real_time_factor:.2f}), backend {result.backend or '?'}"
        f"{f' ({result.precision})' if result.precision else ''}, "
        f"intentio {result.version or '?'}",
        f"- order: {_order(result, plan, evaluation)}",
        f"- plan complete: {'yes' if result.complete else 'no'}",
    ]
    if result.interrupted:
        lines.append("- the run was interrupted (Ctrl-C); this is what it had done so far")
    elif result.stall is None and not result.complete:
        lines.append("- the run ended with the plan incomplete, without a stall (time limit)")
    lines += [
        "",
        "## Actions",
        "",
        "| action | phrase | after | start (s) | end (s) | satisfied | judgement |",
        "|---|---|---|---:|---:|:---:|---|",
    ]
    for name in plan.actions:
        record = result.actions.get(name)
        verdict = evaluation.verdicts.get(name)
        after = ", ".join(plan.predecessors(name)) or "start"
        start, end = (record.start_ms, record.end_ms) if record else (None, None)
        satisfied = "yes" if record and record.satisfied else "no"
        lines.append(
            f"| {name} | {plan.phrase(name)} | {after} | {_seconds(start)} | {_seconds(end)} "
            f"| {satisfied} | {verdict.reason if verdict else ''} |"
        )
    lines.append("")
    if evaluation.problems:
        lines += ["Plan objects not found in the scene:", ""]
        lines += [f"- {p}" for p in evaluation.problems] + [""]
    lines += _stall_lines(result)
    lines += ["## Objects at the end (ground truth, for evaluation only)", ""]
    lines += ["| object | x (m) | y (m) | z (m) |", "|---|---:|---:|---:|"]
    for name, (x, y, z) in result.objects.items():
        lines.append(f"| {name} | {x:.3f} | {y:.3f} | {z:.3f} |")
    lines.append("")
    if displaced:
        moved = ", ".join(f"{n} ({100 * d:.1f} cm)" for n, d in displaced.items())
        lines += [f"Objects no action should move that moved more than 1 cm: {moved}.", ""]
    else:
        lines += ["No other object moved by more than 1 cm.", ""]
    lines += _event_lines(result)
    lines += _timing_lines(result)
    lines += ["## Figures", ""]
    for figure, title, caption in FIGURES:
        pages = [p for p in present if p == figure or p.startswith(figure[: -len(".png")] + "_")]
        if pages:
            lines += [f"### {title}", ""]
            lines += [f"![{title}]({page})\n" for page in pages] + [caption, ""]
    if notes:
        lines += ["## Not written", ""] + [f"- {n}" for n in notes] + [""]
    lines += ["## Files", ""] + [f"- [{p}]({p})" for p in present] + ["- report.json", ""]
    return "\n".join(lines)
