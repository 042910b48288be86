"""Controls: valid inputs that must reach the work, so the catalogue cannot pass by
refusing everything."""

from __future__ import annotations

from tests.bad_inputs.case import (
    INF,
    Case,
    scenario_case,
)


def cases() -> list[Case]:
    c = "control"
    return [
        scenario_case(c, "simple_example copy", "simple_example", ("seed",), 1, expect="accept"),
        scenario_case(c, "synthetic_costs copy", "synthetic_costs", ("seed",), 1, expect="accept"),
        scenario_case(c, "quickstart copy", "quickstart", ("seed",), 1, expect="accept"),
        scenario_case(
            c, "cs-id3 c = inf", "simple_example", ("params", "cs-id3", "c"), INF, expect="accept"
        ),
    ]
