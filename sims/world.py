"""The PyBullet World: a scene file's objects on the station's table, the hands holding what the
scene says, the robot's knowledge from what the scene declares — and, beside it, the Evaluation
that reads the simulator's ground truth for logs and benches.

    world, evaluation = build(scene, draws)     # draws: skills.scene.draw_all(scene.draws, rng)
    ...                                         # the runner ticks the tree on ``world``
    evaluation.close()                          # the client is disconnected

Objects are made in file order, then put in their hands in the same order, then the world
settles for the scene's ``settle_s``.
"""

from __future__ import annotations

from collections.abc import Mapping
from contextlib import AbstractContextManager
from dataclasses import fields, replace
from typing import Any

import numpy as np
import pinocchio as pin
import pybullet

from perception.hierarchy import ObjectView, Relation
from sims.camera import CameraSpec
from sims.panda import GraspSpec, quaternion_xyzw
from sims.part_specs import part_type
from sims.parts import BUILDERS, apply_surface, apply_texture
from sims.station import PhysicsSpec, Station, StationSpec, mount
from skills.frames import rotation_rpy_deg, transform
from skills.ik import solve_ik
from skills.library import LibrarySkill, all_skills
from skills.scene import GripSpec, ObjectSpec, Predicate, SceneSpec, nominal, resolve
from skills.skill import Skill
from skills.world import Knowledge, StartRegion, WorldBuildError

_RELATIONS = {"mutual": Relation.MUTUAL, "over": Relation.ONE_WAY_UP, "apart": Relation.INDEPENDENT}


def _padded(offset: np.ndarray | float) -> np.ndarray:
    """A 2- or 3-value offset as x, y, z [m]."""
    offset = np.atleast_1d(np.asarray(offset, float))
    return np.concatenate([offset, np.zeros(3 - offset.size)])


def part_spec(spec: ObjectSpec, draws: Mapping[str, Any], scene: SceneSpec):
    """The object's part spec with its draws filled in and its files resolved."""
    part = part_type(spec.part)
    values: dict[str, Any] = {}
    for name, value in spec.fields.items():
        if name in part.files:
            continue
        resolved = resolve(value, draws)
        values[name] = tuple(float(v) for v in resolved) if isinstance(resolved, np.ndarray) else resolved
    for name in part.files:
        if name in spec.fields:
            values[name] = str((scene.path.parent / str(spec.fields[name])).resolve())
    for field in fields(part.spec):
        if field.name in values and isinstance(field.default, (bool, int)) and not isinstance(field.default, float):
            values[field.name] = type(field.default)(values[field.name])
    return part.spec(**values)


def known_fields(spec: ObjectSpec) -> dict[str, Any]:
    """What the robot knows of a part: its declared fields that are not drawn, and the defaults."""
    part = part_type(spec.part)
    known = {field.name: field.default for field in fields(part.spec)}
    for name, value in spec.fields.items():
        if nominal(value) is None:
            known.pop(name, None)
        elif name not in part.files:
            known_value = nominal(value)
            known[name] = tuple(known_value.tolist()) if isinstance(known_value, np.ndarray) else known_value
    return known


def _nominal_part(spec: ObjectSpec):
    part = part_type(spec.part)
    known = known_fields(spec)
    return part.spec(**{field.name: known.get(field.name, field.default) for field in fields(part.spec)})


def grip_in_object(grip: GripSpec, kind: str, part, draws: Mapping[str, Any] | None) -> np.ndarray:
    """The tool frame in the object's frame (``part``: its spec, of part ``kind``): the anchor,
    its position and turn, and (with draws) its drawn offset and shift along the anchor; without
    draws, as the robot believes it."""
    anchor, axis = part_type(kind).anchors[grip.anchor](part) if grip.anchor else (np.zeros(3), np.zeros(3))
    position = anchor + np.asarray(resolve(grip.position_m, {}), float)
    if draws is not None and grip.offset_m is not None:
        position = position + _padded(resolve(grip.offset_m, draws))
    if draws is not None and grip.along_m is not None:
        position = position + float(resolve(grip.along_m, draws)) * axis
    return transform(position, rotation_rpy_deg(resolve(grip.rpy_deg, {})))


