"""A PNG of an HTML page from ``executive view`` or ``executive report``, in headless Chromium,
for the README:

    python docs/screenshot.py PAGE.html OUT.png [--tick N] [--width 1300]

``--tick`` moves a view page's slider there first.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
        "--disable-sync", "--no-first-run", "--disable-quic"]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("page", type=Path)
    parser.add_argument("out", type=Path)
    parser.add_argument("--tick", type=int, default=None)
    parser.add_argument("--width", type=int, default=1300)
    args = parser.parse_args()
    from playwright.sync_api import sync_playwright
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=shutil.which("chromium"), args=ARGS)
        tab = browser.new_page(viewport={"width": args.width, "height": 800})
        tab.goto(args.page.resolve().as_uri())
        if args.tick is not None:
            tab.wait_for_selector("body[data-ready='1']")
            tab.eval_on_selector("#tick", "(s, t) => { s.value = t; s.dispatchEvent(new Event('input')); }", args.tick)
        tab.screenshot(path=str(args.out), full_page=True)
        browser.close()
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
