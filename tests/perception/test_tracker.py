"""The particle filter on synthetic frames: a red sheet moving under a camera looking down."""

import cv2
import numpy as np
import pytest

from perception.hierarchy import ObjectView
from perception.misalignment import PinholeCamera
from perception.tracker import PlanarTracker, TrackerParams, back_project_to_plane, project

WIDTH_PX, HEIGHT_PX = 320, 240
CAMERA = PinholeCamera(300.0, 300.0, 159.5, 119.5,
                       np.array([[1.0, 0, 0, 0], [0, -1.0, 0, 0], [0, 0, -1.0, 0.8], [0, 0, 0, 1]]))
SHEET_HALF_M = (0.06, 0.04)
OCCLUDER = np.zeros((HEIGHT_PX, WIDTH_PX), bool)
OCCLUDER[:, 175:] = True  # a green sheet over the right of the view


def pose(x_m, y_m, yaw_rad):
    transform = np.eye(4)
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    transform[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    transform[:3, 3] = (x_m, y_m, 0.0)
    return transform


def render(transform, rng, occluded=False, hand=False):
    """The frame and the sheet's amodal mask. occluded: the green sheet on top; hand: a white
    hand over the sheet's trailing (−x) edge, holding it, as the robot's holds the file."""
    corners = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float) * [*SHEET_HALF_M, 0]
    pixels = project(CAMERA, corners @ transform[:3, :3].T + transform[:3, 3])
    mask = np.zeros((HEIGHT_PX, WIDTH_PX), np.uint8)
    cv2.fillConvexPoly(mask, np.rint(pixels).astype(np.int32), 1)
    image = np.full((HEIGHT_PX, WIDTH_PX, 3), (110, 95, 80), np.uint8)
    image[mask > 0] = (200, 40, 40)
    if hand:
        trailing_u, centre_v = np.rint(pixels[:, 0].min()).astype(int), np.rint(pixels[:, 1].mean()).astype(int)
        image[centre_v - 6:centre_v + 7, trailing_u - 8:trailing_u + 9] = (235, 235, 235)
    if occluded:
        image[OCCLUDER] = (40, 160, 60)
    return np.clip(image + rng.normal(0, 6, image.shape), 0, 255).astype(np.uint8), mask > 0


def track(slip, occluded=False, use_hidden=True, frames=40):
    """Mean IoU and centre error [px] over a run where the hand reports (1 − slip) of the
    sheet's translation each frame, and all of its rotation."""
    rng = np.random.default_rng(5)
    start = pose(0, 0, 0)
    image, mask = render(start, rng)
    appearance = np.where(mask[..., None], image, 0).astype(np.uint8)
    tracker = PlanarTracker(CAMERA, ObjectView(mask, appearance), start, np.random.default_rng(1))
    previous, ious, errors = start, [], []
    for k in range(1, frames + 1):
        current = pose(0.003 * k, 0.001 * k, 0.01 * k)
        hand = current @ np.linalg.inv(previous)
        hand[:3, 3] *= 1.0 - slip
        previous = current
        image, truth = render(current, rng, occluded)
        estimate = tracker.step(image, hand, OCCLUDER if occluded and use_hidden else None)
        region = estimate.view.mask
        ious.append((region & truth).sum() / (region | truth).sum())
        errors.append(np.linalg.norm(np.argwhere(region).mean(0) - np.argwhere(truth).mean(0)))
    return float(np.mean(ious)), float(np.mean(errors))


def insert_under_sheet(use_hidden, params=TrackerParams(), frames=12):
    """Mean IoU and centre error [px] of a sheet slid +x under the green sheet by a hand that
    hides its trailing edge and reports its motion exactly: the file going into the folder."""
    rng = np.random.default_rng(5)
    start = pose(0.0, 0.0, 0.0)
    image, mask = render(start, rng)
    appearance = np.where(mask[..., None], image, 0).astype(np.uint8)
    tracker = PlanarTracker(CAMERA, ObjectView(mask, appearance), start, np.random.default_rng(1), params)
    previous, ious, errors = start, [], []
    for k in range(1, frames + 1):
        current = pose(0.005 * k, 0.0, 0.0)
        image, truth = render(current, rng, occluded=True, hand=True)
        estimate = tracker.step(image, current @ np.linalg.inv(previous), OCCLUDER if use_hidden else None)
        previous = current
        ious.append((estimate.view.mask & truth).sum() / (estimate.view.mask | truth).sum())
        errors.append(np.linalg.norm(np.argwhere(estimate.view.mask).mean(0) - np.argwhere(truth).mean(0)))
    return float(np.mean(ious)), float(np.mean(errors))


