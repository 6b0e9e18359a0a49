"""Leaf behaviours ticked on their own: a skill leaf runs its skill with the step's Θ, a recovery
leaf with the recovery skill's own defaults, and only before a retry."""

from dataclasses import dataclass, field

import numpy as np
import py_trees
import pytest
from py_trees.common import Status

from executive.behaviours import RecoveryAction, SkillAction, step_blackboard
from executive.context import RunContext
from executive.loader import load_op_templates
from executive.specs import DeltaSpec, Source, StepSpec
from skills.skill import SkillFeedback, SkillStatus


class OneTickSkill:
    def start(self):
        pass

    def step(self):
        return SkillFeedback(SkillStatus.SUCCEEDED, 1.0, "done", np.zeros(6))

    def cancel(self):
        pass


@dataclass
class RecordingScene:
    calls: list = field(default_factory=list)

    def skill(self, name, theta=None):
        self.calls.append((name, theta))
        return OneTickSkill()


@pytest.fixture(autouse=True)
def clean_blackboard():
    py_trees.blackboard.Blackboard.clear()
    yield
    py_trees.blackboard.Blackboard.clear()


def scoop_step():
    template = load_op_templates()["scoop"]
    params = {name: spec.default for name, spec in template.params.items()}
    params["theta0"] = [0.02, -0.01]
    return StepSpec(id="step", template=template, bindings={}, skill="scoop", recovery="shake_pan",
                    params=params, delta=DeltaSpec(), source=Source("test", 1, 1))


def test_skill_runs_with_the_steps_theta_and_recovery_with_its_own_defaults():
    step, scene = scoop_step(), RecordingScene()
    context = RunContext(scene=scene, eye=None)
    board = step_blackboard(py_trees.behaviours.Success(name="policy"), step, writes=("theta", "attempt"))
    board.theta, board.attempt = np.array([0.03, -0.02]), 2
    skill = SkillAction("scoop", step, context, "scoop")
    recovery = RecoveryAction("recover", step, context)
    for leaf in (recovery, skill):
        leaf.tick_once()
        assert leaf.status is Status.SUCCESS
    assert scene.calls[0] == ("shake_pan", None)
    assert scene.calls[1][0] == "scoop" and np.allclose(scene.calls[1][1], [0.03, -0.02])


def test_recovery_is_skipped_before_the_first_attempt():
    step, scene = scoop_step(), RecordingScene()
    board = step_blackboard(py_trees.behaviours.Success(name="policy"), step, writes=("attempt",))
    board.attempt = 1
    recovery = RecoveryAction("recover", step, RunContext(scene=scene, eye=None))
    recovery.tick_once()
    assert recovery.status is Status.SUCCESS and scene.calls == []

