"""The policy loops ticked with scripted children, as py_trees' own tests tick theirs: status
tick by tick, Θ and ε after every attempt, the bound on attempts, the sim-time timeout."""

from dataclasses import dataclass, replace

import numpy as np
import py_trees
import pytest
from py_trees.common import Status

from executive.board import step_blackboard
from executive.context import RunContext
from executive.decorators import PolicyLoop
from executive.policy import PolicyRule, policy_rules
from executive.specs import DeltaSpec, Source, StepSpec
from executive.templates import load_op_templates
from perception.hierarchy import Relation

pytestmark = pytest.mark.usefixtures("clean_blackboard")


@dataclass
class FakeWorld:
    """A world with only a clock (the loops read the time, nothing else)."""

    time_s: float = 0.0


class ScriptedAttempt(py_trees.behaviour.Behaviour):
    """Each attempt takes one RUNNING tick, then writes the scripted S and δ and ends."""

    def __init__(self, step, script):
        super().__init__("scripted attempt")
        self.script = list(script)
        self.blackboard = step_blackboard(self, step.id, writes=("relation", "delta_m", "delta_norm_m"))
        self.ticks_in_attempt = 0

    def initialise(self):
        self.ticks_in_attempt = 0

    def update(self):
        self.ticks_in_attempt += 1
        if self.ticks_in_attempt == 1:
            return Status.RUNNING
        relation, delta, status = self.script.pop(0)
        self.blackboard.relation = relation
        self.blackboard.delta_m = None if delta is None else np.array(delta)
        self.blackboard.delta_norm_m = None if delta is None else float(np.linalg.norm(delta))
        return status



def make_step(op_name, **params):
    template = load_op_templates()[op_name]
    values = {name: spec.default for name, spec in template.params.items()}
    values.update(params)
    return StepSpec(id="step", template=template, bindings={}, skill="s", recovery=None, params=values,
                    delta=DeltaSpec(), source=Source("test", 1, 1))


def tick_until_done(loop, context, max_ticks=100, seconds_per_tick=0.0):
    statuses = []
    for _ in range(max_ticks):
        loop.tick_once()
        statuses.append(loop.status)
        context.world.time_s += seconds_per_tick
        if loop.status is not Status.RUNNING:
            break
    return statuses


def test_alg1_updates_theta_by_each_delta_until_aligned():
    step = make_step("scoop", theta0=0.0, eta=0.5, max_attempts=5)
    context = RunContext(world=FakeWorld(), eye=None)
    script = [(Relation.INDEPENDENT, [0.08], Status.FAILURE), (Relation.ONE_WAY_DOWN, [0.03], Status.FAILURE),
              (Relation.ONE_WAY_DOWN, [0.01], Status.SUCCESS)]
    loop = PolicyLoop("loop", ScriptedAttempt(step, script), step, context)
    statuses = tick_until_done(loop, context)
    assert statuses == [Status.RUNNING] * 5 + [Status.SUCCESS]
    thetas = [(record["theta"], record.get("theta_next")) for record in loop.attempts]
    assert thetas == [([0.0], [-0.04]), ([-0.04], [-0.055]), ([-0.055], None)]
    assert [record["relation"] for record in loop.attempts] == ["independent", "one_way_down", "one_way_down"]


def test_alg1_keeps_theta_within_the_skills_bounds():
    """A δ of 40 cm (a region gone astray) would aim the blade off the table: Θ stops at the
    bound the skill's contract declares."""
    step = replace(make_step("scoop", theta0=0.0, eta=1.0, max_attempts=3), theta_bounds=(-0.15, 0.15))
    context = RunContext(world=FakeWorld(), eye=None)
    script = [(Relation.INDEPENDENT, [0.4], Status.FAILURE), (Relation.INDEPENDENT, [-0.1], Status.FAILURE),
              (Relation.ONE_WAY_DOWN, [0.0], Status.SUCCESS)]
    loop = PolicyLoop("loop", ScriptedAttempt(step, script), step, context)
    tick_until_done(loop, context)
    assert [record.get("theta_next") for record in loop.attempts] == [[-0.15], pytest.approx([-0.05]), None]


def test_alg2_steps_theta_by_epsilon_the_way_the_state_says():
    step = make_step("insert", theta0=-6.0, eta=0.0, epsilon0=3.0, eta_epsilon=0.5, epsilon_min=0.5)
    context = RunContext(world=FakeWorld(), eye=None)
    script = [(Relation.ONE_WAY_DOWN, None, Status.FAILURE), (Relation.ONE_WAY_UP, None, Status.FAILURE),
              (Relation.MUTUAL, None, Status.SUCCESS)]
    loop = PolicyLoop("loop", ScriptedAttempt(step, script), step, context)
    assert tick_until_done(loop, context)[-1] is Status.SUCCESS
    assert [(r["theta"], r["epsilon"]) for r in loop.attempts] == [([-6.0], 3.0), ([-3.0], 1.5), ([-4.5], 0.75)]


