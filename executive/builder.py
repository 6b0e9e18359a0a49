"""Specs → a py_trees tree, through the registry of node types (executive.registry).

The task's root is a Sequence of its steps; each step is its operation template's tree with the
step's bindings, skill, recovery and parameters. The result is a plain py_trees tree, so
py_trees.display draws it.
"""

from __future__ import annotations

from collections.abc import Callable

import py_trees

from executive.behaviours import AccompanyCheck, HierarchyCheck, Look, RecoveryAction, SkillAction
from executive.context import RunContext
from executive.decorators import GroupRetry, PolicyLoop
from executive.registry import NODE_TYPES
from executive.specs import GroupSpec, StepSpec, TaskSpec, TreeNodeSpec


def _sequence(spec, step, context, children):
    return py_trees.composites.Sequence(name=f"{step.id}: attempt", memory=True, children=children)


def _policy(algorithm: str):
    def build(spec, step, context, children):
        label = f"{step.id} (Op.{step.template.number} {step.template.name}, {algorithm})"
        return PolicyLoop(label, children[0], step, context, algorithm)
    return build


def _check(spec, step, context, children):
    if step.template.check.kind == "accompany":
        a, b = (step.bindings[role] for role in step.template.check.pair)
        return AccompanyCheck(f"{step.id}: {b} moves with {a}?", step, context)
    a, b = (step.bindings[role] for role in step.template.check.pair)
    return HierarchyCheck(f"{step.id}: {a} {step.template.check.expect.value} {b}?", step, context)


BUILDERS: dict[str, Callable] = {
    "sequence": _sequence,
    "alg1": _policy("alg1"),
    "alg2": _policy("alg2"),
    "recovery": lambda spec, step, context, children: RecoveryAction(
        f"{step.id}: recover ({step.recovery or 'none'})", step, context),
    "skill": lambda spec, step, context, children: SkillAction(
        f"{step.id}: {step.skill}", step, context, step.skill),
    "look": lambda spec, step, context, children: Look(f"{step.id}: look", step, context),
    "check": _check,
}
assert set(BUILDERS) == set(NODE_TYPES), "every registered node type needs a builder"


def build_node(spec: TreeNodeSpec, step: StepSpec, context: RunContext) -> py_trees.behaviour.Behaviour:
    children = [build_node(child, step, context) for child in spec.children]
    return BUILDERS[spec.kind](spec, step, context, children)


def build_items(items, context: RunContext) -> list[py_trees.behaviour.Behaviour]:
    """Steps become their operation's tree; a group, a GroupRetry around their sequence."""
    built: list[py_trees.behaviour.Behaviour] = []
    for item in items:
        if isinstance(item, GroupSpec):
            sequence = py_trees.composites.Sequence(name=f"{item.id}: steps", memory=True,
                                                    children=build_items(item.items, context))
            built.append(GroupRetry(f"{item.id} (redo from the first step, up to {item.max_attempts}x)",
                                    sequence, item, context))
        else:
            built.append(build_node(item.template.tree, item, context))
    return built


def build_tree(task: TaskSpec, context: RunContext) -> py_trees.behaviour.Behaviour:
    return py_trees.composites.Sequence(name=task.name, memory=True,
                                        children=build_items(task.items or task.steps, context))


def task_structure(task: TaskSpec) -> list[dict]:
    """The tree a task builds, as ``structure`` lists it, without a world: nodes only read the
    world and the camera when they tick."""
    nodes, _ = structure(build_tree(task, RunContext(world=None, eye=None)))  # type: ignore[arg-type]
    return nodes


def preorder(root: py_trees.behaviour.Behaviour) -> list[py_trees.behaviour.Behaviour]:
    """The root, then each child's subtree in order (py_trees' iterate() is post-order)."""
    ordered = [root]
    for child in root.children:
        ordered.extend(preorder(child))
    return ordered


def structure(root: py_trees.behaviour.Behaviour) -> tuple[list[dict], dict]:
    """The tree as a list of nodes with stable ids (n0 the root, then depth first), and the map
    from py_trees' ids to them. Each node has its ports (what it is given, as text; none for
    py_trees' own composites)."""
    ordered = preorder(root)
    ids = {behaviour.id: f"n{index}" for index, behaviour in enumerate(ordered)}
    nodes = [{"id": ids[behaviour.id], "name": behaviour.name, "type": type(behaviour).__name__,
              "parent": ids[behaviour.parent.id] if behaviour.parent is not None else None,
              "ports": dict(getattr(behaviour, "ports", {}))}
             for behaviour in ordered]
    return nodes, ids
