"""Scene files: a task names one beside it; every mistake in one is refused at its line and
column with the valid choices, before anything is simulated."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from executive.errors import TaskFileError
from executive.loader import load_task, read_scene


def _readme_block(name: str) -> str:
    text = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    return re.search(rf"<!-- {name} -->\s*```yaml\n(.*?)```", text, re.S).group(1)


SCENE = _readme_block("worked-scene")  # the README's "Writing a scene" example, broken here in ten ways

TASK = _readme_block("worked-scene-task")


def write(tmp_path, scene=SCENE, task=TASK):
    (tmp_path / "soap_dish.yaml").write_text(scene)
    (tmp_path / "soap.yaml").write_text(task)
    return tmp_path / "soap.yaml"


def test_a_task_runs_on_a_scene_file_beside_it(tmp_path):
    task = load_task(write(tmp_path))
    scene = task.scene_spec
    assert scene.name == "soap_dish" and scene.path == (tmp_path / "soap_dish.yaml").resolve()
    assert scene.held_at_start == ("soap",) and scene.contracts["put_soap"].moves == "soap"
    assert scene.draws[0].name == "dish_offset" and scene.object("dish").pose.offset_m == "$dish_offset"


# case: (text in the scene, what it becomes, where the error must point (text in the broken file), message)
MISTAKES = {
    "an unknown part": ("part: tray", "part: trey", "trey", "unknown part 'trey' (did you mean 'tray'?)"),
    "a field the part does not have": ("half_extents_m: [0.06, 0.08]", "radius_m: 0.06", "radius_m",
                                       "unknown key 'radius_m' in object 'dish' (tray)"),
    "a list of the wrong length": ("half_extents_m: [0.045, 0.03, 0.012]", "half_extents_m: [0.045, 0.03]",
                                   "[0.045, 0.03]", "soap.half_extents_m takes 3 values, got 2"),
    "a draw that is not declared": ("offset_m: $dish_offset", "offset_m: $dish_ofset", "$dish_ofset",
                                    "a draw's name ($name), got '$dish_ofset' (did you mean '$dish_offset'?)"),
    "a hand the robot does not have": ("held: {hand: right}", "held: {hand: middle}", "middle",
                                       "unknown hand 'middle'"),
    "a skill the library does not have": ("{skill: place_on,", "{skill: place_onto,", "place_onto",
                                          "unknown library skill 'place_onto' (did you mean 'place_on'?)"),
    "a skill missing a parameter": (" rest_height_m: 0.018,", "", "{skill: place_on",
                                    "skill 'put_soap' (place_on) is missing rest_height_m"),
    "a region of no object": ("  dish: dish\n", "  dish: plate\n", "plate", "unknown object of region 'dish' 'plate'"),
    "an unknown predicate": ("{contact: [soap, dish]}", "{touching: [soap, dish]}", "{touching",
                             "a predicate names one kind"),
    "a colour of three numbers": ("held: {hand: right}", "held: {hand: right}\n    link_rgba: [[1, 0, 0]]", "[1, 0, 0]",
                                  "soap.link_rgba[0] must be an RGBA: four numbers in [0, 1], or null"),
    "a drawn grip the robot would have to know": (
        "held: {hand: right}", "held: {hand: right, position_m: [$dish_offset, 0, 0]}", "[$dish_offset, 0, 0]",
        "cannot be drawn; put the drawn part in offset_m"),
}


def place_of(text: str, marker: str) -> str:
    """LINE:COL (from 1) of the marker's first occurrence."""
    before = text[:text.index(marker)]
    return f"{before.count(chr(10)) + 1}:{len(before) - before.rfind(chr(10))}"


@pytest.mark.parametrize("case", list(MISTAKES))
def test_a_mistake_in_a_scene_file_is_refused_at_its_place(tmp_path, case):
    old, new, marker, message = MISTAKES[case]
    assert old in SCENE
    broken = SCENE.replace(old, new, 1)
    task = write(tmp_path, broken)
    with pytest.raises(TaskFileError) as refused:
        load_task(task)
    assert refused.value.path.endswith("soap_dish.yaml")
    assert f"{refused.value.line}:{refused.value.column}" == place_of(broken, marker), refused.value
    assert message in refused.value.message, refused.value.message


def test_a_texture_that_is_not_there_is_refused(tmp_path):
    with_texture = SCENE.replace("    part: box\n", "    part: box\n    texture: soap.png\n")
    task = write(tmp_path, with_texture)
    with pytest.raises(TaskFileError, match="no such file .*soap.png"):
        load_task(task)


def test_validate_prints_a_scene_files_error_and_exits_2_without_a_traceback(tmp_path):
    broken = SCENE.replace("part: tray", "part: trey", 1)
    task = write(tmp_path, broken)
    result = subprocess.run([sys.executable, "-m", "executive", "validate", str(task)], capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert f"{tmp_path / 'soap_dish.yaml'}:{place_of(broken, 'trey')}: unknown part 'trey'" in result.stderr


def test_a_shipped_scene_is_read_by_name():
    assert read_scene("lid_on_pan").skill_names == ("place_lid", "take_lid_off", "grip_harder")


UNGRASPABLE = {
    "a grip 8 cm above the soap": ("held: {hand: right}", "held: {hand: right, position_m: [0, 0, 0.08]}"),
    "the soap's 9 cm side across the fingers (a Panda opens 8 cm)": (
        "half_extents_m: [0.045, 0.03, 0.012]", "half_extents_m: [0.03, 0.045, 0.012]"),
}


@pytest.mark.parametrize("case", list(UNGRASPABLE))
def test_a_scene_whose_hand_cannot_close_on_what_it_holds_is_refused_when_built(tmp_path, scene_world, case):
    from sims.world import SceneBuildError
    old, new = UNGRASPABLE[case]
    path = tmp_path / "soap_dish.yaml"
    path.write_text(SCENE.replace(old, new))
    with pytest.raises(SceneBuildError, match="fingers do not close on the soap .* at most 8 cm across"):
        with scene_world(str(path), 0):
            pass


def test_a_run_whose_scene_cannot_be_built_exits_2_naming_the_grips_place_and_seed_and_leaves_no_log(tmp_path):
    old, new = UNGRASPABLE["a grip 8 cm above the soap"]
    scene = SCENE.replace(old, new)
    task = write(tmp_path, scene)
    line = next(number for number, text in enumerate(scene.splitlines(), 1) if "held: {" in text)
    column = scene.splitlines()[line - 1].index("{") + 1
    out = tmp_path / "run"
    result = subprocess.run([sys.executable, "-m", "executive", "run", str(task), "--seed", "4", "--out", str(out)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert f"{tmp_path / 'soap_dish.yaml'}:{line}:{column}: cannot be built for seed 4: the right hand's fingers" \
        in result.stderr
    assert not (out / "tree.jsonl").exists()


def test_a_grip_drawn_off_the_middle_across_the_fingers_is_held_in_the_middle(tmp_path, scene_world):
    """Fingers that close together push what lies 3 mm off their middle to it (the soap's 6 cm
    side across them: the tool's y is the object's -y, the tool pointing down)."""
    path = tmp_path / "soap_dish.yaml"
    path.write_text(SCENE.replace("held: {hand: right}", "held: {hand: right, offset_m: [0.0, 0.003, 0.0]}"))
    with scene_world(str(path), 0) as (world, evaluation):
        arm = world.station.arms["right"]
        assert np.linalg.norm(arm.off_centre_world_m("soap")) < 1e-4
        assert arm.pads_touch("soap")
