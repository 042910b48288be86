"""`cshero sense`: output, JSON document, user objects, clear errors."""

import json

import pytest

from hero_sim import cli

pytestmark = pytest.mark.physics  # MuJoCo simulations


def run(capsys, *argv):
    try:
        rc = cli.main(["sense", *argv])
    except SystemExit as exc:  # argparse's own refusal of a flag's value
        rc = exc.code
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_json_has_every_feature_at_the_positions_and_their_costs(tmp_path, capsys):
    path = tmp_path / "can.json"
    rc, out, _ = run(
        capsys, "soda-can-upright", "--position", "6,90", "--no-noise", "--json", str(path)
    )
    assert rc == 0
    doc = json.loads(path.read_text())
    assert doc["object"] == "soda-can-upright"
    assert len(doc["features"]) == 10 and set(doc["costs"]) == set(doc["features"])
    assert doc["costs"]["Top-Hole?@6in,90deg"] == 84 and doc["costs"]["Width@6in,90deg"] == 105
    assert doc["features"]["Top-Hole?@6in,90deg"] is False
    assert doc["features"]["Height@6in,90deg"] == pytest.approx(4.83, abs=0.5)
    assert "Height@6in,90deg" in out


def test_same_seed_same_noisy_result(tmp_path, capsys):
    docs = []
    for k in range(2):
        path = tmp_path / f"{k}.json"
        assert (
            run(
                capsys, "closed-box-2x2x2", "--position", "24,0", "--seed", "3", "--json", str(path)
            )[0]
            == 0
        )
        docs.append(json.loads(path.read_text()))
    assert docs[0] == docs[1] and len(docs[0]["features"]) == 4


def test_user_object_from_a_scenario(tmp_path, capsys):
    scenario = tmp_path / "mine.toml"
    scenario.write_text(
        'kind = "robot"\nnoise = false\n[[objects]]\nname = "squat-can"\nshape = "can"\n'
        'diameter = 2.5\nheight = 5.0\nplacement = "upright"\n'
    )
    path = tmp_path / "squat.json"
    rc, _, _ = run(
        capsys, "squat-can", "--scenario", str(scenario), "--position", "6,0", "--json", str(path)
    )
    assert rc == 0
    doc = json.loads(path.read_text())
    assert doc["features"]["Height@6in,0deg"] == pytest.approx(5.0, abs=0.5)
    assert doc["features"]["Width@6in,0deg"] == pytest.approx(2.5, abs=0.5)


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["no-such-thing"], "soda-can-upright"),
        (["soda-can-upright", "--position", "7,90"], "6,90"),
        (["soda-can-upright", "--position", "six"], "24,270"),
    ],
)
def test_unknown_object_or_position_exits_2_naming_the_choices(capsys, argv, needle):
    rc, _, err = run(capsys, *argv)
    assert rc == 2 and "valid choices" in err and needle in err


def test_yaw_turns_the_object_and_vision_follows_its_faces(tmp_path, capsys):
    path = tmp_path / "box.json"
    rc, out, _ = run(
        capsys,
        "closed-box-10x10x10",
        "--yaw",
        "37",
        "--position",
        "6,0",
        "--no-noise",
        "--json",
        str(path),
    )
    assert rc == 0
    doc = json.loads(path.read_text())
    assert doc["yaw"] == 37.0
    v = doc["vision"]
    assert v["axis_deg"] == pytest.approx(37.0, abs=0.5) and v["frame_deg"] < 0.5
    assert v["symmetries"] == [0, 90, 180, 270] and v["round"] is False
    assert v["extent_in"] == pytest.approx([10.0, 10.0], abs=0.1)
    # Not the diagonal (13.8 in) that a frame fixed to world +x measured.
    assert doc["features"]["Width@6in,0deg"] == pytest.approx(10.0, abs=0.5)
    assert "vision: 10.00x10.00 in, 0 deg axis at 37.0 deg" in out


def test_scenario_placement_yaw_is_the_default_yaw(tmp_path, capsys):
    scenario = tmp_path / "yawed.toml"
    scenario.write_text('kind = "robot"\nnoise = false\nplacement_yaw = 200\n')
    path = tmp_path / "can.json"
    argv = ["soda-can-upright", "--scenario", str(scenario), "--position", "24,0"]
    assert run(capsys, *argv, "--json", str(path))[0] == 0
    doc = json.loads(path.read_text())
    assert doc["yaw"] == 200.0 and doc["vision"]["round"] is True
    assert run(capsys, *argv, "--yaw", "10", "--json", str(path))[0] == 0
    assert json.loads(path.read_text())["yaw"] == 10.0


def test_scenario_random_or_listed_yaw_is_drawn_from_the_seed(tmp_path, capsys):
    """A scenario that `cshero run` accepts is accepted here: "random" draws the yaw
    from --seed (the same seed, the same yaw), a list senses at its first yaw."""
    scenario = tmp_path / "random.toml"
    scenario.write_text('kind = "robot"\nnoise = false\nplacement_yaw = "random"\n')
    path = tmp_path / "can.json"
    argv = ["soda-can-upright", "--scenario", str(scenario), "--position", "24,0"]
    yaws = []
    for seed in ("0", "0", "1"):
        assert run(capsys, *argv, "--seed", seed, "--json", str(path))[0] == 0
        yaws.append(json.loads(path.read_text())["yaw"])
    assert yaws[0] == yaws[1] != yaws[2] and all(0.0 <= y < 360.0 for y in yaws)
    scenario.write_text('kind = "robot"\nnoise = false\nplacement_yaw = [120, 30]\n')
    assert run(capsys, *argv, "--json", str(path))[0] == 0
    assert json.loads(path.read_text())["yaw"] == 120.0


def test_bad_yaw_exits_2(tmp_path, capsys):
    rc, _, err = run(capsys, "soda-can-upright", "--yaw", "nan")
    assert rc == 2 and "--yaw" in err
    scenario = tmp_path / "bad.toml"
    scenario.write_text('kind = "robot"\nplacement_yaw = "north"\n')
    rc, _, err = run(capsys, "soda-can-upright", "--scenario", str(scenario))
    assert rc == 2 and "placement_yaw" in err
