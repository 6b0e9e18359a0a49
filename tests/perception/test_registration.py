"""Registering a region on a frame: to a fraction of a pixel where it shows itself, refused
where it does not."""

import numpy as np

from perception.hierarchy import ObjectView
from perception.registration import distinct_colours, register
from perception.segment import reference_colours

HEIGHT, WIDTH = 160, 200
TABLE, LID, KNOB = (190, 170, 140), (217, 217, 77), (25, 25, 25)
ROWS, COLS = np.mgrid[0:HEIGHT, 0:WIDTH]


def disc(centre_uv, radius_px: float) -> np.ndarray:
    return (COLS - centre_uv[0]) ** 2 + (ROWS - centre_uv[1]) ** 2 <= radius_px ** 2


def paint_lid(image: np.ndarray, centre_uv) -> None:
    image[disc(centre_uv, 30)] = LID
    image[disc(centre_uv, 5)] = KNOB


def lid_view(centre_uv) -> ObjectView:
    appearance = np.zeros((HEIGHT, WIDTH, 3), np.uint8)
    paint_lid(appearance, centre_uv)
    return ObjectView(mask=disc(centre_uv, 30), appearance=appearance)


def noisy_frame(rng: np.random.Generator, centre_uv, background=TABLE) -> np.ndarray:
    image = np.full((HEIGHT, WIDTH, 3), background, np.uint8)
    paint_lid(image, centre_uv)
    return np.clip(image + rng.normal(0.0, 8.0, image.shape), 0, 255).astype(np.uint8)


def test_a_lid_in_full_view_is_placed_to_an_eighth_of_a_pixel():
    """Fifty noisy frames, the lid up to 2 px off its template and at any fraction of a pixel."""
    rng = np.random.default_rng(3)
    worst = 0.0
    for _ in range(50):
        true_uv = np.array([100.0, 80.0]) + rng.uniform(-2.0, 2.0, 2)
        template_uv = np.round(true_uv) + rng.integers(-1, 2, 2)
        view = lid_view(template_uv)
        registration = register(noisy_frame(rng, true_uv), view, reference_colours(view.appearance, view.mask))
        assert registration is not None and registration.share > 0.95
        worst = max(worst, float(np.abs(template_uv + registration.shift_px - true_uv).max()))
    assert worst < 0.125


def test_a_lid_half_under_a_hand_is_not_placed():
    rng = np.random.default_rng(4)
    image = noisy_frame(rng, (100.0, 80.0))
    image[40:120, 100:170] = (235, 235, 235)  # the hand over its right half
    view = lid_view((100.0, 80.0))
    assert register(image, view, reference_colours(view.appearance, view.mask)) is None


def test_a_lid_on_a_table_of_its_own_colour_is_not_placed():
    """Only the knob tells where it is: the share falls off a sixth as fast as a lid's outline
    would make it, too shallow to place the lid by."""
    rng = np.random.default_rng(5)
    view = lid_view((100.0, 80.0))
    image = noisy_frame(rng, (100.3, 80.0), background=LID)
    assert register(image, view, reference_colours(view.appearance, view.mask)) is None


def test_a_lid_further_off_than_the_search_is_not_placed():
    rng = np.random.default_rng(6)
    view = lid_view((100.0, 80.0))
    assert register(noisy_frame(rng, (106.0, 80.0)), view, reference_colours(view.appearance, view.mask)) is None


def test_near_copies_of_a_reference_colour_count_as_one():
    colours = np.array([[217.0, 217.0, 77.0], [25.0, 25.0, 25.0], [217.0, 217.0, 77.00002], [220.0, 215.0, 80.0]])
    assert distinct_colours(colours, merge_l1=20.0).tolist() == [[217.0, 217.0, 77.0], [25.0, 25.0, 25.0]]
