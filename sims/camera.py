"""The head camera: PyBullet renders, their pinhole model, and per-object templates.

PyBullet's view matrix is OpenGL's (camera looks down −z, y up); ``pinhole`` converts it to the
OpenCV convention perception uses (x right, y down, z forward). Rendering in DIRECT mode uses
TinyRenderer on the CPU: about 45 ms for a 320x240 frame, so frames stay small.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet

from perception.hierarchy import ObjectView
from perception.misalignment import PinholeCamera

_OPENGL_TO_OPENCV = np.diag([1.0, -1.0, -1.0, 1.0])


@dataclass(frozen=True)
class Light:
    """TinyRenderer's light: direction towards the light (world), colour, and shading weights."""

    direction_world: tuple[float, float, float] = (0.3, -0.4, 1.0)
    colour_rgb: tuple[float, float, float] = (1.0, 1.0, 1.0)
    ambient: float = 0.6
    diffuse: float = 0.35
    specular: float = 0.05


@dataclass(frozen=True)
class CameraSpec:
    """A camera looking from ``eye_world`` [m] at ``target_world`` [m]; vertical field of view [deg]."""

    width_px: int = 320
    height_px: int = 240
    fov_vertical_deg: float = 45.0
    eye_world: tuple[float, float, float] = (0.0, -0.05, 0.9)
    target_world: tuple[float, float, float] = (0.0, 0.0, 0.0)
    up_world: tuple[float, float, float] = (0.0, 1.0, 0.0)
    near_m: float = 0.05
    far_m: float = 3.0

    def view_matrix(self) -> list[float]:
        return pybullet.computeViewMatrix(self.eye_world, self.target_world, self.up_world)

    def projection_matrix(self) -> list[float]:
        return pybullet.computeProjectionMatrixFOV(self.fov_vertical_deg,
                                                   self.width_px / self.height_px,
                                                   self.near_m, self.far_m)

    def pinhole(self) -> PinholeCamera:
        """The same camera as a pinhole model, OpenCV frame; pixel (0, 0) is the top-left centre.
        The principal point is TinyRenderer's, as its renders show it: half a pixel right of and
        half a pixel above the image's middle, ((W − 1)/2, (H − 1)/2) — its raster is not centred
        on the frustum (tests/sims/test_camera.py: a turned box's outline to within 0.1 px)."""
        focal_px = 0.5 * self.height_px / np.tan(np.radians(self.fov_vertical_deg) / 2.0)
        transform_world_to_opengl = np.asarray(self.view_matrix(), dtype=float).reshape(4, 4).T
        transform_camera_to_world = np.linalg.inv(transform_world_to_opengl) @ _OPENGL_TO_OPENCV
        return PinholeCamera(fx_px=focal_px, fy_px=focal_px, cx_px=self.width_px / 2.0,
                             cy_px=self.height_px / 2.0 - 1.0,
                             transform_camera_to_world=transform_camera_to_world)


@dataclass(frozen=True)
class Frame:
    """One render. rgb: HxWx3 uint8; body_id / link_index: HxW int32 (−1: nothing drawn) — the
    segmentation, ground truth: None in a frame taken inside a tick (Station.sealed)."""

    rgb: np.ndarray
    body_id: np.ndarray | None
    link_index: np.ndarray | None


def render(client_id: int, camera: CameraSpec, light: Light = Light()) -> Frame:
    """Render RGB and the per-body, per-link segmentation from the camera."""
    _, _, rgba, _, segmentation = pybullet.getCameraImage(
        camera.width_px, camera.height_px, camera.view_matrix(), camera.projection_matrix(),
        lightDirection=light.direction_world, lightColor=light.colour_rgb,
        lightAmbientCoeff=light.ambient, lightDiffuseCoeff=light.diffuse,
        lightSpecularCoeff=light.specular, shadow=0,
        flags=pybullet.ER_SEGMENTATION_MASK_OBJECT_AND_LINKINDEX,
        renderer=pybullet.ER_TINY_RENDERER, physicsClientId=client_id)
    shape = (camera.height_px, camera.width_px)
    rgb = np.ascontiguousarray(np.asarray(rgba, dtype=np.uint8).reshape(*shape, 4)[..., :3])
    segmentation = np.asarray(segmentation, dtype=np.int64).reshape(shape)
    drawn = segmentation >= 0
    body_id = np.where(drawn, segmentation & ((1 << 24) - 1), -1).astype(np.int32)
    link_index = np.where(drawn, (segmentation >> 24) - 1, -1).astype(np.int32)
    return Frame(rgb=rgb, body_id=body_id, link_index=link_index)


def render_alone(client_id: int, camera: CameraSpec, body_id: int, light: Light = Light(),
                 links: tuple[int, ...] | None = None) -> ObjectView:
    """The body's template: its appearance and whole (amodal) mask with every other body hidden.

    links: only these links form the template (−1 is the base), the body's other links hidden
    too, so a link's region includes what its own body covers of it; None: the whole body.
    What is hidden gets a transparent colour, restored after, so physics is untouched.
    """
    frame = _render_only(client_id, camera, light, lambda body, link: body == body_id and
                         (links is None or link in links))
    assert frame.body_id is not None and frame.link_index is not None  # render() segments
    mask = frame.body_id == body_id
    if links is not None:
        mask &= np.isin(frame.link_index, links)
    return ObjectView(mask=mask, appearance=frame.rgb)


def bodies_mask(client_id: int, camera: CameraSpec, body_ids: tuple[int, ...], light: Light = Light()) -> np.ndarray:
    """Where the given bodies are in the image (HxW bool), every other body hidden: the robot's
    own links drawn alone, a self-filter."""
    frame = _render_only(client_id, camera, light, lambda body, _: body in body_ids)
    assert frame.body_id is not None
    return np.isin(frame.body_id, body_ids)


def _render_only(client_id: int, camera: CameraSpec, light: Light, shown) -> Frame:
    """A render in which only the links ``shown(body, link)`` are drawn; the others get a
    transparent colour, restored after."""
    hidden: list[tuple[int, int, tuple]] = []
    colours: dict[tuple[int, int], tuple] = {}
    for index in range(pybullet.getNumBodies(physicsClientId=client_id)):
        each_id = pybullet.getBodyUniqueId(index, physicsClientId=client_id)
        for shape in pybullet.getVisualShapeData(each_id, physicsClientId=client_id):
            # PyBullet restores one colour per link: a link of two would come back in one.
            if colours.setdefault((each_id, shape[1]), shape[7]) != shape[7]:
                raise ValueError(f"body {each_id} link {shape[1]} has visual shapes of several colours; "
                                 f"give each colour a link of its own (sims.parts.add_compound does)")
            if shown(each_id, shape[1]):
                continue
            hidden.append((each_id, shape[1], shape[7]))
            pybullet.changeVisualShape(each_id, shape[1], rgbaColor=(*shape[7][:3], 0.0),
                                       physicsClientId=client_id)
    try:
        return render(client_id, camera, light)
    finally:
        for each_id, link, rgba in hidden:
            pybullet.changeVisualShape(each_id, link, rgbaColor=rgba, physicsClientId=client_id)
