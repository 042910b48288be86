"""``cshero run [SCENARIO] [--learner NAME ...] [--seed N] [--json PATH] ...``.

Runs a scenario and prints its report. With ``--json PATH`` the result document is written
to PATH; with ``--json -`` it goes to stdout and the report to stderr. A robot scenario
without ``--json`` still writes its document to ``runs/<scenario>-<seed>.json``, next to the
``.jsonl`` stream of finished runs.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
from pathlib import Path

from cslearn.errors import UnknownNameError
from cslearn.learners import LEARNERS
from hero_sim.defaults import DEFAULT_RUNS_DIR, DEFAULT_SCENARIO, MAX_SEED
from hero_sim.errors import CSHeroError, OutputError
from hero_sim.reports.tables import print_human
from hero_sim.results import write_json
from hero_sim.scenarios import RunOptions, load_scenario, run_scenario
from hero_sim.sweep import SweepOptions, jsonl_path_for
from hero_sim.sweep.specs import default_recording_path
from hero_sim.sweep.stream import check_replaceable

from .outputs import STDOUT, check_writable, human_stream, is_stream, lock_outputs, lock_path


def sweep_options(args: argparse.Namespace) -> SweepOptions:
    """The sweep and recording flags as a checked :class:`SweepOptions`."""
    return SweepOptions(
        record=not args.no_rrd,
        rrd=args.rrd,
        record_first=args.record_first,
        executor=args.executor,
        workers=args.workers,
        address=args.address,
        resume=args.resume,
        quiet=args.quiet,
    )


def planned_runs(scenario, learners) -> int:
    """How many runs a scenario's sweep has (1 for a scenario that is not a sweep)."""
    if scenario.kind == "robot":  # the runs, and before them one physics job per object
        n = len(scenario.start_distances) * len(scenario.start_orientations)
        objects = len(dict.fromkeys(scenario.training + scenario.test))
        return max(len(learners) * scenario.orders * n, objects)
    if getattr(scenario, "is_grid", False):
        return len(scenario.irrelevant) * len(scenario.cost_conditions)
    if scenario.kind == "benchmark":
        return scenario.planned_runs(learners)
    return 1


def capped_workers(
    args: argparse.Namespace, runs: int, cores: int | None = None
) -> tuple[int | None, str | None]:
    """``--workers`` capped at the number of runs and (for the local pool) of cores, and the
    note that says so (None when nothing was capped)."""
    if args.workers is None or args.executor == "serial":
        return args.workers, None
    cores = cores or os.cpu_count() or 1
    limits = [(runs, f"{runs} run{'s' if runs != 1 else ''}")]
    if args.executor == "process":
        limits.append((cores, f"{cores} core{'s' if cores != 1 else ''}"))
    limit, why = min(limits)
    if args.workers <= limit:
        return args.workers, None
    return limit, f"cshero: note: --workers {args.workers} capped at {limit} ({why})"


def check_flags(args: argparse.Namespace, scenario) -> None:
    """Refuse flags out of range, or flags that the scenario's kind would silently ignore."""
    if args.seed is not None and not 0 <= args.seed <= MAX_SEED:
        raise CSHeroError(f"--seed must be an integer from 0 to {MAX_SEED}, not {args.seed}")
    if args.workers is not None and args.workers < 1:
        raise CSHeroError(f"--workers must be at least 1, not {args.workers}")
    for name in args.learner or ():
        if name not in LEARNERS:
            raise UnknownNameError("learner", name, LEARNERS, where="--learner")
    if scenario.kind != "robot":
        for flag, value in (
            ("--library", args.library),
            ("--save-library", args.save_library),
            ("--no-noise", args.no_noise),
        ):
            if value:
                raise CSHeroError(
                    f"{flag} is for robot scenarios; {scenario.name} is a {scenario.kind} scenario"
                )
    if args.library is not None:
        lib = Path(args.library)
        if not lib.is_file():
            what = "is a directory" if lib.is_dir() else "no such file"
            raise CSHeroError(f"--library {args.library}: {what}; give an example-library file")


def check_distinct(paths) -> None:
    """Refuse two outputs (or an output and the ``--library`` input) on one file."""
    seen: dict[Path, str] = {}
    for path, flag in paths:
        if path is None or path == STDOUT:
            continue
        key = Path(path).resolve()
        if key in seen:
            raise OutputError(f"{flag} {path} is the same file as {seen[key]}; give another path")
        seen[key] = flag


