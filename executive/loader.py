"""YAML → specs: operation templates (trees/ops/*.yaml) and tasks (trees/tasks/*.yaml).

No Python in YAML and no eval: files hold names, numbers and lists only. Everything wrong
raises TaskFileError at the offending line and column, naming the valid choices.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from executive.errors import ErrorCollector, TaskFileError, choices_hint
from executive.registry import ALGORITHM_PARAMS, NODE_TYPES
from executive.scene_file import load_scene
from executive.specs import (
    OP_FORMAT,
    TASK_FORMAT,
    CheckSpec,
    DeltaSpec,
    GroupSpec,
    OpTemplate,
    ParamSpec,
    Source,
    StepSpec,
    TaskSpec,
    TreeNodeSpec,
)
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
from perception.hierarchy import Relation
from skills.library import all_skills
from skills.scene import SceneSpec
from trees import OPS_DIRECTORY, shipped_scenes, shipped_tasks

PERCEPTION_MODES = ("tracked", "oracle")  # the first is the default
CHECK_KINDS = ("hierarchy", "accompany")
GOALS = ("aligned", "apart")
DELTA_COMPONENTS = ("x", "y")
MAX_INCLUDE_DEPTH = 16
MAX_TICKS_RANGE = (1, 10_000_000)
GROUP_ATTEMPTS_RANGE = (1, 50)
PLANE_Z_RANGE_M = (-1.0, 2.0)
OP_NUMBERS = (1, 8)

OP_KEYS = Keys(("format", "op", "name", "summary", "change", "roles", "check", "algorithm", "parameters", "tree"))
CHECK_KEYS = Keys(("kind", "pair", "goal"), ("expect",))
PARAM_SPEC_KEYS = Keys(("default", "description"), ("min", "max", "integer", "vector"))
TASK_KEYS = Keys(("format", "task", "scene", "success", "steps"), ("perception", "max_ticks"))
GROUP_KEYS = Keys(("id", "steps"), ("max_attempts",))
STEP_KEYS = Keys(("op", "bind", "skill"), ("id", "recovery", "params", "delta"))
DELTA_KEYS = Keys((), ("plane_z_m", "components", "goal_offset_m"))


# --- operation templates -------------------------------------------------------------------

def load_op_template(path: str | Path) -> OpTemplate:
    node = load_located(path)
    root = _mapping(node, "an operation template", OP_KEYS)
    _format(root, OP_FORMAT)
    number = _number(root["op"], "op", *OP_NUMBERS, integer=True)
    algorithm = _choice(root["algorithm"], "algorithm", tuple(ALGORITHM_PARAMS))
    wanted = "alg2" if number in (7, 8) else "alg1"
    if algorithm != wanted:
        raise root["algorithm"].error(f"Op.{number} uses {wanted} (Alg. 1 for Op.1-6, Alg. 2 for Op.7-8)")
    roles_node = root["roles"]
    if not isinstance(roles_node.value, list) or not roles_node.value:
        raise roles_node.error("roles must be a non-empty list of names")
    roles = tuple(_string(role, "a role") for role in roles_node.value)
    check = _check(root["check"], roles)
    params = {name: _param_spec(name, value) for name, value in
              _mapping(root["parameters"], "parameters", (), tuple(ALGORITHM_PARAMS[algorithm])).items()}
    for name in ALGORITHM_PARAMS[algorithm]:
        if name not in params:
            raise root["parameters"].error(f"{algorithm} needs parameter {name!r}")
    return OpTemplate(number=int(number), name=_string(root["name"], "name"),
                      summary=_string(root["summary"], "summary"), change=_string(root["change"], "change"),
                      roles=roles, algorithm=algorithm, check=check, params=params,
                      tree=_tree(root["tree"]), source=_source(node))


def _check(node: Located, roles: tuple[str, ...]) -> CheckSpec:
    fields = _mapping(node, "check", CHECK_KEYS)
    kind = _choice(fields["kind"], "check kind", CHECK_KINDS)
    pair_node = fields["pair"]
    if not isinstance(pair_node.value, list) or len(pair_node.value) != 2:
        raise pair_node.error("pair must be a list of two roles, e.g. [A, B]")
    first, second = (_choice(role, "role", roles) for role in pair_node.value)
    pair = (first, second)
    expect = None
    if kind == "hierarchy":
        if "expect" not in fields:
            raise node.error("a hierarchy check needs 'expect'")
        expect = Relation(_choice(fields["expect"], "relation", [r.value for r in Relation]))
    return CheckSpec(kind=kind, pair=pair, expect=expect, goal=_choice(fields["goal"], "goal", GOALS),
                     source=_source(node))


def _param_spec(name: str, node: Located) -> ParamSpec:
    fields = _mapping(node, f"parameter {name!r}", PARAM_SPEC_KEYS)
    integer = bool(fields["integer"].value) if "integer" in fields else False
    vector = bool(fields["vector"].value) if "vector" in fields else False
    minimum = _number(fields["min"], f"{name}.min") if "min" in fields else None
    maximum = _number(fields["max"], f"{name}.max") if "max" in fields else None
    spec = ParamSpec(name, None, minimum, maximum, integer, vector, _string(fields["description"], "description"))
    default = _param_value(spec, fields["default"])
    return ParamSpec(name, default, minimum, maximum, integer, vector, spec.description)


def _param_value(spec: ParamSpec, node: Located) -> Any:
    if spec.vector and isinstance(node.value, list):
        if not node.value:
            raise node.error(f"{spec.name} must not be an empty list")
        return tuple(_number(item, spec.name, spec.minimum, spec.maximum) for item in node.value)
    return _number(node, spec.name, spec.minimum, spec.maximum, spec.integer)


def _tree(node: Located) -> TreeNodeSpec:
    if not isinstance(node.value, dict) or len(node.value) != 1:
        raise node.error(f"a tree node is a mapping with one node type{choices_hint('', NODE_TYPES)}")
    (kind, body), = node.value.items()
    if kind not in NODE_TYPES:
        raise node.key_error(kind, f"unknown node type {kind!r}{choices_hint(kind, NODE_TYPES)}")
    node_type = NODE_TYPES[kind]
    if node_type.children == "many":
        if not isinstance(body.value, list) or not body.value:
            raise body.error(f"{kind} takes a non-empty list of child nodes")
        return TreeNodeSpec(kind, {}, tuple(_tree(child) for child in body.value), _source(node))
    fields = body.value if isinstance(body.value, dict) else None
    if fields is None and body.value is not None:
        raise body.error(f"{kind} takes a mapping, got {_kind(body.value)}")
    fields = fields or {}
    allowed = node_type.ports + (("child",) if node_type.children == "one" else ())
    for key in fields:
        if key not in allowed:
            raise body.key_error(key, f"{kind} has no port {key!r}{choices_hint(key, allowed)}")
    children: tuple[TreeNodeSpec, ...] = ()
    if node_type.children == "one":
        if "child" not in fields:
            raise body.error(f"{kind} needs a 'child' node")
        children = (_tree(fields["child"]),)
    args = {key: value.value for key, value in fields.items() if key != "child"}
    return TreeNodeSpec(kind, args, children, _source(node))


def load_op_templates(directory: Path = OPS_DIRECTORY) -> dict[str, OpTemplate]:
    """Every template in the directory, by name; the eight operations must all be there once."""
    templates: dict[str, OpTemplate] = {}
    for path in sorted(directory.glob("*.yaml")):
        template = load_op_template(path)
        if template.name in templates:
            raise TaskFileError(str(path), 1, 1, f"operation name {template.name!r} is taken by "
                                                 f"{templates[template.name].source.path}")
        templates[template.name] = template
    return templates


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
    includes: list[str] = []
    items: list[StepSpec | GroupSpec] = []
    success: str | None = None
    if scene is not None:  # steps bind the scene's regions and skills
        success = errors.attempt(_choice, root["success"], "success (ground truth)", scene.truths)
        items = errors.attempt(_items, root["steps"], path, scene, templates, stack, includes, errors, scenes) or []
    if scene is not None and not stack:  # the whole task, includes spliced in
        _check_held(_flatten(items), scene, errors)
    seen: dict[str, Source] = {}
    for item in _all_items(items):
        if item.id in seen:
            errors.attempt(_raise, TaskFileError(item.source.path, item.source.line, item.source.column,
                                                 f"step id {item.id!r} is already used at {seen[item.id]}"))
        seen.setdefault(item.id, item.source)
    errors.raise_any()
    # raise_any raised if any part failed: each of these is set.
    assert name is not None and scene is not None and scene_name is not None and perception is not None \
        and success is not None and max_ticks is not None
    return TaskSpec(name=name, scene=scene_name, scene_spec=scene, perception=perception, success_truth=success,
                    max_ticks=int(max_ticks), steps=tuple(_flatten(items)), source=_source(node),
                    includes=tuple(includes), items=tuple(items))


def _raise(error: TaskFileError) -> None:
    raise error


def _items(node: Located, path: Path, scene: SceneSpec, templates, stack: tuple[Path, ...],
           includes: list[str], errors: ErrorCollector, scenes: SceneReader) -> list[StepSpec | GroupSpec]:
    """A list of steps, groups and includes (spliced in); a step in error is reported and left out."""
    if not isinstance(node.value, list) or not node.value:
        raise node.error("steps must be a non-empty list")
    items: list[StepSpec | GroupSpec] = []
    for item in node.value:
        if isinstance(item.value, dict) and "include" in item.value:
            included = errors.attempt(_include, item, path, scene, templates, stack + (path.resolve(),), scenes)
            if included is not None:
                items.extend(included.items)
                includes.append(included.source.path)
        elif isinstance(item.value, dict) and "group" in item.value:
            group = errors.attempt(_group, item, path, scene, templates, stack, includes, errors, scenes)
            if group is not None:
                items.append(group)
        else:
            step = errors.attempt(_step, item, templates, scene)
            if step is not None:
                items.append(step)
    return items


def _group(item: Located, path: Path, scene: SceneSpec, templates, stack: tuple[Path, ...],
           includes: list[str], errors: ErrorCollector, scenes: SceneReader) -> GroupSpec:
    group = _mapping(_mapping(item, "a group item", ("group",))["group"], "a group", GROUP_KEYS)
    attempts = _number(group["max_attempts"], "max_attempts", *GROUP_ATTEMPTS_RANGE, integer=True) \
        if "max_attempts" in group else 1
    return GroupSpec(id=_string(group["id"], "id"), max_attempts=int(attempts),
                     items=tuple(_items(group["steps"], path, scene, templates, stack, includes, errors,
                                        scenes)),
                     source=_source(item))


def _all_items(items) -> list:
    found = []
    for item in items:
        found.append(item)
        if isinstance(item, GroupSpec):
            found.extend(_all_items(item.items))
    return found


def _flatten(items) -> list[StepSpec]:
    return [item for item in _all_items(items) if isinstance(item, StepSpec)]


def _include(item: Located, path: Path, scene: SceneSpec, templates, stack: tuple[Path, ...],
             scenes: SceneReader) -> TaskSpec:
    fields = _mapping(item, "an include", ("include",))
    target = (path.parent / _string(fields["include"], "include")).resolve()
    if target in stack:
        chain = " -> ".join(p.name for p in stack + (target,))
        raise fields["include"].error(f"include cycle: {chain}")
    if len(stack) >= MAX_INCLUDE_DEPTH:
        raise fields["include"].error(f"includes nest deeper than {MAX_INCLUDE_DEPTH}")
    if not target.exists():
        raise fields["include"].error(f"no such file: {target}")
    included = _load_task(target, templates, stack, scenes)
    assert included.scene_spec is not None
    if included.scene_spec is not scene:
        raise fields["include"].error(f"{target.name} is for scene {included.scene!r} ({included.scene_spec.path}), "
                                      f"this task for {scene.name!r} ({scene.path})")
    return included


def _step(node: Located, templates: dict[str, OpTemplate], scene: SceneSpec) -> StepSpec:
    fields = _mapping(node, "a step", STEP_KEYS)
    template = templates[_choice(fields["op"], "operation", templates)]
    bind_node = fields["bind"]
    bindings = {role: _choice(value, f"region for role {role}", scene.regions)
                for role, value in _mapping(bind_node, "bind", template.roles).items()}
    skill = _choice(fields["skill"], "skill", scene.skill_names)
    recovery = _choice(fields["recovery"], "recovery skill", scene.skill_names) if "recovery" in fields else None
    delta = _delta(fields["delta"]) if "delta" in fields else DeltaSpec()
    params = {name: spec.default for name, spec in template.params.items()}
    if "params" in fields:
        for name, value in _mapping(fields["params"], "params", (), tuple(template.params)).items():
            params[name] = _param_value(template.params[name], value)
    _check_theta(params["theta0"], delta, template.algorithm, fields.get("params", node))
    _check_contract(scene, template, fields, skill, recovery, params["theta0"], node)
    for lower, upper in (("epsilon_min", "epsilon0"),):
        if lower in params and params[lower] > params[upper]:
            raise fields.get("params", node).error(f"{lower} = {params[lower]} exceeds {upper} = {params[upper]}")
    step_id = _string(fields["id"], "id") if "id" in fields else template.name
    return StepSpec(id=step_id, template=template, bindings=bindings, skill=skill, recovery=recovery,
                    params=params, delta=delta, source=_source(node))


def _check_contract(scene: SceneSpec, template: OpTemplate, fields: dict[str, Located], skill: str,
                    recovery: str | None,
                    theta0: Any, node: Located) -> None:
    """The step against its skill's contract (skills.contract): Θ's size and bounds, role A bound
    to what the skill moves, and a recovery that recovers this skill."""
    contract = scene.contracts.get(skill)
    if contract is not None:
        where = fields.get("params", node)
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


def _check_theta(theta0: Any, delta: DeltaSpec, algorithm: str, node: Located) -> None:
    """Alg. 1: one Θ entry per δ component (or one, δ unused); Alg. 2: one more, first, for ε."""
    size = len(theta0) if isinstance(theta0, tuple) else 1
    extra = 1 if algorithm == "alg2" else 0
    wanted = max(len(delta.components), 1 - extra) + extra
    if size != wanted:
        raise node.error(f"theta0 has {size} value(s); with delta.components {list(delta.components)} "
                         f"{algorithm} needs {wanted}")
