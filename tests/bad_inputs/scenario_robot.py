"""Scenario files of kind ``robot`` (orders, placements, object sets, user [[objects]])."""

from __future__ import annotations

from tests.bad_inputs.case import (
    DELETE,
    INF,
    NAN,
    Case,
    scenario_case,
)


def cases() -> list[Case]:
    c, b = "scenario:robot", "quickstart"
    out = []
    for v in (0, 10**12, 1.5, "1", -3):
        out.append(scenario_case(c, f"orders={v!r}", b, ("orders",), v, "orders"))
    out.append(
        scenario_case(
            c,
            "orders work estimate",
            b,
            ("orders",),
            5000,
            "orders",
            [(("max_objects",), 100_000), (("window",), 8)],
        )
    )
    for v in (INF, NAN, 1e300, "0", 400, True):
        out.append(scenario_case(c, f"placement_yaw={v!r}", b, ("placement_yaw",), v))
    for v in ([], [NAN], [INF], [-5], [1000], "35", [3], [35] * 65, [True]):
        out.append(
            scenario_case(
                c, f"start_distances={str(v)[:20]}", b, ("start_distances",), v, "start_distances"
            )
        )
    for v in ([NAN], [720], [-INF], ["north"]):
        out.append(
            scenario_case(
                c, f"start_orientations={v!r}", b, ("start_orientations",), v, "start_orientations"
            )
        )
    out += [
        scenario_case(c, "noise='yes'", b, ("noise",), "yes"),
        scenario_case(c, "noise=1", b, ("noise",), 1),
        scenario_case(c, "grasp_costs='free'", b, ("grasp_costs",), "free"),
        scenario_case(c, "training=[]", b, ("training",), [], "training"),
        scenario_case(c, "training set unknown", b, ("training",), "everything", "training"),
        scenario_case(c, "training unknown slug", b, ("training",), ["ghost"], "training[0]"),
        scenario_case(c, "training=[1]", b, ("training",), [1], "training[0]"),
        scenario_case(c, "training=3", b, ("training",), 3, "training"),
        scenario_case(
            c, "training 1001 items", b, ("training",), ["soda-can-upright"] * 1001, "training"
        ),
        scenario_case(c, "training missing", b, ("training",), DELETE, "training"),
        scenario_case(c, "test set unknown", b, ("test",), "nope", "test"),
        scenario_case(c, "test_passes=0", b, ("test_passes",), 0),
        scenario_case(c, "test_passes=101", b, ("test_passes",), 101, extra=[(("test",), "test")]),
        scenario_case(c, "test_passes=2 without test", b, ("test_passes",), 2),
        scenario_case(c, "test_passes=1.5", b, ("test_passes",), 1.5),
        scenario_case(c, "compare_trees='yes'", b, ("compare_trees",), "yes"),
        scenario_case(c, "window=0", b, ("window",), 0),
        scenario_case(c, "max_objects=0", b, ("max_objects",), 0),
        scenario_case(c, "params.cs-id3.c=nan", b, ("params", "cs-id3", "c"), NAN, "c"),
        scenario_case(c, "unknown key", b, ("colour",), 1, "colour"),
    ]
    good = {"name": "squat", "shape": "can", "diameter": 2.5, "height": 5.0}
    for name, changes, key in [
        ("shape sphere", {"shape": "sphere"}, "shape"),
        ("diameter nan", {"diameter": NAN}, "diameter"),
        ("height inf", {"height": INF}, "height"),
        ("height 1e300", {"height": 1e300}, "height"),
        ("name missing", {"name": DELETE}, "name"),
        ("name clashes", {"name": "soda-can-upright"}, "name"),
        ("mass -1", {"mass": -1}, "mass"),
        ("unknown key", {"colour": "red"}, "colour"),
        ("facing nan", {"facing": NAN}, "facing"),
        ("placement", {"placement": "floating"}, "placement"),
    ]:
        obj = dict(good)
        for k, v in changes.items():
            if v is DELETE:
                obj.pop(k)
            else:
                obj[k] = v
        out.append(scenario_case(c, f"[[objects]] {name}", b, ("objects",), [obj], key))
    out.append(scenario_case(c, "objects not an array", b, ("objects",), 3, "objects"))
    out += [
        scenario_case(c, "orders=true", b, ("orders",), True, "orders"),
        scenario_case(c, "noise a table", b, ("noise",), {"sonar": True}, "noise"),
        scenario_case(c, "placement_yaw 'randm'", b, ("placement_yaw",), "randm", "placement_yaw"),
        scenario_case(c, "placement_yaw []", b, ("placement_yaw",), [], "placement_yaw"),
        scenario_case(
            c, "start_orientations []", b, ("start_orientations",), [], "start_orientations"
        ),
        scenario_case(
            c,
            "[[objects]] size of two",
            b,
            ("objects",),
            [{"name": "b", "shape": "box", "size": [2.0, 3.0]}],
            "size",
        ),
        scenario_case(
            c,
            "[[objects]] material unknown",
            b,
            ("objects",),
            [{**good, "material": "steel"}],
            "material",
        ),
        scenario_case(
            c, "[[objects]] wall too thick", b, ("objects",), [{**good, "wall": 1.5}], "wall"
        ),
    ]
    return out
