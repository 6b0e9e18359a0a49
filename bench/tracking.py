"""Tracking benchmark: our particle filter against OpenCV's MIL tracker on recorded sequences.

    python bench/tracking.py [--seeds 1,2,3,4,5] [--particles 200]

Sequences are recorded from the scenes (one per seed), a frame every 0.2 s — the executive's
perception period, for which the motion model's per-frame odds of a grasp slipping are set —
while a skill moves the object in a hand (the file sliding into the folder past the other hand,
the spatula's blade through a scoop and a lift, the lid carried onto the pot). Ground truth per
frame: the object's amodal
region, rendered alone. Ours gets the region and pose at t = 0 and the hand's motion from the
joint encoders (Eq. 1), and runs as the executive does: the object's partner in the pair (the
folder, the egg, the pot) is followed too, and the hierarchy estimate between the two says
what each hides of the other at the next frame (the non-shielded rule); frames per second time
the object's own tracker. OpenCV's trackers get the t = 0 bounding box (MIL here; KCF and CSRT
need opencv-contrib, which must live in an environment of its own: ``--save DIR`` writes the
sequences for ``bench/opencv_trackers.py``). Scores: IoU of the region (ours) and of the
bounding box (all), centre error [px], frames per second of the tracking alone; per seed and
averaged over the seeds. The last line is JSON.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from opencv_trackers import available_trackers, bbox, box_iou, run_tracker  # noqa: E402  (a sibling)

from executive.eye import CHECK_HIERARCHY, PERCEPTION_PERIOD_S  # noqa: E402
from executive.loader import read_scene  # noqa: E402
from executive.tracking import RESTING_TRACKER, DeformableRegion, carrier_shift_px  # noqa: E402
from executive.worlds import build_world  # noqa: E402
from perception.hierarchy import estimate_hierarchy  # noqa: E402
from perception.tracker import PlanarTracker, TrackerParams  # noqa: E402
from skills.skill import SkillStatus  # noqa: E402

FRAME_EVERY_S = PERCEPTION_PERIOD_S  # the executive's rate; the motion model's odds are per frame
SEQUENCES = {  # name: (scene, skill, Θ, tracked object, links, its partner in the pair)
    "file_sliding_into_folder": ("file_folder", "insert", -6.0, "file", None, "folder"),
    "blade_scoop_and_lift": ("egg_spatula", "scoop", -0.1, "spatula", (-1,), "egg"),
    "lid_onto_pot": ("lid_on_pan", "place_lid", (0.0, 0.0), "lid", None, "pot"),
}


def record(name: str, seed: int) -> dict:
    scene_name, skill_name, theta, obj, links, partner = SEQUENCES[name]
    scene = read_scene(scene_name)
    world, evaluation, _ = build_world(scene, seed)
    station = world.station
    arm = next(a for a in station.arms.values() if a.held_object() == obj)
    partner_arm = next((a for a in station.arms.values() if a.held_object() == partner), None)
    every = max(1, round(FRAME_EVERY_S / station.control_period_s))
    frames, truths, tools, partner_tools = [], [], [], []

    def tool_pose(holding):
        return holding.kinematics.transform_tool_to_world(holding.joint_positions_rad()).homogeneous

    def keep():
        frames.append(station.render().rgb)
        truths.append(station.template(obj, links).mask)
        tools.append(tool_pose(arm))
        partner_tools.append(None if partner_arm is None else tool_pose(partner_arm))

    try:
        keep()
        first = station.template(obj, links)
        pose = station.transform_object_to_world(obj)
        partner_first = station.template(partner)
        partner_pose = station.transform_object_to_world(partner)
        skills = [world.skill(skill_name, theta)] + ([world.skill("lift", 0.08)] if skill_name == "scoop" else [])
        for skill in skills:
            skill.start()
            for step in range(1, 5000):
                if skill.step().status is not SkillStatus.RUNNING:
                    break
                station.step_control()
                if step % every == 0:
                    keep()
        return {"frames": frames, "truths": truths, "tools": tools, "first": first, "pose": pose,
                "camera": station.spec.camera.pinhole(), "partner_first": partner_first,
                "partner_pose": partner_pose, "partner_tools": partner_tools,
                "partner_deformable": partner in scene.deformable}
    finally:
        evaluation.close()


def ours(sequence: dict, params: TrackerParams, seed: int) -> dict:
    rng = np.random.default_rng(seed)
    camera = sequence["camera"]
    tracker = PlanarTracker(camera, sequence["first"], sequence["pose"], rng, params)
    partner_tools = sequence["partner_tools"]
    if sequence["partner_deformable"]:
        partner = DeformableRegion(sequence["partner_first"])
    else:
        partner = PlanarTracker(camera, sequence["partner_first"], sequence["partner_pose"], rng,
                                params if partner_tools[0] is not None else RESTING_TRACKER)
    ious, box_ious, errors, seconds = [], [], [], 0.0
    tools, hidden, hidden_partner = sequence["tools"], None, None
    for index in range(1, len(sequence["frames"])):
        image = sequence["frames"][index]
        motion = tools[index] @ np.linalg.inv(tools[index - 1])
        before = tracker.estimate.view.mask
        start = time.perf_counter()
        region = tracker.step(image, motion, hidden).view.mask
        seconds += time.perf_counter() - start
        if isinstance(partner, DeformableRegion):
            shift = carrier_shift_px(partner.view.mask, before, region)
            partner_view = partner.step(image, [] if shift is None else [shift])
        else:
            partner_motion = None if partner_tools[index] is None else \
                partner_tools[index] @ np.linalg.inv(partner_tools[index - 1])
            partner_view = partner.step(image, partner_motion, hidden_partner).view
        hidden, hidden_partner = estimate_hierarchy(image, tracker.estimate.view, partner_view,
                                                    CHECK_HIERARCHY).hidden_masks(region.shape)
        truth = sequence["truths"][index]
        ious.append((region & truth).sum() / max((region | truth).sum(), 1))
        box_ious.append(box_iou(bbox(region), bbox(truth)))
        errors.append(np.linalg.norm(np.argwhere(region).mean(0) - np.argwhere(truth).mean(0)) if region.any() else 1e3)
    frames = len(sequence["frames"]) - 1
    return {"mean_iou": round(float(np.mean(ious)), 3), "min_iou": round(float(np.min(ious)), 3),
            "mean_box_iou": round(float(np.mean(box_ious)), 3),
            "mean_centre_error_px": round(float(np.mean(errors)), 2), "fps": round(frames / seconds, 1)}


def mean_scores(per_seed: list[dict]) -> dict:
    """Each score averaged over seeds (the minimum IoU: the minimum)."""
    return {key: round(float(np.min([r[key] for r in per_seed]) if key == "min_iou" else
                             np.mean([r[key] for r in per_seed])), 3) for key in per_seed[0]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seeds", default="1,2,3,4,5", help="comma-separated scene seeds, one sequence each")
    parser.add_argument("--particles", type=int, default=200)
    parser.add_argument("--save", type=Path, help="write each sequence's frames and truths here (.npz)")
    args = parser.parse_args()
    seeds = [int(seed) for seed in args.seeds.split(",")]
    params = replace(TrackerParams(), particles=args.particles)
    results = {}
    for name in SEQUENCES:
        runs: dict[str, list[dict]] = {}
        for seed in seeds:
            sequence = record(name, seed)
            if args.save:
                args.save.mkdir(parents=True, exist_ok=True)
                np.savez_compressed(args.save / f"{name}_seed{seed}.npz", frames=np.array(sequence["frames"]),
                                    truths=np.array(sequence["truths"]))
            runs.setdefault("ours", []).append(ours(sequence, params, seed))
            for tracker in available_trackers():
                runs.setdefault(f"opencv_{tracker}", []).append(run_tracker(tracker, sequence["frames"],
                                                                            sequence["truths"]))
            print(f"{name} seed {seed} ({len(sequence['frames'])} frames): "
                  + ", ".join(f"{who} {scores[-1]}" for who, scores in runs.items()))
        results[name] = {who: mean_scores(scores) for who, scores in runs.items()}
        print(f"{name}, mean over seeds {seeds}: {results[name]}")
    print(json.dumps({"bench": "tracking", "particles": args.particles, "frame_size": "320x240",
                      "frame_every_s": FRAME_EVERY_S, "seeds": seeds, "sequences": results}))


if __name__ == "__main__":
    main()
