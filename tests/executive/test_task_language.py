"""The task language beyond a list of steps: fallback, parallel, check (a condition), subtree
with ports and prefixed ids, and a step starting from the Θ another step learnt — each loaded,
built, and refused at its line and column when it is wrong."""

from pathlib import Path

import numpy as np
import py_trees
import pytest
from py_trees.common import Status

from executive.builder import build_tree
from executive.context import RunContext
from executive.decorators import PolicyLoop
from executive.errors import TaskFileError
from executive.loader import load_task
from executive.specs import ConditionSpec, FallbackSpec, ParallelSpec, SubtreeSpec

pytestmark = pytest.mark.usefixtures("clean_blackboard")

HEADER = ("format: contact-executive/task/1\ntask: t\nscene: notebook_tray\nsuccess: notebook_on_tray\n"
          "steps:\n")
PLACE = """op: cover
id: place
bind: {A: notebook, B: tray, C: table}
skill: put_on_tray
delta: {plane_z_m: 0.02, components: [x, y]}
params: {theta0: [0.01, -0.02]}
"""
CHECK = """check:
  id: there
  op: cover
  bind: {A: notebook, B: tray, C: table}
  delta: {plane_z_m: 0.02, components: [x, y]}
  params: {delta0_m: 0.02}
"""
SUBTREE = """# yaml-language-server: $schema=../schemas/subtree.schema.json
format: contact-executive/subtree/1
subtree: place_it
ports:
  object: what is placed
  skill: the skill that places it
steps:
  - op: cover
    id: place
    bind: {A: $object, B: tray, C: table}
    skill: $skill
    delta: {plane_z_m: 0.02, components: [x, y]}
    params: {theta0: [0.01, -0.02]}
"""


def indent(text: str, spaces: int) -> str:
    return "".join(" " * spaces + line if line.strip() else line for line in text.splitlines(True))


def item(text: str, spaces: int = 2) -> str:
    """A block as a list item at ``spaces``: '- ' before its first line, the rest aligned."""
    lines = text.splitlines(True)
    return " " * spaces + "- " + lines[0] + indent("".join(lines[1:]), spaces + 2)


def write(tmp_path: Path, body: str, subtree: str | None = SUBTREE) -> Path:
    if subtree is not None:
        (tmp_path / "place_it.yaml").write_text(subtree)
    path = tmp_path / "task.yaml"
    path.write_text(HEADER + body)
    return path


def error_of(path: Path) -> TaskFileError:
    with pytest.raises(TaskFileError) as caught:
        load_task(path)
    return caught.value



def test_a_fallback_holds_a_condition_then_a_step_and_builds_a_selector(tmp_path):
    body = "  - fallback:\n      id: placed\n      steps:\n" + item(CHECK, 8) + item(PLACE, 8)
    task = load_task(write(tmp_path, body))
    (fallback,) = task.items
    assert isinstance(fallback, FallbackSpec) and isinstance(fallback.items[0], ConditionSpec)
    assert [c.id for c in task.conditions] == ["there"] and [s.id for s in task.steps] == ["place"]
    assert task.conditions[0].params == {"delta0_m": 0.02}
    root = build_tree(task, RunContext(world=None, eye=None))
    (selector,) = root.children
    assert isinstance(selector, py_trees.composites.Selector)
    assert [type(child).__name__ for child in selector.children] == ["Condition", "PolicyLoop"]


def test_a_subtree_call_binds_its_ports_and_prefixes_its_ids(tmp_path):
    body = ("  - subtree:\n      file: place_it.yaml\n      id: first\n"
            "      ports: {object: notebook, skill: put_on_tray}\n"
            "  - subtree:\n      file: place_it.yaml\n      id: again\n"
            "      ports: {object: notebook, skill: put_on_tray}\n"
            "      params: {place: {theta0: {from: first/place}, max_attempts: 2}}\n")
    task = load_task(write(tmp_path, body))
    first, again = task.items
    assert isinstance(first, SubtreeSpec) and first.ports == {"object": "notebook", "skill": "put_on_tray"}
    assert [s.id for s in task.steps] == ["first/place", "again/place"]
    assert task.steps[0].bindings["A"] == "notebook" and task.steps[0].skill == "put_on_tray"
    assert task.steps[1].theta_from == "first/place" and task.steps[1].params["max_attempts"] == 2
    assert task.steps[1].params["theta0"] == task.steps[0].params["theta0"]


def test_a_step_starts_from_the_theta_the_step_it_names_learnt(tmp_path):
    body = item(PLACE) + item(PLACE.replace("id: place", "id: again").replace(
        "params: {theta0: [0.01, -0.02]}", "params: {theta0: {from: place}}"))
    task = load_task(write(tmp_path, body))
    root = build_tree(task, RunContext(world=Clock(), eye=None))  # type: ignore[arg-type]
    first, again = root.children
    assert isinstance(first, PolicyLoop) and isinstance(again, PolicyLoop)
    assert again.ports["theta_from"] == "place"
    # Before the first step has run, what it learnt is its Θ0; once a miss moved it, that.
    assert np.allclose(py_trees.blackboard.Blackboard.get("/place/theta_learnt"), [0.01, -0.02])
    py_trees.blackboard.Blackboard.set("/place/theta_learnt", np.array([0.03, 0.04]))
    again.initialise()
    assert np.allclose(again.blackboard.theta, [0.03, 0.04])


