"""Agents that act on ``CSHero/ApproachRecognize-v0`` through the Gymnasium API only.

* :class:`RandomAgent` -- a uniformly random action among those the mask allows.
* :class:`LearnerAgent` -- a :mod:`cslearn` learner (CS-ID3, CS-IBL, ID3, IBL) that learns
  across episodes: each episode it runs the Table 1 loop (:func:`cslearn.run_object`)
  against a :class:`GymProbe`, which turns the learner's measurements and attempts into
  env steps. ``LearnerAgent("ibl")`` is the measure-everything, nearest-neighbour agent.

An agent's ``run_episode(env, seed=None, options=None)`` plays one episode and returns an
:class:`Episode`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from cslearn import make_learner
from cslearn.framework import ObjectRecord, run_object
from cslearn.probe import Attempt, Measurement
from cslearn.runs import run_sequence
from hero_sim.task.runner import ROBOT_LEARNER_PARAMS, object_order


@dataclass
class Episode:
    """What one episode cost and whether its first attempt succeeded.

    Attributes:
        object: the object's name.
        cost: seconds spent (measuring, moving, grasping), without error costs.
        reward: the env's return (minus the seconds and the error costs).
        first_attempt_success: the first grasp class attempted worked.
        success: some attempt worked.
        steps: env steps taken.
        record: the learner's record of the object (learner agents only).
    """

    object: str
    cost: float = 0.0
    reward: float = 0.0
    first_attempt_success: bool = False
    success: bool = False
    steps: int = 0
    attempts: list[str] = field(default_factory=list)
    record: ObjectRecord | None = None


class EpisodeTracker:
    """Steps an env and keeps the episode's running figures."""

    def __init__(self, env, seed, options):
        self.env = env
        self.obs, self.info = env.reset(seed=seed, options=options)
        self.episode = Episode(object=self.info["object"])
        self.over = False

    def step(self, action: int):
        obs, reward, terminated, truncated, info = self.env.step(action)
        ep = self.episode
        ep.steps += 1
        ep.reward += reward
        if "label" in info:
            ep.cost += info["seconds"]
            if not ep.attempts:
                ep.first_attempt_success = bool(info["success"])
            ep.attempts.append(info["label"])
            ep.success = ep.success or bool(info["success"])
        else:
            ep.cost += -reward
        self.obs, self.info = obs, info
        self.over = terminated or truncated
        return obs, reward, terminated, truncated, info


class RandomAgent:
    """A random action among the allowed ones (the mask), from its own seeded generator."""

    name = "random"

    def __init__(self, seed: int = 0):
        self.rng = np.random.default_rng(seed)

    def run_episode(self, env, seed=None, options=None) -> Episode:
        t = EpisodeTracker(env, seed, options)
        while not t.over:
            allowed = np.flatnonzero(t.info["action_mask"])
            t.step(int(self.rng.choice(allowed)))
        return t.episode


class GymProbe:
    """A :class:`cslearn.probe.Probe` over a running episode: ``cost`` reads the env's
    ``info["costs"]``, ``measure`` and ``attempt`` are env steps."""

    def __init__(self, tracker: EpisodeTracker):
        self.t = tracker
        env = tracker.env.unwrapped
        self._features = env.features
        self._f_index = {n: i for i, n in enumerate(env.feature_names)}
        self._c_index = {n: len(env.feature_names) + j for j, n in enumerate(env.class_labels)}
        self._labels = [lab for lab in env.class_labels if not lab.endswith(",*")]
        self.name = tracker.episode.object

    @property
    def features(self):
        return self._features

    @property
    def labels(self):
        return self._labels

    def cost(self, feature: str) -> float:
        return float(self.t.info["costs"][self._f_index[feature]])

    def measure(self, feature: str) -> Measurement:
        i = self._f_index[feature]
        if self.t.over or self.t.obs["known"][i]:
            return Measurement(values={}, cost=0.0)
        before = self.t.obs["known"].copy()
        _, reward, *_ = self.t.step(i)
        env = self.t.env.unwrapped
        new = np.flatnonzero(self.t.obs["known"] & (1 - before))
        return Measurement(
            values={env.feature_names[k]: env.value_of(k) for k in new}, cost=-reward
        )

    def attempt(self, label: str) -> Attempt:
        if self.t.over:
            return Attempt(label=label, success=False, cost=0.0, cause="episode over")
        _, _, _, _, info = self.t.step(self._c_index[label])
        return Attempt(
            label=info["saved_label"],
            success=info["success"],
            cost=info["seconds"],
            cause=info["cause"],
        )

    def finish(self) -> None:
        """End a debriefing episode (Table 6's step 5 is done)."""
        if not self.t.over and self.t.info["action_mask"][-1] and self.t.env.unwrapped.debrief:
            self.t.step(self.t.env.action_space.n - 1)


class LearnerAgent:
    """A cslearn learner as an agent that learns across episodes.

    Args:
        learner: ``cs-id3``, ``cs-ibl``, ``id3`` or ``ibl``.
        features: the env's features (``env.unwrapped.features``).
        params: learner parameters; CS-ID3 defaults to the robot's
            (:data:`hero_sim.task.runner.ROBOT_LEARNER_PARAMS`).
    """

    def __init__(self, learner: str, features, **params):
        self.name = learner
        merged = dict(ROBOT_LEARNER_PARAMS.get(learner, {}))
        merged.update(params)
        self.learner = make_learner(learner, features, **merged)
        self.episodes = 0

    def run_episode(self, env, seed=None, options=None) -> Episode:
        t = EpisodeTracker(env, seed, options)
        self.episodes += 1
        probe = GymProbe(t)
        rec = run_object(self.learner, probe, index=self.episodes)
        probe.finish()
        t.episode.record = rec
        return t.episode


def training_options(scenario, seed: int, order_index: int = 0, start_index: int = 0):
    """``reset`` options that replay a robot run's training stream: the ``i``-th episode is
    the ``i``-th object of order ``order_index`` (repeated), from start pose
    ``start_index``, with the run's sonar noise stream (:mod:`hero_sim.scenarios.robot`)."""
    order = object_order(scenario, seed, order_index)
    start = scenario.start_poses[start_index]

    def options(i: int) -> dict:
        return {
            "object": order[i % len(order)],
            "start": start,
            "noise_key": [seed, 2, order_index, start_index, i],
            "stream": (seed, 0, order_index, start_index, i),
        }

    return options


def test_options(scenario, seed: int, order_index: int = 0, start_index: int = 0):
    """``reset`` options of a run's test phase (its first pass): each test object once."""
    start = scenario.start_poses[start_index]
    return [
        {
            "object": slug,
            "start": start,
            "noise_key": [seed, 3, order_index, start_index, j],
            "stream": (seed, 1, order_index, start_index, j),
        }
        for j, slug in enumerate(scenario.test)
    ]


def run_training(agent: LearnerAgent, env, options, window: int, max_objects: int):
    """Present episodes ``options(0), options(1), ...`` to a learner agent until it converges
    by the rule of :func:`cslearn.run_sequence` (the runner's rule): the learner's result."""

    probes: list[GymProbe] = []

    def probe(i: int) -> GymProbe:
        if probes:
            probes[-1].finish()
        agent.episodes += 1
        probes.append(GymProbe(EpisodeTracker(env, None, options(i))))
        return probes[-1]

    result = run_sequence(agent.learner, probe, window=window, max_objects=max_objects)
    if probes:
        probes[-1].finish()
    return result
