"""YAML → specs: tasks (trees/tasks/*.yaml) and the subtree files they call, against the
operation templates (executive.templates) and their scene file (executive.scene_file).

No Python in YAML and no eval: files hold names, numbers and lists only. Everything wrong
raises TaskFileError at the offending line and column, naming the valid choices.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from executive.errors import ErrorCollector, TaskFileError, choices_hint
from executive.policy import PolicyRule
from executive.scene_file import load_scene
from executive.specs import (
    OP_FORMAT,
    SUBTREE_FORMAT,
    TASK_FORMAT,
    ConditionSpec,
    DeltaSpec,
    FallbackSpec,
    GroupSpec,
    Item,
    OpTemplate,
    ParallelSpec,
    Source,
    StepSpec,
    SubtreeSpec,
    TaskSpec,
    all_items,
)
from executive.templates import load_op_template, load_op_templates, param_value
from executive.worlds import DEFAULT_WORLD, load_world
from executive.yaml_fields import Keys
from executive.yaml_fields import check_format as _format
from executive.yaml_fields import choice as _choice
from executive.yaml_fields import kind_of as _kind
from executive.yaml_fields import mapping as _mapping
from executive.yaml_fields import number as _number
from executive.yaml_fields import source_of as _source
from executive.yaml_fields import string as _string
from executive.yaml_source import Located, load_located
from skills.library import all_skills
from skills.scene import SceneSpec
from trees import shipped_scenes, shipped_subtrees, shipped_tasks

PERCEPTION_MODES = ("tracked", "oracle")  # the first is the default
DELTA_COMPONENTS = ("x", "y")
MAX_INCLUDE_DEPTH = 16
MAX_TICKS_RANGE = (1, 10_000_000)
GROUP_ATTEMPTS_RANGE = (1, 50)
PLANE_Z_RANGE_M = (-1.0, 2.0)

TASK_KEYS = Keys(("format", "task", "scene", "success", "steps"), ("perception", "max_ticks"))
STEP_KEYS = Keys(("op", "bind", "skill"), ("id", "recovery", "params", "delta"))
CONDITION_KEYS = Keys(("op", "bind"), ("id", "params", "delta"))
COMPOSITE_KEYS = {"group": Keys(("id", "steps"), ("max_attempts",)),
                  "fallback": Keys(("id", "steps")),
                  "parallel": Keys(("id", "steps"), ("policy",))}
SUBTREE_CALL_KEYS = Keys(("file", "id"), ("ports", "params"))
SUBTREE_KEYS = Keys(("format", "subtree", "steps"), ("summary", "ports"))
# What an item of a steps list is, by its one key (else a step); the order is how it is found.
ITEM_KINDS = ("include", "subtree", "group", "fallback", "parallel", "check")
ITEM_ID = re.compile(r"[A-Za-z0-9_-]+")
PARALLEL_POLICIES = ("all", "one")  # the first is the default
THETA_FROM_KEYS = Keys(("from",))
DELTA_KEYS = Keys((), ("plane_z_m", "components", "goal_offset_m"))


# --- tasks ---------------------------------------------------------------------------------

def find_task(argument: str | Path) -> Path:
    """A task file named on the command line: a path to a file, or the name of a shipped task
    (``serve_egg``, ``lid_on_pan.yaml``), found wherever the package is installed."""
    path = Path(argument)
    if path.exists():
        return path
    shipped = shipped_tasks()
    name = path.name.removesuffix(".yaml").removesuffix(".yml")
    if len(path.parts) == 1 and name in shipped:
        return shipped[name]
    raise TaskFileError(str(path), 1, 1, f"no such file, nor a shipped task{choices_hint(name, shipped)}")


def load_task(path: str | Path, templates: dict[str, OpTemplate] | None = None, world: str = DEFAULT_WORLD) -> TaskSpec:
    """The task in a file (or a shipped task by name, see find_task), with its scene file read
    against the named world backend's parts."""
    templates = templates if templates is not None else load_op_templates()
    return _load_task(find_task(path), templates, stack=(), scenes=SceneReader(world))


