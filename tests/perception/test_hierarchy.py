"""The hierarchy estimator on synthetic frames: the four relations, each robustness case on its
own, the evidence it reports, and the errors bad input gets."""

import dataclasses

import numpy as np
import pytest

from perception import surroundings, template_fit
from perception.hierarchy import HierarchyParams, ObjectView, PixelLabel, Relation, estimate_hierarchy
from tests.perception.synthetic import (
    ARM_RGB,
    GREEN_RGB,
    RED_RGB,
    compose,
    flat_view,
    rectangle,
    shifted,
    striped_view,
    with_noise,
)

RED_SHEET = flat_view(rectangle(20, 80, 20, 100), RED_RGB)
GREEN_SHEET = flat_view(rectangle(50, 110, 60, 140), GREEN_RGB)


def file_in_folder() -> tuple[np.ndarray, ObjectView, ObjectView]:
    """Red file A half inside green folder B: B's front covers A's lower part, A covers B's lip."""
    folder_back = flat_view(rectangle(50, 110, 40, 140), GREEN_RGB)
    folder_front = flat_view(rectangle(65, 110, 40, 140), GREEN_RGB)
    file_a = flat_view(rectangle(20, 90, 60, 120), RED_RGB)
    image = compose(folder_back, file_a, folder_front)
    return image, file_a, folder_back


@pytest.mark.parametrize("paint_order, expected", [
    ((GREEN_SHEET, RED_SHEET), Relation.ONE_WAY_UP),
    ((RED_SHEET, GREEN_SHEET), Relation.ONE_WAY_DOWN),
])
def test_one_way_relation_follows_which_sheet_is_painted_last(paint_order, expected):
    result = estimate_hierarchy(compose(*paint_order), RED_SHEET, GREEN_SHEET)
    assert result.relation is expected
    assert result.conclusive


def test_disjoint_regions_are_independent_without_reading_pixels():
    apart = flat_view(rectangle(90, 115, 110, 155), GREEN_RGB)
    result = estimate_hierarchy(compose(RED_SHEET, apart), RED_SHEET, apart)
    assert result.relation is Relation.INDEPENDENT
    assert result.overlap_px == 0 and result.labels is None


def test_file_half_inside_folder_is_mutual():
    image, file_a, folder_b = file_in_folder()
    result = estimate_hierarchy(image, file_a, folder_b)
    assert result.relation is Relation.MUTUAL
    assert result.votes_a_px > 0 and result.votes_b_px > 0


def test_a_strip_along_a_region_too_big_at_one_end_does_not_make_mutual_conclusive():
    """A green sleeve wholly over a red card, its region 4 px too long at its left end (a tracked
    region off at the far end, as sleeve_over_card seed 715's): trusted to 1 px, the card's 3 px
    beside the sleeve, inside the sleeve's region, pass for the card over it. Asking each side
    to show, in as many votes as a side needs, deeper than 3 px inside the other's region, the
    verdict is not conclusive; a file over a folder's lip 15 px deep still is."""
    card = flat_view(rectangle(30, 90, 20, 120), RED_RGB)
    sleeve = flat_view(rectangle(20, 100, 60, 150), GREEN_RGB)
    sleeve_region = flat_view(rectangle(20, 100, 56, 150), GREEN_RGB)
    image = compose(card, sleeve)
    trusting = HierarchyParams(boundary_margin_px=1)
    strict = dataclasses.replace(trusting, mutual_depth_px=3)
    fooled = estimate_hierarchy(image, sleeve_region, card, trusting)
    assert fooled.relation is Relation.MUTUAL and fooled.conclusive
    assert not estimate_hierarchy(image, sleeve_region, card, strict).conclusive
    assert estimate_hierarchy(image, sleeve, card, strict).relation is Relation.ONE_WAY_UP
    folder_image, file_a, folder_b = file_in_folder()
    inside = estimate_hierarchy(folder_image, file_a, folder_b, strict)
    assert inside.relation is Relation.MUTUAL and inside.conclusive


def test_a_region_too_big_at_one_end_is_judged_for_depth_as_given_not_only_as_its_shift_moves_it():
    """The sleeve's region 4 px too long at its mouth and 1 px too long at its far end: the
    outline's shift moves it 1 px toward the card, and then the card's strip beside the mouth
    lies 4 px inside the moved region. A region too big at one end is not off by a translation:
    the strip must lie deep inside the region as given too, and it does not."""
    card = flat_view(rectangle(30, 90, 20, 120), RED_RGB)
    sleeve = flat_view(rectangle(20, 100, 60, 150), GREEN_RGB)
    sleeve_region = flat_view(rectangle(20, 100, 56, 151), GREEN_RGB)
    strict = HierarchyParams(boundary_margin_px=1, mutual_depth_px=3)
    result = estimate_hierarchy(compose(card, sleeve), sleeve_region, card, strict)
    assert result.shift_a_yx == (0, 1)  # the region moved a pixel to its left, over the strip
    assert result.relation is Relation.MUTUAL and not result.conclusive


