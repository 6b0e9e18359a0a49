"""The executive's camera on scripted regions: a tracked region that lost its object makes the
check say it cannot tell, never a relation — a cut one unless the pair's other region covers
it, a planar one whatever covers it."""

from pathlib import Path
from types import SimpleNamespace

import cv2
import numpy as np

from executive.eye import LOST_MATCH_SHARE, Eye
from executive.specs import DeltaSpec
from perception.hierarchy import ObjectView, Relation
from perception.overlay import CONTOUR_B_RGB
from perception.tracker import TrackEstimate
from tests.perception.synthetic import compose, flat_view, rectangle

PAN = flat_view(rectangle(0, 120, 0, 160), np.array([40, 40, 45], np.uint8))
EGG = flat_view(rectangle(40, 70, 50, 90), np.array([235, 235, 225], np.uint8))
BLADE_APART = flat_view(rectangle(80, 110, 20, 140), np.array([40, 90, 200], np.uint8))
BLADE_OVER_EGG = flat_view(rectangle(30, 80, 40, 100), np.array([40, 90, 200], np.uint8))


class StillRegions:
    """Regions that stay where they are, never lost; the fakes below change one answer each."""

    def __init__(self, views: dict[str, ObjectView]) -> None:
        self.views = views

    def step(self, image, hidden, robot_mask) -> None:
        pass

    def view(self, name: str) -> ObjectView:
        return self.views[name]

    def planar_estimate(self, name: str):
        return None

    def stand_in_shares(self, name: str) -> tuple[float, float] | None:
        return None


def eye_on(frame: np.ndarray, tracking: StillRegions, pairs: tuple[tuple[str, str], ...] = (),
           frames_dir: Path | None = None) -> Eye:
    """An eye whose camera always shows ``frame``, with no robot in it."""
    world = SimpleNamespace(camera=None, image_rgb=lambda: frame, robot_mask=lambda: np.zeros(frame.shape[:2], bool))
    return Eye(world, frames_dir, tracking, pairs=pairs)  # type: ignore[arg-type]


class ScriptedTracking(StillRegions):
    """The blade and the egg, both cut anew each frame; the egg's cut reports ``egg_share`` of
    itself matched, and ``kept_share`` in the frame whose cut stands in."""

    def __init__(self, blade: ObjectView, egg_share: float, kept_share: float) -> None:
        super().__init__({"blade": blade, "egg": EGG})
        self.egg_share = egg_share
        self.kept_share = kept_share

    def stand_in_shares(self, name: str) -> tuple[float, float] | None:
        # The egg's cut failed: its last region stands in.
        return (self.egg_share, self.kept_share) if name == "egg" else None


def check(frame: np.ndarray, blade: ObjectView, egg_share: float, kept_share: float = 0.9):
    eye = eye_on(frame, ScriptedTracking(blade, egg_share, kept_share), pairs=(("blade", "egg"),))
    eye.perceive()  # the frame before: what the blade covered of the egg then
    return eye.check_pair("blade", "egg", DeltaSpec(), "blade vs egg")


def test_a_cut_region_showing_its_colours_is_judged():
    observation = check(compose(PAN, EGG, BLADE_APART), BLADE_APART, 0.9)
    assert observation.cannot_tell is None and observation.relation is Relation.INDEPENDENT


def test_a_cut_region_that_no_longer_shows_its_colours_is_lost_not_judged():
    """The egg pushed away: its last region stands in, over bare pan — which, not being the
    check's other region, does not count as covering it."""
    observation = check(compose(PAN, BLADE_APART), BLADE_APART, LOST_MATCH_SHARE - 0.2)
    assert observation.relation is None and observation.delta_m is None
    assert observation.cannot_tell == "egg's region is lost (no cut found it; only 0.30 of it shows its colours)"


def test_a_region_the_checks_other_region_covers_is_judged_however_little_of_it_shows():
    """The blade come down over the egg: none of the egg shows, and the blade is over it."""
    observation = check(compose(PAN, EGG, BLADE_OVER_EGG), BLADE_OVER_EGG, 0.0)
    assert observation.cannot_tell is None and observation.relation is Relation.ONE_WAY_UP


def test_a_cut_that_leaked_before_it_failed_is_lost_though_the_other_region_covers_it():
    """serve_egg seed 904: the egg's cut spread into the dish's highlight, was kept showing
    under half its colours, then failed; its stand-in lay over the dish, which the check read
    as the dish over the egg. The same picture as above, from a cut that was never sound."""
    observation = check(compose(PAN, EGG, BLADE_OVER_EGG), BLADE_OVER_EGG, 0.0, kept_share=LOST_MATCH_SHARE - 0.05)
    assert observation.relation is None
    assert observation.cannot_tell == ("egg's region is lost (no cut found it; only 0.00 of it shows its colours, "
                                       "and the cut standing in showed 0.45 of them)")


