"""Result documents given to ``cshero plot``: files that are no document (a FIFO,
``/dev/zero``, a directory, binary, deep nesting) and documents whose plotted parts have
the wrong types (strings or NaN where numbers belong)."""

from __future__ import annotations

import copy
import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

from tests.bad_inputs.case import DELETE, Case

GRID: dict[str, Any] = {
    "scenario": "synthetic",
    "kind": "synthetic",
    "cells": [
        {
            "irrelevant": 4,
            "cost_condition": 3,
            "optimal_cost": 16.125,
            "learners": {
                "cs-id3": {"avg_cost": 20.5, "total_errors": 3.0, "features_per_example": 1.5},
                "id3": {"avg_cost": 60.0, "total_errors": 1.0, "features_per_example": 4.0},
            },
        }
    ],
}
TRACED: dict[str, Any] = {
    "scenario": "quickstart",
    "kind": "robot",
    "learners": {
        "cs-id3": {
            "avg_cost": 1004.4,
            "asymptotic_avg_cost": 523.9,
            "trace": [
                {"index": 1, "cost": 2713.6, "error": True},
                {"index": 2, "cost": 199.0, "error": False},
            ],
        }
    },
}


def _changed(doc: dict[str, Any], path: tuple, value: Any) -> dict[str, Any]:
    doc = copy.deepcopy(doc)
    node: Any = doc
    for p in path[:-1]:
        node = node[p]
    if value is DELETE:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return doc


def cases() -> list[Case]:
    c = "plot"

    def plot(name: str, write: Callable[[Path], str], key: str | None, expect: str = "error"):
        def make(w: Path) -> list[str]:
            return ["plot", write(w), "--out", str(w / "figures")]

        return Case(c, name, make, key=key, expect=expect)

    def text(name: str, body: str | bytes, key: str = "doc.json", expect: str = "error"):
        def write(w: Path) -> str:
            f = w / "doc.json"
            f.write_bytes(body if isinstance(body, bytes) else body.encode())
            return str(f)

        case = plot(name, write, key, expect)
        case.keep = ("doc.json",)
        return case

    def doc(name: str, base: dict, path: tuple, value: Any, key: str) -> Case:
        return text(name, json.dumps(_changed(base, path, value)), key)

    def fifo(w: Path) -> str:
        os.mkfifo(w / "pipe.json")
        return str(w / "pipe.json")

    cell, block, row = ("cells", 0), ("cells", 0, "learners", "cs-id3"), ("learners", "cs-id3")
    trace = (*row, "trace", 0)
    return [
        text("a grid document (control)", json.dumps(GRID), expect="accept"),
        text("a traced document (control)", json.dumps(TRACED), expect="accept"),
        plot("/dev/zero", lambda w: "/dev/zero", "not a regular file"),
        plot("/dev/null", lambda w: "/dev/null", "not a regular file"),
        plot("a FIFO", fifo, "not a regular file"),
        plot("a directory", lambda w: str(w), "is a directory"),
        plot("a missing file", lambda w: str(w / "none.json"), "no such result file"),
        text("an empty file", "", "not a JSON result document"),
        text("not JSON", "{cells: []}", "not a JSON result document"),
        text("cut short", json.dumps(GRID)[:40], "not a JSON result document"),
        text("binary", b"\x00\xff\xfe\x89PNG" * 50, "not a JSON result document"),
        text("not UTF-8", b'{"scenario": "\xff"}', "UTF-8"),
        text("a JSON list", "[1, 2, 3]", "expected a JSON object"),
        text("a JSON string", '"cells"', "expected a JSON object"),
        text("NaN in a metric", json.dumps(GRID).replace("20.5", "NaN"), "NaN"),
        text("Infinity in a metric", json.dumps(GRID).replace("20.5", "Infinity"), "Infinity"),
        text("-Infinity in a cost", json.dumps(TRACED).replace("2713.6", "-Infinity"), "Infinity"),
        text("nested 100000 deep", "[" * 100_000 + "]" * 100_000, "nested"),
        text("an object nested 100000 deep", '{"a":' * 100_000 + "1" + "}" * 100_000, "nested"),
        text(
            "nested 70 deep",
            json.dumps({"cells": []} | {"x": json.loads("[" * 70 + "]" * 70)}),
            "nested",
        ),
        text("nothing to plot", json.dumps({"scenario": "x", "learners": {}}), "nothing to plot"),
        doc("scenario a number", GRID, ("scenario",), 3, "scenario"),
        doc("cells an object", GRID, ("cells",), {"a": 1}, "cells"),
        doc("cells a string", GRID, ("cells",), "all", "cells"),
        doc("a cell a string", GRID, cell, "cell", "cells[0]"),
        doc("irrelevant a string", GRID, (*cell, "irrelevant"), "4", "irrelevant"),
        doc("irrelevant a float", GRID, (*cell, "irrelevant"), 4.0, "irrelevant"),
        doc("irrelevant true", GRID, (*cell, "irrelevant"), True, "irrelevant"),
        doc("irrelevant missing", GRID, (*cell, "irrelevant"), DELETE, "irrelevant"),
        doc("cost_condition null", GRID, (*cell, "cost_condition"), None, "cost_condition"),
        doc("optimal_cost a string", GRID, (*cell, "optimal_cost"), "16", "optimal_cost"),
        doc("a cell's learners a list", GRID, (*cell, "learners"), ["cs-id3"], "learners"),
        doc("a cell's learners missing", GRID, (*cell, "learners"), DELETE, "learners"),
        doc("a learner block a number", GRID, block, 3, "cs-id3"),
        doc("avg_cost a string", GRID, (*block, "avg_cost"), "20.5", "avg_cost"),
        doc("avg_cost a list", GRID, (*block, "avg_cost"), [20.5], "avg_cost"),
        doc("total_errors true", GRID, (*block, "total_errors"), True, "total_errors"),
        doc(
            "features_per_example an object",
            GRID,
            (*block, "features_per_example"),
            {},
            "features_per_example",
        ),
        doc("learners a list", TRACED, ("learners",), ["cs-id3"], "learners"),
        doc("a traced block a string", TRACED, row, "cs-id3", "cs-id3"),
        doc(
            "asymptotic cost a string",
            TRACED,
            (*row, "asymptotic_avg_cost"),
            "524",
            "asymptotic_avg_cost",
        ),
        doc("trace an object", TRACED, (*row, "trace"), {"0": 1}, "trace"),
        doc("trace a string", TRACED, (*row, "trace"), "1,2,3", "trace"),
        doc("a trace row a number", TRACED, trace, 5, "trace[0]"),
        doc("a trace row's cost missing", TRACED, (*trace, "cost"), DELETE, "cost"),
        doc("a trace row's cost a string", TRACED, (*trace, "cost"), "2713.6", "cost"),
        doc("a trace row's cost null", TRACED, (*trace, "cost"), None, "cost"),
        doc("a trace row's index a string", TRACED, (*trace, "index"), "1", "index"),
        doc("a trace row's index a float", TRACED, (*trace, "index"), 1.5, "index"),
        doc("a trace row's error a string", TRACED, (*trace, "error"), "yes", "error"),
        doc("a trace row's error a number", TRACED, (*trace, "error"), 1, "error"),
    ]
