"""Keys every scenario kind shares: window, max_objects, seed, learners, params, kind."""

from __future__ import annotations

from tests.bad_inputs.case import (
    DELETE,
    INF,
    NAN,
    Case,
    scenario_case,
)


def cases() -> list[Case]:
    c, b = "scenario:common", "simple_example"
    out = []
    for v in (0, -1, 10**6, 1.5, "6", NAN):
        out.append(scenario_case(c, f"window={v!r}", b, ("window",), v))
    out.append(scenario_case(c, "window>max_objects", b, ("window",), 100))
    for v in (0, 10**7, NAN, -5):
        out.append(scenario_case(c, f"max_objects={v!r}", b, ("max_objects",), v))
    for v in (-1, 1.5, "0", True, 2**63):
        out.append(scenario_case(c, f"seed={v!r}", b, ("seed",), v))
    for v in ([], ["c4.5"], "cs-id3", ["cs-id3", "cs-id3"], [1], [[]], [{"a": 1}]):
        out.append(scenario_case(c, f"learners={v!r}", b, ("learners",), v, "learners"))
    p = ("params",)
    for ln, k, v in [
        ("cs-ibl", "d", -1),
        ("cs-ibl", "d", NAN),
        ("cs-ibl", "d", INF),
        ("cs-ibl", "d", "far"),
        ("cs-ibl", "d", True),
        ("cs-ibl", "c", -1),
        ("cs-ibl", "c", NAN),
        ("cs-id3", "c", -1),
        ("cs-id3", "c", NAN),
        ("cs-id3", "tie_tolerance", -5),
        ("cs-id3", "tie_tolerance", NAN),
        ("cs-id3", "tie_tolerance", 2),
        ("cs-id3", "measure", "gini"),
        ("cs-id3", "fallback", "x"),
        ("cs-id3", "identification", 1),
        ("ibl", "k", 3),
        ("id3", "c", 1),
    ]:
        out.append(scenario_case(c, f"params.{ln}.{k}={v!r}", b, (*p, ln, k), v, k))
    out += [
        scenario_case(c, "params unknown learner", b, (*p, "c45"), {}, "c45"),
        scenario_case(c, "params not a table", b, p, 3, "params"),
        scenario_case(c, "description=3", b, ("description",), 3),
        scenario_case(c, "kind unknown", b, ("kind",), "robotic", "kind"),
        scenario_case(c, "kind=3", b, ("kind",), 3, "kind"),
        scenario_case(c, "kind missing", b, ("kind",), DELETE, "kind"),
        scenario_case(c, "unknown top-level key", b, ("colour",), "red", "colour"),
        scenario_case(c, "learners a table", b, ("learners",), {"cs-id3": 1}, "learners"),
        scenario_case(c, "params of a learner not run", b, ("params", "ibl", "k"), 1, "k"),
        scenario_case(c, "window=true", b, ("window",), True, "window"),
        scenario_case(c, "seed=inf", b, ("seed",), INF, "seed"),
        scenario_case(c, "description a list", b, ("description",), ["a"], "description"),
    ]
    bench = "benchmark"
    for key, v in [
        ("domains", [[]]),
        ("domains", ["forest"]),
        ("error_cost_learners", [[]]),
        ("error_cost_learners", ["id3"]),
    ]:
        out.append(scenario_case(c, f"benchmark {key}={v!r}", bench, (key,), v, key))
    return out
