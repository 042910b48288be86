"""How long the command line takes to answer ``--help`` and a wrong flag, and what it
imports first: the interpreter's own start-up is measured alongside, since on a loaded
machine it dominates.

Usage::

    python tools/bench_startup.py                      # this checkout, 10 rounds
    python tools/bench_startup.py --against ../other   # alternate with another checkout
    python tools/bench_startup.py --repeat 20

Each round runs every command once per checkout, alternating, in a fresh interpreter from
a scratch directory with ``PYTHONPATH`` set to the checkout. Figures are medians (and
minima) of wall seconds; "imports" counts the modules loaded by ``--help`` and names the
heavy ones among them (numpy, scipy, trimesh, mujoco, rerun).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COMMANDS = {
    "python -c pass": None,
    "cshero --help": ["--help"],
    "cshero run --help": ["run", "--help"],
    "cshero run --seed abc": ["run", "--seed", "abc"],
    "cshero sense --frobnicate": ["sense", "--frobnicate"],
}
HEAVY = ("numpy", "scipy", "trimesh", "mujoco", "rerun", "matplotlib", "cslearn")
MAIN = "import sys; from hero_sim.cli import main; sys.exit(main())"
MODULES = (
    "import sys\nfrom hero_sim.cli import main\ntry:\n    main(['--help'])\n"
    "except SystemExit:\n    pass\nprint(__import__('json').dumps(sorted(sys.modules)))"
)


def once(checkout: Path, argv: list[str] | None, cwd: str) -> float:
    env = dict(os.environ, PYTHONPATH=str(checkout))
    code = ["-c", "pass"] if argv is None else ["-c", MAIN, *argv]
    start = time.perf_counter()
    subprocess.run([sys.executable, *code], env=env, cwd=cwd, capture_output=True)
    return time.perf_counter() - start


def imported(checkout: Path, cwd: str) -> list[str]:
    env = dict(os.environ, PYTHONPATH=str(checkout))
    out = subprocess.run(
        [sys.executable, "-c", MODULES], env=env, cwd=cwd, capture_output=True, text=True
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", type=Path, help="another checkout to alternate with")
    parser.add_argument("--repeat", type=int, default=10, help="rounds (default 10)")
    args = parser.parse_args()
    checkouts = {"this": ROOT}
    if args.against:
        checkouts["against"] = args.against.resolve()
    times: dict[tuple[str, str], list[float]] = {}
    with tempfile.TemporaryDirectory() as cwd:
        for _ in range(args.repeat):
            for label, argv in COMMANDS.items():
                for name, checkout in checkouts.items():
                    times.setdefault((name, label), []).append(once(checkout, argv, cwd))
        for name, checkout in checkouts.items():
            mods = imported(checkout, cwd)
            heavy = sorted({m.split(".")[0] for m in mods if m.split(".")[0] in HEAVY})
            print(
                f"{name} ({checkout}): --help imports {len(mods)} modules; heavy: "
                f"{', '.join(heavy) or 'none'}"
            )
    for (name, label), ts in times.items():
        print(
            f"{name:8} {label:28} median {statistics.median(ts):6.3f} s   "
            f"min {min(ts):6.3f} s   (n={len(ts)})"
        )


if __name__ == "__main__":
    main()
