"""Re-record the regression documents of tests/data/regression/ (see its README).

    python tools/record_regression.py quickstart          # one
    python tools/record_regression.py                     # all three

Only when a change is meant to alter a result: say which and why in the commit message
and in tests/data/regression/README.md.
"""

from __future__ import annotations

import gzip
import json
import sys
from pathlib import Path

import hero_sim
from hero_sim.results import to_json_text, without_timing

OUT = Path(__file__).resolve().parents[1] / "tests" / "data" / "regression"
NAMES = ("simple_example", "synthetic_costs", "quickstart")


def main() -> int:
    names = sys.argv[1:] or NAMES
    unknown = [n for n in names if n not in NAMES]
    if unknown:
        print(
            f"record_regression: {', '.join(unknown)}: not a regression document; "
            f"valid: {', '.join(NAMES)} (none: all three)",
            file=sys.stderr,
        )
        return 2
    for name in names:
        result = hero_sim.run_scenario(hero_sim.load_scenario(name))
        doc = without_timing(json.loads(to_json_text(result.to_json())))
        text = json.dumps(doc, sort_keys=True).encode()
        # mtime=0: the same document gives the same bytes, so git sees real changes only.
        (OUT / f"{name}.json.gz").write_bytes(gzip.compress(text, mtime=0))
        print(f"recorded {OUT / (name + '.json.gz')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