class SceneReader:
    """Reads each scene file a task (and what it includes) names once, against one backend's parts."""

    def __init__(self, world: str) -> None:
        self.world = world
        self._read: dict[Path, SceneSpec] = {}

    def scene(self, node: Located, task_path: Path) -> SceneSpec:
        """``scene:`` — a shipped scene's name, or a scene file relative to the task file."""
        value = _string(node, "scene")
        target = _scene_path(value, task_path.parent)
        if target is None:
            raise node.error(f"no scene file {value!r} beside the task, nor a shipped scene"
                             f"{choices_hint(value, shipped_scenes())}")
        return self.scene_file(target)

    def scene_file(self, path: Path) -> SceneSpec:
        path = path.resolve()
        if path not in self._read:
            self._read[path] = load_scene(path, load_world(self.world).part_kinds(), all_skills())
        return self._read[path]


def read_scene(argument: str | Path, world: str = DEFAULT_WORLD) -> SceneSpec:
    """A scene file, or a shipped scene by name (a name that is neither says the shipped ones)."""
    path = _scene_path(str(argument), Path.cwd())
    if path is None:
        raise TaskFileError(str(argument), 1, 1, f"no such scene file, nor a shipped scene"
                                                 f"{choices_hint(str(argument), shipped_scenes())}")
    return SceneReader(world).scene_file(path)


def _scene_path(value: str, folder: Path) -> Path | None:
    """A scene file relative to ``folder``, else the shipped scene of that name, else None."""
    target = folder / value
    if target.is_file():
        return target
    return shipped_scenes().get(value)


@dataclass
class _Reading:
    """What reading one task (and the files it includes or calls) shares."""

    templates: dict[str, OpTemplate]
    scene: SceneSpec
    scenes: SceneReader
    errors: ErrorCollector
    includes: list[str]
    steps: dict[str, StepSpec]  # read so far, by id: what ``theta0: {from: ID}`` may name


def _load_task(path: Path, templates: dict[str, OpTemplate], stack: tuple[Path, ...], scenes: SceneReader) -> TaskSpec:
    """Reports every error it can in one pass (up to MAX_ERRORS_PER_FILE): each top-level value
    and each step is checked on its own, so one mistake does not hide the next."""
    node = load_located(path)
    root = _mapping(node, "a task", TASK_KEYS)
    errors = ErrorCollector()
    errors.attempt(_format, root, TASK_FORMAT)
    name = errors.attempt(_string, root["task"], "task")
    scene = errors.attempt(scenes.scene, root["scene"], path)
    scene_name = scene.name if scene is not None else None
    perception: str | None = PERCEPTION_MODES[0]
    if "perception" in root:
        perception = errors.attempt(_choice, root["perception"], "perception", PERCEPTION_MODES)
    max_ticks: float | None = 60_000
    if "max_ticks" in root:
        max_ticks = errors.attempt(_number, root["max_ticks"], "max_ticks", *MAX_TICKS_RANGE, True)
    reading = None
    items: list[Item] = []
    success: str | None = None
    if scene is not None:  # steps bind the scene's regions and skills
        reading = _Reading(templates, scene, scenes, errors, [], {})
        success = errors.attempt(_choice, root["success"], "success (ground truth)", scene.truths)
        items = errors.attempt(_items, root["steps"], path, stack, reading, "") or []
    if scene is not None and not stack:  # the whole task, includes and subtrees spliced in
        _check_ids(items, errors)
        _check_held(_flatten(items), scene, errors)
    errors.raise_any()
    # raise_any raised if any part failed: each of these is set.
    assert name is not None and scene is not None and scene_name is not None and perception is not None \
        and success is not None and max_ticks is not None and reading is not None
    return TaskSpec(name=name, scene=scene_name, scene_spec=scene, perception=perception, success_truth=success,
                    max_ticks=int(max_ticks), steps=tuple(_flatten(items)), source=_source(node),
                    includes=tuple(reading.includes), items=tuple(items),
                    conditions=tuple(item for item in all_items(items) if isinstance(item, ConditionSpec)))


def _raise(error: TaskFileError) -> None:
    raise error


