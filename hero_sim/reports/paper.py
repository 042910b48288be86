"""The paper's published figures beside ours: explicit comparisons only.

The figures live in data files (``hero_sim/assets/paper/``); reports and tests read them,
and nothing else does: no decision of the robot, the learners or the referee depends on
them.
"""

from __future__ import annotations

import tomllib
from collections.abc import Sequence
from functools import cache

import numpy as np

from hero_sim.assets import PAPER_DIR


@cache
def paper_table(name: str) -> dict:
    """A table of the paper as data: ``table7`` (which grasps suit which object) or
    ``table8`` (the four learners on the approach-recognize task)."""
    return tomllib.loads((PAPER_DIR / f"{name}.toml").read_text())


def _cell(cells, irr, cond):
    for c in cells:
        if c["irrelevant"] == irr and c["cost_condition"] == cond:
            return c
    return None


def _err(c: dict, n: str) -> float:
    return c["learners"][n]["total_errors"]


def synthetic_statements(cells: Sequence[dict]) -> list[dict]:
    """Check section 2.3's statements on the grid; each ``{"statement", "holds", "detail"}``."""
    out: list[dict] = []
    names = set(cells[0]["learners"]) if cells else set()
    if {"id3", "cs-id3", "cs-ibl", "ibl"} - names:
        return out
    fewest = [
        c for c in cells if _err(c, "id3") <= min(_err(c, n) for n in ("cs-id3", "cs-ibl", "ibl"))
    ]
    out.append(
        {
            "statement": "ID3 makes the fewest errors prior to convergence",
            "holds": len(fewest) == len(cells),
            "detail": f"{len(fewest)}/{len(cells)} cells",
        }
    )
    fig2 = _cell(cells, 4, 3)
    if fig2 is not None:
        out += _figures_2_and_3(fig2)
    out += _cost_statements(cells)
    out += _irrelevance_statements(cells)
    return out


def _figures_2_and_3(fig2: dict) -> list[dict]:
    """Figure 2's error order and figure 3's features per example, on their cell."""
    e = {n: _err(fig2, n) for n in ("id3", "ibl", "cs-id3", "cs-ibl")}
    f = {n: fig2["learners"][n]["features_per_example"] for n in ("id3", "ibl", "cs-id3", "cs-ibl")}
    return [
        {
            "statement": "Figure 2 (4 irrelevant, condition 3): ID3 fewest errors, IBL second, "
            "CS-ID3 and CS-IBL behind",
            "holds": e["id3"] < e["ibl"] < min(e["cs-id3"], e["cs-ibl"]),
            "detail": ", ".join(f"{n} {v:.1f}" for n, v in e.items()),
        },
        {
            "statement": "Figure 3: the CS methods measure far fewer features per example, "
            "CS-ID3 fewer than CS-IBL",
            "holds": f["cs-id3"] < f["cs-ibl"] < min(f["id3"], f["ibl"]),
            "detail": ", ".join(f"{n} {v:.2f}" for n, v in f.items()),
        },
    ]


def _cost_statements(cells: Sequence[dict]) -> list[dict]:
    """Figures 4 and 6 (the CS methods far cheaper) and the asymptotic cost near optimal."""
    figure_cells = [c for c in cells if c["irrelevant"] == 4 or c["cost_condition"] == 3] or list(
        cells
    )
    ratios = []
    for c in figure_cells:
        cs = max(c["learners"][n]["avg_cost"] for n in ("cs-id3", "cs-ibl"))
        full = min(c["learners"][n]["avg_cost"] for n in ("id3", "ibl"))
        ratios.append(full / cs if cs else float("inf"))
    out = [
        {
            "statement": "CS-ID3 and CS-IBL are far cheaper per example than ID3 and IBL "
            "(figures 4 and 6: 4 irrelevant features, or condition 3)",
            "holds": min(ratios) >= 2.0,
            "detail": f"ID3/IBL cost at least {min(ratios):.1f}x the CS methods' in those "
            f"{len(figure_cells)} cells (median {float(np.median(ratios)):.1f}x)",
        }
    ]
    gaps = []
    for c in cells:
        opt = c.get("optimal_cost")
        for n in ("cs-id3", "cs-ibl"):
            a = c["learners"][n]["asymptotic_avg_cost"]
            if opt and a is not None:
                gaps.append(a / opt)
    if gaps:
        out.append(
            {
                "statement": "The CS methods' asymptotic cost is close to the optimal one",
                "holds": max(gaps) <= 1.5,
                "detail": f"asymptotic / optimal between {min(gaps):.2f} and {max(gaps):.2f}",
            }
        )
    return out


def _irrelevance_statements(cells: Sequence[dict]) -> list[dict]:
    """IBL's errors rise with irrelevant features, ID3's much less."""
    irrs = sorted({c["irrelevant"] for c in cells})
    cond = 3 if any(c["cost_condition"] == 3 for c in cells) else cells[0]["cost_condition"]
    lo, hi = _cell(cells, irrs[0], cond), _cell(cells, irrs[-1], cond)
    if lo is None or hi is None or irrs[0] == irrs[-1]:
        return []
    rise = {n: _err(hi, n) - _err(lo, n) for n in ("id3", "cs-id3", "ibl", "cs-ibl")}
    holds = min(rise["ibl"], rise["cs-ibl"]) > max(rise["id3"], rise["cs-id3"])
    return [
        {
            "statement": "IBL and CS-IBL errors rise sharply with irrelevant features",
            "holds": bool(holds),
            "detail": f"condition {cond}, {irrs[0]} -> {irrs[-1]} irrelevant: error rise "
            + ", ".join(f"{n} {v:+.1f}" for n, v in rise.items()),
        }
    ]
