"""The tree status log: JSON Lines, one object per line, flushed after every line, so a run
that is killed leaves a valid log up to its last tick.

    {"type": "header", "format": "contact-executive/log/1", task, seed, versions, tree: [...]}
    {"type": "tick", "tick": n, "time_s": t, "nodes": [[id, status, message], ...] (every node
     the tick visited; the others are as they were),
     "blackboard": {step: {theta, epsilon, attempt, relation, delta_m}}, "events": [...],
     "frames": [...]}
    {"type": "outcome", "status": ..., "ground_truth": {...}, ...}

Ground truth appears only under keys named ``ground_truth``; nothing in the tree reads it.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

LOG_FORMAT = "contact-executive/log/1"


def _plain(value: Any) -> Any:
    """JSON-ready: numpy arrays and scalars to lists and numbers, enums to their values."""
    if isinstance(value, np.ndarray):
        return [_plain(v) for v in value.tolist()]
    if isinstance(value, (np.floating, float)):
        return None if not np.isfinite(value) else round(float(value), 6)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "value") and not isinstance(value, (str, int, bool)):
        return value.value
    return value


class TreeLog:
    """Appends JSON lines to ``path`` (created with its folder), flushing each."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = self.path.open("w", encoding="utf-8")

    def write(self, record: dict) -> None:
        self._file.write(json.dumps(_plain(record), ensure_ascii=False) + "\n")
        self._file.flush()

    def close(self) -> None:
        if not self._file.closed:
            self._file.close()


def read_log(path: Path) -> tuple[list[dict], str | None]:
    """All complete lines of a log, and a warning if the last line was cut off (a killed run)."""
    records, warning = [], None
    lines = Path(path).read_text(encoding="utf-8").splitlines()
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            records.append(json.loads(line))
        except json.JSONDecodeError:
            if number == len(lines):
                warning = f"{path}:{number}: last line is incomplete (the run was cut off); ignored"
            else:
                raise ValueError(f"{path}:{number}: not a JSON line") from None
    return records, warning


class LogError(Exception):
    """The file is not a tree status log; says why (PATH:LINE:COL: message)."""


def load(path: Path) -> tuple[dict, list[dict], dict | None, str | None]:
    """header, tick lines, outcome line (None for a run that was cut off), warning."""
    path = Path(path)
    if not path.exists():
        raise LogError(f"{path}:1:1: no such file")
    try:
        records, warning = read_log(path)
    except (ValueError, UnicodeDecodeError) as error:
        raise LogError(str(error)) from None
    except OSError as error:
        raise LogError(f"{path}:1:1: cannot read the log: {error.strerror or error}") from None
    if not records or records[0].get("type") != "header" or records[0].get("format") != LOG_FORMAT:
        raise LogError(f"{path}:1:1: not a tree status log (its first line must be a {LOG_FORMAT} header)")
    ticks = [r for r in records if r.get("type") == "tick"]
    outcome = next((r for r in records if r.get("type") == "outcome"), None)
    return records[0], ticks, outcome, warning