def stopped_while_the_hand_moves_on(params=TrackerParams(), frames=20, stop_at=8):
    """Centre error [px] at the last frame of a sheet that stops at frame ``stop_at`` while
    the hand holding it slides on (its grasp slips), the hand's motion reported throughout."""
    rng = np.random.default_rng(5)
    start = pose(0.0, 0.0, 0.0)
    image, mask = render(start, rng)
    appearance = np.where(mask[..., None], image, 0).astype(np.uint8)
    tracker = PlanarTracker(CAMERA, ObjectView(mask, appearance), start, np.random.default_rng(1), params)
    hand_step = pose(0.01, 0.0, 0.0)
    for k in range(1, frames + 1):
        sheet = pose(0.01 * min(k, stop_at), 0.0, 0.0)
        image, truth = render(sheet, rng)
        region = tracker.step(image, hand_step).view.mask
    return float(np.linalg.norm(np.argwhere(region).mean(0) - np.argwhere(truth).mean(0)))


def test_plane_points_survive_back_projection_and_projection():
    pixels = np.array([[10.0, 20.0], [300.0, 200.0], [159.5, 119.5]])
    points = back_project_to_plane(CAMERA, pixels, pose(0.01, 0.02, 0.3))
    np.testing.assert_allclose(points[:, 2], 0.0, atol=1e-12)
    np.testing.assert_allclose(project(CAMERA, points), pixels, atol=1e-9)


def test_filter_follows_a_known_hand_motion():
    iou, error_px = track(slip=0.0)
    assert iou >= 0.93 and error_px <= 1.0


def test_filter_makes_up_for_a_hand_motion_30_percent_off():
    iou, error_px = track(slip=0.3)
    assert iou >= 0.88 and error_px <= 2.5


def test_non_shielded_rule_keeps_a_sheet_sliding_under_another_where_the_whole_template_loses_it():
    kept_iou, kept_error = insert_under_sheet(use_hidden=True)
    lost_iou, lost_error = insert_under_sheet(use_hidden=False)
    assert kept_iou >= 0.9 and kept_error <= 2.0
    assert lost_error > 3 * kept_error and lost_iou < kept_iou - 0.1


def test_a_sheet_up_to_60_percent_hidden_stays_on_track_with_a_hand_motion_30_percent_off():
    iou, error_px = track(slip=0.3, occluded=True, use_hidden=True, frames=18)  # 60 % hidden at the end
    assert iou >= 0.87 and error_px <= 2.5


def test_sheet_whose_grasp_slips_is_followed_where_a_firm_grasp_model_loses_it():
    assert stopped_while_the_hand_moves_on() <= 3.0
    assert stopped_while_the_hand_moves_on(TrackerParams(grip_change_probability=0.0)) > 10.0


def test_same_seed_same_track():
    assert track(slip=0.3, frames=10) == track(slip=0.3, frames=10)


def test_empty_initial_region_is_refused():
    empty = ObjectView(np.zeros((HEIGHT_PX, WIDTH_PX), bool), np.zeros((HEIGHT_PX, WIDTH_PX, 3), np.uint8))
    with pytest.raises(ValueError, match="initial.mask is empty"):
        PlanarTracker(CAMERA, empty, np.eye(4), np.random.default_rng(0))


def test_bad_parameters_are_refused():
    with pytest.raises(ValueError, match="particles >= 1"):
        TrackerParams(particles=0)



LIGHT_TABLE = (230, 230, 230)