def _item_id(node: Located) -> str:
    """An id: letters, digits, _ and - (a subtree call's items get ``call/`` before theirs)."""
    value = _string(node, "id")
    if not ITEM_ID.fullmatch(value):
        raise node.error(f"id {value!r} may hold only letters, digits, _ and -")
    return value


def _items(node: Located, path: Path, stack: tuple[Path, ...], reading: _Reading, prefix: str) -> list[Item]:
    """A list of steps, conditions, composites and includes (spliced in); an item in error is
    reported and left out. ``prefix`` goes before every id (a subtree call's ``id/``)."""
    if not isinstance(node.value, list) or not node.value:
        raise node.error("steps must be a non-empty list")
    items: list[Item] = []
    errors = reading.errors
    for item in node.value:
        kind = next((key for key in ITEM_KINDS if isinstance(item.value, dict) and key in item.value), None)
        if kind == "include":
            included = errors.attempt(_include, item, path, stack + (path.resolve(),), reading)
            if included is not None:
                items.extend(included.items)
                reading.includes.append(included.source.path)
        elif kind == "subtree":
            call = errors.attempt(_subtree, item, path, stack + (path.resolve(),), reading, prefix)
            if call is not None:
                items.append(call)
        elif kind in ("group", "fallback", "parallel"):
            composite = errors.attempt(_composite, kind, item, path, stack, reading, prefix)
            if composite is not None:
                items.append(composite)
        elif kind == "check":
            condition = errors.attempt(_condition, item, reading, prefix)
            if condition is not None:
                items.append(condition)
        else:
            step = errors.attempt(_step, item, reading, prefix)
            if step is not None:
                items.append(step)
    return items


def _composite(kind: str, item: Located, path: Path, stack: tuple[Path, ...], reading: _Reading,
               prefix: str) -> GroupSpec | FallbackSpec | ParallelSpec:
    """``group:`` (redo from the first step), ``fallback:`` (the first that succeeds) or
    ``parallel:`` (all at once, each child on its own hand)."""
    fields = _mapping(_mapping(item, f"a {kind} item", (kind,))[kind], f"a {kind}", COMPOSITE_KEYS[kind])
    item_id = prefix + _item_id(fields["id"])
    attempts = _number(fields["max_attempts"], "max_attempts", *GROUP_ATTEMPTS_RANGE, integer=True) \
        if "max_attempts" in fields else 1
    policy = _choice(fields["policy"], "parallel policy", PARALLEL_POLICIES) if "policy" in fields \
        else PARALLEL_POLICIES[0]
    children = tuple(_items(fields["steps"], path, stack, reading, prefix))
    if kind == "group":
        return GroupSpec(id=item_id, max_attempts=int(attempts), items=children, source=_source(item))
    if kind == "fallback":
        return FallbackSpec(id=item_id, items=children, source=_source(item))
    _check_hands_apart(children, reading.scene, fields["steps"])
    return ParallelSpec(id=item_id, policy=policy, items=children, source=_source(item))


def _hands(item: Item, scene: SceneSpec) -> set[str]:
    """The hands an item's skills (and recoveries) move, as their contracts say."""
    skills = [name for step in _flatten([item]) for name in (step.skill, step.recovery) if name]
    return {hand for name in skills if name in scene.contracts for hand in scene.contracts[name].hands}


def _check_hands_apart(children: tuple[Item, ...], scene: SceneSpec, node: Located) -> None:
    """A parallel's children move different hands: one hand cannot follow two skills at once."""
    taken: dict[str, str] = {}
    for child in children:
        for hand in sorted(_hands(child, scene)):
            if hand in taken:
                raise node.error(f"{child.id!r} and {taken[hand]!r} both move the {hand} hand; the items of a "
                                 f"parallel each need their own hand")
            taken[hand] = child.id


