"""The paper's figures as plots, drawn from a result document (``cshero plot``).

* A synthetic grid document (``cells``) gives figures 2-7 of section 2.3: total errors
  and features per example at 4 irrelevant features and cost condition 3 (figures 2, 3,
  as bars), average cost per example and total errors prior to convergence against the
  cost condition at 4 irrelevant features (figures 4, 5) and against the number of
  irrelevant features at condition 3 (figures 6, 7), one line per learner, the optimal
  asymptotic cost marked (dashed) on the cost figures. A figure whose cells the grid
  lacks is skipped.
* A document with learner traces (robot, simple, synthetic with fixed costs) gives the
  cumulative cost and the cumulative errors per object of each learner's first run, and
  the cost per object after convergence per learner (bars).

Every figure is written as PNG and SVG. :func:`plot_document` returns, per figure, the
series as drawn (read back from the matplotlib artists), so a test can check that the
plot shows exactly the document's numbers.

matplotlib is an optional extra (``pip install "cs-hero[plots]"``); it is imported inside
the functions, with the non-interactive Agg backend.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from hero_sim.errors import OutputError
from hero_sim.reports.benchmark_plots import plot_benchmark
from hero_sim.reports.figures import PlotError, pyplot, save_figure

FIG2_CELL = (4, 3)  # (irrelevant, cost condition) of figures 2 and 3


def _cell(cells, irrelevant: int, condition: int) -> Mapping | None:
    for c in cells:
        if c["irrelevant"] == irrelevant and c["cost_condition"] == condition:
            return c
    return None


def _learners(cells) -> list[str]:
    names: list[str] = []
    for c in cells:
        for n in c["learners"]:
            if n not in names:
                names.append(n)
    return names


def _drawn_lines(ax) -> dict[str, dict]:
    """The lines of ``ax`` as drawn: label -> {"x": [...], "y": [...]}."""
    out = {}
    for line in ax.get_lines():
        out[line.get_label()] = {
            "x": [float(v) for v in line.get_xdata()],
            "y": [None if v != v else float(v) for v in line.get_ydata()],
        }
    return out


def _drawn_bars(ax) -> dict[str, float]:
    return {
        str(label.get_text()): float(p.get_height())
        for p, label in zip(ax.patches, ax.get_xticklabels())
    }


def _value(block: Mapping, metric: str) -> float:
    v = block.get(metric)
    return float("nan") if v is None else float(v)


def _line_figure(plt, cells, learners, xs, pick, metric, xlabel, ylabel, title, optimal):
    fig, ax = plt.subplots(figsize=(6, 4))
    for n in learners:
        ys = [_value(pick(x)["learners"].get(n, {}), metric) for x in xs]
        ax.plot(xs, ys, marker="o", label=n)
    if optimal:
        ys = [
            float("nan") if pick(x).get("optimal_cost") is None else pick(x)["optimal_cost"]
            for x in xs
        ]
        ax.plot(xs, ys, linestyle="--", color="black", marker="x", label="optimal")
    ax.set_xticks(xs)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend()
    ax.grid(alpha=0.3)
    return fig, ax


def _bar_figure(plt, labels, values, ylabel, title):
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.bar(range(len(labels)), values)
    ax.set_xticks(range(len(labels)))
    ax.set_xticklabels(labels)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3, axis="y")
    return fig, ax


def plot_grid(cells, out: Path) -> dict[str, dict]:
    """Figures 2-7 from the synthetic grid's cells (see the module doc)."""
    plt = pyplot()
    learners = _learners(cells)
    drawn: dict[str, dict] = {}
    irr_c, cond_c = FIG2_CELL
    fig2 = _cell(cells, irr_c, cond_c)
    if fig2 is not None:
        for name, metric, ylabel, title in (
            ("figure2", "total_errors", "total errors prior to convergence", "Figure 2"),
            ("figure3", "features_per_example", "features measured per example", "Figure 3"),
        ):
            vals = [_value(fig2["learners"][n], metric) for n in learners]
            fig, ax = _bar_figure(
                plt, learners, vals, ylabel, f"{title}: {irr_c} irrelevant, condition {cond_c}"
            )
            drawn[name] = {"bars": _drawn_bars(ax), "files": save_figure(fig, out, name)}
            plt.close(fig)
    conds = sorted({c["cost_condition"] for c in cells if c["irrelevant"] == irr_c})
    irrs = sorted({c["irrelevant"] for c in cells if c["cost_condition"] == cond_c})
    specs = []
    if conds:
        pick = lambda x: _cell(cells, irr_c, x)  # noqa: E731
        specs += [
            ("figure4", conds, pick, "avg_cost", "cost condition", "average cost per example",
             f"Figure 4: {irr_c} irrelevant features", True),
            ("figure5", conds, pick, "total_errors", "cost condition", "total errors",
             f"Figure 5: {irr_c} irrelevant features", False),
        ]  # fmt: skip
    if irrs:
        pick = lambda x: _cell(cells, x, cond_c)  # noqa: E731
        specs += [
            ("figure6", irrs, pick, "avg_cost", "irrelevant features", "average cost per example",
             f"Figure 6: cost condition {cond_c}", True),
            ("figure7", irrs, pick, "total_errors", "irrelevant features", "total errors",
             f"Figure 7: cost condition {cond_c}", False),
        ]  # fmt: skip
    for name, xs, pick, metric, xlabel, ylabel, title, optimal in specs:
        fig, ax = _line_figure(
            plt, cells, learners, xs, pick, metric, xlabel, ylabel, title, optimal
        )
        drawn[name] = {"lines": _drawn_lines(ax), "files": save_figure(fig, out, name)}
        plt.close(fig)
    return drawn


