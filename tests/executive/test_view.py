"""executive view: one self-contained page, checked in a real headless Chromium (Debian's
chromium, driven by Playwright): every node of the logged tree is drawn, moving the tick slider
recolours them as the log says, the attempts shown are those up to that tick, and the page
fetches nothing."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from executive.timeline import load_timeline

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
# The flags keep Chromium off the network it would otherwise call at start (this machine has none).
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--no-first-run", "--disable-quic"]


@pytest.fixture(scope="module")
def page_file(lid_run, tmp_path_factory):
    out = tmp_path_factory.mktemp("view") / "page.html"
    result = subprocess.run([sys.executable, "-m", "executive", "view", str(lid_run.log_path), "-o", str(out)],
                            cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    return out


def test_the_page_is_one_file_that_names_no_address(page_file):
    text = page_file.read_text(encoding="utf-8")
    assert "http://" not in text.replace("http://www.w3.org/2000/svg", "")
    assert "https://" not in text
    assert "default-src 'none'" in text  # and the browser is told to fetch nothing


@pytest.fixture(scope="module")
def browser_page(page_file):
    if CHROMIUM is None:
        pytest.skip("Debian's chromium is not installed (.ci/run installs it)")
    playwright_api = pytest.importorskip("playwright.sync_api")
    with playwright_api.sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        page = browser.new_page()
        requests, errors = [], []
        page.on("request", lambda request: requests.append(request.url))
        page.on("pageerror", lambda error: errors.append(str(error)))
        page.goto(page_file.as_uri())
        page.wait_for_selector("body[data-ready='1']", timeout=10_000)
        yield page, requests, errors
        browser.close()


def move_slider(page, tick: int) -> None:
    page.eval_on_selector("#tick", "(slider, tick) => { slider.value = tick; "
                                   "slider.dispatchEvent(new Event('input')); }", tick)


def shown_statuses(page) -> dict[str, str]:
    return page.eval_on_selector_all("g.node", "nodes => Object.fromEntries(nodes.map("
                                               "n => [n.dataset.id, n.dataset.status]))")


def test_every_node_is_drawn_and_nothing_is_fetched(browser_page, lid_run):
    page, requests, errors = browser_page
    timeline = load_timeline(lid_run.log_path)
    assert set(shown_statuses(page)) == {node["id"] for node in timeline.nodes}
    assert errors == []
    assert [url for url in requests if not url.startswith(("file:", "data:"))] == []


def test_the_slider_replays_each_nodes_status(browser_page, lid_run):
    page, _, _ = browser_page
    timeline = load_timeline(lid_run.log_path)
    first_check = next(tick for tick, event in timeline.events if event["event"] == "check")
    for tick in (1, first_check - 1, first_check, timeline.last_tick):
        move_slider(page, tick)
        want = {node["id"]: timeline.state_at(node["id"], tick).status for node in timeline.nodes}
        assert shown_statuses(page) == want, f"tick {tick}"
        assert page.inner_text("#ticklabel").startswith(f"tick {tick} of {timeline.last_tick}")
    move_slider(page, 1)
    assert shown_statuses(page)["n0"] == "RUNNING"
    move_slider(page, timeline.last_tick)
    assert shown_statuses(page)["n0"] == "SUCCESS"


def test_attempts_shown_are_those_up_to_the_tick_with_their_pictures(browser_page, lid_run):
    page, _, _ = browser_page
    attempts = [(tick, e) for tick, e in load_timeline(lid_run.log_path).events if e["event"] == "attempt"]
    assert len(attempts) >= 2
    visible = "rows => rows.filter(r => getComputedStyle(r).display !== 'none').length"
    move_slider(page, attempts[0][0] - 1)
    assert page.eval_on_selector_all("#attempts tbody tr", visible) == 0
    move_slider(page, attempts[0][0])
    assert page.eval_on_selector_all("#attempts tbody tr", visible) == 1
    move_slider(page, attempts[-1][0])
    assert page.eval_on_selector_all("#attempts tbody tr", visible) == len(attempts)
    widths = page.eval_on_selector_all("#attempts img", "imgs => imgs.map(i => i.naturalWidth)")
    assert len(widths) == len(attempts) and all(width > 100 for width in widths)


def test_next_event_jumps_to_the_next_check(browser_page, lid_run):
    page, _, _ = browser_page
    first_event = load_timeline(lid_run.log_path).events[0][0]
    move_slider(page, 1)
    page.click("#nextevent")
    assert page.eval_on_selector("body", "b => Number(b.dataset.tick)") == first_event
    assert page.eval_on_selector("#tick", "s => Number(s.value)") == first_event


def test_a_check_that_missed_shows_its_failure_at_the_tick_it_was_reset(browser_page, lid_run):
    page, _, _ = browser_page
    timeline = load_timeline(lid_run.log_path)
    missed = next(tick for tick, e in timeline.events if e["event"] == "attempt" and e["outcome"] == "retry")
    check_id = next(n["id"] for n in timeline.nodes if n["type"] == "HierarchyCheck")
    move_slider(page, missed)
    returned = page.eval_on_selector(f"g.node[data-id='{check_id}']", "g => g.dataset.returned")
    assert returned == "FAILURE" and shown_statuses(page)[check_id] == "INVALID"
    move_slider(page, missed + 1)
    assert page.eval_on_selector(f"g.node[data-id='{check_id}']", "g => g.dataset.returned") == ""