class PyBulletWorld:
    """A scene built in one PyBullet station; implements skills.world.World."""

    def __init__(self, scene: SceneSpec, draws: Mapping[str, Any], gui: bool = False) -> None:
        self.scene = scene
        self.regions = scene.regions
        self.station = Station(_station_spec(scene, draws), gui=gui)
        try:
            self._build(scene, draws)
        except BaseException:
            self.station.close()
            raise
        self.arms = self.station.arms
        self.camera = self.station.spec.camera.pinhole()
        self._skills: dict[str, LibrarySkill] = {}
        self._start_regions: dict[str, StartRegion] = {}

    def _build(self, scene: SceneSpec, draws: Mapping[str, Any]) -> None:
        client = self.station.client_id
        positions: dict[str, np.ndarray] = {}
        nominal_positions: dict[str, np.ndarray | None] = {}
        poses: dict[str, np.ndarray] = {}
        parts = {}
        self._hulls_m: dict[str, np.ndarray | None] = {}
        for spec in scene.objects:
            part = part_spec(spec, draws, scene)
            parts[spec.name] = part
            hull = part_type(spec.part).hull_m
            self._hulls_m[spec.name] = None if hull is None else hull(part)
            pose = spec.pose
            position = np.asarray(resolve(pose.position_m, draws), float)
            known: np.ndarray | None = nominal(pose.position_m)  # type: ignore[assignment]  # a list: an array
            if pose.offset_m is not None:
                position = position + _padded(resolve(pose.offset_m, draws))
            if pose.relative_to is not None:
                position = position + positions[pose.relative_to]
                base = nominal_positions.get(pose.relative_to)
                known = None if known is None or base is None else known + base
            rotation = rotation_rpy_deg(resolve(pose.rpy_deg, draws))
            pivot = np.asarray(pose.pivot_m, float)
            position = position + pivot - rotation @ pivot
            positions[spec.name], nominal_positions[spec.name] = position, known
            poses[spec.name] = transform(position, rotation)
            start = (0.0, 0.0, 1.0) if spec.held is not None else tuple(position)
            build = BUILDERS.get(spec.part) or part_type(spec.part).build
            assert build is not None, "a part kind from a package has its build (sims.part_specs.part_types)"
            body = build(client, part, start, quaternion_xyzw(rotation))
            apply_surface(client, body, **{key: float(resolve(value, draws)) for key, value in spec.surface.items()})
            if spec.texture is not None:
                apply_texture(client, body, spec.texture)
            _colour_links(client, body, spec)
            self.station.add_object(spec.name, body)
        places = {name: np.asarray(position, float) for name, position in scene.places.items()}
        for name, declared in nominal_positions.items():
            if declared is not None:
                places.setdefault(name, declared)
        self.knowledge = Knowledge(places=places, parts={spec.name: known_fields(spec) for spec in scene.objects},
                                   transforms_object_to_tool={})
        for spec in scene.objects:
            if spec.held is None:
                continue
            actual = grip_in_object(spec.held, spec.part, parts[spec.name], draws)
            believed = grip_in_object(spec.held, spec.part, _nominal_part(spec), None)
            tool_to_world = _put_in_hand(self.station, spec.held.hand, spec.name, poses[spec.name],
                                         np.linalg.inv(actual), spec.held.declared_at)
            self.knowledge.transforms_object_to_tool[spec.name] = np.linalg.inv(believed)
            held_at = (tool_to_world @ np.linalg.inv(believed))[:3, 3]
            self.knowledge.left_at[spec.name] = held_at
            self.knowledge.taken_from[spec.name] = held_at.copy()
            self.knowledge.tools_at_start[spec.held.hand] = tool_to_world
        self.station.settle(scene.settle_s)

    # --- World --------------------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        return self.station.time_s

    @property
    def control_period_s(self) -> float:
        return self.station.control_period_s

    def step_control(self) -> None:
        self.station.step_control()

    def image_rgb(self) -> np.ndarray:
        return self.station.render().rgb

    def start_region(self, region: str) -> StartRegion:
        if region not in self._start_regions:
            if self.station.time_s > self.scene.settle_s + 1e-9:
                raise RuntimeError(f"start_region({region!r}) is the region given at t = 0; the world has run")
            obj, links = self.regions[region]
            self._start_regions[region] = StartRegion(self.station.oracle_template(obj, links),
                                                      self.station.transform_object_to_world(obj),
                                                      self._hulls_m.get(obj))
        return self._start_regions[region]

    def robot_mask(self) -> np.ndarray:
        return self.station.robot_mask()

    def oracle_view(self, region: str) -> ObjectView:
        obj, links = self.regions[region]
        return self.station.oracle_template(obj, links)

    def skill(self, name: str, theta=None) -> Skill:
        binding = self.scene.skills[name]
        if not self._skills:
            self._skills = all_skills()
        library_skill = self._skills[binding.skill]
        params = {param.name: param.default for param in library_skill.params}
        params.update(binding.params)
        params["name"] = name
        return library_skill.make(self, params, None if theta is None else np.atleast_1d(np.asarray(theta, float)))


