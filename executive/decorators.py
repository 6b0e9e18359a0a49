"""The paper's Alg. 1 and Alg. 2 as py_trees decorators: bounded policy loops.

py_trees' own Retry cannot change parameters between attempts and its Timeout reads the wall
clock, so these are written here, timed in simulated seconds.

Lifecycle: ``initialise`` (the loop starts) sets Θ ← Θ0, ε ← ε0, attempt ← 1 and an empty
record of attempts on the step's blackboard (restarted by an enclosing group, it keeps the Θ
and ε it had learnt, and the record). Each tick the child runs (recovery, skill, check); ``update`` then looks at it:

* RUNNING: RUNNING.
* SUCCESS: the check saw the goal (or, open loop, looked without deciding); the attempt is
  recorded and the loop SUCCEEDS.
* FAILURE: the attempt is recorded with the S and δ the check wrote (none if the skill itself
  failed), or why the camera could not tell. Θ (and ε) are updated — Alg. 1: Θ ← Θ − η·δ;
  Alg. 2: Θ ← Θ ± ε − η·δ by the state seen, ε ← max(ε_min, η_ε·ε) — unless the camera could
  not tell what the rule reads: S for Alg. 2, δ (a region lost or out of view) for either; the
  votes undecided over two regions seen, Alg. 1 still moves Θ by δ. Out of attempts or of
  time: the loop FAILS; otherwise the child is reset, and the loop stays RUNNING for the next
  attempt.
"""

from __future__ import annotations

import numpy as np
import py_trees
from py_trees.common import Status

from executive.board import step_blackboard
from executive.context import RunContext
from executive.specs import GroupSpec, StepSpec


