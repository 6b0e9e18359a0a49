"""``executive report BENCH_DIR``: one HTML page over a bench (static: no script, no network).

Reads what ``executive bench`` leaves in its folder — ``trials.jsonl`` (one record per trial)
and ``bench.json`` (summary and tree) — and shows success by ground truth beside the tree's
verdict (with the false successes and false failures), a histogram of attempts per trial, the
tree as a heat map of how often each node ran, succeeded and failed over the trials, and the
failed trials, each linked to its own ``executive view`` page when the bench kept its log
(``bench --keep-logs``).
"""

from __future__ import annotations

import json
from collections import Counter
from html import escape
from pathlib import Path

from executive.log import LogError
from executive.view import write_page

_STYLE = """
body { font: 14px/1.4 system-ui, sans-serif; margin: 16px; color: #222; }
table { border-collapse: collapse; margin: 8px 0 16px 0; }
td, th { border: 1px solid #ddd; padding: 4px 8px; text-align: left; }
.bad { background: #ffcdd2; } .good { background: #c8e6c9; }
svg text { font: 12px system-ui, sans-serif; }
.muted { color: #78909c; }
"""


def _read_bench(bench_dir: Path) -> tuple[list[dict], dict, list[dict]]:
    trials_path, bench_path = bench_dir / "trials.jsonl", bench_dir / "bench.json"
    if not trials_path.is_file():
        raise LogError(f"{trials_path}:1:1: no trials here (is {bench_dir} a bench's --out folder?)")
    records = []
    for number, line in enumerate(trials_path.read_text(encoding="utf-8").splitlines(), 1):
        try:
            records.append(json.loads(line))
        except json.JSONDecodeError:
            raise LogError(f"{trials_path}:{number}:1: not a JSON line") from None
    records.sort(key=lambda r: r["seed"])
    bench = json.loads(bench_path.read_text(encoding="utf-8")) if bench_path.is_file() else {}
    tree: list[dict] = bench.get("tree") or next((r["tree"] for r in records if r.get("tree")), [])
    return records, bench.get("summary", {}), tree


def _verdict_table(records: list[dict]) -> str:
    """Rows: the tree's verdict; columns: the ground truth."""
    cells = Counter((r["tree_success"], r["success"]) for r in records)
    def row(tree, label):
        return (f"<tr><th>tree says {label}</th>"
                                   f"<td class='{'good' if tree else 'muted'}'>{cells[(tree, True)]}</td>"
                                   f"<td class='{'bad' if tree else 'good'}'>{cells[(tree, False)]}"
                                   f"{' false successes' if tree else ''}</td></tr>")
    return ("<table><tr><th></th><th>world: done (ground truth)</th><th>world: not done</th></tr>"
            + row(True, "success") + row(False, "not success") + "</table>")


def _histogram(records: list[dict]) -> str:
    counts = Counter(sum(r["attempts"].values()) for r in records)
    if not counts:
        return "<p class='muted'>no attempts</p>"
    top, width, height = max(counts.values()), 24, 120
    keys = range(min(counts), max(counts) + 1)
    bars = []
    for index, attempts in enumerate(keys):
        h = round((height - 30) * counts[attempts] / top)
        x = 30 + index * (width + 6)
        bars.append(f"<rect x='{x}' y='{height - 20 - h}' width='{width}' height='{h}' fill='#64b5f6'/>"
                    f"<text x='{x + width / 2}' y='{height - 6}' text-anchor='middle'>{attempts}</text>"
                    f"<text x='{x + width / 2}' y='{height - 24 - h}' text-anchor='middle'>{counts[attempts]}</text>")
    return (f"<svg width='{40 + len(keys) * (width + 6)}' height='{height}'>{''.join(bars)}</svg>"
            "<div class='muted'>attempts per trial (all operations together) → trials</div>")


