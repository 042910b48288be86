"""The ``cshero`` command line's arguments, without the commands: parsing ``--help`` or a
wrong flag loads argparse and nothing else (no numpy, scipy, MuJoCo, trimesh or Rerun).
The commands' own modules (:mod:`.run`, :mod:`.sense`, ...) are imported after parsing.

Flags whose values can be checked without the library (a seed's range, a positive count)
are checked here, by their ``type``, so their errors are as quick as argparse's own.
"""

from __future__ import annotations

import argparse
import math

from hero_sim.defaults import DEFAULT_RECORD_FIRST, DEFAULT_SCENARIO, EXECUTORS, MAX_SEED

#: Where ``cshero plot`` writes its figures by default.
DEFAULT_PLOT_DIR = "plots"


def seed(text: str) -> int:
    """A seed: an integer from 0 to :data:`~hero_sim.defaults.MAX_SEED`."""
    value = _integer(text)
    if not 0 <= value <= MAX_SEED:
        raise argparse.ArgumentTypeError(f"must be an integer from 0 to {MAX_SEED}, not {text}")
    return value


def positive(text: str) -> int:
    """An integer of at least 1 (a worker count)."""
    value = _integer(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, not {text}")
    return value


def count(text: str) -> int:
    """An integer of at least 0 (trials)."""
    value = _integer(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be at least 0, not {text}")
    return value


def record_count(text: str) -> int:
    """How many runs to record: an integer of at least -1 (-1: all)."""
    value = _integer(text)
    if value < -1:
        raise argparse.ArgumentTypeError(f"must be -1 (all) or more, not {text}")
    return value


def finite(text: str) -> float:
    """A finite number."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, not {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number, not {text}")
    return value


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer, not {text!r}") from None


def add_run_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "scenario",
        nargs="?",
        default=None,
        metavar="SCENARIO",
        help=f"bundled scenario name or path to a .toml file; default {DEFAULT_SCENARIO}",
    )
    parser.add_argument(
        "--learner",
        action="append",
        default=None,
        metavar="NAME",
        help="run only this learner (repeatable): cs-id3, id3, cs-ibl, ibl",
    )
    parser.add_argument("--seed", type=seed, default=None, help="override the scenario's seed")
    parser.add_argument(
        "--json",
        default=None,
        metavar="PATH",
        help="write the result document to PATH ('-': stdout, tables to stderr)",
    )
    parser.add_argument(
        "--no-noise", action="store_true", help="robot scenarios: switch the sonar noise off"
    )
    parser.add_argument(
        "--library",
        metavar="PATH",
        default=None,
        help="robot scenarios: every run starts from this example library",
    )
    parser.add_argument(
        "--save-library",
        metavar="PATH",
        default=None,
        help="robot scenarios: save the first run's final example library",
    )
    rec = parser.add_argument_group("recording")
    rec.add_argument("--no-rrd", action="store_true", help="write no Rerun recording")
    rec.add_argument(
        "--rrd",
        default=None,
        metavar="PATH",
        help="recording path (default runs/<scenario>-<seed>.rrd; with several "
        "recorded runs each gets its run key as a suffix)",
    )
    rec.add_argument(
        "--record-first",
        type=record_count,
        default=DEFAULT_RECORD_FIRST,
        metavar="N",
        help=f"record only the first N runs of a sweep (default {DEFAULT_RECORD_FIRST}; -1: all)",
    )
    sweeps = parser.add_argument_group("sweeps")
    sweeps.add_argument(
        "--workers",
        type=positive,
        default=None,
        metavar="N",
        help="parallel runs (default: the number of cores; 1: in-process)",
    )
    sweeps.add_argument(
        "--executor",
        choices=EXECUTORS,
        default="process",
        help="where runs go: a local process pool (default), Ray, or serial",
    )
    sweeps.add_argument(
        "--address",
        default=None,
        metavar="ADDR",
        help="Ray cluster address for --executor ray (default: a local "
        "instance; e.g. auto, host:6379, ray://host:10001)",
    )
    sweeps.add_argument(
        "--resume",
        action="store_true",
        help="continue an interrupted sweep from its .jsonl, skipping finished runs",
    )
    sweeps.add_argument("--quiet", action="store_true", help="no progress bar")


def add_sense_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "object", metavar="OBJECT", help="catalog slug, or an [[objects]] name with --scenario"
    )
    parser.add_argument(
        "--position",
        action="append",
        metavar="D,THETA",
        default=None,
        help="sensing position: distance in inches (6, 16, 24) and orientation in degrees "
        "(0, 90, 180, 270); repeatable (default: all 12)",
    )
    parser.add_argument(
        "--no-noise", action="store_true", help="ideal sonar, arm and camera (no noise)"
    )
    parser.add_argument(
        "--seed",
        type=seed,
        default=0,
        help="seed of the sonar and camera noise (an integer >= 0; default 0)",
    )
    parser.add_argument(
        "--yaw",
        type=finite,
        default=None,
        metavar="DEG",
        help="turn the object by DEG degrees about the vertical before sensing "
        "(default: the scenario's placement_yaw -- its first yaw for a list, a yaw drawn "
        'from --seed for "random" -- else 0)',
    )
    parser.add_argument(
        "--scenario", metavar="PATH", help="scenario file whose [[objects]] define OBJECT"
    )
    parser.add_argument(
        "--json",
        metavar="PATH",
        help="also write the result as JSON here ('-': stdout, the table to stderr)",
    )


def add_grasp_matrix_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--objects",
        default="all",
        metavar="SLUG,...|train|test|all",
        help="objects to run: comma-separated slugs or a set name (default all 27)",
    )
    parser.add_argument(
        "--scenario",
        metavar="PATH",
        help="scenario file whose [[objects]] may be named in --objects",
    )
    parser.add_argument(
        "--json", metavar="PATH", help="write the matrix as JSON to PATH ('-': stdout)"
    )
    parser.add_argument(
        "--trials",
        type=count,
        default=0,
        metavar="N",
        help="perturbed trials per (object, procedure, approach); 0: one unperturbed attempt",
    )
    parser.add_argument("--seed", type=seed, default=0, help="seed of the perturbations")
    parser.add_argument(
        "--workers", type=positive, default=1, metavar="W", help="processes to run objects in"
    )


def add_plot_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("result", metavar="RESULT.json", help="a result document ('-': stdin)")
    parser.add_argument(
        "--out",
        default=DEFAULT_PLOT_DIR,
        metavar="DIR",
        help=f"folder for the figures ({DEFAULT_PLOT_DIR})",
    )


def add_export_dataset_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", nargs="?", default="table8", help="a robot scenario (table8)")
    parser.add_argument("--out", required=True, metavar="STEM", help="writes STEM.csv, STEM.json")
    parser.add_argument("--workers", type=positive, default=None, help="parallel objects (cores)")
    parser.add_argument("--quiet", action="store_true", help="no progress display")


def add_model_path_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--robot", action="store_true", help="the robot alone (robot.xml)")
