"""``cshero plot RESULT.json [--out DIR]``: the paper's figures as PNG and SVG files.

RESULT.json is a document written by ``cshero run ... --json`` (``-``: read stdin). A
synthetic grid gives figures 2-7; a robot (or any traced) result gives the cumulative cost
and errors per object and the cost after convergence per learner
(:mod:`hero_sim.reports.plots`). Needs matplotlib: ``pip install "cs-hero[plots]"``.
"""

from __future__ import annotations

import argparse
import json
import sys

from hero_sim.errors import OutputError
from hero_sim.reports.plots import plot_document


def read_document(path: str) -> dict:
    """The JSON document at ``path`` (``-``: stdin); errors name the file."""
    try:
        text = sys.stdin.read() if path == "-" else open(path, encoding="utf-8").read()
    except FileNotFoundError:
        raise OutputError(f"{path}: no such result file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise OutputError(f"{path}: cannot be read: {exc}") from None
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise OutputError(f"{path}: not a JSON result document: {exc}") from None
    if not isinstance(doc, dict):
        raise OutputError(f"{path}: not a result document (expected a JSON object)")
    return doc


def main(args: argparse.Namespace) -> int:
    drawn = plot_document(read_document(args.result), args.out)
    for name, info in drawn.items():
        print(f"{name}: {', '.join(info['files'])}")
    return 0
