"""The attended place: index memory's write location stays on the fixated object when the
attentional foreground spills onto a neighbour that touches it in the image."""

from __future__ import annotations

import numpy as np

from intentio.agent.parameters import PerceptionParameters
from intentio.agent.perception import PerceptionInterface, build_perception
from intentio.agent.table_grid import TableGrid
from intentio.dft import Architecture

DONUT, CUBE = (0.12, 0.14), (0.03, 0.18)


def _interface() -> PerceptionInterface:
    arch = Architecture(dt=5.0, seed=0, backend="numpy")
    grid = TableGrid.over_table((0.6, 0.5), 0.01)
    return PerceptionInterface(arch, build_perception(arch, grid, PerceptionParameters()))


def _fovea(donut_samples: int):
    """An 8 x 8 fovea: the donut's samples, then the cube's, each seen at its own place."""
    fvf = np.ones((8, 8))
    table_xy = np.zeros((8, 8, 2))
    object_xy = np.zeros((8, 8, 2))
    flat_t, flat_o = table_xy.reshape(-1, 2), object_xy.reshape(-1, 2)
    rng = np.random.default_rng(0)
    for k in range(64):
        centre = DONUT if k < donut_samples else CUBE
        flat_o[k] = centre
        flat_t[k] = np.asarray(centre) + rng.uniform(-0.015, 0.015, 2)
    return fvf, table_xy, object_xy, np.ones((8, 8), bool)


def _value_near(io, place, xy):
    r, c = (int(round(v)) for v in io.grid.to_samples(*xy))
    return place[r - 2 : r + 3, c - 2 : c + 3].max()


def test_the_neighbour_gets_only_its_smaller_share_below_the_write_and():
    io = _interface()
    fvf, table_xy, object_xy, covered = _fovea(donut_samples=40)  # cube: 24 of 64, 60 %
    place = io.place_of(fvf, table_xy, object_xy, covered)
    assert _value_near(io, place, DONUT) == 1.0
    assert _value_near(io, place, CUBE) < 0.5  # -5 + 2 + 2 + 2 x share < 0: no write there
    plain = io.to_table(fvf, table_xy)  # the attended location, without shares
    assert _value_near(io, plain, CUBE) == 1.0


def test_the_fvf_at_rest_weighs_nothing():
    io = _interface()
    fvf, table_xy, object_xy, covered = _fovea(donut_samples=40)
    rest = np.full_like(fvf, 0.001)  # the sigmoid's tails
    assert io.place_of(rest, table_xy, object_xy, covered).max() < 0.01


def test_the_place_is_the_footprint_centre_not_the_fixated_part():
    io = _interface()
    fvf = np.ones((8, 8))
    plate = (-0.02, -0.05)
    table_xy = np.zeros((8, 8, 2))
    table_xy[...] = (0.0, -0.08)  # the FVF covers the plate's part near the fixation ...
    object_xy = np.zeros((8, 8, 2))
    object_xy[...] = plate  # ... of a plate standing here
    place = io.place_of(fvf, table_xy, object_xy, np.ones((8, 8), bool))
    r, c = np.unravel_index(np.argmax(place), place.shape)
    x, y = io.grid.to_metres(r, c)
    assert abs(x - plate[0]) <= 0.0051 and abs(y - plate[1]) <= 0.0051
    assert place.max() == 1.0
