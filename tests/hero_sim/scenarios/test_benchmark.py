"""The benchmark kind: its protocol's arithmetic, and the same document in one process
and on a process pool."""

from __future__ import annotations

import pytest

from cslearn.protocol import Outcome, mean_ci95, standard_cost, total_cost
from hero_sim.errors import ScenarioError
from hero_sim.results import without_timing
from hero_sim.scenarios import RunOptions, load_scenario, run_scenario
from hero_sim.sweep import SweepOptions

SMALL = """
kind = "benchmark"
seed = 3
learners = ["cs-id3", "mincost"]
domains = ["grid", "dnf"]
grid_conditions = [4]
concepts = [1007]
runs = 2
train_objects = 15
test_objects = 10
error_factors = [10, 1000]
"""


def test_total_and_standard_cost_by_hand():
    # two test objects: 4 s and 6 s of tests, the second misclassified; E = 100:
    # test cost 5, error rate 1/2, total 5 + 50 = 55
    got = total_cost([Outcome(4.0, True), Outcome(6.0, False)], 100.0)
    assert got == {"test_cost": 5.0, "error_rate": 0.5, "total_cost": 55.0}
    # all tests cost 40; the best single class works on 3/4: 40 + 100 * 1/4 = 65
    assert standard_cost(40.0, 0.75, 100.0) == 65.0
    # 1, 2, 3: mean 2, sd 1, t(2 df) = 4.303: 4.303 / sqrt(3) = 2.484
    assert mean_ci95([1.0, 2.0, 3.0]) == pytest.approx((2.0, 2.4843), abs=1e-4)


def test_same_document_in_process_and_on_a_pool(tmp_path):
    path = tmp_path / "small.toml"
    path.write_text(SMALL)
    sc = load_scenario(str(path))
    one = run_scenario(sc, RunOptions())
    pool = run_scenario(sc, RunOptions(sweep=SweepOptions(record=False, workers=2, quiet=True)))
    assert without_timing(one.to_json()) == without_timing(pool.to_json())
    doc = one.to_json()
    assert set(doc["benchmark"]) == {"grid", "dnf"}
    cell = doc["benchmark"]["dnf"]["mincost"]["1000"]
    assert cell["normalised"] > 0 and cell["ci95"] >= 0
    # mincost is given each error cost: a run per factor, each with its own tree
    runs = [r for r in doc["runs"] if r["learner"] == "mincost"]
    assert len(runs) == 2 * 2 and all(set(r["factors"]) == {"10", "1000"} for r in runs)
    assert "(b) random DNF concepts" in one.text


@pytest.mark.parametrize(
    "line, message",
    [
        ('domains = ["moon"]', "unknown domain"),
        ("error_factors = []", "must not be empty"),
        ('error_cost_learners = ["id3"]', "takes no error_cost"),
        ('domains = ["robot"]', "is required with the robot domain"),
    ],
)
def test_bad_keys_are_refused_by_name(tmp_path, line, message):
    key = line.split(" = ")[0]
    kept = [x for x in SMALL.splitlines() if not x.startswith(key + " =")]
    text = "\n".join(kept) + "\n" + line + "\n"
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ScenarioError, match=message):
        load_scenario(str(path))


def test_bundled_benchmark_parses():
    sc = load_scenario("benchmark")
    assert sc.error_factors == (10.0, 50.0, 100.0, 500.0, 1000.0, 5000.0, 10000.0)
    assert len(sc.problems()) == 4 + 20 + 1


def test_pareto_front_by_hand():
    from hero_sim.reports.benchmark_plots import pareto

    # (test cost, error rate): (1, 0.5) and (3, 0.1) are on the front; (2, 0.6) is beaten
    # by (1, 0.5) on both; (4, 0.1) by (3, 0.1) on cost.
    points = [(2.0, 0.6, "a"), (1.0, 0.5, "b"), (3.0, 0.1, "c"), (4.0, 0.1, "d")]
    assert pareto(points) == [(1.0, 0.5, "b"), (3.0, 0.1, "c")]
