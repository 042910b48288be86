"""Properties that hold for every input hypothesis can make: a library survives a save
and load unchanged, every object's record of the Table 1 loop is consistent with what
the probe charged and revealed, and bad arguments to the public API raise cslearn's own
exceptions only."""

from __future__ import annotations

import contextlib
import math
import tempfile
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cslearn import (
    LEARNERS,
    CSLearnError,
    Example,
    Feature,
    Kind,
    Library,
    TableProbe,
    make_learner,
    run_object,
)
from cslearn.checks import check_record

NAMES = st.text(alphabet="ABCDEFGHxyz-?@,", min_size=1, max_size=6)
FINITE = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)


@st.composite
def features(draw: st.DrawFn, min_size: int = 1, max_size: int = 6) -> list[Feature]:
    names = draw(st.lists(NAMES, min_size=min_size, max_size=max_size, unique=True))
    groups = draw(st.lists(st.sampled_from([None, "g1", "g2"]), min_size=len(names)))
    out = []
    for name, group in zip(names, groups):
        kind = draw(st.sampled_from(list(Kind)))
        low = draw(st.floats(-100, 100))
        out.append(
            Feature(
                name,
                kind,
                cost=draw(st.floats(0, 500)),
                group=group,
                error=draw(st.floats(0, 5)),
                low=low,
                high=low + draw(st.floats(0, 100)),
            )
        )
    return out


def value_of(draw: st.DrawFn, f: Feature) -> object:
    if f.kind is Kind.BOOLEAN:
        return draw(st.booleans())
    if f.kind is Kind.NOMINAL:
        return draw(st.sampled_from(["red", "blue", "green"]))
    return draw(st.one_of(FINITE, st.integers(-1000, 1000)))


@st.composite
def libraries(draw: st.DrawFn) -> Library:
    feats = draw(features())
    lib = Library(feats)
    for k in range(draw(st.integers(0, 12))):
        known = [f for f in feats if draw(st.booleans())]
        values = {f.name: value_of(draw, f) for f in known}
        label = draw(st.sampled_from(["Wrap", "Pinch", "Lift"]))
        lib.add(Example(values, label, name=f"o{k}"))
    return lib


@settings(max_examples=60, deadline=None)
@given(libraries())
def test_a_saved_library_loads_unchanged(lib):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "lib.json"
        lib.save(path)
        back = Library.load(path, lib.features)
    assert back.examples == lib.examples
    assert back.features == lib.features
    assert back.classes == lib.classes
    assert np.array_equal(back.codes, lib.codes)
    assert np.array_equal(back.labels, lib.labels)


Table = dict[str, object]


@st.composite
def domains(draw: st.DrawFn) -> tuple[list[Feature], list[tuple[TableProbe, Table]]]:
    """Features and objects with their tables; a value may be None (cannot be measured
    on that object)."""
    feats = draw(features(max_size=5))
    labels = ["Wrap", "Pinch", "Lift"]
    objects = []
    for k in range(draw(st.integers(1, 12))):
        values = {
            f.name: (None if draw(st.integers(0, 9)) == 0 else value_of(draw, f)) for f in feats
        }
        label = draw(st.sampled_from(labels))
        objects.append((TableProbe(feats, values, label, labels, f"o{k}"), values))
    return feats, objects


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(domains(), st.sampled_from(sorted(LEARNERS)))
def test_every_record_is_what_the_probe_charged_and_revealed(domain, name):
    feats, objects = domain
    learner = make_learner(name, feats)
    by_name = {f.name: f for f in feats}
    for k, (probe, table) in enumerate(objects, start=1):
        size = len(learner.library)
        rec = run_object(learner, probe, index=k)
        check_record(learner, probe, rec, size)
        # every value known is the object's own, and none that it lacks
        assert all(table[f] == v for f, v in rec.values.items())
        assert all(table[f] is not None for f in rec.values)
        # a procedure (group) is paid once, at its base cost, by its first measurement
        paid: set[str] = set()
        expected = 0.0
        for m in rec.measurements:
            group = by_name[m.feature].group_key
            expected += 0.0 if group in paid else by_name[m.feature].cost
            paid.add(group)
        assert math.isclose(rec.measure_cost, expected, abs_tol=1e-9)
        assert rec.cost >= 0


JUNK = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**400), 10**400),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8),
    st.lists(st.integers(), max_size=2),
    st.sampled_from(list(Kind)),
    st.sampled_from(["boolean", "numeric", "i2/c", "path", "distance", "nearest", "unknown"]),
)


@settings(max_examples=300, deadline=None)
@given(
    st.fixed_dictionaries(
        {},
        optional={
            "name": JUNK,
            "kind": JUNK,
            "cost": JUNK,
            "group": JUNK,
            "error": JUNK,
            "low": JUNK,
            "high": JUNK,
        },
    )
)
def test_feature_raises_only_cslearn_errors(kwargs):
    kwargs.setdefault("name", "F")
    try:
        f = Feature(**kwargs)
    except CSLearnError:
        return
    assert isinstance(f.name, str) and isinstance(f.kind, Kind)
    assert f.cost >= 0 and math.isfinite(f.cost) and f.low <= f.high


@settings(max_examples=200, deadline=None)
@given(
    features(max_size=3),
    st.lists(
        st.tuples(
            st.dictionaries(st.one_of(NAMES, st.integers()), JUNK, max_size=3),
            JUNK,
        ),
        max_size=4,
    ),
)
def test_library_raises_only_cslearn_errors(feats, rows):
    with contextlib.suppress(CSLearnError):
        Library(feats, [Example(values, label) for values, label in rows])  # type: ignore[arg-type]


@settings(max_examples=300, deadline=None)
@given(
    st.sampled_from(sorted(LEARNERS)),
    st.dictionaries(
        st.sampled_from(sorted({p for cls in LEARNERS.values() for p in cls.PARAMS} | {"zz"})),
        JUNK,
        max_size=3,
    ),
    st.one_of(features(max_size=3), JUNK),
)
def test_learners_raise_only_cslearn_errors(name, params, feats):
    try:
        learner = make_learner(name, feats, **params)
    except CSLearnError:
        return
    probe = TableProbe(learner.features, {}, "Wrap", ["Wrap", "Pinch"])
    rec = run_object(learner, probe)  # a learner that was built runs
    assert rec.correct == "Wrap"
