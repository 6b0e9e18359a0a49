"""The executive's region followers on synthetic frames: a deformable region whose cut leaks
into something of its colours keeps its last region instead; a planar region in full view is
placed by the frame, one half hidden keeps the particle filter's estimate; a solid whose sides
show is drawn from its hull and placed by its outline."""

from dataclasses import dataclass, field
from types import SimpleNamespace

import cv2
import numpy as np

from executive.tracking import REGISTERED_CENTRE_PX, DeformableRegion, RegionTracking, explains_nothing, sides_reach_px
from perception.hierarchy import ObjectView
from perception.misalignment import PinholeCamera
from perception.tracker import project
from skills.world import StartRegion

PAN_RGB, EGG_RGB = (40, 40, 45), (235, 235, 225)


def frame_with_egg(hand: bool) -> np.ndarray:
    rows, cols = np.mgrid[0:120, 0:160]
    image = np.full((120, 160, 3), PAN_RGB, np.uint8)
    image[(cols - 60) ** 2 + (rows - 60) ** 2 <= 14 ** 2] = EGG_RGB
    if hand:  # a white hand touching the egg's right side
        image[40:80, 73:150] = EGG_RGB
    return image


def egg_template() -> ObjectView:
    image = frame_with_egg(hand=False)
    return ObjectView(mask=np.all(image == EGG_RGB, axis=-1), appearance=image)


def test_cut_that_leaks_into_something_of_the_eggs_colour_keeps_the_last_region(monkeypatch):
    """The cut is scripted to come back three times the egg (into a white hand), then the egg."""
    template = egg_template()
    leaked = np.zeros_like(template.mask)
    leaked[30:90, 40:150] = True
    cuts = iter([leaked, template.mask])
    monkeypatch.setattr("executive.tracking.segment_deformable", lambda image, prior, colours, excluded: next(cuts))
    region = DeformableRegion(template)
    assert np.array_equal(region.step(frame_with_egg(hand=True), []).mask, template.mask)  # last region kept
    assert np.array_equal(region.step(frame_with_egg(hand=False), []).mask, template.mask)  # a sound cut


def test_cut_follows_the_egg_when_nothing_of_its_colour_touches_it():
    template = egg_template()
    region = DeformableRegion(template).step(frame_with_egg(hand=False), []).mask
    iou = (region & template.mask).sum() / (region | template.mask).sum()
    assert iou > 0.9


def egg_with_yolk(centre_uv) -> np.ndarray:
    rows, cols = np.mgrid[0:120, 0:160]
    image = np.full((120, 160, 3), PAN_RGB, np.uint8)
    u, v = centre_uv
    image[(cols - u) ** 2 + (rows - v) ** 2 <= 14 ** 2] = EGG_RGB
    image[(cols - u) ** 2 + (rows - v) ** 2 <= 5 ** 2] = (240, 170, 20)
    return image


def test_egg_that_slid_further_than_the_cut_reaches_is_found_again():
    """16 px in a frame, as off a tipped blade: beyond the trimap's margin, within the search."""
    first = egg_with_yolk((60, 60))
    template = ObjectView(mask=np.any(first != PAN_RGB, axis=-1), appearance=first)
    region = DeformableRegion(template).step(egg_with_yolk((76, 54)), []).mask
    np.testing.assert_allclose(np.argwhere(region).mean(0)[::-1], [76, 54], atol=1.0)


def test_egg_knocked_beyond_the_search_is_found_again_where_the_whole_frame_shows_it_alone():
    """60 px in a frame, as a cookie knocked across the pan by the scoop; a patch of egg-white
    without a yolk is not the egg, and the last region stands in, unsure of itself."""
    first = egg_with_yolk((40, 60))
    template = ObjectView(mask=np.any(first != PAN_RGB, axis=-1), appearance=first)
    region = DeformableRegion(template)
    region.step(egg_with_yolk((100, 60)), [])
    np.testing.assert_allclose(np.argwhere(region.view.mask).mean(0)[::-1], [100, 60], atol=1.0)
    assert region.cut_kept and region.match_share > 0.9
    white_patch = np.full_like(first, PAN_RGB)
    white_patch[85:115, 5:35] = EGG_RGB
    region.step(white_patch, [])
    assert not region.cut_kept and region.match_share < 0.5
    np.testing.assert_allclose(np.argwhere(region.view.mask).mean(0)[::-1], [100, 60], atol=1.0)


