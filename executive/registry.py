"""The explicit registry of node types an operation's tree may use, with their ports.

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
    NodeType("alg1", "one", (), "Alg. 1 policy loop: retry the child, Θ ← Θ − η·δ after a miss"),
    NodeType("alg2", "one", (), "Alg. 2 policy loop: Θ ← Θ ± ε − η·δ by the state seen, "
                                "ε ← max(ε_min, η_ε·ε)"),
    NodeType("recovery", "none", (), "the step's recovery skill, before every attempt but the first"),
    NodeType("skill", "none", (), "the step's skill with the current Θ"),
    NodeType("look", "none", (), "remember where the pair's regions are now (for accompany)"),
    NodeType("check", "none", (), "the camera's verdict on the operation's check"),
)}

# Policy parameters each algorithm needs; the op template gives their defaults and bounds.
ALGORITHM_PARAMS: dict[str, tuple[str, ...]] = {
    "alg1": ("theta0", "eta", "delta0_m", "max_attempts", "timeout_s"),
    "alg2": ("theta0", "eta", "delta0_m", "max_attempts", "timeout_s", "epsilon0", "epsilon_min",
             "eta_epsilon", "independent_step"),
}