def _condition(item: Located, reading: _Reading, prefix: str) -> ConditionSpec:
    """``check: {op, bind, id?, params: {delta0_m}?, delta?}`` — the operation's check alone."""
    fields = _mapping(_mapping(item, "a check item", ("check",))["check"], "a check", CONDITION_KEYS)
    template = reading.templates[_choice(fields["op"], "operation", reading.templates)]
    if template.check.kind != "hierarchy":
        raise fields["op"].error(f"{template.name}'s check ({template.check.kind}) compares the camera's looks "
                                 f"before and after its skill; only a hierarchy check stands alone")
    bindings = {role: _choice(value, f"region for role {role}", reading.scene.regions)
                for role, value in _mapping(fields["bind"], "bind", template.roles).items()}
    params = {"delta0_m": template.params["delta0_m"].default}
    if "params" in fields:
        for name, value in _mapping(fields["params"], "params", (), ("delta0_m",)).items():
            params[name] = param_value(template.params[name], value)
    delta = _delta(fields["delta"]) if "delta" in fields else DeltaSpec()
    condition_id = prefix + (_item_id(fields["id"]) if "id" in fields else f"{template.name}_check")
    return ConditionSpec(id=condition_id, template=template, bindings=bindings, params=params, delta=delta,
                         source=_source(item))


def _flatten(items) -> list[StepSpec]:
    return [item for item in all_items(items) if isinstance(item, StepSpec)]


def _include(item: Located, path: Path, stack: tuple[Path, ...], reading: _Reading) -> TaskSpec:
    fields = _mapping(item, "an include", ("include",))
    target = (path.parent / _string(fields["include"], "include")).resolve()
    _check_nesting(fields["include"], target, stack)
    if not target.exists():
        raise fields["include"].error(f"no such file: {target}")
    included = _load_task(target, reading.templates, stack, reading.scenes)
    assert included.scene_spec is not None
    scene = reading.scene
    if included.scene_spec is not scene:
        raise fields["include"].error(f"{target.name} is for scene {included.scene!r} ({included.scene_spec.path}), "
                                      f"this task for {scene.name!r} ({scene.path})")
    return included


def _check_nesting(node: Located, target: Path, stack: tuple[Path, ...]) -> None:
    if target in stack:
        chain = " -> ".join(p.name for p in stack + (target,))
        raise node.error(f"include cycle: {chain}")
    if len(stack) >= MAX_INCLUDE_DEPTH:
        raise node.error(f"includes and subtrees nest deeper than {MAX_INCLUDE_DEPTH}")


# --- subtrees ------------------------------------------------------------------------------

def find_subtree(value: str, folder: Path) -> Path | None:
    """A subtree file relative to ``folder``, else the shipped subtree of that name, else None."""
    target = folder / value
    if target.is_file():
        return target
    return shipped_subtrees().get(value.removesuffix(".yaml"))


def _subtree(item: Located, path: Path, stack: tuple[Path, ...], reading: _Reading, prefix: str) -> SubtreeSpec:
    """``subtree: {file, id, ports?, params?}`` — a subtree file's steps with its ports bound
    ($name in the file becomes the port's value), every id prefixed ``id/``, and each inner
    step's params overridden by ``params: {STEP_ID: {...}}``."""
    fields = _mapping(_mapping(item, "a subtree item", ("subtree",))["subtree"], "a subtree call", SUBTREE_CALL_KEYS)
    name = _string(fields["file"], "file")
    target = find_subtree(name, path.parent)
    if target is None:
        raise fields["file"].error(f"no subtree file {name!r} beside the task, nor a shipped subtree"
                                   f"{choices_hint(name, shipped_subtrees())}")
    target = target.resolve()
    _check_nesting(fields["file"], target, stack)
    root, declared = _read_subtree_file(target)
    given = _mapping(fields["ports"], "ports", tuple(declared), ()) if "ports" in fields else {}
    if declared and "ports" not in fields:
        raise item.error(f"subtree {target.name} needs ports: {', '.join(declared)}")
    ports = {port: _port_value(value, port) for port, value in given.items()}
    call_id = _item_id(fields["id"])
    steps = _bind_ports(root["steps"], ports, fields["id"])
    if "params" in fields:
        param_names = tuple(sorted({name for template in reading.templates.values() for name in template.params}))
        steps = _override_params(steps, _mapping(fields["params"], "params", (), _inner_ids(steps)), param_names)
    items = tuple(_items(steps, target, stack, reading, f"{prefix}{call_id}/"))
    return SubtreeSpec(id=prefix + call_id, file=str(target), ports=ports, items=items, source=_source(item))


