"""Specs → a py_trees tree, through the registry of node types (executive.registry).

The task's root is a Sequence of its items; each step is a PolicyLoop (its template's rule)
around the template's attempt, with the step's bindings, skill, recovery and parameters; a
condition is its operation's check alone; a group is a GroupRetry around a Sequence, a fallback
a Selector, a parallel a Parallel, a subtree call a Sequence of the subtree's items. Sequences
and fallbacks have memory: a child that has finished is not ticked again. The result is a
plain py_trees tree, so py_trees.display draws it.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import py_trees

from executive.behaviours import AccompanyCheck, Condition, HierarchyCheck, Look, RecoveryAction, SkillAction
from executive.context import RunContext
from executive.decorators import GroupRetry, PolicyLoop
from executive.registry import NODE_TYPES
from executive.specs import (
    ConditionSpec,
    FallbackSpec,
    GroupSpec,
    Item,
    ParallelSpec,
    StepSpec,
    SubtreeSpec,
    TaskSpec,
    TreeNodeSpec,
)


def _sequence(spec, step, context, children):
    return py_trees.composites.Sequence(name=f"{step.id}: attempt", memory=True, children=children)


def _check(spec, step, context, children):
    if step.template.check.kind == "accompany":
        a, b = (step.bindings[role] for role in step.template.check.pair)
        return AccompanyCheck(f"{step.id}: {b} moves with {a}?", step, context)
    a, b = (step.bindings[role] for role in step.template.check.pair)
    return HierarchyCheck(f"{step.id}: {a} {step.template.check.expect.value} {b}?", step, context)


BUILDERS: dict[str, Callable] = {
    "sequence": _sequence,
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


def build_item(item: Item, context: RunContext) -> py_trees.behaviour.Behaviour:
    if isinstance(item, StepSpec):
        label = f"{item.id} (Op.{item.template.number} {item.template.name}, {item.template.algorithm})"
        return PolicyLoop(label, build_node(item.template.tree, item, context), item, context)
    if isinstance(item, ConditionSpec):
        a, b = (item.bindings[role] for role in item.template.check.pair)
        expect = item.template.check.expect
        assert expect is not None, "the loader lets only hierarchy checks stand alone"
        return Condition(f"{item.id}: {a} {expect.value} {b} now?", item, context)
    children = build_items(item.items, context)
    if isinstance(item, GroupSpec):
        sequence = py_trees.composites.Sequence(name=f"{item.id}: steps", memory=True, children=children)
        return GroupRetry(f"{item.id} (redo from the first step, up to {item.max_attempts}x)", sequence, item, context)
    if isinstance(item, FallbackSpec):
        return py_trees.composites.Selector(name=f"{item.id} (the first that succeeds)", memory=True,
                                            children=children)
    if isinstance(item, ParallelSpec):
        policy = (py_trees.common.ParallelPolicy.SuccessOnAll() if item.policy == "all"
                  else py_trees.common.ParallelPolicy.SuccessOnOne())
        return py_trees.composites.Parallel(name=f"{item.id} (together, success on {item.policy})", policy=policy,
                                            children=children)
    assert isinstance(item, SubtreeSpec)
    return py_trees.composites.Sequence(name=f"{item.id} (subtree {Path(item.file).stem})", memory=True,
                                        children=children)


def build_items(items, context: RunContext) -> list[py_trees.behaviour.Behaviour]:
    return [build_item(item, context) for item in items]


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
    from py_trees' ids to them. Each node has its ports (what it is given, as text, and the
    blackboard keys it reads and writes, as ``{STEP_ID/key}``; none for py_trees' own
    composites) and ``outputs``, the ports it writes."""
    ordered = preorder(root)
    ids = {behaviour.id: f"n{index}" for index, behaviour in enumerate(ordered)}
    nodes = [{"id": ids[behaviour.id], "name": behaviour.name, "type": type(behaviour).__name__,
              "parent": ids[behaviour.parent.id] if behaviour.parent is not None else None,
              "ports": _ports(behaviour), "outputs": sorted(getattr(behaviour, "board_outputs", {}))}
             for behaviour in ordered]
    return nodes, ids


def _ports(behaviour: py_trees.behaviour.Behaviour) -> dict[str, str]:
    """Our nodes' own ports; a Parallel's policy as BT.CPP's Parallel takes it (−1: all)."""
    if isinstance(behaviour, py_trees.composites.Parallel):
        one = isinstance(behaviour.policy, py_trees.common.ParallelPolicy.SuccessOnOne)
        return {"success_count": "1" if one else "-1", "failure_count": "1"}
    return {**getattr(behaviour, "ports", {}), **getattr(behaviour, "board_inputs", {}),
            **getattr(behaviour, "board_outputs", {})}
