"""The ``cshero`` command line.

Each sub-command lives in its own module under :mod:`hero_sim.commands` and provides
``add_arguments(parser)`` and ``main(args) -> int``. Modules are imported lazily so
that ``cshero run simple_example`` never pays for importing MuJoCo.

User mistakes raise :class:`cslearn.errors.CSHeroError`; they are printed without a
traceback and the exit status is 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from cslearn.errors import CSHeroError

COMMANDS = {
    "run": ("hero_sim.commands.run", "run a scenario (default: quickstart)"),
    "sense": ("hero_sim.commands.sense", "measure every feature of an object at sensing positions"),
    "grasp-matrix": ("hero_sim.commands.grasp_matrix", "run every grasp on objects in physics"),
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cshero", description="CS-HERO: a cost-sensitive learning robot in MuJoCo"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (module_name, help_text) in COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            if exc.name != module_name:
                raise
            continue  # a sub-command not built yet
        module.add_arguments(p)
        p.set_defaults(_module=module)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    module = getattr(args, "_module", None)
    if module is None:
        print(f"cshero: '{args.command}' is not available yet", file=sys.stderr)
        return 2
    try:
        return int(module.main(args) or 0)
    except CSHeroError as exc:
        print(f"cshero: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("cshero: interrupted; finished runs were kept", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