def test_hidden_masks_say_which_part_of_each_region_the_other_covers():
    image, file_a, folder_b = file_in_folder()
    hidden_a, hidden_b = estimate_hierarchy(image, file_a, folder_b).hidden_masks(image.shape[:2])
    under_the_front = rectangle(67, 88, 62, 118)  # the file under the folder's front, margins off
    over_the_lip = rectangle(52, 63, 62, 118)  # the file over the folder's lip
    assert hidden_a[under_the_front].all() and not hidden_a[over_the_lip].any()
    assert hidden_b[over_the_lip].all() and not hidden_b[under_the_front].any()
    assert not (hidden_a | hidden_b)[~(file_a.mask & folder_b.mask)].any()


def test_swapping_the_pair_swaps_up_and_down():
    image = compose(GREEN_SHEET, RED_SHEET)
    assert estimate_hierarchy(image, GREEN_SHEET, RED_SHEET).relation is Relation.ONE_WAY_DOWN


def test_every_overlap_pixel_is_either_a_vote_or_ignored_with_a_reason():
    image, file_a, folder_b = file_in_folder()
    image = with_noise(image, np.random.default_rng(0), 8.0)
    result = estimate_hierarchy(image, file_a, folder_b)
    assert result.overlap_px == np.count_nonzero(file_a.mask & folder_b.mask)
    assert result.votes_a_px + result.votes_b_px + sum(result.ignored_px.values()) == result.overlap_px
    labels = result.label_image(image.shape[:2])
    assert np.count_nonzero(labels == PixelLabel.VOTE_A) == result.votes_a_px
    assert not np.any(labels[~(file_a.mask & folder_b.mask)])


def test_contact_along_an_edge_within_the_margin_is_independent():
    touching = flat_view(rectangle(20, 80, 98, 150), GREEN_RGB)  # 2 px of overlap
    result = estimate_hierarchy(compose(RED_SHEET, touching), RED_SHEET, touching)
    assert result.overlap_px > 0 and result.usable_px == 0
    assert result.relation is Relation.INDEPENDENT and result.conclusive


def test_an_overlap_too_small_to_judge_is_not_called_independent():
    """An 8x8 corner of overlap: wider than both margins, 16 usable pixels — a real overlap (A
    shows over it), too small for a side's votes. Once "contact": independent, conclusive."""
    corner = flat_view(rectangle(72, 130, 92, 150), GREEN_RGB)
    result = estimate_hierarchy(compose(corner, RED_SHEET), RED_SHEET, corner)
    assert 0 < result.usable_px < HierarchyParams().min_overlap_px
    assert not result.conclusive


@pytest.mark.parametrize("seed", range(5))
def test_sensor_noise_of_sigma_8_keeps_one_way(seed):
    rng = np.random.default_rng(seed)
    image = with_noise(compose(GREEN_SHEET, RED_SHEET), rng, 8.0)
    assert estimate_hierarchy(image, RED_SHEET, GREEN_SHEET).relation is Relation.ONE_WAY_UP


def test_literal_every_pixel_rule_breaks_where_ours_holds():
    """The motivation, checked: with regions 2 px off, some overlap pixel shows the hidden sheet,
    so the paper's 'for all p' rule cannot call the pair one-way."""
    image = compose(GREEN_SHEET, RED_SHEET)
    a, b = shifted(RED_SHEET, 2, 2), shifted(GREEN_SHEET, -2, -2)
    overlap = a.mask & b.mask
    pixels = image[overlap].astype(int)
    nearer_b = (np.abs(pixels - b.appearance[overlap]).sum(1)
                < np.abs(pixels - a.appearance[overlap]).sum(1))
    assert nearer_b.any()
    assert estimate_hierarchy(image, a, b).relation is Relation.ONE_WAY_UP


@pytest.mark.parametrize("gain_rgb", [(0.7, 0.7, 0.7), (1.3, 1.2, 1.1), (1.0, 0.85, 0.7)])
def test_scene_lit_differently_from_templates_keeps_mutual(gain_rgb):
    image, file_a, folder_b = file_in_folder()
    relit = np.clip(image * np.array(gain_rgb), 0, 255).astype(np.uint8)
    result = estimate_hierarchy(relit, file_a, folder_b)
    assert result.relation is Relation.MUTUAL
    np.testing.assert_allclose(result.gain_a, gain_rgb, atol=0.05)


def test_without_light_gain_the_relit_scene_would_not_match():
    """A strong cast with no gain fitting: pixels fall outside match_tolerance and stop voting."""
    image = compose(GREEN_SHEET, RED_SHEET)
    relit = np.clip(image * np.array([0.6, 0.6, 0.6]), 0, 255).astype(np.uint8)
    fitted = estimate_hierarchy(relit, RED_SHEET, GREEN_SHEET)
    unfitted = estimate_hierarchy(relit, RED_SHEET, GREEN_SHEET,
                                  HierarchyParams(gain_limits=(1.0, 1.0), match_tolerance=60.0))
    assert fitted.relation is Relation.ONE_WAY_UP and fitted.votes_a_px == fitted.usable_px
    assert unfitted.votes_a_px < fitted.votes_a_px / 2


@pytest.mark.parametrize("dy_a, dx_a, dy_b, dx_b", [(2, 2, -2, -2), (-2, 1, 2, -1), (0, -2, 0, 2)])
def test_masks_misregistered_by_2_px_keep_one_way(dy_a, dx_a, dy_b, dx_b):
    image = compose(GREEN_SHEET, RED_SHEET)
    result = estimate_hierarchy(image, shifted(RED_SHEET, dy_a, dx_a), shifted(GREEN_SHEET, dy_b, dx_b))
    assert result.relation is Relation.ONE_WAY_UP
    assert result.votes_b_px == 0


