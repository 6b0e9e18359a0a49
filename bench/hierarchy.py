"""Benchmark of the hierarchy estimator: speed against one plain numpy pass, and accuracy.

    python bench/hierarchy.py [--cases-per-relation N] [--seed S] [--repeats R]

Speed: one estimate on a 640x480 render with a large overlap, against
``np.abs(image.astype(np.int16) - appearance).sum(-1)`` over the same frame, timed alternately in
the same run; the ratio is what counts — as the allocator is by default, each with its fresh
memory pages a call, then (glibc) with the allocator keeping its pages: the arithmetic alone.

Accuracy: rendered two-sheet scenes with every perturbation together (noise sigma 8, templates
under another light, templates up to 2 px off, textures, an arm over the overlap), at two camera
heights, against the truth from the segmentation buffer, beside the paper's literal per-pixel
Eq. 7. Then per look class (plain, two-tone, printed, photographic sheets; distinct, similar or the
same colours) at 0.6 m and 0.9 m: right, confidently wrong, inconclusive, over the cases whose
truth is there to be seen (CLEAR_SIDE_PX), and apart over the slivers. The last line is JSON.
"""

from __future__ import annotations

import argparse
import ctypes
import dataclasses
import json
import resource
import time

import numpy as np

from perception.hierarchy import ObjectView, Relation, estimate_hierarchy
from sims.camera import CameraSpec
from sims.sheet_pairs import ALL_PERTURBATIONS, CLEAN, LOOK_CLASSES, SHEET_CAMERA, SheetPairRenderer


def literal_eq7(image: np.ndarray, view_a: ObjectView, view_b: ObjectView) -> Relation:
    """The paper's Eq. 7 as written: every overlap pixel votes, Manhattan distance, no margin."""
    overlap = view_a.mask & view_b.mask
    if not overlap.any():
        return Relation.INDEPENDENT
    pixels = image[overlap].astype(np.int32)
    distance_a = np.abs(pixels - view_a.appearance[overlap]).sum(axis=1)
    distance_b = np.abs(pixels - view_b.appearance[overlap]).sum(axis=1)
    if np.all(distance_a <= distance_b):
        return Relation.ONE_WAY_UP
    if np.all(distance_b <= distance_a):
        return Relation.ONE_WAY_DOWN
    return Relation.MUTUAL


def rendered_large_overlap(seed: int) -> tuple[np.ndarray, ObjectView, ObjectView]:
    """A 640x480 render, camera close, the largest overlap of six seeded one-way scenes."""
    camera = CameraSpec(width_px=640, height_px=480, eye_world=(0.0, -0.01, 0.16))
    rng = np.random.default_rng(seed)
    perturbations = dataclasses.replace(ALL_PERTURBATIONS, occluder=False)
    with SheetPairRenderer(camera) as renderer:
        case = max((renderer.render_case(rng, Relation.ONE_WAY_UP, perturbations) for _ in range(6)),
                   key=lambda c: np.count_nonzero(c.view_a.mask & c.view_b.mask))
    return case.image, case.view_a, case.view_b


def synthetic_full_frame_overlap(seed: int) -> tuple[np.ndarray, ObjectView, ObjectView]:
    """The worst case: two flat sheets over almost all of a noisy 640x480 frame."""
    rng = np.random.default_rng(seed)
    views = []
    for (top, bottom, left, right), colour in (((20, 460, 20, 600), (200, 40, 40)),
                                               ((40, 470, 40, 630), (40, 180, 60))):
        mask = np.zeros((480, 640), bool)
        mask[top:bottom, left:right] = True
        appearance = np.zeros((480, 640, 3), np.uint8)
        appearance[mask] = colour
        views.append(ObjectView(mask=mask, appearance=appearance))
    image = np.zeros((480, 640, 3), np.uint8)
    for view in views:
        image[view.mask] = view.appearance[view.mask]
    image = np.clip(image + rng.normal(0.0, 8.0, image.shape), 0, 255).astype(np.uint8)
    return image, views[0], views[1]