def test_a_region_whose_egg_was_taken_away_says_how_little_of_it_shows_its_colours():
    template = egg_template()
    region = DeformableRegion(template)
    region.step(frame_with_egg(hand=False), [])
    assert region.match_share > 0.9 and region.cut_kept
    bare_pan = np.full_like(frame_with_egg(hand=False), PAN_RGB)
    region.step(bare_pan, [])
    assert not region.cut_kept and region.match_share < 0.1
    assert np.array_equal(region.view.mask, template.mask)  # the last region stands in, unsure of itself
    assert region.kept_share > 0.9  # ... a cut that showed the egg when it was kept


def test_a_stand_in_remembers_how_much_of_its_colours_its_cut_showed_when_kept(monkeypatch):
    """The egg half off where its region was, the cut (scripted) kept all the same; then gone,
    the cut leaking: the half-matched region stands in, and says it was only half matched."""
    template = egg_template()
    leaked = np.zeros_like(template.mask)
    leaked[30:90, 40:150] = True
    cuts = iter([template.mask, leaked])
    monkeypatch.setattr("executive.tracking.segment_deformable", lambda image, prior, colours, excluded: next(cuts))
    region = DeformableRegion(template)
    half_off = np.full_like(frame_with_egg(hand=False), PAN_RGB)
    half_off[:, :60] = frame_with_egg(hand=False)[:, :60]
    region.step(half_off, [])
    assert region.cut_kept and 0.3 < region.kept_share < 0.7
    region.step(np.full_like(half_off, PAN_RGB), [])
    assert not region.cut_kept and region.match_share < 0.1
    assert 0.3 < region.kept_share < 0.7


# A camera 1 m above the table looking straight down: 200 px focal length, 5 mm a pixel on it.
DOWN = PinholeCamera(fx_px=200.0, fy_px=200.0, cx_px=99.5, cy_px=79.5,
                     transform_camera_to_world=np.array([[1.0, 0, 0, 0], [0, -1.0, 0, 0],
                                                         [0, 0, -1.0, 1.0], [0, 0, 0, 1]]))
MM_PER_PX = 5.0
LID_RGB, TABLE_RGB = (217, 217, 77), (190, 170, 140)


def frame_with_lid(centre_uv, hand: bool = False) -> np.ndarray:
    rows, cols = np.mgrid[0:160, 0:200]
    image = np.full((160, 200, 3), TABLE_RGB, np.uint8)
    image[(cols - centre_uv[0]) ** 2 + (rows - centre_uv[1]) ** 2 <= 30 ** 2] = LID_RGB
    if hand:
        image[40:120, 100:170] = (235, 235, 235)
    return image


@dataclass
class LidOnTable:
    """A world of one resting lid, seen by DOWN, that no hand holds."""

    camera: PinholeCamera = DOWN
    regions: dict = field(default_factory=lambda: {"lid": ("lid", None)})
    arms: dict = field(default_factory=dict)

    def start_region(self, name):
        image = frame_with_lid((99.5, 79.5))
        return StartRegion(ObjectView(mask=np.all(image == LID_RGB, axis=-1), appearance=image), np.eye(4))


def test_a_resting_region_in_full_view_is_placed_by_the_frame_and_says_how_sure():
    """The lid lies 0.4 px (2 mm) right of where it was taken: the particles, all but still,
    stay put; the estimate moves onto the frame, its spread REGISTERED_CENTRE_PX."""
    tracking = RegionTracking(LidOnTable(), ["lid"], (), np.random.default_rng(0))
    tracking.step(frame_with_lid((99.9, 79.5)), {})
    estimate = tracking.planar_estimate("lid")
    assert abs(estimate.pose[0, 3] * 1e3 - 0.4 * MM_PER_PX) < 0.1 * MM_PER_PX
    assert abs(tracking.followers["lid"].estimate.pose[0, 3]) < 0.1e-3
    assert np.allclose(estimate.spread_world_m[:2] * 1e3, REGISTERED_CENTRE_PX * MM_PER_PX)


