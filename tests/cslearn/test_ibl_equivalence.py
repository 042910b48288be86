"""The vectorised CS-IBL decides exactly like its plain step-by-step formulation
(tests/cslearn/plain_cs_ibl.py) on random domains: partial libraries, unavailable values,
tied costs and distances, numeric clusters that merge, excluded classes after failed
attempts, several classes working on one object, and every parameter."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cslearn import Example, Feature, Kind, TableProbe, make_learner, run_object
from cslearn.probe import Attempt
from tests.cslearn.plain_cs_ibl import PlainCSIBL

LABELS = ["Wrap", "Pinch", "Lift"]
GRID = [0.0, 0.5, 1.0, 1.2, 3.0, 7.5]  # coarse, so that distances tie and clusters merge


class WorksProbe(TableProbe):
    """A table probe on which every class of ``works`` succeeds and is reported."""

    def __init__(self, feats, values, works, name):
        super().__init__(feats, values, works[0], LABELS, name)
        self.works = frozenset(works)

    def attempt(self, label: str) -> Attempt:
        ok = label in self.works
        return Attempt(label, ok, works=self.works - {label} if ok else frozenset())


@st.composite
def features(draw: st.DrawFn) -> list[Feature]:
    out = []
    for k in range(draw(st.integers(1, 6))):
        kind = draw(st.sampled_from(list(Kind)))
        out.append(
            Feature(
                f"f{k}",
                kind,
                cost=draw(st.sampled_from([0.0, 1.0, 1.0, 2.0, 5.0])),
                group=draw(st.sampled_from([None, None, "g1", "g2"])),
                error=draw(st.sampled_from([0.0, 0.3, 1.0])),
                high=draw(st.sampled_from([1.0, 4.0, 10.0])),
            )
        )
    return out


def value(draw: st.DrawFn, f: Feature) -> object:
    if f.kind is Kind.BOOLEAN:
        return draw(st.booleans())
    if f.kind is Kind.NOMINAL:
        return draw(st.sampled_from(["red", "blue", "green"]))
    return draw(st.sampled_from(GRID))


@st.composite
def runs(draw: st.DrawFn):
    feats = draw(features())
    several = draw(st.booleans())
    start = []
    for k in range(draw(st.integers(0, 15))):
        known = [f for f in feats if draw(st.integers(0, 2)) > 0]
        label = draw(st.sampled_from(LABELS))
        works = frozenset(draw(st.sets(st.sampled_from(LABELS), max_size=2))) if several else None
        start.append(
            Example({f.name: value(draw, f) for f in known}, label, f"s{k}", works or frozenset())
        )
    objects = []
    for k in range(draw(st.integers(1, 12))):
        values = {f.name: (None if draw(st.integers(0, 7)) == 0 else value(draw, f)) for f in feats}
        n_works = draw(st.integers(1, 2)) if several else 1
        works = draw(st.lists(st.sampled_from(LABELS), min_size=n_works, max_size=n_works))
        objects.append((values, list(dict.fromkeys(works)), f"o{k}"))
    params = {
        "d": draw(st.sampled_from([0.0, 0.0, 0.2, 0.5, 1.0])),
        "c": draw(st.sampled_from([0.0, 0.0, 0.3, 1.0, float("inf")])),
        "error_cost": draw(st.sampled_from([None, 3.0])),
    }
    return feats, start, objects, params


def decisions(rec):
    return (
        rec.predicted,
        rec.correct,
        [(m.feature, m.value, m.cost) for m in rec.measurements],
        [(a.label, a.success, a.guessed) for a in rec.attempts],
        rec.saved,
        rec.library_size,
    )


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(runs())
def test_vectorised_cs_ibl_decides_as_the_plain_one(run):
    feats, start, objects, params = run
    fast = make_learner("cs-ibl", feats, **params)
    plain = PlainCSIBL(feats, **params)
    for e in start:
        fast.library.add(e)
        plain.library.add(e)
    for k, (values, works, name) in enumerate(objects, start=1):
        a = run_object(fast, WorksProbe(feats, values, works, name), index=k)
        b = run_object(plain, WorksProbe(feats, values, works, name), index=k)
        assert decisions(a) == decisions(b)
    assert fast.library.examples == plain.library.examples


def test_vectorised_cs_ibl_decides_as_the_plain_one_on_a_larger_library():
    """Hundreds of examples (numeric clusters merging as they come), objects drawn from
    the same source: the cases the small random domains rarely reach (many blocking
    examples, long measurement sequences)."""
    rng = np.random.default_rng(5)
    feats = [Feature(f"b{k}", Kind.BOOLEAN, cost=float(1 + k % 3)) for k in range(6)]
    feats += [Feature(f"n{k}", Kind.NOMINAL, cost=2.0, group=f"g{k % 2}") for k in range(4)]
    feats += [Feature(f"x{k}", Kind.NUMERIC, cost=3.0, error=0.3, high=10.0) for k in range(4)]

    def draw_values():
        out = {}
        for f in feats:
            if f.kind is Kind.BOOLEAN:
                out[f.name] = bool(rng.integers(2))
            elif f.kind is Kind.NOMINAL:
                out[f.name] = f"v{rng.integers(3)}"
            else:
                out[f.name] = float(rng.integers(0, 21)) / 2
        return out

    def label_of(v):
        return LABELS[(int(v["b0"]) + int(v["b1"]) * 2 + (v["x0"] > 5)) % 3]

    fast = make_learner("cs-ibl", feats)
    plain = PlainCSIBL(feats)
    for k in range(300):
        v = draw_values()
        known = {n: x for n, x in v.items() if rng.random() < 0.5}
        fast.library.add(Example(known, label_of(v), f"s{k}"))
        plain.library.add(Example(known, label_of(v), f"s{k}"))
    for k in range(60):
        v = draw_values()
        if rng.random() < 0.2:
            v[f"x{rng.integers(4)}"] = None
        works = [label_of({**v, "x0": v["x0"] or 0.0})]
        a = run_object(fast, WorksProbe(feats, v, works, f"o{k}"), index=k + 1)
        b = run_object(plain, WorksProbe(feats, v, works, f"o{k}"), index=k + 1)
        assert decisions(a) == decisions(b)
