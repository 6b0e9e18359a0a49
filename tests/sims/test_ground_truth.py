"""True relations from a segmentation buffer."""

import numpy as np

from perception.hierarchy import Relation
from sims.ground_truth import true_relation, visible_in_overlap_px


def masks():
    """A and B overlap in rows and columns 8-15: an 8x8 overlap, 6x6 away from its edge."""
    a = np.zeros((24, 24), bool)
    a[2:16, 2:16] = True
    b = np.zeros((24, 24), bool)
    b[8:22, 8:22] = True
    return a, b


def painted(a, b, top):
    """Segmentation with ``top`` (1 for A, 2 for B) drawn over the other."""
    if top == 1:
        return np.where(a, 1, np.where(b, 2, 0))
    return np.where(b, 2, np.where(a, 1, 0))


def test_visible_a_in_the_overlap_is_one_way_up():
    a, b = masks()
    assert true_relation(painted(a, b, 1), 1, a, 2, b) is Relation.ONE_WAY_UP


def test_visible_b_in_the_overlap_is_one_way_down():
    a, b = masks()
    assert true_relation(painted(a, b, 2), 1, a, 2, b) is Relation.ONE_WAY_DOWN


def test_both_seen_inside_the_overlap_is_mutual():
    a, b = masks()
    seen = painted(a, b, 1)
    seen[9:12, 9:15] = 2  # B shows through over half the overlap, 3 px across; A over the rest
    assert true_relation(seen, 1, a, 2, b) is Relation.MUTUAL


def test_a_strip_two_pixels_across_inside_the_overlap_does_not_make_mutual():
    a, b = masks()
    seen = painted(a, b, 1)
    seen[10:12, 9:15] = 2  # B's edge pokes through A in a 2 px strip: interpenetration
    assert true_relation(seen, 1, a, 2, b) is Relation.ONE_WAY_UP


def test_the_hidden_body_along_the_overlap_edge_does_not_make_mutual():
    a, b = masks()
    seen = painted(a, b, 1)
    seen[8:16, 15] = 2  # a whole edge column of the overlap shows B: rasterisation, not contact
    assert true_relation(seen, 1, a, 2, b) is Relation.ONE_WAY_UP


def test_overlap_hidden_by_a_third_body_has_no_truth():
    a, b = masks()
    seen = painted(a, b, 1)
    seen[a & b] = 3
    assert true_relation(seen, 1, a, 2, b) is None


def test_disjoint_masks_are_independent():
    a, b = masks()
    b[:] = False
    b[20:, 20:] = True
    assert true_relation(np.zeros((24, 24), int), 1, a, 2, b) is Relation.INDEPENDENT


def test_visible_pixels_count_each_body_as_the_truth_does():
    a, b = masks()
    seen = painted(a, b, 1)
    seen[9:12, 9:15] = 2
    shows_a, shows_b = visible_in_overlap_px(seen, 1, a, 2, b)
    assert shows_b == 18  # the 3x6 patch of B
    assert shows_a == 36 - 18  # the rest of the 6x6 overlap away from its edge
    seen[10:12, 9:15] = 1  # B's patch narrowed to a 1 px row: too thin to count
    assert visible_in_overlap_px(seen, 1, a, 2, b)[1] == 0
    b[:] = False
    assert visible_in_overlap_px(seen, 1, a, 2, b) is None