def test_loop_fails_when_attempts_run_out():
    step = make_step("scoop", max_attempts=3)
    context = RunContext(world=FakeWorld(), eye=None)
    script = [(Relation.INDEPENDENT, [0.05], Status.FAILURE)] * 4
    loop = PolicyLoop("loop", ScriptedAttempt(step, script), step, context)
    assert tick_until_done(loop, context)[-1] is Status.FAILURE
    assert len(loop.attempts) == 3
    assert loop.attempts[-1]["outcome"] == "no attempts left (3)"


def test_loop_fails_on_simulated_time_not_wall_time():
    step = make_step("scoop", max_attempts=50, timeout_s=10.0)
    context = RunContext(world=FakeWorld(), eye=None)
    script = [(Relation.INDEPENDENT, [0.05], Status.FAILURE)] * 50
    loop = PolicyLoop("loop", ScriptedAttempt(step, script), step, context)
    statuses = tick_until_done(loop, context, seconds_per_tick=2.0)
    assert statuses[-1] is Status.FAILURE
    assert "timed out after 10.0 s" in loop.attempts[-1]["outcome"]
    assert len(loop.attempts) == 3  # 2 ticks of 2 s per attempt: at 12 s the third ends it


def test_without_recovery_a_loop_makes_one_attempt():
    step = make_step("scoop", max_attempts=5)
    context = RunContext(world=FakeWorld(), eye=None, recovery=False)
    script = [(Relation.INDEPENDENT, [0.05], Status.FAILURE)] * 5
    loop = PolicyLoop("loop", ScriptedAttempt(step, script), step, context)
    assert tick_until_done(loop, context)[-1] is Status.FAILURE
    assert len(loop.attempts) == 1


def test_an_open_loop_attempt_is_carried_on_not_reached():
    step = make_step("scoop", max_attempts=5)
    context = RunContext(world=FakeWorld(), eye=None, recovery=False, open_loop=True)
    loop = PolicyLoop("loop", ScriptedAttempt(step, [(Relation.INDEPENDENT, [0.05], Status.SUCCESS)]), step,
                      context)
    assert tick_until_done(loop, context)[-1] is Status.SUCCESS
    assert [a["outcome"] for a in loop.attempts] == ["carried on (open loop)"]


def test_a_failed_skill_repeats_with_the_same_theta():
    step = make_step("scoop", theta0=0.2, max_attempts=2)
    context = RunContext(world=FakeWorld(), eye=None)
    script = [(None, None, Status.FAILURE), (Relation.ONE_WAY_DOWN, [0.0], Status.SUCCESS)]
    loop = PolicyLoop("loop", ScriptedAttempt(step, script), step, context)
    assert tick_until_done(loop, context)[-1] is Status.SUCCESS
    assert loop.attempts[0]["theta_next"] == [0.2]


def test_group_redoes_its_steps_and_their_loops_keep_what_they_learnt():
    from executive.decorators import GroupRetry
    from executive.specs import GroupSpec

    step = make_step("scoop", theta0=0.0, eta=1.0, max_attempts=2)
    context = RunContext(world=FakeWorld(), eye=None)
    script = [(Relation.INDEPENDENT, [0.05], Status.FAILURE), (Relation.INDEPENDENT, [0.02], Status.FAILURE),
              (Relation.ONE_WAY_DOWN, [0.0], Status.SUCCESS)]
    loop = PolicyLoop("loop", ScriptedAttempt(step, script), step, context)
    group = GroupRetry("group", py_trees.composites.Sequence("steps", memory=True, children=[loop]),
                       GroupSpec(id="serve", max_attempts=2, items=(step,), source=Source("t", 1, 1)), context)
    statuses = tick_until_done(group, context)
    assert statuses[-1] is Status.SUCCESS
    thetas = [record["theta"] for record in loop.attempts]
    assert thetas == [[0.0], [-0.05], [-0.07]]  # the restart went on from Θ = −0.07
    assert group.attempt == 2


def test_group_without_recovery_does_not_restart():
    from executive.decorators import GroupRetry
    from executive.specs import GroupSpec

    step = make_step("scoop", max_attempts=2)
    context = RunContext(world=FakeWorld(), eye=None, recovery=False)
    script = [(Relation.INDEPENDENT, [0.05], Status.FAILURE)] * 4
    loop = PolicyLoop("loop", ScriptedAttempt(step, script), step, context)
    group = GroupRetry("group", py_trees.composites.Sequence("steps", memory=True, children=[loop]),
                       GroupSpec(id="serve", max_attempts=3, items=(step,), source=Source("t", 1, 1)), context)
    assert tick_until_done(group, context)[-1] is Status.FAILURE
    assert group.attempt == 1 and len(loop.attempts) == 1


