"""YAML with the line and column of every node, parsed safely (no Python objects, no tags).

``load_located(path)`` returns a Located tree: mappings become dict[str, Located], sequences
list[Located], scalars plain Python values; each Located knows where it stands in the file.

Bounded: control characters are refused at their place before parsing, and a document that
expands (through aliases) past MAX_NODES nodes is refused as soon as it gets there, so a
few hundred bytes of nested aliases cost milliseconds, not gigabytes. The merge key ``<<``
works as in YAML 1.1: ``<<: *defaults`` (or a list of them) supplies the keys the mapping
does not write itself.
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


MAX_NODES = 50_000  # a task or scene file has hundreds; past this an alias bomb, not a task


def load_located(path: str | Path) -> Located:
    """Parse a YAML file into a Located tree; raises TaskFileError for anything malformed."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise TaskFileError(str(path), 1, 1, "no such file") from None
    except IsADirectoryError:
        raise TaskFileError(str(path), 1, 1, "a folder, not a file") from None
    except (OSError, UnicodeDecodeError) as error:
        raise TaskFileError(str(path), 1, 1, f"cannot read the file: {error}") from None
    _refuse_control_characters(text, str(path))
    loader = yaml.SafeLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            raise TaskFileError(str(path), 1, 1, "the file is empty")
        return _convert(node, loader, str(path), _Budget(MAX_NODES))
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
_MERGE_TAG = "tag:yaml.org,2002:merge"


def _refuse_control_characters(text: str, path: str) -> None:
    """YAML allows tab, newline and carriage return, nothing else below 0x20, nor DEL or the C1 range."""
    for line_number, line in enumerate(text.split("\n"), start=1):
        for column, character in enumerate(line, start=1):
            code = ord(character)
            if (code < 0x20 and character not in "\t\r") or 0x7F <= code <= 0x9F and code != 0x85:
                raise TaskFileError(path, line_number, column,
                                    f"control character U+{code:04X} is not allowed in YAML; remove it")


class _Budget:
    """How many more nodes the document may expand to (aliases count each time they are used)."""

    def __init__(self, nodes: int) -> None:
        self.left = nodes

    def spend(self, path: str, node: yaml.Node) -> None:
        self.left -= 1
        if self.left < 0:
            raise TaskFileError(path, node.start_mark.line + 1, node.start_mark.column + 1,
                                f"the document expands past {MAX_NODES} nodes (aliases within aliases?); "
                                f"refused")


def _convert(node: yaml.Node, loader: yaml.SafeLoader, path: str, budget: _Budget) -> Located:
    budget.spend(path, node)
    line, column = node.start_mark.line + 1, node.start_mark.column + 1
    if node.tag not in _PLAIN_TAGS:
        raise TaskFileError(path, line, column, f"YAML tags and dates are not allowed here (got {node.tag}); "
                                                f"write plain names, numbers and lists")
    if isinstance(node, yaml.MappingNode):
        return _mapping(node, loader, path, budget)
    if isinstance(node, yaml.SequenceNode):
        return Located([_convert(item, loader, path, budget) for item in node.value], path, line, column)
    return Located(loader.construct_object(node, deep=True), path, line, column)


def _mapping(node: yaml.MappingNode, loader: yaml.SafeLoader, path: str, budget: _Budget) -> Located:
    mapping: dict[str, Located] = {}
    key_positions: dict[str, tuple[int, int]] = {}
    merged: list[Located] = []
    for key_node, value_node in node.value:
        key_line, key_column = key_node.start_mark.line + 1, key_node.start_mark.column + 1
        if key_node.tag == _MERGE_TAG:
            merged.extend(_merge_sources(value_node, loader, path, budget))
            continue
        key = loader.construct_object(key_node, deep=True)
        if not isinstance(key, str):
            raise TaskFileError(path, key_line, key_column, f"keys must be names, got {key!r}")
        if key in mapping:
            raise TaskFileError(path, key_line, key_column,
                                f"duplicate key {key!r} (first at line {mapping[key].line})")
        mapping[key] = _convert(value_node, loader, path, budget)
        key_positions[key] = (key_line, key_column)
    for source in merged:  # the mapping's own keys win, then the earlier sources
        for key, value in source.value.items():
            if key not in mapping:
                mapping[key] = value
                key_positions[key] = (source.key_positions or {}).get(key, (value.line, value.column))
    return Located(mapping, path, node.start_mark.line + 1, node.start_mark.column + 1, key_positions)


def _merge_sources(node: yaml.Node, loader: yaml.SafeLoader, path: str, budget: _Budget) -> list[Located]:
    """``<<: *a`` or ``<<: [*a, *b]``: the mappings whose keys are merged in."""
    items = node.value if isinstance(node, yaml.SequenceNode) else [node]
    sources = [_convert(item, loader, path, budget) for item in items]
    for source in sources:
        if not isinstance(source.value, dict):
            raise TaskFileError(path, source.line, source.column,
                                "the merge key << takes a mapping (an alias such as *defaults) or a list of them")
    return sources