def _port_value(node: Located, port: str) -> str | float:
    """A port's value: a name or a number."""
    if isinstance(node.value, bool) or not isinstance(node.value, (str, int, float)):
        raise node.error(f"port {port!r} must be a name or a number, got {_kind(node.value)}")
    return node.value


def _read_subtree_file(path: str | Path) -> tuple[dict[str, Located], dict[str, Located]]:
    """A subtree file's top-level fields, format checked, and its ports (name → description)."""
    root = _mapping(load_located(path), "a subtree file", SUBTREE_KEYS)
    _format(root, SUBTREE_FORMAT)
    declared = _mapping(root["ports"], "ports", (), tuple(root["ports"].value)) if "ports" in root else {}
    for port, description in declared.items():
        _string(description, f"port {port!r}'s description")
    return root, declared


def check_subtree_file(path: str | Path) -> tuple[str, tuple[str, ...]]:
    """A subtree file on its own: its format, its ports, and that every ``$name`` in its steps
    is one of them. Its regions, skills and parameters are checked where a task calls it (they
    are the calling scene's). Returns (its name, its ports)."""
    root, declared = _read_subtree_file(path)
    _bind_ports(root["steps"], {port: port for port in declared}, root["subtree"])
    return _string(root["subtree"], "subtree"), tuple(declared)


def describe_file(path: str | Path, templates: dict[str, OpTemplate]) -> str:
    """What ``executive validate`` says of a file it finds sound, by the file's ``format``: a
    task (loaded whole, with its scene), an operation template, or a subtree file (as far as it
    stands alone); raises TaskFileError otherwise."""
    path = find_task(path)
    node = load_located(path)
    written = node.value.get("format") if isinstance(node.value, dict) else None
    kind = written.value if written is not None else None
    if kind == OP_FORMAT:
        template = load_op_template(path)
        return f"operation Op.{template.number} {template.name} ({template.algorithm})"
    if kind == SUBTREE_FORMAT:
        name, ports = check_subtree_file(path)
        return (f"subtree {name}: ports {', '.join(ports) or 'none'}; its regions and skills are checked "
                f"where a task calls it")
    task = load_task(path, templates)
    return f"{task.name}: {len(task.steps)} steps in scene {task.scene}"


def _bind_ports(node: Located, ports: dict[str, str | float], call: Located) -> Located:
    """The subtree's steps with every scalar ``$port`` replaced by the port's value (kept at its
    place in the subtree file, so later errors point there)."""
    value = node.value
    if isinstance(value, str) and value.startswith("$"):
        port = value[1:]
        if port not in ports:
            raise node.error(f"no port {port!r} in this subtree{choices_hint(port, ports)} (called at {_source(call)})")
        return replace(node, value=ports[port])
    if isinstance(value, dict):
        return replace(node, value={key: _bind_ports(child, ports, call) for key, child in value.items()})
    if isinstance(value, list):
        return replace(node, value=[_bind_ports(child, ports, call) for child in value])
    return node


def _inner_ids(steps: Located) -> tuple[str, ...]:
    """The ids a subtree file's steps and composites give themselves (at any depth)."""
    found: list[str] = []

    def visit(items: Located) -> None:
        for item in items.value if isinstance(items.value, list) else ():
            if not isinstance(item.value, dict):
                continue
            body = next((item.value[key] for key in ITEM_KINDS if key in item.value), item)
            if isinstance(body.value, dict):
                if "id" in body.value and isinstance(body.value["id"].value, str):
                    found.append(body.value["id"].value)
                elif "op" in body.value and isinstance(body.value["op"].value, str):
                    found.append(body.value["op"].value)
                if "steps" in body.value:
                    visit(body.value["steps"])
    visit(steps)
    return tuple(found)