class Clock:
    time_s = 0.0


def test_a_parallel_builds_with_its_policy(tmp_path):
    body = ("  - parallel:\n      id: both\n      policy: one\n      steps:\n" + item(CHECK, 8) + item(PLACE, 8))
    task = load_task(write(tmp_path, body))
    (parallel,) = task.items
    assert isinstance(parallel, ParallelSpec) and parallel.policy == "one"
    (node,) = build_tree(task, RunContext(world=None, eye=None)).children
    assert isinstance(node, py_trees.composites.Parallel)
    assert isinstance(node.policy, py_trees.common.ParallelPolicy.SuccessOnOne)


def test_a_condition_in_a_fallback_skips_the_action_when_the_camera_sees_the_goal():
    """py_trees' Selector with our Condition first: a met condition is the fallback's success,
    and the action after it is never ticked."""
    ticked = []

    class Seen(py_trees.behaviour.Behaviour):
        def __init__(self, name, status):
            super().__init__(name)
            self.status_given = status

        def update(self):
            ticked.append(self.name)
            return self.status_given

    for condition_status, expected in ((Status.SUCCESS, ["condition"]), (Status.FAILURE, ["condition", "action"])):
        ticked.clear()
        selector = py_trees.composites.Selector("fallback", memory=True, children=[
            Seen("condition", condition_status), Seen("action", Status.SUCCESS)])
        selector.tick_once()
        assert ticked == expected and selector.status is Status.SUCCESS


# (what is written, where the error is, a piece of its message)
MISTAKES = {
    "parallel_on_one_hand": (
        "  - parallel:\n      id: both\n      steps:\n" + item(PLACE, 8) + item(PLACE.replace("id: place", "id: b"), 8),
        (9, 9), "'b' and 'place' both move the right hand"),
    "unknown_parallel_policy": (
        "  - parallel:\n      id: both\n      policy: most\n      steps:\n" + item(PLACE, 8),
        (8, 15), "unknown parallel policy 'most'"),
    "accompany_as_condition": (
        item(CHECK.replace("op: cover", "op: lift")), (8, 11), "only a hierarchy check stands alone"),
    "condition_with_a_skill_param": (
        item(CHECK.replace("params: {delta0_m: 0.02}", "params: {theta0: 0.1}")), (11, 16), "unknown key 'theta0'"),
    "theta_from_a_later_step": (
        item(PLACE.replace("params: {theta0: [0.01, -0.02]}", "params: {theta0: {from: later}}"))
        + item(PLACE.replace("id: place", "id: later")), (11, 29), "no step before this one has that id"),
    "subtree_missing_a_port": (
        "  - subtree:\n      file: place_it.yaml\n      id: first\n      ports: {object: notebook}\n",
        (9, 14), "ports is missing 'skill'"),
    "subtree_unknown_port": (
        "  - subtree:\n      file: place_it.yaml\n      id: first\n"
        "      ports: {object: notebook, skill: put_on_tray, hand: left}\n", (9, 53), "unknown key 'hand'"),
    "subtree_params_for_no_step": (
        "  - subtree:\n      file: place_it.yaml\n      id: first\n"
        "      ports: {object: notebook, skill: put_on_tray}\n      params: {plcae: {eta: 0.5}}\n",
        (10, 16), "did you mean 'place'"),
    "unknown_subtree_file": (
        "  - subtree:\n      file: place_that.yaml\n      id: first\n", (7, 13), "no subtree file 'place_that.yaml'"),
    "id_with_a_slash": (item(PLACE.replace("id: place", "id: a/b")), (7, 9), "only letters, digits, _ and -"),
    "id_yaml_reads_as_a_boolean": (item(PLACE.replace("id: place", "id: on")), (7, 9), "quote it, 'on'"),
}


@pytest.mark.parametrize("case", MISTAKES)
def test_each_mistake_is_refused_at_its_place(tmp_path, case):
    body, (line, column), message = MISTAKES[case]
    error = error_of(write(tmp_path, body))
    assert message in error.message, error.message
    assert (error.line, error.column) == (line, column), str(error)


def test_a_port_the_subtree_does_not_declare_is_refused_in_the_subtree_file(tmp_path):
    error = error_of(write(tmp_path, "  - subtree:\n      file: place_it.yaml\n      id: first\n"
                                     "      ports: {object: notebook, skill: put_on_tray}\n",
                           SUBTREE.replace("skill: $skill", "skill: $skil")))
    assert error.path.endswith("place_it.yaml") and (error.line, error.column) == (11, 12)
    assert "no port 'skil'" in error.message and "did you mean 'skill'" in error.message
