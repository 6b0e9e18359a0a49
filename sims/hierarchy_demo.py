"""See the hierarchy estimator at work:
``python -m sims.hierarchy_demo [--seed N] [--looks CLASS] [--out PNG]``.

Renders one two-sheet scene per relation with every perturbation a real camera and tracker
bring (noise, another light on the templates, templates 2 px off, an arm over the overlap, and
two-tone texture — or the sheets of one of bench/hierarchy.py's look classes, ``--looks``),
runs the estimator and writes one picture: per scene, the regions (A red, B blue) and each
overlap pixel's vote, with the verdict and the truth from the segmentation buffer.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

from perception.hierarchy import Relation, estimate_hierarchy
from perception.overlay import check_picture, write_png
from sims.sheet_pairs import ALL_PERTURBATIONS, LOOK_CLASSES, SheetPairRenderer


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m sims.hierarchy_demo", description=__doc__.split("\n")[0])
    parser.add_argument("--seed", type=int, default=4)
    parser.add_argument("--out", type=Path, default=Path("docs/img/hierarchy_demo.png"))
    parser.add_argument("--looks", choices=sorted(LOOK_CLASSES), default=None,
                        help="the sheets of this look class (default: two-tone, distinct colours)")
    args = parser.parse_args(argv)
    looks = None if args.looks is None else LOOK_CLASSES[args.looks]
    perturbations = ALL_PERTURBATIONS if looks is None else dataclasses.replace(ALL_PERTURBATIONS, textured=False)

    rng = np.random.default_rng(args.seed)
    pictures = []
    with SheetPairRenderer() as renderer:
        for relation in Relation:
            case = renderer.render_case(rng, relation, perturbations, looks)
            result = estimate_hierarchy(case.image, case.view_a, case.view_b)
            truth = case.truth.value if case.truth else "hidden"
            print(f"built {relation.value:13s} ground truth {truth:13s} estimated "
                  f"{result.relation.value:13s} votes A {result.votes_a_px:5d} B {result.votes_b_px:5d} "
                  f"ignored {result.ignored_px}")
            pictures.append(check_picture(case.image, case.view_a, case.view_b, result,
                                          title=f"ground truth {truth}  |", scale=3,
                                          focus_padding_px=12))
    width = max(p.shape[1] for p in pictures)
    padded = [np.pad(p, ((0, 8), (0, width - p.shape[1]), (0, 0)), constant_values=255) for p in pictures]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_png(args.out, np.vstack(padded))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
