"""Bringing templates onto the frame: each object's own pixels, the light they are seen under,
and the shift and tolerance its template is matched at."""

import numpy as np
import pytest

from perception import colour, template_fit
from perception.hierarchy import HierarchyParams, ObjectView
from tests.perception.synthetic import (
    ARM_RGB,
    GREEN_RGB,
    RED_RGB,
    TABLE_RGB,
    compose,
    flat_view,
    rectangle,
    shifted,
    with_noise,
)

RED_SHEET = flat_view(rectangle(20, 80, 20, 100), RED_RGB)
GREEN_SHEET = flat_view(rectangle(50, 110, 60, 140), GREEN_RGB)


def test_own_samples_are_pixels_only_that_object_covers_and_at_most_the_limit():
    ys, xs = template_fit.own_samples(RED_SHEET, GREEN_SHEET.mask, 100)
    assert 0 < len(ys) <= 100
    assert RED_SHEET.mask[ys, xs].all() and not GREEN_SHEET.mask[ys, xs].any()
    all_ys, _ = template_fit.own_samples(RED_SHEET, None, 10_000)
    assert len(all_ys) == np.count_nonzero(RED_SHEET.mask[::2, ::2])


def test_light_gain_is_found_under_a_third_object_hiding_most_of_a_sheet():
    gain_rgb = np.array([1.2, 0.9, 1.05])
    image = compose(GREEN_SHEET, RED_SHEET).astype(np.float32) * gain_rgb
    image[rectangle(20, 70, 20, 100)] = ARM_RGB  # most of the red sheet's own pixels
    image = with_noise(np.clip(image, 0, 255).astype(np.uint8), np.random.default_rng(2), 4.0)
    params = HierarchyParams()
    own = [template_fit.own_samples(view, other.mask, params.max_gain_samples)
           for view, other in ((RED_SHEET, GREEN_SHEET), (GREEN_SHEET, RED_SHEET))]
    gain_red, gain_green = template_fit.light_gains(image, ((RED_SHEET, own[0]), (GREEN_SHEET, own[1])), params)
    # The grey arm, the colour cast undone, would pass for neither sheet: the gains are the light's.
    assert np.allclose(gain_green, gain_rgb, atol=0.04)
    assert np.allclose(gain_red, gain_rgb, atol=0.06)


def test_a_bar_over_most_of_the_larger_sheets_own_pixels_does_not_outvote_the_smaller_seen_whole():
    """Two mauve sheets; a pale grey bar, reaching no farther than the pair (the ring's palette
    does not know it), hides three quarters of the larger one's own pixels. A plausible light,
    less red and more green, turns that sheet's template into the bar's grey: counted pixel by
    pixel, its bar would set the scene's light and leave the smaller sheet, seen whole, matching
    nothing. Each sheet's share weighs as one, and both gains are the light's."""
    small = flat_view(rectangle(10, 26, 10, 30), np.array([198, 160, 188], np.uint8))
    large = flat_view(rectangle(30, 110, 40, 118), np.array([205, 159, 200], np.uint8))
    light_rgb = np.array([1.03, 1.08, 1.14])
    image = compose(large, small).astype(np.float32)
    image[large.mask | small.mask] *= light_rgb
    image[rectangle(50, 110, 40, 118)] = (194, 192, 199)
    image = with_noise(np.clip(image, 0, 255).astype(np.uint8), np.random.default_rng(8), 4.0)
    params = HierarchyParams()
    own = [template_fit.own_samples(view, other.mask, params.max_gain_samples)
           for view, other in ((small, large), (large, small))]
    assert len(own[1][0]) > 2 * len(own[0][0])
    gain_small, gain_large = template_fit.light_gains(image, ((small, own[0]), (large, own[1])), params)
    assert np.allclose(gain_small, light_rgb, atol=0.03)
    assert np.allclose(gain_large, light_rgb, atol=0.03)


def test_a_blue_sheet_too_dark_in_red_to_read_its_ratio_still_gives_the_lights_green_and_blue():
    """Every pixel of the blue sheet is darker than DARKEST_RATIO_LEVEL in red; the other sheet
    shows too few pixels of its own to measure a light. The light's green and blue are read off
    the blue sheet, its red is theirs' mean (a light of no colour where nothing says)."""
    blue = flat_view(rectangle(20, 110, 20, 150), np.array([12, 97, 207], np.uint8))
    pale = flat_view(rectangle(19, 60, 30, 100), np.array([165, 171, 202], np.uint8))
    light_rgb = np.array([1.05, 1.10, 1.15])
    image = compose(blue, pale).astype(np.float32)
    image[blue.mask | pale.mask] *= light_rgb
    image = with_noise(np.clip(image, 0, 255).astype(np.uint8), np.random.default_rng(5), 4.0)
    params = HierarchyParams()
    own = [template_fit.own_samples(view, other.mask, params.max_gain_samples)
           for view, other in ((pale, blue), (blue, pale))]
    assert len(own[0][0]) < params.min_gain_samples
    gain_pale, gain_blue = template_fit.light_gains(image, ((pale, own[0]), (blue, own[1])), params)
    assert np.allclose(gain_blue[1:], light_rgb[1:], atol=0.02)
    assert gain_blue[0] == pytest.approx(gain_blue[1:].mean())
    assert np.allclose(gain_pale, gain_blue)


