"""``executive view LOG``: a run as one self-contained HTML page.

The page (template: executive/web/view.html) holds everything inline — script, style, the log's
data and every check's picture as a data: URI — and its Content-Security-Policy forbids any
fetch, so it opens from file:// with no network. It shows the tree coloured by each node's status
at the tick chosen on a slider (play, step, jump to each check and attempt), the blackboard at
that tick, the attempts so far with each check's picture, and Θ and |δ| over attempts.

What is embedded is the log's timeline (executive.timeline): each node's changes, not its state
at every tick, so a long run costs what changed in it.
"""

from __future__ import annotations

import base64
import html
import json
from importlib import resources
from pathlib import Path

from executive.timeline import STATUSES, Timeline, load_timeline


def frame_file(recorded: str, log_path: Path) -> Path | None:
    """A check's picture: where the log says, or in the frames/ folder beside the log (a run
    folder that was moved or copied)."""
    candidates = (Path(recorded), Path(log_path).parent / "frames" / Path(recorded).name)
    return next((path for path in candidates if path.is_file()), None)


def page_data(timeline: Timeline, log_path: Path) -> dict:
    """What the page's script reads: the tree, each node's changes as [tick, status index,
    message index], the blackboard when it changed, the events, the pictures as data: URIs."""
    messages: dict[str, int] = {}
    changes = {node_id: [[c.tick, STATUSES.index(c.status), messages.setdefault(c.message, len(messages))]
                         for c in history]
               for node_id, history in timeline.changes.items()}
    frames = {}
    for _, event in timeline.events:
        recorded = event.get("frame")
        if recorded and recorded not in frames and (found := frame_file(recorded, log_path)) is not None:
            frames[recorded] = "data:image/png;base64," + base64.b64encode(found.read_bytes()).decode("ascii")
    ticks = list(timeline.ticks)
    return {"header": {key: timeline.header.get(key) for key in
                       ("task", "task_file", "scene", "seed", "recovery", "regions", "perception")},
            "nodes": timeline.nodes, "statuses": list(STATUSES), "messages": list(messages),
            "changes": changes, "ticks": ticks, "times_s": list(timeline.times_s),
            "first": ticks[0] if ticks else 0, "last": ticks[-1] if ticks else 0,
            "blackboard": [[tick, board] for tick, board in timeline.blackboard],
            "events": [[tick, event] for tick, event in timeline.events],
            "frames": frames, "outcome": timeline.outcome}


def render_page(timeline: Timeline, log_path: Path) -> str:
    template = resources.files("executive").joinpath("web/view.html").read_text(encoding="utf-8")
    data = json.dumps(page_data(timeline, log_path), ensure_ascii=False, separators=(",", ":"))
    # Inside <script>, "</" could close the element early; "<\/" is the same JSON string.
    data = data.replace("</", "<\\/")
    title = html.escape(f"{timeline.header.get('task')} seed {timeline.header.get('seed')} — contact-executive")
    return template.replace("__TITLE__", title).replace("__DATA__", data)


def write_page(log_path: Path, out: Path | None = None) -> Path:
    """The page for ``log_path``, written to ``out`` (default: view.html beside the log)."""
    log_path = Path(log_path)
    out = Path(out) if out is not None else log_path.parent / "view.html"
    out.write_text(render_page(load_timeline(log_path), log_path), encoding="utf-8")
    return out
