"""Property-based fuzzing of the result documents ``cshero plot`` reads: hypothesis puts
JSON values of every type (and the NaN and Infinity literals) at the keys a plot reads of
a valid grid or traced document, or cuts and nests the text. Every document is either
plotted or refused with one ``cshero: error:`` line, exit 2, and no traceback; a value of
the right type is plotted."""

from __future__ import annotations

import contextlib
import io
import json
import math
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hero_sim.cli import main
from tests.bad_inputs.case import Reached
from tests.bad_inputs.documents import GRID, TRACED, _changed
from tests.bad_inputs.runner import work_replaced

pytestmark = pytest.mark.slow  # 600 generated documents through the command line

FUZZ = settings(
    max_examples=300,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
    derandomize=True,
    database=None,
)
JSON = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(2**70), 2**70)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=6),
    lambda inner: (
        st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=4), inner, max_size=3)
    ),
    max_leaves=8,
)
# (base document, key path, what a valid value is)
NUMBER, REQUIRED, INTEGER, BOOLEAN = "number", "required number", "integer", "boolean"
PLACES = [
    (GRID, ("cells", 0, "irrelevant"), INTEGER),
    (GRID, ("cells", 0, "cost_condition"), INTEGER),
    (GRID, ("cells", 0, "optimal_cost"), NUMBER),
    (GRID, ("cells", 0, "learners", "cs-id3", "avg_cost"), NUMBER),
    (GRID, ("cells", 0, "learners", "id3", "total_errors"), NUMBER),
    (GRID, ("cells", 0, "learners", "cs-id3", "features_per_example"), NUMBER),
    (GRID, ("cells", 0, "learners"), None),
    (GRID, ("cells", 0), None),
    (GRID, ("cells",), None),
    (GRID, ("scenario",), None),
    (TRACED, ("learners", "cs-id3", "trace", 0, "cost"), REQUIRED),
    (TRACED, ("learners", "cs-id3", "trace", 1, "index"), INTEGER),
    (TRACED, ("learners", "cs-id3", "trace", 0, "error"), BOOLEAN),
    (TRACED, ("learners", "cs-id3", "asymptotic_avg_cost"), NUMBER),
    (TRACED, ("learners", "cs-id3", "trace"), None),
    (TRACED, ("learners",), None),
]


def valid(kind: str | None, value: object) -> bool | None:
    """Whether ``value`` is of the kind the key takes (None: not decided here)."""
    if kind == BOOLEAN:
        return isinstance(value, bool)
    if kind == INTEGER:
        return isinstance(value, int) and not isinstance(value, bool)
    if kind in (NUMBER, REQUIRED):
        if value is None:
            return kind == NUMBER  # an optional figure: null is drawn as a gap
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
        return ok and math.isfinite(value)
    return None


def plot(text: str) -> tuple[object, str]:
    err = io.StringIO()
    with tempfile.TemporaryDirectory() as tmp, work_replaced():
        path = Path(tmp) / "doc.json"
        path.write_text(text)
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            try:
                code = main(["plot", str(path), "--out", str(Path(tmp) / "figs")])
            except SystemExit as exc:
                code = exc.code
            except Reached:
                code = "plotted"
    return code, err.getvalue()


def assert_answered(code: object, err: str) -> None:
    assert "Traceback" not in err, err
    if code != "plotted":
        lines = [ln for ln in err.splitlines() if ln.strip()]
        assert code == 2 and len(lines) == 1 and lines[0].startswith("cshero: error:"), err


@FUZZ
@given(place=st.sampled_from(PLACES), value=JSON)
def test_any_value_at_a_plotted_key_is_plotted_or_one_clean_error(place, value):
    base, path, kind = place
    code, err = plot(json.dumps(_changed(base, path, value)))
    assert_answered(code, err)
    expected = valid(kind, value)
    if expected is True:
        assert code == "plotted", err
    elif expected is False:
        text = json.dumps(value)
        literal = "NaN" in text or "Infinity" in text  # refused as JSON, before the keys
        assert code == 2 and (literal or str(path[-1]) in err), err


@FUZZ
@given(
    base=st.sampled_from([GRID, TRACED]),
    cut=st.floats(0.0, 1.0),
    depth=st.integers(0, 3000),
)
def test_cut_or_deeply_nested_documents_are_one_clean_error(base, cut, depth):
    text = json.dumps(base)
    text = text[: int(cut * len(text))] if cut < 1.0 else "[" * depth + text + "]" * depth
    code, err = plot(text)
    assert_answered(code, err)
    if cut < 1.0 or depth > 0:
        assert code == 2, err
