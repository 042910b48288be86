"""The recorded-domain dataset: its files read back bit for bit, and its probe charges
what the cost model says (state-dependent costs, procedures paid once)."""

from __future__ import annotations

import pytest

from cslearn.domains.recorded import NOTHING_WORKS, RecordedDomain, RecordedObject
from cslearn.errors import LibraryFileError
from cslearn.features import Feature, Kind


def small_domain() -> RecordedDomain:
    # P and Q: one procedure at position p1 (5 s of its own); R: one at p0 (3 s).
    features = [
        Feature("P", Kind.NUMERIC, cost=5.0, group="g1", error=0.3, high=10.0),
        Feature("Q", Kind.BOOLEAN, cost=5.0, group="g1"),
        Feature("R", Kind.NOMINAL, cost=3.0, group="g0"),
    ]
    positions = {"P": "p1", "Q": "p1", "R": "p0"}
    # moves (s): start -> p0 2, -> p1 7; p0 -> p1 4; p1 -> p0 4
    costs = {"s": (12.0, 12.0, 5.0), "p0": (9.0, 9.0, 3.0), "p1": (5.0, 5.0, 7.0)}
    moves = {"s": (2.0, 7.0), "p0": (0.0, 4.0), "p1": (4.0, 0.0)}
    cup = {"P": 0.1 + 0.2, "Q": True, "R": "flat"}
    objects = [
        RecordedObject("cup", cup, frozenset({"Wrap@6in,90deg"}), costs, moves),
        RecordedObject("box", {"P": 7.5, "Q": None, "R": "round"}, frozenset(), costs, moves),
    ]
    labels = ["Wrap@6in,90deg", "Wrap@6in,*", NOTHING_WORKS]
    return RecordedDomain(features, ["p0", "p1"], positions, ["s"], labels, objects)


def test_files_read_back_bit_for_bit(tmp_path):
    d = small_domain()
    d.save(tmp_path / "small")
    e = RecordedDomain.load(tmp_path / "small.csv")
    assert [(f.name, f.kind, f.cost, f.group_key, f.error, f.high) for f in e.features] == [
        (f.name, f.kind, f.cost, f.group_key, f.error, f.high) for f in d.features
    ]
    for name, o in d.objects.items():
        r = e.objects[name]
        assert dict(r.values) == dict(o.values) and r.worked == o.worked
        assert dict(r.feature_costs) == dict(o.feature_costs) and dict(r.moves) == dict(o.moves)
    assert e.objects["cup"].values["P"] == 0.30000000000000004  # repr keeps every bit


def test_probe_charges_from_where_the_robot_stands():
    p = small_domain().probe("cup")
    # from the start: P 5 + 7 (move to p1) = 12, R 3 + 2 = 5
    assert p.cost("P") == 12.0 and p.cost("R") == 5.0
    # after R (robot at p0): P costs 5 + 4 = 9 -- what cost_after says too
    assert p.cost_after("P", ["R"]) == 9.0
    m = p.measure("R")
    assert m.cost == 5.0 and m.values == {"R": "flat"}
    assert p.cost("P") == 9.0 and p.cost("R") == 0.0
    m = p.measure("Q")  # one procedure reveals P and Q; paid once
    assert m.cost == 9.0 and m.values == {"P": 0.30000000000000004, "Q": True}
    assert p.cost("P") == 0.0 and p.measure("P").cost == 0.0
    assert p.cost_after("R", ["P"]) == 0.0  # paid already


def test_classes_that_worked_and_wildcards():
    d = small_domain()
    cup, box = d.probe("cup"), d.probe("box")
    assert cup.attempt("Wrap@6in,90deg") and cup.attempt("Wrap@6in,*")
    assert not cup.attempt(NOTHING_WORKS) and box.attempt(NOTHING_WORKS)
    assert not box.attempt("Wrap@6in,*")
    assert box.measure("P").values == {"P": 7.5, "Q": None}  # not measurable there


def test_bad_files_are_refused_by_name(tmp_path):
    with pytest.raises(LibraryFileError, match="no such dataset file"):
        RecordedDomain.load(tmp_path / "missing")
    d = small_domain()
    d.save(tmp_path / "small")
    (tmp_path / "small.csv").write_text("object,classes,P,Q,R\ncup,,1.0,maybe,flat\n")
    with pytest.raises(LibraryFileError, match="maybe"):
        RecordedDomain.load(tmp_path / "small")