def _override_params(steps: Located, overrides: dict[str, Located], param_names: tuple[str, ...]) -> Located:
    """The steps with ``overrides[STEP_ID]``'s keys (of ``param_names``) merged over that step's
    params."""
    def visit(node: Located) -> Located:
        if isinstance(node.value, list):
            return replace(node, value=[visit(child) for child in node.value])
        if not isinstance(node.value, dict):
            return node
        value = {key: visit(child) if key in ITEM_KINDS or key == "steps" else child
                 for key, child in node.value.items()}
        own_id = value.get("id", value.get("op"))
        if own_id is not None and own_id.value in overrides and "op" in value:
            extra = _mapping(overrides[own_id.value], f"params for {own_id.value!r}", (), param_names)
            base = value["params"].value if "params" in value else {}
            where = value.get("params", overrides[own_id.value])
            value["params"] = replace(where, value={**base, **extra})
        return replace(node, value=value)
    return visit(steps)


# --- the task as a whole -------------------------------------------------------------------

def _check_ids(items: list[Item], errors: ErrorCollector) -> None:
    seen: dict[str, Source] = {}
    for item in all_items(items):
        if item.id in seen:
            errors.attempt(_raise, TaskFileError(item.source.path, item.source.line, item.source.column,
                                                 f"step id {item.id!r} is already used at {seen[item.id]}"))
        seen.setdefault(item.id, item.source)


def _step(node: Located, reading: _Reading, prefix: str) -> StepSpec:
    fields = _mapping(node, "a step", STEP_KEYS)
    scene, templates = reading.scene, reading.templates
    template = templates[_choice(fields["op"], "operation", templates)]
    bind_node = fields["bind"]
    bindings = {role: _choice(value, f"region for role {role}", scene.regions)
                for role, value in _mapping(bind_node, "bind", template.roles).items()}
    skill = _choice(fields["skill"], "skill", scene.skill_names)
    recovery = _choice(fields["recovery"], "recovery skill", scene.skill_names) if "recovery" in fields else None
    delta = _delta(fields["delta"]) if "delta" in fields else DeltaSpec()
    params = {name: spec.default for name, spec in template.params.items()}
    theta_from = None
    where = fields.get("params", node)
    if "params" in fields:
        for name, value in _mapping(fields["params"], "params", (), tuple(template.params)).items():
            if name == "theta0" and isinstance(value.value, dict):
                source = _theta_source(value, reading, template)
                theta_from, where = source.id, value
                params[name] = source.params["theta0"]
            else:
                params[name] = param_value(template.params[name], value)
    _check_theta(params["theta0"], delta, template.policy, where)
    _check_contract(scene, template, fields, skill, recovery, params["theta0"], where)
    for lower, upper in (("epsilon_min", "epsilon0"),):
        if lower in params and params[lower] > params[upper]:
            raise fields.get("params", node).error(f"{lower} = {params[lower]} exceeds {upper} = {params[upper]}")
    step_id = prefix + (_item_id(fields["id"]) if "id" in fields else template.name)
    contract = scene.contracts.get(skill)
    bounds = None if contract is None or contract.theta is None else (contract.theta.low, contract.theta.high)
    step = StepSpec(id=step_id, template=template, bindings=bindings, skill=skill, recovery=recovery,
                    params=params, delta=delta, source=_source(node), theta_from=theta_from,
                    theta_bounds=bounds)
    reading.steps.setdefault(step_id, step)
    return step


def _theta_source(node: Located, reading: _Reading, template: OpTemplate) -> StepSpec:
    """``theta0: {from: ID}`` — the earlier step (read before this one) whose learnt Θ this
    step starts from; it runs the same algorithm."""
    from_node = _mapping(node, "theta0 from a step", THETA_FROM_KEYS)["from"]
    source_id = _string(from_node, "from")
    source = reading.steps.get(source_id)
    if source is None:
        earlier = choices_hint(source_id, reading.steps) if reading.steps else " (no step comes before this one)"
        raise from_node.error(f"theta0 from {source_id!r}: no step before this one has that id{earlier}")
    if source.template.algorithm != template.algorithm:
        raise from_node.error(f"theta0 from {source_id!r}: that step runs {source.template.algorithm}, "
                              f"this one {template.algorithm}")
    return source


