"""Ground truth from the renderer, for evaluation only: nothing in a tree may read it.

The true occlusion relation of two bodies compares the segmentation buffer of the scene with
their amodal masks (each body rendered alone): in the overlap of the two amodal masks, which
body does the camera actually see?
"""

from __future__ import annotations

import cv2
import numpy as np

from perception.hierarchy import Relation


def true_relation(body_id_image: np.ndarray, body_a: int, mask_a: np.ndarray, body_b: int,
                  mask_b: np.ndarray, min_visible_px: int = 3,
                  link_image: np.ndarray | None = None, links_a: tuple[int, ...] | None = None,
                  links_b: tuple[int, ...] | None = None) -> Relation | None:
    """The relation the segmentation buffer gives, or None when it cannot say.

    body_id_image: HxW body ids of the scene render; mask_a, mask_b: the amodal masks; with
    link_image, links_a/links_b restrict what counts as seeing A or B to those links.
    A body counts as seen in the overlap when at least ``min_visible_px`` pixels of the overlap,
    away from its edge (the outermost pixel ring is left out), show it in patches at least
    3 px across (a 3x3 opening): along a long edge of a thin sheet, rasterisation shows a pixel
    or two of whatever lies beneath, and a thin sheet's edge poking through another where the
    solver let them interpenetrate shows as a strip as narrow — neither makes a pair mutual. An
    overlap with no pixel away from its edge is contact, independent. None: the overlap exists
    but a third body hides all of it.
    """
    visible = visible_in_overlap_px(body_id_image, body_a, mask_a, body_b, mask_b,
                                    link_image, links_a, links_b)
    if visible is None:
        return Relation.INDEPENDENT
    seen_a, seen_b = (count >= min_visible_px for count in visible)
    if seen_a and seen_b:
        return Relation.MUTUAL
    if seen_a:
        return Relation.ONE_WAY_UP
    if seen_b:
        return Relation.ONE_WAY_DOWN
    return None


def visible_in_overlap_px(body_id_image: np.ndarray, body_a: int, mask_a: np.ndarray, body_b: int,
                          mask_b: np.ndarray, link_image: np.ndarray | None = None,
                          links_a: tuple[int, ...] | None = None,
                          links_b: tuple[int, ...] | None = None) -> tuple[int, int] | None:
    """How many pixels of the overlap show A, and B, as true_relation counts them (away from the
    overlap's edge, in patches at least 3 px across) [px]; None when the regions do not overlap
    away from their edges."""
    overlap = mask_a & mask_b
    if not overlap.any():
        return None
    inner = cv2.erode(overlap.astype(np.uint8), np.ones((3, 3), np.uint8),
                      borderType=cv2.BORDER_CONSTANT, borderValue=0).astype(bool)
    if not inner.any():  # regions that only touch along an edge
        return None
    shows_a, shows_b = body_id_image == body_a, body_id_image == body_b
    if link_image is not None and links_a is not None:
        shows_a &= np.isin(link_image, links_a)
    if link_image is not None and links_b is not None:
        shows_b &= np.isin(link_image, links_b)
    return (int(np.count_nonzero(_patches(inner & shows_a))),
            int(np.count_nonzero(_patches(inner & shows_b))))


def _patches(mask: np.ndarray) -> np.ndarray:
    """The parts of a bool mask at least 3 px across."""
    return cv2.morphologyEx(mask.astype(np.uint8), cv2.MORPH_OPEN, np.ones((3, 3), np.uint8),
                            borderType=cv2.BORDER_CONSTANT, borderValue=0).astype(bool)