class CannotTellAttempt(ScriptedAttempt):
    """An attempt whose check could not tell S, saying why; δ as scripted (None: unmeasured)."""

    def __init__(self, step, script, reason="lid's region is lost"):
        super().__init__(step, script)
        self.reason = reason
        self.blackboard.register_key("cannot_tell", access=py_trees.common.Access.WRITE)

    def update(self):
        status = super().update()
        if status is not Status.RUNNING:
            self.blackboard.cannot_tell = self.reason if self.blackboard.relation is None else None
        return status


def test_a_miss_the_camera_could_not_tell_leaves_theta_and_epsilon_as_they_were():
    step = make_step("insert", theta0=-6.0, eta=0.5, epsilon0=3.0, eta_epsilon=0.5, epsilon_min=0.5)
    context = RunContext(world=FakeWorld(), eye=None)
    script = [(None, None, Status.FAILURE), (Relation.ONE_WAY_DOWN, None, Status.FAILURE),
              (Relation.MUTUAL, None, Status.SUCCESS)]
    loop = PolicyLoop("loop", CannotTellAttempt(step, script), step, context)
    assert tick_until_done(loop, context)[-1] is Status.SUCCESS
    first, second, _ = loop.attempts
    assert first["relation"] == "cannot_tell" and first["cannot_tell"] == "lid's region is lost"
    assert (first["theta_next"], first["epsilon_next"]) == ([-6.0], 3.0)  # nothing learnt from it
    assert (second["theta"], second["theta_next"], second["epsilon_next"]) == ([-6.0], [-3.0], 1.5)


def test_undecided_votes_over_two_seen_regions_teach_alg1_their_delta_but_not_alg2_which_reads_s():
    undecided = "the votes do not decide (0 px for A, 0 px for B of 5 usable)"
    scoop = make_step("scoop", theta0=0.0, eta=0.5, max_attempts=3)
    context = RunContext(world=FakeWorld(), eye=None)
    script = [(None, [0.06], Status.FAILURE), (Relation.ONE_WAY_DOWN, [0.01], Status.SUCCESS)]
    loop = PolicyLoop("loop", CannotTellAttempt(scoop, script, undecided), scoop, context)
    assert tick_until_done(loop, context)[-1] is Status.SUCCESS
    assert loop.attempts[0]["relation"] == "cannot_tell" and loop.attempts[0]["theta_next"] == [-0.03]
    insert = make_step("insert", theta0=-6.0, eta=0.5, epsilon0=3.0, eta_epsilon=0.5, epsilon_min=0.5)
    script = [(None, [0.06], Status.FAILURE), (Relation.MUTUAL, [0.0], Status.SUCCESS)]
    loop = PolicyLoop("loop", CannotTellAttempt(insert, script, undecided), insert, context)
    assert tick_until_done(loop, context)[-1] is Status.SUCCESS
    assert (loop.attempts[0]["theta_next"], loop.attempts[0]["epsilon_next"]) == ([-6.0], 3.0)


def test_a_policy_loop_runs_whatever_rule_its_template_names():
    """The update is the template's PolicyRule (a strategy): a rule of one's own — here one that
    halves Θ after every miss — drives the same loop as Alg. 1 and Alg. 2."""
    halve = PolicyRule("halve", "Θ ← Θ / 2 after a miss", (), 0,
                       lambda theta, epsilon, relation, delta, params: (theta / 2, epsilon))
    step = make_step("scoop", theta0=0.08, max_attempts=3)
    step = replace(step, template=replace(step.template, policy=halve))
    context = RunContext(world=FakeWorld(), eye=None)
    script = [(Relation.INDEPENDENT, [0.05], Status.FAILURE)] * 2 + [(Relation.ONE_WAY_DOWN, [0.0], Status.SUCCESS)]
    loop = PolicyLoop("loop", ScriptedAttempt(step, script), step, context)
    assert tick_until_done(loop, context)[-1] is Status.SUCCESS
    assert [a["theta"] for a in loop.attempts] == [[0.08], [0.04], [0.02]] and loop.ports["algorithm"] == "halve"


def test_the_shipped_rules_are_alg1_and_alg2_and_their_parameters_are_the_templates_own():
    rules = policy_rules()
    assert {"alg1", "alg2"} <= set(rules) and rules["alg2"].extra_theta == 1
    for template in load_op_templates().values():
        assert set(template.params) == set(template.policy.all_params)
