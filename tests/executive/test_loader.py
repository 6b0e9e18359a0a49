"""Every tree file loads and builds; every malformed file gets its line, column and a useful
message, naming the valid choices."""

from pathlib import Path

import py_trees
import pytest

from executive.builder import build_tree
from executive.context import RunContext
from executive.errors import TaskFileError
from executive.loader import load_task
from executive.specs import Source
from executive.templates import OPS_DIRECTORY, load_op_template, load_op_templates
from perception.hierarchy import Relation

TREES = Path(__file__).resolve().parents[2] / "trees"
# The shipped tasks, and the README's examples of a new user's tasks (docs/examples/new_user) and of
# where the method stops (docs/examples/limits).
EXAMPLES = TREES.parent / "docs" / "examples"
TASKS = sorted((TREES / "tasks").glob("*.yaml")) + sorted((EXAMPLES / "new_user").glob("*_on_*.yaml")) \
    + sorted((EXAMPLES / "new_user").glob("*_off_*.yaml")) + sorted((EXAMPLES / "limits").glob("*_on_*.yaml"))


def test_the_eight_operations_load_once_each():
    templates = load_op_templates()
    assert sorted(t.number for t in templates.values()) == list(range(1, 9))
    assert {t.algorithm for t in templates.values() if t.number >= 7} == {"alg2"}


@pytest.mark.parametrize("path", TASKS, ids=[p.stem for p in TASKS])
def test_every_task_loads_and_builds_a_py_trees_tree(path):
    py_trees.blackboard.Blackboard.clear()
    task = load_task(path)
    root = build_tree(task, RunContext(world=None, eye=None))
    drawing = py_trees.display.unicode_tree(root)
    for step in task.steps:
        assert step.id in drawing
    py_trees.blackboard.Blackboard.clear()


def test_each_step_carries_its_skills_bounds_on_theta():
    steps = {step.id: step for step in load_task(TREES / "tasks" / "serve_egg.yaml").steps}
    assert steps["scoop"].theta_bounds == (-0.15, 0.15)  # the scoop skill's contract
    assert steps["lift"].theta_bounds == (0.0, 0.2)


GOOD_STEP = """  - op: scoop
    bind: {A: spatula.blade, B: egg, C: pan}
    skill: scoop
"""
HEADER = "format: contact-executive/task/1\ntask: t\nscene: egg_spatula\nsuccess: egg_on_dish\nsteps:\n"

