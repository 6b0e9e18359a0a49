"""Inserting one thin thing into another held in the other hand: Op.7 and Op.8 with Alg. 2.

Both hands hold their objects flat, parallel to the table, under the head camera. The right
hand's object moves: the skill bends the right wrist by Θ (the paper's Δr, positive lifts the
leading edge) about the axis along the entry edge, then slides it +y onto the left hand's.

* Op.7, file into folder (paper, Experiment 1): the right hand holds a red file by its trailing
  edge, the left a green folder by its closed edge, its opening towards the file.
* Op.8, sleeve over card: the right hand holds a sleeve (a folder turned round, its opening
  leading) and slides it over a card held by the left hand — the moving object goes around the
  still one, as a sleeve goes over an arm or tongs around a clam.

Each still object's set-up varies — where its edge sits relative to nominal, how it is twisted
in the hand, how far the folder or sleeve is sprung open — so the angle that brings the sheet
between the container's sheets differs per individual (Table I). Too high and the sheet rides
over the container's front, too low and it catches under the back sheet's lip; in between it
goes inside. The plastic file bends when its edge is blocked (``sims.parts.BendingSheetSpec``: a
leaf hinged to the strip in the hand, giving beyond 0.3 N·m, ~1.4 N at the edge), so an edge
that meets the fold of the folder's lip slides on instead of stopping on it; the card (Op.8) is
rigid and slips in a grip that gives at a few newtons instead of being forced through a sheet.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin

from perception.hierarchy import Relation
from sims.panda import GraspSpec
from sims.parts import BendingSheetSpec, FolderSpec, add_bending_sheet, add_box, add_folder
from sims.scenes.holding import TOOL_DOWN, put_in_hand, tool_pose_for
from sims.station import PhysicsSpec, Station, StationSpec, mount, transform
from skills.contract import SkillContract, ThetaSpec
from skills.motion import CartesianPath, Waypoint

SHEET_HALF_EXTENTS_M = (0.09, 0.13, 0.0005)
FOLDER = FolderSpec(width_m=0.24, length_m=0.30)
# The still object's entry edge, nominally; the moving object's plane is held this far above
# it, so its leading edge must be bent down into the opening (the paper's Θ0 = −6 deg).
ENTRY_EDGE_WORLD = np.array([0.28, -0.02, 0.16])
HELD_ABOVE_ENTRY_M = 0.02
START_GAP_M = 0.05  # between the leading edge and the entry edge, before the slide
SLIDE_M = 0.20
GRIP_INSET_M = 0.02  # how far in from an edge the hands hold
INSERTION_PHYSICS = PhysicsSpec(time_step_s=1.0 / 480.0, control_period_s=1.0 / 120.0,
                                solver_iterations=40)
SHEET_GRASP = GraspSpec(max_force_n=8.0)


@dataclass(frozen=True)
class Individual:
    """One set-up's skew. edge_offset_m: the still object's entry edge height relative to
    nominal [m]; gap_m: how far the folder or sleeve is sprung open [m]; twist_deg: the still
    object's roll in the hand about the entry axis [deg]."""

    edge_offset_m: float
    gap_m: float
    twist_deg: float


def sample_individual(rng: np.random.Generator) -> Individual:
    return Individual(edge_offset_m=rng.uniform(-0.012, 0.012), gap_m=rng.uniform(0.002, 0.010),
                      twist_deg=rng.uniform(-3.0, 3.0))


@dataclass(frozen=True)
class InsertionParams:
    """individual: the set-up's skew; grip_jitter_m: how far the moving object sits off its
    nominal place in the hand this trial (x, y) [m]."""

    individual: Individual
    grip_jitter_m: tuple[float, float]


def sample_params(rng: np.random.Generator, individual: Individual | None = None) -> InsertionParams:
    individual = individual if individual is not None else sample_individual(rng)
    return InsertionParams(individual=individual, grip_jitter_m=tuple(rng.uniform(-0.002, 0.002, size=2)))


# Each object's pose in its "grip frame": origin at the grip, +y along the slide, z up.
_TURNED = pin.rpy.rpyToMatrix(0.0, 0.0, np.pi)


def _sheet_in_moving_grip() -> np.ndarray:
    return transform(np.array([0.0, SHEET_HALF_EXTENTS_M[1] - GRIP_INSET_M, 0.0]))


def _container_in_moving_grip() -> np.ndarray:
    """The container's frame sits at its opening, +y into it: turned round, opening leading."""
    return transform(np.array([0.0, FOLDER.length_m - GRIP_INSET_M, 0.0]), _TURNED)


def _container_at_entry() -> np.ndarray:
    return np.eye(4)


def _sheet_at_entry() -> np.ndarray:
    return transform(np.array([0.0, SHEET_HALF_EXTENTS_M[1], 0.0]))


