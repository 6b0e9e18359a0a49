"""JSON Schemas (draft 7) for task and operation-template files, so editors complete keys and
values (yaml-language-server reads the ``# yaml-language-server: $schema=…`` line at the top of a
file).

Generated from the loader's own definitions — its key tables (executive.loader ``*_KEYS``), its
choices and ranges, the node registry, the operation templates on disk and the shipped scenes — so the
schema cannot say what the loader would refuse. ``python -m executive.schema`` rewrites
trees/schemas/; a test fails when the committed files are stale. The loader stays the judge: a
schema cannot express everything it checks (Θ's size against δ's components, ε_min ≤ ε0).
"""

from __future__ import annotations

import json
import sys

from executive import loader
from executive.loader import Keys
from executive.policy import policy_rules
from executive.registry import NODE_TYPES
from executive.specs import OP_FORMAT, SUBTREE_FORMAT, TASK_FORMAT, ParamSpec
from executive.templates import (
    CHECK_KEYS,
    CHECK_KINDS,
    GOALS,
    MAX_OP_NUMBER,
    OP_KEYS,
    PARAM_SPEC_KEYS,
    load_op_templates,
)
from perception.hierarchy import Relation
from trees import SCHEMAS_DIRECTORY, shipped_scenes

DRAFT = "http://json-schema.org/draft-07/schema#"


def _object(keys: Keys, properties: dict[str, dict], description: str = "") -> dict:
    """An object whose properties are exactly the loader's keys (a key without a schema here
    raises, so a key added to the loader cannot be forgotten in the schema)."""
    missing = [key for key in keys.required + keys.optional if key not in properties]
    extra = [key for key in properties if key not in keys.required + keys.optional]
    if missing or extra:
        raise KeyError(f"schema and loader disagree: no schema for {missing}, not in the loader: {extra}")
    schema = {"type": "object", "properties": {key: properties[key] for key in keys.required + keys.optional},
              "additionalProperties": False}
    if keys.required:
        schema["required"] = list(keys.required)
    if description:
        schema["description"] = description
    return schema


def _enum(values, description: str) -> dict:
    return {"enum": sorted(values), "description": description}


def _name(examples, description: str) -> dict:
    """A name the scene defines: any string; the shipped scenes' names as examples."""
    return {"type": "string", "examples": sorted(examples), "description": description}


def _range(low, high, integer: bool = False, description: str = "") -> dict:
    return {"type": "integer" if integer else "number", "minimum": low, "maximum": high,
            "description": description}


