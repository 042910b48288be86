"""``cshero plot``: the plotted series are the document's numbers; PNG and SVG written."""

import gzip
import json
import math
from pathlib import Path

import pytest

pytest.importorskip("matplotlib")

from hero_sim.cli import main  # noqa: E402
from hero_sim.reports import figures, plots  # noqa: E402

pytestmark = pytest.mark.slow  # matplotlib draws every figure

DATA = Path(__file__).resolve().parents[2] / "data" / "regression"


def grid_doc():
    cells = []
    for irr in (0, 2, 4, 8):
        for cond in (1, 2, 3, 4):
            cells.append(
                {
                    "irrelevant": irr,
                    "cost_condition": cond,
                    "optimal_cost": 10.0 + cond + 0.5 * irr,
                    "learners": {
                        n: {
                            "avg_cost": 3.0 * k + irr + 0.25 * cond,
                            "total_errors": 7.0 * k + irr * cond,
                            "features_per_example": 1.5 + k,
                            "asymptotic_avg_cost": None if (k, irr) == (1, 8) else 2.0 * k,
                        }
                        for k, n in enumerate(("cs-id3", "id3"))
                    },
                }
            )
    return {"scenario": "grid", "kind": "synthetic", "seed": 0, "learners": {}, "cells": cells}


def test_grid_figures_plot_the_documents_numbers(tmp_path):
    doc = grid_doc()
    drawn = plots.plot_document(doc, tmp_path)
    assert sorted(drawn) == [f"figure{i}" for i in range(2, 8)]
    cell = {(c["irrelevant"], c["cost_condition"]): c for c in doc["cells"]}
    for name in ("cs-id3", "id3"):
        assert drawn["figure2"]["bars"][name] == cell[4, 3]["learners"][name]["total_errors"]
        fig4 = drawn["figure4"]["lines"][name]
        assert fig4["x"] == [1, 2, 3, 4]
        assert fig4["y"] == [cell[4, k]["learners"][name]["avg_cost"] for k in (1, 2, 3, 4)]
        fig7 = drawn["figure7"]["lines"][name]
        assert fig7["x"] == [0, 2, 4, 8]
        assert fig7["y"] == [cell[i, 3]["learners"][name]["total_errors"] for i in (0, 2, 4, 8)]
    assert drawn["figure6"]["lines"]["optimal"]["y"] == [
        cell[i, 3]["optimal_cost"] for i in (0, 2, 4, 8)
    ]
    assert "optimal" not in drawn["figure5"]["lines"]
    for info in drawn.values():
        for f in info["files"]:
            assert Path(f).stat().st_size > 1000
    assert (tmp_path / "figure4.svg").read_text().lstrip().startswith("<?xml")


def test_traced_document_plots_cumulative_cost_and_errors(tmp_path):
    with gzip.open(DATA / "simple_example.json.gz", "rt") as f:
        doc = json.load(f)
    drawn = plots.plot_document(doc, tmp_path)
    for name, block in doc["learners"].items():
        costs = [t["cost"] for t in block["trace"]]
        line = drawn["cumulative_cost"]["lines"][name]
        assert line["x"] == [t["index"] for t in block["trace"]]
        assert all(
            math.isclose(a, b)
            for a, b in zip(line["y"], [sum(costs[: i + 1]) for i in range(len(costs))])
        )
        errs = drawn["cumulative_errors"]["lines"][name]["y"]
        assert errs[-1] == sum(t["error"] for t in block["trace"])
        if block["asymptotic_avg_cost"] is not None:
            assert drawn["cost_after_convergence"]["bars"][name] == block["asymptotic_avg_cost"]


def test_cli_plot_writes_png_and_svg_and_rejects_a_document_without_figures(tmp_path, capsys):
    src = tmp_path / "grid.json"
    src.write_text(json.dumps(grid_doc()))
    assert main(["plot", str(src), "--out", str(tmp_path / "figs")]) == 0
    assert (tmp_path / "figs" / "figure2.png").is_file()
    assert (tmp_path / "figs" / "figure7.svg").is_file()
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"scenario": "x", "learners": {}}))
    assert main(["plot", str(bad), "--out", str(tmp_path / "o")]) == 2
    assert "nothing to plot" in capsys.readouterr().err
    assert main(["plot", str(tmp_path / "missing.json")]) == 2


def test_missing_matplotlib_names_the_extra(monkeypatch):
    import builtins

    real = builtins.__import__

    def fake(name, *a, **k):
        if name == "matplotlib" or name.startswith("matplotlib."):
            raise ImportError(name)
        return real(name, *a, **k)

    monkeypatch.setattr(builtins, "__import__", fake)
    with pytest.raises(plots.PlotError, match=r'pip install "cs-hero\[plots\]"'):
        figures.pyplot()
