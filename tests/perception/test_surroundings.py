"""The colours around a pair: the table's, and a third body's where it reaches past the pair —
but never the robot's, which the occluder mask already names."""

import numpy as np

from perception import surroundings
from perception.hierarchy import HierarchyParams
from tests.perception.synthetic import ARM_RGB, TABLE_RGB, rectangle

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
