"""YAML with the line and column of every node, parsed safely (no Python objects, no tags).

``load_located(path)`` returns a Located tree: mappings become dict[str, Located], sequences
list[Located], scalars plain Python values; each Located knows where it stands in the file.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from executive.errors import TaskFileError


@dataclass(frozen=True)
class Located:
    """A YAML value and where it is: path, line and column counted from 1."""

    value: Any
    path: str
    line: int
    column: int
    key_positions: dict[str, tuple[int, int]] | None = None  # for a mapping: where each key is

    def error(self, message: str) -> TaskFileError:
        return TaskFileError(self.path, self.line, self.column, message)

    def key_error(self, key: str, message: str) -> TaskFileError:
        """An error placed at a mapping's key (its value's place for other nodes)."""
        line, column = (self.key_positions or {}).get(key, (self.line, self.column))
        return TaskFileError(self.path, line, column, message)


def load_located(path: str | Path) -> Located:
    """Parse a YAML file into a Located tree; raises TaskFileError for anything malformed."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise TaskFileError(str(path), 1, 1, "no such file") from None
    except (OSError, UnicodeDecodeError) as error:
        raise TaskFileError(str(path), 1, 1, f"cannot read the file: {error}") from None
    loader = yaml.SafeLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            raise TaskFileError(str(path), 1, 1, "the file is empty")
        return _convert(node, loader, str(path))
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        context = ""
        if error.context and error.context_mark is not None:
            context = (f" ({error.context} that starts at line {error.context_mark.line + 1}, "
                       f"column {error.context_mark.column + 1})")
        raise TaskFileError(str(path), line, column,
                            f"YAML syntax: {error.problem or error.context}{context}") from None
    except yaml.YAMLError as error:
        raise TaskFileError(str(path), 1, 1, f"YAML: {error}") from None
    except RecursionError:
        raise TaskFileError(str(path), 1, 1, "YAML nests too deep (or an alias refers to itself)") from None
    finally:
        loader.dispose()


_PLAIN_TAGS = {f"tag:yaml.org,2002:{name}" for name in ("str", "int", "float", "bool", "null", "map", "seq")}


def _convert(node: yaml.Node, loader: yaml.SafeLoader, path: str) -> Located:
    line, column = node.start_mark.line + 1, node.start_mark.column + 1
    if node.tag not in _PLAIN_TAGS:
        raise TaskFileError(path, line, column, f"YAML tags and dates are not allowed here (got {node.tag}); "
                                                f"write plain names, numbers and lists")
    if isinstance(node, yaml.MappingNode):
        mapping: dict[str, Located] = {}
        key_positions: dict[str, tuple[int, int]] = {}
        for key_node, value_node in node.value:
            key = loader.construct_object(key_node, deep=True)
            if not isinstance(key, str):
                raise TaskFileError(path, key_node.start_mark.line + 1, key_node.start_mark.column + 1,
                                    f"keys must be names, got {key!r}")
            if key in mapping:
                raise TaskFileError(path, key_node.start_mark.line + 1, key_node.start_mark.column + 1,
                                    f"duplicate key {key!r} (first at line {mapping[key].line})")
            mapping[key] = _convert(value_node, loader, path)
            key_positions[key] = (key_node.start_mark.line + 1, key_node.start_mark.column + 1)
        return Located(mapping, path, line, column, key_positions)
    if isinstance(node, yaml.SequenceNode):
        return Located([_convert(item, loader, path) for item in node.value], path, line, column)
    return Located(loader.construct_object(node, deep=True), path, line, column)
