"""How fast ``executive view``'s page opens on a long run, in headless Chromium.

    python bench/view.py [--ticks 60000] [--log runs/serve_egg-seed0/tree.jsonl]

Takes a real log (default: runs the lid_on_pan task once, seed 2) and stretches it to --ticks
ticks by repeating its tick lines with renumbered ticks and times (its status changes repeat
too, so the page holds as many changes per tick as the real run), writes the page, and times
in Debian's chromium: from navigation to the page's ready flag, and one slider move to the far
end. The goal is under 2 s to open at 60 000 ticks. The last line is JSON.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from executive.view import write_page

ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
        "--disable-sync", "--no-first-run", "--disable-quic"]


def stretched_log(source: Path, ticks: int, out: Path) -> Path:
    lines = [json.loads(line) for line in source.read_text(encoding="utf-8").splitlines()]
    header, body = lines[0], [line for line in lines if line["type"] == "tick"]
    outcome = next((line for line in lines if line["type"] == "outcome"), None)
    period = body[-1]["time_s"] / len(body)
    with out.open("w", encoding="utf-8") as log:
        log.write(json.dumps(header) + "\n")
        for index in range(ticks):
            line = dict(body[index % len(body)], tick=index + 1, time_s=round((index + 1) * period, 6))
            log.write(json.dumps(line) + "\n")
        if outcome:
            log.write(json.dumps(dict(outcome, ticks=ticks)) + "\n")
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=60_000)
    parser.add_argument("--log", type=Path, default=None)
    args = parser.parse_args()
    from playwright.sync_api import sync_playwright
    chromium = shutil.which("chromium")
    if chromium is None:
        print("needs Debian's chromium (apt-get install chromium)", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        source = args.log
        if source is None:
            subprocess.run([sys.executable, "-m", "executive", "run", "trees/tasks/lid_on_pan.yaml", "--seed", "2",
                            "--out", str(folder / "run")], check=True, capture_output=True)
            source = folder / "run" / "tree.jsonl"
        (folder / "run").mkdir(exist_ok=True)
        log = stretched_log(source, args.ticks, folder / "run" / "long.jsonl")
        page = write_page(log, folder / "run" / "long.html")
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=chromium, args=ARGS)
            tab = browser.new_page()
            started = time.perf_counter()
            tab.goto(page.as_uri())
            tab.wait_for_selector("body[data-ready='1']", timeout=60_000)
            open_s = time.perf_counter() - started
            started = time.perf_counter()
            tab.eval_on_selector("#tick", "s => { s.value = 1; s.dispatchEvent(new Event('input')); }")
            tab.wait_for_selector("body[data-tick='1']")
            move_s = time.perf_counter() - started
            browser.close()
        result = {"bench": "view", "ticks": args.ticks, "page_bytes": page.stat().st_size,
                  "open_s": round(open_s, 3), "slider_move_s": round(move_s, 4), "goal_open_s": 2.0}
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
