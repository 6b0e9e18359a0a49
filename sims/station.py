"""The simulated work station: one PyBullet client, a table, two Pandas as a humanoid's arms,
a head camera looking down nearly normal to the table, the scene's named objects, and the
ground truth used for evaluation.

World frame: x forward from the robot, y to its left, z up; the table top is z = 0 [m].
Time advances only by ``step_control``: one control period of physics sub-steps. Use the
station as a context manager, or call ``close``: the client is disconnected in every case.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
import pybullet
import pybullet_data

from perception.hierarchy import ObjectView, Relation
from sims.camera import CameraSpec, Frame, bodies_mask, render, render_alone
from sims.ground_truth import true_relation
from sims.panda import GraspSpec, PandaArm
from skills.frames import transform

TABLE_TOP_HALF_EXTENTS_M = (0.65, 0.8, 0.02)
TABLE_CENTRE_X_M = 0.15


class StationError(Exception):
    """Root of the station's errors."""


class UnknownObject(StationError):
    """An object name the scene does not have; carries the valid names."""

    def __init__(self, name: str, names: list[str]) -> None:
        self.name, self.names = name, names
        super().__init__(f"no object {name!r} in the scene; objects: {', '.join(sorted(names))}")


@dataclass(frozen=True)
class SceneFault:
    """Something physically wrong with an object: ``reason`` says what, in words."""

    object_name: str
    reason: str


@dataclass(frozen=True)
class PhysicsSpec:
    """time_step_s: physics step [s]; control_period_s: one skill step [s], a multiple of it.
    solver_iterations: constraint solver iterations per step (thin contacts need many)."""

    time_step_s: float = 1.0 / 480.0
    control_period_s: float = 1.0 / 120.0
    solver_iterations: int = 60

    @property
    def substeps(self) -> int:
        return max(1, round(self.control_period_s / self.time_step_s))


def mount(x_m: float, y_m: float, yaw_rad: float) -> np.ndarray:
    """An arm base on the table at (x, y) [m], turned by yaw [rad] about z."""
    return transform(np.array([x_m, y_m, 0.0]), pin.rpy.rpyToMatrix(0.0, 0.0, yaw_rad))


@dataclass(frozen=True)
class StationSpec:
    """Where the arms stand (base link to world, 4x4) and what the head camera sees."""

    camera: CameraSpec = CameraSpec(width_px=320, height_px=240, fov_vertical_deg=50.0,
                                    eye_world=(0.25, 0.0, 0.9), target_world=(0.27, 0.0, 0.0),
                                    up_world=(1.0, 0.0, 0.0))
    physics: PhysicsSpec = PhysicsSpec()
    # The arms reach in from both sides, as a humanoid's do, so the camera above sees between them.
    transform_left_base_to_world: np.ndarray = field(default_factory=lambda: mount(0.0, 0.55, -1.1))
    transform_right_base_to_world: np.ndarray = field(default_factory=lambda: mount(0.0, -0.55, 1.1))
    grasp_left: GraspSpec = GraspSpec()
    grasp_right: GraspSpec = GraspSpec()


class GroundTruthRead(StationError):
    """The simulator's state was read while the station was sealed (inside a tick or a
    perception step): decisions must come from the camera and the robot's own encoders."""


