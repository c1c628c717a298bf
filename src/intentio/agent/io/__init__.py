"""The agent's sensor front end: camera images and depth to the inputs of the retinal fields
(hue x space, saliency, height, shape, table location) and the blobs with their shapes."""

from .shapes import Blob, ShapeClassifier, classify_blobs, default_classifier
from .vision import RetinalFeatures, encode_observation

__all__ = [
    "Blob",
    "RetinalFeatures",
    "ShapeClassifier",
    "classify_blobs",
    "default_classifier",
    "encode_observation",
]