class InsertionScene:
    """Shared by FileFolderScene and SleeveCardScene; Θ is the bend angle [deg]."""

    moving: str  # the subclasses name their objects and colour
    still: str
    moving_is_container: bool
    sheet_rgba: tuple[float, float, float, float]

    skill_names = ("insert",)

    @classmethod
    def skill_contracts(cls) -> dict[str, SkillContract]:
        return {"insert": SkillContract(
            "insert", f"bend the wrist and slide the {cls.moving} in", cls.moving,
            ThetaSpec((1,), "the wrist's bend about x (positive: leading edge up)", "deg", -20.0, 10.0),
            held_before=cls.moving, held_after=cls.moving)}

    def __init__(self, params: InsertionParams, gui: bool = False) -> None:
        self.params = params
        self.station = Station(StationSpec(physics=INSERTION_PHYSICS,
                                           transform_left_base_to_world=mount(0.05, 0.65, -1.3),
                                           transform_right_base_to_world=mount(0.05, -0.7, 1.3),
                                           grasp_left=GraspSpec(max_force_n=30.0),
                                           grasp_right=SHEET_GRASP),
                               gui=gui)
        client = self.station.client_id
        individual = params.individual
        self.container_spec = replace(FOLDER, gap_m=individual.gap_m)
        container = add_folder(client, self.container_spec, (0, 0, 1.0))
        if self.moving_is_container:
            sheet = add_box(client, SHEET_HALF_EXTENTS_M, 0.03, (0, 0, 1.2), rgba=self.sheet_rgba,
                            friction=0.3)
        else:
            sheet = add_bending_sheet(client, BendingSheetSpec(SHEET_HALF_EXTENTS_M, rgba=self.sheet_rgba),
                                      (0, 0, 1.2))
        self.station.add_object(self.moving, sheet if not self.moving_is_container else container)
        self.station.add_object(self.still, container if not self.moving_is_container else sheet)

        edge = ENTRY_EDGE_WORLD + np.array([0, 0, individual.edge_offset_m])
        edge_pose = transform(edge, pin.rpy.rpyToMatrix(np.radians(individual.twist_deg), 0, 0))
        still_in_edge = _sheet_at_entry() if self.moving_is_container else _container_at_entry()
        still_length = SHEET_HALF_EXTENTS_M[1] * 2 if self.moving_is_container else FOLDER.length_m
        grip_in_edge = transform(np.array([0, still_length - GRIP_INSET_M, 0.0]), TOOL_DOWN)
        self.still_to_tool = np.linalg.inv(grip_in_edge) @ still_in_edge
        put_in_hand(self.station, "left", self.still, edge_pose @ still_in_edge, self.still_to_tool)

        self.moving_in_grip = _container_in_moving_grip() if self.moving_is_container \
            else _sheet_in_moving_grip()
        self.lead_m = FOLDER.length_m - GRIP_INSET_M if self.moving_is_container \
            else 2 * SHEET_HALF_EXTENTS_M[1] - GRIP_INSET_M
        jitter_x, jitter_y = params.grip_jitter_m
        grip_in_moving = np.linalg.inv(self.moving_in_grip) @ transform(np.array([jitter_x, jitter_y, 0.0]))
        self.moving_to_tool = np.linalg.inv(grip_in_moving @ transform(np.zeros(3), TOOL_DOWN))
        put_in_hand(self.station, "right", self.moving, self._moving_pose(0.0, 0.0), self.moving_to_tool)
        self.station.settle()

    def _grip_pose(self, bend_deg: float, slide_m: float) -> np.ndarray:
        """The moving object's grip frame, bent by ``bend_deg`` about x (positive: leading edge
        up), ``slide_m`` along the slide. Nominal: the robot knows no individual's skew."""
        grip = ENTRY_EDGE_WORLD + np.array([0.0, -START_GAP_M - self.lead_m + slide_m, HELD_ABOVE_ENTRY_M])
        return transform(grip, pin.rpy.rpyToMatrix(np.radians(bend_deg), 0, 0))

    def _moving_pose(self, bend_deg: float, slide_m: float) -> np.ndarray:
        return self._grip_pose(bend_deg, slide_m) @ self.moving_in_grip

    def skill(self, name: str, theta: float | None = None):
        if name != "insert":
            raise KeyError(name)
        return self.insert() if theta is None else self.insert(theta)

    def insert(self, bend_deg: float = -6.0):
        """Back to the start, bend the wrist to Θ = bend_deg [deg], slide in."""
        arm = self.station.arms["right"]

        def plan(_: pin.SE3):
            return [Waypoint(tool_pose_for(self._moving_pose(0.0, 0.0), self.moving_to_tool), 0.8),
                    Waypoint(tool_pose_for(self._moving_pose(bend_deg, 0.0), self.moving_to_tool), 0.5),
                    Waypoint(tool_pose_for(self._moving_pose(bend_deg, SLIDE_M), self.moving_to_tool), 1.5)]
        return CartesianPath("insert", arm, plan, self.station.control_period_s)


    def ground_truth(self) -> dict[str, bool]:
        """Evaluation only: ``inside`` when the segmentation shows the pair mutual."""
        return {"inside": self.station.true_relation(self.moving, self.still) is Relation.MUTUAL}


class FileFolderScene(InsertionScene):
    """Op.7. Objects: file (right hand, moving), folder (left hand)."""

    name = "file_folder"
    moving, still, moving_is_container = "file", "folder", False
    sheet_rgba = (0.85, 0.12, 0.1, 1.0)


class SleeveCardScene(InsertionScene):
    """Op.8. Objects: sleeve (right hand, moving), card (left hand)."""

    name = "sleeve_card"
    moving, still, moving_is_container = "sleeve", "card", True
    sheet_rgba = (0.95, 0.8, 0.15, 1.0)
