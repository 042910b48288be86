"""The ``cshero`` command line.

Each sub-command lives in its own module of this package and provides
``add_arguments(parser)`` and ``main(args) -> int``. ``main`` turns the parsed flags into
option objects (:class:`hero_sim.scenarios.RunOptions`, ...) before any library code runs;
library code never sees argparse.

User mistakes raise :class:`cslearn.errors.CSLearnError` (the simulator's
:class:`hero_sim.errors.CSHeroError` is one); they are printed without a traceback and
the exit status is 2.
"""

from __future__ import annotations

import argparse
import sys

from cslearn.errors import CSLearnError
from hero_sim.version import __version__

from . import grasp_matrix, model_path, plot, run, sense

#: name -> (module, one-line help)
COMMANDS = {
    "run": (run, "run a scenario (default: quickstart)"),
    "sense": (sense, "measure every feature of an object at sensing positions"),
    "grasp-matrix": (grasp_matrix, "run every grasp on objects in physics"),
    "plot": (plot, "draw the paper's figures from a result document (PNG and SVG)"),
    "model-path": (model_path, "print the path of the MJCF scene (for python -m mujoco.viewer)"),
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cshero", description="CS-HERO: a cost-sensitive learning robot in MuJoCo"
    )
    parser.add_argument("--version", action="version", version=f"cshero {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (module, help_text) in COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        module.add_arguments(p)
        p.set_defaults(_main=module.main)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        return int(args._main(args) or 0)
    except CSLearnError as exc:
        print(f"cshero: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("cshero: interrupted; finished runs were kept", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
