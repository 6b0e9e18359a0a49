"""The JSON Schemas: generated from the loader's definitions, committed up to date, accepting
every shipped file and refusing what the loader refuses; every shipped file points at its own."""

import json
from pathlib import Path

import jsonschema
import pytest
import yaml

from executive.loader import Keys
from executive.schema import _object, schema_texts
from trees import SCHEMAS_DIRECTORY

ROOT = Path(__file__).resolve().parents[2]
TREES = ROOT / "trees"
# Each kind of shipped file: its schema and where the files are.
SHIPPED = {"task": ("task", TREES / "tasks"), "op": ("op", TREES / "ops"), "op base": ("op", TREES / "ops" / "bases"),
           "subtree": ("subtree", TREES / "subtrees")}


def validator(kind: str) -> jsonschema.Draft7Validator:
    schema = json.loads((SCHEMAS_DIRECTORY / f"{kind}.schema.json").read_text(encoding="utf-8"))
    jsonschema.Draft7Validator.check_schema(schema)
    return jsonschema.Draft7Validator(schema)


def test_committed_schemas_are_what_the_loader_generates():
    for name, text in schema_texts().items():
        assert (SCHEMAS_DIRECTORY / name).read_text(encoding="utf-8") == text, \
            f"{name} is stale: run python -m executive.schema"


@pytest.mark.parametrize("kind", SHIPPED)
def test_every_shipped_file_names_its_schema_and_passes_it(kind):
    schema, folder = SHIPPED[kind]
    check = validator(schema)
    paths = sorted(folder.glob("*.yaml"))
    assert paths
    for path in paths:
        first_line = path.read_text(encoding="utf-8").splitlines()[0]
        relative = Path(*[".."] * len(folder.relative_to(TREES).parts), "schemas", f"{schema}.schema.json")
        assert first_line == f"# yaml-language-server: $schema={relative}", path
        assert list(check.iter_errors(yaml.safe_load(path.read_text(encoding="utf-8")))) == [], path


def test_the_task_schema_refuses_a_mistyped_key_and_an_unknown_operation():
    """Skills and regions are the scene file's, so the schema only suggests them (examples);
    keys and operations it knows."""
    task = yaml.safe_load((ROOT / "trees" / "tasks" / "lid_on_pan.yaml").read_text(encoding="utf-8"))
    check = validator("task")
    task["steps"][0]["skil"] = task["steps"][0].pop("skill")
    assert any("skil" in error.message for error in check.iter_errors(task))
    task["steps"][0]["skill"] = task["steps"][0].pop("skil")
    assert not list(check.iter_errors(task))
    task["steps"][0]["op"] = "juggle"
    assert any("juggle" in error.message for error in check.iter_errors(task))


def test_a_key_the_loader_has_but_the_schema_lacks_fails_generation():
    with pytest.raises(KeyError, match="no schema for"):
        _object(Keys(("a", "b")), {"a": {}})