def plot_traces(learners: Mapping[str, Mapping], out: Path, title: str = "") -> dict[str, dict]:
    """Cumulative cost and errors per object (first run), cost after convergence."""
    plt = pyplot()
    drawn: dict[str, dict] = {}
    with_trace = {n: b for n, b in learners.items() if b.get("trace")}
    for name, key, ylabel in (
        ("cumulative_cost", "cost", "cumulative cost"),
        ("cumulative_errors", "error", "cumulative errors"),
    ):
        fig, ax = plt.subplots(figsize=(6, 4))
        for n, b in with_trace.items():
            xs, ys, total = [], [], 0.0
            for t in b["trace"]:
                total += float(t[key])
                xs.append(float(t["index"]))
                ys.append(total)
            ax.plot(xs, ys, label=n)
        ax.set_xlabel("object")
        ax.set_ylabel(ylabel)
        ax.set_title(f"{title}: {ylabel} per object (first run)".lstrip(": "))
        ax.legend()
        ax.grid(alpha=0.3)
        drawn[name] = {"lines": _drawn_lines(ax), "files": save_figure(fig, out, name)}
        plt.close(fig)
    names = [n for n, b in learners.items() if b.get("asymptotic_avg_cost") is not None]
    if names:
        vals = [float(learners[n]["asymptotic_avg_cost"]) for n in names]
        fig, ax = _bar_figure(
            plt, names, vals, "cost per object", f"{title}: cost after convergence".lstrip(": ")
        )
        drawn["cost_after_convergence"] = {
            "bars": _drawn_bars(ax),
            "files": save_figure(fig, out, "cost_after_convergence"),
        }
        plt.close(fig)
    return drawn


def plot_document(doc: Mapping[str, Any], out: str | Path) -> dict[str, dict]:
    """Every figure the document gives, written under ``out`` (created when missing).

    Returns figure name -> what was drawn (``lines``: label -> x, y; or ``bars``:
    label -> height) and ``files``.

    Raises:
        PlotError: matplotlib is missing, or the document has nothing to plot.
        OutputError: ``out`` cannot be created or written.
    """
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"--out {out}: cannot create the folder: {exc.strerror or exc}") from None
    if doc.get("kind") == "benchmark" and doc.get("benchmark"):
        return plot_benchmark(doc, out)
    cells = doc.get("cells") or []
    learners = doc.get("learners") or {}
    if cells:
        drawn = plot_grid(cells, out)
    elif learners and any(b.get("trace") for b in learners.values()):
        drawn = plot_traces(learners, out, str(doc.get("scenario", "")))
    else:
        raise PlotError(
            "the document has nothing to plot: it needs the synthetic grid's 'cells' or "
            "learner blocks with a 'trace' (the JSON that `cshero run ... --json` writes)"
        )
    if not drawn:
        raise PlotError("no figure could be drawn from the document's cells")
    return drawn