def task_schema(templates=None) -> dict:
    templates = templates if templates is not None else load_op_templates()
    scenes = [loader.SceneReader(loader.DEFAULT_WORLD).scene_file(path) for path in shipped_scenes().values()]
    regions = sorted({region for scene in scenes for region in scene.regions})
    skills = sorted({skill for scene in scenes for skill in scene.skill_names})
    roles = sorted({role for template in templates.values() for role in template.roles})
    param_specs: dict[str, ParamSpec] = {}
    for template in sorted(templates.values(), key=lambda t: t.number):
        for name, spec in template.params.items():
            param_specs.setdefault(name, spec)
    params: dict[str, dict] = {}
    for name, spec in param_specs.items():
        number: dict[str, object] = {"type": "integer" if spec.integer else "number"}
        if spec.minimum is not None:
            number["minimum"] = spec.minimum
        if spec.maximum is not None:
            number["maximum"] = spec.maximum
        params[name] = ({"oneOf": [number, {"type": "array", "items": number, "minItems": 1}]} if spec.vector
                        else number) | {"description": spec.description}
    theta_from = _object(loader.THETA_FROM_KEYS, {"from": {"type": "string", "description": "an earlier step's id"}},
                         "start from the Θ that step learnt")
    theta0: dict = params["theta0"]
    params["theta0"] = {"oneOf": [*theta0["oneOf"], theta_from], "description": theta0["description"]}
    delta = _object(loader.DELTA_KEYS, {
        "plane_z_m": _range(*loader.PLANE_Z_RANGE_M, description="the plane δ is measured on, z [m, world]"),
        "components": {"type": "array", "items": {"enum": list(loader.DELTA_COMPONENTS)}, "uniqueItems": True,
                       "description": "which components of δ feed Θ's update, in order"},
        "goal_offset_m": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2,
                          "description": "g: B's wanted offset from A [m] (x, y)"}},
        "how δ is measured")
    bind = {"type": "object", "properties": {role: _name(regions, f"the scene's region bound to role {role}")
                                             for role in roles},
            "additionalProperties": False, "description": "the scene's regions bound to the roles"}
    step = _object(loader.STEP_KEYS, {
        "op": _enum(templates, "the operation template (executive ops lists them)"),
        "id": {"type": "string", "description": "the step's id (default: the operation's name)"},
        "bind": bind,
        "skill": _name(skills, "the scene's skill that performs the operation"),
        "recovery": _name(skills, "the scene's skill run before every retry"),
        "params": {"type": "object", "properties": params, "additionalProperties": False,
                   "description": "the policy's parameters (defaults and bounds in the template)"},
        "delta": {"$ref": "#/definitions/delta"}},
        "an operation instance")
    check = _object(loader.CONDITION_KEYS, {
        "op": _enum(templates, "the operation whose check this is"),
        "id": {"type": "string", "description": "the condition's id (default: <operation>_check)"},
        "bind": bind,
        "params": {"type": "object", "properties": {"delta0_m": params["delta0_m"]}, "additionalProperties": False},
        "delta": {"$ref": "#/definitions/delta"}},
        "the operation's check alone: succeeds when the camera shows its goal")
    composite_properties = {
        "group": {"id": {"type": "string"},
                  "max_attempts": _range(*loader.GROUP_ATTEMPTS_RANGE, integer=True,
                                         description="times the group may be redone from its first step"),
                  "steps": {"$ref": "#/definitions/steps"}},
        "fallback": {"id": {"type": "string"}, "steps": {"$ref": "#/definitions/steps"}},
        "parallel": {"id": {"type": "string"}, "steps": {"$ref": "#/definitions/steps"},
                     "policy": _enum(loader.PARALLEL_POLICIES, "all: succeed when every item has; one: when one has")}}
    composite_summaries = {"group": "steps redone together when one fails",
                           "fallback": "its items in order until one succeeds",
                           "parallel": "its items at once, each on its own hand"}
    items = [{"$ref": "#/definitions/step"}]
    for kind in ("group", "fallback", "parallel"):
        items.append(_item(kind, _object(loader.COMPOSITE_KEYS[kind], composite_properties[kind],
                                         composite_summaries[kind])))
    items += [_item("check", check), _item("subtree", _object(loader.SUBTREE_CALL_KEYS, {
        "file": {"type": "string", "description": "a subtree file, relative to this one, or a shipped subtree's name"},
        "id": {"type": "string", "description": "prefixed to every id inside: ID.step"},
        "ports": {"type": "object", "additionalProperties": {"type": ["string", "number"]},
                  "description": "a value (a name or a number) for each of the subtree's ports ($name inside it)"},
        "params": {"type": "object", "additionalProperties": {"$ref": "#/definitions/params"},
                   "description": "params over those of the subtree's steps, by their id in the file"}},
        "a subtree file's steps, ports bound, ids prefixed")),
        _item("include", {"type": "string", "description": "a task file, relative to this one"})]
    definitions = {"steps": {"type": "array", "minItems": 1, "items": {"oneOf": items}}, "step": step,
                   "delta": delta, "params": step["properties"]["params"]}
    return {
        "$schema": DRAFT, "$id": "contact-executive/task.schema.json", "title": "contact-executive task",
        **_object(loader.TASK_KEYS, {
            "format": {"const": TASK_FORMAT},
            "task": {"type": "string", "description": "the task's name"},
            "scene": _name(shipped_scenes(), "the scene file, relative to the task, or a shipped scene's name"),
            "success": _name({t for scene in scenes for t in scene.truths},
                             "the scene's ground-truth predicate that judges the run (never read by the tree)"),
            "perception": _enum(loader.PERCEPTION_MODES, "regions tracked from frames, or rendered alone"),
            "max_ticks": _range(*loader.MAX_TICKS_RANGE, integer=True, description="ticks before the run stops"),
            "steps": {"$ref": "#/definitions/steps"}}),
        "definitions": definitions,
    }


def _item(key: str, body: dict) -> dict:
    """A steps-list item written as ``{key: body}``."""
    return {"type": "object", "required": [key], "additionalProperties": False, "properties": {key: body}}


