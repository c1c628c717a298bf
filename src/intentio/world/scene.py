"""Scene files: a table and coloured objects on it (YAML, validated by pydantic)."""

from __future__ import annotations

import math
import os
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ..yamlfile import YamlError, parse_yaml
from .palette import COLOURS, DEFAULT_SIZES, SHAPES

ARM_BASE = (-0.42, 0.0)  # where the arm stands, in table coordinates (m)
ARM_REACH = 0.76  # horizontal distance from the base the gripper can reach pointing down


class SceneError(ValueError):
    """A scene file is invalid; ``str()`` reads ``file:line: key: what is wrong``."""

    def __init__(self, source: str, line: int | None, key: str, message: str) -> None:
        self.source, self.line, self.key = source, line, key
        super().__init__(
            f"{source}:{line}: {key}: {message}" if line else f"{source}: {key}: {message}"
        )


class Table(BaseModel):
    """The table top: centred at the origin, its surface at z = 0."""

    model_config = ConfigDict(extra="forbid")
    size: tuple[float, float] = (0.6, 0.5)
    colour: tuple[float, float, float] = (0.78, 0.76, 0.72)


class SceneObject(BaseModel):
    """One object on the table."""

    model_config = ConfigDict(extra="forbid")
    shape: str
    color: str
    position: tuple[float, float]
    yaw: float = 0.0  # degrees
    size: float | None = None  # metres; default per shape
    name: str | None = None

    @property
    def extent(self) -> float:
        """The object's characteristic size (m)."""
        return self.size if self.size is not None else DEFAULT_SIZES[self.shape]

    @property
    def footprint_radius(self) -> float:
        """Radius of a circle around the object's footprint (for overlap checks)."""
        e = self.extent
        return {
            "cube": e * 0.71,
            "block": e * 0.56,
            "sphere": e / 2,
            "cylinder": 0.022,
            "plate": e / 2,
            "donut": e / 2,
            "banana": e * 0.42,
        }[self.shape]


class Scene(BaseModel):
    """A table and its objects."""

    model_config = ConfigDict(extra="forbid")
    table: Table = Table()
    objects: list[SceneObject] = Field(default_factory=list)
    source: str = "<scene>"

    def names(self) -> list[str]:
        """Object names: given, or '<color>_<shape>' (numbered when repeated)."""
        out, seen = [], {}
        for o in self.objects:
            base = o.name or f"{o.color}_{o.shape}"
            seen[base] = seen.get(base, 0) + 1
            out.append(base if seen[base] == 1 else f"{base}_{seen[base]}")
        return out


def parse_scene_text(text: str, source: str = "<scene>") -> Scene:
    """Validate a scene given as YAML text."""
    try:
        data, line = parse_yaml(text)
    except YamlError as exc:
        raise SceneError(source, exc.line, exc.key, exc.message) from None
    data = data or {}
    try:
        scene = Scene.model_validate({**data, "source": source})
    except ValidationError as exc:
        e = exc.errors()[0]
        loc = tuple(e["loc"])
        raise SceneError(source, line(*loc), ".".join(str(p) for p in loc), e["msg"]) from None
    check_scene(scene, line)
    return scene


def check_scene(scene: Scene, line=lambda *path: None) -> None:
    """Semantic checks: known shapes and colours, on the table, apart, within reach."""
    src = scene.source
    half_x, half_y = scene.table.size[0] / 2, scene.table.size[1] / 2
    for i, o in enumerate(scene.objects):
        key = f"objects[{i}]"
        if o.shape not in SHAPES:
            raise SceneError(
                src,
                line("objects", i, "shape"),
                f"{key}.shape",
                f"unknown shape '{o.shape}'; shapes: {', '.join(SHAPES)}",
            )
        if o.color not in COLOURS:
            raise SceneError(
                src,
                line("objects", i, "color"),
                f"{key}.color",
                f"unknown colour '{o.color}'; colours: {', '.join(COLOURS)}",
            )
        x, y = o.position
        r = o.footprint_radius
        if abs(x) + r > half_x or abs(y) + r > half_y:
            raise SceneError(
                src,
                line("objects", i, "position"),
                f"{key}.position",
                f"({x}, {y}) puts the {o.shape} off the table, which spans "
                f"x in [-{half_x}, {half_x}] and y in [-{half_y}, {half_y}] m",
            )
        if math.dist((x, y), ARM_BASE) > ARM_REACH:
            raise SceneError(
                src,
                line("objects", i, "position"),
                f"{key}.position",
                f"({x}, {y}) is out of the arm's reach ({ARM_REACH} m from its base at {ARM_BASE})",
            )
        for j, other in enumerate(scene.objects[:i]):
            gap = math.dist(o.position, other.position) - r - other.footprint_radius
            if gap < 0.005:
                raise SceneError(
                    src,
                    line("objects", i, "position"),
                    f"{key}.position",
                    f"the {o.color} {o.shape} overlaps objects[{j}] "
                    f"({other.color} {other.shape}); move them apart",
                )


def load_scene(path: str | os.PathLike) -> Scene:
    """Read and validate a scene file."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise SceneError(str(path), None, "file", f"cannot read it ({exc.strerror})") from None
    return parse_scene_text(text, str(path))