def document_target(args: argparse.Namespace, scenario, seed: int) -> str | None:
    """Where the result document goes: ``--json``, else (robot) ``runs/NAME-SEED.json``."""
    if args.json is not None:
        return args.json
    return (
        str(DEFAULT_RUNS_DIR / f"{scenario.name}-{seed}.json") if scenario.kind == "robot" else None
    )


def run_options(args: argparse.Namespace, scenario) -> tuple[RunOptions, str | None]:
    """The options of ``args`` and the document's target, every output path checked."""
    check_flags(args, scenario)
    sweep = sweep_options(args)
    learners = tuple(args.learner) if args.learner else scenario.learners
    workers, note = capped_workers(args, planned_runs(scenario, dict.fromkeys(learners)))
    if workers != args.workers:
        sweep = dataclasses.replace(sweep, workers=workers)
    seed = scenario.seed if args.seed is None else args.seed
    target = document_target(args, scenario, seed)
    stream_base = (  # a document to stdout or a device streams its runs in runs/
        target
        if target is not None and not is_stream(target)
        else str(DEFAULT_RUNS_DIR / f"{scenario.name}-{seed}.json")
    )
    stream = None
    if scenario.kind in ("robot", "benchmark") or (
        getattr(scenario, "is_grid", False) and sweep.workers != 1
    ):
        stream = str(jsonl_path_for(stream_base))
    if stream is not None and not args.resume:
        check_replaceable(Path(stream))  # a fresh sweep replaces only a stream of its own
    if args.resume and stream is None:
        raise CSHeroError(
            f"--resume continues a sweep from its .jsonl; {scenario.name} streams none "
            "(only robot scenarios and synthetic grids run with more than one worker do)"
        )
    rrd = args.rrd
    if rrd is None and sweep.record and sweep.record_first != 0:
        rrd = str(default_recording_path(scenario.name, seed))
    if is_stream(stream):
        raise OutputError(
            f"the .jsonl stream {stream} is not a regular file (a FIFO or a device); "
            "pick another --json path"
        )
    for path, flag in (
        (target, "--json"),
        (stream, "--json"),
        (args.save_library, "--save-library"),
        (rrd, "--rrd"),
    ):
        check_writable(path, flag)
    for path, flag in ((args.save_library, "--save-library"), (rrd, "--rrd")):
        if is_stream(path):
            raise OutputError(
                f"{flag} {path}: must be a file (it is written beside itself and renamed "
                "when finished); give a file name"
            )
    outputs = [(target, "--json"), (stream, "the .jsonl stream")]
    outputs += [(args.save_library, "--save-library"), (rrd, "--rrd")]
    outputs += [(None if rrd is None else f"{rrd}.partial", "the recording's .partial file")]
    locks = {str(lock_path(p)) for p in (target, rrd) if p is not None and not is_stream(p)}
    outputs += [(lock, "a lock file") for lock in sorted(locks)]
    check_distinct(outputs + [(args.library, "--library")])
    if note:  # every flag is valid by now: the note is not followed by an error
        print(note, file=sys.stderr)
    options = RunOptions(
        learners=tuple(args.learner) if args.learner else None,
        seed=args.seed,
        noise=False if args.no_noise else None,
        library_in=args.library,
        library_out=args.save_library,
        stream=stream,
        sweep=sweep,
    )
    return options, target


def main(args: argparse.Namespace) -> int:
    scenario = load_scenario(DEFAULT_SCENARIO if args.scenario is None else args.scenario)
    options, target = run_options(args, scenario)
    paths: list[str | Path | None] = [target, options.stream, options.library_out]
    paths.append(options.sweep.rrd)
    if options.sweep.record and options.sweep.rrd is None and options.sweep.record_first != 0:
        seed = scenario.seed if args.seed is None else args.seed
        paths.append(default_recording_path(scenario.name, seed))
    with lock_outputs(paths):
        try:
            result = run_scenario(scenario, options)
        except KeyboardInterrupt:
            if options.stream is None:
                raise
            raise KeyboardInterrupt(
                f"the finished runs are kept in {options.stream}; continue with --resume"
            ) from None
        if target is not None:
            write_json(result.document, target)
    human = human_stream(args.json)
    text = result.text
    if target is not None and target != STDOUT:
        where = f" (finished runs: {options.stream})" if options.stream and not args.json else ""
        text += f"\nresult document written to {target}{where}"
    print_human(text, human)
    return 0
