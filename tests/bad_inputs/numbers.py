"""Numbers a float cannot hold, or that are not finite, wherever a scenario or a library
holds a number: every one goes through hero_sim.readers.read_number and is refused by key."""

from __future__ import annotations

import json
from pathlib import Path

from tests.bad_inputs.case import Case, robot_library_doc, scenario_case, text_case

HUGE = 10**400  # 400 digits: float() raises OverflowError
USER_CAN = {"name": "my-can", "shape": "can", "diameter": 2.6, "height": 4.8}


def _robot_with_object(**changes) -> dict:
    obj = dict(USER_CAN, **changes)
    return {"kind": "robot", "training": ["my-can"], "noise": False, "objects": [obj]}


def cases() -> list[Case]:
    c, q, s, y, g = "numbers", "quickstart", "simple_example", "synthetic_costs", "synthetic"
    out = []
    for key in ("placement_yaw", "placement_offset_in", "orders", "test_passes", "seed"):
        out.append(scenario_case(c, f"{key}=400 digits", q, (key,), HUGE, key))
        out.append(scenario_case(c, f"{key}=-400 digits", q, (key,), -HUGE, key))
    for key in ("start_distances", "start_orientations"):
        out.append(scenario_case(c, f"{key}=[400 digits]", q, (key,), [HUGE], key))
    out.append(scenario_case(c, "placement_yaw=[0, 400 digits]", q, ("placement_yaw",), [0, HUGE]))
    for key in ("window", "max_objects"):
        out.append(scenario_case(c, f"simple {key}=400 digits", s, (key,), HUGE, key))
    for field in ("cost", "low", "high", "error"):
        out.append(
            scenario_case(c, f"feature {field}=400 digits", s, ("features", "Depth", field), HUGE)
        )
    out.append(
        scenario_case(
            c, "object value=400 digits", s, ("objects", "tennis-can", "values", "Depth"), HUGE
        )
    )
    out.append(scenario_case(c, "costs.A=400 digits", y, ("costs", "A"), HUGE, "A"))
    out.append(scenario_case(c, "runs=400 digits", y, ("runs",), HUGE, "runs"))
    out.append(scenario_case(c, "irrelevant=[400 digits]", g, ("irrelevant",), [HUGE]))
    out.append(scenario_case(c, "cs-ibl d=400 digits", s, ("params", "cs-ibl", "d"), HUGE, "d"))
    for field in ("diameter", "height", "facing", "mass", "wall"):
        out.append(
            scenario_case(
                c,
                f"[[objects]] {field}=400 digits",
                _robot_with_object(),
                ("objects",),
                [dict(USER_CAN, **{field: HUGE})],
                field,
            )
        )
    out.append(
        scenario_case(
            c,
            "[[objects]] size=[400 digits]",
            _robot_with_object(),
            ("objects",),
            [{"name": "my-box", "shape": "box", "size": [3, 3, HUGE]}],
            "size",
        )
    )
    for text, key in (
        ("placement_yaw = 1e400", "placement_yaw"),  # TOML reads it as inf
        ("placement_offset_in = -1e400", "placement_offset_in"),
        ("orders = 0x7fffffffffffffffffff", "orders"),
        ("start_distances = [1e-400]", "start_distances"),  # 0.0: inside every object
    ):
        out.append(
            text_case(
                c, text, f'kind = "robot"\ntraining = ["soda-can-upright"]\n{text}\n', key=key
            )
        )
    out += _library_cases(c)
    return out


def _library_cases(c: str) -> list[Case]:
    """Library values a float cannot hold, or far outside their feature's range."""
    base = robot_library_doc()
    numeric = next(n for n, v in base["examples"][0]["values"].items() if isinstance(v, float))

    def lib_case(name: str, text: str, key: str) -> Case:
        def make(work: Path) -> list[str]:
            f = work / "lib.json"
            f.write_text(text)
            return [
                "run",
                "quickstart",
                "--library",
                str(f),
                "--no-rrd",
                "--json",
                str(work / "o.json"),
            ]

        return Case(c, name, make, key=key)

    out = []
    marked = json.loads(json.dumps(base))
    marked["examples"][0]["values"][numeric] = "__VALUE__"
    text = json.dumps(marked)
    for label, literal in (
        ("400 digits", "9" * 400),
        ("-400 digits", "-" + "9" * 400),
        ("1e308", "1e308"),
        ("-1e12", "-1e12"),
        ("1e999", "1e999"),
    ):
        doc = text.replace('"__VALUE__"', literal)
        out.append(lib_case(f"library value {label}", doc, numeric.split("@")[0]))
    return out
