"""Scoop benchmark: how often the scene's default scoop gets the egg onto the spatula, open
loop, over many seeds; which physical parameters go with failure; and how often the same
seeds succeed with the egg back in the middle of the pan and the approach corrected.

    python bench/scoop.py [--seeds 50] [--workers 2]

Success (ground truth): after scoop and lift the egg touches the spatula, not the pan, and is
2 cm above the pan. The last line is JSON.
"""

from __future__ import annotations

import argparse
import json
from multiprocessing import Pool

import numpy as np

from executive.loader import read_scene
from executive.worlds import build_world
from skills.motion import run_to_end
from skills.scene import draw_all

DEFAULT_STANDOFF_M = 0.0
CORRECTED_STANDOFFS_M = (-0.03, -0.06, -0.09)


def scoop_and_lift(job: tuple[int, float, bool]) -> bool:
    seed, standoff_m, recentre = job
    centred = {"egg_offset": [0.0, 0.0]} if recentre else None
    world, evaluation, _ = build_world(read_scene("egg_spatula"), seed, centred)
    try:
        for skill in (world.skill("scoop", standoff_m), world.skill("lift", 0.08)):
            run_to_end(skill, world.step_control, 3000)
        return evaluation.ground_truth()["egg_on_spatula"]
    finally:
        evaluation.close()


def drivers(seeds: list[int], outcomes: list[bool]) -> dict:
    """Each drawn parameter's mean over successes and failures, and its correlation with success."""
    rows = []
    scene = read_scene("egg_spatula")
    for seed in seeds:
        draws = draw_all(scene.draws, np.random.default_rng(seed))
        rows.append({"pan_friction": draws["pan_friction"], "blade_friction": draws["blade_friction"],
                     "friction_ratio_pan_over_blade": draws["pan_friction"] / draws["blade_friction"],
                     "egg_ahead_m": draws["egg_offset"][0], "egg_radius_m": draws["egg_radius"],
                     "egg_bevel_m": draws["egg_bevel"], "egg_mass_kg": draws["egg_mass"],
                     "grip_offset_m": draws["grip_offset"]})
    success = np.array(outcomes, float)
    table = {}
    for key in rows[0]:
        values = np.array([row[key] for row in rows])
        correlation = float(np.corrcoef(values, success)[0, 1]) if 0 < success.sum() < len(success) else 0.0
        table[key] = {"mean_success": round(float(values[success == 1].mean()), 4) if success.any() else None,
                      "mean_failure": round(float(values[success == 0].mean()), 4) if (success == 0).any() else None,
                      "correlation_with_success": round(correlation, 3)}
    return table


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seeds", type=int, default=50)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    seeds = list(range(args.seeds))
    with Pool(args.workers) as pool:
        open_loop = pool.map(scoop_and_lift, [(seed, DEFAULT_STANDOFF_M, False) for seed in seeds])
        corrected = {standoff: pool.map(scoop_and_lift, [(seed, standoff, True) for seed in seeds])
                     for standoff in CORRECTED_STANDOFFS_M}
    result = {
        "bench": "scoop", "seeds": args.seeds,
        "open_loop_success_rate": round(float(np.mean(open_loop)), 3),
        "open_loop_outcomes": "".join("S" if ok else "." for ok in open_loop),
        "recentred_corrected_success_rate": {f"{s:+.2f}m": round(float(np.mean(o)), 3) for s, o in corrected.items()},
        "failure_drivers_open_loop": drivers(seeds, open_loop),
    }
    for key, value in result.items():
        print(f"{key}: {value}")
    print(json.dumps(result))


if __name__ == "__main__":
    main()
