"""Synthetic frames for the perception tests: flat or striped rectangles on a grey table."""

from __future__ import annotations

import numpy as np

from perception.hierarchy import ObjectView

HEIGHT_PX, WIDTH_PX = 120, 160
TABLE_RGB = np.array([110, 95, 80], np.uint8)
RED_RGB = np.array([200, 40, 40], np.uint8)
GREEN_RGB = np.array([40, 170, 60], np.uint8)
ARM_RGB = np.array([205, 205, 210], np.uint8)


def rectangle(top: int, bottom: int, left: int, right: int) -> np.ndarray:
    mask = np.zeros((HEIGHT_PX, WIDTH_PX), bool)
    mask[top:bottom, left:right] = True
    return mask


def flat_view(mask: np.ndarray, colour: np.ndarray) -> ObjectView:
    appearance = np.zeros((HEIGHT_PX, WIDTH_PX, 3), np.uint8)
    appearance[mask] = colour
    return ObjectView(mask=mask, appearance=appearance)


def striped_view(mask: np.ndarray, colour: np.ndarray, period_px: int = 8,
                 dark: float = 0.6) -> ObjectView:
    """Vertical stripes of ``colour`` and a darker shade of it."""
    columns = np.arange(WIDTH_PX)[None, :].repeat(HEIGHT_PX, axis=0)
    shade = np.where((columns // (period_px // 2)) % 2 == 0, 1.0, dark)
    texture = (colour[None, None, :] * shade[..., None]).astype(np.uint8)
    appearance = np.where(mask[..., None], texture, 0).astype(np.uint8)
    return ObjectView(mask=mask, appearance=appearance)


def compose(*views_bottom_to_top: ObjectView) -> np.ndarray:
    """The frame a camera sees: each view painted over the ones before it."""
    image = np.empty((HEIGHT_PX, WIDTH_PX, 3), np.uint8)
    image[:] = TABLE_RGB
    for view in views_bottom_to_top:
        image[view.mask] = view.appearance[view.mask]
    return image


def with_noise(image: np.ndarray, rng: np.random.Generator, sigma: float) -> np.ndarray:
    return np.clip(image + rng.normal(0.0, sigma, image.shape), 0, 255).astype(np.uint8)


def shifted(view: ObjectView, dy: int, dx: int) -> ObjectView:
    """The view moved by (dy, dx) px, as a tracker slightly off gives it."""
    return ObjectView(mask=np.roll(view.mask, (dy, dx), axis=(0, 1)),
                      appearance=np.roll(view.appearance, (dy, dx), axis=(0, 1)))
