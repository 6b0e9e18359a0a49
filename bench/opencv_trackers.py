"""OpenCV's box trackers on recorded tracking sequences: MIL (opencv-python), KCF and CSRT
(opencv-contrib only).

opencv-contrib-python-headless and opencv-python-headless both install the ``cv2`` package and
must not share an environment, so the contrib trackers run in one of their own, on the sequences
``bench/tracking.py --save DIR`` wrote (this file needs only numpy and cv2):

    python bench/tracking.py --save runs/tracking
    python3 -m venv /tmp/cv-contrib && /tmp/cv-contrib/bin/pip install numpy opencv-contrib-python-headless
    /tmp/cv-contrib/bin/python bench/opencv_trackers.py runs/tracking/*.npz

Each tracker gets the ground truth's bounding box at frame 0; scores per sequence: IoU of its box
with the truth's box, centre error [px], frames per second; then their means over the seeds of
each sequence (files ``<sequence>_seed<N>.npz``). The last line printed is JSON.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import cv2
import numpy as np

TRACKER_FACTORIES = {"mil": "TrackerMIL_create", "kcf": "TrackerKCF_create", "csrt": "TrackerCSRT_create"}


def available_trackers() -> list[str]:
    return [name for name, factory in TRACKER_FACTORIES.items() if hasattr(cv2, factory)]


def bbox(mask: np.ndarray) -> tuple[int, int, int, int] | None:
    """(x, y, width, height) [px] of a bool mask; None when it is empty."""
    rows, cols = np.nonzero(mask)
    if rows.size == 0:
        return None
    return int(cols.min()), int(rows.min()), int(cols.max() - cols.min() + 1), int(rows.max() - rows.min() + 1)


def box_iou(a, b) -> float:
    if a is None or b is None:
        return 0.0
    x0, y0 = max(a[0], b[0]), max(a[1], b[1])
    x1, y1 = min(a[0] + a[2], b[0] + b[2]), min(a[1] + a[3], b[1] + b[3])
    inter = max(0, x1 - x0) * max(0, y1 - y0)
    return inter / float(a[2] * a[3] + b[2] * b[3] - inter)


def box_centre(box) -> np.ndarray:
    return np.array([box[0] + box[2] / 2, box[1] + box[3] / 2])


def run_tracker(name: str, frames_rgb: list[np.ndarray], truths: list[np.ndarray]) -> dict:
    """One OpenCV tracker through a sequence; a lost target scores IoU 0 and 1000 px."""
    tracker = getattr(cv2, TRACKER_FACTORIES[name])()
    frames = [cv2.cvtColor(frame, cv2.COLOR_RGB2BGR) for frame in frames_rgb]
    tracker.init(frames[0], bbox(truths[0]))
    box_ious, errors, seconds = [], [], 0.0
    for index in range(1, len(frames)):
        start = time.perf_counter()
        found, box = tracker.update(frames[index])
        seconds += time.perf_counter() - start
        truth = bbox(truths[index])
        box = tuple(int(v) for v in box) if found else None
        box_ious.append(box_iou(box, truth))
        errors.append(float(np.linalg.norm(box_centre(box) - box_centre(truth))) if box and truth else 1e3)
    return {"mean_box_iou": round(float(np.mean(box_ious)), 3),
            "mean_centre_error_px": round(float(np.mean(errors)), 2),
            "fps": round((len(frames) - 1) / seconds, 1)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("sequences", type=Path, nargs="+", help="the .npz files bench/tracking.py --save wrote")
    args = parser.parse_args()
    names = available_trackers()
    results = {}
    for path in args.sequences:
        sequence = np.load(path)
        results[path.stem] = {name: run_tracker(name, list(sequence["frames"]), list(sequence["truths"]))
                              for name in names}
        print(f"{path.stem}: {results[path.stem]}")
    by_sequence: dict[str, list[dict]] = {}
    for stem, scores in results.items():
        by_sequence.setdefault(stem.split("_seed")[0], []).append(scores)
    means = {sequence: {name: {key: round(float(np.mean([run[name][key] for run in runs])), 3)
                               for key in runs[0][name]} for name in names}
             for sequence, runs in by_sequence.items()}
    for sequence, scores in means.items():
        print(f"{sequence}, mean over {len(by_sequence[sequence])} seeds: {scores}")
    print(json.dumps({"bench": "opencv_trackers", "opencv": cv2.__version__, "trackers": names,
                      "sequences": results, "means": means}))


if __name__ == "__main__":
    main()
