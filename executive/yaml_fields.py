"""Reading the fields of a Located YAML tree: mappings with required and optional keys, names
from a set of choices, numbers in a range — each failure a TaskFileError at its place, naming
what was expected. Shared by the task, template and scene loaders."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from executive.errors import choices_hint
from executive.specs import Source
from executive.yaml_source import Located


@dataclass(frozen=True)
class Keys:
    """The keys a mapping in a file must and may have: what the loader accepts, and what
    executive.schema turns into the JSON Schemas editors complete from (one source for both)."""

    required: tuple[str, ...]
    optional: tuple[str, ...] = ()


def source_of(node: Located) -> Source:
    return Source(node.path, node.line, node.column)


def mapping(node: Located, what: str, required: tuple[str, ...] | Keys, optional: tuple[str, ...] = ()
             ) -> dict[str, Located]:
    if isinstance(required, Keys):
        keys = required
        required, optional = keys.required, keys.optional
    if not isinstance(node.value, dict):
        raise node.error(f"{what} must be a mapping, got {kind_of(node.value)}")
    allowed = required + optional
    for key in node.value:
        if key not in allowed:
            raise node.key_error(key, f"unknown key {key!r} in {what}{choices_hint(key, allowed)}")
    for key in required:
        if key not in node.value:
            raise node.error(f"{what} is missing {key!r} (needs: {', '.join(required)})")
    return node.value


def kind_of(value: Any) -> str:
    return {dict: "a mapping", list: "a list", str: "a string", bool: "true/false",
            int: "a whole number", float: "a number", type(None): "nothing"}.get(type(value), type(value).__name__)


def string(node: Located, what: str) -> str:
    if not isinstance(node.value, str) or not node.value.strip():
        # YAML 1.1 reads a bare on, off, yes, no (lower, title or upper case) as true/false: a step "on".
        quote = " (YAML reads a bare on, off, yes or no as true/false: quote it, 'on')" \
            if isinstance(node.value, bool) else ""
        raise node.error(f"{what} must be a non-empty string, got {kind_of(node.value)}{quote}")
    return node.value


def choice(node: Located, what: str, choices) -> str:
    value = string(node, what)
    if value not in choices:
        raise node.error(f"unknown {what} {value!r}{choices_hint(value, choices)}")
    return value


def number(node: Located, what: str, minimum: float | None = None, maximum: float | None = None,
            integer: bool = False) -> float | int:
    value = node.value
    if isinstance(value, bool) or not isinstance(value, (int, float)) or (integer and not isinstance(value, int)):
        raise node.error(f"{what} must be {'a whole number' if integer else 'a number'}, got {kind_of(value)}")
    if not math.isfinite(value):
        raise node.error(f"{what} must be a finite number, got {value}")
    if minimum is not None and value < minimum or maximum is not None and value > maximum:
        low = "-inf" if minimum is None else minimum
        high = "inf" if maximum is None else maximum
        raise node.error(f"{what} = {value} is out of range [{low}, {high}]")
    return value


def check_format(root: dict[str, Located], expected: str) -> None:
    if root["format"].value != expected:
        raise root["format"].error(f"format must be {expected!r}, got {root['format'].value!r}")
