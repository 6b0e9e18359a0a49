"""The blackboard a step's nodes share, declared once: every key, what it holds, and whether the
tree log records it each tick.

Each step (and condition) has its keys under ``/STEP_ID/`` (a subtree's steps under
``/CALL_ID/STEP_ID/``). A node asks for the keys it reads and writes through ``step_blackboard``;
a key not declared here is refused, naming the declared ones. What a node reads and writes are
its blackboard ports: in the tree's ports as BT.CPP remaps them (``theta="{scoop/theta}"``),
inputs and outputs apart.
"""

from __future__ import annotations

from dataclasses import dataclass

import py_trees
from py_trees.common import Access


@dataclass(frozen=True)
class BoardKey:
    name: str
    meaning: str
    logged: bool  # written to the tree log's blackboard each tick


STEP_KEYS: dict[str, BoardKey] = {key.name: key for key in (
    BoardKey("theta", "Θ of the attempt under way", True),
    BoardKey("epsilon", "ε of the attempt under way (Alg. 2)", True),
    BoardKey("attempt", "the attempt's number, from 1", True),
    BoardKey("attempts", "a record of every attempt so far", False),
    BoardKey("relation", "S, the relation the check saw (None: it could not tell)", True),
    BoardKey("delta_m", "δ the check measured [m], the step's components", True),
    BoardKey("delta_norm_m", "|δ| [m]", False),
    BoardKey("delta_bound_m", "how far |δ| may be off [m]", False),
    BoardKey("cannot_tell", "why the camera could not tell, or None", False),
    BoardKey("look_before", "both regions' centres before the skill (accompany checks)", False),
    BoardKey("theta_learnt", "the Θ the step's loop learnt (its Θ0 until it has run)", False),
    BoardKey("epsilon_learnt", "the ε the step's loop learnt", False),
)}


def step_blackboard(behaviour: py_trees.behaviour.Behaviour, step_id: str, reads: tuple[str, ...] = (),
                    writes: tuple[str, ...] = ()) -> py_trees.blackboard.Client:
    """A client for ``behaviour`` on the step's keys, and the keys recorded as its ports
    (``behaviour.board_inputs`` / ``board_outputs``, key → ``{STEP_ID/key}``). Reads of another
    step's key name it absolute, ``/OTHER_ID/key``."""
    client = behaviour.attach_blackboard_client(name=behaviour.name, namespace=f"/{step_id}")
    inputs = dict(getattr(behaviour, "board_inputs", {}))
    outputs = dict(getattr(behaviour, "board_outputs", {}))
    for keys, access, ports in ((reads, Access.READ, inputs), (writes, Access.WRITE, outputs)):
        for key in keys:
            owner, name = key[1:].rsplit("/", 1) if key.startswith("/") else (step_id, key)
            if name not in STEP_KEYS:
                raise KeyError(f"blackboard key {name!r} is not declared in executive.board; "
                               f"declared: {', '.join(STEP_KEYS)}")
            client.register_key(key, access=access)
            ports[name if owner == step_id else f"{name}_from"] = f"{{{owner}/{name}}}"
    behaviour.board_inputs, behaviour.board_outputs = inputs, outputs  # type: ignore[attr-defined]
    return client


def logged_values(step_ids: list[str]) -> dict[str, dict]:
    """The logged keys of each step that has them now, as the tree log writes them."""
    storage = py_trees.blackboard.Blackboard.storage
    values = {}
    for step_id in step_ids:
        entry = {key: storage[f"/{step_id}/{key}"] for key, spec in STEP_KEYS.items()
                 if spec.logged and f"/{step_id}/{key}" in storage}
        if entry:
            values[step_id] = entry
    return values
