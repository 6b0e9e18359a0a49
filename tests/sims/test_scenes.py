"""Every scene: built from a seed it is deterministic; and its physics fails the way the
world does (a short scoop pushes the egg, a bend too high or too low misses the folder)."""

import numpy as np
import pytest

from perception.hierarchy import Relation
from sims.scenes import SCENES
from sims.scenes.egg_spatula import EggSpatulaScene
from sims.scenes.egg_spatula import sample_params as sample_egg
from sims.scenes.insertion import FileFolderScene, Individual, sample_individual
from sims.scenes.insertion import sample_params as sample_insertion
from skills.motion import run_to_end
from skills.skill import SkillStatus


def final_state(name, seed, control_steps=150):
    entry = SCENES[name]
    scene = entry.build(entry.sample_params(np.random.default_rng(seed)))
    try:
        skill_name, theta = entry.first_skill
        skill = scene.skill(skill_name, theta)
        skill.start()
        for _ in range(control_steps):
            if skill.step().status is not SkillStatus.RUNNING:
                break
            scene.station.step_control()
        return np.concatenate([np.concatenate(scene.station.pose(o)) for o in entry.objects])
    finally:
        scene.station.close()


@pytest.mark.parametrize("name", sorted(SCENES))
def test_same_seed_same_final_state(name):
    np.testing.assert_array_equal(final_state(name, seed=3), final_state(name, seed=3))


@pytest.mark.parametrize("name", sorted(SCENES))
def test_other_seed_other_scene(name):
    assert not np.array_equal(final_state(name, seed=3, control_steps=1),
                              final_state(name, seed=4, control_steps=1))


def scoop_and_lift(seed, standoff_m):
    scene = EggSpatulaScene(sample_egg(np.random.default_rng(seed)))
    try:
        for skill in (scene.scoop(standoff_m), scene.lift(0.08)):
            assert run_to_end(skill, scene.station.step_control, 3000).status is SkillStatus.SUCCEEDED
        return scene.egg_on_spatula(), scene.station.pose("egg")[0]
    finally:
        scene.station.close()


def test_scoop_that_stops_short_pushes_the_egg_and_a_longer_one_lifts_it():
    """Seed 1: the blade drags the egg ahead instead of getting under it (physics, no dice)."""
    short_on, short_egg = scoop_and_lift(1, standoff_m=0.0)
    long_on, long_egg = scoop_and_lift(1, standoff_m=-0.1)
    assert not short_on and short_egg[2] < 0.02  # still in the pan
    assert long_on and long_egg[2] > 0.05


@pytest.mark.parametrize("bend_deg, expected", [(-15.0, Relation.ONE_WAY_DOWN), (3.0, Relation.ONE_WAY_UP)])
def test_file_bent_too_far_misses_the_folder(bend_deg, expected):
    individual = Individual(edge_offset_m=0.0, gap_m=0.006, twist_deg=0.0)
    scene = FileFolderScene(sample_insertion(np.random.default_rng(0), individual))
    try:
        run_to_end(scene.insert(bend_deg), scene.station.step_control, 2000)
        assert scene.station.true_relation("file", "folder") is expected
    finally:
        scene.station.close()


def test_file_meeting_the_folders_lip_at_the_fold_bends_in_instead_of_stubbing():
    """Folder 12 of Table I at Θ0 = −6°: the file's edge meets the fold between the lip and its
    curl. A rigid file stopped there, lying over the curl (read as u); the file's bend lets it in."""
    folder_12 = sample_individual(np.random.default_rng(1011))
    scene = FileFolderScene(sample_insertion(np.random.default_rng(94), folder_12))
    try:
        run_to_end(scene.insert(-6.0), scene.station.step_control, 2000)
        assert scene.station.true_relation("file", "folder") is Relation.MUTUAL
    finally:
        scene.station.close()
