"""Leaf behaviours of an operation's tree: skills, recovery, looks and checks.

Lifecycle (py_trees): ``initialise`` when a leaf starts (first tick, or again after a reset),
``update`` once per tick, ``terminate`` when it ends or is interrupted. A skill leaf advances its
skill by one control period per tick, never more, so a tick never blocks; the runner steps the
world between ticks. Check leaves ask perception (executive.eye) — never the simulator's state.

Every leaf of a step reads and writes that step's blackboard namespace ``/<step id>``:
theta, epsilon, attempt, attempts (written by the policy loop), relation, delta_m, delta_norm_m,
delta_bound_m, cannot_tell, look_before (written by checks and looks).
"""

from __future__ import annotations

import numpy as np
import py_trees
from py_trees.common import Status

from executive.board import step_blackboard
from executive.context import RunContext
from executive.policy import accompanied, goal_met
from executive.specs import ConditionSpec, StepSpec
from skills.skill import Skill, SkillStatus

_SKILL_STATUS = {SkillStatus.RUNNING: Status.RUNNING, SkillStatus.SUCCEEDED: Status.SUCCESS,
                 SkillStatus.FAILED: Status.FAILURE}


def theta_argument(theta: np.ndarray):
    """Θ as the skill takes it: a number when it has one entry."""
    return float(theta[0]) if theta.size == 1 else theta.copy()


def _pair_ports(step: StepSpec | ConditionSpec) -> dict[str, str]:
    """The step and the two regions its check looks at (roles A, B of the template's pair)."""
    region_a, region_b = (step.bindings[role] for role in step.template.check.pair)
    return {"step": step.id, "A": region_a, "B": region_b}


class SkillAction(py_trees.behaviour.Behaviour):
    """Runs a scene skill with the step's current Θ. Ports: the step's ``skill``."""

    def __init__(self, name: str, step: StepSpec, context: RunContext, skill_name: str,
                 takes_theta: bool = True) -> None:
        super().__init__(name)
        self.step, self.context, self.skill_name = step, context, skill_name
        self.takes_theta = takes_theta
        self.blackboard = step_blackboard(self, step.id, reads=("theta",))
        self.skill: Skill | None = None

    @property
    def ports(self) -> dict[str, str]:
        """What this node is given, as text: logged with the tree, exported as BT.CPP ports."""
        return {"step": self.step.id, "skill": self.skill_name}

    def initialise(self) -> None:
        if self.takes_theta:
            self.skill = self.context.world.skill(self.skill_name, theta_argument(np.atleast_1d(self.blackboard.theta)))
        else:
            self.skill = self.context.world.skill(self.skill_name)
        self.skill.start()

    def update(self) -> Status:
        assert self.skill is not None, "initialise starts the skill before the first update"
        feedback = self.skill.step()
        self.feedback_message = feedback.message
        return _SKILL_STATUS[feedback.status]

    def terminate(self, new_status: Status) -> None:
        if new_status is Status.INVALID and self.skill is not None and self.status is Status.RUNNING:
            self.skill.cancel()


class RecoveryAction(SkillAction):
    """The step's recovery skill, with its own defaults, before every attempt but the first;
    succeeds at once otherwise."""

    def __init__(self, name: str, step: StepSpec, context: RunContext) -> None:
        super().__init__(name, step, context, step.recovery or "", takes_theta=False)
        self.attempt_board = step_blackboard(self, step.id, reads=("attempt",))
        self._skip = True

    def initialise(self) -> None:
        self._skip = self.step.recovery is None or not self.context.recovery or self.attempt_board.attempt <= 1
        if not self._skip:
            super().initialise()

    def update(self) -> Status:
        if self._skip:
            self.feedback_message = "no recovery before the first attempt" if self.step.recovery else "no recovery"
            return Status.SUCCESS
        return super().update()


class Look(py_trees.behaviour.Behaviour):
    """Remembers where the check's pair is now, on the contact plane (for an accompany check)."""

    def __init__(self, name: str, step: StepSpec, context: RunContext) -> None:
        super().__init__(name)
        self.step, self.context = step, context
        self.blackboard = step_blackboard(self, step.id, writes=("look_before",))

    @property
    def ports(self) -> dict[str, str]:
        return _pair_ports(self.step)

    def update(self) -> Status:
        region_a, region_b = (self.step.bindings[role] for role in self.step.template.check.pair)
        self.blackboard.look_before = self.context.eye.centroids_on_plane(
            region_a, region_b, self.step.delta.plane_z_m)
        self.context.events.append({"event": "look", "step": self.step.id, "pair": [region_a, region_b]})
        self.feedback_message = f"{region_a} and {region_b} located"
        return Status.SUCCESS


