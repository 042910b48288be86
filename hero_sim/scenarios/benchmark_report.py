"""The benchmark's report: its tables, and where each learner beats ID3 and CS-ID3."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

DOMAIN_TITLES = {
    "grid": "(a) the paper's synthetic grid",
    "dnf": "(b) random DNF concepts (cslearn.domains.dnf)",
    "robot": "(c) the robot domain (recorded descriptions)",
}
BASELINES = ("id3", "cs-id3")


def statements(summary: Mapping[str, Mapping[str, Any]], learners: Sequence[str]) -> list[dict]:
    """For every domain, error factor and learner: whether its normalised total cost is
    below each baseline's (ID3, greedy CS-ID3), and whether the 95 % intervals are apart."""
    out = []
    for domain, block in summary.items():
        for base in BASELINES:
            if base not in block:
                continue
            for ln in learners:
                if ln == base or ln not in block:
                    continue
                for f, cell in block[ln].items():
                    other = block[base][f]
                    a, b = cell["normalised"], other["normalised"]
                    apart = abs(a - b) > cell["ci95"] + other["ci95"]
                    out.append(
                        {
                            "domain": domain,
                            "factor": f,
                            "learner": ln,
                            "against": base,
                            "cheaper": a < b,
                            "apart": bool(apart),
                        }
                    )
    return out


def wins(stmts: Sequence[Mapping[str, Any]], ln: str, base: str, domain: str) -> str:
    """``"factors where cheaper (apart) / where dearer (apart)"`` for one pair."""
    mine = [
        s for s in stmts if s["learner"] == ln and s["against"] == base and s["domain"] == domain
    ]
    cheap = [s["factor"] + ("*" if s["apart"] else "") for s in mine if s["cheaper"]]
    dear = [s["factor"] + ("*" if s["apart"] else "") for s in mine if not s["cheaper"]]
    return f"cheaper at {', '.join(cheap) or '-'}; dearer at {', '.join(dear) or '-'}"


def format_benchmark(scenario: Any, summary: Mapping[str, Any], stmts: Sequence[Any]) -> str:
    """The text ``cshero run`` prints: a table per domain, then the comparisons."""
    factors = [f"{k:g}" for k in scenario.error_factors]
    parts = [
        f"{scenario.name}: {scenario.description}".rstrip(": "),
        f"Turney's protocol: {scenario.runs} runs x {scenario.train_objects} training and "
        f"{scenario.test_objects} test objects; average total cost (tests + error cost) / "
        "standard cost, mean over runs +- 95 % CI; error cost = factor x mean test cost",
    ]
    for domain, block in summary.items():
        parts += ["", DOMAIN_TITLES.get(domain, domain)]
        parts.append(f"{'learner':<10}" + "".join(f"{f:>15}" for f in factors))
        for ln, cells in block.items():
            row = "".join(
                f"{cells[f]['normalised']:>8.3f} +-{cells[f]['ci95']:<5.3f}" for f in factors
            )
            parts.append(f"{ln:<10}{row}")
    parts += ["", "against ID3 and CS-ID3 (factor*: the 95 % intervals are apart)"]
    for domain, block in summary.items():
        for base in BASELINES:
            for ln in block:
                if ln != base and base in block:
                    said = wins(stmts, ln, base, domain)
                    parts.append(f"{domain:<6} {ln:<10} vs {base:<7} {said}")
    return "\n".join(parts)
