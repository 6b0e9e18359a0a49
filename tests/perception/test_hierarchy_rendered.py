"""The hierarchy estimator on PyBullet renders, truth from the segmentation buffer.

Each perturbation a real camera and tracker bring is tried on its own, then all together. The
cases are seeded, so the counts below are exact for this code; they are bounds, not equalities,
so that a better estimator still passes.
"""

import dataclasses

import numpy as np
import pytest

from perception.hierarchy import Relation, estimate_hierarchy
from sims.sheet_pairs import ALL_PERTURBATIONS, CLEAN, LOOK_CLASSES, SheetPairRenderer

CASES_PER_RELATION = 5
SINGLE_PERTURBATIONS = {
    "clean": CLEAN,
    "noise": dataclasses.replace(CLEAN, noise_sigma=ALL_PERTURBATIONS.noise_sigma),
    "template_light": dataclasses.replace(CLEAN, template_light=ALL_PERTURBATIONS.template_light),
    "misregistration": dataclasses.replace(CLEAN, misregistration_px=2),
    "texture": dataclasses.replace(CLEAN, textured=True),
    "occluder": dataclasses.replace(CLEAN, occluder=True),
}


@pytest.fixture(scope="module")
def renderer():
    with SheetPairRenderer() as sheet_renderer:
        yield sheet_renderer


def render_set(renderer, perturbations, seed):
    rng = np.random.default_rng(seed)
    cases = [renderer.render_case(rng, relation, perturbations)
             for relation in Relation for _ in range(CASES_PER_RELATION)]
    return [case for case in cases if case.truth is not None]


@pytest.mark.parametrize("name", SINGLE_PERTURBATIONS)
def test_each_perturbation_alone_keeps_every_relation(renderer, name):
    cases = render_set(renderer, SINGLE_PERTURBATIONS[name], seed=11)
    assert len(cases) >= 4 * CASES_PER_RELATION - 1
    wrong = [(case.truth, estimate_hierarchy(case.image, case.view_a, case.view_b).relation)
             for case in cases]
    wrong = [pair for pair in wrong if pair[0] is not pair[1]]
    assert wrong == []


def test_clean_scenes_show_the_relation_they_were_built_for(renderer):
    cases = render_set(renderer, CLEAN, seed=12)
    assert all(case.truth is case.designed for case in cases)


def test_all_perturbations_together_at_least_95_percent(renderer):
    cases = render_set(renderer, ALL_PERTURBATIONS, seed=13) + \
        render_set(renderer, ALL_PERTURBATIONS, seed=14)
    right = sum(estimate_hierarchy(c.image, c.view_a, c.view_b).relation is c.truth for c in cases)
    assert right >= 0.95 * len(cases)


@pytest.mark.parametrize("index, name", list(enumerate(LOOK_CLASSES)))
def test_every_look_class_is_named_right_where_the_truth_is_there_to_be_seen(renderer, index, name):
    """Printed paper on a near shade, one colour in two textures, photographs: with every
    perturbation, each case whose truth shows at least 45 px a side is named right, but for at
    most one a class that the estimator says it cannot tell (a sheet lit unlike its neighbour
    with too few of its own pixels to measure it, matched to a tolerance borrowed from the
    other: nothing it shows passes for it). bench/hierarchy.py has the rates over many more."""
    perturbations = dataclasses.replace(ALL_PERTURBATIONS, textured=False)
    rng = np.random.default_rng([31, index])
    cases = [renderer.render_case(rng, relation, perturbations, LOOK_CLASSES[name])
             for relation in Relation for _ in range(4)]
    clear = [case for case in cases if case.clear(45)]
    assert len(clear) >= 14
    named = [(case.truth, estimate_hierarchy(case.image, case.view_a, case.view_b)) for case in clear]
    assert [(truth, result.relation) for truth, result in named
            if result.conclusive and result.relation is not truth] == []
    assert sum(not result.conclusive for _, result in named) <= 1
