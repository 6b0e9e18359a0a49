"""The explicit registry of node types an operation's attempt may use, with their ports (the
policy loop around the attempt is the template's ``algorithm``, executive.policy).

The loader checks templates against it; the builder (executive.builder) maps each name to the
py_trees behaviour that implements it. Ports are the arguments a node takes in YAML.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class NodeType:
    """name; children: 'none', 'one' or 'many'; ports: argument names it accepts; summary."""

    name: str
    children: str
    ports: tuple[str, ...]
    summary: str


NODE_TYPES: dict[str, NodeType] = {node.name: node for node in (
    NodeType("sequence", "many", (), "run children in order; fail with the first that fails"),
    NodeType("recovery", "none", (), "the step's recovery skill, before every attempt but the first"),
    NodeType("skill", "none", (), "the step's skill with the current Θ"),
    NodeType("look", "none", (), "remember where the pair's regions are now (for accompany)"),
    NodeType("check", "none", (), "the camera's verdict on the operation's check"),
)}
