"""The result documents of three scenarios equal the ones recorded before the package's
layout changed (apart from timing fields): moving code must not move results."""

from __future__ import annotations

import gzip
import json
from pathlib import Path

import pytest

import hero_sim
from hero_sim.results import without_timing

RECORDED = Path(__file__).resolve().parents[2] / "data" / "regression"


def recorded(name: str) -> dict:
    with gzip.open(RECORDED / f"{name}.json.gz", "rt") as f:
        return json.load(f)


@pytest.mark.parametrize(
    "name",
    [
        "simple_example",
        pytest.param("synthetic_costs", marks=pytest.mark.slow),
        pytest.param("quickstart", marks=pytest.mark.physics),
    ],
)
def test_document_equals_the_recorded_one(name):
    result = hero_sim.run_scenario(hero_sim.load_scenario(name))
    # Through the JSON text, as --json writes it (numpy scalars become numbers).
    doc = json.loads(hero_sim.results.to_json_text(result.to_json()))
    assert without_timing(doc) == recorded(name)
