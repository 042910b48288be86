"""The human-readable report of a robot scenario, with the paper's figures beside ours."""

from __future__ import annotations

from hero_sim.task.spec import RobotTask

from .paper import paper_table
from .tables import format_learners


def _per_run(test: dict) -> str:
    """' (per run: 11, 8, 7)' when there are several runs: a mean hides the spread."""
    runs = test.get("per_run") or []
    return f" (per run: {', '.join(str(r) for r in runs)})" if len(runs) > 1 else ""


def _fmt(v, digits=0) -> str:
    if v is None:
        return "-"
    return f"{v:.{digits}f}" if isinstance(v, float) else str(v)


def format_robot(doc: dict, scenario: RobotTask) -> str:
    """The human-readable report of a robot scenario."""
    lines = [f"{scenario.name}: {scenario.description}".rstrip(": ")]
    blocks = doc["learners"]
    if len(blocks) == 1 and len(scenario.start_poses) * scenario.orders == 1:
        lines += _first_run(*next(iter(blocks.items())))
    lines.append("")
    lines.append(
        f"Prior to convergence (window {scenario.window} objects; means over "
        f"{next(iter(blocks.values()))['runs']} runs):"
    )
    lines.append(format_learners(blocks))
    table8 = paper_table("table8")
    if scenario.name == "table8" or set(blocks) <= set(table8) and len(blocks) == 4:
        lines += _beside_table8(blocks, table8)
    for n, b in blocks.items():
        if "test" in b:
            lines += _test_phase(n, b["test"])
        lines += _trees(n, b.get("trees", {}))
    lines += _closing(doc, blocks, bool(scenario.test))
    return "\n".join(lines)


def _first_run(name: str, block: dict) -> list[str]:
    """What the robot did on each object of the first run, and what it learned."""
    lines = ["", f"What the robot did ({name}, first run):"]
    for item in block["trace"]:
        procs = ", ".join(m["feature"] + "=" + _short(m["value"]) for m in item["measured"])
        tries = " -> ".join(
            f"{a['label']} {'ok' if a['success'] else 'failed (' + (a['cause'] or '?') + ')'}"
            for a in item["attempts"]
        )
        lines.append(
            f"  {item['index']:3d} {item['object']:<26} {item['cost']:7.0f} s  "
            f"[{procs or 'nothing measured'}]  {tries or 'no class'}"
        )
    if block.get("learned"):
        lines.append("")
        lines.append("What it learned: " + block["learned"])
    return lines


def _beside_table8(blocks: dict, table8: dict) -> list[str]:
    """Our figures with the paper's Table 8 in brackets."""
    lines = ["", "Table 8 (paper) beside ours:"]
    lines.append(f"  {'measure':<16}" + "".join(f"{n:>18}" for n in blocks))
    for m in ("avg_cost", "total_errors", "examples", "library_size", "total_cost"):
        row = f"  {m:<16}"
        for n in blocks:
            paper = table8.get(n, {}).get(m)
            row += f"{_fmt(blocks[n][m], 0) + ' (' + _fmt(paper) + ')':>18}"
        lines.append(row)
    return lines


def _test_phase(n: str, t: dict) -> list[str]:
    """One learner's test phase: its figures and each test object's attempts."""
    lines = [
        "",
        f"Test phase ({n}): first attempt {_fmt(t['first_attempt_success'], 1)}/"
        f"{t['count']}{_per_run(t)}, overall {_fmt(t['overall_success'], 1)}/"
        f"{t['count']}, {_fmt(t['avg_cost'])} s per object "
        f"(paper: 9/11 first attempt)",
    ]
    for o in t["objects"][: t["count"]]:
        mark = "ok" if o["first_attempt_success"] else ("recovered" if o["success"] else "FAILED")
        lines.append(f"    {o['object']:<30} {mark:<10} {' -> '.join(o['attempts'])}")
    for r in t.get("repeats", []):
        lines.append(
            f"Test objects again, pass {r['pass']} ({n}): first attempt "
            f"{_fmt(r['first_attempt_success'], 1)}/{t['count']}{_per_run(r)}, overall "
            f"{_fmt(r['overall_success'], 1)}/{t['count']}, "
            f"{_fmt(r['avg_cost'])} s per object (the learner kept learning)"
        )
    return lines


def _trees(n: str, trees: dict) -> list[str]:
    """The tree comparison of one learner (I^2/C against I)."""
    lines = []
    for which, tr in trees.items():
        what = (
            "the descriptions it saved"
            if which == "library"
            else "complete descriptions of the training objects"
        )
        lines.append(
            f"Trees on {what} ({n}): I^2/C {_fmt(tr['i2/c'])} s, I only "
            f"{_fmt(tr['i'])} s per object: {_fmt(100 * (tr['reduction'] or 0), 0)}% "
            f"cheaper (paper: at least 30%)"
        )
    return lines


def _closing(doc: dict, blocks: dict, has_test: bool) -> list[str]:
    """The whole-tour cost, the cost after convergence, the files written, the wall time."""
    lines = []
    if "all_features_cost" in doc:
        lines.append(
            f"Measuring every feature would cost {_fmt(doc['all_features_cost'])} s per object "
            f"({doc['all_features_cost'] / 60:.0f} min; paper: over 90 min)"
        )
    after = [
        f"{n} {_fmt(b['asymptotic_avg_cost'])} s ({b['asymptotic_avg_cost'] / 60:.1f} min)"
        for n, b in blocks.items()
        if b.get("asymptotic_avg_cost") is not None
    ]
    if after:
        lines.append(
            "Average cost per object after convergence: "
            + ", ".join(after)
            + (" (paper, CS-HERO: 12 min)" if has_test else "")
        )
    for path in doc.get("libraries", []):
        lines.append(f"example library saved: {path} (continue from it with --library {path})")
    for path in doc.get("recordings", []):
        lines.append(f"recording: {path} (replay it with: rerun {path})")
    w = doc.get("wall_seconds", {})
    if w:
        lines.append(
            f"wall time {w.get('total', 0):.1f} s (physics prepared up front in "
            f"{w.get('prepare', 0):.1f} s)"
        )
    return lines


def _short(v) -> str:
    if isinstance(v, float):
        return f"{v:.1f}"
    return str(v)
