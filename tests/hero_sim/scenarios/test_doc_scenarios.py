"""The experiment scenarios the docs run (scenarios/experiments/*.toml) load, and the expanded
variants differ from the bundled `expanded` only where their comments say."""

import dataclasses
from pathlib import Path

import pytest

from hero_sim.scenarios import load_scenario

EXPERIMENTS = Path(__file__).resolve().parents[3] / "scenarios" / "experiments"
FILES = sorted(EXPERIMENTS.glob("*.toml"))


def test_the_docs_have_scenario_files():
    assert len(FILES) >= 5


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_doc_scenario_loads(path):
    scenario = load_scenario(str(path))
    assert scenario.name == path.stem and scenario.description


@pytest.mark.parametrize(
    "name, differs",
    [
        ("expanded_lookahead", {"params"}),
        ("expanded_error_cost", {"learners", "params"}),
    ],
)
def test_expanded_variants_run_expanded_as_bundled(name, differs):
    """Same seed, orders, placements and noise as `cshero run expanded`: the comparison
    in docs/results.md is run by run."""
    variant = load_scenario(str(EXPERIMENTS / f"{name}.toml"))
    bundled = load_scenario("expanded")
    changed = {
        f.name
        for f in dataclasses.fields(bundled)
        if getattr(variant, f.name) != getattr(bundled, f.name)
    }
    assert changed == differs | {"name", "source", "description"}


def test_the_fixed_world_expanded_varies_nothing_but_the_sonar_noise():
    """The run phase compared across checkouts (docs/benchmarks.md): the bundled
    `expanded` with the world held still, as it was bundled at 05183d2."""
    fixed = load_scenario(str(EXPERIMENTS / "expanded_fixed_world.toml"))
    bundled = load_scenario("expanded")
    assert fixed.noise and not fixed.execution_noise and fixed.orders == 4
    assert fixed.placement_yaw == 0.0 and fixed.failure_effects == "reset"
    assert tuple(fixed.learners) == ("cs-id3",) and not fixed.params
    changed = {
        f.name
        for f in dataclasses.fields(bundled)
        if getattr(fixed, f.name) != getattr(bundled, f.name)
    }
    assert changed == {"name", "source", "description", "learners", "params", "orders"} | {
        "placement_yaw",
        "execution_noise",
    }
