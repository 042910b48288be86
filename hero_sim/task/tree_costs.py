"""What classifying costs: I^2/C trees against I-only trees, and measuring everything.

Both figures of the expanded experiment (section 3.1): the average execution cost of
trees built with I^2/C against trees built with I alone on the same descriptions, and
the cost of measuring every feature (ID3's strategy) from the same start.
"""

from __future__ import annotations

import numpy as np

from cslearn.framework import ObjectRecord, ObjectState
from cslearn.library import Example, Library
from cslearn.measures import get_measure
from cslearn.tree import build_tree, tree_cost
from hero_sim.task.environment import RobotEnvironment
from hero_sim.task.probe import RobotProbe

#: Candidate orders the tree comparison averages over (see :func:`compare_trees`).
TREE_ORDERS = 8


def compare_trees(spec, env: RobotEnvironment, learner) -> dict:
    """Average execution cost of full trees built with I^2/C against I alone.

    ``spec`` is the run's :class:`~hero_sim.task.runner.RunSpec`, ``learner`` the
    learner after training.

    Two sets of descriptions, each used by both measures:

    * ``"library"``: the descriptions the learner saved while training;
    * ``"complete"``: one complete description (all 72 features) of every training object,
      as brute-force ID3 would collect it, labelled with the class the learner learned for
      that object.

    Every node of a tree is priced from where the robot would stand after the tests above
    it (:meth:`RobotProbe.cost_after`), as CS-HERO prices its choices. Each tree then
    classifies every training object once from the run's start pose, moving and paying
    as the robot would (:class:`RecordedProbe`), and reading its values from that
    object's complete description: both measures' trees are judged on the very same
    readings (a paired comparison, which the sensing noise of fresh readings would
    blur), and nothing is sensed twice. Many position-dependent features carry the
    same information (a Height seen from 0 or from 90 deg) and a tree breaks such ties by
    candidate order; so that declaration order (which knows nothing of costs) decides
    neither tree, both are built over the same ``TREE_ORDERS`` random candidate orders and
    their costs averaged. These are batch trees, so the best score wins outright (no tie
    tolerance: the learner's tolerance only keeps an incremental tree from flapping).
    """
    slugs = list(dict.fromkeys(spec.task.training))
    learned = {e.name: e.label for e in learner.library.examples if e.label}
    complete = Library(env.features)
    described: dict[str, dict] = {}
    for j, slug in enumerate(slugs):
        p = RobotProbe(env, slug, spec.start, np.random.default_rng([spec.seed, 7, j]))
        state = ObjectState(p, ObjectRecord(index=0, name=slug))
        while (f := state.next_of_all(env.features)) is not None:
            state.measure(f)
        described[slug] = dict(state.values)
        if slug in learned:
            complete.add(Example(values=described[slug], label=learned[slug], name=slug))

    names = [f.name for f in env.features]
    rng = np.random.default_rng([spec.seed, 6, spec.order_index, spec.start_index])
    orders = [list(rng.permutation(names)) for _ in range(TREE_ORDERS)]
    out: dict = {}
    for which, lib in (("library", learner.library), ("complete", complete)):
        cost = {
            measure: mean_tree_cost(
                env,
                lib,
                measure,
                orders,
                slugs,
                spec.start,
                lambda s: RecordedProbe(env, s, spec.start, described[s]),
            )
            for measure in ("i2/c", "i")
        }
        reduction = (1.0 - cost["i2/c"] / cost["i"]) if cost["i"] else None
        out[which] = {**cost, "reduction": reduction}
    return out


def mean_tree_cost(env, lib, measure: str, orders, slugs, start, probe_of) -> float:
    """The mean over candidate ``orders`` of what a batch tree built from ``lib`` with
    ``measure`` pays to classify each of ``slugs`` once from ``start``, through
    ``probe_of(slug)``; every node priced from where the robot would stand
    (:meth:`RobotProbe.cost_after` of a probe of ``slugs[0]``)."""
    costs = []
    for candidates in orders:
        first = RobotProbe(env, slugs[0], start, np.random.default_rng(0))
        tree = build_tree(
            lib,
            get_measure(measure),
            path_cost_fn=first.cost_after,
            candidates=candidates,
            tolerance=0.0,
        )
        costs.append(tree_cost(tree, lib, map(probe_of, slugs), fallback="nearest"))
    return float(np.mean(costs))


class RecordedProbe(RobotProbe):
    """A what-if probe at the nominal placement that moves and pays as the robot would,
    but reads each procedure's values from a description already measured on the same
    object (``values``: feature name -> value, as a complete tour left it) instead of
    sensing again. A feature the description lacks (not measurable there) stays
    unknown, as it did when the description was measured."""

    def __init__(self, env: RobotEnvironment, slug: str, start, values: dict):
        super().__init__(env, slug, start, np.random.default_rng(0))
        self._recorded: dict[str, dict] = {}  # procedure instance -> its values
        for name, value in values.items():
            self._recorded.setdefault(self.by_name[name].group_key, {})[name] = value

    def read(self, group: str, want_pings: bool) -> tuple[dict, list]:
        return dict(self._recorded.get(group, {})), []


def full_tour_cost(env: RobotEnvironment, slug: str, start: tuple[float, float]) -> float:
    """What measuring all 72 features costs from ``start`` in ID3's order (c = infinity).

    The "against measuring every feature" figure of the expanded experiment, priced by
    the same sensing and moving costs the learners pay.
    """
    p = RobotProbe(env, slug, start, np.random.default_rng([0, 5]))
    state = ObjectState(p, ObjectRecord(index=0, name=slug))
    while (feature := state.next_of_all(env.features)) is not None:
        state.measure(feature)
    return state.record.measure_cost
