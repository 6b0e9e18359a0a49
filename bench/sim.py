"""Simulation benchmark: real-time factor of each scene headless without rendering, and the
cost of one 320x240 render from the head camera.

    python bench/sim.py [--seconds 4] [--seed 0]

Each scene runs its first skill (then holds) for the given simulated time; the real-time
factor is simulated seconds per wall-clock second. The last line is JSON.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from executive.loader import load_task
from executive.worlds import build_world
from skills.skill import SkillStatus
from trees import shipped_tasks


def first_skills() -> dict:
    """Each shipped scene's first skill and Θ0, as the first shipped task on it starts."""
    found = {}
    for path in shipped_tasks().values():
        task = load_task(path)
        step = task.steps[0]
        found.setdefault(task.scene, (task.scene_spec, step.skill, step.params["theta0"]))
    return found


def real_time_factor(name: str, seed: int, seconds: float) -> tuple[float, float]:
    scene, skill_name, theta = first_skills()[name]
    world, evaluation, _ = build_world(scene, seed)
    station = world.station
    try:
        skill = world.skill(skill_name, theta)
        skill.start()
        running = True
        steps = round(seconds / station.control_period_s)
        start_s = station.time_s
        start = time.perf_counter()
        for _ in range(steps):
            if running:
                running = skill.step().status is SkillStatus.RUNNING
            station.step_control()
        wall = time.perf_counter() - start
        renders = []
        for _ in range(10):
            began = time.perf_counter()
            station.render()
            renders.append(time.perf_counter() - began)
        return (station.time_s - start_s) / wall, float(np.median(renders))
    finally:
        evaluation.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=4.0)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    results = {}
    for name in sorted(first_skills()):
        factor, render_s = real_time_factor(name, args.seed, args.seconds)
        results[name] = {"real_time_factor": round(factor, 2), "render_320x240_ms": round(render_s * 1e3, 1)}
        print(f"{name}: {results[name]}")
    print(json.dumps({"bench": "sim", "simulated_seconds": args.seconds, "scenes": results,
                      "slowest_real_time_factor": min(r["real_time_factor"] for r in results.values())}))


if __name__ == "__main__":
    main()
