"""The catalogue of bad inputs: every class of user mistake the ``cshero`` command line
must refuse with one clean error before any work, and the controls that must still run.

One module per class of problem; each has ``cases() -> list[Case]``:

========================  ===========================================================
``scenario_simple``       scenario files of kind ``simple``
``scenario_common``       the keys every kind shares (window, seed, learners, params)
``scenario_synthetic``    scenario files of kind ``synthetic``
``scenario_robot``        scenario files of kind ``robot``, user ``[[objects]]``
``scenario_file``         not TOML, empty, missing, a directory
``library``               example libraries (``--library``)
``flags``                 command-line flags of every sub-command
``outputs``               output paths and concurrent runs on the same outputs
``resume``                ``--resume`` against a stream that no longer matches
``documents``             result documents given to ``cshero plot``
``numbers``               numbers a float cannot hold, anywhere a file holds one
``nesting``               nesting past the limit, FIFOs, devices, oversized files
``names``                 unprintable names, params of absent learners, count bounds
``work``                  work estimates that must count the exact optimum
``controls``              valid inputs that must reach the work
========================  ===========================================================

To add a case, append it to the ``cases()`` list of its class, built with the helpers of
:mod:`tests.bad_inputs.case`: ``scenario_case`` (a bundled scenario with one key
changed), ``text_case`` (a scenario file's raw text), ``cli_case`` (any command line) or
a :class:`~tests.bad_inputs.case.Case` directly; give the word its error must name
(``key``). To add a class, write a module with ``cases()`` and list it in ``CLASSES``.
``pytest tests/hero_sim/cli/test_bad_inputs.py`` runs every case;
``python tools/check_bad_inputs.py`` prints the counts per class.
"""

from __future__ import annotations

import argparse
import time

from tests.bad_inputs import (
    controls,
    documents,
    flags,
    library,
    names,
    nesting,
    numbers,
    outputs,
    resume,
    scenario_common,
    scenario_file,
    scenario_robot,
    scenario_simple,
    scenario_synthetic,
    work,
)
from tests.bad_inputs.case import Case
from tests.bad_inputs.runner import Outcome, run_case

__all__ = ["CLASSES", "Case", "Outcome", "all_cases", "main", "run_case"]

#: The classes of problem, in the order the counts print.
CLASSES = (
    scenario_simple,
    scenario_common,
    scenario_synthetic,
    scenario_robot,
    scenario_file,
    library,
    flags,
    outputs,
    resume,
    documents,
    numbers,
    nesting,
    names,
    work,
    controls,
)


def all_cases() -> list[Case]:
    """Every case of every class."""
    return [case for module in CLASSES for case in module.cases()]


def main(argv: list[str] | None = None) -> int:
    """The command line of ``tools/check_bad_inputs.py``: run the cases, print the counts."""
    parser = argparse.ArgumentParser(description="Run the catalogue of bad inputs")
    parser.add_argument("--verbose", action="store_true", help="print every case")
    parser.add_argument("--only", default=None, help="only cases whose category starts so")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    cases = [c for c in all_cases() if args.only is None or c.category.startswith(args.only)]
    outcomes = [run_case(c) for c in cases]
    counts: dict[str, int] = {}
    for o in outcomes:
        counts[o.status] = counts.get(o.status, 0) + 1
        if args.verbose or o.status not in ("clean", "ok"):
            print(f"[{o.status:9}] {o.case.category:18} {o.case.name}: {o.message}")
    bad = [o for o in outcomes if o.case.expect == "error"]
    print(
        f"\n{len(bad)} bad inputs: {counts.get('clean', 0)} clean errors, "
        f"{counts.get('traceback', 0)} tracebacks, {counts.get('silent', 0)} silent accepts, "
        f"{counts.get('unclear', 0)} unclear errors, {counts.get('hang', 0)} hangs, "
        f"{counts.get('overwritten', 0)} lost or overwritten files; "
        f"{len(outcomes) - len(bad)} controls and notes: {counts.get('ok', 0)} as expected, "
        f"{counts.get('bad', 0)} not ({time.perf_counter() - start:.1f} s)"
    )
    by_cat: dict[str, list[int]] = {}
    for o in bad:
        row = by_cat.setdefault(o.case.category, [0, 0])
        row[0] += 1
        row[1] += o.status == "clean"
    print("by category: " + ", ".join(f"{k} {v[1]}/{v[0]}" for k, v in by_cat.items()))
    failed = len(bad) - counts.get("clean", 0) + counts.get("bad", 0)
    return 1 if failed else 0
