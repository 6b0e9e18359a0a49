"""Regenerates docs/RESULTS.md: the paper's experiments in simulation, beside the paper's numbers.

    pip install -e '.[plots]'   # matplotlib, for the figures
    python bench/results.py [--workers 2] [--folders 20] [--trials-per-folder 5] [--egg-seeds 50]
                            [--perception tracked|oracle]

Table I (states over bend angles per folder), Experiment 1 (file into folder: each folder
individual kept for several trials, Alg. 2 from Θ0 = −6°), Experiment 2 (serve the egg, open loop
and with recovery), the figures (docs/img/results/) and one run's checks as the camera saw them.
Success is the simulator's ground truth; S is the camera's, on regions tracked from frames (the
default) or, with ``--perception oracle``, rendered alone. The last line printed is JSON.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace
from multiprocessing import get_context
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import folder_table  # noqa: E402  (sibling bench scripts)
import plots  # noqa: E402

from executive.bench import TrialJob, run_trial  # noqa: E402
from executive.loader import PERCEPTION_MODES, load_task  # noqa: E402
from executive.runner import RunOptions, run_task  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
FOLDER_TASK = ROOT / "trees" / "tasks" / "file_into_folder.yaml"
EGG_TASK = ROOT / "trees" / "tasks" / "serve_egg.yaml"
FIGURES = ROOT / "docs" / "img" / "results"


def folder_seed(folder: int, trial: int) -> int:
    """Experiment 1's set-up: folder individual ``folder`` kept (fixed draws), the trial's grip
    jitter drawn from this seed."""
    return 10_000 + 100 * folder + trial


def folder_trial(job: tuple[int, int, str]) -> dict:
    folder, trial, perception = job
    record = run_trial(TrialJob(str(FOLDER_TASK), folder_seed(folder, trial), True, "runs/results/folder", perception,
                                fixed_draws=folder_table.folder_individual(folder)))
    return {"folder": folder, "trial": trial, "success": record["success"],
            "motions": sum(record["attempts"].values()), "attempts": record["attempts"],
            "attempt_log": record["attempt_log"],
            "checks": [(c["relation"], c["true_relation"]) for c in record["checks"]]}


def pictured_run(folder: int, trial: int, perception: str) -> list[Path]:
    """One Experiment 1 trial again, deterministic, with a picture of every check."""
    out_dir = FIGURES / "folder_run"
    for old in out_dir.glob("frames/*.png"):
        old.unlink()
    result = run_task(replace(load_task(FOLDER_TASK), perception=perception),
                      RunOptions(seed=folder_seed(folder, trial), out_dir=out_dir, save_frames=True,
                                 log_ticks=False, fixed_draws=folder_table.folder_individual(folder)))
    (out_dir / "tree.jsonl").unlink(missing_ok=True)  # the pictures are what the page shows
    return sorted(result.frames_dir.glob("*.png")) if result.frames_dir else []


def _folders_to_show(folder_runs: list[dict], count: int = 5) -> list[int]:
    """First trials of folders that needed different numbers of motions, fewest first."""
    chosen: dict[int, int] = {}
    for run in folder_runs:
        if run["trial"] == 0 and run["motions"] not in chosen:
            chosen[run["motions"]] = run["folder"]
    return [chosen[m] for m in sorted(chosen)][:count]


def agreement(checks: list[tuple[str, str | None]]) -> tuple[int, int]:
    """(checks whose S was the segmentation's relation, checks that named one): a check that
    could not tell named none, and is counted apart (cannot_tell)."""
    judged = [(s, t) for s, t in checks if t is not None and s != "cannot_tell"]
    return sum(s == t for s, t in judged), len(judged)


def cannot_tell(checks: list[tuple[str, str | None]]) -> int:
    return sum(s == "cannot_tell" for s, _ in checks)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--folders", type=int, default=20)
    parser.add_argument("--trials-per-folder", type=int, default=5)
    parser.add_argument("--egg-seeds", type=int, default=50)
    parser.add_argument("--perception", choices=PERCEPTION_MODES, default=PERCEPTION_MODES[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "RESULTS.md")
    args = parser.parse_args()
    pool = get_context("spawn").Pool(args.workers)
    with pool:
        table_jobs = [(i, a) for i in range(args.folders) for a in folder_table.ANGLES_DEG]
        states = pool.map(folder_table.insert_once, table_jobs)
        folder_runs = pool.map(folder_trial, [(i, t, args.perception) for i in range(args.folders)
                                              for t in range(args.trials_per_folder)])
        egg = {mode: pool.map(run_trial, [TrialJob(str(EGG_TASK), seed, recovery=mode == "recovery",
                                                   out_dir="runs/results/egg", perception=args.perception,
                                                   open_loop=mode == "open loop")
                                          for seed in range(args.egg_seeds)])
               for mode in ("open loop", "recovery")}
    width = len(folder_table.ANGLES_DEG)
    rows = {i: "".join(states[i * width:(i + 1) * width]) for i in range(args.folders)}

    exp1_successes = [r for r in folder_runs if r["success"]]
    exp1_agree, exp1_checks = agreement([c for r in folder_runs for c in r["checks"]])
    exp1 = {"trials": len(folder_runs), "success_rate": len(exp1_successes) / len(folder_runs),
            "failures": [f"folder {r['folder'] + 1}, trial {r['trial'] + 1}: {r['motions']} motions, "
                         f"states {[s for s, _ in r['checks']]}" for r in folder_runs if not r["success"]],
            "mean_motions": float(np.mean([r["motions"] for r in exp1_successes])) if exp1_successes else None,
            "agreement": (exp1_agree, exp1_checks)}
    exp2 = {}
    for mode, records in egg.items():
        won = [r for r in records if r["success"]]
        lost = [r for r in records if not r["success"]]
        pairs = lambda rs: [(c["relation"], c["true_relation"]) for r in rs for c in r["checks"]]  # noqa: E731
        exp2[mode] = {"trials": len(records), "success_rate": len(won) / len(records),
                      "not_dropped_rate": sum(not r.get("ground_truth", {}).get("egg_dropped", False)
                                              for r in records) / len(records),
                      "agreement_on_successes": agreement(pairs(won)),
                      "agreement_on_failures": agreement(pairs(lost)),
                      "cannot_tell": cannot_tell(pairs(won) + pairs(lost)),
                      "failures": [f"seed {r['seed']}: {r['status']}, {r['reason']}" for r in lost]}
    windows = {i: [a for a, s in zip(folder_table.ANGLES_DEG, row) if s == "s"] for i, row in rows.items()}
    shown_folders = _folders_to_show(folder_runs)
    pictured = next(r for r in folder_runs if r["success"] and r["motions"] >= 2)
    figures = {
        "success": plots.success_against_attempts(FIGURES / "success_against_attempts.png", folder_runs,
                                                  egg["recovery"]),
        "theta": plots.theta_over_attempts(FIGURES / "theta_over_attempts.png", folder_runs, shown_folders, windows),
        "scoop": plots.scoop_aim_over_attempts(FIGURES / "scoop_aim_over_attempts.png", egg["recovery"]),
        "confusion": plots.confusion(
            FIGURES / "confusion.png",
            [c for r in folder_runs for c in r["checks"]]
            + [(c["relation"], c["true_relation"]) for rs in egg.values() for r in rs for c in r["checks"]],
            "Every check of both experiments"),
        "run": pictured_run(pictured["folder"], pictured["trial"], args.perception),
        "run_of": (pictured["folder"], pictured["trial"]),
    }
    args.out.write_text(markdown(rows, exp1, exp2, args, figures))
    print(args.out.read_text())
    print(json.dumps({"bench": "results", "perception": args.perception, "table_i": rows, "experiment_1": exp1,
                      "experiment_2": exp2}))


def markdown(rows: dict, exp1: dict, exp2: dict, args, figures: dict) -> str:
    table = folder_table.markdown(rows).split("\n", 4)[4]  # the table without its title and preamble
    a1, n1 = exp1["agreement"]
    open_loop, recovery = exp2["open loop"], exp2["recovery"]

    def share(pair):
        agreed, judged = pair
        return f"{agreed}/{judged}" if judged else "-"

    tracked = args.perception == "tracked"
    regions = "regions tracked from frames" if tracked else "rendered regions (ground truth, for ablation)"
    lines = [
        "# Results, in simulation, beside the paper", "",
        f"Regenerate with `python bench/results.py{'' if tracked else ' --perception oracle'}` (about "
        f"{'twenty' if tracked else 'ten'} minutes on two cores). Success is the simulator's ground "
        f"truth; S, the state each check acts on, is the camera's: the estimator on the frame, with "
        f"{regions}.", "",
        "## Table I: states over bend angles", "",
        "u = file over the folder, s = inside (the goal), d = file under the folder, i = stopped at "
        "the edge; one insertion per cell.", "", table, "",
        "## Experiment 1: file into folder (Op.7, Alg. 2, Θ0 = −6°, ε0 = 3°, η_ε = 0.5)", "",
        "| | paper | here |", "|---|---|---|",
        f"| trials | 10 (2 folders × 5) | {exp1['trials']} ({args.folders} folders × {args.trials_per_folder}) |",
        f"| success | 100 % | {exp1['success_rate']:.0%} |",
        f"| mean motions to success | 1.5 | {exp1['mean_motions']:.2f} |",
        f"| states estimated right | 67/67 | {a1}/{n1} |", "",
        "Failed trials (Alg. 2 ran out of attempts, or the tree stopped on a state the ground truth "
        "did not share):", "", *([f"- {line}" for line in exp1["failures"]] or ["- none"]), "",
        "## Experiment 2: serve the egg (Op.5, 4, 3, 6)", "",
        "| | paper | here |", "|---|---|---|",
        f"| open loop (`--open-loop`), success | 4/14 (29 %) | {open_loop['success_rate']:.0%} "
        f"of {open_loop['trials']} |",
        f"| with recovery, success | 6/10 (60 %) | {recovery['success_rate']:.0%} of {recovery['trials']} |",
        f"| with recovery, egg not dropped | 9/10 (90 %) | {recovery['not_dropped_rate']:.0%} |",
        f"| estimator on successful manipulations | 10/10 | {share(open_loop['agreement_on_successes'])} open loop, "
        f"{share(recovery['agreement_on_successes'])} with recovery |",
        f"| estimator on failed manipulations | 32/34 | {share(open_loop['agreement_on_failures'])} open loop, "
        f"{share(recovery['agreement_on_failures'])} with recovery |",
        f"| checks that could not tell (counted apart from the above) | — | {open_loop['cannot_tell']} open loop, "
        f"{recovery['cannot_tell']} with recovery |", "",
        "Failed trials with recovery, the tree's last word on each:", "",
        *([f"- {line}" for line in recovery["failures"]] or ["- none"]), "",
        "## Where this differs from the paper, and why", "",
        "- Experiment 1: the folders are rigid paper in simulation and the file bends only where it "
        "is held (a lumped hinge), so each folder keeps its s-window from trial to trial; the "
        "paper's folders changed shape between trials (its Folder 1 at −9°). Θ0 = −6° lies inside "
        "or just below most windows, so Alg. 2 rarely needs more than two motions.",
        "- Experiment 2, open loop: as the paper's baseline, every operation runs once whatever the "
        "camera sees; the checks look and are logged (the estimator's rows above) but decide nothing, "
        "so the tree vouches for no open-loop run (its outcome is `unverified`). Scoops fail for physical reasons: a "
        "blade that grips the egg better than the pan holds it pushes the egg ahead instead of "
        "getting under it.",
        "- Experiment 2, with recovery: the scoop's aim is corrected along both axes from δ and the "
        "group restarts from the scoop if the egg falls or the scoops run out. The failed trials "
        "above say, each in the tree's words, what was left: the camera that could not tell, or a "
        "goal it could not vouch for within δ's bound.",
        "- Skills plan from what the robot knows — the declared places and the grip as declared — "
        "while each trial draws where the hand really holds the spatula (±1 cm along its handle) "
        "and the file (±2 mm): the camera's δ has those to correct too.",
        ("- The regions are tracked as the paper's were: each taken once at t = 0, then followed "
         "from frames every 0.2 s (planar objects by the particle filter, the egg by graph cuts). "
         "The segmentation the checks are scored against is the renderer's; it leaves out strips "
         "narrower than 3 px, as the estimator does." if tracked else
         "- The estimator runs on rendered regions here (exact to a pixel); its agreement with the "
         "segmentation is the agreement of two independent readings of the same frame, the camera's "
         "colours and the renderer's ids, which both leave out strips narrower than 3 px."), "",
        "## Figures", "",
        f"![success against attempts]({_relative(figures['success'])})", "",
        "Share of trials that had succeeded after k attempts of the operation (Experiment 1: "
        "insertions; Experiment 2, with recovery: scoops, counted again when the group restarts).", "",
        f"![bend over attempts]({_relative(figures['theta'])})", "",
        "Alg. 2 on the first trial of folders that needed different numbers of motions: the bend Θ "
        "tried at each attempt, labelled with the state the camera saw (u, s, d, i); the shaded band "
        "is the folder's s-window in Table I.", "",
        f"![scoop aim over attempts]({_relative(figures['scoop'])})", "",
        "Alg. 1 on the egg runs that needed the most scoops: the aim Θ of each scoop (d: blade under "
        "the egg, the goal; u: blade on it; m: mutual; i: apart), moved by −η·δ after each miss.", "",
        f"![confusion matrix]({_relative(figures['confusion'])})", "",
        f"Every check of both experiments ({regions}): the camera's S against the segmentation's "
        "relation.", "",
        f"### One run's checks: folder {figures['run_of'][0] + 1}, trial {figures['run_of'][1] + 1}", "",
        "Left: the frame with each region's outline (A red, B blue); right: the pixels that voted "
        "(legend below each).", "",
        *[f"![check {i}]({_relative(path)})" for i, path in enumerate(figures["run"], start=1)], "",
        ("Rendered regions (`--perception oracle`) are measured in the README, not here." if tracked
         else "Tracked regions, the default, are measured by `python bench/results.py`."), ""]
    return "\n".join(lines)


def _relative(path: Path) -> str:
    return str(path.relative_to(ROOT / "docs"))


if __name__ == "__main__":
    main()
