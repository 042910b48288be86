"""CSHero/ApproachRecognize-v0: Gymnasium's checker passes, seeded episodes repeat, the
mask and reward follow the env card, and a cslearn learner through the env replays the
built-in run exactly."""

from __future__ import annotations

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

from gymnasium.utils.env_checker import check_env  # noqa: E402

from hero_sim.envs import ENV_ID  # noqa: E402
from hero_sim.envs.agents import (  # noqa: E402
    LearnerAgent,
    RandomAgent,
    run_training,
    training_options,
)
from hero_sim.scenarios import load_scenario  # noqa: E402
from hero_sim.task.runner import plan_runs, run_one  # noqa: E402

pytestmark = pytest.mark.physics  # MuJoCo simulations


@pytest.fixture(scope="module")
def quickstart():
    return load_scenario("quickstart")


@pytest.fixture(scope="module")
def env(quickstart):
    return gym.make(ENV_ID, scenario=quickstart)


def test_gymnasium_env_checker_passes(quickstart):
    check_env(gym.make(ENV_ID, scenario=quickstart).unwrapped, skip_render_check=True)


def play(env, seed: int, agent_seed: int):
    agent = RandomAgent(agent_seed)
    obs, info = env.reset(seed=seed)
    trace = [(info["object"], obs["pose"].tolist())]
    done = False
    while not done:
        action = int(agent.rng.choice(np.flatnonzero(info["action_mask"])))
        obs, reward, term, trunc, info = env.step(action)
        trace.append((action, reward, obs["values"].tolist(), obs["spent"].tolist()))
        done = term or trunc
    return trace


def test_seeded_episodes_are_identical(quickstart):
    a, b = gym.make(ENV_ID, scenario=quickstart), gym.make(ENV_ID, scenario=quickstart)
    assert play(a, 7, 1) == play(b, 7, 1)
    assert play(a, 7, 1) != play(a, 8, 2)


def test_mask_cost_and_reward_follow_the_card(env):
    obs, info = env.reset(seed=3, options={"object": "soda-can-upright"})
    base = env.unwrapped
    n_f = len(base.features)
    assert obs["known"].sum() == 0 and info["action_mask"].all()
    height = base.feature_names.index("Height@6in,0deg")  # a D-Scan: Height, Depth, Top-Hole?
    cost = info["costs"][height]
    obs, reward, term, trunc, info = env.step(height)
    assert reward == pytest.approx(-cost) and obs["spent"][0] == pytest.approx(cost)
    assert base.spent == -reward  # the public figure, at full precision
    revealed = {base.feature_names[i] for i in np.flatnonzero(obs["known"])}
    assert {"Height@6in,0deg", "Depth@6in,0deg", "Top-Hole?@6in,0deg"} <= revealed
    assert not info["action_mask"][height] and info["costs"][height] == 0
    assert abs(base.value_of(height) - 4.83) < 0.5  # a 12 oz can stands 4.83 in tall
    no_grab = n_f + base.class_labels.index("No-Grab")
    obs, reward, term, trunc, info = env.step(no_grab)  # a can can be picked up
    assert not info["success"] and not term
    assert reward == pytest.approx(-(info["seconds"] + base.error_cost))
    assert not info["action_mask"][no_grab]
    assert info["centre_error_mm"] is None  # No-Grab executed several grasps
    wrap = n_f + base.class_labels.index("Front-Wrap@6in,0deg")
    obs, reward, term, trunc, info = env.step(wrap)
    # Verifying No-Grab tried Front-Wrap and picked the can up: it succeeds at no more cost.
    assert info["success"] and term and reward == pytest.approx(-info["seconds"])
    assert info["centre_error_mm"] is None  # nothing executed in this step


def test_an_executed_grasp_reports_where_the_hand_closed(env):
    env.reset(seed=3, options={"object": "soda-can-upright"})
    base = env.unwrapped
    wrap = len(base.features) + base.class_labels.index("Front-Wrap@6in,0deg")
    info = env.step(wrap)[-1]
    assert info["success"]
    assert info["centre_error_mm"] == base.probe.grasp_log[-1]["centre_error_mm"]
    assert 0.0 <= info["centre_error_mm"] < 10.0


def test_info_costs_are_each_features_own_price(env):
    """info["costs"] prices every feature from where the robot stands (one move per
    sensing position), exactly as the probe prices it alone, 0 for the known."""
    env.reset(seed=5, options={"object": "soda-can-upright"})
    base = env.unwrapped
    for action in (base.feature_names.index("Height@6in,90deg"), 0):
        _, _, _, _, info = env.step(action)
        one_by_one = [
            0.0 if base._known[i] else base.probe.cost(n) for i, n in enumerate(base.feature_names)
        ]
        assert info["costs"].tolist() == one_by_one
        assert (info["costs"] == 0).sum() >= 3 and (info["costs"] > 0).sum() > 40


def test_a_masked_action_is_a_no_op(env):
    obs, info = env.reset(seed=0)
    env.step(0)
    obs2, reward, term, trunc, info = env.step(0)
    assert info["invalid_action"] and reward == 0 and not term
    assert (obs2["values"] == env.step(0)[0]["values"]).all()


def test_cs_id3_through_the_env_replays_the_built_in_run(quickstart):
    spec = plan_runs(quickstart.task(), ["cs-id3"], quickstart.seed)[0]
    built_in = run_one(spec)
    env = gym.make(ENV_ID, scenario=quickstart, debrief=True)
    agent = LearnerAgent("cs-id3", env.unwrapped.features)
    result = run_training(
        agent,
        env.unwrapped,
        training_options(quickstart, quickstart.seed),
        quickstart.window,
        quickstart.max_objects,
    )
    assert result.metrics() == built_in["metrics"]
    assert [r.cost for r in result.records] == [t["cost"] for t in built_in["trace"]]


def test_async_vector_env_steps():
    envs = gym.make_vec(ENV_ID, num_envs=2, vectorization_mode="async", scenario="quickstart")
    try:
        obs, info = envs.reset(seed=[1, 2])
        assert obs["known"].shape == (2, 72)
        masks = info["action_mask"]
        actions = [int(np.flatnonzero(m)[0]) for m in masks]
        obs, reward, term, trunc, info = envs.step(actions)
        assert (reward < 0).all() and obs["known"].sum(axis=1).min() >= 1
    finally:
        envs.close()


def test_make_imports_the_module_itself():
    env = gym.make("hero_sim.envs:CSHero/ApproachRecognize-v0", scenario="quickstart")
    assert env.action_space.n == 98


def test_bad_arguments_say_what_to_fix(quickstart):
    with pytest.raises(ValueError, match="unknown or no objects"):
        gym.make(ENV_ID, scenario=quickstart, objects=["no-such-thing"])
    with pytest.raises(ValueError, match="error_cost"):
        gym.make(ENV_ID, scenario=quickstart, error_cost=float("nan"))
