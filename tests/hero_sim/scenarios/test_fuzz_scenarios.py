"""Property-based fuzzing of scenario files and example libraries.

Hypothesis draws malformed inputs from the schema of the keys -- wrong types, non-finite
numbers, values outside a key's bounds, unknown keys, truncated files -- and runs each
through ``hero_sim.cli.main`` in this process. Every one must exit 2 with a single
``cshero: error:`` line naming the key (or the file, for a truncated one) and no traceback.
The work behind the command (physics, learners' runs) is replaced by a sentinel, so an input
accepted by mistake fails the test at once instead of running.
"""

from __future__ import annotations

import importlib.util
import json
import math
import string
import sys
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hero_sim.cli import main
from tests.bad_inputs.case import (
    Reached,
    bundled,
    bundled_labels,
    dump_toml,
    mutate,
    robot_library_doc,
)
from tests.bad_inputs.runner import work_replaced

pytestmark = pytest.mark.slow  # 750 generated inputs through the command line


FUZZ = settings(
    max_examples=250,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
    derandomize=True,  # the same examples on every run: a failure reproduces
    database=None,
)

WORDS = st.text(alphabet=string.ascii_letters + string.digits + " -_.", max_size=8)
NON_FINITE = st.sampled_from([math.nan, math.inf, -math.inf])
FINITE = sys.float_info.max  # a bound meaning "any finite number": only inf and nan are above

# (scenario, key path, type, low, high[, choices]): the schema of the keys under test.
INT, NUM, BOOL, CHOICE, NUMS, INTS, TEXT = "int", "num", "bool", "choice", "nums", "ints", "text"
YAW = "yaw"  # a number, a list of numbers, or "random" (placement_yaw)
SCHEMA = [
    ("simple_example", ("seed",), INT, 0, 2**63 - 1),
    ("simple_example", ("window",), INT, 1, 60),
    ("simple_example", ("max_objects",), INT, 6, 1_000_000),
    ("simple_example", ("features", "Depth", "cost"), NUM, 0, 1e9),
    ("simple_example", ("features", "Width", "error"), NUM, 0, 1e12),
    ("simple_example", ("features", "Height", "low"), NUM, -1e12, 10),
    ("simple_example", ("features", "Height", "high"), NUM, 0, 1e12),
    (
        "simple_example",
        ("features", "Depth", "kind"),
        CHOICE,
        0,
        0,
        {"boolean", "nominal", "numeric"},
    ),
    ("simple_example", ("objects", "tennis-can", "values", "Depth"), NUM, -1e12, 1e12),
    ("simple_example", ("objects", "beer-cup", "values", "Front-Hole?"), BOOL, 0, 0),
    ("simple_example", ("objects", "coffee-cup", "class"), TEXT, 0, 0),
    ("simple_example", ("params", "cs-ibl", "d"), NUM, 0, FINITE),
    ("simple_example", ("params", "cs-ibl", "c"), NUM, 0, math.inf),
    ("simple_example", ("params", "cs-id3", "c"), NUM, 0, math.inf),
    ("simple_example", ("params", "cs-id3", "tie_tolerance"), NUM, 0, 1),
    ("simple_example", ("learners",), CHOICE, 0, 0, {"cs-id3", "id3", "cs-ibl", "ibl"}),
    ("synthetic_costs", ("costs", "A"), NUM, 0, 1e9),
    ("synthetic_costs", ("costs", "E"), NUM, 0, 1e9),
    ("synthetic_costs", ("runs",), INT, 1, 1000),
    ("synthetic_costs", ("window",), INT, 1, 3000),
    ("synthetic_costs", ("concept",), TEXT, 0, 0),
    ("synthetic", ("irrelevant",), INTS, 0, 64),
    ("synthetic", ("cost_conditions",), INTS, 1, 4),
    ("quickstart", ("orders",), INT, 1, 10_000),
    ("quickstart", ("placement_yaw",), YAW, -360, 360),
    ("quickstart", ("start_distances",), NUMS, 0, 240),
    ("quickstart", ("start_orientations",), NUMS, -360, 360),
    ("quickstart", ("noise",), BOOL, 0, 0),
    ("quickstart", ("compare_trees",), BOOL, 0, 0),
    ("quickstart", ("grasp_costs",), CHOICE, 0, 0, {"table5", "ignore"}),
    ("quickstart", ("test_passes",), INT, 1, 1),
    ("quickstart", ("max_objects",), INT, 8, 1_000_000),
    ("quickstart", ("training",), TEXT, 0, 0),
]


