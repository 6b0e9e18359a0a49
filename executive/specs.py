"""Frozen specs of operation templates and tasks, as loaded from YAML (executive.loader).

Every spec keeps the Source it came from, so later errors can still point at the file.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from perception.hierarchy import Relation
from skills.scene import SceneSpec

OP_FORMAT = "contact-executive/op/1"
TASK_FORMAT = "contact-executive/task/1"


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
    number: int
    name: str
    summary: str
    change: str
    roles: tuple[str, ...]
    algorithm: str
    check: CheckSpec
    params: dict[str, ParamSpec]
    tree: TreeNodeSpec
    source: Source


@dataclass(frozen=True)
class DeltaSpec:
    """How δ is measured: on the plane z = plane_z_m [m, world], its ``components`` (of x, y)
    feeding Θ's update in that order; goal_offset_m: g, B's wanted offset from A [m]."""

    plane_z_m: float = 0.0
    components: tuple[str, ...] = ()
    goal_offset_m: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class StepSpec:
    """An operation instance in a task: a template with roles bound to scene regions."""

    id: str
    template: OpTemplate
    bindings: dict[str, str]
    skill: str
    recovery: str | None
    params: dict[str, Any]
    delta: DeltaSpec
    source: Source


@dataclass(frozen=True)
class GroupSpec:
    """Steps redone together, from the first, when one of them fails: the paper's "restart from
    Op.5" when the egg falls while lifted. max_attempts bounds the restarts."""

    id: str
    max_attempts: int
    items: tuple[StepSpec | GroupSpec, ...]
    source: Source


@dataclass(frozen=True)
class TaskSpec:
    """steps: every operation instance in order (groups flattened); items: the same as written,
    steps and groups, which is what the tree is built from."""

    name: str
    scene: str
    perception: str
    success_truth: str
    max_ticks: int
    steps: tuple[StepSpec, ...]
    source: Source
    includes: tuple[str, ...] = field(default=())
    items: tuple[StepSpec | GroupSpec, ...] = field(default=())
    scene_spec: SceneSpec | None = field(default=None, compare=False, repr=False)  # the scene file, read
