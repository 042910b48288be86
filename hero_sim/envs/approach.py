"""``CSHero/ApproachRecognize-v0``: one object in front of the robot, as a Gymnasium task.

The agent decides, step by step, which sonar procedure to run from which sensing position
(paying the procedure's Table 4 time plus the move there), and when to commit to a grasp
class (executed in MuJoCo and judged by contact physics). It is the approach-recognize task
of Tan (1993), section 3, with the same probe the built-in learners act through
(:class:`hero_sim.task.probe.RobotProbe`); see ``docs/envs/approach-recognize.md``.

Spaces (``F`` = 72 position-dependent features, ``C`` = 26 grasp classes):

* observation ``Dict``: ``values`` (F,) float32 -- feature values in the paper's units
  (inches, degrees; booleans 0/1), 0 where unknown; ``known`` (F,) int8 -- 1 where the value
  is known; ``pose`` (2,) float32 -- the robot's distance (in) from the object's centre and
  its orientation (deg) in the object frame, from overhead vision; ``spent`` (1,) float32 --
  seconds spent on this object so far.
* action ``Discrete(F + C)``: ``i < F`` measures feature ``i`` (its whole procedure runs, so
  the features it reveals together become known too); ``F + j`` attempts class ``j``.
* reward: minus the seconds each step takes; a failed attempt also pays ``error_cost``.
* termination: a successful grasp, or a correct No-Grab (see below). Truncation: after
  ``budget_s`` seconds or ``max_steps`` steps. A masked action is a no-op with reward 0
  (``info["invalid_action"]``).
* ``debrief=True`` adds Table 6's step 5: after a success the episode goes on, with only
  measurements (to tell the object from saved ones of other classes, at their cost) and a
  last action ``finish`` (index ``F + C``) allowed; ``finish`` terminates. The learner
  agents use it to replay the built-in runs exactly.
* ``info``: ``action_mask`` (F + C,) int8 (features already known and classes already
  failed are masked), ``costs`` (F,) what each feature would cost now (0 if known),
  ``object``, and after an attempt ``label``, ``success``, ``cause``, ``seconds`` and
  ``centre_error_mm`` (the grasp log's figure of the one grasp the step executed: the
  gripper's centre line off the object's where the fingers closed; None when the step
  executed no grasp or several, or the fingers never closed).

No-Grab is judged as the scenario's ``no_grab`` key defines it (``hero_sim.task.probe``):
by default the robot pays for the verdict in attempts -- it executes every grasp class not
yet tried on this object, charged in the same step, and No-Grab is correct when they all
fail; if one picks the object up, No-Grab was wrong (an error) and that class then succeeds
at no further cost. With ``no_grab = "teacher"`` a teacher gives the referee's verdict
over all 20 grasps, at no cost.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, cast

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from cslearn.features import Kind
from hero_sim.scenarios import load_scenario
from hero_sim.scenarios.robot import RobotScenario
from hero_sim.task.classes import GRASP_DISTANCE_IN, GRASP_PROCEDURES, grasp_labels
from hero_sim.task.probe import RobotProbe
from hero_sim.task.runner import environment
from hero_sim.units import m_to_in

#: Every grasp class the agent may attempt: No-Grab, each procedure from each approach, and
#: each procedure from "any" approach (the nearest one, the paper's don't-care).
CLASS_LABELS: tuple[str, ...] = tuple(grasp_labels()) + tuple(
    f"{p}@{GRASP_DISTANCE_IN}in,*" for p in GRASP_PROCEDURES
)
DEFAULT_ERROR_COST = 300.0  # s: about one grasp attempt and a repositioning (Table 5)
DEFAULT_BUDGET_S = 6000.0  # s: above measuring everything (~5030 s, Table 8's ID3)
OBJECT_SETS = ("training", "test", "all")


class ApproachRecognizeEnv(gym.Env):
    """The approach-recognize task (see the module doc).

    Args:
        scenario: a robot scenario name or path, or a loaded one: its objects, placement,
            noise and grasp-cost settings, and its start poses.
        objects: which of the scenario's objects an episode draws from: ``training``,
            ``test``, ``all``, or a list of names.
        error_cost: seconds charged on top of a failed attempt's own time.
        budget_s: an episode is truncated once it has spent this many seconds.
        max_steps: and after this many steps.
        debrief: after a success, allow measurements and a ``finish`` action (see above).
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        scenario: Any = "expanded",
        objects: str | Sequence[str] = "training",
        error_cost: float = DEFAULT_ERROR_COST,
        budget_s: float = DEFAULT_BUDGET_S,
        max_steps: int = 200,
        debrief: bool = False,
    ):
        super().__init__()
        loaded = load_scenario(scenario) if isinstance(scenario, str) else scenario
        if not isinstance(loaded, RobotScenario):
            kind = getattr(loaded, "kind", type(loaded).__name__)
            raise ValueError(f"the env needs a robot scenario, not {kind!r}")
        self.scenario = loaded
        if not (math.isfinite(error_cost) and error_cost >= 0):
            raise ValueError(f"error_cost must be a finite number >= 0, not {error_cost!r}")
        if not (math.isfinite(budget_s) and budget_s > 0):
            raise ValueError(f"budget_s must be a finite number > 0, not {budget_s!r}")
        if int(max_steps) < 1:
            raise ValueError(f"max_steps must be >= 1, not {max_steps!r}")
        self.error_cost, self.budget_s, self.max_steps = float(error_cost), budget_s, max_steps
        self.debrief = bool(debrief)
        self.object_names = self._object_names(objects)
        self.robot = environment(self.scenario.task())
        self.features = list(self.robot.features)
        self.feature_names = [f.name for f in self.features]
        # The robot's own class order (it is the order a guess tries them in), then the
        # any-approach classes.
        self.class_labels = list(self.robot.labels) + [
            lab for lab in CLASS_LABELS if lab not in self.robot.labels
        ]
        self.action_names = self.feature_names + self.class_labels + (["finish"] if debrief else [])
        self._index = {name: i for i, name in enumerate(self.feature_names)}
        n_f, n_c = len(self.features), len(self.class_labels)
        self.observation_space = spaces.Dict(
            {
                "values": spaces.Box(-1e6, 1e6, shape=(n_f,), dtype=np.float32),
                "known": spaces.MultiBinary(n_f),
                "pose": spaces.Box(-1e6, 1e6, shape=(2,), dtype=np.float32),
                "spent": spaces.Box(0.0, 1e9, shape=(1,), dtype=np.float32),
            }
        )
        self._n_actions = n_f + n_c + (1 if debrief else 0)
        self.action_space = spaces.Discrete(self._n_actions)
        self.probe: RobotProbe | None = None
        self._spent = 0.0

    def _object_names(self, objects) -> list[str]:
        sc = self.scenario
        if isinstance(objects, str):
            if objects not in OBJECT_SETS:
                raise ValueError(f"objects must be one of {', '.join(OBJECT_SETS)} or a list")
            names = {"training": sc.training, "test": sc.test, "all": sc.training + sc.test}[
                objects
            ]
        else:
            names = tuple(objects)
        known = set(sc.objects())
        unknown = [n for n in names if n not in known]
        if unknown or not names:
            raise ValueError(
                f"unknown or no objects {unknown}; the scenario has: {', '.join(sorted(known))}"
            )
        return list(dict.fromkeys(names))

    # ------------------------------------------------------------------ Gymnasium API
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Present an object. ``options`` may fix ``object`` (a name), ``start`` ((distance
        in, orientation deg)), ``noise_key`` (the sonar noise stream's seed sequence) and
        ``stream`` (the presentation's placement and execution-noise key), to replay a run's
        stream; otherwise they are drawn from the env's seeded generator."""
        super().reset(seed=seed)
        options = dict(options or {})
        rng = self.np_random
        slug = options.get("object") or self.object_names[int(rng.integers(len(self.object_names)))]
        if slug not in self.scenario.objects():
            raise ValueError(f"unknown object {slug!r}")
        starts = self.scenario.start_poses
        d, t = options.get("start") or starts[int(rng.integers(len(starts)))]
        start = (d, t)
        key = options.get("noise_key")
        noise = np.random.default_rng(key if key is not None else int(rng.integers(2**63)))
        # The presentation's stream: where the object lies and how the arm errs, when the
        # scenario varies them (hero_sim.task.probe.RobotProbe).
        stream = options.get("stream")
        if stream is None:
            stream = (int(rng.integers(2**31)), 0, 0, 0, 0)
        self.probe = RobotProbe(self.robot, slug, start, noise, stream=tuple(stream))
        self._values = np.zeros(len(self.features), np.float32)
        self._known = np.zeros(len(self.features), np.int8)
        self._failed = np.zeros(len(self.class_labels), np.int8)
        self._spent, self._steps, self._done, self._debriefing = 0.0, 0, False, False
        return self._observation(), self._info()

    def step(self, action):
        if self.probe is None or self._done:
            raise RuntimeError("call reset() before step() (the episode is over)")
        a = int(action)
        if not 0 <= a < self._n_actions:
            raise ValueError(f"action {action!r} outside Discrete({self._n_actions})")
        n_f, n_c = len(self.features), len(self.class_labels)
        extra: dict = {}
        terminated = False
        seconds, reward = 0.0, 0.0
        if not self._mask()[a]:
            extra = {"invalid_action": True}
        elif a < n_f:
            m = self.probe.measure(self.feature_names[a])
            for name, value in m.values.items():
                i = self._index[name]
                self._known[i] = 1
                self._values[i] = float(cast(float, value))  # numbers and booleans
            seconds, reward = float(m.cost), -float(m.cost)
        elif a < n_f + n_c:
            label = self.class_labels[a - n_f]
            logged = len(self.probe.grasp_log)
            att = self.probe.attempt(label)
            added = self.probe.grasp_log[logged:]
            seconds = float(att.cost)
            reward = -seconds
            if att.success:
                if self.debrief:
                    self._debriefing = True
                else:
                    terminated = True
            else:
                reward -= self.error_cost
                self._failed[a - n_f] = 1
            extra = {
                "label": label,
                "saved_label": att.label,
                "success": bool(att.success),
                "cause": att.cause,
                "seconds": seconds,
                # The one grasp this step executed: where its fingers closed, the gripper's
                # centre line off the object's (mm); None for none or several (No-Grab).
                "centre_error_mm": (added[0].get("centre_error_mm") if len(added) == 1 else None),
            }
        else:  # finish, after a success in debrief mode
            terminated = True
        self._spent += seconds
        self._steps += 1
        truncated = not terminated and (
            self._spent >= self.budget_s or self._steps >= self.max_steps
        )
        self._done = terminated or truncated
        return self._observation(), float(reward), terminated, truncated, self._info(**extra)

    # ------------------------------------------------------------------ helpers
    def _observation(self) -> dict:
        return {
            "values": self._values.copy(),
            "known": self._known.copy(),
            "pose": np.asarray(self._pose(), np.float32),
            "spent": np.asarray([self._spent], np.float32),
        }

    def _pose(self) -> tuple[float, float]:
        """Distance (in) and orientation (deg, object frame) of the base, from vision."""
        p = self._presented
        k = p.k
        dx, dy = p.pose[0] - k.center[0], p.pose[1] - k.center[1]
        return m_to_in(math.hypot(dx, dy)), (math.degrees(math.atan2(dy, dx)) - k.axis_deg) % 360

    def _info(self, **extra) -> dict:
        unknown = self._known == 0
        costs = np.zeros(len(self.feature_names), np.float64)
        p = self._presented
        costs[unknown] = p.costs([n for n, u in zip(self.feature_names, unknown.tolist()) if u])
        return {"action_mask": self._mask(), "costs": costs, "object": p.name, **extra}

    @property
    def _presented(self) -> RobotProbe:
        """The object in front of the robot (after ``reset``)."""
        if self.probe is None:
            raise RuntimeError("call reset() first: no object is presented")
        return self.probe

    def _mask(self) -> np.ndarray:
        classes = np.zeros_like(self._failed) if self._debriefing else 1 - self._failed
        parts = [1 - self._known, classes]
        if self.debrief:
            parts.append(np.array([1 if self._debriefing else 0], np.int8))
        return np.concatenate(parts).astype(np.int8)

    @property
    def spent(self) -> float:
        """Seconds this episode has spent so far: sensing, moving and grasping, without
        error costs (the observation's ``spent``, at full precision)."""
        return self._spent

    def action_masks(self) -> np.ndarray:
        """The current action mask as booleans (what sb3-contrib's MaskablePPO asks for)."""
        return self._mask().astype(bool)

    def value_of(self, feature_index: int):
        """A feature's observed value in its own kind (bool for booleans), or None."""
        if not self._known[feature_index]:
            return None
        v = float(self._values[feature_index])
        return bool(v) if self.features[feature_index].kind is Kind.BOOLEAN else v
