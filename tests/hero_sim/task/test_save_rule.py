"""The robot's save rule: what it saves when several grasps work on an object."""

from __future__ import annotations

from hero_sim.task.classes import covered, save_rule

FW, THG = "Front-Wrap@6in,*", "Top-Hor-Grip@6in,*"


def test_a_star_class_covers_every_approach():
    assert covered(FW) == {FW} | {f"Front-Wrap@6in,{t}deg" for t in (0, 90, 180, 270)}
    assert covered("Front-Wrap@6in,90deg") == {"Front-Wrap@6in,90deg"}
    assert covered("No-Grab") == {"No-Grab"}


def test_with_no_matching_success_the_class_that_worked_is_saved():
    saved, works = save_rule("Top-Hor-Grip@6in,180deg", [])
    assert saved == "Top-Hor-Grip@6in,180deg" and works == frozenset()


def test_the_class_matching_examples_carry_is_saved_when_it_worked():
    # worked as "*" now; the matching examples were saved from 90 deg: keep theirs
    saved, works = save_rule(FW, ["Front-Wrap@6in,90deg"] * 2 + [FW])
    assert saved == "Front-Wrap@6in,90deg"
    assert works == covered(FW) - {saved}


def test_a_class_that_did_not_work_now_is_never_saved_nor_in_the_set():
    # the can was saved as Front-Wrap before; now a Top-Hor-Grip picked it up
    saved, works = save_rule(THG, [FW, FW])
    assert saved == THG
    assert not any(c.startswith("Front-Wrap") for c in works)


def test_ties_go_to_table5_order():
    saved, _ = save_rule(FW, ["Front-Wrap@6in,270deg", "Front-Wrap@6in,90deg"])
    assert saved == "Front-Wrap@6in,90deg"