def test_a_region_half_under_a_hand_keeps_the_particle_filters_estimate():
    tracking = RegionTracking(LidOnTable(), ["lid"], (), np.random.default_rng(0))
    tracking.step(frame_with_lid((99.9, 79.5), hand=True), {})
    assert tracking.planar_estimate("lid") is tracking.followers["lid"].estimate


BOX_HALF_M = 0.05
BOX_CORNERS_M = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float) * BOX_HALF_M
TOP_RGB, SIDE_RGB = (200, 40, 40), (140, 30, 30)


def standing_box(x_m: float) -> np.ndarray:
    """A 10 cm cube's pose standing on the table at x [m] (its frame at its centre), turned 0.3
    rad: a slanted edge crosses pixels at every fraction, so the frame shows a shift below one."""
    transform = np.eye(4)
    transform[:3, :3] = [[np.cos(0.3), -np.sin(0.3), 0], [np.sin(0.3), np.cos(0.3), 0], [0, 0, 1]]
    transform[:3, 3] = (x_m, 0.0, BOX_HALF_M)
    return transform


def frame_with_box(transform: np.ndarray, top_rgb=TOP_RGB, side_rgb=SIDE_RGB) -> tuple[np.ndarray, np.ndarray]:
    """The frame and the box's silhouette: its top and the side it turns to the camera, each
    pixel showing what covers most of it (drawn at 8x and counted, as a render's samples)."""
    scale = 8
    pixels = project(DOWN, BOX_CORNERS_M @ transform[:3, :3].T + transform[:3, 3])
    fine = np.zeros((160 * scale, 200 * scale), np.uint8)
    for corners, label in ((pixels, 1), (pixels[BOX_CORNERS_M[:, 2] > 0], 2)):
        # A pixel's centre is its integer (u, v): at 8x it covers the fine pixels within half of it.
        hull = cv2.convexHull(np.rint((corners + 0.5) * scale - 0.5).astype(np.int32))
        cv2.fillConvexPoly(fine, hull, label)
    cover = np.stack([cv2.resize((fine == label).astype(np.float32), (200, 160), interpolation=cv2.INTER_AREA)
                      for label in range(3)], -1)
    shown = cover.argmax(-1)
    image = np.array([TABLE_RGB, side_rgb, top_rgb], np.uint8)[shown]
    return image, shown > 0


@dataclass
class BoxStanding(LidOnTable):
    """A world of one resting 10 cm cube 0.3 m off DOWN's axis: its side shows 6 px beside its
    top. Its region is named "lid" for LidOnTable's regions."""

    def start_region(self, name):
        image, mask = frame_with_box(standing_box(0.3))
        return StartRegion(ObjectView(mask=mask, appearance=image), standing_box(0.3), BOX_CORNERS_M)


def test_a_solid_whose_sides_show_is_drawn_from_its_hull_and_placed_by_its_outline_where_its_shades_moved():
    """The box lies 0.4 px (2 mm) right of where it was taken, its top and side shaded the other
    way round (as where its faces turn to the light otherwise): its region is the hull drawn at
    the estimate, placed on the frame by its outline against the table, not by which shade lies
    where."""
    tracking = RegionTracking(BoxStanding(), ["lid"], (), np.random.default_rng(0))
    image, silhouette = frame_with_box(standing_box(0.302), top_rgb=SIDE_RGB, side_rgb=TOP_RGB)
    tracking.step(image, {})
    estimate = tracking.planar_estimate("lid")
    assert tracking.followers["lid"].drawn_from_hull and estimate is not tracking.followers["lid"].estimate
    assert abs(estimate.pose[0, 3] - 0.302) * 1e3 < 0.15 * MM_PER_PX
    region = estimate.view.mask
    assert (region & silhouette).sum() / (region | silhouette).sum() > 0.9


