"""Scenario files of kind ``synthetic`` (costs, concept, runs, the grid)."""

from __future__ import annotations

from tests.bad_inputs.case import (
    DELETE,
    INF,
    NAN,
    Case,
    scenario_case,
)


def cases() -> list[Case]:
    c, b, g = "scenario:synthetic", "synthetic_costs", "synthetic"
    out = []
    for v in (INF, NAN, 1e308, -1, "1", True, -INF):
        out.append(scenario_case(c, f"costs.A={v!r}", b, ("costs", "A"), v, "A"))
    out += [
        scenario_case(c, "costs empty", b, ("costs",), {}, "costs"),
        scenario_case(c, "costs not a table", b, ("costs",), 3, "costs"),
        scenario_case(c, "concept empty", b, ("concept",), "", "concept"),
        scenario_case(c, "concept 'A and'", b, ("concept",), "A and", "concept"),
        scenario_case(c, "concept 'A & B'", b, ("concept",), "A & B", "concept"),
        scenario_case(c, "concept=3", b, ("concept",), 3, "concept"),
        scenario_case(c, "concept nested 2000", b, ("concept",), "(" * 900 + "A" + ")" * 900),
        scenario_case(c, "concept 5000 chars", b, ("concept",), " or ".join(["A"] * 1250)),
        scenario_case(c, "concept undefined feature", b, ("concept",), "A and F", "concept"),
        scenario_case(c, "concept missing", b, ("concept",), DELETE, "concept"),
    ]
    for v in (0, -1, 10**12, 1.5, "5", 100_001):
        out.append(scenario_case(c, f"runs={v!r}", b, ("runs",), v, "runs"))
    out.append(
        scenario_case(
            c, "runs work estimate", b, ("runs",), 100_000, "runs", [(("max_objects",), 10_000)]
        )
    )
    for v in ([-1], [65], [0, 0], [], "0", [1.5], [True]):
        out.append(scenario_case(c, f"irrelevant={v!r}", g, ("irrelevant",), v, "irrelevant"))
    for v in ([5], [0], [1, 1], [], [True]):
        out.append(
            scenario_case(
                c, f"cost_conditions={v!r}", g, ("cost_conditions",), v, "cost_conditions"
            )
        )
    out += [
        scenario_case(c, "grid and costs", g, ("costs",), {"A": 1, "B": 1, "C": 1, "D": 1}),
        scenario_case(c, "neither grid nor costs", g, ("irrelevant",), DELETE, "cost_conditions"),
        scenario_case(
            c, "grid work estimate", g, ("runs",), 50_000, "runs", [(("max_objects",), 100_000)]
        ),
    ]
    out += [
        scenario_case(c, "costs.A a list", b, ("costs", "A"), [1], "A"),
        scenario_case(c, "concept 'not'", b, ("concept",), "not", "concept"),
        scenario_case(c, "concept '()'", b, ("concept",), "()", "concept"),
        scenario_case(c, "concept a list", b, ("concept",), ["A", "B"], "concept"),
        scenario_case(c, "runs=true", b, ("runs",), True, "runs"),
    ]
    return out
