"""The paper's updates, exactly: Θ ← Θ − η·δ (Alg. 1); Θ ← Θ ± ε − η·δ, ε ← max(ε_min, η_ε·ε) (Alg. 2)."""

import numpy as np
import pytest

from executive.policy import alg1_update, alg2_update, goal_met
from perception.hierarchy import Relation


def test_alg1_moves_theta_against_delta():
    np.testing.assert_allclose(alg1_update(np.array([0.0, 0.1]), np.array([0.02, -0.04]), 0.5),
                               [-0.01, 0.12])


def test_alg1_without_delta_repeats_the_motion():
    np.testing.assert_array_equal(alg1_update(np.array([0.3]), None, 1.0), [0.3])


def test_alg2_paper_sequence_from_minus_six_degrees():
    """Θ0 = −6, ε0 = 3, η_ε = 0.5 (Experiment 1): d, u, d, then the goal."""
    theta, epsilon = np.array([-6.0]), 3.0
    history = []
    for relation in (Relation.ONE_WAY_DOWN, Relation.ONE_WAY_UP, Relation.ONE_WAY_DOWN):
        theta, epsilon = alg2_update(theta, epsilon, relation, None, 0.0, 0.5, 0.5)
        history.append((float(theta[0]), epsilon))
    assert history == [(-3.0, 1.5), (-4.5, 0.75), (-3.75, 0.5)]


def test_alg2_epsilon_never_drops_below_its_minimum():
    theta, epsilon = np.array([0.0]), 1.0
    for _ in range(5):
        theta, epsilon = alg2_update(theta, epsilon, Relation.ONE_WAY_UP, None, 0.0, 0.2, 0.5)
    assert epsilon == 0.2
    assert theta[0] == pytest.approx(-(1.0 + 0.5 + 0.25 + 0.2 + 0.2))


def test_alg2_mutual_or_independent_moves_only_by_delta():
    theta, epsilon = alg2_update(np.array([-6.0, 0.1]), 3.0, Relation.INDEPENDENT, np.array([0.04]), 0.5, 0.5, 0.5)
    np.testing.assert_allclose(theta, [-6.0, 0.08])
    assert epsilon == 1.5


@pytest.mark.parametrize("goal, relation, delta, met", [
    ("aligned", Relation.ONE_WAY_DOWN, 0.01, True),
    ("aligned", Relation.ONE_WAY_DOWN, 0.03, False),
    ("aligned", Relation.INDEPENDENT, 0.0, False),
    ("aligned", Relation.MUTUAL, None, True),
    ("apart", Relation.INDEPENDENT, 0.05, True),
    ("apart", Relation.INDEPENDENT, 0.01, False),
    ("apart", Relation.ONE_WAY_UP, 0.5, False),
])
def test_goal_tests_of_both_branches(goal, relation, delta, met):
    expected = Relation.MUTUAL if relation is Relation.MUTUAL else Relation.ONE_WAY_DOWN
    assert goal_met(goal, relation, expected, delta, 0.02) is met


@pytest.mark.parametrize("goal, delta, bound, met", [
    ("aligned", 0.010, 0.000, True),
    ("aligned", 0.010, 0.009, True),   # 19 mm < 20 mm
    ("aligned", 0.010, 0.011, False),  # 21 mm: it may be off by more than δ0
    ("apart", 0.030, 0.009, True),     # at least 21 mm apart
    ("apart", 0.030, 0.011, False),    # perhaps only 19 mm apart
])
def test_goals_count_the_bound_of_delta_against_themselves(goal, delta, bound, met):
    relation = Relation.ONE_WAY_DOWN if goal == "aligned" else Relation.INDEPENDENT
    assert goal_met(goal, relation, Relation.ONE_WAY_DOWN, delta, 0.02, bound) is met


@pytest.mark.parametrize("goal", ["aligned", "apart"])
def test_cannot_tell_reaches_no_goal(goal):
    assert goal_met(goal, None, None, None, 0.02) is False
