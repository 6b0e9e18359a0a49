"""True relations from a segmentation buffer."""

import numpy as np

from perception.hierarchy import Relation
from sims.ground_truth import true_relation


def masks():
    a = np.zeros((10, 10), bool)
    a[2:7, 2:7] = True
    b = np.zeros((10, 10), bool)
    b[4:9, 4:9] = True
    return a, b


def test_visible_a_in_the_overlap_is_one_way_up():
    a, b = masks()
    seen = np.where(a, 1, np.where(b, 2, 0))
    assert true_relation(seen, 1, a, 2, b) is Relation.ONE_WAY_UP


def test_both_seen_in_the_overlap_is_mutual():
    a, b = masks()
    seen = np.where(a, 1, np.where(b, 2, 0))
    seen[4, 4:7] = 2  # 3 of the 9 overlap pixels show B, 6 show A
    assert true_relation(seen, 1, a, 2, b) is Relation.MUTUAL


def test_a_single_edge_pixel_does_not_make_mutual():
    a, b = masks()
    seen = np.where(a, 1, np.where(b, 2, 0))
    seen[5, 5] = 2
    assert true_relation(seen, 1, a, 2, b) is Relation.ONE_WAY_UP


def test_overlap_hidden_by_a_third_body_has_no_truth():
    a, b = masks()
    seen = np.where(a, 1, np.where(b, 2, 0))
    seen[a & b] = 3
    assert true_relation(seen, 1, a, 2, b) is None


def test_disjoint_masks_are_independent():
    a, b = masks()
    b[:] = False
    b[9:, 9:] = True
    assert true_relation(np.zeros((10, 10), int), 1, a, 2, b) is Relation.INDEPENDENT
