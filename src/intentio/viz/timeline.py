"""A Figure-3-style timeline of the conceptual structure: the activity of the plan's nodes in
AC, AT, AR, OC and of the plan's edges in DR over time, with the intervals of the actions.

Only the nodes that the plan binds are drawn (one row each, labelled ``transport·A1``,
``A1→O1``, ``blue·O1``, ``A1→A2``), as in the paper's figure; the colour is the activation u,
centred at the threshold 0 so that supra-threshold nodes stand out.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from intentio.dft import Recording

from .fields import plt, save_figure

ARRAYS = ("AC", "AT", "AR", "OC", "DR")  # recorded as concepts.<name>


@dataclass(frozen=True)
class TimelineRows:
    """Which node of each array is drawn, and its label: ``{array: [(index, label), ...]}``."""

    rows: dict[str, list[tuple[tuple[int, ...], str]]]

    @classmethod
    def from_structure(cls, structure) -> TimelineRows:
        """The nodes bound by the plan loaded into a ``ConceptualStructure``."""
        plan = structure.plan
        if plan is None:
            raise ValueError("the conceptual structure holds no plan; load one first")
        act, obj = structure.action_index, structure.object_index
        rows: dict[str, list[tuple[tuple[int, ...], str]]] = {k: [] for k in ARRAYS}
        for name, spec in plan.actions.items():
            a = act[name]
            concept = structure.action_concepts.index(spec.concept)
            rows["AC"].append(((concept, a), f"{spec.concept}·{name}"))
            rows["AT"].append(((a, obj[spec.target]), f"{name}→{spec.target}"))
            if spec.reference is not None:
                rows["AR"].append(((a, obj[spec.reference]), f"{name}→{spec.reference}"))
            for before in spec.after or ["start"]:
                r = 0 if before == "start" else act[before] + 1
                rows["DR"].append(((r, a + 1), f"{before}→{name}"))
            if not plan.successors(name):
                rows["DR"].append(((a + 1, 0), f"{name}→end"))
        for name, spec in plan.objects.items():
            for concept in spec.concepts:
                k = structure.object_concepts.index(concept)
                rows["OC"].append(((k, obj[name]), f"{concept}·{name}"))
        return cls(rows)


def plot_timeline(
    recording: Recording,
    rows: TimelineRows,
    path: str | os.PathLike,
    intervals: dict[str, tuple[float, float | None]] | None = None,
    prefix: str = "concepts.",
    title: str = "",
) -> Path:
    """Write the timeline PNG. ``intervals`` maps action names to (start, end) in ms (end None
    while unfinished); they are shaded and labelled across all panels."""
    times = recording.times / 1000.0
    panels = [k for k in ARRAYS if rows.rows[k] and prefix + k in recording.data]
    if not panels:
        raise ValueError(f"the recording holds none of {[prefix + k for k in ARRAYS]}")
    heights = [max(1, len(rows.rows[k])) for k in panels]
    figure, axes = plt.subplots(
        len(panels),
        1,
        sharex=True,
        figsize=(10, 1.2 + 0.28 * sum(heights)),
        gridspec_kw={"height_ratios": heights},
        squeeze=False,
    )
    image = None
    for ax, key in zip(axes[:, 0], panels):
        data = recording[prefix + key]
        entries = rows.rows[key]
        matrix = np.stack([data[(slice(None), *index)] for index, _ in entries])
        image = ax.imshow(
            matrix,
            aspect="auto",
            interpolation="nearest",
            cmap="coolwarm",
            vmin=-6.0,
            vmax=6.0,
            extent=(times[0], times[-1], len(entries) - 0.5, -0.5),
        )
        ax.set_yticks(range(len(entries)), [label for _, label in entries], fontsize=7)
        ax.set_ylabel(key, rotation=0, ha="right", va="center", fontweight="bold")
        for name, (start, end) in (intervals or {}).items():
            stop = times[-1] if end is None else end / 1000.0
            ax.axvspan(start / 1000.0, stop, color="k", alpha=0.06, lw=0)
            if ax is axes[0, 0]:
                ax.text((start / 1000.0 + stop) / 2, -0.6, name, ha="center", va="bottom")
    axes[-1, 0].set_xlabel("time (s)")
    if title:
        figure.suptitle(title)
    figure.colorbar(image, ax=axes[:, 0].tolist(), label="activation u", fraction=0.02)
    return save_figure(figure, path)