# (file text, line, column, a piece of the message)
MALFORMED = {
    "yaml_syntax": (HEADER + "  - op: [scoop\n", 7, 1, "flow sequence that starts at line 6, column 9"),
    "unknown_top_key": (HEADER.replace("steps:", "stepz: []\nsteps:") + GOOD_STEP, 5, 1, "unknown key 'stepz'"),
    "unknown_scene": (HEADER.replace("egg_spatula", "egg_spatla") + GOOD_STEP, 3, 8, "did you mean 'egg_spatula'"),
    "unknown_op": (HEADER + GOOD_STEP.replace("op: scoop", "op: scop"), 6, 9, "did you mean 'scoop'"),
    "unknown_skill": (HEADER + GOOD_STEP.replace("skill: scoop", "skill: scope"), 8, 12, "unknown skill 'scope'"),
    "unknown_region": (HEADER + GOOD_STEP.replace("B: egg", "B: eggs"), 7, 33, "did you mean 'egg'"),
    "unbound_role": (HEADER + GOOD_STEP.replace(", C: pan", ""), 7, 11, "bind is missing 'C'"),
    "extra_role": (HEADER + GOOD_STEP.replace("C: pan", "C: pan, D: dish"), 7, 46, "unknown key 'D'"),
    "unknown_param": (HEADER + GOOD_STEP + "    params: {theta: 0.1}\n", 9, 14, "did you mean 'theta0'"),
    "mistyped_param": (HEADER + GOOD_STEP + "    params: {max_attempts: many}\n", 9, 28, "must be a whole number"),
    "param_out_of_range": (HEADER + GOOD_STEP + "    params: {eta: -1}\n", 9, 19, "out of range [0.0, 10.0]"),
    "theta_size": (HEADER + GOOD_STEP + "    delta: {components: [x, y]}\n", 6, 5, "alg1 needs 2"),
    "bad_component": (HEADER + GOOD_STEP + "    delta: {components: [z]}\n", 9, 26, "unknown delta component 'z'"),
    "missing_steps": (HEADER.replace("steps:\n", ""), 1, 1, "missing 'steps'"),
    "wrong_format": (HEADER.replace("task/1", "task/9") + GOOD_STEP, 1, 9, "format must be"),
    "duplicate_key": (HEADER + GOOD_STEP.replace("skill: scoop", "skill: scoop\n    skill: lift"), 9, 5,
                      "duplicate key 'skill'"),
    "duplicate_step_id": (HEADER + GOOD_STEP + GOOD_STEP, 9, 5, "step id 'scoop' is already used"),
    "empty_steps": (HEADER.replace("steps:\n", "steps: []\n"), 5, 8, "non-empty list"),
    "steps_not_a_list": (HEADER.replace("steps:\n", "steps: 3\n"), 5, 8, "non-empty list"),
    "unknown_success": (HEADER.replace("egg_on_dish", "egg_on_plate") + GOOD_STEP, 4, 10, "egg_on_dish"),
    "empty_file": ("", 1, 1, "the file is empty"),
    "top_is_a_list": ("- 1\n", 1, 1, "a task must be a mapping"),
    "tab_indent": (HEADER + "\t- op: scoop\n", 6, 1, "YAML syntax"),
    "not_a_number": (HEADER + GOOD_STEP + "    params: {eta: .nan}\n", 9, 19, "must be a finite number"),
    "self_alias": (HEADER.replace("steps:\n", "steps: &loop [*loop]\n"), 1, 1, "alias refers to itself"),
    "group_without_steps": (HEADER + "  - group: {id: g}\n", 6, 12, "a group is missing 'steps'"),
    "group_bad_attempts": (HEADER + "  - group: {id: g, max_attempts: 0, steps: []}\n", 6, 34, "out of range [1, 50]"),
    "python_tag": (HEADER + "  - !!python/object:os.system {}\n", 6, 5, "tags and dates are not allowed"),
}


@pytest.mark.parametrize("name", sorted(MALFORMED))
def test_malformed_task_names_line_column_and_choices(tmp_path, name):
    text, line, column, message = MALFORMED[name]
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    with pytest.raises(TaskFileError) as caught:
        load_task(path)
    error = caught.value
    assert (error.line, error.column) == (line, column), str(error)
    assert message in error.message
    assert str(error).startswith(f"{path}:{line}:{column}: ")


def test_group_nests_its_steps_and_keeps_them_in_order(tmp_path):
    path = tmp_path / "grouped.yaml"
    path.write_text(HEADER + "  - group:\n      id: serve\n      max_attempts: 3\n      steps:\n"
                    + GOOD_STEP.replace("\n  ", "\n        ").replace("  - op", "        - op", 1)
                    + GOOD_STEP.replace("op: scoop", "op: lift").replace("skill: scoop", "skill: lift"))
    task = load_task(path)
    assert [step.id for step in task.steps] == ["scoop", "lift"]
    group = task.items[0]
    assert group.id == "serve" and group.max_attempts == 3 and [s.id for s in group.items] == ["scoop"]


def test_missing_task_file(tmp_path):
    with pytest.raises(TaskFileError, match="no such file"):
        load_task(tmp_path / "nope.yaml")


def test_include_cycle_is_reported_with_the_chain(tmp_path):
    (tmp_path / "a.yaml").write_text(HEADER + "  - include: b.yaml\n")
    (tmp_path / "b.yaml").write_text(HEADER + "  - include: a.yaml\n")
    with pytest.raises(TaskFileError, match="include cycle: a.yaml -> b.yaml -> a.yaml") as caught:
        load_task(tmp_path / "a.yaml")
    assert caught.value.path.endswith("b.yaml") and caught.value.line == 6