@pytest.mark.parametrize("shift_a, shift_b", [((2, 2), (-2, -2)), ((-2, 2), (2, -2))])
def test_regions_misregistered_with_their_print_are_moved_back_by_the_shift_that_aligns_it(shift_a, shift_b):
    """Each region off by 2 px along a diagonal, with its template: the shift that lines up each
    print moves its region back too, so the overlap judged is where the sheets overlap, and every
    vote lies in it (a tilted edge off so is 2.8 px off, past the margin)."""
    rng = np.random.default_rng(11)
    printed_a = printed_view(rectangle(20, 80, 20, 100), (200, 160, 190), rng)
    printed_b = printed_view(rectangle(50, 110, 60, 140), (120, 180, 200), rng)
    image = with_noise(compose(printed_a, printed_b), rng, 8.0)
    result = estimate_hierarchy(image, shifted(printed_a, *shift_a), shifted(printed_b, *shift_b))
    assert (result.shift_a_yx, result.shift_b_yx) == (shift_a, shift_b)
    true_overlap = printed_a.mask & printed_b.mask
    assert result.overlap_px == np.count_nonzero(true_overlap)
    labels = result.label_image(image.shape[:2])
    assert not np.any((labels != PixelLabel.OUTSIDE) & ~true_overlap)
    assert result.relation is Relation.ONE_WAY_DOWN and result.conclusive


def test_misregistered_masks_without_a_margin_let_the_hidden_sheet_vote():
    image = compose(GREEN_SHEET, RED_SHEET)
    a, b = shifted(RED_SHEET, 2, 2), shifted(GREEN_SHEET, -2, -2)
    strict = HierarchyParams(boundary_margin_px=0, coherence_px=1, min_side_votes_px=1)
    assert estimate_hierarchy(image, a, b, strict).relation is Relation.MUTUAL
    assert estimate_hierarchy(image, a, b).relation is Relation.ONE_WAY_UP


@pytest.mark.parametrize("dx", [-2, -1, 1, 2])
def test_textured_sheets_misregistered_keep_one_way_down(dx):
    striped_red = striped_view(RED_SHEET.mask, RED_RGB, period_px=6)
    striped_green = striped_view(GREEN_SHEET.mask, GREEN_RGB, period_px=10)
    image = compose(striped_red, striped_green)
    result = estimate_hierarchy(image, shifted(striped_red, 0, dx), shifted(striped_green, 0, -dx))
    assert result.relation is Relation.ONE_WAY_DOWN


def test_third_object_over_the_overlap_does_not_vote():
    image, file_a, folder_b = file_in_folder()
    arm = rectangle(70, 100, 70, 150)
    image[arm] = ARM_RGB
    result = estimate_hierarchy(image, file_a, folder_b)
    labels = result.label_image(image.shape[:2])
    hidden = arm & file_a.mask & folder_b.mask
    assert result.relation is Relation.MUTUAL
    assert result.ignored_px["neither"] > 0
    assert not np.any(np.isin(labels[hidden], [PixelLabel.VOTE_A, PixelLabel.VOTE_B]))


def test_pixels_where_the_templates_look_alike_do_not_vote():
    """B is red where it overlaps A, so those pixels cannot tell; its green part decides."""
    mixed_b = flat_view(GREEN_SHEET.mask, GREEN_RGB)
    mixed_b.appearance[50:80, 60:100] = RED_RGB
    image = compose(RED_SHEET, mixed_b)
    result = estimate_hierarchy(image, RED_SHEET, mixed_b)
    assert result.ignored_px["alike"] > 0
    labels = result.label_image(image.shape[:2])
    assert not np.any(np.isin(labels[50:80, 60:100], [PixelLabel.VOTE_A, PixelLabel.VOTE_B]))


def test_isolated_votes_are_incoherent_and_do_not_make_mutual():
    image = compose(GREEN_SHEET, RED_SHEET)
    rng = np.random.default_rng(3)
    overlap = np.argwhere(RED_SHEET.mask & GREEN_SHEET.mask)
    for y, x in overlap[rng.choice(len(overlap), 12, replace=False)]:
        image[y, x] = GREEN_RGB  # dead pixels showing the hidden colour
    result = estimate_hierarchy(image, RED_SHEET, GREEN_SHEET)
    assert result.relation is Relation.ONE_WAY_UP
    assert result.ignored_px["incoherent"] > 0


def test_fully_hidden_overlap_is_inconclusive():
    image = compose(GREEN_SHEET, RED_SHEET)
    image[RED_SHEET.mask & GREEN_SHEET.mask] = ARM_RGB
    result = estimate_hierarchy(image, RED_SHEET, GREEN_SHEET)
    assert not result.conclusive
    assert result.votes_a_px == result.votes_b_px == 0


