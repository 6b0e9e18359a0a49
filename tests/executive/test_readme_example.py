"""The README's worked examples are real: the task and the scene with its task validate, run, and
do what the README says."""

import re
from pathlib import Path

import py_trees

from executive.errors import TaskFileError
from executive.loader import load_task
from executive.runner import RunOptions, run_task

README = Path(__file__).resolve().parents[2] / "README.md"


def worked_example(name: str = "worked-example") -> str:
    match = re.search(rf"<!-- {name} -->\s*```yaml\n(.*?)```", README.read_text(), re.S)
    assert match, f"README.md lost its {name}"
    return match.group(1)


def test_the_scene_example_and_its_task_run_and_a_missed_aim_is_corrected(tmp_path):
    """Seed 0: the dish lies 1.4 cm off its declared place; the first placement is that far off,
    the second, aimed by δ (the soap taken again where the hand left it), within 12 mm."""
    (tmp_path / "soap_dish.yaml").write_text(worked_example("worked-scene"))
    path = tmp_path / "soap_on_dish.yaml"
    path.write_text(worked_example("worked-scene-task"))
    py_trees.blackboard.Blackboard.clear()
    result = run_task(load_task(path), RunOptions(seed=0, out_dir=tmp_path / "run", save_frames=False))
    assert result.status == "success" and result.success_ground_truth
    assert [a["outcome"] for a in result.attempts] == ["retry", "goal reached"]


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
