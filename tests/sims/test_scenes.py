"""Every shipped scene: built from a seed it is deterministic; and its physics fails the way the
world does (a short scoop pushes the egg, a bend too high or too low misses the folder)."""

import numpy as np
import pytest

from perception.hierarchy import Relation
from skills.motion import run_to_end
from skills.skill import SkillStatus
from trees import shipped_scenes

FIRST_SKILLS = {"egg_spatula": ("scoop", 0.0), "file_folder": ("insert", -6.0), "sleeve_card": ("insert", -6.0),
                "lid_on_pan": ("place_lid", (0.0, 0.0)), "lid_off_pan": ("take_lid_off", (0.0, 0.0)),
                "notebook_tray": ("put_on_tray", (0.0, 0.0)), "card_envelope": ("slide_in", -6.0),
                "cookie_plate": ("scoop", 0.0)}


def test_every_shipped_scene_has_a_first_skill_here():
    assert sorted(FIRST_SKILLS) == sorted(shipped_scenes())


def final_state(scene_world, name, seed, control_steps=150):
    with scene_world(name, seed) as (world, _):
        skill_name, theta = FIRST_SKILLS[name]
        skill = world.skill(skill_name, theta)
        skill.start()
        for _ in range(control_steps):
            if skill.step().status is not SkillStatus.RUNNING:
                break
            world.step_control()
        station = world.station
        return np.concatenate([np.concatenate(station.pose(o)) for o in world.scene.object_names])


@pytest.mark.parametrize("name", sorted(FIRST_SKILLS))
def test_same_seed_same_final_state(scene_world, name):
    np.testing.assert_array_equal(final_state(scene_world, name, seed=3), final_state(scene_world, name, seed=3))


@pytest.mark.parametrize("name", sorted(FIRST_SKILLS))
def test_other_seed_other_scene(scene_world, name):
    assert not np.array_equal(final_state(scene_world, name, seed=3, control_steps=1),
                              final_state(scene_world, name, seed=4, control_steps=1))


def scoop_and_lift(scene_world, seed, standoff_m):
    with scene_world("egg_spatula", seed) as (world, evaluation):
        for skill in (world.skill("scoop", standoff_m), world.skill("lift", 0.08)):
            assert run_to_end(skill, world.step_control, 3000).status is SkillStatus.SUCCEEDED
        return evaluation.ground_truth()["egg_on_spatula"], world.station.pose("egg")[0]


def test_scoop_that_stops_short_pushes_the_egg_and_a_longer_one_lifts_it(scene_world):
    """Seed 2: the blade drags the egg ahead instead of getting under it (physics, no dice)."""
    short_on, short_egg = scoop_and_lift(scene_world, 2, standoff_m=0.0)
    long_on, long_egg = scoop_and_lift(scene_world, 2, standoff_m=-0.1)
    assert not short_on and short_egg[2] < 0.02  # still in the pan
    assert long_on and long_egg[2] > 0.05


FLAT_FOLDER = {"edge_offset": 0.0, "gap": 0.006, "twist": 0.0}


@pytest.mark.parametrize("bend_deg, expected", [(-15.0, Relation.ONE_WAY_DOWN), (3.0, Relation.ONE_WAY_UP)])
def test_file_bent_too_far_misses_the_folder(scene_world, bend_deg, expected):
    with scene_world("file_folder", 0, FLAT_FOLDER) as (world, evaluation):
        run_to_end(world.skill("insert", bend_deg), world.step_control, 2000)
        assert evaluation.true_relation("file", "folder") is expected


def test_file_meeting_the_folders_lip_at_the_fold_bends_in_instead_of_stubbing(scene_world):
    """A folder whose edge sits where the file's edge meets the fold between the lip and its
    curl at Θ0 = −6°. A rigid file stopped there, lying over the curl (read as u); the file's
    bend lets it in."""
    folder_12 = {"edge_offset": -0.005181003831589521, "gap": 0.006506588284075164, "twist": -1.7243991920760615}
    with scene_world("file_folder", 94, folder_12 | {"grip_jitter": [0.0, 0.0]}) as (world, evaluation):
        run_to_end(world.skill("insert", -6.0), world.step_control, 2000)
        assert evaluation.true_relation("file", "folder") is Relation.MUTUAL
