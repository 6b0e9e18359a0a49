"""The paper's Table I in simulation: the state after one insertion, per folder and bend angle.

    python bench/folder_table.py [--folders 20] [--workers 2] [--out docs/TABLE_I.md]

For each folder individual (its skew drawn from seed 1000 + index) and each bend angle Θ from
−15 to +3 deg in 1 deg steps, one insertion; the state is the ground truth from the
segmentation buffer: u (file over the folder, one_way_up), s (inside, mutual), d (file under
the folder, one_way_down), i (apart: the file stopped at the edge). Writes the table as
Markdown; the last line printed is JSON.
"""

from __future__ import annotations

import argparse
import json
from multiprocessing import Pool
from pathlib import Path

import numpy as np

from executive.loader import read_scene
from executive.worlds import build_world
from perception.hierarchy import Relation
from skills.motion import run_to_end
from skills.scene import draw_all

ANGLES_DEG = tuple(range(-15, 4))
STATE_LETTER = {Relation.ONE_WAY_UP: "u", Relation.MUTUAL: "s", Relation.ONE_WAY_DOWN: "d",
                Relation.INDEPENDENT: "i", None: "?"}


FOLDER_DRAWS = ("edge_offset", "gap", "twist")  # what makes a folder individual; the grip jitter is per trial


def folder_individual(index: int) -> dict:
    """Folder ``index``'s skew: the scene's folder draws from seed 1000 + index."""
    draws = draw_all(read_scene("file_folder").draws, np.random.default_rng(1000 + index))
    return {name: draws[name] for name in FOLDER_DRAWS}


def insert_once(job: tuple[int, int]) -> str:
    index, angle = job
    world, evaluation, _ = build_world(read_scene("file_folder"), 100 + angle, folder_individual(index))
    try:
        run_to_end(world.skill("insert", float(angle)), world.step_control, 2000)
        return STATE_LETTER[evaluation.true_relation("file", "folder")]
    finally:
        evaluation.close()


def markdown(rows: dict[int, str]) -> str:
    header = "| folder | gap [mm] | edge offset [mm] | twist [deg] | " + \
        " | ".join(f"{a:+d}" for a in ANGLES_DEG) + " | s window [deg] |"
    lines = ["# Table I, in simulation", "",
             "State after one insertion with the wrist bent by Θ [deg]: u = file over the folder, "
             "s = inside (the goal), d = file under the folder, i = stopped at the edge. Ground "
             "truth from the segmentation buffer. Regenerate: `python bench/folder_table.py`.", "",
             header, "|" + "---|" * (len(ANGLES_DEG) + 5)]
    for index, row in rows.items():
        folder = folder_individual(index)
        inside = [a for a, state in zip(ANGLES_DEG, row) if state == "s"]
        window = f"{min(inside):+d} … {max(inside):+d}" if inside else "none"
        lines.append(f"| {index + 1} | {folder['gap'] * 1e3:.1f} | {folder['edge_offset'] * 1e3:+.1f} | "
                     f"{folder['twist']:+.1f} | " + " | ".join(row) + f" | {window} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--folders", type=int, default=20)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=Path("docs/TABLE_I.md"))
    args = parser.parse_args()
    jobs = [(index, angle) for index in range(args.folders) for angle in ANGLES_DEG]
    with Pool(args.workers) as pool:
        states = pool.map(insert_once, jobs)
    rows = {index: "".join(states[index * len(ANGLES_DEG):(index + 1) * len(ANGLES_DEG)])
            for index in range(args.folders)}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(markdown(rows))
    windows = [[a for a, s in zip(ANGLES_DEG, row) if s == "s"] for row in rows.values()]
    print(args.out.read_text())
    print(json.dumps({"bench": "folder_table", "folders": args.folders,
                      "rows": rows, "folders_with_a_window": sum(bool(w) for w in windows),
                      "window_centres_deg": [round(float(np.mean(w)), 1) if w else None for w in windows]}))


if __name__ == "__main__":
    main()