POT = flat_view(rectangle(30, 90, 40, 110), np.array([190, 50, 40], np.uint8))
LID_OVER_POT = flat_view(rectangle(25, 85, 35, 105), np.array([215, 215, 75], np.uint8))


class KnockedPotTracking(StillRegions):
    """A lid's region and a pot's planar one that no longer explains the frame where it shows
    (``pot_likelihood``), its boundary in sight."""

    def __init__(self, pot_likelihood: float) -> None:
        super().__init__({"lid": LID_OVER_POT, "pot": POT})
        self.pot_likelihood = pot_likelihood

    def planar_estimate(self, name: str):
        likelihood = self.pot_likelihood if name == "pot" else 1.0
        return TrackEstimate(pose=np.eye(4), view=self.views[name], likelihood=likelihood, effective_particles=200.0)


def check_lid(frame: np.ndarray, pot_likelihood: float, frames_dir: Path | None = None):
    eye = eye_on(frame, KnockedPotTracking(pot_likelihood), pairs=(("lid", "pot"),), frames_dir=frames_dir)
    eye.perceive()
    return eye.check_pair("lid", "pot", DeltaSpec(), "lid vs pot")


def test_a_planar_region_that_explains_nothing_where_it_shows_is_lost_though_the_other_covers_it():
    """The lid came down where the pot was thought to be; the pot, knocked away, is not there:
    the lid covers most of the pot's region, and the rest of it shows bare table."""
    frame = compose(PAN, LID_OVER_POT)
    observation = check_lid(frame, pot_likelihood=0.01)
    assert observation.relation is None
    assert observation.cannot_tell == "pot's region is lost (it explains 0.01 of the frame)"
    assert check_lid(compose(PAN, POT, LID_OVER_POT), pot_likelihood=0.6).relation is Relation.ONE_WAY_UP


def test_a_region_lost_under_the_robots_links_says_so():
    """The hand withdrew straight up over the pot: its links cover most of the pot's region,
    and the reason names them, as what a retreat aside would mend."""
    frame = compose(PAN, LID_OVER_POT)
    eye = eye_on(frame, KnockedPotTracking(pot_likelihood=0.01), pairs=(("lid", "pot"),))
    links = np.zeros(frame.shape[:2], bool)
    links[20:80, 30:120] = True
    eye.world.robot_mask = lambda: links
    eye.perceive()
    observation = eye.check_pair("lid", "pot", DeltaSpec(), "lid vs pot")
    assert observation.relation is None
    assert observation.cannot_tell == \
        "pot's region is lost under the robot's links (83% of it behind them; it explains 0.01 of the frame)"


def test_the_picture_of_a_check_whose_region_is_lost_shows_where_that_region_stood(tmp_path):
    """Not the bare frame: the pot's region outlined where the tracker left it, so that a run's
    reader sees what the tracker followed."""
    observation = check_lid(compose(PAN, LID_OVER_POT), pot_likelihood=0.01, frames_dir=tmp_path)
    picture = cv2.cvtColor(cv2.imread(observation.frame_path), cv2.COLOR_BGR2RGB)
    assert picture.shape[0] > PAN.mask.shape[0] and np.all(picture == CONTOUR_B_RGB, axis=-1).any()


def test_a_mutual_goal_is_not_reached_on_a_strip_along_a_region_too_big_at_one_end():
    """sleeve_over_card seed 715 in small: the sleeve wholly over the card, its region 4 px too
    long at its mouth, so 3 px of the card beside it lie inside it. A check that wants mutual
    (the card inside) cannot tell; one that wants anything else reads the relation as it is."""
    card = flat_view(rectangle(30, 90, 20, 120), np.array([232, 195, 36], np.uint8))
    sleeve = flat_view(rectangle(20, 100, 60, 150), np.array([23, 146, 60], np.uint8))
    sleeve_region = flat_view(rectangle(20, 100, 56, 150), np.array([23, 146, 60], np.uint8))
    eye = eye_on(compose(card, sleeve), StillRegions({"sleeve": sleeve_region, "card": card}))
    wanting_inside = eye.check_pair("sleeve", "card", DeltaSpec(), "sleeve vs card", Relation.MUTUAL)
    assert wanting_inside.relation is None and wanting_inside.cannot_tell.startswith("the votes do not decide")
    assert wanting_inside.delta_m is not None  # both regions seen: δ measured (here of no components)
    assert eye.check_pair("sleeve", "card", DeltaSpec(), "sleeve vs card").relation is Relation.MUTUAL
