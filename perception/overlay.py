"""Pictures of a hierarchy check: the frame, both regions, every pixel's vote, and the verdict —
or, for a check that could not be judged, the regions where it found them and why."""

from __future__ import annotations

import cv2
import numpy as np

from perception.hierarchy import HierarchyResult, ObjectView, PixelLabel

CONTOUR_A_RGB = (255, 64, 64)
CONTOUR_B_RGB = (64, 160, 255)
_LABEL_RGB = {
    PixelLabel.VOTE_A: CONTOUR_A_RGB,
    PixelLabel.VOTE_B: CONTOUR_B_RGB,
    PixelLabel.BOUNDARY: (255, 255, 255),
    PixelLabel.ALIKE: (255, 255, 0),
    PixelLabel.NEITHER: (40, 40, 40),
    PixelLabel.AMBIGUOUS: (255, 0, 255),
    PixelLabel.INCOHERENT: (255, 160, 0),
}
LEGEND = ("votes A", "votes B", "boundary", "alike", "neither", "ambiguous", "incoherent")


def draw_regions(image: np.ndarray, view_a: ObjectView, view_b: ObjectView) -> np.ndarray:
    """The frame with A's region outlined in red and B's in blue (RGB uint8, a copy)."""
    canvas = image.copy()
    for view, colour in ((view_a, CONTOUR_A_RGB), (view_b, CONTOUR_B_RGB)):
        contours, _ = cv2.findContours(view.mask.astype(np.uint8), cv2.RETR_EXTERNAL,
                                       cv2.CHAIN_APPROX_NONE)
        cv2.drawContours(canvas, contours, -1, colour, 1)
    return canvas


def draw_votes(image: np.ndarray, result: HierarchyResult, opacity: float = 0.65) -> np.ndarray:
    """The frame with each overlap pixel tinted by its PixelLabel (RGB uint8, a copy)."""
    canvas = image.copy()
    labels = result.label_image(image.shape[:2])
    for label, colour in _LABEL_RGB.items():
        where = labels == label
        canvas[where] = ((1 - opacity) * canvas[where] + opacity * np.array(colour)).astype(np.uint8)
    return canvas


def check_picture(image: np.ndarray, view_a: ObjectView, view_b: ObjectView,
                  result: HierarchyResult, title: str = "", scale: int = 2,
                  focus_padding_px: int | None = None) -> np.ndarray:
    """Side by side: regions on the frame | votes on the frame, with the verdict and a legend.

    focus_padding_px: if given, both panels show only the two regions' bounding box grown by
    this much. Returns an RGB uint8 image, ``scale`` pixels per frame pixel, plus a text band.
    """
    verdict = (f"S = {result.relation.value}   votes A {result.votes_a_px} px, "
               f"B {result.votes_b_px} px, overlap {result.overlap_px} px"
               + ("" if result.conclusive else "   (inconclusive)"))
    return _picture([draw_regions(image, view_a, view_b), draw_votes(image, result)], (view_a, view_b),
                    (title + "   " if title else "") + verdict, scale, focus_padding_px, legend=True)


def cannot_tell_picture(image: np.ndarray, view_a: ObjectView, view_b: ObjectView, reason: str,
                        scale: int = 2, focus_padding_px: int | None = None) -> np.ndarray:
    """A check that could not be judged (a region lost or out of view), side by side: the
    regions where the check found them on the frame | the frame as the camera saw it, with the
    reason — so that a region the tracker lost shows where it went. Either region may be empty.
    focus_padding_px and the result as for check_picture (the whole frame when both are empty)."""
    return _picture([draw_regions(image, view_a, view_b), image.copy()], (view_a, view_b), reason, scale,
                    focus_padding_px, legend=False)


def _picture(panels: list[np.ndarray], views: tuple[ObjectView, ObjectView], text: str, scale: int,
             focus_padding_px: int | None, legend: bool) -> np.ndarray:
    """The panels side by side (cropped to the views' regions grown by focus_padding_px, when
    given and a region is not empty), ``scale`` times, over a band with ``text`` and the legend."""
    union = views[0].mask | views[1].mask
    if focus_padding_px is not None and union.any():
        rows, cols = np.nonzero(union)
        top, left = max(rows.min() - focus_padding_px, 0), max(cols.min() - focus_padding_px, 0)
        bottom, right = rows.max() + focus_padding_px + 1, cols.max() + focus_padding_px + 1
        panels = [panel[top:bottom, left:right] for panel in panels]
    height, width = panels[0].shape[:2]
    panels = [cv2.resize(p, (width * scale, height * scale), interpolation=cv2.INTER_NEAREST)
              for p in panels]
    band = np.full((54 if legend else 30, max(2 * width * scale, 640), 3), 255, np.uint8)
    cv2.putText(band, text, (6, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
    if legend:
        x = 6
        for name, colour in zip(LEGEND, _LABEL_RGB.values()):
            cv2.rectangle(band, (x, 30), (x + 12, 42), colour, -1)
            cv2.rectangle(band, (x, 30), (x + 12, 42), (0, 0, 0), 1)
            cv2.putText(band, name, (x + 16, 41), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 0, 0), 1,
                        cv2.LINE_AA)
            x += 24 + 8 * len(name)
    cv2.putText(panels[0], "A", (6, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.6, CONTOUR_A_RGB, 2)
    cv2.putText(panels[0], "B", (26, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.6, CONTOUR_B_RGB, 2)
    top = np.hstack(panels)
    if top.shape[1] < band.shape[1]:
        top = np.hstack([top, np.full((top.shape[0], band.shape[1] - top.shape[1], 3), 255, np.uint8)])
    return np.vstack([top, band])


def write_png(path: str, image_rgb: np.ndarray) -> None:
    """Write an RGB image as PNG (OpenCV wants BGR); raises OSError if it cannot."""
    if not cv2.imwrite(str(path), cv2.cvtColor(image_rgb, cv2.COLOR_RGB2BGR)):
        raise OSError(f"could not write {path}")
