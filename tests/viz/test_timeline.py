"""The Figure-3-style timeline of a rehearsed plan."""

from __future__ import annotations

from pathlib import Path

import matplotlib.image
import numpy as np
import pytest

from intentio.agent.rehearsal import rehearsal_architecture, watch
from intentio.dft import Recorder
from intentio.plans import load_plan
from intentio.viz.timeline import ARRAYS, TimelineRows, plot_timeline

FIG1 = Path(__file__).resolve().parents[2] / "examples" / "fig1" / "plan.yaml"


@pytest.fixture(scope="module")
def rehearsed():
    structure = rehearsal_architecture(load_plan(FIG1), seed=1)
    recorder = Recorder(structure.architecture, [f"concepts.{k}" for k in ARRAYS], interval=20.0)
    result = watch(structure, seed=1)
    return structure, recorder.recording(), result


def test_rows_are_the_nodes_and_edges_the_plan_binds(rehearsed):
    structure, _, _ = rehearsed
    rows = TimelineRows.from_structure(structure).rows
    assert [label for _, label in rows["AC"]] == [f"transport·A{i}" for i in range(1, 5)]
    assert [label for _, label in rows["AT"]] == ["A1→O1", "A2→O3", "A3→O4", "A4→O6"]
    assert sorted(label for _, label in rows["DR"]) == sorted(
        ["start→A1", "A1→A2", "A2→end", "start→A3", "A3→A4", "A4→end"]
    )
    assert ("blue·O1" in [label for _, label in rows["OC"]]) and len(rows["OC"]) >= 12


def test_an_action_node_is_on_exactly_during_its_interval(rehearsed):
    structure, recording, result = rehearsed
    assert result.complete
    rows = TimelineRows.from_structure(structure).rows
    for (index, label), name in zip(rows["AC"], structure.plan.actions):
        trace = recording["concepts.AC"][(slice(None), *index)]
        on = recording.times[trace > 0]
        assert on.min() == pytest.approx(result.started_ms[name], abs=40.0), label
        assert on.max() <= result.finished_ms[name] + 40.0, label


def test_the_figure_is_written(rehearsed, tmp_path):
    structure, recording, result = rehearsed
    intervals = {a: (result.started_ms[a], result.finished_ms.get(a)) for a in result.order}
    path = plot_timeline(
        recording, TimelineRows.from_structure(structure), tmp_path / "t.png", intervals
    )
    pixels = matplotlib.image.imread(path)
    assert pixels.shape[0] > 300 and pixels.shape[1] > 600
    assert np.ptp(pixels[..., :3]) > 0.5  # not a blank canvas
    with pytest.raises(ValueError, match="holds none of"):
        plot_timeline(
            recording, TimelineRows.from_structure(structure), tmp_path / "x.png", prefix="other."
        )
