"""Hypothesis over the scenario API: whatever a TOML file or a caller gives load_scenario,
run_scenario, dataclasses.replace, RobotProbe or Referee.attempt, only the library's own
exception types escape (CSLearnError, of which CSHeroError is a subclass)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cslearn.errors import CSLearnError
from hero_sim.errors import InvalidArgumentError, ScenarioError
from hero_sim.scenarios import RunOptions, load_scenario, run_scenario
from tests.bad_inputs.case import bundled, dump_toml, mutate

FUZZ = settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)

# Values a TOML file can hold, the awkward ones often: huge and tiny integers, non-finite
# floats, names with control characters and escapes, nested lists and tables.
scalars = st.one_of(
    st.integers(),
    st.integers(min_value=10**300, max_value=10**400),
    st.floats(allow_nan=True, allow_infinity=True),
    st.booleans(),
    st.text(max_size=12),
    st.sampled_from(["", " ", "\n", "a\x1b[31mb", "x\ty", "\x00", "random", "cs-id3"]),
)
values = st.recursive(
    scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=4), st.dictionaries(st.text(min_size=1, max_size=6), inner, max_size=3)
    ),
    max_leaves=8,
)


def keys_of(data: dict, prefix: tuple = ()) -> list[tuple]:
    """Every key path of a parsed TOML document (tables and arrays of tables walked)."""
    out = []
    for k, v in data.items():
        out.append(prefix + (k,))
        if isinstance(v, dict):
            out += keys_of(v, prefix + (k,))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            for i, item in enumerate(v):
                out += keys_of(item, prefix + (k, i))
    return out


BASES = {name: bundled(name) for name in ("simple_example", "synthetic_costs", "quickstart")}
PATHS = [(name, path) for name, data in BASES.items() for path in keys_of(data)]
NEW_KEYS = [("window",), ("max_objects",), ("seed",), ("runs",), ("orders",), ("params",)]


def write(tmp_path, data: dict) -> str:
    path = tmp_path / "fuzz.toml"
    try:
        path.write_text(dump_toml(data))
    except (TypeError, ValueError, UnicodeEncodeError):  # not writable as TOML text
        pytest.skip("value not expressible as TOML text")
    return str(path)


@FUZZ
@given(
    where=st.sampled_from(PATHS + [(n, k) for n in BASES for k in NEW_KEYS]),
    value=values,
)
def test_load_scenario_raises_only_the_librarys_errors(tmp_path, where, value):
    name, path = where
    data = mutate(BASES[name], path, value)
    try:
        load_scenario(write(tmp_path, data))
    except CSLearnError:
        pass


@FUZZ
@given(text=st.text(max_size=200))
def test_any_text_as_a_scenario_file_raises_only_the_librarys_errors(tmp_path, text):
    path = tmp_path / "t.toml"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    try:
        load_scenario(str(path))
    except CSLearnError:
        pass


@FUZZ
@given(
    field=st.sampled_from(
        ["window", "max_objects", "seed", "learners", "order", "cycle", "features", "params"]
    ),
    value=values,
    seed=st.one_of(st.none(), st.integers(min_value=-5, max_value=2**64)),
)
def test_replace_and_run_scenario_raise_only_the_librarys_errors(field, value, seed):
    s = load_scenario("simple_example")
    try:
        changed = dataclasses.replace(s, **{field: value})
    except CSLearnError:
        return
    try:
        run_scenario(dataclasses.replace(changed, max_objects=min(changed.max_objects, 40)))
        run_scenario(changed, RunOptions(seed=seed, learners=("id3",)))
    except CSLearnError:
        pass


@pytest.mark.parametrize(
    "name, change, key",
    [
        ("quickstart", {"window": 0}, "window"),
        ("quickstart", {"training": ()}, "training"),
        ("quickstart", {"start_distances": (math.nan,)}, "start_distances[0]"),
        ("quickstart", {"orders": 0}, "orders"),
        ("synthetic", {"cost_conditions": (1.0,)}, "cost_conditions[0]"),
        ("synthetic_costs", {"runs": 0}, "runs"),
        ("simple_example", {"order": (), "cycle": ()}, "order"),
        ("simple_example", {"learners": ("id3", "id3")}, "learners"),
        ("simple_example", {"params": {"cs-ibl": {"d": 1}}, "learners": ("id3",)}, "params"),
    ],
)
def test_replace_validates_as_the_parser_does(name, change, key):
    with pytest.raises(ScenarioError) as err:
        dataclasses.replace(load_scenario(name), **change)
    assert err.value.key is not None and err.value.key.startswith(key)


@pytest.fixture(scope="module")
def robot_env():
    from hero_sim.task.environment import RobotEnvironment
    from hero_sim.world.catalog import get_object

    slug = "soda-can-upright"
    return RobotEnvironment({slug: get_object(slug)}, False, "ignore")


starts = st.tuples(
    st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10, 10**6)),
    st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-1000, 1000)),
)


@pytest.mark.physics
@FUZZ
@given(
    slug=st.one_of(st.just("soda-can-upright"), st.text(max_size=8)),
    start=st.one_of(starts, st.just("35,0"), st.tuples(st.floats())),
    stream=st.one_of(st.none(), st.lists(st.integers(-3, 2**40), max_size=6), st.just("x")),
)
def test_robot_probe_raises_only_the_librarys_errors(robot_env, slug, start, stream):
    from hero_sim.task.probe import RobotProbe

    try:
        p = RobotProbe(robot_env, slug, start, np.random.default_rng(0), stream=stream)
    except CSLearnError:
        return
    d, t = (float(v) for v in start)
    assert math.isfinite(d) and math.isfinite(t) and d > m_to_in_near(p, t)


def m_to_in_near(p, t: float) -> float:
    from hero_sim.units import m_to_in

    return m_to_in(p.k.near_face(t))


@given(
    theta=st.one_of(
        st.sampled_from([math.nan, math.inf, -math.inf]),
        st.text(max_size=3),
        st.none(),
        st.booleans(),
    )
)
@settings(max_examples=30, deadline=None)
def test_referee_attempt_refuses_a_non_finite_angle_before_any_physics(theta):
    from hero_sim.grasping.referee import Referee

    with pytest.raises(InvalidArgumentError, match="theta_deg"):
        Referee().attempt("soda-can-upright", "Front-Wrap", theta)
