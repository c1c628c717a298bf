"""Scene files: a table and coloured objects on it (YAML, validated by pydantic)."""

from __future__ import annotations

import math
import os
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ..yamlfile import YamlError, parse_yaml, read_text_file
from .palette import COLOURS, DEFAULT_SIZES, SHAPES

ARM_BASE = (-0.42, 0.0)  # where the arm stands, in table coordinates (m)
ARM_REACH = 0.76  # horizontal distance from the base the gripper can reach pointing down
MAX_OBJECTS = 100  # far more than a 0.6 m table holds; bounds the pairwise overlap check
NAME_PATTERN = r"^[A-Za-z0-9_.-]{1,64}$"  # names become MuJoCo body names and file names
# Radius of the circle around an object's footprint, in units of its size (extent), from the
# geometry of world/assets.py: a cube's half diagonal, a block's (e x e/2) half diagonal, the
# cylinder's radius e/3.2. The banana's arc reaches 0.56 e from its centre at the tips only;
# 0.42 e is the world's long-standing compromise between its tips and its narrow middle.
FOOTPRINT: dict[str, float] = {
    "cube": math.sqrt(2) / 2,
    "block": math.hypot(0.5, 0.25),
    "sphere": 0.5,
    "cylinder": 1 / 3.2,
    "plate": 0.5,
    "donut": 0.5,
    "banana": 0.42,
}
PositiveLength = Annotated[float, Field(gt=0)]
Unit = Annotated[float, Field(ge=0, le=1)]


class SceneError(ValueError):
    """A scene file is invalid; ``str()`` reads ``file:line: key: what is wrong``."""

    def __init__(self, source: str, line: int | None, key: str, message: str) -> None:
        self.source, self.line, self.key = source, line, key
        super().__init__(
            f"{source}:{line}: {key}: {message}" if line else f"{source}: {key}: {message}"
        )


class Table(BaseModel):
    """The table top: centred at the origin, its surface at z = 0."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)
    size: tuple[PositiveLength, PositiveLength] = (0.6, 0.5)
    colour: tuple[Unit, Unit, Unit] = (0.78, 0.76, 0.72)


class SceneObject(BaseModel):
    """One object on the table."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)
    shape: str
    color: str
    position: tuple[float, float]
    yaw: float = 0.0  # degrees
    size: PositiveLength | None = None  # metres; default per shape
    name: Annotated[str, Field(pattern=NAME_PATTERN)] | None = None

    @property
    def extent(self) -> float:
        """The object's characteristic size (m)."""
        return self.size if self.size is not None else DEFAULT_SIZES[self.shape]

    @property
    def footprint_radius(self) -> float:
        """Radius of a circle around the object's footprint (for overlap checks)."""
        return self.extent * FOOTPRINT[self.shape]


class Scene(BaseModel):
    """A table and its objects."""

    model_config = ConfigDict(extra="forbid")
    table: Table = Table()
    objects: list[SceneObject] = Field(default_factory=list, max_length=MAX_OBJECTS)
    source: str = "<scene>"

    def names(self) -> list[str]:
        """Object names: given (verbatim), or '<color>_<shape>' (numbered when repeated);
        :func:`check_scene` refuses a scene in which two of them are the same."""
        out, seen = [], {}
        for o in self.objects:
            if o.name:
                out.append(o.name)
                continue
            base = f"{o.color}_{o.shape}"
            seen[base] = seen.get(base, 0) + 1
            out.append(base if seen[base] == 1 else f"{base}_{seen[base]}")
        return out


def parse_scene_text(text: str, source: str = "<scene>") -> Scene:
    """Validate a scene given as YAML text."""
    try:
        data, line = parse_yaml(text)
    except YamlError as exc:
        raise SceneError(source, exc.line, exc.key, exc.message) from None
    data = {} if data is None else data
    if not isinstance(data, dict):
        raise SceneError(
            source,
            line(),
            "scene",
            f"a scene is a mapping with 'table' and 'objects', not a {type(data).__name__}",
        )
    try:
        scene = Scene.model_validate({**data, "source": source})
    except ValidationError as exc:
        e = exc.errors()[0]
        loc = tuple(e["loc"])
        message = e["msg"]
        if e["type"] == "string_pattern_mismatch":
            message = "a name may use letters, digits, '_', '-' and '.' (1 to 64 of them)"
        raise SceneError(source, line(*loc), ".".join(str(p) for p in loc), message) from None
    check_scene(scene, line)
    return scene


def check_scene(scene: Scene, line=lambda *path: None) -> None:
    """Semantic checks: known shapes and colours, on the table, apart, within reach."""
    src = scene.source
    half_x, half_y = scene.table.size[0] / 2, scene.table.size[1] / 2
    first: dict[str, int] = {}
    for i, name in enumerate(scene.names()):
        if name in first:
            raise SceneError(
                src,
                line("objects", i),
                f"objects[{i}].name",
                f"the name '{name}' is already used by objects[{first[name]}] (given or "
                "generated as <color>_<shape>, numbered when repeated); give it another name",
            )
        first[name] = i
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
    try:
        text = read_text_file(path)
    except YamlError as exc:
        raise SceneError(str(path), exc.line, exc.key, exc.message) from None
    return parse_scene_text(text, str(path))