def test_include_splices_the_other_tasks_steps(tmp_path):
    (tmp_path / "scoop.yaml").write_text(HEADER + GOOD_STEP)
    (tmp_path / "main.yaml").write_text(HEADER + "  - include: scoop.yaml\n" +
                                        GOOD_STEP.replace("op: scoop", "op: lift")
                                        .replace("skill: scoop", "skill: lift"))
    task = load_task(tmp_path / "main.yaml")
    assert [step.id for step in task.steps] == ["scoop", "lift"]


def shipped_template_in(tmp_path: Path, name: str, old: str = "", new: str = "") -> Path:
    """A shipped template copied to tmp_path (extending the shipped bases), ``old`` replaced."""
    text = (OPS_DIRECTORY / name).read_text().replace("extends: bases/", f"extends: {OPS_DIRECTORY}/bases/")
    path = tmp_path / name
    path.write_text(text.replace(old, new))
    return path


def test_template_with_an_unknown_node_type_names_the_registry(tmp_path):
    path = shipped_template_in(tmp_path, "op4_lift.yaml", "- look: {}", "- verify: {}")
    with pytest.raises(TaskFileError, match="unknown node type 'verify'; valid: check, look, recovery, sequence"):
        load_op_template(path)


def test_a_template_gets_what_it_extends_changed_per_field():
    insert = load_op_templates()["insert"]
    assert insert.algorithm == "alg2" and insert.params["theta0"].default == -6.0
    assert insert.params["theta0"].description.startswith("Θ0: the skill's policy parameter")  # from alg1's base
    assert insert.params["delta0_m"].default == 0.015 and "epsilon0" in insert.params
    assert [node.kind for node in insert.tree.children] == ["recovery", "skill", "check"]


def test_an_algorithm_needs_its_parameters(tmp_path):
    path = shipped_template_in(tmp_path, "op1_cover.yaml", "extends: ", "algorithm: alg2\nextends: ")
    with pytest.raises(TaskFileError, match="alg2 needs parameter 'epsilon0'"):
        load_op_template(path)


def test_an_op1_template_is_told_what_changed(tmp_path):
    path = shipped_template_in(tmp_path, "op1_cover.yaml", "contact-executive/op/2", "contact-executive/op/1")
    with pytest.raises(TaskFileError, match="names the loop in 'algorithm' and gives the child as 'attempt'"):
        load_op_template(path)


def test_a_ninth_operation_is_one_file(tmp_path):
    for path in OPS_DIRECTORY.glob("*.yaml"):
        shipped_template_in(tmp_path, path.name)
    (tmp_path / "op9_stack.yaml").write_text((tmp_path / "op1_cover.yaml").read_text()
                                             .replace("op: 1", "op: 9").replace("name: cover", "name: stack"))
    templates = load_op_templates(tmp_path)
    assert sorted(t.number for t in templates.values()) == list(range(1, 10))
    assert templates["stack"].algorithm == "alg1" and templates["stack"].check.expect is Relation.ONE_WAY_UP


def test_two_templates_with_one_number_are_refused(tmp_path):
    shipped_template_in(tmp_path, "op1_cover.yaml")
    shipped_template_in(tmp_path, "op2_uncover.yaml", "op: 2", "op: 1")
    with pytest.raises(TaskFileError, match="operation number 1 is taken"):
        load_op_templates(tmp_path)


