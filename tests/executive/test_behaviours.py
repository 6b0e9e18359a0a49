"""Leaf behaviours ticked on their own: a skill leaf runs its skill with the step's Θ, a recovery
leaf with the recovery skill's own defaults, and only before a retry."""

from dataclasses import dataclass, field

import numpy as np
import py_trees
import pytest
from py_trees.common import Status

from executive.behaviours import Condition, HierarchyCheck, RecoveryAction, SkillAction
from executive.board import step_blackboard
from executive.context import RunContext
from executive.eye import Observation
from executive.specs import DeltaSpec, Source, StepSpec
from executive.templates import load_op_templates
from perception.hierarchy import Relation
from skills.skill import SkillFeedback, SkillStatus

pytestmark = pytest.mark.usefixtures("clean_blackboard")


class OneTickSkill:
    def start(self):
        pass

    def step(self):
        return SkillFeedback(SkillStatus.SUCCEEDED, 1.0, "done", np.zeros(6))

    def cancel(self):
        pass


@dataclass
class RecordingWorld:
    calls: list = field(default_factory=list)

    def skill(self, name, theta=None):
        self.calls.append((name, theta))
        return OneTickSkill()



def scoop_step():
    template = load_op_templates()["scoop"]
    params = {name: spec.default for name, spec in template.params.items()}
    params["theta0"] = [0.02, -0.01]
    return StepSpec(id="step", template=template, bindings={}, skill="scoop", recovery="shake_pan",
                    params=params, delta=DeltaSpec(), source=Source("test", 1, 1))


def test_skill_runs_with_the_steps_theta_and_recovery_with_its_own_defaults():
    step, scene = scoop_step(), RecordingWorld()
    context = RunContext(world=scene, eye=None)
    board = step_blackboard(py_trees.behaviours.Success(name="policy"), step.id, writes=("theta", "attempt"))
    board.theta, board.attempt = np.array([0.03, -0.02]), 2
    skill = SkillAction("scoop", step, context, "scoop")
    recovery = RecoveryAction("recover", step, context)
    for leaf in (recovery, skill):
        leaf.tick_once()
        assert leaf.status is Status.SUCCESS
    assert scene.calls[0] == ("shake_pan", None)
    assert scene.calls[1][0] == "scoop" and np.allclose(scene.calls[1][1], [0.03, -0.02])


def test_recovery_is_skipped_before_the_first_attempt():
    step, scene = scoop_step(), RecordingWorld()
    board = step_blackboard(py_trees.behaviours.Success(name="policy"), step.id, writes=("attempt",))
    board.attempt = 1
    recovery = RecoveryAction("recover", step, RunContext(world=scene, eye=None))
    recovery.tick_once()
    assert recovery.status is Status.SUCCESS and scene.calls == []



@dataclass
class ClockedWorld:
    """A world with only a clock (the check reads the time, nothing else)."""

    time_s: float = 0.0


@dataclass
class ScriptedEye:
    """Gives the scripted observations in order and counts the looks."""

    observations: list
    mode: str = "tracked"
    looks: int = 0

    def check_pair(self, region_a, region_b, delta, label, expect=None):
        self.looks += 1
        return self.observations.pop(0)


def bound_scoop_step():
    step = scoop_step()
    return StepSpec(id=step.id, template=step.template, bindings={"A": "blade", "B": "egg", "C": "pan"},
                    skill=step.skill, recovery=None, params={**step.params, "delta0_m": 0.02},
                    delta=DeltaSpec(plane_z_m=0.0, components=("x",)), source=step.source)


def cannot_tell(reason="egg is not in view"):
    return Observation(None, None, None, None, None, cannot_tell=reason)


def seen(relation, delta_m, bound_m):
    return Observation(relation, None, np.array([delta_m]), abs(delta_m), None, delta_bound_m=bound_m)


def first_attempt(step):
    """What the policy loop writes before its child's first tick."""
    py_trees.blackboard.Blackboard.set(f"/{step.id}/attempt", 1)