def test_a_strip_of_the_hidden_side_too_thin_to_be_coherent_leaves_one_way_inconclusive():
    """Green shows along the overlap's top edge, two usable rows deep (a file's lip from afar):
    too thin for the opening, too many votes to rule green out."""
    image = compose(GREEN_SHEET, RED_SHEET)
    image[50:54, 60:100] = GREEN_RGB
    result = estimate_hierarchy(image, RED_SHEET, GREEN_SHEET)
    assert result.relation is Relation.ONE_WAY_UP and result.votes_b_px == 0
    assert result.ignored_px["incoherent"] >= 15
    assert not result.conclusive
    assert estimate_hierarchy(compose(GREEN_SHEET, RED_SHEET), RED_SHEET, GREEN_SHEET).conclusive


def test_fewer_thin_votes_than_a_side_needs_still_leave_one_way_unsure():
    """Green shows in a strip two usable rows deep and 26 columns long: 22 votes before the
    opening, fewer than the 27 a side needs here (3 % of A's votes) but more than
    other_side_share of them."""
    image = compose(GREEN_SHEET, RED_SHEET)
    image[50:54, 60:86] = GREEN_RGB
    result = estimate_hierarchy(image, RED_SHEET, GREEN_SHEET)
    assert result.relation is Relation.ONE_WAY_UP and result.votes_b_px == 0
    assert result.ignored_px["incoherent"] < HierarchyParams().min_side_fraction * result.votes_a_px
    assert not result.conclusive
    assert estimate_hierarchy(image, RED_SHEET, GREEN_SHEET, HierarchyParams(other_side_share=1.0)).conclusive


def test_a_coherent_patch_matching_both_templates_leaves_one_way_inconclusive():
    """Two near shades; a 20x30 patch halfway between them could be the hidden sheet (its
    middle, where even the wide patch sees nothing else)."""
    grey_a = flat_view(RED_SHEET.mask, np.array([150, 150, 150], np.uint8))
    bluish_b = flat_view(GREEN_SHEET.mask, np.array([150, 150, 190], np.uint8))
    image = compose(bluish_b, grey_a)
    assert estimate_hierarchy(image, grey_a, bluish_b).conclusive
    image[55:75, 65:95] = (150, 150, 170)
    result = estimate_hierarchy(image, grey_a, bluish_b)
    assert result.relation is Relation.ONE_WAY_UP and result.ignored_px["ambiguous"] >= 15
    assert not result.conclusive


def test_print_misregistered_beside_the_hidden_sheets_print_does_not_make_mutual():
    """A lies on B, B's print hidden under A's; A's template (its own pixels plain: no shift to
    fit) is two rows off its print. Either edge of the print then matches B's print or B's
    paper better than A's template — 135 px of coherent votes for B, "mutual", before each side's
    votes had to stand against the other template shifted by up to the margin. Now B's votes
    fall to A shifted, and the rows they leave undecided keep one-way from being sure."""
    paper_a, paper_b, ink = (223, 159, 147), (213, 150, 160), (30, 5, 6)

    def box(rows, cols):
        mask = np.zeros((60, 80), bool)
        mask[rows[0]:rows[1], cols[0]:cols[1]] = True
        return mask

    def template(mask, paper, print_mask):
        appearance = np.zeros((60, 80, 3), np.uint8)
        appearance[mask] = paper
        appearance[print_mask & mask] = ink
        return ObjectView(mask=mask, appearance=appearance)

    mask_a, mask_b = box((10, 50), (10, 70)), box((4, 46), (4, 40))
    image = np.full((60, 80, 3), (120, 100, 80), np.uint8)
    image[mask_b], image[mask_a], image[box((18, 28), (14, 36))] = paper_b, paper_a, ink
    image = np.clip(image + np.random.default_rng(0).normal(0, 6, image.shape), 0, 255).astype(np.uint8)
    result = estimate_hierarchy(image, template(mask_a, paper_a, box((20, 30), (14, 36))),
                                template(mask_b, paper_b, box((8, 28), (12, 38))))
    assert result.relation is Relation.ONE_WAY_UP and not result.conclusive
    assert result.votes_b_px == 0


@pytest.mark.parametrize("seed", range(5))
def test_near_shades_a_mean_distance_cannot_tell_apart_are_told_by_their_mean_colour(seed):
    """Papers 14 grey levels apart, 4-5 a channel, under sigma-8 noise: a 15x15 patch's mean L1
    distance differs by ~3 between them (below its margin, 3.3), its mean colour by 14."""
    paper_a = flat_view(RED_SHEET.mask, np.array([200, 180, 210], np.uint8))
    paper_b = flat_view(GREEN_SHEET.mask, np.array([205, 176, 215], np.uint8))
    image = with_noise(compose(paper_b, paper_a), np.random.default_rng(seed), 8.0)
    result = estimate_hierarchy(image, paper_a, paper_b)
    assert result.relation is Relation.ONE_WAY_UP and result.conclusive
    assert result.votes_a_px >= 0.95 * result.usable_px
    by_distances = estimate_hierarchy(image, paper_a, paper_b, HierarchyParams(mean_colour_share=0.0))
    assert by_distances.votes_a_px <= 0.8 * result.usable_px


def test_templates_exactly_min_wide_contrast_apart_decide_over_the_whole_overlap():
    """Flat papers 10 grey levels apart: every usable pixel's wide patch reaches the contrast it
    needs — exactly, not as float rounding has it — and votes."""
    grey_a = flat_view(RED_SHEET.mask, np.array([150, 150, 150], np.uint8))
    bluish_b = flat_view(GREEN_SHEET.mask, np.array([150, 150, 160], np.uint8))
    params = HierarchyParams()
    assert params.min_wide_contrast == 10.0
    result = estimate_hierarchy(compose(bluish_b, grey_a), grey_a, bluish_b, params)
    assert result.relation is Relation.ONE_WAY_UP and result.conclusive
    assert result.ignored_px["alike"] == 0
    assert result.votes_a_px == result.usable_px


