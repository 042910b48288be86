"""Examples that carry the set of classes seen to work on them: what a leaf predicts,
what conflicts, how the library saves them, and that one class per example changes
nothing."""

from __future__ import annotations

import numpy as np

from cslearn import (
    CSIBL,
    CSID3,
    IBL,
    LEARNERS,
    Attempt,
    Example,
    Feature,
    Kind,
    Library,
    TableProbe,
    make_learner,
    run_object,
)
from cslearn.library import majority
from cslearn.tree import build_tree, signature

FEATS = [Feature("Height", Kind.NUMERIC, cost=1.0, error=0.2, high=10), Feature("Round")]


def test_a_leaf_takes_a_class_that_works_for_all_its_examples():
    # One object saved twice under the two grasps that pick it up; the second saw both
    # work. Without the set the two examples contradict each other.
    lib = Library(FEATS)
    lib.add(Example({"Height": 4.8, "Round": True}, "Wrap", "can"))
    lib.add(Example({"Height": 4.8, "Round": True}, "Grip", "can", works=frozenset({"Wrap"})))
    lib.add(Example({"Height": 9.0, "Round": False}, "Pinch", "box"))
    assert lib.multiple
    assert list(np.array(lib.classes)[lib.common(np.array([0, 1]))]) == ["Wrap"]
    tree = build_tree(lib, LEARNERS["cs-id3"](FEATS).measure_fn)
    leaves = {b[1].label for b in tree.branches.values()}
    assert leaves == {"Wrap", "Pinch"}  # "Grip" works for one can only: never a leaf

    plain = Library(FEATS, [Example(e.values, e.label, e.name) for e in lib.examples])
    assert not plain.multiple and not plain.common(np.array([0, 1])).any()


class BothWork(TableProbe):
    """An object that a Wrap and a Grip both pick up; a success reports the other."""

    def attempt(self, label: str) -> Attempt:
        ok = label in ("Wrap", "Grip")
        works = frozenset({"Wrap", "Grip"} - {label}) if ok else frozenset()
        return Attempt(label, ok, works=works)


def test_an_example_that_works_with_the_new_class_is_no_conflict():
    """CS-ID3 discriminates only against saved examples no class of the new one works
    for; the same library without the set makes the saved Grip example a conflict."""
    measured = {}
    for works in (frozenset({"Grip"}), frozenset()):
        learner = CSID3(FEATS)
        learner.library.add(Example({"Round": True}, "Lift", "jar", works=works))
        probe = BothWork(FEATS, {"Height": 4.8, "Round": True}, "Grip", ["Wrap", "Grip"], "can")
        rec = run_object(learner, probe)  # Lift fails; Wrap, the first guess, works
        assert rec.correct == "Wrap" and rec.error
        measured[bool(works)] = [m.feature for m in rec.measurements]
        saved = learner.library.examples[-1]
        assert saved.label == "Wrap" and saved.works == frozenset({"Grip"})
    assert measured == {True: [], False: ["Height"]}


def test_instance_learners_take_a_class_common_to_the_nearest():
    lib_rows = [
        (Example({"Height": 4.8, "Round": True}, "Wrap", "a", works=frozenset({"Grip"}))),
        (Example({"Height": 4.8, "Round": True}, "Grip", "b")),
        (Example({"Height": 9.0, "Round": False}, "Pinch", "c")),
    ]
    for cls in (IBL, CSIBL):
        learner = cls(FEATS)
        for e in lib_rows:
            learner.library.add(e)
        probe = TableProbe(FEATS, {"Height": 4.8, "Round": True}, "Grip", ["Grip", "Wrap"])
        assert run_object(learner, probe).predicted == "Grip"


def test_one_class_per_example_is_unchanged():
    """Examples whose set is just their label build the tree they always did."""
    rng = np.random.default_rng(3)
    rows = []
    for _ in range(40):
        v = {"Height": float(rng.integers(0, 10)), "Round": bool(rng.integers(2))}
        rows.append((v, "Wrap" if v["Round"] else ("Pinch" if v["Height"] > 5 else "Grip")))
    a = Library(FEATS, [Example(v, c) for v, c in rows])
    b = Library(FEATS, [Example(v, c, works=frozenset({c})) for v, c in rows])
    assert not b.multiple
    m = make_learner("cs-id3", FEATS).measure_fn
    assert signature(build_tree(a, m)) == signature(build_tree(b, m))


def test_the_set_survives_a_save_and_load(tmp_path):
    lib = Library(FEATS)
    lib.add(Example({"Round": True}, "Grip", "can", works=frozenset({"Wrap", "Lift"})))
    lib.save(tmp_path / "lib.json")
    back = Library.load(tmp_path / "lib.json", FEATS)
    assert back.examples == lib.examples
    assert np.array_equal(back.works, lib.works)


def test_a_leaf_of_classes_that_all_work_does_not_flip_with_the_counts():
    """Two objects met in turn, each saved under one of two classes that work on both:
    counting labels would alternate the leaf (Wrap leads, then the tie goes to Grip); the
    leaf keeps one class once both have been saved, whichever was saved last."""
    lib = Library(FEATS)
    leaves = []
    for k in range(6):
        label, other = ("Wrap", "Grip") if k % 2 == 0 else ("Grip", "Wrap")
        lib.add(Example({"Height": 4.8, "Round": True}, label, f"o{k}", works=frozenset({other})))
        leaves.append(majority(lib, np.arange(len(lib))))
    assert leaves == ["Wrap"] + ["Grip"] * 5
