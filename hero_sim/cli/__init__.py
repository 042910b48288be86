"""The ``cshero`` command line.

Parsing comes first and is light: the arguments of every sub-command are in
:mod:`.parsers`, which imports argparse and nothing heavy, so ``cshero --help`` and a
wrong flag answer at once. Only then is the command's own module (``.run``, ``.sense``,
...) imported, by its name in :data:`COMMANDS`, and its ``main(args) -> int`` run through
:func:`hero_sim.cli.dispatch.run_command`. ``main`` turns the parsed flags into option
objects (:class:`hero_sim.scenarios.RunOptions`, ...) before any library code runs;
library code never sees argparse.

User mistakes raise :class:`cslearn.errors.CSLearnError` (the simulator's
:class:`hero_sim.errors.CSHeroError` is one); they are printed without a traceback and
the exit status is 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Callable, Sequence
from typing import Any

from . import parsers

#: name -> (the command's module, its arguments, one-line help)
COMMANDS: dict[str, tuple[str, Callable[[argparse.ArgumentParser], None], str]] = {
    "run": ("hero_sim.cli.run", parsers.add_run_arguments, "run a scenario (default: quickstart)"),
    "sense": (
        "hero_sim.cli.sense",
        parsers.add_sense_arguments,
        "measure every feature of an object at sensing positions",
    ),
    "grasp-matrix": (
        "hero_sim.cli.grasp_matrix",
        parsers.add_grasp_matrix_arguments,
        "run every grasp on objects in physics",
    ),
    "plot": (
        "hero_sim.cli.plot",
        parsers.add_plot_arguments,
        "draw the paper's figures from a result document (PNG and SVG)",
    ),
    "export-dataset": (
        "hero_sim.cli.export_dataset",
        parsers.add_export_dataset_arguments,
        "record complete robot descriptions and their costs as a dataset (CSV + JSON)",
    ),
    "model-path": (
        "hero_sim.cli.model_path",
        parsers.add_model_path_arguments,
        "print the path of the MJCF scene (for python -m mujoco.viewer)",
    ),
}


class _Version(argparse.Action):
    """``--version``: the installed version is looked up only when asked for (reading the
    package metadata costs more than the rest of parsing)."""

    def __init__(self, option_strings: Sequence[str], dest: str, **kwargs: Any):
        super().__init__(option_strings, dest, nargs=0, help="show the version and exit")

    def __call__(self, parser: argparse.ArgumentParser, *args: Any) -> None:
        version = importlib.import_module("hero_sim.version").__version__
        parser.exit(message=f"cshero {version}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cshero", description="CS-HERO: a cost-sensitive learning robot in MuJoCo"
    )
    parser.add_argument("--version", action=_Version)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (module, add_arguments, help_text) in COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        add_arguments(p)
        p.set_defaults(_module=module)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    dispatch = importlib.import_module("hero_sim.cli.dispatch")
    return int(dispatch.run_command(args._module, args))


if __name__ == "__main__":
    sys.exit(main())