def printed_view(mask: np.ndarray, paper_rgb: tuple[int, int, int], rng: np.random.Generator,
                 marks: int = 30) -> ObjectView:
    """A light paper with dark marks a letter wide, as print looks from the head camera."""
    view = flat_view(mask, np.array(paper_rgb, np.uint8))
    rows, cols = np.nonzero(mask)
    for _ in range(marks):
        top, left = int(rng.integers(rows.min(), rows.max() - 4)), int(rng.integers(cols.min(), cols.max() - 5))
        view.appearance[top:top + 3, left:left + 4] = (40, 30, 30)
    view.appearance[~mask] = 0
    return view


def test_near_shades_of_paper_are_told_apart_over_the_wide_patch():
    """Two papers 18 grey levels apart under sigma-8 noise: no 5x5 patch can tell, a 15x15 one can."""
    paper_a = flat_view(RED_SHEET.mask, np.array([225, 205, 196], np.uint8))
    paper_b = flat_view(GREEN_SHEET.mask, np.array([225, 205, 214], np.uint8))
    image = with_noise(compose(paper_b, paper_a), np.random.default_rng(4), 8.0)
    result = estimate_hierarchy(image, paper_a, paper_b)
    assert result.relation is Relation.ONE_WAY_UP and result.conclusive
    narrow_only = HierarchyParams(min_wide_contrast=255.0)
    assert not estimate_hierarchy(image, paper_a, paper_b, narrow_only).conclusive


def test_printed_templates_are_aligned_on_their_own_pixels():
    rng = np.random.default_rng(5)
    print_a = printed_view(RED_SHEET.mask, (230, 200, 200), rng)
    print_b = printed_view(GREEN_SHEET.mask, (215, 225, 205), rng)
    image = with_noise(compose(print_a, print_b), rng, 8.0)
    result = estimate_hierarchy(image, shifted(print_a, 1, -2), shifted(print_b, -2, 0))
    assert result.relation is Relation.ONE_WAY_DOWN and result.conclusive
    assert result.shift_a_yx == (1, -2) and result.shift_b_yx == (-2, 0)  # as each view is off


@pytest.mark.parametrize("shift_a, shift_b", [((2, -2), (-2, 1)), ((-2, 2), (2, 2)), ((1, -2), (-2, -1))])
def test_sheets_printed_only_where_they_overlap_are_aligned_by_their_outlines(shift_a, shift_b):
    """Each sheet's own pixels are plain paper, which matches its template at any shift; the
    outlines line each region and its print up, so every usable pixel votes for the top sheet."""
    rng = np.random.default_rng(0)
    paper_a = flat_view(RED_SHEET.mask, np.array([220, 190, 200], np.uint8))
    paper_b = flat_view(GREEN_SHEET.mask, np.array([205, 200, 215], np.uint8))
    for paper in (paper_a, paper_b):  # marks inside the overlap, rows 50-80, columns 60-100
        for _ in range(12):
            top, left = int(rng.integers(52, 75)), int(rng.integers(62, 94))
            paper.appearance[top:top + 3, left:left + 4] = (40, 30, 30)
    image = with_noise(compose(paper_b, paper_a), rng, 8.0)
    result = estimate_hierarchy(image, shifted(paper_a, *shift_a), shifted(paper_b, *shift_b))
    assert (result.shift_a_yx, result.shift_b_yx) == (shift_a, shift_b)
    assert result.relation is Relation.ONE_WAY_UP and result.conclusive
    assert result.votes_a_px == result.usable_px


def test_where_the_templates_look_alike_the_hidden_side_may_show_so_one_way_is_unsure():
    """Two papers 6 grey levels apart, A's one mark over B: the mark says A is on top there,
    but B could show anywhere else in the overlap unseen, so A over B cannot be concluded."""
    paper_a = flat_view(RED_SHEET.mask, np.array([220, 190, 200], np.uint8))
    paper_a.appearance[60:70, 70:80] = (40, 30, 30)
    paper_b = flat_view(GREEN_SHEET.mask, np.array([222, 192, 202], np.uint8))
    image = with_noise(compose(paper_b, paper_a), np.random.default_rng(8), 8.0)
    result = estimate_hierarchy(image, paper_a, paper_b)
    assert result.relation is Relation.ONE_WAY_UP and result.votes_a_px > 0
    assert result.ignored_px["alike"] >= 10 * HierarchyParams().min_side_votes_px
    assert not result.conclusive


def test_third_body_like_a_sheet_but_reaching_beyond_the_pair_does_not_vote():
    """A bar the colour of B's paper lies across A (which is on top) and out past both regions:
    the colours around the pair explain it as well as B does, so it is no evidence of B."""
    paper_a = flat_view(RED_SHEET.mask, np.array([200, 60, 60], np.uint8))
    paper_b = flat_view(GREEN_SHEET.mask, np.array([200, 200, 205], np.uint8))
    image = compose(paper_b, paper_a)
    bar = rectangle(55, 68, 30, 160)
    image[bar] = (198, 202, 204)
    image = with_noise(image, np.random.default_rng(6), 8.0)
    result = estimate_hierarchy(image, paper_a, paper_b)
    assert result.relation is Relation.ONE_WAY_UP
    labels = result.label_image(image.shape[:2])
    assert not np.any(labels[bar] == PixelLabel.VOTE_B)
    without_surroundings = HierarchyParams(palette_size=0)
    assert estimate_hierarchy(image, paper_a, paper_b, without_surroundings).relation is Relation.MUTUAL


