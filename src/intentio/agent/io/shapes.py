"""Blobs and their shapes: each connected foreground component of an observation is measured
(centroid, table location, footprint, height, hue) and classified into the world's shapes
from pixels and depth only (no segmentation images, geom ids or ground truth).

The classifier is learned: :mod:`intentio.agent.io.train_shapes` renders random layouts with
the world, measures every blob and stores the features and labels in ``shape_features.npz``
next to this module. :class:`ShapeClassifier` fits a deterministic logistic regression on them
when it is first used (a fraction of a second); no pickled model is shipped.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np

from intentio.agent.parameters import VisionParameters
from intentio.world import SHAPES, Observation

from .blob_batch import BlobMeasurements, measure
from .blob_features import FEATURE_NAMES
from .segmentation import Segmentation, segment

TRAINING_DATA = "shape_features.npz"


@dataclass(frozen=True)
class Blob:
    """One connected foreground component of an observation, measured and classified."""

    label: int  # its value in the label image
    centroid_px: tuple[float, float]  # (u, v): column and row of the pixel centroid
    table_xy: tuple[float, float]  # table-frame centre of its top-view footprint (m)
    axis: float  # its footprint's major axis (rad from +x towards +y, in [-pi/2, pi/2])
    area: float  # top-view footprint (m^2)
    height: float  # top above the table (m)
    hue: float  # circular mean hue (degrees), weighted by saturation
    n_pixels: int
    clipped: bool  # touches the image border: partly out of view
    occluded: bool  # the robot hides part of it (its shape is less certain)
    features: np.ndarray = field(repr=False)  # in the order of blob_features.FEATURE_NAMES
    probabilities: np.ndarray = field(repr=False)  # per shape, in the order of world.SHAPES

    @property
    def shape(self) -> str:
        """The most probable shape."""
        return SHAPES[int(np.argmax(self.probabilities))]


class ShapeClassifier:
    """Shape probabilities of blob feature vectors: multinomial logistic regression on
    standardised features (scikit-learn's deterministic lbfgs fit; prediction in numpy, which
    costs microseconds instead of sklearn's per-call overhead of milliseconds)."""

    def __init__(self, features: np.ndarray, labels: np.ndarray, strength: float = 1.0) -> None:
        from sklearn.linear_model import LogisticRegression

        features = np.asarray(features, dtype=float)
        labels = np.asarray(labels, dtype=int)
        if features.ndim != 2 or features.shape[1] != len(FEATURE_NAMES):
            raise ValueError(
                f"ShapeClassifier: features must be (N, {len(FEATURE_NAMES)}) in the order "
                f"{', '.join(FEATURE_NAMES)}; got {features.shape}. Regenerate the training "
                "data: python -m intentio.agent.io.train_shapes"
            )
        missing = sorted(set(range(len(SHAPES))) - set(np.unique(labels).tolist()))
        if missing:
            names = ", ".join(SHAPES[i] for i in missing)
            raise ValueError(f"ShapeClassifier: no training samples of {names}")
        self.mean = features.mean(axis=0)
        scale = features.std(axis=0)
        self.scale = np.where(scale > 0, scale, 1.0)  # a constant feature carries no weight
        model = LogisticRegression(C=strength, max_iter=5000)
        model.fit((features - self.mean) / self.scale, labels)
        self.weights = np.zeros((len(SHAPES), features.shape[1]))
        self.bias = np.full(len(SHAPES), -np.inf)
        self.weights[model.classes_] = model.coef_
        self.bias[model.classes_] = model.intercept_

    @classmethod
    def from_file(cls, path: str | Path) -> ShapeClassifier:
        """Fit on a training file written by ``train_shapes``."""
        try:
            with np.load(path) as data:
                names = tuple(str(n) for n in data["feature_names"])
                if names != FEATURE_NAMES:
                    raise ValueError(
                        f"{path}: features {names} differ from this version's {FEATURE_NAMES}; "
                        "regenerate it: python -m intentio.agent.io.train_shapes"
                    )
                keep = data["train"].astype(bool)
                return cls(data["features"][keep], data["labels"][keep])
        except (OSError, KeyError) as exc:
            raise ValueError(
                f"{path}: not a shape training file ({exc}); write one with "
                "python -m intentio.agent.io.train_shapes --out PATH"
            ) from None

    def predict_proba(self, features: np.ndarray) -> np.ndarray:
        """(N, len(SHAPES)) probabilities of feature vectors (N, n_features)."""
        features = np.atleast_2d(np.asarray(features, dtype=float))
        logits = ((features - self.mean) / self.scale) @ self.weights.T + self.bias
        logits -= logits.max(axis=1, keepdims=True)
        p = np.exp(logits)
        return p / p.sum(axis=1, keepdims=True)


@lru_cache(maxsize=1)
def default_classifier() -> ShapeClassifier:
    """The classifier fitted on the training data shipped with the package (once a process)."""
    with resources.as_file(resources.files(__package__) / TRAINING_DATA) as path:
        return ShapeClassifier.from_file(path)


def measure_blobs(
    seg: Segmentation, focal: float, params: VisionParameters | None = None
) -> BlobMeasurements:
    """Measurements and features of every blob large enough to classify."""
    params = params or VisionParameters()
    return measure(seg, focal, params.min_blob_area, params.top_view_cell)


def blobs_of_segmentation(
    seg: Segmentation,
    focal: float,
    classifier: ShapeClassifier | None = None,
    params: VisionParameters | None = None,
) -> list[Blob]:
    """Measure and classify the blobs of a segmentation."""
    found = measure_blobs(seg, focal, params)
    if not len(found):
        return []
    probabilities = (classifier or default_classifier()).predict_proba(found.features)
    area, height = FEATURE_NAMES.index("area"), FEATURE_NAMES.index("height")
    return [
        Blob(
            label=int(found.labels[k]),
            centroid_px=(float(found.centroid_px[k, 0]), float(found.centroid_px[k, 1])),
            table_xy=(float(found.table_xy[k, 0]), float(found.table_xy[k, 1])),
            axis=float(found.axis[k]),
            area=float(found.features[k, area]),
            height=float(found.features[k, height]),
            hue=float(found.hue[k]),
            n_pixels=int(found.n_pixels[k]),
            clipped=bool(found.clipped[k]),
            occluded=bool(found.occluded[k]),
            features=found.features[k],
            probabilities=probabilities[k],
        )
        for k in range(len(found))
    ]


def classify_blobs(
    obs: Observation,
    classifier: ShapeClassifier | None = None,
    params: VisionParameters | None = None,
) -> list[Blob]:
    """The measured and classified blobs of one observation."""
    return blobs_of_segmentation(segment(obs, params), obs.intrinsics.focal, classifier, params)
