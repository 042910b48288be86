"""The robot's save rule: what it saves when several grasps work on an object."""

from __future__ import annotations

from cslearn import Feature, Kind
from hero_sim.task.attempts import Attempts, matching_evidence
from hero_sim.task.classes import covered, save_rule, saved_label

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


def test_a_star_success_is_evidence_for_the_approach_it_ran_from_only():
    """An upright can saved as Front-Wrap@6in,* (round, grasped from 90 deg) shares its
    one measured value with a lying can: the lying can's Front-Wrap from 180 deg is saved
    from 180 deg, not "*" (from 270 deg the lying can is pushed)."""
    height = Feature("Height", Kind.NUMERIC, cost=1.0, error=0.5, high=12)
    upright = ({"Height": 4.8}, "Front-Wrap", 90, FW)
    approaches, carried = matching_evidence([height], {"Height": 4.9}, "Front-Wrap", [upright])
    assert approaches == {90} and carried == [FW]
    assert saved_label("Front-Wrap", 180, approaches, round_seen=False) == "Front-Wrap@6in,180deg"
    others = [({"Height": 4.8}, "Front-Wrap", t, "Front-Wrap@6in,0deg") for t in (0, 180, 270)]
    approaches, _ = matching_evidence([height], {"Height": 4.9}, "Front-Wrap", [upright] + others)
    assert saved_label("Front-Wrap", 180, approaches, round_seen=False) == FW


class _Env:
    def __init__(self, features):
        self.features, self.successes = features, []


class _Presentation:
    def __init__(self, env, values, round_seen):
        self.env, self.values, self.round_seen = env, values, round_seen


def test_a_round_can_saved_as_star_does_not_hand_star_to_a_matching_lying_can():
    """Through the robot's own memory: an upright can (round) grasped from 90 deg is
    saved as "*"; a lying can whose one measured value matches it, grasped from
    180 deg, is saved from 180 deg (the memory holds the approach each success ran from)."""
    env = _Env([Feature("Height", Kind.NUMERIC, cost=1.0, error=0.5, high=12)])
    upright = Attempts(_Presentation(env, {"Height": 4.8}, round_seen=True))
    assert upright.saved_class("Front-Wrap", 90) == FW
    lying = Attempts(_Presentation(env, {"Height": 4.9}, round_seen=False))
    assert lying.saved_class("Front-Wrap", 180) == "Front-Wrap@6in,180deg"
    assert [t for _, _, t, _ in env.successes] == [90, 180]
