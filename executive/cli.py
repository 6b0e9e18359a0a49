"""The command line: ``executive run | validate | inspect | view | export | ops | skills | bench | report``
(also ``python -m executive``).

Exit codes: 0 the tree succeeded (or the files are valid), 1 the tree failed (bench: a trial
crashed), 2 bad input — printed as ``PATH:LINE:COL: message``, never as a traceback; a run
stopped by SIGINT or SIGTERM ends its log with an ``interrupted`` outcome and exits 130 or 143
(a bench the same, after summarising its finished trials); 141 when the reader of the output
closed the pipe.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path

from executive.backends import BACKENDS
from executive.errors import TaskFileError

EXIT_SUCCESS, EXIT_FAILURE, EXIT_BAD_INPUT = 0, 1, 2
EXIT_BROKEN_PIPE = 128 + signal.SIGPIPE  # 141, as for a program the closed pipe's signal ended


@contextmanager
def _quiet_native_output():
    """PyBullet's C code prints to the process's stdout and stderr (its build time on import,
    notes while running); keep both for our own lines."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    with open(os.devnull, "w") as devnull:
        os.dup2(devnull.fileno(), 1)
        os.dup2(devnull.fileno(), 2)
        try:
            yield
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            for descriptor, copy in zip((1, 2), saved):
                os.dup2(copy, descriptor)
                os.close(copy)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="executive", description="Behaviour-tree executive for "
                                     "manipulation whose contact matters, checked by the camera.")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    run = commands.add_parser("run", help="run a task in simulation")
    run.add_argument("task", type=Path, metavar="TASK.yaml")
    run.add_argument("--seed", type=int, default=0, help="picks the scene's parameters (default 0)")
    run.add_argument("--gui", action="store_true", help="open the PyBullet window")
    run.add_argument("--out", type=Path, default=None, help="output folder (default runs/<task>-seed<N>)")
    _loop_arguments(run)
    run.add_argument("--world", default="pybullet", metavar="NAME",
                     help="the world backend (contact_executive.worlds entry points; default pybullet)")
    run.add_argument("--perception", choices=("tracked", "oracle"), default=None,
                     help="regions tracked from frames, or rendered alone (default: the task's, else tracked)")
    validate = commands.add_parser("validate", help="check task files without running them")
    validate.add_argument("tasks", type=Path, nargs="+", metavar="TASK.yaml")
    inspect = commands.add_parser("inspect", help="show a run's tree at a tick and its attempts")
    inspect.add_argument("log", type=Path, metavar="LOG")
    inspect.add_argument("--tick", type=int, default=None, help="the tick to draw (default: the last)")
    view = commands.add_parser("view", help="write a run as one self-contained HTML page")
    view.add_argument("log", type=Path, metavar="LOG")
    view.add_argument("-o", "--output", type=Path, default=None, metavar="PAGE.html",
                      help="where to write it (default: view.html beside the log)")
    export = commands.add_parser("export", help="a run as a Groot2 .btlog, or a tree as BehaviorTree.CPP 4 XML")
    export.add_argument("source", type=Path, metavar="LOG|TASK.yaml",
                        help="a run's log (btlog or xml), or a task file (xml)")
    export.add_argument("--format", choices=("btlog", "xml"), required=True)
    export.add_argument("-o", "--output", type=Path, default=None, metavar="FILE",
                        help="where to write it (default: btlog beside the log as tree.btlog; xml to stdout)")
    commands.add_parser("ops", help="list the eight operation templates")
    skills = commands.add_parser("skills", help="the skill library, or a scene's skills with their contracts")
    skills.add_argument("scene", nargs="?", default=None,
                        help="a shipped scene's name or a scene file (default: the library)")
    bench = commands.add_parser("bench", help="many seeded trials: success rates, attempts, agreement")
    bench.add_argument("task", type=Path, metavar="TASK.yaml")
    bench.add_argument("--trials", type=int, required=True)
    bench.add_argument("--seed", type=int, default=0, help="first seed; trials use seed, seed+1, ...")
    bench.add_argument("--workers", type=int, default=1, help="worker processes, each its own simulator")
    _loop_arguments(bench)
    bench.add_argument("--out", type=Path, default=None, help="output folder (default runs/bench-<task>)")
    bench.add_argument("--perception", choices=("tracked", "oracle"), default=None,
                       help="regions tracked from frames, or rendered alone (default: the task's, else tracked)")
    bench.add_argument("--keep-logs", action="store_true",
                       help="keep every trial's log and check pictures (for executive report's links)")
    bench.add_argument("--json", action="store_true", help="end with one JSON line of the summary")
    bench.add_argument("--backend", choices=BACKENDS, default=BACKENDS[0],
                       help="where trials run: local worker processes, or Ray (pip install "
                            "'contact-executive[ray]')")
    bench.add_argument("--address", default=None, metavar="HOST:PORT",
                       help="with --backend ray: a running Ray cluster (default: start a local Ray)")
    report = commands.add_parser("report", help="one HTML page over a bench's folder")
    report.add_argument("bench_dir", type=Path, metavar="BENCH_DIR", help="the folder bench --out wrote")
    report.add_argument("-o", "--output", type=Path, default=None, metavar="PAGE.html",
                        help="where to write it (default: report.html in BENCH_DIR)")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if getattr(args, "gui", False) and sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
        print(f"{args.task}:1:1: --gui opens a window and there is no display (DISPLAY is not set); "
              f"run without --gui, or under xvfb-run", file=sys.stderr)
        return EXIT_BAD_INPUT
    try:
        if _needs_the_simulator(args):
            try:
                from executive.worlds import load_world
                with _quiet_native_output():
                    load_world(getattr(args, "world", "pybullet")).ready()  # PyBullet prints as it loads
            except ImportError as error:
                print(f"executive {args.command}: the simulator cannot be loaded ({error}); "
                      f"reinstall with pip install contact-executive", file=sys.stderr)
                return EXIT_BAD_INPUT
        from executive.log import LogError
        try:
            return _COMMANDS[args.command](args)
        except (TaskFileError, LogError) as error:
            print(error, file=sys.stderr)
            return EXIT_BAD_INPUT
    except BrokenPipeError:
        # the reader went away (``executive inspect LOG | head``): nothing left to say to it
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_BROKEN_PIPE
    except OSError as error:  # e.g. an output folder that cannot be written
        where = error.filename or getattr(args, "out", None) or "."
        print(f"{where}:1:1: {error.strerror or error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt as stop:  # outside a run or a bench's trials, which end their own way
        return 128 + int(getattr(stop, "signum", None) or signal.SIGINT)


def _needs_the_simulator(args: argparse.Namespace) -> bool:
    """Whether the command runs a world (and so loads its simulator); reading tasks and scenes
    (validate, ops, skills, export of a task), a run's log or a bench's report does not."""
    return args.command in ("run", "bench")


def _ops(args: argparse.Namespace) -> int:
    from executive.templates import load_op_templates
    for template in sorted(load_op_templates().values(), key=lambda t: t.number):
        a, b = template.check.pair
        seen = f"{a} {template.check.expect.value} {b}" if template.check.expect else f"{b} moves with {a}"
        print(f"Op.{template.number} {template.name:9s} {template.algorithm}  {template.change:40s} "
              f"check: {seen} ({template.check.goal})")
    return EXIT_SUCCESS


def _skills(args: argparse.Namespace) -> int:
    """The library's skills and their parameters; with a scene (a shipped name or a scene file),
    that scene's skills: what each moves, the Θ it takes and its bounds, what it needs in hand,
    what it recovers."""
    from executive.loader import read_scene
    from skills.library import all_skills
    if args.scene is None:
        for entry in all_skills().values():
            theta = entry.theta.describe() if entry.theta else "takes no Θ"
            params = ", ".join(param.name if param.default is None else f"{param.name}={param.default}"
                               for param in entry.params)
            print(f"{entry.name}: {entry.summary} ({theta}; params: {params})")
        return EXIT_SUCCESS
    scene = read_scene(args.scene)
    held = ", ".join(scene.held_at_start) or "nothing"
    print(f"{scene.name} ({scene.path}; hands hold {held} at t = 0):")
    for contract in scene.contracts.values():
        print(f"  {contract.describe()}")
    return EXIT_SUCCESS


def _validate(args: argparse.Namespace) -> int:
    """Every file given, every error in each (up to 20 a file); exit 2 if any file has one."""
    from executive.loader import describe_file
    from executive.templates import load_op_templates
    templates = load_op_templates()
    failed = 0
    for path in args.tasks:
        try:
            description = describe_file(path, templates)
        except TaskFileError as error:
            print(error, file=sys.stderr)
            failed += 1
            continue
        print(f"{path}: ok ({description})")
    if failed and len(args.tasks) > 1:
        print(f"{failed} of {len(args.tasks)} files have errors", file=sys.stderr)
    return EXIT_BAD_INPUT if failed else EXIT_SUCCESS


def _inspect(args: argparse.Namespace) -> int:
    from executive.inspection import render
    print(render(args.log, args.tick))
    return EXIT_SUCCESS


def _view(args: argparse.Namespace) -> int:
    from executive.view import write_page
    print(f"page: {write_page(args.log, args.output)}")
    return EXIT_SUCCESS


def _export(args: argparse.Namespace) -> int:
    from executive.btlog import tree_xml, write_btlog
    from executive.timeline import load_timeline
    if args.source.suffix in (".yaml", ".yml"):
        if args.format != "xml":
            print(f"{args.source}:1:1: a task file exports as --format xml; a run's log as btlog or xml",
                  file=sys.stderr)
            return EXIT_BAD_INPUT
        from executive.builder import task_structure
        from executive.loader import load_task
        task = load_task(args.source)
        text = tree_xml(task_structure(task), task.name)
    else:
        timeline = load_timeline(args.source)
        if args.format == "btlog":
            out = args.output or args.source.parent / "tree.btlog"
            print(f"btlog: {write_btlog(timeline, out)} ({len(timeline.nodes)} nodes; Groot2's free "
                  f"edition replays trees of up to 20)")
            return EXIT_SUCCESS
        text = tree_xml(timeline.nodes, timeline.header["task"])
    if args.output is None:
        print(text)
    else:
        args.output.write_text(text + "\n", encoding="utf-8")
        print(f"xml: {args.output}")
    return EXIT_SUCCESS


def _report(args: argparse.Namespace) -> int:
    from executive.report import write_report
    print(f"page: {write_report(args.bench_dir, args.output)}")
    return EXIT_SUCCESS


def _loop_arguments(command: argparse.ArgumentParser) -> None:
    loop = command.add_mutually_exclusive_group()
    loop.add_argument("--no-recovery", action="store_true",
                      help="one attempt per operation, each checked: a miss ends the run")
    loop.add_argument("--open-loop", action="store_true",
                      help="every operation once, the checks logged but not acted on (the paper's baseline); "
                           "the outcome is 'unverified', never success")


def _raise_stop(signum: int, _frame) -> None:
    from executive.runner import StopSignal
    raise StopSignal(signum)


def _run(args: argparse.Namespace) -> int:
    """Exit 0 success, 1 failure, 128 + the signal's number when interrupted (130 SIGINT, 143 SIGTERM)."""
    from executive.loader import load_task
    from executive.runner import RunOptions, run_task
    from skills.world import WorldBuildError
    signal.signal(signal.SIGTERM, _raise_stop)
    task = load_task(args.task, world=args.world)
    if args.perception:
        task = replace(task, perception=args.perception)
    out = args.out or Path("runs") / f"{task.name}-seed{args.seed}"
    try:
        with _quiet_native_output():
            result = run_task(task, RunOptions(seed=args.seed, out_dir=out, gui=args.gui,
                                               recovery=not args.no_recovery, open_loop=args.open_loop,
                                               world=args.world))
    except WorldBuildError as error:
        scene = task.scene_spec.path if task.scene_spec is not None else task.scene
        where = f"{scene}:{error.declared_at[0]}:{error.declared_at[1]}" if error.declared_at else f"{scene}"
        print(f"{where}: cannot be built for seed {args.seed}: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    attempts = {record["step"]: record["attempt"] for record in result.attempts}
    print(f"{task.name}: tree {result.status} after {result.ticks} ticks, "
          f"{result.time_s:.1f} s simulated ({result.reason})")
    print(f"  attempts per step: {attempts}")
    print(f"  ground truth (evaluation only): {result.ground_truth}")
    print(f"  log: {result.log_path}")
    if result.frames_dir is not None:
        print(f"  frames of every check: {result.frames_dir}/")
    print(f"  see it: executive inspect {result.log_path}")
    if result.status == "interrupted":
        return 128 + int(result.signum or signal.SIGINT)
    return EXIT_SUCCESS if result.status == "success" else EXIT_FAILURE


def _bench(args: argparse.Namespace) -> int:
    """Exit 0 every trial ran (whatever its outcome), 1 a trial crashed, 2 bad input,
    130 / 143 interrupted (the finished trials summarised)."""
    from executive.backends import BackendError
    from executive.bench import BenchOptions, run_bench, table
    if args.trials < 1 or args.workers < 1:
        print(f"{args.task}:1:1: --trials and --workers must be at least 1", file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.address and args.backend != "ray":
        print(f"{args.task}:1:1: --address is for --backend ray", file=sys.stderr)
        return EXIT_BAD_INPUT
    signal.signal(signal.SIGTERM, _raise_stop)
    mode = "open-loop" if args.open_loop else "no-recovery" if args.no_recovery else "recovery"
    out = args.out or Path("runs") / f"bench-{args.task.stem}-{mode}"
    options = BenchOptions(trials=args.trials, seed=args.seed, workers=args.workers, recovery=not args.no_recovery,
                           open_loop=args.open_loop,
                           out_dir=out, perception=args.perception, keep_logs=args.keep_logs,
                           backend=args.backend, address=args.address)
    try:
        summary = run_bench(args.task, options)
    except BackendError as error:
        print(f"bench: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    print(table(summary))
    if summary["interrupted"]:
        print(f"interrupted by {signal.Signals(summary['interrupted']).name}: "
              f"{summary['finished']} of {summary['requested']} trials finished, summarised above")
    print(f"trials: {out / 'trials.jsonl'}")
    print(f"see it: executive report {out}")
    if args.json:
        print(json.dumps(summary))
    if summary["interrupted"]:
        return 128 + summary["interrupted"]
    return EXIT_FAILURE if summary["crashes"] else EXIT_SUCCESS


_COMMANDS = {"ops": _ops, "skills": _skills, "validate": _validate, "inspect": _inspect, "view": _view,
             "export": _export, "run": _run, "bench": _bench, "report": _report}


if __name__ == "__main__":
    raise SystemExit(main())
