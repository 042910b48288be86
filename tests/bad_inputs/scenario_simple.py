"""Scenario files of kind ``simple`` (features, objects, order): wrong types, non-finite
and out-of-range numbers, unknown keys and names."""

from __future__ import annotations

from tests.bad_inputs.case import (
    DELETE,
    INF,
    NAN,
    Case,
    scenario_case,
)


def cases() -> list[Case]:
    c, b = "scenario:simple", "simple_example"
    out = []
    bad_numbers = [INF, NAN, -1, 1e308, "100", True, [1]]
    for v in bad_numbers:
        out.append(scenario_case(c, f"cost={v!r}", b, ("features", "Depth", "cost"), v, "cost"))
    for v in (-0.5, NAN, INF, 1e300):
        out.append(scenario_case(c, f"error={v!r}", b, ("features", "Depth", "error"), v))
    out += [
        scenario_case(c, "low>high", b, ("features", "Depth", "low"), 20),
        scenario_case(c, "low=nan", b, ("features", "Depth", "low"), NAN),
        scenario_case(c, "high=-inf", b, ("features", "Depth", "high"), -INF),
        scenario_case(c, "feature kind", b, ("features", "Depth", "kind"), "integer", "kind"),
        scenario_case(c, "feature unknown key", b, ("features", "Depth", "colour"), 1),
        scenario_case(c, "feature not a table", b, ("features", "Depth"), 5, "Depth"),
        scenario_case(c, "features empty", b, ("features",), {}, "features"),
        scenario_case(c, "features not a table", b, ("features",), 3),
        scenario_case(c, "group=3", b, ("features", "Depth", "group"), 3),
    ]
    obj = ("objects", "tennis-can")
    for v in (NAN, INF, -INF, "tall", True, 1e300):
        out.append(scenario_case(c, f"value={v!r}", b, (*obj, "values", "Depth"), v, "Depth"))
    out += [
        scenario_case(c, "boolean value=1", b, (*obj, "values", "Front-Hole?"), 1, "Front-Hole?"),
        scenario_case(c, "boolean value='no'", b, (*obj, "values", "Front-Hole?"), "no"),
        scenario_case(c, "class=3", b, (*obj, "class"), 3, "class"),
        scenario_case(c, "value unknown feature", b, (*obj, "values", "Weight"), 3),
        scenario_case(c, "value missing", b, (*obj, "values", "Depth"), DELETE, "Depth"),
        scenario_case(c, "objects not a table", b, ("objects",), 3),
        scenario_case(
            c, "order empty and cycle empty", b, ("order",), [], "order", [(("cycle",), [])]
        ),
        scenario_case(c, "order unknown object", b, ("order",), ["ghost"], "order[0]"),
        scenario_case(c, "order=[1]", b, ("order",), [1], "order[0]"),
        scenario_case(c, "cycle a string", b, ("cycle",), "tennis-can", "cycle"),
        scenario_case(c, "no objects", b, ("objects",), {}, "objects", [(("order",), DELETE)]),
    ]
    out += [
        scenario_case(c, "cost=-inf", b, ("features", "Depth", "cost"), -INF, "cost"),
        scenario_case(c, "cost a table", b, ("features", "Depth", "cost"), {"a": 1}, "cost"),
        scenario_case(c, "feature name empty", b, ("features", ""), {"kind": "boolean", "cost": 1}),
        scenario_case(c, "value a table", b, (*obj, "values", "Depth"), {"x": 1}, "Depth"),
        scenario_case(c, "class empty", b, (*obj, "class"), "", "class"),
        scenario_case(c, "order of 1001 objects", b, ("order",), ["tennis-can"] * 1001, "order"),
    ]
    return out