class Station:
    """One simulated station. Objects are added by a scene, by name.

    ``sealed()`` is a context in which reading the simulator's state — object poses and
    velocities, contacts, renders of one object alone, the render's segmentation — raises
    GroundTruthRead; the runner holds it over every tick and perception step, and opens it only
    to evaluate after. ``oracle_template`` stays readable: it is the labelled ablation (regions
    rendered alone), ground truth by declaration.
    """

    def __init__(self, spec: StationSpec = StationSpec(), gui: bool = False) -> None:
        self.spec = spec
        self.client_id = pybullet.connect(pybullet.GUI if gui else pybullet.DIRECT)
        if self.client_id < 0:
            raise StationError("PyBullet could not connect (a GUI needs a display)")
        client = self.client_id
        pybullet.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=client)
        pybullet.setGravity(0.0, 0.0, -9.81, physicsClientId=client)
        pybullet.setPhysicsEngineParameter(fixedTimeStep=spec.physics.time_step_s,
                                           numSolverIterations=spec.physics.solver_iterations,
                                           deterministicOverlappingPairs=1,
                                           physicsClientId=client)
        self._objects: dict[str, int] = {}
        self.table_id = self._add_table()
        self._objects["table"] = self.table_id
        self.arms = {
            "left": PandaArm(client, "left", spec.transform_left_base_to_world, self.body, spec.grasp_left),
            "right": PandaArm(client, "right", spec.transform_right_base_to_world, self.body,
                              spec.grasp_right),
        }
        self._steps = 0
        self._sealed = False

    @contextmanager
    def sealed(self) -> Iterator[None]:
        """Within: any read of the simulator's state raises GroundTruthRead."""
        self._sealed, before = True, self._sealed
        try:
            yield
        finally:
            self._sealed = before

    def _truth(self, what: str) -> None:
        if self._sealed:
            raise GroundTruthRead(f"{what} reads the simulator's state inside a tick or a perception step; "
                                  f"decide from the camera frame and the arms' encoders")

    # --- lifetime -----------------------------------------------------------------------------
    def __enter__(self) -> Station:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()

    def close(self) -> None:
        if self.client_id >= 0:
            pybullet.disconnect(self.client_id)
            self.client_id = -1

    # --- objects ------------------------------------------------------------------------------
    def add_object(self, name: str, body_id: int) -> None:
        if name in self._objects:
            raise StationError(f"object {name!r} is already in the scene")
        self._objects[name] = body_id

    def body(self, name: str) -> int:
        try:
            return self._objects[name]
        except KeyError:
            raise UnknownObject(name, list(self._objects)) from None

    @property
    def object_names(self) -> list[str]:
        return list(self._objects)

    def pose(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Position [m] and orientation (x, y, z, w) of the object's base, world frame."""
        self._truth(f"pose({name!r})")
        position, orientation = pybullet.getBasePositionAndOrientation(
            self.body(name), physicsClientId=self.client_id)
        return np.array(position), np.array(orientation)

    def transform_object_to_world(self, name: str) -> np.ndarray:
        """The object's base pose as a 4x4 transform [m]."""
        position, orientation = self.pose(name)
        transform = np.eye(4)
        transform[:3, :3] = np.array(pybullet.getMatrixFromQuaternion(orientation)).reshape(3, 3)
        transform[:3, 3] = position
        return transform

    def velocity(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Linear [m/s] and angular [rad/s] velocity of the object's base, world frame."""
        self._truth(f"velocity({name!r})")
        linear, angular = pybullet.getBaseVelocity(self.body(name), physicsClientId=self.client_id)
        return np.array(linear), np.array(angular)

    # --- time ---------------------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        return self._steps * self.spec.physics.time_step_s

    @property
    def control_period_s(self) -> float:
        return self.spec.physics.substeps * self.spec.physics.time_step_s

    def step_control(self) -> None:
        """Advance one control period."""
        for _ in range(self.spec.physics.substeps):
            pybullet.stepSimulation(physicsClientId=self.client_id)
        self._steps += self.spec.physics.substeps
        for arm in self.arms.values():
            arm.after_control_period()

    def settle(self, duration_s: float = 0.25) -> None:
        """Let a freshly built scene come to rest (things dropped into place, grasps taken up)."""
        for _ in range(max(1, round(duration_s / self.control_period_s))):
            self.step_control()

    # --- camera -------------------------------------------------------------------------------
    def render(self) -> Frame:
        """The head camera's frame; sealed, without the segmentation (what a camera gives)."""
        frame = render(self.client_id, self.spec.camera)
        return Frame(frame.rgb, None, None) if self._sealed else frame

    def template(self, name: str, links: tuple[int, ...] | None = None) -> ObjectView:
        """The object's appearance and amodal mask, rendered alone (no other body drawn);
        ``links`` restricts the mask to those links (−1: the base). Ground truth: at t = 0 the
        regions the paper assumes given, after that evaluation only."""
        self._truth(f"template({name!r})")
        return self.oracle_template(name, links)

    def oracle_template(self, name: str, links: tuple[int, ...] | None = None) -> ObjectView:
        """``template`` for the oracle ablation (perception: oracle), readable while sealed: a run
        that asks for it is labelled as reading ground truth."""
        return render_alone(self.client_id, self.spec.camera, self.body(name), links=links)

    def robot_mask(self) -> np.ndarray:
        """Where the arms are in the image (HxW bool): their models drawn alone at their joint
        angles — the robot's knowledge of itself, readable while sealed."""
        return bodies_mask(self.client_id, self.spec.camera, tuple(arm.body_id for arm in self.arms.values()))

    # --- ground truth (evaluation and logs only) ----------------------------------------------
    def in_contact(self, name_a: str, name_b: str) -> bool:
        self._truth(f"in_contact({name_a!r}, {name_b!r})")
        return bool(pybullet.getContactPoints(self.body(name_a), self.body(name_b),
                                              physicsClientId=self.client_id))

    def true_relation(self, name_a: str, name_b: str, frame: Frame | None = None,
                      links_a: tuple[int, ...] | None = None,
                      links_b: tuple[int, ...] | None = None,
                      templates: tuple[ObjectView, ObjectView] | None = None) -> Relation | None:
        """The occlusion relation the renderer shows (None: a third body hides the overlap);
        ``links_*`` make an object's region those links only, as in ``template``; ``templates``:
        both objects' templates when the caller has rendered them already."""
        self._truth(f"true_relation({name_a!r}, {name_b!r})")
        frame = frame if frame is not None else self.render()
        if frame.body_id is None:
            raise GroundTruthRead("true_relation needs a segmented frame, and frames taken sealed have none")
        view_a, view_b = templates or (self.template(name_a, links_a), self.template(name_b, links_b))
        mask_a, mask_b = view_a.mask, view_b.mask
        return true_relation(frame.body_id, self.body(name_a), mask_a, self.body(name_b), mask_b,
                             link_image=frame.link_index, links_a=links_a, links_b=links_b)

    def faults(self, max_distance_m: float = 1.5) -> list[SceneFault]:
        """Objects whose state is not physical or has left the station."""
        found = []
        for name in self._objects:
            position, orientation = self.pose(name)
            linear, angular = self.velocity(name)
            values = np.concatenate([position, orientation, linear, angular])
            if not np.all(np.isfinite(values)):
                found.append(SceneFault(name, "its state is not a finite number (NaN or inf)"))
            elif position[2] < -0.05:
                found.append(SceneFault(name, f"fell off the table (z = {position[2]:.3f} m)"))
            elif np.linalg.norm(position[:2] - (TABLE_CENTRE_X_M, 0.0)) > max_distance_m:
                found.append(SceneFault(name, f"left the station ({np.round(position, 2).tolist()} m)"))
            elif np.linalg.norm(linear) > 20.0:
                found.append(SceneFault(name, f"moves at {np.linalg.norm(linear):.1f} m/s (blown up)"))
        return found

    def _add_table(self) -> int:
        half = TABLE_TOP_HALF_EXTENTS_M
        collision = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half,
                                                  physicsClientId=self.client_id)
        visual = pybullet.createVisualShape(pybullet.GEOM_BOX, halfExtents=half,
                                            rgbaColor=(0.78, 0.70, 0.58, 1.0),
                                            physicsClientId=self.client_id)
        return pybullet.createMultiBody(0.0, collision, visual, (TABLE_CENTRE_X_M, 0.0, -half[2]),
                                        physicsClientId=self.client_id)