def tick_check(check, scene, max_ticks=40, seconds_per_tick=0.05):
    statuses = []
    for _ in range(max_ticks):
        check.tick_once()
        statuses.append(check.status)
        scene.time_s += seconds_per_tick
        if check.status is not Status.RUNNING:
            break
    return statuses


def test_a_check_that_cannot_tell_looks_again_on_later_frames_then_decides():
    step, scene = bound_scoop_step(), ClockedWorld()
    eye = ScriptedEye([cannot_tell(), seen(Relation.ONE_WAY_DOWN, 0.005, 0.004)])
    context = RunContext(world=scene, eye=eye)
    check = HierarchyCheck("check", step, context)
    first_attempt(step)
    statuses = tick_check(check, scene)
    assert eye.looks == 2 and statuses[-1] is Status.SUCCESS
    assert statuses[:-1] == [Status.RUNNING] * (len(statuses) - 1)
    looks = [event for event in context.events if event["event"] == "check"]
    assert [(e["relation"], e["looking_again"]) for e in looks] == [("cannot_tell", True), ("one_way_down", False)]
    assert looks[1]["delta_bound_m"] == 0.004


def test_a_check_that_never_can_tell_fails_after_its_looks_with_the_reason():
    step, scene = bound_scoop_step(), ClockedWorld()
    eye = ScriptedEye([cannot_tell()] * 5)
    context = RunContext(world=scene, eye=eye)
    check = HierarchyCheck("check", step, context)
    first_attempt(step)
    assert tick_check(check, scene)[-1] is Status.FAILURE
    assert eye.looks == HierarchyCheck.LOOKS
    assert check.blackboard.cannot_tell == "egg is not in view" and check.blackboard.relation is None
    assert "cannot tell after 3 looks" in check.feedback_message


def test_an_aligned_reading_within_its_bound_of_delta0_is_a_miss():
    step, scene = bound_scoop_step(), ClockedWorld()
    eye = ScriptedEye([seen(Relation.ONE_WAY_DOWN, 0.015, 0.008)])  # 15 ± 8 mm against 20 mm
    check = HierarchyCheck("check", step, RunContext(world=scene, eye=eye))
    first_attempt(step)
    assert tick_check(check, scene) == [Status.FAILURE]
    assert check.blackboard.delta_bound_m == 0.008 and "15 ± 8 mm" in check.feedback_message


def test_an_open_loop_check_logs_a_miss_and_does_not_act_on_it():
    step, scene = bound_scoop_step(), ClockedWorld()
    eye = ScriptedEye([seen(Relation.INDEPENDENT, 0.09, 0.004)])
    context = RunContext(world=scene, eye=eye, recovery=False, open_loop=True)
    check = HierarchyCheck("check", step, context)
    first_attempt(step)
    assert tick_check(check, scene) == [Status.SUCCESS]
    (look,) = [event for event in context.events if event["event"] == "check"]
    assert look["relation"] == "independent" and look["goal_met"] is False
    assert check.blackboard.relation is Relation.INDEPENDENT
    assert check.feedback_message.endswith("open loop: not acted on")


def test_an_open_loop_condition_makes_a_fallback_act_and_is_passed_over_elsewhere():
    """The blind robot does every action: a check before a fallback's action counts as not met,
    a check that ends a sequence lets the sequence end as it would have."""
    step, scene = bound_scoop_step(), ClockedWorld()
    context = RunContext(world=scene, eye=ScriptedEye([seen(Relation.ONE_WAY_DOWN, 0.001, 0.001)] * 2),
                         recovery=False, open_loop=True)
    in_fallback, last = Condition("there already?", step, context), Condition("still there?", step, context)
    py_trees.composites.Selector("fallback", memory=True, children=[in_fallback, py_trees.behaviours.Success("act")])
    py_trees.composites.Sequence("steps", memory=True, children=[py_trees.behaviours.Success("act"), last])
    assert tick_check(in_fallback, scene) == [Status.FAILURE]
    assert tick_check(last, scene) == [Status.SUCCESS] and last.feedback_message.endswith("open loop: passed over")