def test_a_flat_region_whose_sides_do_not_show_is_carried_as_its_outline():
    tracking = RegionTracking(LidOnTable(), ["lid"], (), np.random.default_rng(0))
    assert not tracking.followers["lid"].drawn_from_hull


def test_the_sides_reach_grows_off_the_camera_axis_and_is_nothing_for_a_sheet():
    """DOWN looks straight down from 1 m, 200 px focal: a 4 cm side under the camera is seen end
    on; 0.3 m off its axis, it spans f·(r/(Z−h/2) − r/(Z+h/2)) ≈ 2.4 px."""
    at_centre, aside = np.eye(4), np.eye(4)
    aside[0, 3] = 0.3
    assert sides_reach_px(DOWN, at_centre, 0.04) < 1e-6
    assert abs(sides_reach_px(DOWN, aside, 0.04) - 200.0 * (0.3 / 0.98 - 0.3 / 1.02)) < 1e-6
    assert sides_reach_px(DOWN, aside, 0.0) == 0.0


class HandOverLid:
    """An arm that holds the lid with its tool at ``tool_pose`` (the lid's origin) until told it
    let go."""

    def __init__(self, tool_pose: np.ndarray = np.eye(4)) -> None:
        self.holding: str | None = "lid"
        self.kinematics = SimpleNamespace(transform_tool_to_world=lambda q: SimpleNamespace(homogeneous=tool_pose))

    def held_object(self) -> str | None:
        return self.holding

    def joint_positions_rad(self) -> np.ndarray:
        return np.zeros(7)


@dataclass
class LidInHand(LidOnTable):
    """The lid's world, the lid held at t = 0 by a hand whose grip the robot knows."""

    arms: dict = field(default_factory=lambda: {"right": HandOverLid()})
    knowledge: SimpleNamespace = field(default_factory=lambda: SimpleNamespace(
        transforms_object_to_tool={"lid": np.eye(4)}))


def test_a_region_lost_after_its_hand_let_go_takes_up_where_the_hand_set_it_down_again():
    """The hand hid the lid as it let go, and the image pruned the particles put where it set it
    down (scripted: every particle 10 cm aside): the region is lost, and where the hand set the
    lid down comes back as a hypothesis, which the frame showing the lid there takes up."""
    world = LidInHand()
    tracking = RegionTracking(world, ["lid"], (), np.random.default_rng(0))
    lid = frame_with_lid((99.5, 79.5))
    tracking.step(lid, {})
    world.arms["right"].holding = None
    tracking.step(lid, {})  # let go: half the particles where the hand set it down
    tracker = tracking.followers["lid"]
    tracker.particles[:, 0, 3] += 0.1
    tracking.step(lid, {})
    assert explains_nothing(tracker.estimate)
    for _ in range(3):
        tracking.step(lid, {})
    assert not explains_nothing(tracker.estimate)
    assert np.linalg.norm(tracker.estimate.pose[:2, 3]) < 2 * MM_PER_PX * 1e-3


@dataclass
class BoxInHand(BoxStanding):
    """The standing box's world, the box held at t = 0 by a hand at its centre, its grip known."""

    arms: dict = field(default_factory=lambda: {"right": HandOverLid(standing_box(0.3))})
    knowledge: SimpleNamespace = field(default_factory=lambda: SimpleNamespace(
        transforms_object_to_tool={"lid": np.eye(4)}))


def test_a_solid_let_go_rests_at_the_height_its_hand_set_it_down_at():
    """The camera looking down cannot see height: particles drifted 5 cm up while held (scripted)
    are put back, once the hand lets go, at the height it set the box down at — not only the
    half proposed there."""
    world = BoxInHand()
    tracking = RegionTracking(world, ["lid"], (), np.random.default_rng(0))
    image, _ = frame_with_box(standing_box(0.3))
    tracking.step(image, {})
    tracker = tracking.followers["lid"]
    tracker.particles[:, 2, 3] += 0.05
    world.arms["right"].holding = None
    tracking.step(image, {})
    assert tracker.drawn_from_hull and np.all(np.abs(tracker.particles[:, 2, 3] - BOX_HALF_M) < 0.003)
