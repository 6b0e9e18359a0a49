"""Graph cuts find a rendered fried egg through a scoop, from a stale, shifted prior region."""

import numpy as np
import pytest

from perception.segment import (
    best_label_match_shift,
    colour_labels,
    only_match_shift,
    reference_colours,
    segment_deformable,
    trimap,
)
from skills.skill import SkillStatus


def iou(a, b):
    return (a & b).sum() / (a | b).sum()


def visible_egg(station, frame):
    return frame.body_id == station.body("egg")


FRAME_EVERY_STEPS = 12  # 10 frames/s at the 120 Hz control rate


@pytest.fixture(scope="module")
def scoop_frames(scene_world):
    """A frame every 0.1 s through a scoop and a lift (seed 1, a push long enough to get it)."""
    with scene_world("egg_spatula", 1, {"grip_offset": -0.005}) as (world, _):  # held 5 mm nearer the blade
        station = world.station  # segmented renders: the ground truth this test scores against
        frames = [station.render()]
        for skill in (world.skill("scoop", -0.1), world.skill("lift", 0.08)):
            skill.start()
            for step in range(3000):
                if skill.step().status is not SkillStatus.RUNNING:
                    break
                world.step_control()
                if step % FRAME_EVERY_STEPS == 0:
                    frames.append(station.render())
        return [(frame, visible_egg(station, frame)) for frame in frames]


def test_graph_cuts_follow_the_egg_through_a_scoop(scoop_frames):
    """Each frame's cut seeds the next; the egg's region must hold through push and lift."""
    first_frame, first_truth = scoop_frames[0]
    colours = reference_colours(first_frame.rgb, first_truth)  # the egg's template, at t = 0
    prior = np.roll(first_truth, (3, -3), axis=(0, 1))  # the first prior a little off
    scores = []
    for frame, truth in scoop_frames:
        region = segment_deformable(frame.rgb, prior, colours=colours)
        scores.append(iou(region, truth))
        prior = region
    assert len(scores) > 30 and min(scores) >= 0.85


def test_without_the_colour_gate_the_blade_leaks_into_the_egg(scoop_frames):
    prior = scoop_frames[0][1]
    scores = []
    for frame, truth in scoop_frames:
        region = segment_deformable(frame.rgb, prior)
        scores.append(iou(region, truth))
        prior = region
    assert min(scores) < 0.8


def test_sure_foreground_stays_inside_the_prior():
    prior = np.zeros((40, 40), bool)
    prior[10:30, 10:30] = True
    labels = trimap(prior)
    sure = labels == 1  # cv2.GC_FGD
    assert sure.any() and not (sure & ~prior).any()
    assert (labels[0, 0], labels[20, 20]) == (0, 1)


def test_empty_prior_is_refused():
    with pytest.raises(ValueError, match="prior_mask is empty"):
        segment_deformable(np.zeros((20, 20, 3), np.uint8), np.zeros((20, 20), bool))


def test_a_prior_the_robot_covers_wholly_cuts_nothing_instead_of_failing():
    """grabCut raises with no foreground sample (serve_egg seed 2: the arm over the egg's last
    region); the cut is empty, and the region's follower keeps its last region."""
    image = synthetic_egg((60, 60), hand=False)
    prior = np.zeros((120, 160), bool)
    prior[50:70, 50:70] = True
    robot = np.zeros((120, 160), bool)
    robot[40:80, 40:80] = True
    assert not segment_deformable(image, prior, excluded=robot).any()


def synthetic_egg(centre_uv, hand: bool) -> np.ndarray:
    rows, cols = np.mgrid[0:120, 0:160]
    image = np.full((120, 160, 3), (40, 40, 45), np.uint8)  # the pan
    if hand:  # a white hand where the egg was
        image[45:75, 45:75] = (235, 235, 225)
    u, v = centre_uv
    image[(cols - u) ** 2 + (rows - v) ** 2 <= 14 ** 2] = (235, 235, 225)
    image[(cols - u) ** 2 + (rows - v) ** 2 <= 5 ** 2] = (240, 170, 20)  # the yolk
    return image


def egg_to_find(centre_uv):
    """The synthetic egg's mask at ``centre_uv``, its reference colours and its expected labels."""
    template = synthetic_egg(centre_uv, hand=False)
    mask = np.any(template != (40, 40, 45), axis=-1)
    colours = reference_colours(template, mask)
    return mask, colours, colour_labels(template, colours, 120.0)


def test_search_finds_the_moved_egg_not_the_white_hand_where_it_was():
    mask, colours, expected = egg_to_find((60, 60))
    moved = synthetic_egg((72, 55), hand=True)
    shift, share = best_label_match_shift(moved, mask, expected, colours, 120.0, radius_px=24)
    np.testing.assert_allclose(shift, [12, -5])
    assert share > 0.95
    # from a centre far off, the search still ends within its own window
    shift, _ = best_label_match_shift(moved, mask, expected, colours, 120.0, radius_px=4,
                                      centre_shift_px=np.array([-20.0, 0.0]))
    assert np.all(np.abs(shift - [-20, 0]) <= 4)


def test_colour_labels_are_the_nearest_colour_within_tolerance_first_of_ties():
    rng = np.random.default_rng(7)
    image = rng.integers(0, 60, (40, 50, 3), dtype=np.uint8)
    colours = np.array([[10, 10, 10], [30.5, 20, 5], [10, 10, 10], [55, 55, 55]], np.float32)  # 0 and 2 tie
    distance = np.abs(image.astype(np.float32)[..., None, :] - colours).sum(-1)  # the definition, broadcast
    for tolerance in (0.0, 25.0, 60.0):
        wanted = np.where(distance.min(-1) <= tolerance, distance.argmin(-1), -1)
        assert (colour_labels(image, colours, tolerance) == wanted).all()
    assert not (colour_labels(image, colours, 1e9) == 2).any()  # a tie goes to the first


def test_the_whole_frame_search_finds_the_egg_far_from_where_it_was_but_not_one_of_two_look_alikes():
    mask, colours, expected = egg_to_find((30, 30))
    far = synthetic_egg((125, 90), hand=True)
    shift, share = only_match_shift(far, mask, expected, colours, 120.0, min_share=0.7, margin=0.15)
    np.testing.assert_allclose(shift, [95, 60])
    assert share > 0.95
    twins = np.where(synthetic_egg((125, 90), hand=False) != (40, 40, 45), synthetic_egg((125, 90), hand=False),
                     synthetic_egg((40, 85), hand=False))
    assert only_match_shift(twins, mask, expected, colours, 120.0, min_share=0.7, margin=0.15) is None
    # a white hand the egg's size is egg-white all over, and has no yolk
    only_the_hand = np.full_like(far, (40, 40, 45))
    only_the_hand[45:75, 45:75] = (235, 235, 225)
    assert only_match_shift(only_the_hand, mask, expected, colours, 120.0, min_share=0.7, margin=0.15) is None
