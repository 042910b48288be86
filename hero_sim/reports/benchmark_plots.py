"""Figures of a benchmark document (``cshero plot``): per domain, the normalised total
cost against the error factor (means with 95 % intervals), and the Pareto front of
errors against test cost (one point per learner and error factor)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from hero_sim.reports.figures import pyplot, save_figure


def pareto(points: list[tuple[float, float, str]]) -> list[tuple[float, float, str]]:
    """The points (test cost, error rate, label) no other point beats on both."""
    front: list[tuple[float, float, str]] = []
    for p in sorted(points):
        if not front or p[1] < front[-1][1]:
            front.append(p)
    return front


def plot_benchmark(doc: Mapping[str, Any], out: Path) -> dict[str, dict]:
    """Two figures per domain: ``benchmark-DOMAIN-cost`` and ``benchmark-DOMAIN-pareto``."""
    plt = pyplot()
    drawn: dict[str, dict] = {}
    factors = [f"{k:g}" for k in doc["error_factors"]]
    xs = [float(f) for f in factors]
    for domain, block in doc["benchmark"].items():
        fig, ax = plt.subplots(figsize=(7, 4.5))
        lines = {}
        for ln, cells in block.items():
            y = [cells[f]["normalised"] for f in factors]
            err = [cells[f]["ci95"] for f in factors]
            ax.errorbar(xs, y, yerr=err, marker="o", capsize=3, label=ln)
            lines[ln] = {"x": xs, "y": y}
        ax.set_xscale("log")
        ax.set_xlabel("error cost / mean test cost")
        ax.set_ylabel("average total cost / standard cost")
        ax.set_title(f"{doc.get('scenario', '')}: {domain}")
        ax.legend(fontsize=8)
        name = f"benchmark-{domain}-cost"
        drawn[name] = {"lines": lines, "files": save_figure(fig, out, name)}
        plt.close(fig)
        fig, ax = plt.subplots(figsize=(7, 4.5))
        points = []
        for ln, cells in block.items():
            tx = [cells[f]["test_cost"] for f in factors]
            ty = [cells[f]["error_rate"] for f in factors]
            ax.scatter(tx, ty, label=ln, s=18)
            points += [(a, b, ln) for a, b in zip(tx, ty)]
        front = pareto(points)
        ax.plot([p[0] for p in front], [p[1] for p in front], "k--", lw=1, label="Pareto front")
        ax.set_xlabel("average test cost")
        ax.set_ylabel("error rate")
        ax.set_title(f"{doc.get('scenario', '')}: {domain}, errors against test cost")
        ax.legend(fontsize=8)
        name = f"benchmark-{domain}-pareto"
        drawn[name] = {"front": [list(p) for p in front], "files": save_figure(fig, out, name)}
        plt.close(fig)
    return drawn
