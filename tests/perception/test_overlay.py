"""Check pictures: a judged check shows the regions and every pixel's vote; one that could not
be judged shows where its regions stood on the frame, beside the frame as the camera saw it."""

import numpy as np

from perception.hierarchy import ObjectView, estimate_hierarchy
from perception.overlay import CONTOUR_A_RGB, CONTOUR_B_RGB, cannot_tell_picture, check_picture
from tests.perception.synthetic import GREEN_RGB, HEIGHT_PX, RED_RGB, TABLE_RGB, WIDTH_PX, compose, flat_view, rectangle

TABLE = flat_view(np.ones((HEIGHT_PX, WIDTH_PX), bool), TABLE_RGB)
SHEET = flat_view(rectangle(20, 60, 20, 70), RED_RGB)
LOST_REGION = flat_view(rectangle(70, 100, 100, 150), GREEN_RGB)  # where nothing green is
NOWHERE = ObjectView(mask=np.zeros((HEIGHT_PX, WIDTH_PX), bool),
                     appearance=np.zeros((HEIGHT_PX, WIDTH_PX, 3), np.uint8))


def shows(picture: np.ndarray, rgb: tuple[int, int, int]) -> bool:
    return bool(np.all(picture == np.array(rgb, np.uint8), axis=-1).any())


def test_a_check_that_could_not_be_judged_outlines_both_regions_where_they_stand_beside_the_bare_frame():
    frame = compose(TABLE, SHEET)
    picture = cannot_tell_picture(frame, SHEET, LOST_REGION, "sheet vs card: cannot tell, card's region is lost",
                                  scale=2)
    panel_width = 2 * WIDTH_PX
    regions, camera = picture[:2 * HEIGHT_PX, :panel_width], picture[:2 * HEIGHT_PX, panel_width:2 * panel_width]
    assert shows(regions, CONTOUR_A_RGB) and shows(regions, CONTOUR_B_RGB)
    # The lost region's outline at its scaled place: row 70, columns 100-149.
    assert np.array_equal(regions[2 * 70, 2 * 120], CONTOUR_B_RGB)
    assert np.array_equal(camera, np.repeat(np.repeat(frame, 2, axis=0), 2, axis=1))
    assert picture.shape[0] > 2 * HEIGHT_PX  # the band with the reason under the panels


def test_a_check_picture_focuses_on_the_regions_in_view_or_shows_the_whole_frame_if_none_is():
    frame = compose(TABLE, SHEET)
    focused = cannot_tell_picture(frame, SHEET, NOWHERE, "card is not in view", scale=1, focus_padding_px=5)
    panels_height = focused.shape[0] - 30
    assert panels_height == (60 + 5) - (20 - 5)  # the sheet's rows grown by the padding
    whole = cannot_tell_picture(frame, NOWHERE, NOWHERE, "neither is in view", scale=1, focus_padding_px=5)
    assert whole.shape[0] - 30 == HEIGHT_PX
    assert np.array_equal(whole[:HEIGHT_PX, WIDTH_PX:2 * WIDTH_PX], frame)


def test_a_judged_check_picture_tints_the_votes_and_carries_the_legend():
    card = flat_view(rectangle(40, 80, 50, 110), GREEN_RGB)
    frame = compose(TABLE, SHEET, card)
    result = estimate_hierarchy(frame, card, SHEET)
    picture = check_picture(frame, card, SHEET, result, scale=1)
    votes = picture[:HEIGHT_PX, WIDTH_PX:2 * WIDTH_PX]
    assert result.votes_a_px > 0
    assert not np.array_equal(votes, frame)  # A's votes tinted over the frame
    assert picture.shape[0] == HEIGHT_PX + 54  # the verdict and the legend
