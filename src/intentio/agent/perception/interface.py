"""The host side of perception: sensor maps into field inputs, field outputs through the
camera model onto the table, and the saccade read-out. Pure observation, no decisions.

Per control tick :meth:`PerceptionInterface.sense` writes

* the retinal maps of the vision front end (``RetinalFeatures``: saliency, hue, shape, and
  height as a population code weighted by saliency): block means for the periphery (half
  resolution), the central window for the fovea;
* four **coordinate transforms of retinal maps onto the table plane**, done on the host
  because the transform changes with every camera pose: each retinal sample goes to the table
  cell under it (``table_xy`` from depth and the camera model), keeping the largest value per
  cell (then a 3x3 grey closing fills the cells between samples without growing a blob).
  Transformed are the saliency map (as "object seen here": saliency >= ``object_fraction``)
  (a sensor map), the ``guidance`` field's output (-> ``table.guidance``) and the FVF's output
  (-> ``attended_location``), and the camera's footprint itself (ones, -> ``table.view``: the
  table in view, the explore field's memory of where the camera has looked). The two field
  outputs are those of the previous tick (one control period of delay), as a coupling with a
  pose-dependent weight matrix would give. What depends on the image alone (the retinal maps,
  the saliency and footprint on the table, where each sample lands) is
  :meth:`PerceptionInterface.retinal_inputs`, computed once per image on any thread;
* the sensed gaze point: where the optical axis meets the plane at the fixation height, as a
  unit Gaussian on the table grid (the saccade CoS field's sensor input);
* the camera's angular speed (rad/s) between the last two observations.

:meth:`saccade_command` reads the saccade target field: the centroid of its supra-threshold
output (there is none unless the saccade intention is on) at the fixation height, turned into
pan/tilt by :func:`intentio.world.camera.pan_tilt_towards` about the camera's pivot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from scipy.ndimage import gaussian_filter, grey_closing

from intentio.dft import Architecture
from intentio.world.assets import CAMERA_MAST
from intentio.world.camera import pan_tilt_towards
from intentio.world.palette import SHAPES

from ..io.kernels import compiled
from .network import Perception


class RetinalFeatures(Protocol):
    """What the vision front end gives per observation (``intentio.agent.io``)."""

    hue: np.ndarray  # (rows, cols, n_hue)
    saliency: np.ndarray  # (rows, cols), 0..1
    height: np.ndarray  # (rows, cols), metres above the table
    shape: np.ndarray  # (rows, cols, len(SHAPES)) probabilities
    table_xy: np.ndarray  # (rows, cols, 2) metres, table frame (NaN: not on the table)


@dataclass(frozen=True)
class TableProjection:
    """Where the samples of a retinal map land on the table grid: the (rows, cols) of the
    samples that fall inside it, and which (flat) samples those are."""

    cells: tuple[np.ndarray, np.ndarray]
    inside: np.ndarray


@dataclass(frozen=True)
class ObjectFootprints:
    """The objects under a retinal map (:meth:`PerceptionInterface.footprints`): which flat
    samples lie on one, the object of each, and the grid cells of the objects' centres."""

    on_object: np.ndarray
    blob: np.ndarray
    count: int
    cells: tuple[np.ndarray, np.ndarray]
    inside: np.ndarray


@dataclass(frozen=True)
class RetinalInputs:
    """What one image gives the perception fields before any field output is read: the
    sensor maps by sensor name, and the projections that carry the fovea's and the
    periphery's field outputs onto the table while the image is held."""

    fixed: dict[str, np.ndarray]
    fovea: TableProjection
    periphery: TableProjection
    objects: ObjectFootprints | None


