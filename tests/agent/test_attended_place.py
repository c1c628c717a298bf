"""The attended place: index memory's write location is the fixated object's footprint centre,
not a point between it and a neighbour the attentional foreground spills onto."""

from __future__ import annotations

import numpy as np

from intentio.agent.parameters import PerceptionParameters
from intentio.agent.perception import PerceptionInterface, build_perception
from intentio.agent.table_grid import TableGrid
from intentio.dft import Architecture


def _interface() -> PerceptionInterface:
    arch = Architecture(dt=5.0, seed=0, backend="numpy")
    grid = TableGrid.over_table((0.6, 0.5), 0.01)
    return PerceptionInterface(arch, build_perception(arch, grid, PerceptionParameters()))


def test_place_is_the_heavier_objects_footprint_centre():
    io = _interface()
    fvf = np.zeros((6, 8))
    xy = np.full((6, 8, 2), np.nan)
    fvf[:, :5], xy[:, :5] = 1.0, (0.12, 0.14)  # 30 samples on the fixated donut
    fvf[:, 5:], xy[:, 5:] = 1.0, (0.03, 0.18)  # 18 on the cube beside it in the image
    place = io.place_of(fvf, xy)
    grid = io.grid
    r, c = np.unravel_index(np.argmax(place), place.shape)
    x, y = grid.to_metres(r, c)
    assert abs(x - 0.12) <= 0.0051 and abs(y - 0.14) <= 0.0051  # the donut, within half a cell
    rc, cc = (int(round(v)) for v in grid.to_samples(0.03, 0.18))
    assert place.max() == 1.0 and place[rc, cc] < 0.4  # the cube: below index memory's write AND
    midpoint = [int(round(v)) for v in grid.to_samples(0.075, 0.16)]
    assert place[midpoint[0], midpoint[1]] < 0.05  # nothing between the two


def test_no_attention_no_place():
    io = _interface()
    xy = np.full((6, 8, 2), 0.1)
    assert not io.place_of(np.zeros((6, 8)), xy).any()
    assert not io.place_of(np.ones((6, 8)), np.full((6, 8, 2), np.nan)).any()  # off the table