def time_against_numpy(image: np.ndarray, view_a: ObjectView, view_b: ObjectView,
                       repeats: int) -> dict:
    """Median times of one estimate and one numpy pass, alternated, and their ratio; with each
    one's fresh memory pages a call (minor page faults): the allocator hands back the heap's top
    after a call whose arrays outgrew what it keeps, and a page touched afresh costs about as
    much as the arithmetic on it — which of the two pays depends on the other's allocations."""
    calls = {"estimate": lambda: estimate_hierarchy(image, view_a, view_b),
             "numpy_pass": lambda: np.abs(image.astype(np.int16) - view_a.appearance).sum(-1)}
    seconds: dict[str, list[float]] = {name: [] for name in calls}
    faults: dict[str, list[int]] = {name: [] for name in calls}
    for _ in range(repeats):
        for name, call in calls.items():
            faults_before, start = _minor_faults(), time.perf_counter()
            call()
            seconds[name].append(time.perf_counter() - start)
            faults[name].append(_minor_faults() - faults_before)
    overlap_px = int(np.count_nonzero(view_a.mask & view_b.mask))
    estimate_ms, numpy_ms = 1e3 * np.median(seconds["estimate"]), 1e3 * np.median(seconds["numpy_pass"])
    return {"frame": "640x480", "overlap_px": overlap_px,
            "overlap_share": round(overlap_px / image.shape[0] / image.shape[1], 3),
            "estimate_ms": round(float(estimate_ms), 3), "numpy_pass_ms": round(float(numpy_ms), 3),
            "ratio": round(float(estimate_ms / numpy_ms), 3),
            **{f"{name}_page_faults": round(float(np.mean(counts)), 1) for name, counts in faults.items()}}


def _minor_faults() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt


def _keep_freed_pages() -> bool:
    """Have glibc's allocator keep what is freed (no trimming of the heap, arrays up to 32 MB
    from it, not fresh mappings), so that the two are timed on their arithmetic alone: by
    default the pages of a frame-sized array, whoever touches them first after a trim, cost
    about as much, and the ratio swings with the order of allocation. False where there is no
    glibc (the rest of this process keeps the setting)."""
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return False
    trim_threshold, mmap_threshold = -1, -3  # glibc's M_TRIM_THRESHOLD and M_MMAP_THRESHOLD
    return bool(mallopt(trim_threshold, 1 << 30)) and bool(mallopt(mmap_threshold, 32 << 20))


def accuracy(camera: CameraSpec, perturbations, cases_per_relation: int, seed: int) -> dict:
    rng = np.random.default_rng(seed)
    ours = literal = judged = 0
    confusion: dict[str, int] = {}
    with SheetPairRenderer(camera) as renderer:
        for relation in Relation:
            for _ in range(cases_per_relation):
                case = renderer.render_case(rng, relation, perturbations)
                if case.truth is None:  # the arm hides the whole overlap: nobody can tell
                    continue
                judged += 1
                estimated = estimate_hierarchy(case.image, case.view_a, case.view_b).relation
                ours += estimated is case.truth
                literal += literal_eq7(case.image, case.view_a, case.view_b) is case.truth
                if estimated is not case.truth:
                    key = f"{case.truth.value}->{estimated.value}"
                    confusion[key] = confusion.get(key, 0) + 1
    return {"cases": judged, "accuracy": round(ours / judged, 4),
            "literal_eq7_accuracy": round(literal / judged, 4), "errors": confusion}


# A side of the truth is "there to be seen" when it shows at least this much of the overlap: three
# times the votes the estimator needs (min_side_votes_px), as a 2 px registration margin eats the
# edge of every strip. Cases below it are counted, and scored apart.
CLEAR_SIDE_PX = 45


