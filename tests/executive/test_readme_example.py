"""The README's worked example is a real task: it validates, runs, and does what the README says."""

import re
from pathlib import Path

import py_trees

from executive.errors import TaskFileError
from executive.loader import load_task
from executive.runner import RunOptions, run_task

README = Path(__file__).resolve().parents[2] / "README.md"


def worked_example() -> str:
    match = re.search(r"<!-- worked-example -->\s*```yaml\n(.*?)```", README.read_text(), re.S)
    assert match, "README.md lost its worked example"
    return match.group(1)


def test_worked_example_runs_with_one_corrected_aim(tmp_path):
    path = tmp_path / "lid_on_and_off.yaml"
    path.write_text(worked_example())
    py_trees.blackboard.Blackboard.clear()
    result = run_task(load_task(path), RunOptions(seed=2, out_dir=tmp_path / "run"))
    assert result.status == "success" and result.success_ground_truth
    cover = [a for a in result.attempts if a["step"] == "cover_pot"]
    assert [a["outcome"] for a in cover] == ["retry", "goal reached"]


def test_the_mistake_shown_in_the_readme_gets_the_message_shown(tmp_path):
    path = tmp_path / "lid_on_and_off.yaml"
    path.write_text(worked_example().replace("skill: place_lid", "skill: place_lidd"))
    try:
        load_task(path)
    except TaskFileError as error:
        message = str(error).replace(str(tmp_path) + "/", "")
    assert message in README.read_text()