def _check_contract(scene: SceneSpec, template: OpTemplate, fields: dict[str, Located], skill: str,
                    recovery: str | None, theta0: Any, where: Located) -> None:
    """The step against its skill's contract (skills.contract): Θ's size and bounds (errors at
    ``where``), role A bound to what the skill moves, and a recovery that recovers this skill."""
    contract = scene.contracts.get(skill)
    if contract is not None:
        values = list(theta0) if isinstance(theta0, tuple) else [theta0]
        if contract.theta is None:
            raise fields["skill"].error(f"skill {skill!r} takes no Θ, so it cannot perform a step; it is a "
                                        f"recovery for {', '.join(contract.recovers) or 'no skill'}")
        if len(values) not in contract.theta.sizes:
            raise where.error(f"theta0 has {len(values)} value(s); skill {skill!r} takes "
                              f"{contract.theta.describe()} (set params.theta0, and delta.components for "
                              f"the δ that corrects it)")
        for value in values:
            if not contract.theta.low <= value <= contract.theta.high:
                raise where.error(f"theta0 value {value:g} is out of skill {skill!r}'s bounds: "
                                  f"{contract.theta.describe()}")
        mover_role = template.roles[0]
        region = fields["bind"].value[mover_role].value
        moved = scene.regions[region][0]
        if moved != contract.moves:
            raise fields["bind"].error(f"role {mover_role} of {template.name} is what the skill moves, and "
                                       f"{skill!r} moves the {contract.moves}; {mover_role} is bound to {region!r} "
                                       f"(the {moved}): swap the roles?")
    if recovery is not None and (recovering := scene.contracts.get(recovery)) is not None \
            and skill not in recovering.recovers:
        raise fields["recovery"].error(f"{recovery!r} is a recovery for {', '.join(recovering.recovers) or 'no skill'}"
                                       f", not for {skill!r}")


def _check_held(steps: list[StepSpec], scene: SceneSpec, errors: ErrorCollector) -> None:
    """What each step's skill needs in hand against what the hands hold by then, from the
    scene's start through the steps before it, in order."""
    held = set(scene.held_at_start)
    for step in steps:
        contract = scene.contracts.get(step.skill)
        if contract is None:
            continue
        if contract.held_before and contract.held_before not in held:
            errors.attempt(_raise, TaskFileError(
                step.source.path, step.source.line, step.source.column,
                f"skill {step.skill!r} needs the {contract.held_before} in hand; by this step the hands hold "
                f"{', '.join(sorted(held)) or 'nothing'}"))
        if contract.held_after == contract.moves:
            held.add(contract.moves)
        else:
            held.discard(contract.moves)


def _delta(node: Located) -> DeltaSpec:
    fields = _mapping(node, "delta", DELTA_KEYS)
    components: tuple[str, ...] = ()
    if "components" in fields:
        if not isinstance(fields["components"].value, list):
            raise fields["components"].error("components must be a list, e.g. [x] or [x, y]")
        components = tuple(_choice(item, "delta component", DELTA_COMPONENTS)
                           for item in fields["components"].value)
        if len(set(components)) != len(components):
            raise fields["components"].error("components must not repeat")
    goal = (0.0, 0.0)
    if "goal_offset_m" in fields:
        items = fields["goal_offset_m"].value
        if not isinstance(items, list) or len(items) != 2:
            raise fields["goal_offset_m"].error("goal_offset_m must be a list of two numbers [x, y]")
        goal = (float(_number(items[0], "goal_offset_m")), float(_number(items[1], "goal_offset_m")))
    plane = float(_number(fields["plane_z_m"], "plane_z_m", *PLANE_Z_RANGE_M)) if "plane_z_m" in fields else 0.0
    return DeltaSpec(plane_z_m=plane, components=components, goal_offset_m=goal)


def _check_theta(theta0: Any, delta: DeltaSpec, policy: PolicyRule, node: Located) -> None:
    """One Θ entry per δ component (or one, δ unused), after the rule's own (Alg. 2: one, for ε)."""
    size = len(theta0) if isinstance(theta0, tuple) else 1
    extra = policy.extra_theta
    wanted = max(len(delta.components), 1 - extra) + extra
    if size != wanted:
        raise node.error(f"theta0 has {size} value(s); with delta.components {list(delta.components)} "
                         f"{policy.name} needs {wanted}")