def _contrasted(mask: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """The red sheet on a light table: edges Canny finds (the dark table's are too faint)."""
    image = np.where(mask[..., None], np.array((200, 40, 40)), np.array(LIGHT_TABLE))
    return np.clip(image + rng.normal(0, 6, image.shape), 0, 255).astype(np.uint8)


def _still_sheet_tracker(frames: int, sheet_in_view: bool):
    """A tracker on a sheet that does not move, fed frames that show it, or the table alone."""
    rng = np.random.default_rng(5)
    start = pose(0.0, 0.0, 0.0)
    _, mask = render(start, rng)
    image = _contrasted(mask, rng)
    tracker = PlanarTracker(CAMERA, ObjectView(mask, np.where(mask[..., None], image, 0).astype(np.uint8)), start,
                            np.random.default_rng(1))
    for _ in range(frames):
        estimate = tracker.step(_contrasted(mask & sheet_in_view, rng))
    return estimate, tracker, mask, image


def test_the_spread_is_wider_where_the_frame_cannot_tell_the_poses_apart():
    """With the sheet in view the spread stays near the motion noise (the likelihood is flat to
    about a pixel); with nothing to see it walks on as the noise adds up."""
    sharp, _, _, _ = _still_sheet_tracker(30, sheet_in_view=True)
    blank, _, _, _ = _still_sheet_tracker(30, sheet_in_view=False)
    assert np.all(sharp.spread_world_m[:2] > 0) and np.all(sharp.spread_world_m[:2] < 0.006)
    assert np.all(blank.spread_world_m[:2] > 2.0 * sharp.spread_world_m[:2])


def test_a_sheet_gone_from_the_frame_is_seen_and_explains_nothing_while_a_hidden_one_is_not_seen():
    here, tracker, mask, image = _still_sheet_tracker(3, sheet_in_view=True)
    gone, _, _, _ = _still_sheet_tracker(3, sheet_in_view=False)
    assert here.seen_share == gone.seen_share == 1.0
    assert here.likelihood > 0.5 and gone.likelihood < 0.05
    assert tracker.step(image, None, np.ones_like(mask)).seen_share == 0.0  # all of it covered last frame


def _after_a_jump(propose: bool, frames: int = 3) -> np.ndarray:
    """Where the estimate is after the sheet was carried 10 cm unseen (as under a hand) while
    its old place reads as covered; ``propose``: the robot's word on where it was set down."""
    rng = np.random.default_rng(5)
    start, moved = pose(0, 0, 0), pose(0.1, 0.02, 0.1)
    image, mask = render(start, rng)
    appearance = np.where(mask[..., None], image, 0).astype(np.uint8)
    tracker = PlanarTracker(CAMERA, ObjectView(mask, appearance), start, np.random.default_rng(1))
    if propose:
        tracker.propose(moved, 0.5)
    for _ in range(frames):
        image, _ = render(moved, rng)
        estimate = tracker.step(image, None, mask)  # the old place "covered", as the stale loop has it
    return estimate.pose[:3, 3]


def test_a_proposed_pose_where_the_hand_set_the_sheet_down_wins_over_staying_explained_away():
    assert np.linalg.norm(_after_a_jump(propose=True)[:2] - [0.1, 0.02]) < 0.005
    assert np.linalg.norm(_after_a_jump(propose=False)[:2]) < 0.01  # without it, it stays where it was


def test_a_proposal_share_outside_zero_to_one_is_refused():
    image, mask = render(pose(0, 0, 0), np.random.default_rng(0))
    tracker = PlanarTracker(CAMERA, ObjectView(mask, image), pose(0, 0, 0), np.random.default_rng(1))
    with pytest.raises(ValueError, match="share is a fraction"):
        tracker.propose(pose(0.1, 0, 0), 1.5)


BOX_HALF_M = np.array([0.03, 0.03, 0.05])
BOX_CORNERS_M = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float) * BOX_HALF_M


def _standing_box(x_m: float) -> np.ndarray:
    transform = pose(x_m, 0.0, 0.0)
    transform[2, 3] = BOX_HALF_M[2]
    return transform