class HierarchyCheck(py_trees.behaviour.Behaviour):
    """SUCCESS when the camera shows the operation's goal: the expected relation of the pair
    with |δ| + its bound < δ0 (aligned), or independent with |δ| − its bound > δ0 (apart).
    Writes S, δ and its bound either way.

    When the camera cannot tell (a region out of view or lost, votes that do not decide), it
    looks again on fresh frames LOOK_AGAIN_S apart, RUNNING in between, at most LOOKS times in
    all; then it FAILS with ``cannot_tell`` written and S left empty — δ too when a region is out
    of view or lost, measured when both are seen — which the policy loop counts as a miss that
    teaches Θ only what δ does, and only a rule that does not read S (Alg. 1).
    """

    LOOKS = 3
    LOOK_AGAIN_S = 0.2

    def __init__(self, name: str, step: StepSpec | ConditionSpec, context: RunContext) -> None:
        super().__init__(name)
        self.step, self.context = step, context
        self.blackboard = step_blackboard(self, step.id, reads=("attempt",),
                                          writes=("relation", "delta_m", "delta_norm_m", "delta_bound_m",
                                                  "cannot_tell"))
        self._looks = 0
        self._next_look_s = 0.0

    @property
    def ports(self) -> dict[str, str]:
        check = self.step.template.check
        return {**_pair_ports(self.step), "expect": check.expect.value if check.expect else "",
                "goal": check.goal, "delta0_m": str(self.step.params["delta0_m"])}

    def initialise(self) -> None:
        self._looks = 0
        self._next_look_s = self.context.now_s()

    def update(self) -> Status:
        if self.context.now_s() < self._next_look_s:
            return Status.RUNNING
        check = self.step.template.check
        region_a, region_b = (self.step.bindings[role] for role in check.pair)
        self._looks += 1
        look = f" look {self._looks}" if self._looks > 1 else ""
        label = f"{self.step.id} #{self.attempt}{look}: {region_a} vs {region_b}"
        observation = self.context.eye.check_pair(region_a, region_b, self.step.delta, label, check.expect)
        met = goal_met(check.goal, observation.relation, check.expect, observation.delta_norm_m,
                       self.step.params["delta0_m"], observation.delta_bound_m)
        looking_again = observation.cannot_tell is not None and self._looks < self.LOOKS
        self._record(observation, region_a, region_b, met, looking_again)
        if looking_again:
            self._next_look_s = self.context.now_s() + self.LOOK_AGAIN_S
            self.feedback_message = f"cannot tell ({observation.cannot_tell}): looking again"
            return Status.RUNNING
        bb = self.blackboard
        bb.cannot_tell = observation.cannot_tell
        bb.relation = observation.relation
        bb.delta_m = observation.delta_m
        bb.delta_norm_m, bb.delta_bound_m = observation.delta_norm_m, observation.delta_bound_m
        want = check.expect.value if check.expect else check.goal
        if observation.cannot_tell:
            self.feedback_message = f"cannot tell after {self._looks} looks: {observation.cannot_tell} (want {want})"
        else:
            delta_text = "" if observation.delta_norm_m is None else \
                f", |δ| = {observation.delta_norm_m * 1e3:.0f} ± {observation.delta_bound_m * 1e3:.0f} mm"
            assert observation.relation is not None  # a relation whenever the camera could tell
            self.feedback_message = f"S = {observation.relation.value}{delta_text} (want {want})"
        return self._decided(met)

    @property
    def attempt(self) -> int:
        """The policy loop's attempt this check judges."""
        return int(self.blackboard.attempt)

    def _decided(self, met: bool) -> Status:
        return _decided(self.context, met, self)

    def _record(self, observation, region_a: str, region_b: str, met: bool, looking_again: bool) -> None:
        check, result = self.step.template.check, observation.result
        evidence = None if result is None else {
            "overlap_px": result.overlap_px, "votes_a_px": result.votes_a_px, "votes_b_px": result.votes_b_px,
            "ignored_px": result.ignored_px, "conclusive": result.conclusive}
        self.context.events.append({
            "event": "check", "step": self.step.id, "attempt": self.attempt, "look": self._looks,
            "pair": [region_a, region_b],
            "relation": "cannot_tell" if observation.relation is None else observation.relation.value,
            "cannot_tell": observation.cannot_tell, "looking_again": looking_again,
            "expected": None if check.expect is None else check.expect.value, "goal": check.goal,
            "delta_m": None if observation.delta_m is None else observation.delta_m.tolist(),
            "delta_bound_m": observation.delta_bound_m,
            "goal_met": met, "evidence": evidence, "frame": observation.frame_path,
            "regions": self.context.eye.mode})


