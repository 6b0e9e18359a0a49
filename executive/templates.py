"""YAML → specs: operation templates (trees/ops/*.yaml, format executive.specs.OP_FORMAT).

A template names its policy loop (``algorithm``, an executive.policy rule) and the ``attempt``
the loop repeats, from the registry's node types; what templates share comes from the files
they ``extend`` (trees/ops/bases/). Everything wrong raises TaskFileError at the offending line
and column, naming the valid choices.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

from executive.errors import TaskFileError, choices_hint
from executive.policy import policy_rules
from executive.registry import NODE_TYPES
from executive.specs import OP_FORMAT, CheckSpec, OpTemplate, ParamSpec, TreeNodeSpec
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
from trees import OPS_DIRECTORY

CHECK_KINDS = ("hierarchy", "accompany")
GOALS = ("aligned", "apart")
MAX_OP_NUMBER = 99
MAX_EXTENDS_DEPTH = 16
OP_KEYS = Keys(("format", "op", "name", "summary", "change", "roles", "check", "algorithm", "parameters", "attempt"))
CHECK_KEYS = Keys(("kind", "pair", "goal"), ("expect",))
PARAM_SPEC_KEYS = Keys(("default", "description"), ("min", "max", "integer", "vector"))


def load_op_template(path: str | Path) -> OpTemplate:
    """An operation template, with what it extends merged in under it (executive.specs.OP_FORMAT):
    its policy rule (``algorithm``) supplies the loop around its ``attempt``, so the two cannot
    disagree, and says which parameters the template must give."""
    node = _extended(Path(path), ())
    root = _mapping(node, "an operation template", OP_KEYS)
    number = _number(root["op"], "op", 1, MAX_OP_NUMBER, integer=True)
    rules = policy_rules()
    rule = rules[_choice(root["algorithm"], "algorithm", rules)]
    roles_node = root["roles"]
    if not isinstance(roles_node.value, list) or not roles_node.value:
        raise roles_node.error("roles must be a non-empty list of names")
    roles = tuple(_string(role, "a role") for role in roles_node.value)
    check = _check(root["check"], roles)
    params = {name: _param_spec(name, value) for name, value in
              _mapping(root["parameters"], "parameters", (), rule.all_params).items()}
    for name in rule.all_params:
        if name not in params:
            raise root["parameters"].error(f"{rule.name} needs parameter {name!r}")
    return OpTemplate(number=int(number), name=_string(root["name"], "name"),
                      summary=_string(root["summary"], "summary"), change=_string(root["change"], "change"),
                      roles=roles, policy=rule, check=check, params=params,
                      tree=_tree(root["attempt"]), source=_source(node))


def _extended(path: Path, stack: tuple[Path, ...]) -> Located:
    """The template file's mapping over the one it ``extends`` (a file relative to it, itself
    perhaps extending another): its keys replace the base's, except ``parameters``, merged per
    parameter and per field (``theta0: {default: -6.0}`` changes only the default)."""
    node = load_located(path)
    fields = _mapping(node, "an operation template", (), OP_KEYS.required + OP_KEYS.optional + ("extends",))
    if "format" not in fields:
        raise node.error(f"an operation template is missing 'format' (format: {OP_FORMAT})")
    if fields["format"].value == "contact-executive/op/1":
        raise fields["format"].error(f"op/1 templates wrapped their tree in the loop (tree: {{alg1: {{child: ...}}}}); "
                                     f"{OP_FORMAT} names the loop in 'algorithm' and gives the child as 'attempt'")
    _format(fields, OP_FORMAT)
    if "extends" not in fields:
        return node
    base_path = (path.parent / _string(fields["extends"], "extends")).resolve()
    if base_path in stack or len(stack) >= MAX_EXTENDS_DEPTH:
        raise fields["extends"].error(f"extends goes round or deeper than {MAX_EXTENDS_DEPTH}: "
                                      + " -> ".join(p.name for p in stack + (base_path,)))
    if not base_path.is_file():
        raise fields["extends"].error(f"no such file: {base_path}")
    base = _extended(base_path, stack + (path.resolve(),)).value
    merged = {**base, **{key: value for key, value in fields.items() if key != "extends"}}
    if "parameters" in fields and "parameters" in base:
        merged["parameters"] = replace(fields["parameters"], value=_merged_parameters(
            base["parameters"], fields["parameters"]))
    return replace(node, value=merged)


def _merged_parameters(base: Located, own: Located) -> dict[str, Located]:
    base_specs = _mapping(base, "parameters", (), tuple(base.value))
    merged = dict(base_specs)
    for name, spec in _mapping(own, "parameters", (), tuple(own.value)).items():
        if name in base_specs and isinstance(spec.value, dict) and isinstance(base_specs[name].value, dict):
            merged[name] = replace(spec, value={**base_specs[name].value, **spec.value})
        else:
            merged[name] = spec
    return merged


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
    default = param_value(spec, fields["default"])
    return ParamSpec(name, default, minimum, maximum, integer, vector, spec.description)


def param_value(spec: ParamSpec, node: Located) -> Any:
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
    """Every template in the directory (its bases, in folders under it, are not operations), by
    name: the operations are the files, each name and number used once."""
    templates: dict[str, OpTemplate] = {}
    numbers: dict[int, OpTemplate] = {}
    for path in sorted(directory.glob("*.yaml")):
        template = load_op_template(path)
        for taken, what in ((templates.get(template.name), f"name {template.name!r}"),
                            (numbers.get(template.number), f"number {template.number}")):
            if taken is not None:
                raise TaskFileError(str(path), 1, 1, f"operation {what} is taken by {taken.source.path}")
        templates[template.name] = numbers[template.number] = template
    return templates
