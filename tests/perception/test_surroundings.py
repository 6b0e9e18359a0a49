"""The colours around a pair: the table's, and a third body's where it reaches past the pair or
lies over either object's own pixels — but never the robot's, which the occluder mask already
names, nor the pair's own."""

import numpy as np

from perception import colour, surroundings, template_fit
from perception.hierarchy import HierarchyParams
from perception.template_fit import TemplateFit
from tests.perception.synthetic import ARM_RGB, TABLE_RGB, compose, flat_view, rectangle

PAIR = rectangle(20, 80, 20, 100) | rectangle(50, 110, 60, 140)  # two sheets' regions
ARM = rectangle(55, 68, 0, 160)  # across the frame, past both sheets


def _frame_with_arm() -> np.ndarray:
    image = np.empty((*ARM.shape, 3), np.uint8)
    image[:] = TABLE_RGB
    image[ARM] = ARM_RGB
    return image


def _nearest_l1(palette: np.ndarray, rgb: np.ndarray) -> float:
    return float(np.abs(palette - rgb.astype(np.float32)).sum(axis=1).min())


def test_palette_holds_the_table_and_an_arm_reaching_past_the_pair():
    palette = surroundings.palette(_frame_with_arm(), PAIR, None, HierarchyParams())
    assert len(palette) == 2
    assert _nearest_l1(palette, TABLE_RGB) == 0.0 and _nearest_l1(palette, ARM_RGB) == 0.0


def test_palette_leaves_out_the_robots_own_pixels():
    palette = surroundings.palette(_frame_with_arm(), PAIR, ARM, HierarchyParams())
    assert len(palette) == 1 and _nearest_l1(palette, TABLE_RGB) == 0.0


def test_palette_distance_is_each_pixels_distance_to_the_nearest_colour():
    image = _frame_with_arm()
    planes = tuple(np.ascontiguousarray(image[..., k]) for k in range(3))
    palette = np.array([TABLE_RGB, (0, 0, 0)], np.float32)
    distance = surroundings.palette_distance(planes, palette)
    assert distance[~ARM].max() == 0
    assert int(distance[ARM].min()) == min(255, int(np.abs(ARM_RGB.astype(int) - TABLE_RGB).sum()))
    assert surroundings.palette_distance(planes, np.zeros((0, 3), np.float32)) is None


SHEET_A = flat_view(rectangle(20, 80, 20, 100), np.array([200, 60, 60], np.uint8))
SHEET_B = flat_view(rectangle(50, 100, 60, 114), np.array([205, 172, 194], np.uint8))
UNLIT = TemplateFit(shift_yx=(0, 0), gain=np.ones(3, np.float32), tolerance=30.0)


def _over_b(bar_rgb: tuple[int, int, int], occluder_mask: np.ndarray | None = None) -> np.ndarray:
    """The colours over B's own pixels, a bar of ``bar_rgb`` across them."""
    image = compose(SHEET_B, SHEET_A)
    image[55:98, 88:100] = bar_rgb
    own = template_fit.own_samples(SHEET_B, SHEET_A.mask, HierarchyParams().max_gain_samples)
    return surroundings.over_own_pixels(SHEET_B, SHEET_A, own, colour.patch_means(image, own), UNLIT, UNLIT,
                                        np.zeros((0, 3), np.float32), occluder_mask, HierarchyParams())


def test_a_colour_over_an_objects_own_pixels_that_its_template_does_not_explain_is_a_third_bodys():
    assert _nearest_l1(_over_b((90, 140, 200)), np.array([90, 140, 200])) == 0.0
    assert len(_over_b((90, 140, 200), occluder_mask=rectangle(0, 120, 86, 102))) == 0


def test_no_colour_is_a_third_bodys_that_the_pair_itself_shows_or_its_template_explains():
    assert len(_over_b((60, 170, 70))) == 1  # nowhere in either sheet
    assert len(_over_b((200, 60, 60))) == 0  # A's paper: B's region may be drawn too small
    assert len(_over_b((210, 176, 198))) == 0  # within B's tolerance of its paper