class PerceptionInterface:
    """Writes the perception sub-network's sensor inputs and reads its saccade target."""

    def __init__(
        self,
        arch: Architecture,
        perception: Perception,
        fixation_height: float = 0.03,
        pivot=CAMERA_MAST,
    ) -> None:
        self.arch, self.perception = arch, perception
        self.grid, self.params = perception.grid, perception.params
        self.fixation_height = float(fixation_height)
        self.pivot = np.asarray(pivot, float)
        p = self.params
        step = p.height_range / p.height_samples
        self._height_centres = (np.arange(p.height_samples) + 0.5) * step
        self._height_sigma = p.height_code_sigma * step
        self._last_gaze: tuple[float, float, float] | None = None
        self._written: RetinalInputs | None = None  # the image-only maps last written
        rows, cols = np.indices(self.grid.shape)
        self._rows, self._cols = rows, cols

    def _set(self, sensor: str, value) -> None:
        self.arch[self.perception.sensors[sensor]].value = value

    def _output(self, inner: str) -> np.ndarray:
        return self.arch[self.perception.element(inner)].output

    def check(self, features: RetinalFeatures) -> None:
        """Raise ValueError when the features do not fit the retinal fields."""
        p = self.params
        expected = {
            "saliency": tuple(p.retina),
            "hue": (*p.retina, p.hue_samples),
            "shape": (*p.retina, len(SHAPES)),
            "height": tuple(p.retina),
            "table_xy": (*p.retina, 2),
        }
        for key, shape in expected.items():
            got = np.shape(getattr(features, key))
            if got != shape:
                raise ValueError(
                    f"RetinalFeatures.{key} has shape {got}, the perception fields need {shape}; "
                    f"encode with grid={tuple(p.retina)}, n_hue={p.hue_samples}"
                )

    def projection(self, table_xy: np.ndarray) -> TableProjection:
        """Where each sample of a retinal map with these table points lands on the grid."""
        kernels = compiled()
        if kernels is not None:
            g = self.grid
            points = np.ascontiguousarray(np.reshape(table_xy, (-1, 2)), dtype=float)
            r, c, inside = kernels.grid_cells(points, g.x_min, g.y_min, g.resolution, *g.shape)
            return TableProjection((r[inside], c[inside]), inside)
        seen = np.isfinite(table_xy).all(axis=-1).ravel()  # NaN: the ray missed the table
        xy = np.where(np.isfinite(table_xy), table_xy, 0.0)
        rows, cols = self.grid.to_samples(xy[..., 0], xy[..., 1])
        r, c = np.rint(rows).astype(int).ravel(), np.rint(cols).astype(int).ravel()
        inside = seen & (r >= 0) & (r < self.grid.rows) & (c >= 0) & (c < self.grid.cols)
        return TableProjection((r[inside], c[inside]), inside)

    def to_table(self, values: np.ndarray, table_xy) -> np.ndarray:
        """A retinal map on the table grid: per cell the largest value seen there.
        ``table_xy``: the samples' table points, or their :meth:`projection`."""
        where = table_xy if isinstance(table_xy, TableProjection) else self.projection(table_xy)
        picked = np.asarray(values, float).ravel()[where.inside]
        kernels = compiled()
        if kernels is not None:
            return kernels.largest_per_cell_closed(picked, *where.cells, *self.grid.shape)
        out = np.zeros(self.grid.shape)
        np.maximum.at(out, where.cells, picked)
        return grey_closing(out, size=(3, 3), mode="constant")

    def footprints(self, object_xy: np.ndarray, covered: np.ndarray) -> ObjectFootprints | None:
        """The objects under a retinal map: per covered sample its object (footprint centre),
        and where the centres lie on the grid; None when no sample is covered."""
        centres = np.asarray(object_xy, float).reshape(-1, 2)
        on_object = np.asarray(covered, bool).ravel() & np.isfinite(centres).all(axis=1)
        if not on_object.any():
            return None
        unique, blob = _unique_points(centres[on_object])
        rows, cols = self.grid.to_samples(unique[:, 0], unique[:, 1])
        r, c = np.rint(rows).astype(int), np.rint(cols).astype(int)
        inside = (r >= 0) & (r < self.grid.rows) & (c >= 0) & (c < self.grid.cols)
        cells = (r[inside], c[inside])
        return ObjectFootprints(on_object, blob.ravel(), len(unique), cells, inside)

    def place_of(
        self, values: np.ndarray, table_xy, object_xy=None, covered=None, objects=None
    ) -> np.ndarray:
        """Where the attended object stands: ``values`` (the FVF) collected per object at its
        footprint centre (``object_xy`` where ``covered``, or their :meth:`footprints`
        ``objects``), each object's samples weighted by its share of the mass,
        (mass / the largest mass) ** contrast, then spread to a spot of ``place_sigma`` with
        peak = the object's largest weighted value. Without any covered sample the FVF on the
        table (:meth:`to_table`) is the place."""
        if objects is None and object_xy is not None:
            objects = self.footprints(object_xy, covered)
        if objects is None:
            return self.to_table(values, table_xy)
        v = np.asarray(values, float).ravel()[objects.on_object]
        mass = np.bincount(objects.blob, v, minlength=objects.count)
        share = (mass / max(mass.max(), self.params.place_min_mass)) ** self.params.place_contrast
        strength = np.zeros(objects.count)
        np.maximum.at(strength, objects.blob, v)
        strength *= share
        impulses = np.zeros(self.grid.shape)
        np.maximum.at(impulses, objects.cells, strength[objects.inside])
        sigma = self.params.place_sigma
        spot = gaussian_filter(impulses, sigma, mode="constant") * (2 * np.pi * sigma**2)
        return np.minimum(spot, 1.0)

    def height_code(self, height: np.ndarray, saliency: np.ndarray) -> np.ndarray:
        """Population code over height samples, weighted by saliency (objects, not table)."""
        d = np.asarray(height, float)[..., None] - self._height_centres
        return np.exp(-(d**2) / (2 * self._height_sigma**2)) * np.asarray(saliency)[..., None]

    def orientation_code(
        self, axis: np.ndarray | None, elongation: np.ndarray | None, saliency: np.ndarray
    ) -> np.ndarray:
        """Population code over orientation samples (0 .. 180 deg, cyclic) of each cell's
        footprint axis, weighted by saliency and by how long the footprint is (round ones: 0)."""
        p = self.params
        n = p.orientation_samples
        if axis is None or elongation is None:
            return np.zeros((*np.shape(saliency), n))
        position = (np.asarray(axis, float) % math.pi) / math.pi * n
        d = np.abs(position[..., None] - np.arange(n))
        d = np.minimum(d, n - d)
        span = p.orientation_full_elongation - p.orientation_min_elongation
        weight = np.clip((np.asarray(elongation) - p.orientation_min_elongation) / span, 0, 1)
        code = np.exp(-(d**2) / (2 * p.orientation_code_sigma**2))
        return code * (weight * np.asarray(saliency))[..., None]

    def gaze_point(self, observation) -> np.ndarray:
        """Table (x, y) where the optical axis meets the plane at the fixation height."""
        pose = observation.camera_pose
        axis = -np.asarray(pose.rotation)[:, 2]
        t = (self.fixation_height - pose.position[2]) / min(axis[2], -1e-6)
        return (np.asarray(pose.position) + t * axis)[:2]

    def gaze_input(self, observation) -> np.ndarray:
        """The sensed gaze point as a unit Gaussian on the table grid."""
        x, y = self.gaze_point(observation)
        r, c = self.grid.to_samples(x, y)
        sigma = self.params.gaze_sigma
        d2 = (self._rows - r) ** 2 + (self._cols - c) ** 2
        return np.exp(-d2 / (2 * sigma**2))

    def camera_speed(self, observation) -> float:
        """Angular speed of the camera (rad/s) since the previous observation."""
        now = (observation.time_ms, observation.pan, observation.tilt)
        last, self._last_gaze = self._last_gaze, now
        if last is None or now[0] <= last[0]:
            return 0.0
        return math.hypot(now[1] - last[1], now[2] - last[2]) / ((now[0] - last[0]) / 1000.0)

    def periphery(self, image: np.ndarray) -> np.ndarray:
        """A retinal map at the periphery's resolution: block means, each block's samples
        summed row by row (a few whole-array additions; the order is fixed, so the sums are
        the same whatever numpy's reductions do)."""
        k = self.params.periphery_factor
        image = np.asarray(image, float)
        total = image[0::k, 0::k].copy()
        for i in range(k):
            for j in range(k):
                if i or j:
                    total += image[i::k, j::k]
        total /= k * k
        return total

    def retinal_inputs(self, features: RetinalFeatures) -> RetinalInputs:
        """Everything :meth:`sense` writes that depends on the image alone (no field output,
        no camera angle): computed once per image, on any thread (it reads no field)."""
        self.check(features)
        saliency = np.asarray(features.saliency, float)
        xy = np.asarray(features.table_xy, float)
        fovea = self.params.fovea_slices()
        fixed = {"fovea.saliency": saliency[fovea]}
        for name, image in (("hue", features.hue), ("shape", features.shape)):
            fixed["periphery." + name] = self.periphery(image)
            fixed["fovea." + name] = np.asarray(image)[fovea]
        fixed["fovea.height"] = self.height_code(features.height[fovea], saliency[fovea])
        axis = getattr(features, "blob_axis", None)
        elongation = getattr(features, "blob_elongation", None)
        fixed["fovea.orientation"] = self.orientation_code(
            None if axis is None else np.asarray(axis)[fovea],
            None if elongation is None else np.asarray(elongation)[fovea],
            saliency[fovea],
        )
        whole = self.projection(xy)
        object_seen = (saliency >= self.params.object_fraction).astype(float)
        fixed["table.saliency"] = self.to_table(object_seen, whole)
        fixed["table.view"] = self.to_table(np.ones(saliency.shape), whole)
        objects = None
        if features.object_xy is not None and features.blob_height is not None:
            covered = np.asarray(features.blob_height)[fovea] > 0
            objects = self.footprints(np.asarray(features.object_xy, float)[fovea], covered)
        return RetinalInputs(
            fixed, self.projection(xy[fovea]), self.projection(self.periphery(xy)), objects
        )

    def sense(
        self, features: RetinalFeatures, observation, inputs: RetinalInputs | None = None
    ) -> None:
        """Write every sensor input for the next control period; ``inputs``: the features'
        :meth:`retinal_inputs`, when already computed."""
        inputs = inputs or self.retinal_inputs(features)
        if inputs is not self._written:  # a held image's maps are in the sensors already
            for name, value in inputs.fixed.items():
                self._set(name, value)
            self._written = inputs
        self._set("table.guidance", self.to_table(self._output("guidance"), inputs.periphery))
        fvf = self._output("fvf")
        self._set("attended_location", self.to_table(fvf, inputs.fovea))
        self._set("attended_place", self.place_of(fvf, inputs.fovea, objects=inputs.objects))
        self._set("table.gaze", self.gaze_input(observation))
        self._set("camera_motion", self.camera_speed(observation))

    def saccade_target(self) -> tuple[float, float] | None:
        """Table (x, y) of the saccade target peak, or None without a peak."""
        return self.grid.centroid(self._output("saccade.target"))

    def saccade_command(self) -> tuple[float, float] | None:
        """Pan/tilt (rad) that centres the saccade target, or None without a target peak."""
        target = self.saccade_target()
        if target is None:
            return None
        return pan_tilt_towards((*target, self.fixation_height), self.pivot)

    # -- read-outs of what is attended (observations for logs and tests)
    def attended_hue(self) -> float | None:
        """Hue (deg) of the attended-colour peak (circular mean), or None."""
        out = self._output("attended_colour")
        weights = np.where(out > 0.5, out, 0.0)
        if weights.sum() <= 0:
            return None
        angles = 2 * np.pi * (np.arange(out.size) + 0.0) / out.size
        mean = math.atan2((weights * np.sin(angles)).sum(), (weights * np.cos(angles)).sum())
        return math.degrees(mean) % 360.0

    def attended_shape(self) -> str | None:
        """The winning attended-shape node, or None."""
        out = self._output("attended_shape")
        return SHAPES[int(np.argmax(out))] if out.max() > 0.5 else None

    def attended_orientation(self) -> float | None:
        """Axis (rad, in [0, pi)) of the attended-orientation peak, or None."""
        return orientation_of(self._output("attended_orientation"))

    def attended_height(self) -> float | None:
        """Height (m) of the attended-height peak, or None."""
        out = self._output("attended_height")
        weights = np.where(out > 0.5, out, 0.0)
        if weights.sum() <= 0:
            return None
        return float((weights * self._height_centres).sum() / weights.sum())


def orientation_of(code: np.ndarray) -> float | None:
    """Axis (rad, in [0, pi)) of the supra-threshold part of an orientation code over
    0 .. 180 deg (the circular mean of doubled angles), or None without a peak."""
    out = np.asarray(code, float)
    weights = np.where(out > 0.5, out, 0.0)
    if weights.sum() <= 0:
        return None
    doubled = 2 * np.pi * np.arange(out.size) / out.size
    mean = math.atan2((weights * np.sin(doubled)).sum(), (weights * np.cos(doubled)).sum())
    return (mean / 2) % math.pi


def _unique_points(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``np.unique(points, axis=0, return_inverse=True)`` for (N, 2) finite points: the
    distinct points in lexicographic order and the index of each point's (a sort of the two
    columns, ~10x faster than unique's sort of rows viewed as records)."""
    order = np.lexsort((points[:, 1], points[:, 0]))
    ordered = points[order]
    new = np.r_[True, np.any(ordered[1:] != ordered[:-1], axis=1)]
    inverse = np.empty(len(points), dtype=np.intp)
    inverse[order] = np.cumsum(new) - 1
    return ordered[new], inverse
