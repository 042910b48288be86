"""``cshero plot RESULT.json [--out DIR]``: the paper's figures as PNG and SVG files.

RESULT.json is a document written by ``cshero run ... --json`` (``-``: read stdin). A
synthetic grid gives figures 2-7; a robot (or any traced) result gives the cumulative cost
and errors per object and the cost after convergence per learner
(:mod:`hero_sim.reports.plots`). Needs matplotlib: ``pip install "cs-hero[plots]"``.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from hero_sim.errors import OutputError
from hero_sim.reports.plots import plot_document

from .documents import read_document


def check_out(out: str) -> None:
    """The figures' folder: created when missing, refused when a file is in the way."""
    folder = Path(out)
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"--out {out}: is not a folder; give a folder for the figures")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"--out {out}: cannot create the folder: {exc.strerror or exc}") from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputError(f"--out {out}: the folder is not writable")


def main(args: argparse.Namespace) -> int:
    document = read_document(args.result)
    check_out(args.out)
    drawn = plot_document(document, args.out)
    for name, info in drawn.items():
        print(f"{name}: {', '.join(info['files'])}")
    return 0