def test_own_samples_the_surroundings_explain_are_not_the_objects():
    """A bar the colour of the palette's grey lies across most of the red sheet's own pixels:
    only the red ones are kept; with every one of them the palette's colour, none is."""
    image = compose(GREEN_SHEET, RED_SHEET)
    image[rectangle(20, 60, 0, 160)] = ARM_RGB
    image = with_noise(image, np.random.default_rng(3), 4.0)
    params = HierarchyParams()
    palette = np.array([ARM_RGB], np.float32)
    own = template_fit.own_samples(RED_SHEET, GREEN_SHEET.mask, params.max_gain_samples)
    ys, xs = template_fit.beyond_palette(own, image, palette, params)
    assert 0 < len(ys) < len(own[0])
    assert (ys >= 60).all()
    hidden = flat_view(rectangle(20, 60, 20, 100), RED_RGB)
    ys, _ = template_fit.beyond_palette(template_fit.own_samples(hidden, None, 400), image, palette, params)
    assert len(ys) == 0


def test_own_samples_nearer_the_lit_template_than_the_palette_are_kept_and_none_of_the_palettes_own_colour():
    """A bar of the palette's grey lies across most of the red sheet's own pixels: the samples
    kept are the red ones; a sheet of the bar's own colour keeps none."""
    image = compose(GREEN_SHEET, RED_SHEET)
    image[rectangle(20, 60, 0, 160)] = ARM_RGB
    image = with_noise(image, np.random.default_rng(3), 8.0)
    palette = np.array([ARM_RGB], np.float32)
    own = template_fit.own_samples(RED_SHEET, GREEN_SHEET.mask, 400)
    ys, xs = template_fit.nearer_template_than_palette(own, colour.patch_means(image, own), RED_SHEET, np.ones(3),
                                                       palette, 10.0)
    assert (ys >= 60).all() and len(ys) == np.count_nonzero(own[0] >= 60)
    grey = flat_view(rectangle(20, 60, 20, 100), ARM_RGB)
    grey_own = template_fit.own_samples(grey, None, 400)
    ys, _ = template_fit.nearer_template_than_palette(grey_own, colour.patch_means(image, grey_own), grey,
                                                      np.ones(3), palette, 10.0)
    assert len(ys) == 0


def test_a_template_off_by_a_pixel_is_shifted_back_and_its_tolerance_measured():
    striped = np.zeros((120, 160, 3), np.uint8)
    striped[RED_SHEET.mask] = RED_RGB
    striped[:, ::4][RED_SHEET.mask[:, ::4]] = (90, 20, 20)  # vertical print, one column in four
    template = type(RED_SHEET)(mask=RED_SHEET.mask, appearance=striped)
    image = with_noise(np.roll(striped, 1, axis=1), np.random.default_rng(4), 8.0)  # the scene 1 px right
    params = HierarchyParams()
    own = template_fit.own_samples(template, None, params.max_gain_samples)
    fit = template_fit.fit_template(image, template, own, np.ones(3), params)
    assert fit.shift_yx == (0, -1)
    assert params.min_match_tolerance <= fit.tolerance < params.match_tolerance


def test_edge_samples_lie_along_the_outline_either_side_but_not_where_the_other_region_meets_it():
    ys, xs = template_fit.edge_samples(RED_SHEET, GREEN_SHEET.mask, 2, 10_000)
    inside = RED_SHEET.mask[ys, xs]
    assert inside.any() and not inside.all()  # both sides of the outline
    rows_off, cols_off = np.minimum(np.abs(ys - 20), np.abs(ys - 79)), np.minimum(np.abs(xs - 20), np.abs(xs - 99))
    assert (np.minimum(rows_off, cols_off) <= 2).all()  # the sheet covers rows 20-79, columns 20-99
    assert not ((ys >= 48) & (xs >= 58)).any()  # within the margin of the green sheet's region
    assert len(template_fit.edge_samples(RED_SHEET, None, 2, 100)[0]) == 100


@pytest.mark.parametrize("shift_yx", [(2, -1), (-1, 2), (1, 1), (-2, -2)])
def test_a_plain_sheet_off_with_its_region_is_aligned_by_its_outline(shift_yx):
    """A plain sheet's own pixels match its template at every shift; its outline does not: the
    region moved back over the sheet covers no table and leaves none of the sheet uncovered."""
    sheet = flat_view(rectangle(30, 90, 40, 120), RED_RGB)
    image = with_noise(compose(sheet), np.random.default_rng(6), 8.0)
    view = shifted(sheet, *shift_yx)
    params = HierarchyParams()
    own = template_fit.own_samples(view, None, params.max_gain_samples)
    edge = template_fit.edge_samples(view, None, params.boundary_margin_px, params.max_gain_samples)
    palette = np.array([TABLE_RGB], np.float32)
    assert template_fit.fit_template(image, view, own, np.ones(3), params, edge, palette).shift_yx == shift_yx
    assert template_fit.fit_template(image, view, own, np.ones(3), params).shift_yx == (0, 0)


