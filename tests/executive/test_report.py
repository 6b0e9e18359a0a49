"""executive report: the tree's verdict beside the ground truth, false successes named, each
node's coverage over the trials, failed trials linked to their own view page."""

import json
import shutil
from pathlib import Path

from executive.report import write_report

TREE = [{"id": "n0", "name": "task", "type": "Sequence", "parent": None},
        {"id": "n1", "name": "cover_pot: place_lid", "type": "SkillAction", "parent": "n0"},
        {"id": "n2", "name": "cover_pot: recover", "type": "RecoveryAction", "parent": "n0"}]


def record(seed, success, tree_success, attempts, coverage):
    return {"seed": seed, "status": "success" if tree_success else "failure", "success": success,
            "tree_success": tree_success, "reason": "r", "attempts": {"cover_pot": attempts},
            "checks": [], "coverage": coverage, "ground_truth": {"lid_seated": success}}


def write_bench(folder: Path, records) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "trials.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records))
    (folder / "bench.json").write_text(json.dumps({"summary": {"task": "lid_on_pan"}, "tree": TREE}))


def test_report_counts_false_successes_and_coverage(tmp_path):
    ran, idle = [True, True, False], [False, False, False]
    write_bench(tmp_path, [record(0, True, True, 1, {"n0": ran, "n1": ran, "n2": idle}),
                           record(1, False, True, 2, {"n0": ran, "n1": ran, "n2": ran}),
                           record(2, False, False, 3, {"n0": ran, "n1": [True, False, True], "n2": ran})])
    page = write_report(tmp_path).read_text()
    assert "1 false successes" in page
    assert "FALSE SUCCESS" in page  # seed 1 listed as such
    assert "<td>2/3</td>" in page  # the recovery ran in two trials of three
    assert "ground truth: 1/3 (33%)" in page and "tree&#x27;s verdict" not in page
    assert "tree's verdict: 2/3 (67%)" in page


def test_a_failed_trial_with_a_kept_log_links_its_view_page(tmp_path, lid_run):
    shutil.copytree(lid_run.log_path.parent, tmp_path / "seed2")
    write_bench(tmp_path, [record(2, False, False, 2, {})])
    page = write_report(tmp_path).read_text()
    assert "href='seed2/view.html'" in page
    assert (tmp_path / "seed2" / "view.html").stat().st_size > 10_000
