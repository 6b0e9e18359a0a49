"""The executive's region followers on synthetic frames: a deformable region whose cut leaks
into something of its colours keeps its last region instead."""

import numpy as np

from executive.tracking import DeformableRegion
from perception.hierarchy import ObjectView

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


def test_a_region_whose_egg_was_taken_away_says_how_little_of_it_shows_its_colours():
    template = egg_template()
    region = DeformableRegion(template)
    region.step(frame_with_egg(hand=False), [])
    assert region.match_share > 0.9 and region.cut_kept
    bare_pan = np.full_like(frame_with_egg(hand=False), PAN_RGB)
    region.step(bare_pan, [])
    assert not region.cut_kept and region.match_share < 0.1
    assert np.array_equal(region.view.mask, template.mask)  # the last region stands in, unsure of itself
