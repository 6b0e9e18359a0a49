"""How far off the blade's centre a scooped egg may lie for the lift to keep it: the physics
behind serve_egg's scoop goal (δ0).

    python bench/scoop_tolerance.py [--trials 30] [--seed 2000] [--workers 2]

Runs bench/tasks/scoop_then_lift.yaml (scoop until the egg is on the blade, whatever |δ|, then
lift) from five scoop aims Θ0 — the default and 2 cm off along each axis — so the egg ends at
many places on the blade, with regions rendered alone (the ablation: δ as the segmentation
gives it). For each trial whose last scoop left the egg on the blade (ground truth
one_way_down): that |δ| and whether the egg was still on the spatula after the lift (ground
truth). Prints the lifts held per 5 mm of |δ|, the smallest |δ| at which a lift lost the egg
and how many lifts held below it; the last line is JSON. Seeds 2000 on are used by no other
bench or published number.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import yaml

from executive.bench import BenchOptions, run_bench

TASK = Path(__file__).parent / "tasks" / "scoop_then_lift.yaml"
AIMS_M = ((0.0, 0.0), (0.02, 0.0), (-0.02, 0.0), (0.0, 0.02), (0.0, -0.02))
BIN_M = 0.005


def task_aimed(aim_m: tuple[float, float], out_dir: Path) -> Path:
    """The task with the scoop's Θ0 = aim_m, written into out_dir."""
    document = yaml.safe_load(TASK.read_text())
    document["task"] = f"scoop_then_lift_{aim_m[0]:+.2f}_{aim_m[1]:+.2f}"
    document["steps"][0]["params"]["theta0"] = list(aim_m)
    path = out_dir / f"{document['task']}.yaml"
    path.write_text(yaml.safe_dump(document, sort_keys=False))
    return path


def scooped_and_lifted(trials_jsonl: Path) -> list[tuple[float, bool]]:
    """(|δ| of the last scoop [m], the egg still on the spatula after the lift) per trial whose
    last scoop truly left the egg on the blade and whose lift ran."""
    pairs = []
    for line in trials_jsonl.read_text().splitlines():
        record = json.loads(line)
        scoops = [c for c in record["checks"] if c["step"] == "scoop"]
        lifted = any(c["step"] == "lift" for c in record["checks"])
        if scoops and lifted and scoops[-1]["true_relation"] == "one_way_down" and scoops[-1]["true_delta_m"]:
            pairs.append((float(np.linalg.norm(scoops[-1]["true_delta_m"])), bool(record["success"])))
    return pairs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--trials", type=int, default=30, help="seeds per aim")
    parser.add_argument("--seed", type=int, default=2000)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=Path("runs/scoop_tolerance"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    pairs = []
    for aim in AIMS_M:
        out_dir = args.out / f"aim_{aim[0]:+.2f}_{aim[1]:+.2f}"
        run_bench(task_aimed(aim, args.out), BenchOptions(trials=args.trials, seed=args.seed, workers=args.workers,
                                                          out_dir=out_dir, perception="oracle"))
        pairs += scooped_and_lifted(out_dir / "trials.jsonl")
    lost = [delta for delta, held in pairs if not held]
    first_loss_m = min(lost) if lost else None
    held_below = sum(held for delta, held in pairs if first_loss_m is None or delta < first_loss_m)
    bins = {}
    for delta, held in pairs:
        low_mm = int(delta // BIN_M * BIN_M * 1e3)
        bins.setdefault(low_mm, [0, 0])[0] += held
        bins[low_mm][1] += 1
    print("|δ| after the scoop [mm]   lifts that kept the egg")
    for low_mm in sorted(bins):
        held, count = bins[low_mm]
        print(f"  {low_mm:3d}–{low_mm + 5:<3d}                 {held}/{count}")
    print(f"first lift that lost the egg at |δ| = "
          f"{'-' if first_loss_m is None else f'{first_loss_m * 1e3:.1f} mm'}; {held_below} lifts held below it")
    print(json.dumps({"bench": "scoop_tolerance", "seeds": [args.seed, args.seed + args.trials - 1],
                      "aims_m": AIMS_M, "scoops_on_the_blade": len(pairs),
                      "first_loss_mm": None if first_loss_m is None else round(first_loss_m * 1e3, 1),
                      "held_below_first_loss": held_below,
                      "held_per_5mm": {f"{low}-{low + 5}": bins[low] for low in sorted(bins)}}))


if __name__ == "__main__":
    main()