class Condition(HierarchyCheck):
    """A ``check:`` item: the operation's check on its own, with no skill or policy loop around
    it — SUCCESS when the camera shows the goal now, FAILURE when it does not or cannot tell
    (after the same looks again). In an open-loop run it is logged and the blind robot does
    every action: in a fallback it counts as not met (the fallback's action runs), elsewhere it
    is passed over (the steps after it run; the run vouches for nothing either way)."""

    @property
    def attempt(self) -> int:
        return 1

    def _decided(self, met: bool) -> Status:
        if self.context.open_loop:
            if isinstance(self.parent, py_trees.composites.Selector):
                self.feedback_message += " — open loop: counted as not met"
                return Status.FAILURE
            self.feedback_message += " — open loop: passed over"
            return Status.SUCCESS
        return Status.SUCCESS if met else Status.FAILURE


class AccompanyCheck(py_trees.behaviour.Behaviour):
    """Op.4's check, as the paper confirms lifting: B moved with A since the step's look.

    SUCCESS when A moved at least ``min_motion_m`` and B's displacement differs from A's by less
    than δ0 [m]. δ is B's displacement minus A's.
    """

    min_motion_m = 0.02

    def __init__(self, name: str, step: StepSpec, context: RunContext) -> None:
        super().__init__(name)
        self.step, self.context = step, context
        self.blackboard = step_blackboard(self, step.id, reads=("attempt", "look_before"),
                                          writes=("relation", "delta_m", "delta_norm_m", "cannot_tell"))

    @property
    def ports(self) -> dict[str, str]:
        return {**_pair_ports(self.step), "delta0_m": str(self.step.params["delta0_m"])}

    def update(self) -> Status:
        region_a, region_b = (self.step.bindings[role] for role in self.step.template.check.pair)
        after = self.context.eye.centroids_on_plane(region_a, region_b, self.step.delta.plane_z_m)
        went_with, moved_m, lag_m, lag = accompanied(self.blackboard.look_before, after,
                                                     self.step.params["delta0_m"], self.min_motion_m)
        unseen = [region for region, point in zip((region_a, region_b), after) if not np.all(np.isfinite(point))]
        cannot_tell = f"{' and '.join(unseen)} not in view" if unseen else None
        met = cannot_tell is None and went_with
        self.blackboard.cannot_tell = cannot_tell
        self.blackboard.relation = None
        self.blackboard.delta_m = np.zeros(0)
        self.blackboard.delta_norm_m = lag_m
        self.context.events.append({
            "event": "check", "step": self.step.id, "attempt": self.blackboard.attempt,
            "pair": [region_a, region_b],
            "relation": "cannot_tell" if cannot_tell else "accompanied" if met else "left_behind",
            "cannot_tell": cannot_tell, "expected": "accompanied", "goal": "accompany",
            "delta_m": np.nan_to_num(lag[:2], nan=0.0, posinf=0.0, neginf=0.0).tolist(),
            "goal_met": met, "moved_a_m": moved_m, "frame": None, "regions": self.context.eye.mode})
        self.feedback_message = (f"{region_a} moved {moved_m * 1e3:.0f} mm, {region_b} lagged "
                                 f"{lag_m * 1e3:.0f} mm" + (" (moved with it)" if met else ""))
        return _decided(self.context, met, self)


def _decided(context: RunContext, met: bool, check: py_trees.behaviour.Behaviour) -> Status:
    """A check's status: SUCCESS when its goal is met — or always in an open-loop run, where
    what the camera saw is logged but not acted on (the feedback says so)."""
    if context.open_loop:
        check.feedback_message += " — open loop: not acted on"
        return Status.SUCCESS
    return Status.SUCCESS if met else Status.FAILURE
