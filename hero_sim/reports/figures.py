"""What every figure module shares: matplotlib, imported only when a plot is drawn (it is
an optional extra), and the files a figure is written to."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hero_sim.errors import CSHeroError, OutputError

INSTALL_HINT = 'matplotlib is needed for plots: pip install "cs-hero[plots]"'
FORMATS = ("png", "svg")


class PlotError(CSHeroError):
    """A document that cannot be plotted, or matplotlib missing."""


def pyplot() -> Any:
    """``matplotlib.pyplot`` on the file-only Agg backend; PlotError if not installed."""
    try:
        import matplotlib
    except ImportError:
        raise PlotError(INSTALL_HINT) from None
    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig: Any, out: Path, name: str) -> list[str]:
    """Write ``fig`` as ``out/name.png`` and ``.svg``; the paths written."""
    written = []
    for ext in FORMATS:
        path = out / f"{name}.{ext}"
        try:
            fig.savefig(path, dpi=110, bbox_inches="tight")
        except OSError as exc:
            raise OutputError(f"cannot write {path}: {exc.strerror or exc}") from None
        written.append(str(path))
    return written