def test_a_step_can_merge_another_steps_params_and_override_some(tmp_path):
    task = tmp_path / "twice.yaml"
    task.write_text("format: contact-executive/task/1\ntask: twice\nscene: lid_on_pan\nsuccess: lid_seated\n"
                    "steps:\n"
                    "  - op: cover\n    id: first\n    bind: {A: lid, B: pot, C: table}\n    skill: place_lid\n"
                    "    delta: {plane_z_m: 0.08, components: [x, y]}\n"
                    "    params: &aim {theta0: [0.0, 0.0], eta: 1.0, delta0_m: 0.005, max_attempts: 5}\n"
                    "  - op: cover\n    id: second\n    bind: {A: lid, B: pot, C: table}\n    skill: place_lid\n"
                    "    delta: {plane_z_m: 0.08, components: [x, y]}\n"
                    "    params: {<<: *aim, eta: 0.5}\n")
    first, second = load_task(task).steps
    assert first.params["eta"] == 1.0 and second.params["eta"] == 0.5
    assert second.params["max_attempts"] == 5 and second.params["theta0"] == first.params["theta0"]


MISFITS = {
    "a lid step without its Θ and δ": (
        "lid_on_pan", "lid_seated", "  - op: cover\n    bind: {A: lid, B: pot, C: table}\n    skill: place_lid\n",
        "6:5", "theta0 has 1 value(s); skill 'place_lid' takes Θ of 2 value(s)"),
    "an insertion with a Θ per δ component it cannot take": (
        "file_folder", "inside", "  - op: insert\n    bind: {A: file, B: folder}\n    skill: insert\n"
        "    delta: {plane_z_m: 0.0, components: [x, y]}\n    params: {theta0: [-6.0, 0.0, 0.0]}\n",
        "10:13", "theta0 has 3 value(s); skill 'insert' takes Θ of 1 value(s)"),
    "a recovery for another skill": (
        "lid_on_pan", "lid_seated", "  - op: cover\n    bind: {A: lid, B: pot, C: table}\n    skill: place_lid\n"
        "    recovery: grip_harder\n    delta: {plane_z_m: 0.08, components: [x, y]}\n"
        "    params: {theta0: [0.0, 0.0]}\n", "9:15",
        "'grip_harder' is a recovery for take_lid_off, not for 'place_lid'"),
    "roles swapped": (
        "sleeve_card", "inside", "  - op: envelop\n    bind: {A: card, B: sleeve}\n    skill: insert\n",
        "7:11", "'insert' moves the sleeve; A is bound to 'card'"),
    "a Θ out of the skill's bounds": (
        "file_folder", "inside", "  - op: insert\n    bind: {A: file, B: folder}\n    skill: insert\n"
        "    params: {theta0: -45.0}\n", "9:13", "theta0 value -45 is out of skill 'insert''s bounds"),
}


@pytest.mark.parametrize("case", list(MISFITS))
def test_validate_refuses_a_step_its_skill_cannot_serve(tmp_path, case):
    scene, success, steps, place, message = MISFITS[case]
    task = tmp_path / "misfit.yaml"
    task.write_text(f"format: contact-executive/task/1\ntask: t\nscene: {scene}\nsuccess: {success}\nsteps:\n{steps}")
    with pytest.raises(TaskFileError) as refused:
        load_task(task)
    assert f"{refused.value.line}:{refused.value.column}" == place and message in refused.value.message


def test_a_skill_that_needs_something_in_hand_is_refused_where_the_hands_hold_something_else():
    from types import SimpleNamespace

    from executive.errors import ErrorCollector
    from executive.loader import _check_held
    from skills.contract import SkillContract, ThetaSpec
    aim = ThetaSpec((1,), "aim", "m", -1.0, 1.0)
    scene = SimpleNamespace(held_at_start=("tray",), contracts={
        "set_down": SkillContract("set_down", "put the tray down", "tray", aim, held_before="tray"),
        "carry": SkillContract("carry", "carry the tray", "tray", aim, held_before="tray", held_after="tray")})
    steps = [SimpleNamespace(skill=name, source=Source("t.yaml", line, 3))
             for line, name in ((6, "carry"), (9, "set_down"), (12, "carry"))]
    errors = ErrorCollector()
    _check_held(steps, scene, errors)
    assert [(e.line, e.message) for e in errors.errors] == [
        (12, "skill 'carry' needs the tray in hand; by this step the hands hold nothing")]
