"""Scenario files: shipped ones parse; every kind of mistake names file, key and choices."""

import dataclasses

import pytest

from hero_sim.errors import ScenarioError
from hero_sim.results import ScenarioResult
from hero_sim.scenarios import RunOptions, load_scenario, register_kind, registry, run_scenario
from hero_sim.scenarios import base as sc


def write(tmp_path, text, name="s.toml"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_shipped_simple_and_synthetic_scenarios_parse():
    s = load_scenario("simple_example")
    assert s.kind == "simple" and [f.name for f in s.features] == [
        "Depth",
        "Width",
        "Height",
        "Front-Hole?",
    ]
    assert [f.cost for f in s.features] == [100, 200, 300, 400]
    assert s.order[:3] == ("tennis-can", "coffee-cup", "beer-cup") and len(s.order) == 7
    g = load_scenario("synthetic")
    assert g.is_grid and g.irrelevant == (0, 2, 4, 8) and g.cost_conditions == (1, 2, 3, 4)
    assert g.runs == 5 and set(g.learners) == {"cs-id3", "cs-ibl", "id3", "ibl"}
    c = load_scenario("synthetic_costs")
    assert not c.is_grid and c.costs["C"] == 19


SYN = 'kind = "synthetic"\nconcept = "(A and B) or (C and D)"\n'


@pytest.mark.parametrize(
    "text, key, words",
    [
        (SYN + "[costs]\nA=1\nB=1\nC=1\n", "concept", "undefined feature 'D'"),
        (
            SYN + "learners = ['cs-id3', 'c4.5']\n[costs]\nA=1\nB=1\nC=1\nD=1\n",
            "learners[1]",
            "cs-ibl",
        ),
        (SYN + "colour = 3\n[costs]\nA=1\nB=1\nC=1\nD=1\n", "colour", "valid keys"),
        (SYN + "irrelevant=[0]\ncost_conditions=[5]\n", "cost_conditions[0]", "1, 2, 3, 4"),
        (SYN + "irrelevant=[0]\n", None, "cost_conditions"),
        (
            SYN + "irrelevant=[0]\ncost_conditions=[1]\n[costs]\nA=1\nB=1\nC=1\nD=1\n",
            "irrelevant",
            "together",
        ),
        ('kind = "synthetic"\nconcept = "A and or B"\n[costs]\nA=1\nB=1\n', "concept", "parse"),
        (SYN + "runs = 0\n[costs]\nA=1\nB=1\nC=1\nD=1\n", "runs", "[1, "),
        (SYN + "seed = 'x'\n[costs]\nA=1\nB=1\nC=1\nD=1\n", "seed", "integer"),
        (SYN + "[params.cs-ibl]\nk = 1\n[costs]\nA=1\nB=1\nC=1\nD=1\n", "params.cs-ibl.k", "d, c"),
        (
            SYN + "[params.cs-id3]\nidentification = 'tree'\n[costs]\nA=1\nB=1\nC=1\nD=1\n",
            "params.cs-id3.identification",
            "'path' or 'distance'",
        ),
        (
            SYN + "[params.cs-id3]\nmeasure = 'gini'\n[costs]\nA=1\nB=1\nC=1\nD=1\n",
            "params.cs-id3.measure",
            "i2/c",
        ),
        ('kind = "lab"\n', "kind", "synthetic"),
        ("concept = 'A'\n", "kind", "simple"),
        ("kind = = 1\n", None, "TOML"),
    ],
)
def test_mistakes_are_rejected_with_file_key_and_choices(tmp_path, text, key, words):
    path = write(tmp_path, text)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert info.value.source == path
    assert info.value.key == key
    assert words in str(info.value)


def test_simple_scenario_unknown_feature_and_object(tmp_path):
    base = open(sc.locate("simple_example")).read()
    bad = base.replace(
        "values = { Depth = 2, Width = 2, Height = 8,",
        "values = { Depht = 2, Width = 2, Height = 8,",
    )
    with pytest.raises(ScenarioError, match="Depht.*valid choices: Depth"):
        load_scenario(write(tmp_path, bad))
    bad = base.replace('order = ["tennis-can",', 'order = ["tennis-ball",')
    with pytest.raises(ScenarioError, match="order\\[0\\].*tennis-can"):
        load_scenario(write(tmp_path, bad))


def test_unknown_scenario_name_lists_the_shipped_ones():
    with pytest.raises(ScenarioError, match="simple_example"):
        load_scenario("no_such_scenario")


def test_another_module_can_register_a_kind_that_loads_and_runs(tmp_path, monkeypatch):
    monkeypatch.setattr(registry, "_REGISTERED", {})

    @dataclasses.dataclass(frozen=True)
    class ToyScenario(sc.Common):
        pass

    class Toy:
        KIND = "toy"

        def parse(self, t, name):
            common = sc.read_common(t, name, "toy", window=3, max_objects=5)
            t.finish()
            return ToyScenario(**common)

        def run(self, scenario, learners, options):
            doc = {"kind": "toy", "seed": scenario.seed, "learners": list(learners)}
            return ScenarioResult(scenario.name, "toy", scenario.seed, doc, "toy ran")

    register_kind("toy", Toy())
    assert isinstance(Toy(), registry.ScenarioKind) and "toy" in registry.kinds()
    got = load_scenario(write(tmp_path, 'kind = "toy"\nseed = 4\nlearners = ["id3"]\n', "m.toml"))
    assert (got.kind, got.seed, got.window, got.name) == ("toy", 4, 3, "m")
    result = run_scenario(got, RunOptions(seed=7))
    assert result.text == "toy ran" and result.to_json()["seed"] == 7
    assert result.to_json()["learners"] == ["id3"]


def test_a_kind_registered_with_only_a_parser_is_refused_by_name(monkeypatch):
    monkeypatch.setattr(registry, "_REGISTERED", {})
    with pytest.raises(ScenarioError, match="module_or_kind.*needs parse and run"):
        register_kind("toy", lambda t, name: None)

    class ParserOnly:
        KIND = "toy"

        def parse(self, t, name):
            return None

    with pytest.raises(ScenarioError, match="needs run"):
        register_kind("toy", ParserOnly())
    with pytest.raises(ScenarioError, match="kind.*must be a printable name"):
        register_kind("", "hero_sim.scenarios.simple")
    assert "toy" not in registry.kinds()
