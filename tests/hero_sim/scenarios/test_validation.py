"""Bounds of the scenario keys and of learner parameters (docs/scenarios.md, "Bounds")."""

import math

import pytest

from cslearn.errors import InvalidValueError
from cslearn.learners import CSIBL, CSID3, ID3
from hero_sim.errors import ScenarioError
from hero_sim.scenarios import load_scenario
from hero_sim.scenarios.base import WORK_LIMIT_SECONDS


def write(tmp_path, text):
    path = tmp_path / "v.toml"
    path.write_text(text)
    return str(path)


COSTS = 'kind = "synthetic"\nconcept = "A and B"\n[costs]\nA = 1\nB = 1\n'


@pytest.mark.parametrize(
    "learner, params, words",
    [
        (CSIBL, {"d": -1}, "d (match distance) must be >= 0"),
        (CSIBL, {"d": math.nan}, "d (match distance) must be a finite number"),
        (CSIBL, {"d": math.inf}, "finite"),
        (CSIBL, {"c": math.nan}, "c (discrimination distance)"),
        (CSID3, {"c": -1}, "must be >= 0"),
        (CSID3, {"tie_tolerance": -5}, "tie_tolerance"),
        (CSID3, {"tie_tolerance": math.nan}, "tie_tolerance"),
        (ID3, {"tie_tolerance": 1.5}, "<= 1"),
        (CSIBL, {"d": "far"}, "must be a number"),
    ],
)
def test_learner_parameters_refuse_nan_negative_and_out_of_range(learner, params, words):
    with pytest.raises(InvalidValueError, match=words.replace("(", r"\(").replace(")", r"\)")):
        learner([], **params)


def test_infinite_c_still_means_measure_everything():
    assert CSID3([], c=math.inf).c == math.inf and CSIBL([], c=math.inf).c == math.inf


@pytest.mark.parametrize(
    "text, key, words",
    [
        (COSTS.replace("A = 1", "A = inf"), "costs.A", "finite"),
        (COSTS.replace("A = 1", "A = nan"), "costs.A", "finite"),
        (COSTS.replace("A = 1", "A = 1e308"), "costs.A", "[0, 1e+09]"),
        (COSTS + "[params.cs-id3]\ntie_tolerance = nan\n", "params.cs-id3.tie_tolerance", "finite"),
        ("window = 200\nmax_objects = 100\n" + COSTS, "window", "could ever converge"),
        ("runs = 1000000000000\n" + COSTS, "runs", "[1, 100000]"),
        ("seed = -1\n" + COSTS, "seed", "[0, "),
        ("learners = ['ibl', 'ibl']\n" + COSTS, "learners[1]", "once"),
    ],
)
def test_scenario_bounds(tmp_path, text, key, words):
    with pytest.raises(ScenarioError) as info:
        load_scenario(write(tmp_path, text))
    assert info.value.key == key and words in info.value.problem


def test_an_absurd_amount_of_work_is_refused_with_its_estimate(tmp_path):
    text = "runs = 100000\nmax_objects = 10000\n" + COSTS  # 4 learners x 1e5 runs x 1e4
    with pytest.raises(ScenarioError) as info:
        load_scenario(write(tmp_path, text))
    assert info.value.key == "runs"
    assert "400,000 runs x up to 10,000 objects" in info.value.problem
    assert f"the limit is {WORK_LIMIT_SECONDS / 86400:.3g} days" in info.value.problem
    # the same runs with a smaller object limit are fine
    smaller = text.replace("max_objects = 10000", "max_objects = 100\nwindow = 50")
    assert load_scenario(write(tmp_path, smaller)).runs == 100000


def test_simple_domain_numbers(tmp_path):
    base = load_scenario("simple_example")
    text = (base.source and open(base.source).read()).replace("cost = 100", "cost = -1")
    with pytest.raises(ScenarioError, match="features.Depth.cost"):
        load_scenario(write(tmp_path, text))
    text = (
        open(base.source)
        .read()
        .replace("Depth = 2, Width = 2, Height = 8", "Depth = nan, Width = 2, Height = 8")
    )
    with pytest.raises(ScenarioError, match="values.Depth'.*finite"):
        load_scenario(write(tmp_path, text))
    text = open(base.source).read().replace("low = 0\nhigh = 10", "low = 20\nhigh = 10", 1)
    with pytest.raises(ScenarioError, match="low.*above high"):
        load_scenario(write(tmp_path, text))
