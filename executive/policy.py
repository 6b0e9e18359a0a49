"""The paper's policy updates and goal tests, as free functions, and the update rules policy
loops take (PolicyRule: Alg. 1, Alg. 2, and any a package registers).

Θ is the skill's policy parameter, a vector with one entry per δ component used (or one entry
when δ is not used); δ [m] is the misalignment parallel to the contact surface, δ = (x_B − x_A) − g.
A skill reads Θ as "aim short of B's nominal place by Θ", so Θ ← Θ − η·δ moves the aim onto B.
"""

from __future__ import annotations

import importlib.metadata
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from perception.hierarchy import Relation


def goal_met(goal: str, relation: Relation | None, expected: Relation | None, delta_norm_m: float | None,
             delta0_m: float, delta_bound_m: float = 0.0) -> bool:
    """Alg. 1/2's exit test, sure of itself: δ's bound b [m] counts against the goal.

    aligned: S is the expected relation and |δ| + b < δ0 (δ unmeasured counts as aligned).
    apart:   S is independent and |δ| − b > δ0 (the separating operations, Op.2 and Op.6).
    A relation of None (the camera cannot tell) reaches no goal.
    """
    if relation is None:
        return False
    if goal == "aligned":
        return relation is expected and (delta_norm_m is None or delta_norm_m + delta_bound_m < delta0_m)
    if goal == "apart":
        return relation is Relation.INDEPENDENT and (delta_norm_m is None or delta_norm_m - delta_bound_m > delta0_m)
    raise ValueError(f"unknown goal {goal!r}; valid: aligned, apart")


def accompanied(look_before: np.ndarray, look_after: np.ndarray, delta0_m: float,
                min_motion_m: float) -> tuple[bool, float, float, np.ndarray]:
    """Op.4's test (the paper confirms lifting so): B moved with A between two looks.

    look_before, look_after: A's and B's centres on the δ plane (2x3 [m, world]; NaN: not seen).
    Returns (accompanied, A's motion [m], B's lag [m], the lag vector (x, y) [m]): accompanied
    when A moved at least min_motion_m and B's displacement differs from A's by less than δ0.
    """
    moved_a, moved_b = look_after[0] - look_before[0], look_after[1] - look_before[1]
    lag = (moved_b - moved_a)[:2]
    lag_m = float(np.linalg.norm(lag)) if np.all(np.isfinite(lag)) else float("inf")
    moved_m = float(np.linalg.norm(moved_a[:2])) if np.all(np.isfinite(moved_a)) else 0.0
    return moved_m >= min_motion_m and lag_m < delta0_m, moved_m, lag_m, lag


def alg1_update(theta: np.ndarray, delta_m: np.ndarray | None, eta: float) -> np.ndarray:
    """Alg. 1, line 12: Θ ← Θ − η·δ. Without a measured δ, Θ stays (the motion is repeated)."""
    if delta_m is None or delta_m.size == 0:
        return theta.copy()
    return theta - eta * delta_m


def alg2_update(theta: np.ndarray, epsilon: float, relation: Relation | None,
                delta_m: np.ndarray | None, eta: float, epsilon_min: float,
                eta_epsilon: float, independent_step: float = 0.0) -> tuple[np.ndarray, float]:
    """Alg. 2, lines 7-10: one-way down (A under B) → Θ ← Θ + ε − η·δ; one-way up (A over B) →
    Θ ← Θ − ε − η·δ; then ε ← max(ε_min, η_ε·ε).

    Alg. 2 says nothing of S = independent — A's edge stubbed against B's and never got onto
    it. Ours steps Θ ← Θ + independent_step·ε then (0, the default, repeats as the paper would).

    Θ's first entry is the policy normal to the contact surface, which ε moves; the entries
    after it, one per δ component, are the aim parallel to it, which η·δ moves.
    """
    updated = theta.copy()
    if relation is Relation.ONE_WAY_DOWN:
        updated[0] += epsilon
    elif relation is Relation.ONE_WAY_UP:
        updated[0] -= epsilon
    elif relation is Relation.INDEPENDENT:
        updated[0] += independent_step * epsilon
    if delta_m is not None and delta_m.size:
        updated[1:] -= eta * delta_m
    return updated, max(epsilon_min, eta_epsilon * epsilon)


@dataclass(frozen=True)
class PolicyRule:
    """A policy loop's update rule, as an operation template names it (``algorithm:``).

    params: what the rule reads beyond LOOP_PARAMS (the template gives their defaults and
    bounds); extra_theta: Θ entries before δ's (Alg. 2: one, normal to the contact surface);
    update(Θ, ε, S, δ, params) → (Θ, ε) after a miss, δ None when unmeasured; reads_relation:
    whether the update needs S — where the camera saw both regions but could not tell S, a rule
    that does not (Alg. 1) still learns from δ, and one that does is not run at all.
    """

    name: str
    summary: str
    params: tuple[str, ...]
    extra_theta: int
    update: Callable[[np.ndarray, float, Relation | None, np.ndarray | None, Mapping[str, Any]],
                     tuple[np.ndarray, float]]
    reads_relation: bool = True

    @property
    def all_params(self) -> tuple[str, ...]:
        return LOOP_PARAMS + self.params


# What every policy loop reads: Θ0, η, δ0, and its bounds in attempts and simulated time.
LOOP_PARAMS = ("theta0", "eta", "delta0_m", "max_attempts", "timeout_s")

ALG1 = PolicyRule("alg1", "Alg. 1: Θ ← Θ − η·δ after a miss", (), 0,
                  lambda theta, epsilon, relation, delta, params: (alg1_update(theta, delta, params["eta"]), epsilon),
                  reads_relation=False)
ALG2 = PolicyRule("alg2", "Alg. 2: Θ ← Θ ± ε − η·δ by the state seen, ε ← max(ε_min, η_ε·ε)",
                  ("epsilon0", "epsilon_min", "eta_epsilon", "independent_step"), 1,
                  lambda theta, epsilon, relation, delta, params: alg2_update(
                      theta, epsilon, relation, delta, params["eta"], params["epsilon_min"], params["eta_epsilon"],
                      params["independent_step"]))
ENTRY_POINT_GROUP = "contact_executive.policies"


def policy_rules() -> dict[str, PolicyRule]:
    """Alg. 1 and Alg. 2, and the rules installed packages expose through the
    ``contact_executive.policies`` entry-point group (each names a PolicyRule; the built-in
    names cannot be replaced)."""
    rules = {rule.name: rule for rule in (ALG1, ALG2)}
    for point in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
        rule = point.load()
        if not isinstance(rule, PolicyRule):
            raise TypeError(f"entry point {point.name!r} ({point.value}) is not a PolicyRule")
        rules.setdefault(rule.name, rule)
    return rules