class PyBulletEvaluation:
    """Ground truth beside a PyBulletWorld (skills.world.Evaluation)."""

    def __init__(self, world: PyBulletWorld) -> None:
        self.world = world
        self.station = world.station

    def sealed(self) -> AbstractContextManager[None]:
        return self.station.sealed()

    def ground_truth(self) -> dict[str, bool]:
        return {name: bool(self._holds(predicate)) for name, predicate in self.world.scene.truths.items()}

    def region_now(self, region: str) -> ObjectView:
        obj, links = self.world.regions[region]
        return self.station.template(obj, links)

    def true_relation(self, region_a: str, region_b: str,
                      views: tuple[ObjectView, ObjectView] | None = None) -> Relation | None:
        (object_a, links_a), (object_b, links_b) = self.world.regions[region_a], self.world.regions[region_b]
        return self.station.true_relation(object_a, object_b, links_a=links_a, links_b=links_b, templates=views)

    def faults(self) -> list[str]:
        return [f"{fault.object_name} {fault.reason}" for fault in self.station.faults()]

    def close(self) -> None:
        self.station.close()

    def _holds(self, predicate: Predicate) -> bool:
        kind, objects, station = predicate.kind, predicate.objects, self.station
        if kind == "all":
            return all(self._holds(part) for part in predicate.parts)
        if kind == "any":
            return any(self._holds(part) for part in predicate.parts)
        if kind == "not":
            return not self._holds(predicate.parts[0])
        if kind == "contact":
            return station.in_contact(objects[0], objects[1])
        if kind in _RELATIONS:
            return station.true_relation(objects[0], objects[1]) is _RELATIONS[kind]
        position = station.pose(objects[0])[0]
        if kind in ("centred", "farther"):
            distance = float(np.linalg.norm(position[:2] - station.pose(objects[1])[0][:2]))
            return distance < predicate.number if kind == "centred" else distance > predicate.number
        if kind == "upright":
            rotation = np.array(pybullet.getMatrixFromQuaternion(station.pose(objects[0])[1])).reshape(3, 3)
            return bool(np.degrees(np.arccos(np.clip(rotation[2, 2], -1, 1))) < predicate.number)
        if kind == "above":
            return bool(position[2] > predicate.number)
        if kind == "below":
            return bool(position[2] < predicate.number)
        if kind == "at_rest":
            return bool(np.linalg.norm(station.velocity(objects[0])[0]) < predicate.number)
        raise ValueError(f"unknown predicate kind {kind!r}")


def build(scene: SceneSpec, draws: Mapping[str, Any], gui: bool = False) -> tuple[PyBulletWorld, PyBulletEvaluation]:
    world = PyBulletWorld(scene, draws, gui)
    return world, PyBulletEvaluation(world)


