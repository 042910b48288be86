"""Train sb3-contrib's MaskablePPO on CSHero/ApproachRecognize-v0 (not part of CI).

    pip install -e ".[rl]"           # gymnasium, stable-baselines3, sb3-contrib (and torch)
    python examples/train_maskable_ppo.py --steps 20000 --scenario expanded

It trains on the scenario's training objects, then evaluates on its test objects (one
episode each, deterministic policy) and prints the figures tools/bench_env.py prints for
the other agents: cost per episode, first-attempt success on the test set, and the total
cost with error costs.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np
from gymnasium.wrappers import FlattenObservation
from sb3_contrib import MaskablePPO
from sb3_contrib.common.wrappers import ActionMasker

from hero_sim.envs import ENV_ID
from hero_sim.envs.agents import test_options


class EpisodeCosts(gym.Wrapper):
    """Records each finished episode's seconds (without error costs) and its return."""

    def __init__(self, env):
        super().__init__(env)
        self.costs: list[float] = []
        self.returns: list[float] = []
        self._return = 0.0

    def reset(self, **kwargs):
        self._return = 0.0
        return self.env.reset(**kwargs)

    def step(self, action):
        obs, reward, term, trunc, info = self.env.step(action)
        self._return += float(reward)
        if term or trunc:
            self.costs.append(float(self.env.get_wrapper_attr("spent")))
            self.returns.append(self._return)
        return obs, reward, term, trunc, info


def make_env(scenario: str, objects: str, error_cost: float):
    env = gym.make(ENV_ID, scenario=scenario, objects=objects, error_cost=error_cost)
    env = EpisodeCosts(env)
    env = FlattenObservation(env)
    return ActionMasker(env, lambda e: e.unwrapped.action_masks())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="expanded")
    ap.add_argument("--steps", type=int, default=20_000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--error-cost", type=float, default=300.0)
    args = ap.parse_args()
    env = make_env(args.scenario, "training", args.error_cost)
    model = MaskablePPO("MlpPolicy", env, seed=args.seed, n_steps=512, batch_size=128, verbose=0)
    start = time.perf_counter()
    model.learn(total_timesteps=args.steps)
    seconds = time.perf_counter() - start
    record = env.get_wrapper_attr("costs"), env.get_wrapper_attr("returns")
    costs_train, returns_train = record
    print(
        f"trained {args.steps} steps in {seconds:.0f} s ({args.steps / seconds:.1f} steps/s "
        f"with the policy updates): {len(costs_train)} training episodes, cost per episode "
        f"first 10 {np.mean(costs_train[:10]):.0f} s, last 10 {np.mean(costs_train[-10:]):.0f} s"
    )
    test = make_env(args.scenario, "test", args.error_cost)
    scenario = test.unwrapped.scenario
    firsts, costs, total = 0, [], 0.0
    for j, options in enumerate(test_options(scenario, args.seed)):
        obs, info = test.reset(seed=args.seed + 10_000 + j, options=options)
        done, first = False, None
        while not done:
            action, _ = model.predict(
                obs, action_masks=test.unwrapped.action_masks(), deterministic=True
            )
            obs, reward, term, trunc, info = test.step(int(action))
            total -= reward
            if "success" in info and first is None:
                first = info["success"]
            done = term or trunc
        spent = float(test.get_wrapper_attr("spent"))  # seconds on this object, without error costs
        firsts += bool(first)
        costs.append(spent)
    print(
        f"test: first attempt {firsts}/{len(costs)}, {np.mean(costs):.0f} s per object, "
        f"total with error costs {total:.0f} s (training and test together: "
        f"{total - sum(returns_train):.0f} s)"
    )


if __name__ == "__main__":
    main()
