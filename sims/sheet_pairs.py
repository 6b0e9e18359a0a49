"""Two sheets on a table under the head camera: rendered cases for the hierarchy estimator.

Each case is a seeded scene in which sheet A lies over B, under B, apart from B, or half inside
B (B is then a folder: a back sheet with an exposed lip and a front sheet above it). The
templates are rendered alone, the scene with everything, and the perturbations a real camera and
tracker bring are applied on request: sensor noise, templates lit by another light, templates
misregistered by a few pixels, textured sheets, and a grey "arm" hiding part of the overlap.
Ground truth comes from the segmentation buffer (sims.ground_truth), never from the design.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
import pybullet

from perception.hierarchy import ObjectView, Relation
from sims.camera import CameraSpec, Light, render, render_alone
from sims.ground_truth import true_relation, visible_in_overlap_px

SHEET_THICKNESS_M = 0.002
_PALETTE_RGB = np.array([
    [0.85, 0.15, 0.12], [0.15, 0.65, 0.25], [0.15, 0.30, 0.85], [0.95, 0.75, 0.10],
    [0.60, 0.20, 0.70], [0.10, 0.70, 0.75], [0.95, 0.45, 0.10], [0.85, 0.35, 0.60],
])
_TABLE_RGB = (0.55, 0.45, 0.35)
_ARM_RGB = (0.80, 0.80, 0.82)
_TEMPLATE_LIGHT = Light(direction_world=(-0.5, 0.3, 1.0), colour_rgb=(1.0, 0.92, 0.80),
                        ambient=0.5, diffuse=0.45, specular=0.05)


# Nearly normal to the table, as the paper chose its eye direction; a 0.15 m sheet spans ~90 px.
SHEET_CAMERA = CameraSpec(eye_world=(0.0, -0.04, 0.6))


@dataclass(frozen=True)
class Perturbations:
    """What a real camera and tracker do to the estimator's input.

    noise_sigma:        Gaussian sensor noise on the scene image [grey levels].
    template_light:     light the templates are rendered under (None: the scene's light).
    misregistration_px: each template (mask and appearance) shifted by up to this [px].
    textured:           sheets carry a random two-tone texture instead of a flat colour.
    occluder:           a grey box between camera and sheets hides part of the overlap.
    """

    noise_sigma: float = 0.0
    template_light: Light | None = None
    misregistration_px: int = 0
    textured: bool = False
    occluder: bool = False


CLEAN = Perturbations()
ALL_PERTURBATIONS = Perturbations(noise_sigma=8.0, template_light=_TEMPLATE_LIGHT,
                                  misregistration_px=2, textured=True, occluder=True)

TEXTURES = ("two_tone", "printed", "photo")
COLOUR_PAIRINGS = ("distinct", "similar", "same")


@dataclass(frozen=True)
class SheetLooks:
    """How the two sheets look, beyond what the camera does to them.

    colours:   "distinct" (palette colours ≥ 0.6 L1 apart), "similar" (0.15–0.4 L1 apart: one hue,
               two shades) or "same" (one colour).
    texture_a, texture_b: None (flat), "two_tone" (stripes or checks of the colour and a darker
               shade), "printed" (a light paper of the colour with dark print: marks ~ a letter
               wide), "photo" (smooth blotches of colours around it, as a photograph).
    """

    colours: str = "distinct"
    texture_a: str | None = None
    texture_b: str | None = None

    def __post_init__(self) -> None:
        if self.colours not in COLOUR_PAIRINGS:
            raise ValueError(f"unknown colours {self.colours!r}; valid: {', '.join(COLOUR_PAIRINGS)}")
        for texture in (self.texture_a, self.texture_b):
            if texture is not None and texture not in TEXTURES:
                raise ValueError(f"unknown texture {texture!r}; valid: {', '.join(TEXTURES)} or None")


# The classes the estimator is benched on (bench/hierarchy.py), by name.
LOOK_CLASSES = {
    "plain, distinct colours": SheetLooks("distinct"),
    "two-tone, distinct colours": SheetLooks("distinct", "two_tone", "two_tone"),
    "printed on both, similar hue": SheetLooks("similar", "printed", "printed"),
    "printed on plain, similar hue": SheetLooks("similar", "printed", None),
    "same colour, different texture": SheetLooks("same", "two_tone", "printed"),
    "photographic on both": SheetLooks("distinct", "photo", "photo"),
}


@dataclass(frozen=True)
class SheetPairCase:
    """A rendered case: the estimator's input, and the truth from the segmentation buffer.

    designed: the relation the scene was built for; truth: what the renderer shows (None when a
    third body hides the whole overlap); visible_px: how many overlap pixels show A, and B, as
    the truth counts them (0, 0 when the sheets do not overlap).
    """

    image: np.ndarray
    view_a: ObjectView
    view_b: ObjectView
    designed: Relation
    truth: Relation | None
    visible_px: tuple[int, int] = (0, 0)

    def clear(self, min_side_px: int) -> bool:
        """Whether the truth is there to be seen: known, and each side it names showing at least
        ``min_side_px`` pixels of the overlap (an apart pair is always clear)."""
        if self.truth is None:
            return False
        needs_a = self.truth in (Relation.ONE_WAY_UP, Relation.MUTUAL)
        needs_b = self.truth in (Relation.ONE_WAY_DOWN, Relation.MUTUAL)
        return (not needs_a or self.visible_px[0] >= min_side_px) and \
            (not needs_b or self.visible_px[1] >= min_side_px)


class SheetPairRenderer:
    """Owns one DIRECT PyBullet client and a folder for textures; use as a context manager."""

    def __init__(self, camera: CameraSpec = SHEET_CAMERA) -> None:
        self.camera = camera
        self._client = pybullet.connect(pybullet.DIRECT)
        self._textures = tempfile.TemporaryDirectory(prefix="sheet-textures-")
        self._textures_written = 0

    def __enter__(self) -> SheetPairRenderer:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()

    def close(self) -> None:
        if self._client >= 0:
            pybullet.disconnect(self._client)
            self._client = -1
            self._textures.cleanup()

    def render_case(self, rng: np.random.Generator, relation: Relation,
                    perturbations: Perturbations = CLEAN, looks: SheetLooks | None = None) -> SheetPairCase:
        """Build a scene for ``relation`` from ``rng``, render it, perturb it. ``looks``: the
        sheets' colours and textures (None: distinct colours, two-tone if perturbations.textured)."""
        if looks is None:
            texture = "two_tone" if perturbations.textured else None
            looks = SheetLooks("distinct", texture, texture)
        pybullet.resetSimulation(physicsClientId=self._client)
        self._add_box((0.4, 0.3, 0.01), (0.0, 0.0, -0.01), 0.0, _TABLE_RGB)
        colour_a, colour_b = _colours(rng, looks.colours)
        body_a, body_b = self._add_sheets(rng, relation, colour_a, colour_b)
        for body, colour, texture in ((body_a, colour_a, looks.texture_a), (body_b, colour_b, looks.texture_b)):
            if texture is not None:
                self._texture(rng, body, colour, texture)

        template_light = perturbations.template_light or Light()
        view_a = render_alone(self._client, self.camera, body_a, template_light)
        view_b = render_alone(self._client, self.camera, body_b, template_light)
        overlap = view_a.mask & view_b.mask
        if perturbations.occluder and overlap.any():
            self._add_occluder(rng, overlap)
        frame = render(self._client, self.camera)
        assert frame.body_id is not None  # render() segments
        truth = true_relation(frame.body_id, body_a, view_a.mask, body_b, view_b.mask)
        visible = visible_in_overlap_px(frame.body_id, body_a, view_a.mask, body_b, view_b.mask)

        image = frame.rgb
        if perturbations.noise_sigma > 0:
            noise = rng.normal(0.0, perturbations.noise_sigma, image.shape)
            image = np.clip(image + noise, 0, 255).astype(np.uint8)
        shift = perturbations.misregistration_px
        if shift > 0:
            view_a = _shifted(view_a, *rng.integers(-shift, shift + 1, size=2))
            view_b = _shifted(view_b, *rng.integers(-shift, shift + 1, size=2))
        return SheetPairCase(image=image, view_a=view_a, view_b=view_b, designed=relation,
                             truth=truth, visible_px=visible or (0, 0))

    def _add_sheets(self, rng: np.random.Generator, relation: Relation, colour_a: np.ndarray,
                    colour_b: np.ndarray) -> tuple[int, int]:
        half_a = (rng.uniform(0.05, 0.08), rng.uniform(0.035, 0.06), SHEET_THICKNESS_M / 2)
        half_b = (rng.uniform(0.05, 0.08), rng.uniform(0.04, 0.06), SHEET_THICKNESS_M / 2)
        yaw_a, yaw_b = rng.uniform(-0.5, 0.5, size=2)
        centre = rng.uniform(-0.04, 0.04, size=2)
        direction = rng.uniform(-np.pi, np.pi)
        unit = np.array([np.cos(direction), np.sin(direction)])
        if relation is Relation.MUTUAL:
            return self._add_file_in_folder(rng, half_a, half_b, yaw_b, centre, colour_a, colour_b)
        if relation is Relation.INDEPENDENT:
            # Beyond the two circumscribed circles: apart, the corners sometimes nearly touching.
            reach = np.hypot(*half_a[:2]) + np.hypot(*half_b[:2])
            offset = unit * rng.uniform(1.0, 1.25) * reach
        else:
            offset = unit * rng.uniform(0.3, 0.8) * min(half_a[0] + half_b[0], half_a[1] + half_b[1])
        low, high = 0.004, 0.012
        z_a, z_b = (high, low) if relation is Relation.ONE_WAY_UP else (low, high)
        body_a = self._add_box(half_a, (*(centre - offset / 2), z_a), yaw_a, colour_a)
        body_b = self._add_box(half_b, (*(centre + offset / 2), z_b), yaw_b, colour_b)
        return body_a, body_b

    def _add_file_in_folder(self, rng: np.random.Generator, half_file: tuple, half_folder: tuple,
                            yaw: float, centre: np.ndarray, colour_file: np.ndarray,
                            colour_folder: np.ndarray) -> tuple[int, int]:
        """File A half inside folder B: B's front sheet covers part of A, A covers B's lip."""
        lip_m = rng.uniform(0.02, 0.035)
        half_back = (half_folder[0], half_folder[1] + lip_m / 2, SHEET_THICKNESS_M / 2)
        rotation = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
        # Folder frame: the back sheet is longer by the lip, exposed along −y; the front sheet,
        # 6 mm above it, covers the rest.
        folder_shape = dict(
            baseMass=0.0,
            baseCollisionShapeIndex=-1,
            baseVisualShapeIndex=self._visual(half_back, colour_folder),
            basePosition=(*centre, 0.004),
            baseOrientation=pybullet.getQuaternionFromEuler((0.0, 0.0, yaw)),
            linkMasses=[0.0], linkCollisionShapeIndices=[-1],
            linkVisualShapeIndices=[self._visual((*half_folder[:2], SHEET_THICKNESS_M / 2),
                                                 colour_folder)],
            linkPositions=[(0.0, lip_m / 2, 0.010)], linkOrientations=[(0, 0, 0, 1)],
            linkInertialFramePositions=[(0, 0, 0)], linkInertialFrameOrientations=[(0, 0, 0, 1)],
            linkParentIndices=[0], linkJointTypes=[pybullet.JOINT_FIXED],
            linkJointAxis=[(0, 0, 1)],
        )
        body_b = pybullet.createMultiBody(**folder_shape, physicsClientId=self._client)
        # The file enters across the lip edge: part of it over the lip, part under the front.
        depth_in = rng.uniform(0.3, 0.7) * 2 * half_file[1]
        lip_edge = -half_back[1]
        file_centre_local = np.array([rng.uniform(-0.3, 0.3) * half_folder[0],
                                      lip_edge + depth_in - half_file[1] + lip_m])
        file_centre = centre + rotation @ file_centre_local
        file_yaw = yaw + rng.uniform(-0.15, 0.15)
        body_a = self._add_box(half_file, (*file_centre, 0.007), file_yaw, colour_file)
        return body_a, body_b

    def _visual(self, half_extents: tuple, colour: np.ndarray) -> int:
        return pybullet.createVisualShape(pybullet.GEOM_BOX, halfExtents=half_extents,
                                          rgbaColor=(*colour, 1.0), physicsClientId=self._client)

    def _add_box(self, half_extents: tuple, position: tuple, yaw: float, colour) -> int:
        return pybullet.createMultiBody(
            baseMass=0.0, baseCollisionShapeIndex=-1,
            baseVisualShapeIndex=self._visual(half_extents, np.asarray(colour)),
            basePosition=position, baseOrientation=pybullet.getQuaternionFromEuler((0.0, 0.0, yaw)),
            physicsClientId=self._client)

    def _texture(self, rng: np.random.Generator, body: int, colour: np.ndarray, kind: str = "two_tone") -> None:
        """The sheet's face as an image of ``kind`` (SheetLooks) around its colour."""
        texture = _texture_image(rng, colour, kind)
        # A new name each time: PyBullet caches textures by file name across resets.
        self._textures_written += 1
        path = Path(self._textures.name) / f"texture_{self._textures_written}.png"
        cv2.imwrite(str(path), cv2.cvtColor((texture * 255).astype(np.uint8), cv2.COLOR_RGB2BGR))
        texture_id = pybullet.loadTexture(str(path), physicsClientId=self._client)
        for shape in pybullet.getVisualShapeData(body, physicsClientId=self._client):
            pybullet.changeVisualShape(body, shape[1], textureUniqueId=texture_id,
                                       rgbaColor=(1.0, 1.0, 1.0, 1.0), physicsClientId=self._client)

    def _add_occluder(self, rng: np.random.Generator, overlap: np.ndarray) -> None:
        """A grey bar above the sheets, hiding part of their overlap as an arm would."""
        rows, cols = np.nonzero(overlap)
        camera = self.camera.pinhole()
        origin, direction = camera.ray_world(np.array([cols.mean(), rows.mean()]))
        height_m = 0.06
        point = origin + direction * (height_m - origin[2]) / direction[2]
        metres_per_px = origin[2] / camera.fy_px
        overlap_radius_m = np.sqrt(rows.size / np.pi) * metres_per_px
        point[:2] += rng.uniform(-0.8, 0.8, size=2) * overlap_radius_m
        # A bar narrower than the overlap: it hides part of it, as an arm reaching across does.
        half = (rng.uniform(0.06, 0.1), rng.uniform(0.15, 0.4) * overlap_radius_m, 0.01)
        self._add_box(half, tuple(point), rng.uniform(-np.pi, np.pi), _ARM_RGB)


def _texture_image(rng: np.random.Generator, colour: np.ndarray, kind: str, size_px: int = 64) -> np.ndarray:
    """A size_px² RGB image in [0, 1] of the texture ``kind`` around ``colour``."""
    rows, cols = np.mgrid[0:size_px, 0:size_px]
    if kind == "two_tone":
        half = int(rng.integers(8, 24)) // 2
        pattern = (cols // half) % 2 if rng.random() < 0.5 else ((rows // half) + (cols // half)) % 2
        return np.where(pattern[..., None] == 0, colour, colour * rng.uniform(0.55, 0.75))
    if kind == "printed":
        paper = 1.0 - 0.35 * (1.0 - colour)  # the colour as a light paper
        texture = np.broadcast_to(paper, (size_px, size_px, 3)).copy()
        ink = colour * rng.uniform(0.15, 0.3)
        for _ in range(int(rng.integers(25, 45))):  # marks a letter wide, in lines
            top, left = int(rng.integers(0, size_px - 4)), int(rng.integers(0, size_px - 6))
            texture[top:top + int(rng.integers(2, 5)), left:left + int(rng.integers(2, 7))] = ink
        return texture
    if kind == "photo":
        field = np.asarray(cv2.GaussianBlur(rng.normal(0.0, 1.0, (size_px, size_px, 3)), (0, 0), sigmaX=6.0))
        return np.clip(colour + 0.3 * field / max(float(np.abs(field).max()), 1e-9), 0.0, 1.0)
    raise ValueError(f"unknown texture {kind!r}; valid: {', '.join(TEXTURES)}")


def _colours(rng: np.random.Generator, pairing: str) -> tuple[np.ndarray, np.ndarray]:
    """Two colours paired as SheetLooks.colours says."""
    if pairing == "distinct":
        return _distinct_colours(rng)
    base = _PALETTE_RGB[rng.integers(len(_PALETTE_RGB))]
    if pairing == "same":
        return base, base.copy()
    for _ in range(100):  # bounded: a shade 0.15–0.4 L1 away, inside [0, 1]
        other = base + rng.uniform(-0.2, 0.2, 3)
        if 0.15 <= np.abs(other - base).sum() <= 0.4 and np.all((other >= 0) & (other <= 1)):
            return base, other
    raise ValueError(f"no shade of {base} found 0.15-0.4 L1 away")


def _distinct_colours(rng: np.random.Generator, min_l1: float = 0.6) -> tuple[np.ndarray, np.ndarray]:
    """Two palette colours at least ``min_l1`` apart (L1 over RGB in [0, 1]).

    Templates of one colour cannot be told apart by any colour-based estimator; such pairs say
    nothing about the estimator, so the scene does not make them.
    """
    pairs = [(i, j) for i in range(len(_PALETTE_RGB)) for j in range(len(_PALETTE_RGB))
             if i != j and np.abs(_PALETTE_RGB[i] - _PALETTE_RGB[j]).sum() >= min_l1]
    i, j = pairs[rng.integers(len(pairs))]
    return _PALETTE_RGB[i], _PALETTE_RGB[j]


def _shifted(view: ObjectView, dy: int, dx: int) -> ObjectView:
    """The view moved by (dy, dx) pixels, as a slightly wrong tracker pose gives it."""
    def shift(array: np.ndarray) -> np.ndarray:
        out = np.zeros_like(array)
        height, width = array.shape[:2]
        ys, yd = (slice(0, height - dy), slice(dy, height)) if dy >= 0 else \
            (slice(-dy, height), slice(0, height + dy))
        xs, xd = (slice(0, width - dx), slice(dx, width)) if dx >= 0 else \
            (slice(-dx, width), slice(0, width + dx))
        out[yd, xd] = array[ys, xs]
        return out
    return ObjectView(mask=shift(view.mask), appearance=shift(view.appearance))