def accuracy_by_class(camera: CameraSpec, cases_per_relation: int, seed: int) -> dict:
    """Per look class (sims.sheet_pairs.LOOK_CLASSES), every camera perturbation on: how often the
    relation is right, confidently wrong (conclusive and wrong: the case that misleads a tree)
    and inconclusive (the estimator says it cannot decide) — over the cases whose truth is there
    to be seen (each side it names shows CLEAR_SIDE_PX of the overlap), and apart over those
    where the truth hangs on a sliver."""
    perturbations = dataclasses.replace(ALL_PERTURBATIONS, textured=False)
    rows = {}
    with SheetPairRenderer(camera) as renderer:
        for index, (name, looks) in enumerate(LOOK_CLASSES.items()):
            rng = np.random.default_rng([seed, index])
            clear = {"right": 0, "confidently_wrong": 0, "inconclusive": 0}
            sliver = {"right": 0, "confidently_wrong": 0, "inconclusive": 0}
            mistakes: dict[str, int] = {}
            for relation in Relation:
                for _ in range(cases_per_relation):
                    case = renderer.render_case(rng, relation, perturbations, looks)
                    if case.truth is None:
                        continue
                    result = estimate_hierarchy(case.image, case.view_a, case.view_b)
                    outcome = "inconclusive" if not result.conclusive else \
                        "right" if result.relation is case.truth else "confidently_wrong"
                    seen_clearly = case.clear(CLEAR_SIDE_PX)
                    (clear if seen_clearly else sliver)[outcome] += 1
                    if outcome == "confidently_wrong" and seen_clearly:
                        key = f"{case.truth.value}->{result.relation.value}"
                        mistakes[key] = mistakes.get(key, 0) + 1
            judged = sum(clear.values())
            rows[name] = {"clear_cases": judged, **{key: round(count / judged, 4) for key, count in clear.items()},
                          "mistakes": mistakes, "sliver_cases": sum(sliver.values()), "sliver": sliver}
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cases-per-relation", type=int, default=100)
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--repeats", type=int, default=200)
    parser.add_argument("--class-cases-per-relation", type=int, default=25,
                        help="cases per relation in each look class (sims.sheet_pairs.LOOK_CLASSES)")
    args = parser.parse_args()

    speed_cases = {"rendered": rendered_large_overlap(args.seed),
                   "synthetic_full_frame": synthetic_full_frame_overlap(args.seed)}
    speed = {name: time_against_numpy(*case, args.repeats) for name, case in speed_cases.items()}
    print(f"speed: {speed}")
    if _keep_freed_pages():
        speed["pages_kept"] = {name: time_against_numpy(*case, args.repeats) for name, case in speed_cases.items()}
        print(f"speed, the allocator keeping its pages: {speed['pages_kept']}")
    sets = {
        "all_perturbations_camera_0.6m": (SHEET_CAMERA, ALL_PERTURBATIONS),
        "all_perturbations_camera_0.9m": (dataclasses.replace(SHEET_CAMERA, eye_world=(0.0, -0.04, 0.9)),
                                          ALL_PERTURBATIONS),
        "clean_camera_0.6m": (SHEET_CAMERA, CLEAN),
    }
    results = {}
    for index, (name, (camera, perturbations)) in enumerate(sets.items()):
        results[name] = accuracy(camera, perturbations, args.cases_per_relation, args.seed + index)
        print(f"{name}: {results[name]}")
    by_class = {}
    for height_m in (0.6, 0.9):
        camera = dataclasses.replace(SHEET_CAMERA, eye_world=(0.0, -0.04, height_m))
        by_class[f"camera_{height_m}m"] = accuracy_by_class(camera, args.class_cases_per_relation, args.seed)
        for name, row in by_class[f"camera_{height_m}m"].items():
            print(f"{height_m} m, {name}: {row}")
    print(json.dumps({"bench": "hierarchy", "speed": speed, "accuracy": results, "by_class": by_class}))


if __name__ == "__main__":
    main()