def wrong_type(kind: str):
    """Values of another type than ``kind`` takes."""
    lists = st.lists(st.integers(-5, 5), max_size=2)
    tables = st.dictionaries(st.sampled_from(["a", "b"]), st.integers(0, 3), max_size=1)
    if kind == INT:
        return st.one_of(WORDS, st.booleans(), st.floats(allow_nan=True), lists, tables)
    if kind == NUM:
        return st.one_of(WORDS.filter(lambda w: w.strip() != ""), st.booleans(), lists, tables)
    if kind == YAW:
        words = WORDS.filter(lambda w: w.strip() != "" and w != "random")
        return st.one_of(words, st.booleans(), st.just([]), tables)
    if kind == BOOL:
        return st.one_of(WORDS, st.integers(-3, 3), st.floats(allow_nan=False), lists)
    if kind in (NUMS, INTS):
        return st.one_of(WORDS, st.integers(0, 5), st.booleans(), tables)
    return st.one_of(st.integers(-3, 3), st.booleans(), st.floats(allow_nan=False), tables)


def out_of_range(kind: str, low, high, choices=None):
    """Values of the right type outside the key's bounds (or choices)."""
    if kind == INT:
        below = st.integers(-(2**62), low - 1)
        return below if high >= 2**62 else st.one_of(below, st.integers(high + 1, 2**62))
    if kind == YAW:
        return out_of_range(NUM, low, high)
    if kind == NUM:
        below = st.floats(max_value=low, exclude_max=True, allow_nan=False, allow_infinity=False)
        above = st.floats(min_value=high, exclude_min=True, allow_nan=False, allow_infinity=False)
        if math.isinf(high):  # inf is a meaningful value (c = inf: measure everything)
            return st.one_of(st.sampled_from([math.nan, -math.inf]), below)
        if high == FINITE:
            return st.one_of(NON_FINITE, below)
        return st.one_of(NON_FINITE, below, above)
    if kind == CHOICE:
        return WORDS.filter(lambda w: w not in choices)
    if kind == NUMS:
        bad = st.one_of(
            NON_FINITE,
            st.floats(max_value=low, exclude_max=True, allow_nan=False, allow_infinity=False),
            st.floats(min_value=high, exclude_min=True, allow_nan=False, allow_infinity=False),
            WORDS,
            st.booleans(),
        )
        return st.one_of(st.just([]), st.lists(bad, min_size=1, max_size=2))
    if kind == INTS:
        bad = st.one_of(
            st.integers(-100, low - 1),
            st.integers(high + 1, 1000),
            st.booleans(),
            WORDS,
            NON_FINITE,
        )
        return st.one_of(st.just([]), st.lists(bad, min_size=1, max_size=2))
    return st.nothing()


@st.composite
def bad_scenario(draw):
    """(scenario dict, the word the error must name)."""
    entry = draw(st.sampled_from(SCHEMA))
    base, path, kind, low, high = entry[:5]
    choices = entry[5] if len(entry) > 5 else None
    data = bundled(base)
    how = draw(st.sampled_from(["type", "range", "unknown"]))
    if how == "unknown" or (how == "range" and kind in (BOOL, TEXT)):
        name = "zz" + draw(st.text(alphabet=string.ascii_lowercase, min_size=1, max_size=6))
        table = path[:-1] if len(path) > 1 and path[0] != "params" else ()
        if path[0] == "params":
            table = path[:-1]
        if path[0] == "costs":
            table = ()  # a new name under [costs] is one more (irrelevant) feature: valid
        return mutate(data, (*table, name), draw(st.integers(0, 3))), name
    if kind == CHOICE and path == ("learners",):
        value = draw(st.lists(WORDS.filter(lambda w: w not in choices), min_size=1, max_size=2))
    elif how == "type":
        value = draw(wrong_type(kind))
    else:
        value = draw(out_of_range(kind, low, high, choices))
    return mutate(data, path, value), path[-1]


