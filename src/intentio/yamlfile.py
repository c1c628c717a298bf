"""YAML text to Python data, remembering the line of every key (for error messages that
point into the file) and refusing duplicate keys (which PyYAML would silently overwrite).

Input is bounded before it costs time or memory: files larger than :data:`MAX_BYTES`, data
that repeats more than :data:`MAX_ALIAS_VALUES` values through YAML aliases, and nesting deeper
than :data:`MAX_DEPTH` are refused with a message, never parsed for minutes.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

MAX_BYTES = 1_000_000  # plan and scene files are a few kB; a megabyte is no hand-written file
MAX_ALIAS_VALUES = 20_000  # values repeated through aliases (a 331-byte alias bomb repeats
# 10^9; a plan that shares an object list or two repeats a few dozen)
MAX_DEPTH = 50  # nesting of lists and mappings (plans and scenes need 4)


class YamlError(ValueError):
    """Invalid YAML or a duplicate key, with the (1-based) line and the key path."""

    def __init__(self, line: int | None, key: str, message: str) -> None:
        self.line, self.key, self.message = line, key, message
        super().__init__(f"line {line}: {key}: {message}")


_COMPOSER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml: ~20x faster
_CONSTRUCTOR = yaml.SafeLoader("")  # one for all scalars: making a loader costs ~10 us


def _scalar(node: yaml.Node) -> Any:
    try:
        return _CONSTRUCTOR.construct_object(node)
    finally:
        _CONSTRUCTOR.constructed_objects.clear()


def read_text_file(path: str | os.PathLike, max_bytes: int = MAX_BYTES) -> str:
    """The UTF-8 text of a small file; :class:`YamlError` (key ``file``) for a file that is
    missing, too large or not text."""
    path = Path(path)
    try:
        size = path.stat().st_size
        if path.is_dir():
            raise YamlError(None, "file", "is a directory; give a YAML file")
        if size > max_bytes:
            raise YamlError(
                None,
                "file",
                f"is {size:,} bytes; files of more than {max_bytes:,} bytes are refused "
                "(plans and scenes are a few kB)",
            )
        raw = path.read_bytes()
    except OSError as exc:
        raise YamlError(None, "file", f"cannot read it ({exc.strerror or exc})") from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise YamlError(
            None,
            "file",
            f"is not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset {exc.start}); save "
            "it as UTF-8",
        ) from None


def parse_yaml(text: str) -> tuple[Any, Callable[..., int | None]]:
    """``(data, line)``: ``line(*path)`` gives the line of the deepest known part of a key
    path such as ``line("actions", "A1", "target")`` (list items by index)."""
    if len(text) > MAX_BYTES:
        raise YamlError(
            None, "yaml", f"the text has {len(text):,} characters; at most {MAX_BYTES:,}"
        )
    try:
        root = yaml.compose(text, Loader=_COMPOSER)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None) or str(exc)
        raise YamlError(
            mark.line + 1 if mark else None, "yaml", f"not valid YAML ({problem})"
        ) from None
    except RecursionError:
        raise YamlError(None, "yaml", "nested too deeply to be a plan or scene") from None
    lines: dict[tuple, int] = {}
    seen: set[int] = set()  # nodes met before: an alias repeats them
    repeated = [0]

    def convert(node: yaml.Node, path: tuple) -> Any:
        if id(node) in seen:
            repeated[0] += 1
            if repeated[0] > MAX_ALIAS_VALUES:
                raise YamlError(
                    node.start_mark.line + 1,
                    ".".join(map(str, path)) or "yaml",
                    f"aliases ('*name') repeat more than {MAX_ALIAS_VALUES:,} values; write "
                    "the data out plainly",
                )
        else:
            seen.add(id(node))
        if len(path) > MAX_DEPTH:
            raise YamlError(
                node.start_mark.line + 1,
                ".".join(map(str, path[:3])) + "...",
                f"nested more than {MAX_DEPTH} levels deep (a recursive alias?)",
            )
        lines.setdefault(path, node.start_mark.line + 1)
        if isinstance(node, yaml.MappingNode):
            out: dict = {}
            for key_node, value_node in node.value:
                key = str(_scalar(key_node)) if isinstance(key_node, yaml.ScalarNode) else "?"
                if key in out:
                    raise YamlError(
                        key_node.start_mark.line + 1,
                        ".".join((*map(str, path), key)),
                        f"'{key}' is defined twice; names must be unique",
                    )
                lines[(*path, key)] = key_node.start_mark.line + 1
                out[key] = convert(value_node, (*path, key))
            return out
        if isinstance(node, yaml.SequenceNode):
            return [convert(v, (*path, i)) for i, v in enumerate(node.value)]
        try:
            return _scalar(node)
        except yaml.YAMLError as exc:  # e.g. an unknown tag such as !!python/object
            raise YamlError(
                node.start_mark.line + 1,
                ".".join(map(str, path)) or "yaml",
                f"not a plain value ({getattr(exc, 'problem', None) or exc})",
            ) from None

    data = None if root is None else convert(root, ())

    def line(*path) -> int | None:
        while path:
            if path in lines:
                return lines[path]
            path = path[:-1]
        return lines.get(())

    return data, line
