"""``cshero run [SCENARIO] [--learner NAME ...] [--seed N] [--json PATH]``.

Runs a scenario and prints its tables. With ``--json PATH`` the result document is written
to PATH; with ``--json -`` it goes to stdout and the tables go to stderr. MuJoCo is only
imported by the robot kind's runner, never here.
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib
import sys

from cslearn.errors import UnknownNameError

# The scenario `cshero run` runs when none is named (the lead switches it to "quickstart").
DEFAULT_SCENARIO = "quickstart"

# kind -> "module:function". The function takes (scenario, learners, seed) and returns
# (result document, human-readable text).
KIND_RUNNERS = {
    "simple": "hero_sim.commands.run:_run_simple",
    "synthetic": "hero_sim.commands.run:_run_synthetic",
    "robot": "hero_sim.experiments.runner:run_for_cli",
}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", nargs="?", default=None, metavar="SCENARIO",
                        help=f"scenario name (scenarios/NAME.toml) or path; default {DEFAULT_SCENARIO}")
    parser.add_argument("--learner", action="append", default=None, metavar="NAME",
                        help="run only this learner (repeatable): cs-id3, id3, cs-ibl, ibl")
    parser.add_argument("--seed", type=int, default=None, help="override the scenario's seed")
    parser.add_argument("--json", default=None, metavar="PATH",
                        help="write the result document to PATH ('-': stdout, tables to stderr)")
    parser.add_argument("--no-noise", action="store_true",
                        help="robot scenarios: switch the sonar noise off")
    parser.add_argument("--library", metavar="PATH", default=None,
                        help="robot scenarios: every run starts from this example library")
    parser.add_argument("--save-library", metavar="PATH", default=None,
                        help="robot scenarios: save the first run's final example library")
    from hero_sim.experiments.sweep import add_sweep_arguments

    add_sweep_arguments(parser)


def main(args: argparse.Namespace) -> int:
    from cslearn.learners import LEARNERS
    from hero_sim.experiments import results as res
    from hero_sim.experiments.scenario import load_scenario

    scenario = load_scenario(args.scenario or DEFAULT_SCENARIO)
    learners = tuple(scenario.learners)
    if args.learner:
        for name in args.learner:
            if name not in LEARNERS:
                raise UnknownNameError("learner", name, LEARNERS, where="--learner")
        learners = tuple(dict.fromkeys(args.learner))
    seed = scenario.seed if args.seed is None else args.seed
    if seed < 0:
        raise UnknownNameError("seed", str(seed), ["an integer >= 0"], where="--seed")
    scenario = dataclasses.replace(scenario, seed=seed)
    module_name, func_name = KIND_RUNNERS[scenario.kind].split(":")
    runner = getattr(importlib.import_module(module_name), func_name)
    doc, text = runner(scenario, learners, seed, args)
    human = sys.stderr if args.json == "-" else sys.stdout
    res.print_human(text, human)
    if args.json:
        res.write_json(doc, args.json)
        if args.json != "-":
            print(f"result document written to {args.json}", file=human)
    return 0


def _record_table_runs(scenario, seed, results, args) -> list[str]:
    """Recordings of table-driven runs under the --rrd/--no-rrd/--record-first policy."""
    if args is None:
        return []
    from hero_sim.experiments.sweep import sweep_options
    from hero_sim.experiments.table_recording import record_run

    keys = list(results)
    paths = sweep_options(args).recording_paths(keys, scenario.name, seed)
    written = []
    for i, (key, path) in enumerate(zip(keys, paths)):
        if path is not None:
            written.append(str(record_run(path, scenario.name, seed, results[key], run_index=i)))
    return written


def _recorded_note(paths) -> str:
    return "".join(f"\nrecording: {p} (replay it with: rerun {p})" for p in paths)


def _run_simple(scenario, learners, seed, args=None):
    from hero_sim.experiments import results as res
    from hero_sim.experiments.table_runs import run_simple

    doc, runs = run_simple(scenario, learners, seed)
    recordings = _record_table_runs(scenario, seed, runs, args)
    if recordings:
        doc["recordings"] = recordings
    parts = [f"{scenario.name}: {scenario.description}".rstrip(": "), ""]
    for name in learners:
        parts.append(res.format_trace(name, doc["learners"][name], runs[name].prefix))
        parts.append("")
    parts.append("Prior to convergence (window "
                 f"{scenario.window} objects without error or description change):")
    parts.append(res.format_learners(doc["learners"]))
    return doc, "\n".join(parts) + _recorded_note(doc.get("recordings", []))


def _run_synthetic(scenario, learners, seed, args=None):
    from hero_sim.experiments import results as res
    from hero_sim.experiments.table_runs import run_synthetic, stderr_progress

    from hero_sim.experiments.table_runs import first_grid_runs

    first: dict = {}  # run key -> RunResult, in run order (the recording policy picks)

    def keep(key, result):
        first.setdefault(key, result)

    executor, jsonl, resume, quiet = None, None, False, False
    if args is not None and scenario.is_grid:
        from pathlib import Path

        from hero_sim.experiments.sweep import jsonl_path_for, sweep_options

        opts = sweep_options(args)
        quiet, resume = opts.quiet, opts.resume
        if (opts.workers or 0) != 1:
            executor = opts.make_executor()
            target = args.json if args.json and args.json != "-" else f"runs/{scenario.name}-{seed}.json"
            jsonl = jsonl_path_for(target)
            Path(jsonl).parent.mkdir(parents=True, exist_ok=True)
    progress = None if executor is not None or quiet else stderr_progress()
    doc, seconds = run_synthetic(scenario, learners, seed, progress, on_run=keep,
                                 executor=executor, jsonl_path=jsonl, resume=resume,
                                 show_progress=not quiet)
    if executor is not None and args is not None and not args.no_rrd:
        first = first_grid_runs(scenario, learners, seed)  # the pool kept no records
    recordings = _record_table_runs(scenario, seed, first, args)
    if recordings:
        doc["recordings"] = recordings
    if progress:
        sys.stderr.write("\n")
    parts = [f"{scenario.name}: {scenario.description}".rstrip(": "),
             f"concept {scenario.concept}; {scenario.runs} runs per cell; means over runs; "
             f"window {scenario.window}, max {scenario.max_objects} objects", ""]
    if "cells" in doc:
        parts.append(res.format_cells(doc["cells"]))
        parts.append("")
        for s in doc.get("statements", []):
            parts.append(f"[{'holds' if s['holds'] else 'FAILS'}] {s['statement']}: {s['detail']}")
    else:
        parts.append(res.format_learners(doc["learners"], doc.get("optimal_cost")))
    parts.append(f"wall time {seconds:.1f} s")
    return doc, "\n".join(parts) + _recorded_note(doc.get("recordings", []))
