"""Work estimates that count everything: a synthetic run's exact optimum over a concept of
many features, and cost conditions that are not the paper's integers."""

from __future__ import annotations

from tests.bad_inputs.case import Case, scenario_case

TWELVE = " or ".join(f"({a} and {b})" for a, b in zip("ACEGIK", "BDFHJL"))
COSTS12 = {n: 1.0 + i for i, n in enumerate("ABCDEFGHIJKL")}


def cases() -> list[Case]:
    c, y, g = "work", "synthetic_costs", "synthetic"
    big = [(("concept",), TWELVE), (("costs",), COSTS12)]
    out = [
        # 12 concept features: each run's optimum is a dynamic program over 3^12 states.
        scenario_case(
            c,
            "12-feature optimum x 100000 runs",
            y,
            ("runs",),
            100_000,
            "runs",
            big + [(("max_objects",), 5), (("window",), 1)],
        ),
        scenario_case(
            c,
            "12-feature optimum x 30000 runs",
            y,
            ("runs",),
            30_000,
            "runs",
            big + [(("max_objects",), 1), (("window",), 1)],
        ),
        scenario_case(
            c,
            "12-feature grid concept x 20000 runs",
            g,
            ("runs",),
            20_000,
            "runs",
            [(("concept",), TWELVE), (("max_objects",), 2), (("window",), 1)],
        ),
        scenario_case(
            c,
            "12-feature optimum x 50 runs (control)",
            y,
            ("runs",),
            50,
            "runs",
            big + [(("max_objects",), 5), (("window",), 1)],
            expect="accept",
        ),
    ]
    for v in ([1.0], [2.5], [1, 2.0], ["1"], [4.0], [0.5]):
        out.append(
            scenario_case(
                c, f"cost_conditions={v!r}", g, ("cost_conditions",), v, "cost_conditions"
            )
        )
    return out