def _station_spec(scene: SceneSpec, draws: Mapping[str, Any]) -> StationSpec:
    camera = scene.camera
    physics = scene.physics
    spec = StationSpec(camera=CameraSpec(width_px=camera.width_px, height_px=camera.height_px,
                                         fov_vertical_deg=camera.fov_vertical_deg, eye_world=camera.eye_m,
                                         target_world=camera.target_m, up_world=camera.up_world),
                       physics=PhysicsSpec(physics.time_step_s, physics.control_period_s, physics.solver_iterations))
    changes: dict[str, Any] = {}
    for hand, arm in scene.arms.items():
        if arm.mount is not None:
            x_m, y_m, yaw_deg = arm.mount
            changes[f"transform_{hand}_base_to_world"] = mount(x_m, y_m, np.radians(yaw_deg))
        if arm.grip_force_n is not None:
            changes[f"grasp_{hand}"] = GraspSpec(max_force_n=float(resolve(arm.grip_force_n, draws)))
    return replace(spec, **changes)


def _put_in_hand(station: Station, hand: str, object_name: str, transform_object_to_world: np.ndarray,
                 transform_object_to_tool: np.ndarray, declared_at: tuple[int, int] | None = None) -> np.ndarray:
    """Set-up only: pose the arm by IK so the object sits at the given pose in its hand, place
    the object there, close the fingers on it and grasp — the scene is wrong if the object is
    not between the fingers there (or wider than they open; SceneBuildError at ``declared_at``,
    the grip's line and column). Returns the tool's pose the arm reached (4x4, tool to world)."""
    arm = station.arms[hand]
    tool_to_world = transform_object_to_world @ np.linalg.inv(transform_object_to_tool)
    solution = solve_ik(arm.kinematics, pin.SE3(tool_to_world), arm.joint_positions_rad())
    arm.reset(solution.q_rad, finger_opening_m=0.01)
    body = station.body(object_name)
    reached = arm.kinematics.transform_tool_to_world(solution.q_rad).homogeneous
    object_to_world = reached @ transform_object_to_tool
    pybullet.resetBasePositionAndOrientation(body, object_to_world[:3, 3], quaternion_xyzw(object_to_world[:3, :3]),
                                             physicsClientId=station.client_id)
    held = arm.close_on(object_name) and arm.grasp(object_name)
    off_centre = None if held else arm.off_centre_world_m(object_name)
    if off_centre is not None:
        # Off the middle along the closing axis (a drawn offset_m across the fingers): the fingers
        # close together and push it to the middle; set-up puts it there.
        pybullet.resetBasePositionAndOrientation(body, object_to_world[:3, 3] - off_centre,
                                                 quaternion_xyzw(object_to_world[:3, :3]),
                                                 physicsClientId=station.client_id)
        held = arm.close_on(object_name) and arm.grasp(object_name)
    if not held:
        raise SceneBuildError(f"the {hand} hand's fingers do not close on the {object_name} where the scene has it "
                              f"held (held.anchor, held.position_m, held.rpy_deg): it must lie between them, at most "
                              f"8 cm across their closing axis (the tool's y); move or turn the grip", declared_at)
    return reached


def _colour_links(client: int, body: int, spec: ObjectSpec) -> None:
    """The object's ``link_rgba``, the base's first; more colours than the part has links is an error."""
    links = pybullet.getNumJoints(body, physicsClientId=client) + 1
    if len(spec.link_rgba) > links:
        raise SceneBuildError(f"{spec.name}.link_rgba gives {len(spec.link_rgba)} colours; a {spec.part} as built "
                              f"here has {links} link(s), the base and {links - 1} more")
    for link, rgba in enumerate(spec.link_rgba, start=-1):
        if rgba is not None:
            pybullet.changeVisualShape(body, link, rgbaColor=rgba, physicsClientId=client)


class SceneBuildError(WorldBuildError):
    """A scene file that parses but cannot be built as written (a grip off its object)."""
