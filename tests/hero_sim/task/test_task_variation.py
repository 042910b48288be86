"""What varies between presentations, what the robot saves, and how the new robot
scenario keys are validated (no physics)."""

from __future__ import annotations

import numpy as np
import pytest

from hero_sim.errors import ScenarioError
from hero_sim.scenarios import load_scenario
from hero_sim.task.classes import (
    APPROACHES,
    NO_GRAB,
    grasp_labels,
    round_footprint,
    saved_label,
)
from hero_sim.task.variation import Variation

BASE = """
kind = "robot"
training = ["soda-can-upright", "closed-box-11x9x12"]
start_distances = [35]
"""


def scenario(tmp_path, extra: str):
    path = tmp_path / "s.toml"
    path.write_text(BASE + extra)
    return load_scenario(str(path))


def test_a_fixed_placement_draws_nothing_and_a_varied_one_is_seeded():
    fixed = Variation(yaw=30.0)
    rng = np.random.default_rng(1)
    assert fixed.fixed_placement and fixed.memo_ok
    assert fixed.draw_placement(rng) == (0.0, 0.0, 30.0)
    assert rng.random() == np.random.default_rng(1).random()  # no draw was taken

    varied = Variation(yaw="random", offset_sigma_in=0.5, execution_noise=True)
    assert not varied.fixed_placement and not varied.memo_ok
    draws = [varied.draw_placement(np.random.default_rng([0, 8, 0, 0, 0, i])) for i in range(200)]
    again = [varied.draw_placement(np.random.default_rng([0, 8, 0, 0, 0, i])) for i in range(200)]
    assert draws == again
    xy = np.array([d[:2] for d in draws]) / 0.0254
    assert 0.35 < float(xy.std()) < 0.65  # sigma 0.5 in per axis
    yaws = np.array([d[2] for d in draws])
    assert yaws.min() >= 0.0 and yaws.max() < 360.0 and yaws.std() > 80.0
    listed = Variation(yaw=(0.0, 90.0))
    assert {listed.draw_placement(np.random.default_rng(i))[2] for i in range(40)} == {0.0, 90.0}
    # Physical failure effects: no memo even where the placement is fixed.
    assert not Variation(failure_effects="physical").memo_ok


def test_the_saved_class_is_the_approach_used_unless_the_robot_has_evidence():
    assert saved_label("Top-Hor-Grip", 180, [], round_seen=False) == "Top-Hor-Grip@6in,180deg"
    assert saved_label("Front-Wrap", 90, [], round_seen=True) == "Front-Wrap@6in,*"
    assert saved_label("Front-Wrap", 90, [0, 180], round_seen=False) == "Front-Wrap@6in,90deg"
    assert saved_label("Front-Wrap", 90, [0, 180, 270], round_seen=False) == "Front-Wrap@6in,*"
    circle = np.full(360, 0.033) + np.random.default_rng(0).uniform(0, 0.0015, 360)
    square = 0.0254 / np.maximum(
        np.abs(np.cos(np.radians(np.arange(360)))), np.abs(np.sin(np.radians(np.arange(360))))
    )
    assert round_footprint(circle) and not round_footprint(square)


def test_no_grab_is_guessed_last_when_paid_for_in_attempts_first_when_a_teacher_tells():
    paid, told = grasp_labels(no_grab_first=False), grasp_labels(no_grab_first=True)
    assert paid[-1] == NO_GRAB and told[0] == NO_GRAB
    assert sorted(paid) == sorted(told) and len(paid) == 1 + 5 * len(APPROACHES)


def test_the_new_keys_default_to_a_world_where_nothing_varies(tmp_path):
    s = scenario(tmp_path, "")
    v = s.variation()
    assert (s.failure_effects, s.no_grab, s.execution_noise) == ("reset", "attempts", False)
    assert v.memo_ok and v.offset_sigma_in == 0.0
    noisy = scenario(tmp_path, 'execution_noise = true\nplacement_yaw = "random"\n').variation()
    assert noisy.offset_sigma_in == 0.5 and noisy.execution_noise and noisy.yaw == "random"
    listed = scenario(tmp_path, "placement_yaw = [0, 45.5]\nplacement_offset_in = 0\n")
    assert listed.placement_yaw == (0.0, 45.5) and listed.variation().offset_sigma_in == 0.0
    assert load_scenario("table8").failure_effects == "reset"
    expanded = load_scenario("expanded").variation()
    assert expanded.yaw == "random" and expanded.execution_noise and expanded.offset_sigma_in > 0
    assert load_scenario("aftermath").failure_effects == "physical"


@pytest.mark.parametrize(
    "extra, key, words",
    [
        ('placement_yaw = "spin"', "placement_yaw", ["random"]),
        ("placement_yaw = []", "placement_yaw", ["empty"]),
        ("placement_yaw = [0, nan]", "placement_yaw[1]", ["number"]),
        ("placement_yaw = 400", "placement_yaw", ["range"]),
        ("placement_yaw = true", "placement_yaw", ["random"]),
        ("placement_offset_in = -1", "placement_offset_in", ["range"]),
        ("placement_offset_in = inf", "placement_offset_in", ["number"]),
        ('placement_offset_in = "0.5"', "placement_offset_in", ["number"]),
        ("execution_noise = 1", "execution_noise", ["true or false", "boolean", "bool"]),
        ('failure_effects = "undo"', "failure_effects", ["physical", "reset"]),
        ('no_grab = "oracle"', "no_grab", ["attempts", "teacher"]),
    ],
)
def test_bad_values_of_the_new_keys_name_the_key(tmp_path, extra, key, words):
    with pytest.raises(ScenarioError) as err:
        scenario(tmp_path, extra + "\n")
    message = str(err.value)
    assert key in message and "s.toml" in message, message
    assert any(w in message for w in words), message
