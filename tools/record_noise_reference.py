"""Record repeated noisy readings of sensing procedures, for the noise-distribution test.

    PYTHONPATH=/path/to/checkout python tools/record_noise_reference.py [--readings N]

Runs each case of ``tests/hero_sim/senses/noise_readings.py`` ``N`` times (default 150),
reading ``i`` with its own generator ``numpy.random.default_rng(i)``, from the noise-free
sighting, with the code of whichever checkout is first on ``PYTHONPATH``, and writes
``tests/data/noise_reference.json``: the noise-free value and every noisy reading of each
feature, with the commit of the code that took them.
``tests/hero_sim/senses/test_noise_distribution.py`` holds today's readings to them.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "tests" / "data" / "noise_reference.json"
# The cases live in this checkout's tests/; hero_sim comes from PYTHONPATH (the checkout
# whose noise is recorded), so the folder goes last on the path, as a module of its own.
sys.path.append(str(ROOT / "tests" / "hero_sim" / "senses"))

from noise_readings import CASES, readings  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--readings", type=int, default=150)
    args = ap.parse_args()
    if args.readings < 20:
        print(f"--readings {args.readings}: at least 20 per feature", file=sys.stderr)
        return 2
    import hero_sim

    code = Path(hero_sim.__file__).resolve().parents[1]
    commit = subprocess.run(
        ["git", "-C", str(code), "rev-parse", "--short", "HEAD"], capture_output=True, text=True
    ).stdout.strip()
    doc = {"commit": commit, "readings": args.readings, "cases": readings(CASES, args.readings)}
    OUT.write_text(json.dumps(doc, indent=0, sort_keys=True) + "\n")
    print(f"recorded {OUT} from {code} at {commit}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