def test_tolerance_is_measured_on_the_objects_own_pixels_and_borrowed_without_them():
    image = with_noise(compose(GREEN_SHEET, RED_SHEET), np.random.default_rng(7), 8.0)
    result = estimate_hierarchy(image, RED_SHEET, GREEN_SHEET)
    params = HierarchyParams()
    assert params.min_match_tolerance <= result.tolerance_a < params.match_tolerance
    inside = flat_view(rectangle(60, 75, 70, 90), RED_RGB)  # wholly inside B's region: no own pixels
    image = with_noise(compose(GREEN_SHEET, inside), np.random.default_rng(7), 8.0)
    result = estimate_hierarchy(image, inside, GREEN_SHEET)
    assert result.tolerance_a == pytest.approx(params.borrowed_tolerance * result.tolerance_b)
    assert result.relation is Relation.ONE_WAY_UP
    unborrowed = estimate_hierarchy(image, inside, GREEN_SHEET, HierarchyParams(borrowed_tolerance=0.0))
    assert unborrowed.tolerance_a == params.match_tolerance


def test_a_pale_bar_over_a_hidden_sheet_does_not_pass_for_it():
    """B lies on A, A's own pixels too few to measure its tolerance; a pale grey bar, 53 grey
    levels from A's pale blue and ending at the pair's edge (no colour around the pair explains
    it), lies across the overlap. Within match_tolerance it voted for A: "mutual"."""
    pale_a = flat_view(rectangle(40, 80, 50, 104), np.array([171, 195, 227], np.uint8))
    blue_b = flat_view(rectangle(36, 84, 30, 102), np.array([4, 114, 210], np.uint8))
    image = compose(pale_a, blue_b)
    image[36:84, 60:72] = (194, 194, 198)
    image = with_noise(image, np.random.default_rng(8), 8.0)
    result = estimate_hierarchy(image, pale_a, blue_b)
    assert result.relation is Relation.ONE_WAY_DOWN and result.votes_a_px == 0
    unborrowed = estimate_hierarchy(image, pale_a, blue_b, HierarchyParams(borrowed_tolerance=0.0))
    assert unborrowed.relation is Relation.MUTUAL


def test_a_grey_bar_nearer_one_of_two_near_shades_is_not_taken_for_that_sheet():
    """A (mauve) lies on B (a mauve 21 grey levels off); a grey bar lies across the overlap's
    right part and B's own pixels, ending inside the pair (no colour around it explains it).
    Patch by patch the bar is nearer B than A, and B's light, partly read off the bar, lets it
    match: "mutual". As a whole the bar's votes sit 37 grey levels from B's mean colour, farther
    than the two shades are apart: no side of B is seen, and the verdict is not conclusive."""
    paper_a = flat_view(RED_SHEET.mask, np.array([200, 160, 190], np.uint8))
    paper_b = flat_view(GREEN_SHEET.mask, np.array([205, 172, 194], np.uint8))
    image = compose(paper_b, paper_a)
    image[52:108, 85:120] = (194, 192, 200)
    image = with_noise(image, np.random.default_rng(0), 8.0)
    result = estimate_hierarchy(image, paper_a, paper_b)
    assert result.relation is Relation.ONE_WAY_UP and not result.conclusive
    without_the_test = estimate_hierarchy(image, paper_a, paper_b, HierarchyParams(side_colour_share=0.0))
    assert without_the_test.relation is Relation.MUTUAL and without_the_test.conclusive


def test_both_sides_of_near_shades_that_show_look_like_themselves():
    """The file of a near shade half inside its folder: each side's votes have its own mean
    colour, and the mutual verdict stands."""
    file_a = flat_view(rectangle(20, 90, 60, 120), np.array([200, 160, 190], np.uint8))
    folder_back = flat_view(rectangle(50, 110, 40, 140), np.array([205, 172, 194], np.uint8))
    folder_front = flat_view(rectangle(65, 110, 40, 140), np.array([205, 172, 194], np.uint8))
    image = with_noise(compose(folder_back, file_a, folder_front), np.random.default_rng(1), 8.0)
    result = estimate_hierarchy(image, file_a, folder_back)
    assert result.relation is Relation.MUTUAL and result.conclusive


