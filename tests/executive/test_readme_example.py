"""The README's worked examples are real: the task and the scene with its task validate, run, and
do what the README says."""

import re
from pathlib import Path

import py_trees
import yaml

from executive.errors import TaskFileError
from executive.loader import load_task
from executive.runner import RunOptions, run_task

README = Path(__file__).resolve().parents[2] / "README.md"


def worked_example(name: str = "worked-example") -> str:
    match = re.search(rf"<!-- {name} -->\s*```yaml\n(.*?)```", README.read_text(), re.S)
    assert match, f"README.md lost its {name}"
    return match.group(1)


def scene_and_task(tmp_path: Path, scene: tuple[str, str], task: tuple[str, str]) -> Path:
    """The README's scene and task examples (file name, marker) written beside each other; the task's path."""
    (tmp_path / scene[0]).write_text(worked_example(scene[1]))
    path = tmp_path / task[0]
    path.write_text(worked_example(task[1]))
    return path


def run_seed(path: Path | str, seed: int, tmp_path: Path):
    """A task file (or a shipped task by name) run once on ``seed``, no pictures."""
    py_trees.blackboard.Blackboard.clear()
    return run_task(load_task(path), RunOptions(seed=seed, out_dir=tmp_path / "run", save_frames=False))


SOAP_EXAMPLE = (("soap_dish.yaml", "worked-scene"), ("soap_on_dish.yaml", "worked-scene-task"))
PARALLEL_EXAMPLE = (("two_soaps.yaml", "parallel-scene"), ("both_soaps.yaml", "parallel-task"))


def test_the_scene_example_and_its_task_run_and_a_missed_aim_is_corrected(tmp_path):
    """Seed 0: the dish lies 1.4 cm off its declared place; the first placement is that far off,
    the second, aimed by δ (the soap taken again where the hand left it), within 12 mm."""
    result = run_seed(scene_and_task(tmp_path, *SOAP_EXAMPLE), 0, tmp_path)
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


def test_the_readme_shows_the_shipped_subtree_and_the_task_that_calls_it():
    trees = README.parent / "trees"
    assert yaml.safe_load(worked_example("subtree-example")) == \
        yaml.safe_load((trees / "subtrees" / "place_unless_there.yaml").read_text())
    shipped = yaml.safe_load((trees / "tasks" / "notebook_back_on_tray.yaml").read_text())
    assert yaml.safe_load(worked_example("subtree-task")) == shipped


def test_the_subtree_task_places_twice_the_second_time_from_what_the_first_learnt(tmp_path):
    """Seed 4: the first placing leaves the notebook 3 cm off and corrects its aim once, the
    second starts from that aim and needs no correction. The tree shown in the README is this run's."""
    result = run_seed("notebook_back_on_tray", 4, tmp_path)
    assert result.status == "success" and result.success_ground_truth
    places = {step: [a for a in result.attempts if a["step"] == step] for step in ("first/place", "again/place")}
    assert [a["outcome"] for a in places["first/place"]] == ["retry", "goal reached"]
    assert [a["outcome"] for a in places["again/place"]] == ["goal reached"]
    assert places["again/place"][0]["theta"] == places["first/place"][-1]["theta"]
    conditions = [c for c in result.checks if c["step"].endswith("there_already")]
    assert [c["step"] for c in conditions if not c["looking_again"]] == ["first/there_already", "again/there_already"]
    assert not any(c["goal_met"] for c in conditions)


def test_the_parallel_example_places_both_soaps_at_once(tmp_path):
    result = run_seed(scene_and_task(tmp_path, *PARALLEL_EXAMPLE), 0, tmp_path)
    assert result.status == "success" and result.success_ground_truth
    left, right = ([a for a in result.attempts if a["step"] == hand] for hand in ("left", "right"))
    # Together, not one after the other: both first placings end within 0.2 s, and the whole task
    # takes little more than the longer hand's placings.
    assert abs(left[0]["time_s"] - right[0]["time_s"]) < 0.2
    assert result.time_s < 1.2 * max(left[-1]["time_s"], right[-1]["time_s"])


def test_a_parallel_on_one_hand_gets_the_message_shown(tmp_path):
    path = scene_and_task(tmp_path, *PARALLEL_EXAMPLE)
    (tmp_path / "two_soaps.yaml").write_text(worked_example("parallel-scene").replace(
        "right_put: {skill: place_on, hand: right", "right_put: {skill: place_on, hand: left"))
    try:
        load_task(path)
    except TaskFileError as error:
        message = str(error).replace(str(tmp_path) + "/", "")
    assert message in README.read_text()