def _heat_tree(tree: list[dict], records: list[dict]) -> str:
    """Each node a row, indented by depth, shaded by the share of trials in which it ran."""
    if not tree:
        return "<p class='muted'>no tree recorded</p>"
    depth: dict[str | None, int] = {None: -1}
    trials = max(1, len(records))
    rows = []
    for node in tree:
        depth[node["id"]] = depth[node["parent"]] + 1
        ran, succeeded, failed = (sum(bool((r.get("coverage") or {}).get(node["id"], [0, 0, 0])[k]) for r in records)
                                  for k in range(3))
        share = ran / trials
        colour = f"rgba(255, 152, 0, {0.1 + 0.8 * share:.2f})" if ran else "#f5f5f5"
        rows.append(f"<tr><td style='padding-left:{8 + 20 * depth[node['id']]}px; background:{colour}' "
                    f"data-node='{escape(node['id'])}'>{escape(node['name'])}</td>"
                    f"<td>{ran}/{len(records)}</td><td>{succeeded}</td><td>{failed}</td></tr>")
    return ("<table><tr><th>node (shade: share of trials it ran in)</th><th>ran</th><th>succeeded in</th>"
            "<th>failed in</th></tr>" + "".join(rows) + "</table>")


def _failed_trials(records: list[dict], bench_dir: Path, out: Path) -> str:
    failed = [r for r in records if not r["success"] or r["tree_success"] != r["success"]]
    if not failed:
        return "<p>none</p>"
    rows = []
    for record in failed:
        link = "<span class='muted'>no log (bench --keep-logs keeps them)</span>"
        log = bench_dir / f"seed{record['seed']}" / "tree.jsonl"
        if log.is_file():
            page = write_page(log)
            shown = page.relative_to(out.parent) if page.is_relative_to(out.parent) else page
            link = f"<a href='{escape(str(shown))}'>view</a>"
        verdict = "FALSE SUCCESS" if record["tree_success"] and not record["success"] else record["status"]
        rows.append(f"<tr><td>{record['seed']}</td><td class='{'bad' if verdict == 'FALSE SUCCESS' else ''}'>"
                    f"{escape(verdict)}</td><td>{escape(str(record.get('reason', '')))}</td>"
                    f"<td>{escape(json.dumps(record.get('ground_truth', {})))}</td><td>{link}</td></tr>")
    return ("<table><tr><th>seed</th><th>tree</th><th>its last message</th><th>ground truth</th><th>run</th></tr>"
            + "".join(rows) + "</table>")


def write_report(bench_dir: Path, out: Path | None = None) -> Path:
    bench_dir = Path(bench_dir)
    out = Path(out) if out is not None else bench_dir / "report.html"
    records, summary, tree = _read_bench(bench_dir)
    trials = len(records)
    def rate(n):
        return f"{n}/{trials} ({n / trials:.0%})" if trials else "-"
    title = f"bench of {summary.get('task', bench_dir.name)}"
    body = [f"<h1>{escape(title)}</h1>",
            f"<p>{trials} trials, seeds {records[0]['seed']}–{records[-1]['seed']}; recovery "
            f"{'on' if summary.get('recovery', True) else 'off'}"
            f"{' (open loop: checks logged, not acted on)' if summary.get('open_loop') else ''}; "
            f"regions {escape(str(summary.get('perception', '?')))}</p>"
            if records else "<p>no trials</p>",
            "<h2>Success: the world's ground truth beside the tree's verdict</h2>",
            f"<p>ground truth: {rate(sum(r['success'] for r in records))} · tree's verdict: "
            f"{rate(sum(r['tree_success'] for r in records))} · "
            f"crashes: {sum(r['status'] in ('crash', 'error') for r in records)}</p>",
            _verdict_table(records),
            "<h2>Attempts</h2>", _histogram(records),
            "<h2>The tree over the trials</h2>", _heat_tree(tree, records),
            "<h2>Failed or misjudged trials</h2>", _failed_trials(records, bench_dir, out)]
    out.write_text(f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
                   "<meta http-equiv='Content-Security-Policy' "
                   "content=\"default-src 'none'; style-src 'unsafe-inline'\">"
                   f"<title>{escape(title)}</title><style>{_STYLE}</style></head><body>{''.join(body)}</body></html>",
                   encoding="utf-8")
    return out