@pytest.mark.parametrize("shift_yx", [(0, 2), (1, 1), (-1, 2)])
def test_an_outline_seen_on_one_side_aligns_the_sheet_both_ways_as_the_table_it_would_claim_counts(shift_yx):
    """The red sheet's left part lies under the green one, so its outline shows on the right
    only. Without the surroundings' colours a table pixel the region leaves uncovered costs the
    truncation, as much as one it covers: nothing says which way along x the region is off."""
    red = flat_view(rectangle(30, 90, 40, 120), RED_RGB)
    green = flat_view(rectangle(20, 100, 10, 70), GREEN_RGB)
    image = with_noise(compose(red, green), np.random.default_rng(7), 8.0)
    view = shifted(red, *shift_yx)
    params = HierarchyParams()
    own = template_fit.own_samples(view, green.mask, params.max_gain_samples)
    edge = template_fit.edge_samples(view, green.mask, params.boundary_margin_px, params.max_gain_samples)
    palette = np.array([TABLE_RGB], np.float32)
    assert template_fit.fit_template(image, view, own, np.ones(3), params, edge, palette).shift_yx == shift_yx
    unaligned = template_fit.fit_template(image, view, own, np.ones(3), params, edge).shift_yx
    assert unaligned[1] == 0  # no palette: every uncovered pixel costs the truncation, table or not


def barred_sheet(rng: np.random.Generator) -> tuple[np.ndarray, ObjectView]:
    """A plain red sheet with a grey bar down its left edge and another along its top, both
    reaching past it, on the table."""
    sheet = flat_view(rectangle(30, 90, 40, 120), RED_RGB)
    image = compose(sheet)
    image[rectangle(20, 100, 30, 60)] = ARM_RGB
    image[rectangle(20, 40, 30, 130)] = ARM_RGB
    return with_noise(image, rng, 8.0), sheet


def test_the_colours_covering_an_object_are_those_of_the_surroundings_seen_well_inside_it():
    image, sheet = barred_sheet(np.random.default_rng(0))
    params = HierarchyParams()
    palette = np.array([TABLE_RGB, ARM_RGB], np.float32)
    own = template_fit.own_samples(shifted(sheet, 2, -2), None, params.max_gain_samples)
    covering = template_fit.covering_colours(image, shifted(sheet, 2, -2), own, palette, params)
    assert covering.tolist() == [ARM_RGB.tolist()]  # not the table, though a region 2 px off shows some


@pytest.mark.parametrize("shift_yx", [(1, 2), (-2, 1), (2, -2)])
def test_a_bar_across_a_sheets_outline_does_not_pull_its_region_off_it(shift_yx):
    """The bar's pixels match the palette, so uncovered they cost little, and covered they do
    not match the sheet: left in, the outline under the bars would pull the region off them."""
    image, sheet = barred_sheet(np.random.default_rng(1))
    view = shifted(sheet, *shift_yx)
    params = HierarchyParams()
    palette = np.array([TABLE_RGB, ARM_RGB], np.float32)
    all_own = template_fit.own_samples(view, None, params.max_gain_samples)
    own = template_fit.beyond_palette(all_own, image, palette, params)
    outline = template_fit.outline_samples(image, view, np.zeros_like(view.mask), all_own, palette, params)
    assert template_fit.fit_template(image, view, own, np.ones(3), params, outline, palette).shift_yx == shift_yx
    edge = template_fit.edge_samples(view, None, params.boundary_margin_px, params.max_edge_samples)
    assert template_fit.fit_template(image, view, own, np.ones(3), params, edge, palette).shift_yx != shift_yx


def test_shifts_come_nearest_zero_first_in_row_major_order_among_equals_and_cannot_be_changed():
    shifts = template_fit.shifts_nearest_first(1)
    assert shifts.tolist() == [[0, 0], [-1, 0], [0, -1], [0, 1], [1, 0], [-1, -1], [-1, 1], [1, -1], [1, 1]]
    assert len(template_fit.shifts_nearest_first(2)) == 25
    with pytest.raises(ValueError):
        shifts[0, 0] = 5  # shared by every estimate: read-only


@pytest.mark.parametrize("rows", [1, 2, 7, 40])
def test_channel_medians_are_each_channels_median_of_the_ratios_it_could_read(rows):
    rng = np.random.default_rng(rows)
    ratios = rng.uniform(0.5, 1.5, (rows, 3)).astype(np.float32)
    ratios[rng.random((rows, 3)) < 0.3] = np.nan
    ratios[:, 2] = np.nan  # a channel too dark to read anywhere
    ratios[0, :2] = (0.9, 1.1)  # every other channel read at least once
    fallback = np.array([2.0, 2.0, 1.25], np.float32)

    gains = template_fit._channel_medians(ratios, fallback)

    assert gains.dtype == np.float32
    assert np.array_equal(gains[:2], np.nanmedian(ratios[:, :2], axis=0).astype(np.float32))
    assert gains[2] == fallback[2]
    assert template_fit._channel_medians(ratios)[2] == pytest.approx(gains[:2].mean())
