"""The robot's save rule: what it saves when several grasps work on an object."""

from __future__ import annotations

from hero_sim.task.classes import covered, save_rule

FW, THG = "Front-Wrap@6in,*", "Top-Hor-Grip@6in,*"


def test_a_star_class_covers_every_approach():
    assert covered(FW) == {FW} | {f"Front-Wrap@6in,{t}deg" for t in (0, 90, 180, 270)}
    assert covered("Front-Wrap@6in,90deg") == {"Front-Wrap@6in,90deg"}
    assert covered("No-Grab") == {"No-Grab"}


def test_with_no_matching_success_the_class_that_worked_is_saved():
    saved, works = save_rule("Top-Hor-Grip", 180, "Top-Hor-Grip@6in,180deg", [])
    assert saved == "Top-Hor-Grip@6in,180deg" and works == frozenset()


def test_the_class_matching_examples_carry_is_saved_when_it_worked():
    # a Front-Wrap from 90 deg named "*" by the evidence; the matching examples were
    # saved from 90 deg: keep theirs, and "*" is still seen to work
    saved, works = save_rule("Front-Wrap", 90, FW, ["Front-Wrap@6in,90deg"] * 2 + [FW])
    assert saved == "Front-Wrap@6in,90deg" and works == {FW}
    # approaches it did not execute join the set only for a round footprint
    saved, works = save_rule("Front-Wrap", 90, FW, [], round_seen=True)
    assert saved == FW and works == covered(FW) - {FW}


def test_a_class_that_did_not_work_now_is_never_saved_nor_in_the_set():
    # the can was saved as Front-Wrap before; now a Top-Hor-Grip picked it up
    saved, works = save_rule("Top-Hor-Grip", 0, THG, [FW, FW], round_seen=True)
    assert saved == THG
    assert not any(c.startswith("Front-Wrap") for c in works)


def test_a_failure_on_this_presentation_rules_out_its_class_and_star():
    # Front-Pinch from 0 deg failed; from 180 it worked, and the evidence says "*"
    star = "Front-Pinch@6in,*"
    saved, works = save_rule(
        "Front-Pinch", 180, star, ["Front-Pinch@6in,0deg", star], failed=[("Front-Pinch", 0)]
    )
    assert saved == "Front-Pinch@6in,180deg" and works == frozenset()


def test_ties_go_to_table5_order():
    saved, _ = save_rule("Front-Wrap", 90, FW, [FW, "Front-Wrap@6in,90deg"])
    assert saved == FW
