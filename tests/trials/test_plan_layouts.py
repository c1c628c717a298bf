"""Random layouts for a plan: its relational goals must have room on the table."""

from __future__ import annotations

from intentio.plans import load_plan
from intentio.trials.tasks import goals_fit, layouts
from intentio.world import load_scene
from intentio.world.layouts import random_layout


def test_layouts_whose_relational_goals_are_off_the_table_are_drawn_again(fig1):
    plan, scene = load_plan(fig1[0]), load_scene(fig1[1])
    assert goals_fit(plan, scene)
    # raw draw 1 puts the green plate 11 cm from the table's +y edge: "left of O2" (A2) has
    # no place on the table for the red cube
    raw = random_layout(scene, 1)
    plate = raw.objects[raw.names().index("green_plate")]
    assert plate.position[1] > 0.13 and not goals_fit(plan, raw)
    drawn = layouts(scene, 6, None, plan)
    assert all(goals_fit(plan, layout) for layout in drawn.values())
    assert drawn[1].objects != raw.objects and drawn[2].objects == random_layout(scene, 2).objects
    assert layouts(scene, 6, None, plan)[1].objects == drawn[1].objects  # reproducible
