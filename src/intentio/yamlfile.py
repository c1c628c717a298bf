"""YAML text to Python data, remembering the line of every key (for error messages that
point into the file) and refusing duplicate keys (which PyYAML would silently overwrite)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import yaml


class YamlError(ValueError):
    """Invalid YAML or a duplicate key, with the (1-based) line and the key path."""

    def __init__(self, line: int | None, key: str, message: str) -> None:
        self.line, self.key, self.message = line, key, message
        super().__init__(f"line {line}: {key}: {message}")


def _scalar(node: yaml.Node) -> Any:
    return yaml.SafeLoader("").construct_object(node)


def parse_yaml(text: str) -> tuple[Any, Callable[..., int | None]]:
    """``(data, line)``: ``line(*path)`` gives the line of the deepest known part of a key
    path such as ``line("actions", "A1", "target")`` (list items by index)."""
    try:
        root = yaml.compose(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None) or str(exc)
        raise YamlError(
            mark.line + 1 if mark else None, "yaml", f"not valid YAML ({problem})"
        ) from None
    lines: dict[tuple, int] = {}

    def convert(node: yaml.Node, path: tuple) -> Any:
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
        return _scalar(node)

    data = None if root is None else convert(root, ())

    def line(*path) -> int | None:
        while path:
            if path in lines:
                return lines[path]
            path = path[:-1]
        return lines.get(())

    return data, line
