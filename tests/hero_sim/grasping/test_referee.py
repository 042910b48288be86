"""The referee (memoised real simulations, success sets, No-Grab) and `cshero grasp-matrix`."""

from __future__ import annotations

import json

import pytest

from cslearn.errors import UnknownNameError
from hero_sim import cli
from hero_sim.grasping.referee import Referee
from hero_sim.grasping.table5 import APPROACHES, GRASP_SECONDS, GRASPS

pytestmark = pytest.mark.physics  # MuJoCo simulations


@pytest.fixture(scope="module")
def referee(shared_referee):
    return shared_referee


def test_attempts_are_memoised_records_of_real_runs():
    referee = Referee()
    first = referee.attempt("closed-box-10x10x10", "Top-Pinch", 90)
    assert referee.simulated == 1 and first.steps > 0  # it really ran
    assert referee.attempt("closed-box-10x10x10", "Top-Pinch", 90) is first
    assert referee.attempt("closed-box-10x10x10", "Top-Pinch", 450) is first  # same approach
    assert referee.simulated == 1
    referee.attempt("closed-box-10x10x10", "Top-Pinch", 180)
    assert referee.simulated == 2


def test_each_attempt_starts_from_a_fresh_placement():
    # A lift moves the object; the next attempt must not inherit that. Running
    # Front-Wrap alone and after a successful Top-Hor-Grip gives the same outcome.
    alone = Referee().attempt("soda-can-upright", "Front-Wrap", 0)
    after = Referee()
    assert after.attempt("soda-can-upright", "Top-Hor-Grip", 0).success
    assert after.attempt("soda-can-upright", "Front-Wrap", 0) == alone


def test_success_set_lists_procedures_per_orientation(referee):
    sets = referee.success_set("soda-can-lying")
    assert list(sets) == list(APPROACHES)
    assert all(set(v) <= set(GRASPS) for v in sets.values())
    # A lying can: the grip across its diameter depends on the approach.
    assert any("Top-Hor-Grip" in v for v in sets.values())
    assert any("Top-Vert-Grip" in v for v in sets.values())
    assert not all("Top-Hor-Grip" in v for v in sets.values())


def test_verify_no_grab(referee):
    assert referee.verify_no_grab("closed-box-10x10x10")
    assert not referee.verify_no_grab("soda-can-upright")


def test_durations_are_table5():
    assert GRASP_SECONDS == {
        "Front-Pinch": 45.0,
        "Front-Wrap": 60.0,
        "Top-Pinch": 63.0,
        "Top-Vert-Grip": 80.0,
        "Top-Hor-Grip": 80.0,
        "No-Grab": 0.0,
    }
    assert Referee.duration("No-Grab") == 0.0


def test_unknown_names_say_what_is_valid(referee):
    with pytest.raises(UnknownNameError, match="soda-can-upright"):
        referee.attempt("soda-can-sideways", "Front-Wrap", 0)
    with pytest.raises(UnknownNameError, match="Top-Pinch"):
        referee.attempt("soda-can-upright", "Top-Squeeze", 0)


def test_grasp_matrix_json(tmp_path, capsys):
    out = tmp_path / "m.json"
    assert (
        cli.main(
            [
                "grasp-matrix",
                "--objects",
                "closed-box-2x2x2,closed-box-10x10x10",
                "--json",
                str(out),
            ]
        )
        == 0
    )
    doc = json.loads(out.read_text())
    assert set(doc) == {"objects", "agreement"}
    small, big = doc["objects"]["closed-box-2x2x2"], doc["objects"]["closed-box-10x10x10"]
    assert {"expected", "succeeded", "by_orientation", "failures"} <= set(small)
    assert small["expected"] == ["Front-Wrap"] and "Front-Wrap" in small["succeeded"]
    assert set(small["by_orientation"]) == {"0", "90", "180", "270"}
    assert "Top-Pinch" in small["failures"]
    assert big["succeeded"] == ["No-Grab"] and set(big["failures"]) == set(GRASPS)
    assert doc["agreement"] == 1.0
    printed = capsys.readouterr().out
    assert "Table 7" in printed and "agreement" in printed


def test_grasp_matrix_user_object_and_errors(tmp_path, capsys):
    scenario = tmp_path / "s.toml"
    scenario.write_text(
        '[[objects]]\nname = "squat-can"\nshape = "can"\ndiameter = 2.5\nheight = 5.0\n'
        'placement = "upright"\nmass = 0.05\n'
    )
    out = tmp_path / "u.json"
    assert (
        cli.main(
            [
                "grasp-matrix",
                "--objects",
                "squat-can",
                "--scenario",
                str(scenario),
                "--json",
                str(out),
            ]
        )
        == 0
    )
    row = json.loads(out.read_text())["objects"]["squat-can"]
    assert row["expected"] == [] and "Front-Wrap" in row["succeeded"]
    assert cli.main(["grasp-matrix", "--objects", "no-such-thing"]) == 2
    assert "valid choices" in capsys.readouterr().err


def test_grasp_matrix_trials_report_rates_and_attempts(tmp_path):
    out = tmp_path / "t.json"
    args = ["grasp-matrix", "--objects", "closed-box-2x2x2", "--trials", "2", "--json", str(out)]
    assert cli.main(args) == 0
    doc = json.loads(out.read_text())
    row = doc["objects"]["closed-box-2x2x2"]
    assert set(row["rates"]) == set(GRASPS)
    assert all(set(r) == {"0", "90", "180", "270"} for r in row["rates"].values())
    assert len(row["attempts"]) == 2 * len(GRASPS) * len(APPROACHES)
    record = row["attempts"][0]
    assert {
        "orientation",
        "trial",
        "success",
        "cause",
        "rise_in",
        "held_s",
        "drift_mm",
        "drift_deg",
        "pads_touch",
        "pad_force_n",
        "pushed_mm",
        "centre_error_mm",
        "wall_load_n",
    } <= set(record)
    # Every attempt started from its own perturbed placement of the trial.
    assert len({tuple(a["placement"]) for a in row["attempts"]}) == 2
    wins = sum(a["success"] for a in row["attempts"] if a["procedure"] == "Front-Wrap")
    assert row["best"]["Front-Wrap"] > 0 and wins > 0
    assert 0.0 <= doc["sensor_agreement"] <= 1.0 and doc["trials"] == 2
    # Same seed, same document.
    again = tmp_path / "t2.json"
    assert cli.main([*args[:-1], str(again)]) == 0
    assert json.loads(again.read_text()) == doc
    with pytest.raises(SystemExit) as refused:  # the parser refuses a negative count
        cli.main(["grasp-matrix", "--objects", "closed-box-2x2x2", "--trials", "-1"])
    assert refused.value.code == 2
