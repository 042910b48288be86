"""``cshero plot RESULT.json [--out DIR]``: the paper's figures as PNG and SVG files.

RESULT.json is a document written by ``cshero run ... --json`` (``-``: read stdin). A
synthetic grid gives figures 2-7; a robot (or any traced) result gives the cumulative cost
and errors per object and the cost after convergence per learner
(:mod:`hero_sim.reports.plots`). Needs matplotlib: ``pip install "cs-hero[plots]"``.
"""

from __future__ import annotations

import argparse

from hero_sim.reports.plots import plot_document

from .documents import read_document


def main(args: argparse.Namespace) -> int:
    drawn = plot_document(read_document(args.result), args.out)
    for name, info in drawn.items():
        print(f"{name}: {', '.join(info['files'])}")
    return 0
