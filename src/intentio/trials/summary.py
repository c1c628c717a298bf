"""``summary.md`` of a sweep: success rate with its 95 % Wilson interval, orders, time per action
(``figures/action_times.png``) and the failures grouped by stage, each linked to its report."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from intentio.atomic import atomic_path

from .runner import STAGES
from .tasks import GIVEN_SCENE

SUMMARY, FIGURE = "summary.md", "figures/action_times.png"
CONFIDENCE = 0.95


@dataclass(frozen=True)
class Rate:
    """Successes out of runs, with the Wilson score interval at :data:`CONFIDENCE`."""

    successes: int
    runs: int
    low: float
    high: float

    @property
    def value(self) -> float:
        """The observed rate (0 when there are no runs)."""
        return self.successes / self.runs if self.runs else 0.0


def success_rate(successes: int, runs: int) -> Rate:
    """The rate and its Wilson interval (scipy's ``binomtest``); (0, 1) for no runs."""
    if runs == 0:
        return Rate(0, 0, 0.0, 1.0)
    from scipy.stats import binomtest

    ci = binomtest(successes, runs).proportion_ci(confidence_level=CONFIDENCE, method="wilson")
    return Rate(successes, runs, float(ci.low), float(ci.high))


def _rate_row(label: str, rows: list[dict]) -> str:
    r = success_rate(sum(bool(row["success"]) for row in rows), len(rows))
    return (f"| {label} | {r.runs} | {r.successes} | {100 * r.value:.1f} % | "
            f"{100 * r.low:.1f} – {100 * r.high:.1f} % |")  # fmt: skip


def durations(rows: list[dict]) -> dict[str, list[float]]:
    """Action -> the durations (s, selection to Transport CoS) of every run that completed it."""
    out: dict[str, list[float]] = {}
    for row in rows:
        for name, a in sorted(row.get("actions", {}).items()):
            out.setdefault(name, [])
            if a.get("duration_s") is not None:
                out[name].append(float(a["duration_s"]))
    return out


def plot_action_times(times: dict[str, list[float]], path: Path) -> bool:
    """Box plot with the points of the durations per action; False if none was completed."""
    if not any(times.values()):
        return False
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(times)
    fig, ax = plt.subplots(figsize=(1.2 * len(names) + 2, 3.2), dpi=100)
    data = [times[n] if times[n] else [np.nan] for n in names]
    ax.boxplot(data, showfliers=False)
    ax.set_xticks(range(1, len(names) + 1), names)
    rng = np.random.default_rng(0)  # the points' horizontal spread only
    for i, values in enumerate(data, 1):
        ax.plot(i + rng.uniform(-0.12, 0.12, len(values)), values, "o", ms=3, alpha=0.6)
    ax.set_ylabel("time per action (s)")
    ax.set_title("selection to Transport CoS, completed actions")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png")
    plt.close(fig)
    return True


def summary_markdown(rows: list[dict], config: dict, throughput: str = "",
                     figure: bool = True) -> str:  # fmt: skip
    """The text of ``summary.md`` (``figure``: whether ``figures/action_times.png`` exists)."""
    lines = [f"# Trials: {Path(config['plan']).name} on {Path(config['scene']).name}", ""]
    given = [r for r in rows if r["layout"] == GIVEN_SCENE]
    layouts = [r for r in rows if r["layout"] != GIVEN_SCENE]
    perturb = " · with --perturb" if config.get("perturb") else ""
    where = (["the scene file"] if given else []) + (
        [f"{len({r['layout'] for r in layouts})} random layouts"] if layouts else []
    )
    jitter = f" (jitter {config['jitter_cm']:g} cm)" if config.get("jitter_cm") and layouts else ""
    lines.append(
        f"- plan `{config['plan']}`, scene `{config['scene']}`; {len(rows)} runs: "
        f"{len({r['seed'] for r in rows})} seeds on {' and '.join(where) or 'nothing'}{jitter}"
        f"{perturb}; at most {config['max_time_s']:g} s simulated per run"
    )
    if throughput:
        lines.append(f"- {throughput}")
    lines += ["", "## Success", "", "| runs | n | successes | rate | 95 % CI (Wilson) |",
              "|---|---:|---:|---:|---|", _rate_row("all", rows)]  # fmt: skip
    if given and layouts:
        lines += [_rate_row("scene file", given), _rate_row("random layouts", layouts)]
    if config.get("perturb"):
        moved = [r for r in rows if (r.get("perturbation") or {}).get("moved")]
        lines.append(_rate_row("an object was moved", moved))
    lines += ["", "## Orders", "", "| order | runs | share | successes |", "|---|---:|---:|---:|"]
    counts = Counter(" ".join(r["order"]) or "(none completed)" for r in rows)
    wins = Counter(" ".join(r["order"]) or "(none completed)" for r in rows if r["success"])
    for order, n in counts.most_common():
        lines.append(f"| {order} | {n} | {100 * n / len(rows):.0f} % | {wins[order]} |")
    lines += ["", "## Time per action", ""]
    times = durations(rows)
    if figure:
        lines += [f"![time per action]({FIGURE})", ""]
    lines += ["| action | completed | median (s) | min (s) | max (s) |"]
    lines += ["|---|---:|---:|---:|---:|"]
    for name, values in times.items():
        if values:
            lines.append(f"| {name} | {len(values)} | {np.median(values):.1f} | "
                         f"{min(values):.1f} | {max(values):.1f} |")  # fmt: skip
        else:
            lines.append(f"| {name} | 0 | — | — | — |")
    lines += ["", "## Failures by stage", ""]
    failed = [r for r in rows if not r["success"]]
    if not failed:
        lines.append("No run failed.")
    by_stage = Counter(r["failure_stage"] or "stall" for r in failed)
    if failed:
        lines += ["| stage | runs |", "|---|---:|"]
        lines += [f"| {s} | {by_stage[s]} |" for s in STAGES if by_stage[s]]
    for stage in STAGES:
        members = [r for r in failed if (r["failure_stage"] or "stall") == stage]
        if not members:
            continue
        lines += ["", f"### {stage} ({len(members)})", ""]
        for r in members:
            message = " ".join((r.get("failure_message") or "").split())
            link = (r["run"] if r["status"] == "crash"
                    else f"[{r['run']}]({r['run_dir']}/report.md)")  # fmt: skip
            moved = r.get("perturbation") or {}
            if moved.get("moved"):
                message += f" (moved {moved['object']} at {moved['time_ms'] / 1000:.1f} s)"
            lines.append(f"- {link} ({r['ended']}): {message}")
    return "\n".join(lines) + "\n"


def write_summary(out: Path, rows: list[dict], config: dict, throughput: str = "") -> Path:
    """Write ``summary.md`` and its figure into ``out`` (atomically)."""
    figure = plot_action_times(durations(rows), out / FIGURE)
    if not figure:
        (out / FIGURE).unlink(missing_ok=True)
    with atomic_path(out / SUMMARY) as tmp:
        tmp.write_text(summary_markdown(rows, config, throughput, figure), encoding="utf-8")
    return out / SUMMARY
