"""Frozen specs of operation templates and tasks, as loaded from YAML (executive.loader).

Every spec keeps the Source it came from, so later errors can still point at the file.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from executive.policy import PolicyRule
from perception.hierarchy import Relation
from skills.scene import SceneSpec

OP_FORMAT = "contact-executive/op/2"
TASK_FORMAT = "contact-executive/task/1"
SUBTREE_FORMAT = "contact-executive/subtree/1"


@dataclass(frozen=True)
class Source:
    path: str
    line: int
    column: int

    def __str__(self) -> str:
        return f"{self.path}:{self.line}:{self.column}"


@dataclass(frozen=True)
class ParamSpec:
    """A policy parameter of an operation: default, bounds, meaning. ``vector``: Θ may be a list."""

    name: str
    default: Any
    minimum: float | None
    maximum: float | None
    integer: bool
    vector: bool
    description: str


@dataclass(frozen=True)
class CheckSpec:
    """What the camera must show after the operation.

    kind: ``hierarchy`` (the pair's relation) or ``accompany`` (B's region moved with A's).
    pair: the two roles, in order (relation of the first to the second).
    expect: the relation wanted (hierarchy only).
    goal: ``aligned`` — S = expect with |δ| < δ0 (Alg. 1's first branch, Alg. 2);
          ``apart`` — S = independent with |δ| > δ0 (Alg. 1's second branch).
    """

    kind: str
    pair: tuple[str, str]
    expect: Relation | None
    goal: str
    source: Source


@dataclass(frozen=True)
class TreeNodeSpec:
    """One node of an operation's tree: a registered node type, its arguments, its children."""

    kind: str
    args: dict[str, Any]
    children: tuple[TreeNodeSpec, ...]
    source: Source


@dataclass(frozen=True)
class OpTemplate:
    """An operation: its number and name, the contact change it makes, its roles, what the camera
    checks, the policy loop's rule and parameters, and ``tree``, the attempt the loop repeats."""

    number: int
    name: str
    summary: str
    change: str
    roles: tuple[str, ...]
    policy: PolicyRule
    check: CheckSpec
    params: dict[str, ParamSpec]
    tree: TreeNodeSpec
    source: Source

    @property
    def algorithm(self) -> str:
        return self.policy.name


@dataclass(frozen=True)
class DeltaSpec:
    """How δ is measured: on the plane z = plane_z_m [m, world], its ``components`` (of x, y)
    feeding Θ's update in that order; goal_offset_m: g, B's wanted offset from A [m]."""

    plane_z_m: float = 0.0
    components: tuple[str, ...] = ()
    goal_offset_m: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class StepSpec:
    """An operation instance in a task: a template with roles bound to scene regions.
    theta_from: the id of an earlier step whose learnt Θ (and ε) this one starts from, instead
    of its own Θ0 (``theta0: {from: ID}``; that step's Θ0 if it never ran). theta_bounds: the
    (low, high) every entry of Θ must stay in, from the skill's contract (None: not known)."""

    id: str
    template: OpTemplate
    bindings: dict[str, str]
    skill: str
    recovery: str | None
    params: dict[str, Any]
    delta: DeltaSpec
    source: Source
    theta_from: str | None = None
    theta_bounds: tuple[float, float] | None = None


@dataclass(frozen=True)
class ConditionSpec:
    """``check:`` — an operation's check on its own, as a condition: SUCCESS when the camera
    shows the operation's goal now, FAILURE otherwise (cannot tell included). No skill, no Θ;
    params holds delta0_m."""

    id: str
    template: OpTemplate
    bindings: dict[str, str]
    params: dict[str, Any]
    delta: DeltaSpec
    source: Source


@dataclass(frozen=True)
class FallbackSpec:
    """``fallback:`` — its items in order until one succeeds (py_trees' Selector, with memory)."""

    id: str
    items: tuple[Item, ...]
    source: Source


@dataclass(frozen=True)
class ParallelSpec:
    """``parallel:`` — its items ticked together (two arms at once); succeeds when all succeed
    (``policy: all``) or when one does (``one``, the others then stopped). Its items use
    different hands."""

    id: str
    policy: str
    items: tuple[Item, ...]
    source: Source


@dataclass(frozen=True)
class SubtreeSpec:
    """``subtree:`` — the steps of a subtree file (executive.loader), ports bound and ids
    prefixed with this call's id (``id/step``), run in sequence."""

    id: str
    file: str
    ports: dict[str, str | float]
    items: tuple[Item, ...]
    source: Source


@dataclass(frozen=True)
class GroupSpec:
    """Steps redone together, from the first, when one of them fails: the paper's "restart from
    Op.5" when the egg falls while lifted. max_attempts bounds the restarts."""

    id: str
    max_attempts: int
    items: tuple[Item, ...]
    source: Source


Item = StepSpec | ConditionSpec | GroupSpec | FallbackSpec | ParallelSpec | SubtreeSpec
COMPOSITES = (GroupSpec, FallbackSpec, ParallelSpec, SubtreeSpec)  # the items that hold items


def all_items(items: tuple[Item, ...] | list[Item]) -> list[Item]:
    """Every item, depth first in file order, composites before what they hold."""
    found: list[Item] = []
    for item in items:
        found.append(item)
        if isinstance(item, COMPOSITES):
            found.extend(all_items(item.items))
    return found


@dataclass(frozen=True)
class TaskSpec:
    """steps: every operation instance in order (composites flattened); conditions: every
    ``check:`` item; items: the task as written — steps, conditions and composites — which is
    what the tree is built from."""

    name: str
    scene: str
    perception: str
    success_truth: str
    max_ticks: int
    steps: tuple[StepSpec, ...]
    source: Source
    includes: tuple[str, ...] = field(default=())
    items: tuple[Item, ...] = field(default=())
    conditions: tuple[ConditionSpec, ...] = field(default=())
    scene_spec: SceneSpec | None = field(default=None, compare=False, repr=False)  # the scene file, read