def render_box(transform, rng):
    """The frame and the silhouette of a red box 10 cm tall standing on the table: its top
    bright, its sides shaded darker."""
    pixels = project(CAMERA, BOX_CORNERS_M @ transform[:3, :3].T + transform[:3, 3])
    silhouette, top = (np.zeros((HEIGHT_PX, WIDTH_PX), np.uint8) for _ in range(2))
    cv2.fillConvexPoly(silhouette, cv2.convexHull(np.rint(pixels).astype(np.int32)), 1)
    cv2.fillConvexPoly(top, cv2.convexHull(np.rint(pixels[BOX_CORNERS_M[:, 2] > 0]).astype(np.int32)), 1)
    image = np.full((HEIGHT_PX, WIDTH_PX, 3), (110, 95, 80), np.uint8)
    image[silhouette > 0] = (140, 30, 30)
    image[top > 0] = (200, 40, 40)
    return np.clip(image + rng.normal(0, 6, image.shape), 0, 255).astype(np.uint8), silhouette > 0


def _box_carried_under_the_camera(hull):
    """The box's last view and its IoU with the silhouette, carried by a hand (its motion known)
    from 12 cm off the camera's axis, where its side shows 6 px beside its top, to under it."""
    rng = np.random.default_rng(5)
    start = _standing_box(0.12)
    image, mask = render_box(start, rng)
    appearance = np.where(mask[..., None], image, 0).astype(np.uint8)
    tracker = PlanarTracker(CAMERA, ObjectView(mask, appearance), start, np.random.default_rng(1),
                            hull_object_m=hull)
    previous = start
    for k in range(1, 13):
        current = _standing_box(0.12 - 0.01 * k)
        image, truth = render_box(current, rng)
        view = tracker.step(image, current @ np.linalg.inv(previous)).view
        previous = current
    return view, (view.mask & truth).sum() / (view.mask | truth).sum()


def test_a_solid_drawn_from_its_hull_keeps_its_outline_where_the_outline_carried_flat_reaches_past_it():
    drawn, drawn_iou = _box_carried_under_the_camera(BOX_CORNERS_M)
    _, flat_iou = _box_carried_under_the_camera(None)
    assert drawn_iou > 0.93 and flat_iou < 0.88
    assert np.all(drawn.appearance[drawn.mask].any(-1))  # colours everywhere in it, filled from the nearest


def test_a_hull_that_is_not_points_in_3d_is_refused():
    image, mask = render(pose(0, 0, 0), np.random.default_rng(0))
    with pytest.raises(ValueError, match="hull_object_m is Nx3"):
        PlanarTracker(CAMERA, ObjectView(mask, image), pose(0, 0, 0), np.random.default_rng(1),
                      hull_object_m=np.zeros((4, 2)))


def test_a_solid_put_to_rest_takes_the_height_and_tilt_it_was_set_down_at_and_keeps_its_place_and_turn():
    image, mask = render(pose(0, 0, 0), np.random.default_rng(0))
    tracker = PlanarTracker(CAMERA, ObjectView(mask, image), pose(0, 0, 0), np.random.default_rng(1),
                            hull_object_m=BOX_CORNERS_M)
    tracker.particles = np.stack([pose(0.01 * k, -0.02 * k, 0.1 * k) for k in range(len(tracker.particles))])
    tracker.particles[:, 2, 3] = np.linspace(0.0, 0.05, len(tracker.particles))  # drifted up to 5 cm
    set_down = pose(0.3, 0.2, 1.0)
    set_down[:3, :3] = set_down[:3, :3] @ cv2.Rodrigues(np.array([0.05, 0.0, 0.0]))[0]  # tilted 0.05 rad
    set_down[2, 3] = 0.012
    before = tracker.particles.copy()
    tracker.rest_at_height_of(set_down)
    assert np.allclose(tracker.particles[:, 2, 3], 0.012) and np.allclose(tracker.particles[:, :2, 3], before[:, :2, 3])
    assert np.allclose(tracker.particles[:, 2, :3], set_down[2, :3])  # the tilt: where its axes point up or down
    yaw = np.arctan2(tracker.particles[:, 1, 0] - tracker.particles[:, 0, 1], tracker.particles[:, 0, 0]
                     + tracker.particles[:, 1, 1])
    assert np.allclose(np.unwrap(yaw), 0.1 * np.arange(len(yaw)), atol=0.01)