def test_a_sheets_light_is_read_off_its_own_pixels_not_a_bar_across_them_that_reaches_beyond():
    """A pink sheet runs into a dark red one (mutual); a grey bar across the frame covers most
    of the pink sheet's own pixels. Under the light that makes the bar pass for pink, the dark
    red's pixels match too (a gain changes little on dark colours): read off every own pixel,
    the pink sheet's light followed the bar on half the seeds. The bar's colour shows around
    the pair, and its pixels are not the sheet's."""
    pink_a = flat_view(rectangle(20, 80, 24, 100), np.array([223, 159, 147], np.uint8))
    red_b = flat_view(rectangle(40, 110, 40, 140), np.array([120, 40, 30], np.uint8))
    red_front = flat_view(rectangle(50, 110, 40, 140), np.array([120, 40, 30], np.uint8))
    light_rgb = np.array([1.02, 1.06, 1.13])
    lit = compose(red_b, pink_a, red_front).astype(np.float32)
    lit[pink_a.mask | red_b.mask] *= light_rgb
    lit[0:39, :] = (194, 192, 202)
    lit = np.clip(lit, 0, 255).astype(np.uint8)
    errors, errors_without_surroundings = [], []
    for seed in range(10):
        image = with_noise(lit, np.random.default_rng(seed), 8.0)
        result = estimate_hierarchy(image, pink_a, red_b)
        assert result.relation is Relation.MUTUAL and result.conclusive
        errors.append(np.abs(np.array(result.gain_a) - light_rgb).max())
        blind = estimate_hierarchy(image, pink_a, red_b, HierarchyParams(palette_size=0))
        errors_without_surroundings.append(np.abs(np.array(blind.gain_a) - light_rgb).max())
    assert max(errors) <= 0.03
    assert sum(error > 0.06 for error in errors_without_surroundings) >= 3


def test_sheets_near_the_palette_tolerance_of_a_bar_are_lit_as_they_are_not_as_their_cut_noise():
    """Two pink sheets 46 and 31 grey levels (L1) from a grey bar across the frame, which the
    ring's palette knows: palette_tolerance (40) lies within the sheets' noise (sigma 8), and the
    samples beyond it are those the noise carried away from grey. The light read off those alone
    is too red and too blue; the samples split halfway between each lit template and the bar
    give the light itself, to its grey level's quantum."""
    pink_a = flat_view(rectangle(20, 80, 20, 100), np.array([223, 174, 184], np.uint8))
    pink_b = flat_view(rectangle(50, 110, 60, 140), np.array([211, 173, 180], np.uint8))
    light_rgb = np.array([1.015, 1.07, 1.12])
    lit = compose(pink_b, pink_a).astype(np.float32)
    lit[pink_a.mask | pink_b.mask] *= light_rgb
    lit[20:34, :] = (195, 194, 199)
    lit = np.clip(lit, 0, 255).astype(np.uint8)
    params = HierarchyParams()
    errors, errors_of_the_cut = [], []
    for seed in range(10):
        image = with_noise(lit, np.random.default_rng(seed), 8.0)
        result = estimate_hierarchy(image, pink_a, pink_b)
        errors.append(np.abs(np.array([result.gain_a, result.gain_b]) - light_rgb).mean())
        palette = surroundings.palette(image, pink_a.mask | pink_b.mask, None, params)
        cut = [template_fit.beyond_palette(template_fit.own_samples(view, other.mask, params.max_gain_samples),
                                           image, palette, params)
               for view, other in ((pink_a, pink_b), (pink_b, pink_a))]
        gains_of_the_cut = template_fit.light_gains(image, ((pink_a, cut[0]), (pink_b, cut[1])), params)
        errors_of_the_cut.append(np.abs(np.array(gains_of_the_cut) - light_rgb).mean())
    assert np.mean(errors) <= 0.008
    assert np.mean(errors_of_the_cut) >= 0.012


def test_a_strip_of_the_hidden_side_beside_a_third_body_leaves_one_way_unsure():
    """Dark red lies on pink but for a strip where pink runs over it; a grey bar across the frame
    hides all of that strip but its last two rows. Their patches are mostly bar and red, so no
    vote says pink shows — but pixel by pixel they are pink: "one way down" is not conclusive.
    The bar two rows wider, the same verdict is."""
    pink_a = flat_view(rectangle(20, 80, 20, 100), np.array([223, 159, 147], np.uint8))
    red_b = flat_view(rectangle(50, 110, 60, 140), np.array([120, 40, 30], np.uint8))
    red_front = flat_view(rectangle(60, 110, 60, 140), np.array([120, 40, 30], np.uint8))
    for bar_bottom, conclusive in ((58, False), (60, True)):
        image = compose(red_b, pink_a, red_front)
        image[50:bar_bottom, :] = (194, 192, 202)
        image = with_noise(image, np.random.default_rng(4), 8.0)
        result = estimate_hierarchy(image, pink_a, red_b)
        assert result.relation is Relation.ONE_WAY_DOWN and result.votes_a_px == 0
        assert result.conclusive is conclusive
        assert (result.label_image(image.shape[:2])[58:60, 62:98] == PixelLabel.NEITHER).all()


def bar_within_the_pair_over_the_lower_sheets_print(seed: int) -> tuple[np.ndarray, ObjectView, ObjectView]:
    """Red paper A lies on mauve paper B, printed with a block of dark lines among its own pixels; a
    bar 26 grey levels from B's paper lies across the overlap and that block, ending inside the
    pair (the ring around it does not see it)."""
    paper_a = flat_view(RED_SHEET.mask, np.array([200, 60, 60], np.uint8))
    printed_b = flat_view(rectangle(50, 100, 60, 114), np.array([205, 172, 194], np.uint8))
    rows = np.arange(printed_b.mask.shape[0])[:, None]
    printed_b.appearance[rectangle(82, 98, 88, 104) & (rows % 4 < 2)] = (60, 30, 50)
    image = compose(printed_b, paper_a)
    image[55:98, 88:100] = (197, 181, 203)
    return with_noise(image, np.random.default_rng(seed), 8.0), paper_a, printed_b