def subtree_schema(templates=None) -> dict:
    task = task_schema(templates)
    return {
        "$schema": DRAFT, "$id": "contact-executive/subtree.schema.json", "title": "contact-executive subtree",
        **_object(loader.SUBTREE_KEYS, {
            "format": {"const": SUBTREE_FORMAT},
            "subtree": {"type": "string", "description": "the subtree's name"},
            "summary": {"type": "string"},
            "ports": {"type": "object", "additionalProperties": {"type": "string"},
                      "description": "what a call binds, each with its meaning; $name in the steps"},
            "steps": {"$ref": "#/definitions/steps"}}),
        "definitions": _with_ports(task["definitions"]),
    }


PORT = {"type": "string", "pattern": "^[$]", "description": "a port of the subtree, bound by its call"}


def _with_ports(schema):
    """The schema with a ``$port`` allowed wherever a number or a choice is (names are any
    string already)."""
    if isinstance(schema, list):
        return [_with_ports(part) for part in schema]
    if not isinstance(schema, dict):
        return schema
    rewritten = {key: _with_ports(value) for key, value in schema.items()}
    if rewritten.get("type") in ("number", "integer") or "enum" in rewritten:
        return {"anyOf": [rewritten, PORT]}
    return rewritten


def op_schema() -> dict:
    rules = policy_rules()
    all_params = sorted({name for rule in rules.values() for name in rule.all_params})
    node_properties: dict[str, dict] = {}
    node = {"type": "object", "minProperties": 1, "maxProperties": 1, "properties": node_properties,
            "additionalProperties": False}
    for name, node_type in NODE_TYPES.items():
        if node_type.children == "many":
            body = {"type": "array", "items": {"$ref": "#/definitions/node"}, "minItems": 1}
        else:
            ports: dict[str, dict] = {port: {} for port in node_type.ports}
            if node_type.children == "one":
                ports["child"] = {"$ref": "#/definitions/node"}
            body = {"type": ["object", "null"], "properties": ports, "additionalProperties": False}
            if node_type.children == "one":
                body["required"] = ["child"]
        node_properties[name] = body | {"description": node_type.summary}
    # A template that extends another may change one field of a parameter: none is required here.
    param_keys = Keys((), PARAM_SPEC_KEYS.required + PARAM_SPEC_KEYS.optional)
    param_spec = _object(param_keys, {
        "default": {"oneOf": [{"type": "number"}, {"type": "array", "items": {"type": "number"}}]},
        "description": {"type": "string"}, "min": {"type": "number"}, "max": {"type": "number"},
        "integer": {"type": "boolean"}, "vector": {"type": "boolean", "description": "Θ may be a list"}})
    # A template gives every key, with what it extends; a base (trees/ops/bases/) only some.
    keys = Keys(("format",), OP_KEYS.required[1:] + ("extends",))
    return {
        "$schema": DRAFT, "$id": "contact-executive/op.schema.json", "title": "contact-executive operation template",
        **_object(keys, {
            "format": {"const": OP_FORMAT},
            "extends": {"type": "string", "description": "a template file (relative to this one) this one changes"},
            "op": _range(1, MAX_OP_NUMBER, integer=True, description="the operation's number"),
            "name": {"type": "string"}, "summary": {"type": "string"}, "change": {"type": "string"},
            "roles": {"type": "array", "items": {"type": "string"}, "minItems": 1},
            "check": _object(CHECK_KEYS, {
                "kind": _enum(CHECK_KINDS, "what the camera checks"),
                "pair": {"type": "array", "items": {"type": "string"}, "minItems": 2, "maxItems": 2},
                "goal": _enum(GOALS, "aligned: S = expect, |δ| < δ0; apart: independent, |δ| > δ0"),
                "expect": _enum([r.value for r in Relation], "the relation wanted (hierarchy checks)")}),
            "algorithm": _enum(rules, "the policy loop around the attempt: "
                               + "; ".join(rule.summary for rule in rules.values())),
            "parameters": {"type": "object", "additionalProperties": False,
                           "properties": {name: {"$ref": "#/definitions/param"} for name in all_params}},
            "attempt": {"$ref": "#/definitions/node"}}),
        "definitions": {"node": node, "param": param_spec},
    }


SCHEMAS = {"task.schema.json": task_schema, "op.schema.json": op_schema, "subtree.schema.json": subtree_schema}


def schema_texts() -> dict[str, str]:
    return {name: json.dumps(build(), indent=2, ensure_ascii=False) + "\n" for name, build in SCHEMAS.items()}


def main() -> int:
    SCHEMAS_DIRECTORY.mkdir(parents=True, exist_ok=True)
    for name, text in schema_texts().items():
        (SCHEMAS_DIRECTORY / name).write_text(text, encoding="utf-8")
        print(SCHEMAS_DIRECTORY / name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
