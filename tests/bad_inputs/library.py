"""Example libraries (``--library``): bad JSON, values, classes, features, versions."""

from __future__ import annotations

import json
from pathlib import Path

from tests.bad_inputs.case import (
    DELETE,
    Case,
    cli_case,
    robot_library_doc,
)


def cases() -> list[Case]:
    c = "library"
    base = robot_library_doc()
    first = base["examples"][0]
    numeric = next(n for n, v in first["values"].items() if isinstance(v, float))
    boolean = next((n for n, v in first["values"].items() if isinstance(v, bool)), None)

    def lib_case(name, doc_or_text, key=None, expect="error"):
        def make(work: Path) -> list[str]:
            f = work / "lib.json"
            if isinstance(doc_or_text, (str, bytes)):
                f.write_bytes(
                    doc_or_text if isinstance(doc_or_text, bytes) else doc_or_text.encode()
                )
            else:
                f.write_text(json.dumps(doc_or_text))
            return [
                "run",
                "quickstart",
                "--library",
                str(f),
                "--no-rrd",
                "--json",
                str(work / "out.json"),
            ]

        return Case(c, name, make, key=key or "lib.json", expect=expect)

    def ex(**changes):
        doc = json.loads(json.dumps(base))
        e = doc["examples"][0]
        for k, v in changes.items():
            if k == "value":
                name, val = v
                e["values"][name] = val
            elif v is DELETE:
                e.pop(k)
            else:
                e[k] = v
        return doc

    text = json.dumps(base)
    out = [
        lib_case("valid library (control)", base, expect="accept"),
        lib_case("value null", ex(value=(numeric, None)), numeric),
        lib_case("value 'tall'", ex(value=(numeric, "tall")), numeric),
        lib_case(
            "value NaN", json.dumps(ex(value=(numeric, "NAN"))).replace('"NAN"', "NaN"), numeric
        ),
        lib_case(
            "value Infinity",
            json.dumps(ex(value=(numeric, "INF"))).replace('"INF"', "Infinity"),
            numeric,
        ),
        lib_case("value a list", ex(value=(numeric, [1])), numeric),
        lib_case("value true for numeric", ex(value=(numeric, True)), numeric),
        lib_case("unknown feature", ex(value=("Colour", 1)), "Colour"),
        lib_case("unknown class", ex(label="Tall-Grasp"), "Tall-Grasp"),
        lib_case("label null", ex(label=None), "label"),
        lib_case("label missing", ex(label=DELETE), "label"),
        lib_case("label 3", ex(label=3), "label"),
        lib_case("values a list", ex(values=[1, 2]), "values"),
        lib_case("example a string", {**base, "examples": ["x"]}, "example 0"),
        lib_case(
            "examples missing", {k: v for k, v in base.items() if k != "examples"}, "examples"
        ),
        lib_case(
            "features missing", {k: v for k, v in base.items() if k != "features"}, "features"
        ),
        lib_case("other features", {**base, "features": base["features"][:3]}, "features"),
        lib_case(
            "feature cost NaN",
            text.replace('"cost": ' + json.dumps(base["features"][0]["cost"]), '"cost": NaN', 1),
            "feature 0",
        ),
        lib_case("version 2", {**base, "version": 2}, "version"),
        lib_case("format other", {**base, "format": "x"}, "format"),
        lib_case("not JSON", "{not json", "JSON"),
        lib_case("truncated", text[: len(text) // 2], "JSON"),
        lib_case("empty file", "", "JSON"),
        lib_case("a JSON list", "[1, 2]", "format"),
        lib_case("binary", b"\xff\xfe\x00", "lib.json"),
        lib_case("deeply nested", "[" * 100_000 + "]" * 100_000, "lib.json"),
    ]
    out += [
        lib_case("examples a number", {**base, "examples": 3}, "examples"),
        lib_case("an example's values null", ex(values=None), "values"),
        lib_case("features a string", {**base, "features": "all"}, "features"),
        lib_case(
            "an object nested 100000 deep", '{"a":' * 100_000 + "1" + "}" * 100_000, "lib.json"
        ),
    ]
    for name, target in (("/dev/zero", "/dev/zero"), ("/dev/null", "/dev/null")):
        out.append(
            cli_case(
                c,
                f"library {name}",
                lambda w, t=target: [
                    "run",
                    "quickstart",
                    "--library",
                    t,
                    "--no-rrd",
                    "--json",
                    str(w / "o.json"),
                ],
                key="--library",
            )
        )
    if boolean:
        out.append(lib_case("boolean value 'yes'", ex(value=(boolean, "yes")), boolean))
    out.append(
        cli_case(
            c,
            "library missing file",
            lambda w: [
                "run",
                "quickstart",
                "--library",
                str(w / "no.json"),
                "--no-rrd",
                "--json",
                str(w / "o.json"),
            ],
            key="--library",
        )
    )
    out.append(
        cli_case(
            c,
            "library a directory",
            lambda w: [
                "run",
                "quickstart",
                "--library",
                str(w),
                "--no-rrd",
                "--json",
                str(w / "o.json"),
            ],
            key="--library",
        )
    )
    return out