@pytest.mark.parametrize("seed", range(4))
def test_a_bar_within_the_pair_seen_over_the_lower_sheets_print_does_not_vote_for_that_sheet(seed):
    """Over the overlap the bar matches B's paper, nearer it than A by far: B's votes, "mutual",
    with no colour around the pair to explain them. Over B's print the bar matches nothing of B:
    a third body's colour, which explains the bar in the overlap as well as B does."""
    image, paper_a, printed_b = bar_within_the_pair_over_the_lower_sheets_print(seed)
    result = estimate_hierarchy(image, paper_a, printed_b)
    assert result.relation is Relation.ONE_WAY_UP and result.conclusive and result.votes_b_px == 0
    without_third_bodies = estimate_hierarchy(image, paper_a, printed_b, HierarchyParams(palette_size=0))
    assert without_third_bodies.relation is Relation.MUTUAL and without_third_bodies.conclusive


@pytest.mark.parametrize("seed", range(4))
def test_a_sheet_showing_beyond_its_drawn_region_is_not_a_third_body_over_the_other(seed):
    """Green B lies on red A, and a flap of it over A's own pixels, outside B's region as drawn
    (a tracker's region too small). The flap's green is not A's, but it is B's: taken for a
    third body, it would explain every vote of B away."""
    drawn_b = flat_view(rectangle(50, 110, 76, 140), GREEN_RGB)
    image = compose(RED_SHEET, drawn_b)
    image[40:78, 56:76] = GREEN_RGB
    image = with_noise(image, np.random.default_rng(seed), 8.0)
    result = estimate_hierarchy(image, RED_SHEET, drawn_b)
    assert result.relation is Relation.ONE_WAY_DOWN and result.conclusive


# --- bad input -------------------------------------------------------------------------------

def test_wrong_image_dtype_names_image():
    with pytest.raises(ValueError, match="image must be an HxWx3 uint8"):
        estimate_hierarchy(compose(RED_SHEET).astype(np.float32), RED_SHEET, GREEN_SHEET)


def test_empty_mask_names_the_view():
    empty = flat_view(np.zeros_like(RED_SHEET.mask), RED_RGB)
    with pytest.raises(ValueError, match=r"view_b\.mask is empty"):
        estimate_hierarchy(compose(RED_SHEET), RED_SHEET, empty)


def test_mask_of_another_shape_names_the_view():
    small = ObjectView(mask=RED_SHEET.mask[:-1], appearance=RED_SHEET.appearance)
    with pytest.raises(ValueError, match=r"view_a\.mask must be a 120x160 bool"):
        estimate_hierarchy(compose(RED_SHEET), small, GREEN_SHEET)


def test_integer_mask_names_the_view():
    as_int = ObjectView(mask=RED_SHEET.mask.astype(np.uint8), appearance=RED_SHEET.appearance)
    with pytest.raises(ValueError, match=r"view_a\.mask must be a 120x160 bool"):
        estimate_hierarchy(compose(RED_SHEET), as_int, GREEN_SHEET)


def test_appearance_of_another_shape_names_the_view():
    grey = ObjectView(mask=GREEN_SHEET.mask, appearance=GREEN_SHEET.appearance[..., 0])
    with pytest.raises(ValueError, match=r"view_b\.appearance must be a 120x160x3 uint8"):
        estimate_hierarchy(compose(RED_SHEET), RED_SHEET, grey)


@pytest.mark.parametrize("change, message", [
    ({"boundary_margin_px": -1}, "boundary_margin_px must be a non-negative int"),
    ({"match_tolerance": 300.0}, r"match_tolerance must be in \[0, 255\]"),
    ({"match_tolerance": 200.0, "vote_margin": 80.0}, "must be at most 255"),
    ({"gain_limits": (1.2, 2.0)}, "gain_limits must satisfy"),
    ({"min_side_fraction": 1.5}, r"min_side_fraction must be in \[0, 1\]"),
    ({"patch_px": 4}, "patch_px must be an odd int of at least 3"),
    ({"wide_patch_px": 3}, "wide_patch_px must be at least patch_px"),
    ({"patch_px": 13, "wide_patch_px": 15}, "patch_px must be at most 11"),
    ({"vote_margin": 10.5}, "vote_margin must be a whole number of grey levels"),
    ({"min_template_contrast": 24.9}, "min_template_contrast must be a whole number"),
    ({"surroundings_px": (8, 8)}, "surroundings_px must be"),
    ({"tolerance_factor": 0.0}, "tolerance_factor must be positive"),
    ({"other_side_share": 1.2}, r"other_side_share must be in \[0, 1\]"),
    ({"mutual_depth_px": -1}, "mutual_depth_px must be a non-negative int"),
    ({"borrowed_tolerance": -1.0}, "borrowed_tolerance must be non-negative"),
    ({"side_colour_share": 1.5}, r"side_colour_share must be in \[0, 1\]"),
])
def test_invalid_params_are_refused_with_the_name(change, message):
    with pytest.raises(ValueError, match=message):
        dataclasses.replace(HierarchyParams(), **change)
