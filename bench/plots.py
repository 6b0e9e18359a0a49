"""The figures of docs/RESULTS.md, drawn with matplotlib (the ``plots`` extra:
``pip install -e '.[plots]'``) from bench trial records (``executive.bench.run_trial``).

Each function writes one PNG and returns its path.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

RELATIONS = ("independent", "one_way_up", "one_way_down", "mutual")
FOLDER_STATE = {"one_way_up": "u", "mutual": "s", "one_way_down": "d", "independent": "i"}


def _save(figure, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def cumulative_success(records: list[dict], step: str | None, max_attempts: int) -> np.ndarray:
    """Share of trials that succeeded within k attempts, k = 1 … max_attempts; attempts of
    ``step`` only (redone steps count again), or of every step when None."""
    counts = []
    for record in records:
        if record["success"]:
            counts.append(sum(n for s, n in record["attempts"].items() if step is None or s == step))
    return np.array([sum(c <= k for c in counts) / len(records) for k in range(1, max_attempts + 1)])


def success_against_attempts(path: Path, folder_runs: list[dict], egg_runs: list[dict]) -> Path:
    figure, axis = plt.subplots(figsize=(6.0, 3.6))
    for records, step, label, limit in ((folder_runs, None, "file into folder: insertions", 6),
                                        (egg_runs, "scoop", "serve the egg: scoops", 15)):
        share = cumulative_success(records, step, limit)
        axis.step(np.arange(1, limit + 1), 100 * share, where="post", marker="o", label=label)
    axis.set_xlabel("attempts of the operation (motions)")
    axis.set_ylabel("trials succeeded within them [%]")
    axis.set_ylim(0, 102)
    axis.grid(alpha=0.3)
    axis.legend(loc="lower right")
    axis.set_title("Success against attempts (ground truth)")
    return _save(figure, path)


def theta_over_attempts(path: Path, folder_runs: list[dict], folders: list[int], windows: dict[int, list[int]]) -> Path:
    """Alg. 2's bend Θ per attempt for one trial of each folder, each point labelled with the
    state the camera saw; the folder's s-window from Table I is the shaded band."""
    figure, axes = plt.subplots(1, len(folders), figsize=(2.1 * len(folders), 3.2), sharey=True)
    for axis, folder in zip(np.atleast_1d(axes), folders):
        run = next(r for r in folder_runs if r["folder"] == folder)
        log = run["attempt_log"]
        thetas = [a["theta"][0] for a in log]
        axis.plot(range(1, len(log) + 1), thetas, "-o", color="tab:red")
        for index, attempt in enumerate(log, start=1):
            axis.annotate(FOLDER_STATE.get(attempt["relation"], "?"), (index, attempt["theta"][0]),
                          textcoords="offset points", xytext=(6, -4))
        window = windows.get(folder)
        if window:
            axis.axhspan(min(window) - 0.5, max(window) + 0.5, color="tab:green", alpha=0.2)
        axis.set_title(f"folder {folder + 1}")
        axis.set_xlabel("attempt")
        axis.set_xlim(0.5, max(len(log), 2) + 0.7)
        axis.grid(alpha=0.3)
    np.atleast_1d(axes)[0].set_ylabel("bend Θ [deg]")
    return _save(figure, path)


def scoop_aim_over_attempts(path: Path, egg_runs: list[dict], count: int = 5) -> Path:
    """Alg. 1's scoop aim Θ = (standoff, lateral) per scoop for the successful runs that needed
    the most scoops; each point labelled with the state the camera saw."""
    def scoops(run):
        return [a for a in run["attempt_log"] if a["step"] == "scoop"]
    runs = sorted((r for r in egg_runs if r["success"]), key=lambda r: -len(scoops(r)))[:count]
    figure, axes = plt.subplots(1, 2, figsize=(9.0, 3.4), sharex=True)
    short = {"one_way_down": "d", "one_way_up": "u", "mutual": "m", "independent": "i"}
    for run in runs:
        log = scoops(run)
        attempts = range(1, len(log) + 1)
        for axis, component in zip(axes, (0, 1)):
            values = [1e3 * a["theta"][component] for a in log]
            line, = axis.plot(attempts, values, "-o", label=f"seed {run['seed']}")
            if component == 0:
                for index, attempt in enumerate(log, start=1):
                    axis.annotate(short.get(attempt["relation"], "?"), (index, 1e3 * attempt["theta"][0]),
                                  textcoords="offset points", xytext=(5, -3), color=line.get_color(), fontsize=8)
    axes[0].set_ylabel("standoff Θ₁ [mm] (negative: push beyond)")
    axes[1].set_ylabel("lateral Θ₂ [mm]")
    for axis in axes:
        axis.set_xlabel("scoop")
        axis.grid(alpha=0.3)
    axes[1].legend(fontsize=8)
    figure.suptitle("Scoop aim over attempts (serve the egg, with recovery)")
    return _save(figure, path)


def confusion_matrix(checks: list[tuple[str, str | None]]) -> np.ndarray:
    """Counts [true relation, S] over the checks that have a true relation, in RELATIONS order."""
    matrix = np.zeros((len(RELATIONS), len(RELATIONS)), int)
    for seen, truth in checks:
        if truth is not None and seen in RELATIONS and truth in RELATIONS:
            matrix[RELATIONS.index(truth), RELATIONS.index(seen)] += 1
    return matrix


def confusion(path: Path, checks: list[tuple[str, str | None]], title: str) -> Path:
    matrix = confusion_matrix(checks)
    figure, axis = plt.subplots(figsize=(4.6, 4.0))
    axis.imshow(matrix, cmap="Blues")
    for (row, col), count in np.ndenumerate(matrix):
        axis.text(col, row, str(count), ha="center", va="center",
                  color="white" if count > matrix.max() / 2 else "black")
    labels = [name.replace("_", " ") for name in RELATIONS]
    axis.set_xticks(range(len(RELATIONS)), labels, rotation=30, ha="right")
    axis.set_yticks(range(len(RELATIONS)), labels)
    axis.set_xlabel("S, the camera's estimate")
    axis.set_ylabel("segmentation (ground truth)")
    axis.set_title(title)
    return _save(figure, path)
