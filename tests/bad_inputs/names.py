"""Names that are empty, blank or not printable (a newline, a tab, NUL, a terminal escape),
params for a learner not in the run, more objects than the documented bound, and an
empty scenario argument: each refused by key before any work."""

from __future__ import annotations

from tests.bad_inputs.case import Case, bundled, cli_case, scenario_case

BAD_NAMES = {
    "empty": "",
    "blank": "   ",
    "newline": "a\nb",
    "tab": "a\tb",
    "NUL": "a\x00b",
    "ANSI red": "\x1b[31mred\x1b[0m",
    "cursor up": "up\x1b[2A",
    "bell": "ding\x07",
    "201 chars": "x" * 201,
}


def cases() -> list[Case]:
    c, s, q, y = "names", "simple_example", "quickstart", "synthetic_costs"
    out = []
    for label, name in BAD_NAMES.items():
        out.append(
            scenario_case(c, f"class {label}", s, ("objects", "tennis-can", "class"), name, "class")
        )
    for label in ("newline", "ANSI red", "empty", "NUL"):
        out.append(_renamed_object(c, label, BAD_NAMES[label]))
        out.append(_renamed_feature(c, label, BAD_NAMES[label]))
        user = {"name": BAD_NAMES[label], "shape": "can", "diameter": 2.6, "height": 4.8}
        robot = {"kind": "robot", "training": ["soda-can-upright"], "objects": [user]}
        out.append(scenario_case(c, f"[[objects]] name {label}", robot, ("noise",), False, "name"))
        out.append(
            scenario_case(
                c,
                f"description {label}",
                q,
                ("description",),
                BAD_NAMES[label] + "\x1b",
                "description",
            )
        )
        out.append(
            scenario_case(
                c, f"[costs] feature {label}", y, ("costs", BAD_NAMES[label]), 1.0, "costs"
            )
        )
    out.append(scenario_case(c, "group blank", s, ("features", "Depth", "group"), " ", "group"))
    # [params.X] for a learner the run does not have: a typo would be silently ignored.
    out += [
        scenario_case(
            c, "params for id3, run is cs-id3", q, ("params", "id3"), {"tie_tolerance": 0.1}, "id3"
        ),
        scenario_case(
            c,
            "params for cs-ibl, learners cs-id3 only",
            s,
            ("learners",),
            ["cs-id3"],
            "cs-ibl",
            [(("params", "cs-ibl"), {"d": 1.0})],
        ),
        scenario_case(
            c,
            "params for cs-id3-la in quickstart",
            q,
            ("params", "cs-id3-la"),
            {"c": 1.0},
            "cs-id3-la",
        ),
        scenario_case(
            c,
            "synthetic params for ibl, learners id3",
            y,
            ("learners",),
            ["id3"],
            extra=[(("params", "ibl"), {})],
            key="ibl",
        ),
    ]
    # The documented bounds: at most 1000 objects of a simple scenario, 1000 [[objects]].
    simple = bundled(s)
    template = next(iter(simple["objects"].values()))
    many = {f"o{i}": dict(template) for i in range(1001)}
    out.append(
        scenario_case(
            c, "1001 simple objects", simple, ("objects",), many, "objects", [(("order",), ["o0"])]
        )
    )
    cans = [
        {"name": f"can-{i}", "shape": "can", "diameter": 2.6, "height": 4.8} for i in range(1001)
    ]
    robot = {"kind": "robot", "training": ["can-0"], "noise": False}
    out.append(scenario_case(c, "1001 [[objects]]", robot, ("objects",), cans, "objects"))
    out += [
        cli_case(c, "cshero run ''", lambda w: ["run", "", "--no-rrd"], key="scenario"),
        cli_case(c, "cshero run '  '", lambda w: ["run", "  ", "--no-rrd"], key="scenario"),
        cli_case(c, "cshero run '\\n'", lambda w: ["run", "\n", "--no-rrd"], key="scenario"),
    ]
    return out


def _renamed_object(c: str, label: str, name: str) -> Case:
    data = bundled("simple_example")
    first = next(iter(data["objects"]))
    data["objects"] = {(name if k == first else k): v for k, v in data["objects"].items()}
    data["order"] = [name if o == first else o for o in data.get("order", [])]
    return scenario_case(
        c, f"object name {label}", data, ("window",), data.get("window", 6), "objects"
    )


def _renamed_feature(c: str, label: str, name: str) -> Case:
    data = bundled("simple_example")
    first = next(iter(data["features"]))
    data["features"] = {(name if k == first else k): v for k, v in data["features"].items()}
    for o in data["objects"].values():
        o["values"] = {(name if k == first else k): v for k, v in o["values"].items()}
    return scenario_case(
        c, f"feature name {label}", data, ("window",), data.get("window", 6), "features"
    )