@pytest.fixture
def no_work():
    with work_replaced():
        yield


def run_cli(argv, capsys) -> tuple[object, str]:
    capsys.readouterr()
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    except Reached:
        code = "accepted: reached the work"
    return code, capsys.readouterr().err


def assert_clean(code, err: str, word: str) -> None:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert "Traceback" not in err, err
    assert code == 2, f"exit {code}: {err}"
    assert len(lines) == 1 and lines[0].startswith("cshero: error:"), err
    assert word in lines[0], f"does not name {word!r}: {lines[0]}"


@FUZZ
@given(case=bad_scenario())
def test_malformed_scenarios_are_one_clean_error_naming_the_key(case, capsys, no_work):
    data, word = case
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "fuzz.toml"
        path.write_text(dump_toml(data))
        code, err = run_cli(
            ["run", str(path), "--no-rrd", "--json", str(Path(tmp) / "o.json")], capsys
        )
    assert_clean(code, err, word)


@FUZZ
@given(
    base=st.sampled_from(["simple_example", "synthetic_costs", "synthetic", "quickstart"]),
    where=st.floats(0, 1, exclude_max=True),
    keep=st.integers(0, 20),
)
def test_truncated_scenario_files_name_the_file(base, where, keep, capsys, no_work):
    text = dump_toml(bundled(base))
    quotes = [i for i, ch in enumerate(text) if ch == '"' and text[i - 2 : i] == "= "]
    start = quotes[int(where * len(quotes))]
    end = text.index('"', start + 1)
    cut = text[: start + 1 + min(keep, end - start - 1)]  # inside a string: never valid TOML
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "cut.toml"
        path.write_text(cut)
        code, err = run_cli(["run", str(path), "--no-rrd", "--json", "-"], capsys)
    assert_clean(code, err, "cut.toml")


LIBRARY = robot_library_doc()
NUMERIC = [n for n, v in LIBRARY["examples"][0]["values"].items() if isinstance(v, float)]


@st.composite
def bad_library(draw) -> str:
    doc = json.loads(json.dumps(LIBRARY))
    example = doc["examples"][0]
    how = draw(st.sampled_from(["value", "label", "truncate", "unknown"]))
    if how == "value":
        name = draw(st.sampled_from(NUMERIC))
        example["values"][name] = draw(
            st.one_of(
                st.none(), WORDS, st.booleans(), st.lists(st.integers(), max_size=2), NON_FINITE
            )
        )
        return json.dumps(doc)  # NaN and Infinity as JSON's extension literals
    if how == "label":
        vocabulary = set(bundled_labels())
        example["label"] = draw(
            st.one_of(st.none(), st.integers(), WORDS.filter(lambda w: w not in vocabulary))
        )
        return json.dumps(doc)
    if how == "unknown":
        example["values"]["zz" + draw(st.text(string.ascii_lowercase, min_size=1, max_size=5))] = 1
        return json.dumps(doc)
    text = json.dumps(doc)
    return text[: draw(st.integers(0, len(text) - 1))]


@FUZZ
@given(text=bad_library())
def test_malformed_libraries_are_one_clean_error_naming_the_file(text, capsys, no_work):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "fuzzlib.json"
        path.write_text(text)
        argv = ["run", "quickstart", "--library", str(path), "--no-rrd", "--json", "-"]
        code, err = run_cli(argv, capsys)
    assert_clean(code, err, "fuzzlib.json")
