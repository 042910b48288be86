"""Build the API reference (HTML, from the docstrings) of cslearn and hero_sim with pdoc.

Usage::

    python tools/build_api_docs.py                # into build/api/ (open build/api/index.html)
    python tools/build_api_docs.py --out DIR

Every module is listed explicitly: pdoc follows ``__all__``, which names a package's
public objects, not its submodules. A warning -- an unresolvable link, a docstring pdoc
cannot parse, a module that fails to import -- is an error, so ``.ci/run`` keeps the
reference whole. Needs the ``gym`` and ``plots`` extras (the environment and plot modules
import gymnasium and matplotlib).
"""

from __future__ import annotations

import argparse
import pkgutil
import sys
import warnings
from pathlib import Path

import pdoc

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

import cslearn  # noqa: E402
import hero_sim  # noqa: E402

PACKAGES = (cslearn, hero_sim)


def modules() -> list[str]:
    """Every module of the packages, packages first."""
    names = []
    for package in PACKAGES:
        names.append(package.__name__)
        for info in pkgutil.walk_packages(package.__path__, prefix=package.__name__ + "."):
            names.append(info.name)
    return names


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "build" / "api", help="output folder")
    args = parser.parse_args(argv)
    names = modules()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        # pdoc adds a package's submodules itself unless the package's __all__ leaves them
        # out; naming every module explicitly then repeats some, which it warns about.
        warnings.filterwarnings("ignore", message="The module specification .* has already")
        # pdoc evaluates the annotations of a synthesized __init__ (a dataclass's inherited
        # fields, a NamedTuple's) in the wrong module's namespace; mypy checks those.
        warnings.filterwarnings(
            "ignore", message=r"Error parsing type annotation .* for \S+\.__init__\."
        )
        pdoc.render.configure(docformat="google", show_source=False)
        pdoc.pdoc(*names, output_directory=args.out)
    problems = sorted({str(w.message).splitlines()[0] for w in caught})
    for problem in problems:
        print(f"warning: {problem}", file=sys.stderr)
    if problems:
        print(f"{len(problems)} warnings: the reference is not whole", file=sys.stderr)
        return 1
    written = sorted(args.out.rglob("*.html"))
    missing = [n for n in names if not (args.out / (n.replace(".", "/") + ".html")).is_file()]
    if missing:
        print(f"no page for: {', '.join(missing)}", file=sys.stderr)
        return 1
    print(f"API reference: {len(written)} pages for {len(names)} modules in {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
