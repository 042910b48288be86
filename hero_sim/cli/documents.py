"""Reading a result document the command line is given (``cshero plot RESULT.json``),
checked before anything uses it.

The file must be a regular file (or ``-``, stdin) of at most :data:`MAX_BYTES`: a FIFO or
a device is refused without being opened for a blocking read, and ``/dev/zero`` is not read
forever. The text must be JSON without ``NaN`` or ``Infinity``, nested at most
:data:`MAX_DEPTH` deep, and the parts a plot reads must have their types: every number a
finite number, every count an integer, every name a string.
"""

from __future__ import annotations

import json
import math
import os
import stat
import sys
from collections.abc import Mapping
from typing import Any

from hero_sim.errors import OutputError

MAX_BYTES = 256 * 1024 * 1024
MAX_DEPTH = 64
STDIN = "-"


def read_document(path: str) -> dict[str, Any]:
    """The result document at ``path`` (``-``: stdin), read and checked.

    Raises:
        OutputError: the file cannot be read, is no regular file, is too large, is not
            JSON, or is not a result document; the message names the file and the key.
    """
    doc = _parse(path, _read(path))
    check_document(doc, path)
    return doc


def _read(path: str) -> bytes:
    if path == STDIN:
        data = sys.stdin.buffer.read(MAX_BYTES + 1)
    else:
        try:
            fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
        except FileNotFoundError:
            raise OutputError(f"{path}: no such result file") from None
        except OSError as exc:
            raise OutputError(f"{path}: cannot be read: {exc.strerror or exc}") from None
        try:
            mode = os.fstat(fd).st_mode
            if stat.S_ISDIR(mode):
                raise OutputError(f"{path}: is a directory; give a result document")
            if not stat.S_ISREG(mode):
                raise OutputError(
                    f"{path}: not a regular file (a FIFO or a device); give a result "
                    "document, or '-' to read stdin"
                )
            with os.fdopen(os.dup(fd), "rb") as f:
                data = f.read(MAX_BYTES + 1)
        except OSError as exc:
            raise OutputError(f"{path}: cannot be read: {exc.strerror or exc}") from None
        finally:
            os.close(fd)
    if len(data) > MAX_BYTES:
        raise OutputError(f"{path}: larger than {MAX_BYTES >> 20} MB; not a result document")
    return data


def _parse(path: str, data: bytes) -> dict[str, Any]:
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise OutputError(f"{path}: not a JSON result document (not UTF-8 text)") from None
    try:
        doc = json.loads(text, parse_constant=_no_constant)
    except json.JSONDecodeError as exc:
        raise OutputError(f"{path}: not a JSON result document: {exc}") from None
    except ValueError as exc:
        raise OutputError(f"{path}: not a JSON result document: {exc}") from None
    except RecursionError:
        raise OutputError(f"{path}: nested too deeply for a result document") from None
    if not isinstance(doc, dict):
        raise OutputError(f"{path}: not a result document (expected a JSON object)")
    if _depth(doc) > MAX_DEPTH:
        raise OutputError(f"{path}: nested deeper than {MAX_DEPTH} levels; not a result document")
    return doc


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a number a result document holds")


def _depth(value: Any) -> int:
    """How deep ``value`` nests (iteratively: a deep document must not overflow here)."""
    deepest, stack = 0, [(value, 1)]
    while stack:
        node, depth = stack.pop()
        deepest = max(deepest, depth)
        if isinstance(node, dict):
            stack.extend((v, depth + 1) for v in node.values())
        elif isinstance(node, list):
            stack.extend((v, depth + 1) for v in node)
    return deepest


# ---------------------------------------------------------------------- the parts plots read
def check_document(doc: Mapping[str, Any], path: str) -> None:
    """Refuse a document whose plotted parts have the wrong types (see the module doc)."""
    where = _Where(path)
    if "scenario" in doc and not isinstance(doc["scenario"], str):
        where.fail("scenario", "must be a string")
    if doc.get("kind") == "benchmark":
        if not isinstance(doc.get("benchmark"), dict) or not isinstance(
            doc.get("error_factors"), list
        ):
            where.fail("benchmark", "must be the benchmark's domains (and error_factors a list)")
        return
    cells = doc.get("cells")
    if cells is not None:
        if not isinstance(cells, list):
            where.fail("cells", "must be a list of grid cells")
        for i, cell in enumerate(cells):
            _check_cell(where, f"cells[{i}]", cell)
    learners = doc.get("learners")
    if learners is not None:
        _check_learners(where, "learners", learners, traced=True)
    if not cells and not any(b.get("trace") for b in (learners or {}).values()):
        raise OutputError(
            f"{path}: the document has nothing to plot: it needs the synthetic grid's "
            "'cells' or learner blocks with a 'trace' (the JSON `cshero run ... --json` "
            "writes)"
        )


class _Where:
    def __init__(self, path: str):
        self.path = path

    def fail(self, key: str, problem: str) -> None:
        raise OutputError(f"{self.path}: {key} {problem}; not a result document cshero wrote")

    def number(self, key: str, value: Any, optional: bool = True) -> None:
        if value is None and optional:
            return
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(key, f"must be a number, not {value!r}"[:200])
        if not math.isfinite(value):
            self.fail(key, f"must be finite, not {value!r}")

    def integer(self, key: str, value: Any) -> None:
        if isinstance(value, bool) or not isinstance(value, int):
            self.fail(key, f"must be an integer, not {value!r}"[:200])

    def table(self, key: str, value: Any) -> Mapping[str, Any]:
        if not isinstance(value, dict):
            self.fail(key, "must be an object")
        return value


def _check_cell(where: _Where, key: str, cell: Any) -> None:
    cell = where.table(key, cell)
    for field in ("irrelevant", "cost_condition"):
        if field not in cell:
            where.fail(f"{key}.{field}", "is missing")
        where.integer(f"{key}.{field}", cell[field])
    where.number(f"{key}.optimal_cost", cell.get("optimal_cost"))
    if "learners" not in cell:
        where.fail(f"{key}.learners", "is missing")
    _check_learners(where, f"{key}.learners", cell["learners"], traced=False)


_METRICS = ("avg_cost", "total_errors", "features_per_example", "asymptotic_avg_cost")


def _check_learners(where: _Where, key: str, learners: Any, traced: bool) -> None:
    for name, block in where.table(key, learners).items():
        block = where.table(f"{key}.{name}", block)
        for metric in _METRICS:
            where.number(f"{key}.{name}.{metric}", block.get(metric))
        if traced and block.get("trace") is not None:
            trace = block["trace"]
            if not isinstance(trace, list):
                where.fail(f"{key}.{name}.trace", "must be a list of objects")
            for i, row in enumerate(trace):
                row = where.table(f"{key}.{name}.trace[{i}]", row)
                at = f"{key}.{name}.trace[{i}]"
                for field in ("index", "cost", "error"):
                    if field not in row:
                        where.fail(f"{at}.{field}", "is missing")
                where.integer(f"{at}.index", row["index"])
                where.number(f"{at}.cost", row["cost"], optional=False)
                if not isinstance(row["error"], bool):
                    where.fail(f"{at}.error", f"must be true or false, not {row['error']!r}"[:200])
