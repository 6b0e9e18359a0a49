"""Putting a file into a folder (paper, Experiment 1): Op.7 with Alg. 2.

The right hand holds a thin red file by its trailing edge, the left a green folder by its closed
edge, both flat and parallel to the table under the head camera; the folder's opening faces the
file. The skill bends the right wrist by Θ (the paper's Δr) about the axis along the opening,
then slides the file into the folder (+y). Each folder individual has its own skew — where its
opening sits relative to the file, how wide it is sprung open, and how it is twisted in the
hand — so the angle that gets the file between the sheets differs per folder (Table I): too
high and the file's edge rides over the front sheet (u: file over the folder), too low and it
catches under the back sheet's lip (d: file under the folder), in between it goes inside (s).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin

from sims.panda import GraspSpec
from sims.parts import FolderSpec, add_box, add_folder
from sims.scenes.holding import TOOL_DOWN, put_in_hand, tool_pose_for, transform
from sims.station import PhysicsSpec, Station, StationSpec, mount
from skills.motion import CartesianPath, Waypoint

FILE_HALF_EXTENTS_M = (0.09, 0.13, 0.0005)
FILE_RGBA = (0.85, 0.12, 0.1, 1.0)
# The folder's opening edge, nominally; the file's plane is held this far above it, so the
# file's edge must be bent down into the opening (the paper's Θ0 = −6 deg).
FOLDER_OPENING_WORLD = np.array([0.28, -0.02, 0.16])
FILE_ABOVE_OPENING_M = 0.02
FILE_START_GAP_M = 0.05  # between the file's leading edge and the lip, before the slide
SLIDE_M = 0.20
# A plastic file bends when its edge is blocked; rigid here, it turns in a grip that gives at
# 8 N instead of being forced through the folder's sheet.
FILE_GRASP = GraspSpec(max_force_n=8.0)
FOLDER_PHYSICS = PhysicsSpec(time_step_s=1.0 / 480.0, control_period_s=1.0 / 120.0,
                             solver_iterations=40)


@dataclass(frozen=True)
class FolderIndividual:
    """One folder's skew. opening_offset_m: its opening's height relative to nominal [m];
    gap_m: how far it is sprung open [m]; twist_deg: its roll in the hand about the opening
    axis [deg]."""

    opening_offset_m: float
    gap_m: float
    twist_deg: float


def sample_folder(rng: np.random.Generator) -> FolderIndividual:
    return FolderIndividual(opening_offset_m=rng.uniform(-0.012, 0.012), gap_m=rng.uniform(0.002, 0.010),
                            twist_deg=rng.uniform(-3.0, 3.0))


@dataclass(frozen=True)
class FileFolderParams:
    """folder: the individual; grip_jitter_m: how far the file sits off its nominal place in
    the hand this trial (x, y) [m]."""

    folder: FolderIndividual
    grip_jitter_m: tuple[float, float]


def sample_params(rng: np.random.Generator, folder: FolderIndividual | None = None) -> FileFolderParams:
    folder = folder if folder is not None else sample_folder(rng)
    return FileFolderParams(folder=folder, grip_jitter_m=tuple(rng.uniform(-0.002, 0.002, size=2)))


class FileFolderScene:
    """Objects: file (right hand), folder (left hand). Skills: insert_file(Θ [deg])."""

    name = "file_folder"
    skill_names = ("insert_file",)

    def __init__(self, params: FileFolderParams, gui: bool = False) -> None:
        self.params = params
        self.station = Station(StationSpec(physics=FOLDER_PHYSICS,
                                           transform_left_base_to_world=mount(0.05, 0.65, -1.3),
                                           transform_right_base_to_world=mount(0.05, -0.7, 1.3),
                                           grasp_right=FILE_GRASP),
                               gui=gui)
        client = self.station.client_id
        individual = params.folder
        self.folder_spec = replace(FolderSpec(width_m=0.24, length_m=0.30), gap_m=individual.gap_m)
        self.station.add_object("folder", add_folder(client, self.folder_spec, (0, 0, 1.0)))
        self.station.add_object("file", add_box(client, FILE_HALF_EXTENTS_M, 0.03, (0, 0, 1.2),
                                                rgba=FILE_RGBA, friction=0.3))

        folder_origin = FOLDER_OPENING_WORLD + np.array([0, 0, individual.opening_offset_m])
        folder_pose = transform(folder_origin, pin.rpy.rpyToMatrix(np.radians(individual.twist_deg), 0, 0))
        grip_in_folder = transform(np.array([0, self.folder_spec.length_m - 0.02, 0.0]), TOOL_DOWN)
        self.folder_to_tool = np.linalg.inv(grip_in_folder)
        put_in_hand(self.station, "left", "folder", folder_pose, self.folder_to_tool)

        half_length = FILE_HALF_EXTENTS_M[1]
        jitter_x, jitter_y = params.grip_jitter_m
        grip_in_file = transform(np.array([jitter_x, -half_length + 0.02 + jitter_y, 0.0]), TOOL_DOWN)
        self.file_to_tool = np.linalg.inv(grip_in_file)
        put_in_hand(self.station, "right", "file", self._file_pose(0.0, 0.0), self.file_to_tool)

    def _file_pose(self, bend_deg: float, slide_m: float) -> np.ndarray:
        """The file's pose before (slide 0) or during the slide, bent by ``bend_deg`` about the
        x axis through its grip (positive: leading edge up). Nominal, without the grip jitter."""
        half_length = FILE_HALF_EXTENTS_M[1]
        grip = FOLDER_OPENING_WORLD + np.array(
            [0.0, -FILE_START_GAP_M - 2 * half_length + 0.02 + slide_m,
             FILE_ABOVE_OPENING_M])
        rotation = pin.rpy.rpyToMatrix(np.radians(bend_deg), 0, 0)
        centre = grip + rotation @ np.array([0.0, half_length - 0.02, 0.0])
        return transform(centre, rotation)

    def skill(self, name: str, theta: float = -6.0):
        if name != "insert_file":
            raise KeyError(name)
        return self.insert_file(theta)

    def insert_file(self, bend_deg: float = -6.0):
        """Op.7: back to the start, bend the wrist to Θ = bend_deg [deg], slide the file in."""
        arm = self.station.arms["right"]

        def plan(_: pin.SE3):
            start = self._file_pose(0.0, 0.0)
            bent = self._file_pose(bend_deg, 0.0)
            inside = self._file_pose(bend_deg, SLIDE_M)
            return [Waypoint(tool_pose_for(start, self.file_to_tool), 0.8),
                    Waypoint(tool_pose_for(bent, self.file_to_tool), 0.5),
                    Waypoint(tool_pose_for(inside, self.file_to_tool), 1.5)]
        return CartesianPath("insert_file", arm, plan, self.station.control_period_s)