class PolicyLoop(py_trees.decorators.Decorator):
    """The step's policy rule (its template's: Alg. 1, Alg. 2, or a registered one,
    executive.policy.PolicyRule) around its attempt."""

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, step: StepSpec,
                 context: RunContext) -> None:
        super().__init__(name=name, child=child)
        self.step, self.context = step, context
        self.rule = step.template.policy
        learnt_from = () if step.theta_from is None else tuple(
            f"/{step.theta_from}/{key}" for key in ("theta_learnt", "epsilon_learnt"))
        self.blackboard = step_blackboard(
            self, step.id, reads=learnt_from,
            writes=("theta", "epsilon", "attempt", "relation", "delta_m", "delta_norm_m", "delta_bound_m",
                    "cannot_tell", "attempts", "theta_learnt", "epsilon_learnt"))
        self._started_s = 0.0
        self._learnt: tuple[np.ndarray, float] | None = None
        # What a later step's ``theta0: {from: ...}`` starts from, even if this one never runs.
        self.blackboard.theta_learnt = np.atleast_1d(np.asarray(step.params["theta0"], float))
        self.blackboard.epsilon_learnt = float(step.params.get("epsilon0", 0.0))

    @property
    def ports(self) -> dict[str, str]:
        """What this node is given, as text: logged with the tree, exported as BT.CPP ports."""
        ports = {"step": self.step.id, "algorithm": self.rule.name, "max_attempts": str(self.max_attempts)}
        if self.step.theta_from is not None:
            ports["theta_from"] = self.step.theta_from
        return ports

    @property
    def max_attempts(self) -> int:
        return int(self.step.params["max_attempts"]) if self.context.recovery else 1

    def initialise(self) -> None:
        """Θ ← Θ0 and ε ← ε0 the first time — or the Θ and ε the step named by ``theta_from``
        learnt; a loop restarted by an enclosing group goes on from the Θ and ε it had learnt."""
        if self._learnt is None:
            # This loop published its own Θ0 and ε0 as learnt when it was built.
            source = self.step.theta_from or self.step.id
            self._learnt = (np.array(self.blackboard.get(f"/{source}/theta_learnt"), float),
                            float(self.blackboard.get(f"/{source}/epsilon_learnt")))
            self.blackboard.attempts = []
        self.blackboard.theta, self.blackboard.epsilon = self._learnt
        self.blackboard.attempt = 1
        self._clear_observation()
        self._started_s = self.context.now_s()

    def update(self) -> Status:
        status = self.decorated.status
        if status is Status.RUNNING:
            return Status.RUNNING
        bb = self.blackboard
        record = {"event": "attempt", "step": self.step.id, "attempt": bb.attempt,
                  "theta": bb.theta.tolist(), "epsilon": bb.epsilon,
                  "relation": "cannot_tell" if bb.cannot_tell else None if bb.relation is None else bb.relation.value,
                  "delta_m": None if bb.delta_m is None else np.asarray(bb.delta_m).tolist(),
                  "delta_bound_m": bb.delta_bound_m, "cannot_tell": bb.cannot_tell,
                  "time_s": self.context.now_s()}
        if status is Status.SUCCESS:
            self._publish(bb.theta, bb.epsilon)
            return self._end(record, "carried on (open loop)" if self.context.open_loop else "goal reached",
                             Status.SUCCESS)
        # A miss updates Θ even when the loop gives up: a group that restarts it goes on from there.
        # One the camera could not tell teaches what it measured: nothing if the rule reads S, or
        # if a region was lost; δ, if both regions were seen and the rule reads only δ.
        unread = bb.cannot_tell and (self.rule.reads_relation or bb.delta_m is None)
        theta, epsilon = (bb.theta, bb.epsilon) if unread else self._update(bb.theta, bb.epsilon)
        self._publish(theta, epsilon)
        record.update(theta_next=theta.tolist(), epsilon_next=epsilon)
        if bb.attempt >= self.max_attempts:
            return self._end(record, f"no attempts left ({self.max_attempts})", Status.FAILURE)
        if self.context.now_s() - self._started_s >= self.step.params["timeout_s"]:
            return self._end(record, f"timed out after {self.step.params['timeout_s']} s", Status.FAILURE)
        record.update(outcome="retry")
        self._log(record)
        bb.theta, bb.epsilon, bb.attempt = theta, epsilon, bb.attempt + 1
        self._clear_observation()
        self.decorated.stop(Status.INVALID)
        self.feedback_message = f"attempt {bb.attempt}: Θ = {np.round(theta, 4).tolist()}"
        return Status.RUNNING

    def _update(self, theta: np.ndarray, epsilon: float) -> tuple[np.ndarray, float]:
        """The rule's update, Θ kept within the skill's bounds: a δ measured on a region that
        went astray must not walk the aim off the table (the skill would refuse it anyway)."""
        bb = self.blackboard
        delta = None if bb.delta_m is None else np.asarray(bb.delta_m, float)
        theta, epsilon = self.rule.update(theta, epsilon, bb.relation, delta, self.step.params)
        if self.step.theta_bounds is not None:
            theta = np.clip(theta, *self.step.theta_bounds)
        return theta, epsilon

    def _publish(self, theta: np.ndarray, epsilon: float) -> None:
        """Keep Θ and ε as learnt, here and on the blackboard (``theta_learnt``, ``epsilon_learnt``)."""
        self._learnt = (theta, epsilon)
        self.blackboard.theta_learnt, self.blackboard.epsilon_learnt = theta.copy(), epsilon

    def _end(self, record: dict, outcome: str, status: Status) -> Status:
        record.update(outcome=outcome)
        self._log(record)
        self.feedback_message = f"{outcome} after {self.blackboard.attempt} attempt(s)"
        return status

    @property
    def attempts(self) -> list[dict]:
        """Every attempt so far: Θ and ε before, S and δ seen, the outcome, Θ and ε after."""
        return self.blackboard.attempts

    def _log(self, record: dict) -> None:
        self.blackboard.attempts = self.blackboard.attempts + [record]
        self.context.events.append(record)

    def _clear_observation(self) -> None:
        self.blackboard.relation = None
        self.blackboard.delta_m = None
        self.blackboard.delta_norm_m = None
        self.blackboard.delta_bound_m = None
        self.blackboard.cannot_tell = None


class GroupRetry(py_trees.decorators.Decorator):
    """Redoes a group of steps from its first when one of them fails, at most
    ``group.max_attempts`` times (once without recovery): the paper's "restart from Op.5" when
    the egg falls off the lifted spatula. The policy loops inside keep what they learnt."""

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, group: GroupSpec,
                 context: RunContext) -> None:
        super().__init__(name=name, child=child)
        self.group, self.context = group, context
        self.attempt = 1

    @property
    def ports(self) -> dict[str, str]:
        return {"group": self.group.id,
                "num_attempts": str(self.group.max_attempts if self.context.recovery else 1)}

    def initialise(self) -> None:
        self.attempt = 1

    def update(self) -> Status:
        status = self.decorated.status
        if status is not Status.FAILURE:
            return status
        limit = self.group.max_attempts if self.context.recovery else 1
        if self.attempt >= limit:
            self.feedback_message = f"failed {self.attempt} time(s); no attempts left"
            return Status.FAILURE
        self.context.events.append({"event": "group", "group": self.group.id, "attempt": self.attempt,
                                    "outcome": "restart", "time_s": self.context.now_s()})
        self.attempt += 1
        self.decorated.stop(Status.INVALID)
        self.feedback_message = f"restarting, attempt {self.attempt} of {limit}"
        return Status.RUNNING
