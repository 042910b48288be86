"""Benchmark: the learners' own time per object, and ID3's full build against scikit-learn.

For each library size (default 10^2 .. 10^5 examples) over 72 features (24 Boolean, 24
nominal with 4 values, 24 numeric on a 1-inch grid with 0.3 in. expected error, six
classes decided by a few features plus 2 % label noise), a learner is given a library of
that size, decides ``--warmup`` objects untimed (a learner in use revisits its recent
paths, whose counts CS-ID3 keeps), then ``--objects`` new objects through the Table 1
loop. Reported:
milliseconds per object of the learner's own work (identify, predict, select,
discriminate, update), with the probe's time subtracted. "by distance" is CS-ID3 as the
robot runs it (``identification="distance"``).

* CS-ID3 and CS-IBL libraries hold partial examples (each feature known with probability
  0.5), as they do in use; ID3's holds complete examples.
* "ID3 full build" is :func:`cslearn.tree.build_tree` with plain information gain on the
  complete examples -- what brute-force incremental ID3 redoes after every object -- and is
  compared with ``sklearn.tree.DecisionTreeClassifier(criterion="entropy")`` on the same
  data (integer-coded features; scikit-learn makes binary splits, ID3 multiway ones), when
  scikit-learn is installed (``pip install -e ".[bench]"``).

Target: CS-ID3 under 5 ms per object at 10^4 examples x 72 features.

``--lookahead K`` (default 2) also times CS-ID3 with ``lookahead = K`` (cslearn.lookahead)
on a robot-like variant of the same library: the 72 features come from 24 procedures of
three features each (a procedure pays once, as a D-Scan does), made at 12 sensing
positions, and the probe offers ``cost_after`` with a moving cost between positions
(seconds proportional to the distance on a ring), as the robot's does. Identification by
distance, nearest fallback (the robot's CS-ID3). Reported: milliseconds per *decision*
(one uncached search; mean and max over every search the objects caused; wall clock, and
CPU time of the process) and per object.
Target: at most 50 ms per decision at 10^3 examples x 72 features with K = 2.
``--cs-opt`` times ``cs-opt``'s exact search the same way (a decision past its work bound
includes the lookahead it falls back to). Target: at most 100 ms per decision at 10^3
examples.

``--plain-ibl`` times CS-IBL against its plain step-by-step formulation
(``tests/cslearn/plain_cs_ibl.py``) on the same library, object by object alternating,
and stops with an error if any decision differs.
Target: CS-IBL at most 60 ms per object at 10^5 examples x 72 features.

Usage: ``python tools/bench_learners.py [--sizes 100 1000 10000 100000] [--objects 20]``
"""

from __future__ import annotations

import argparse
import copy
import sys
import time
from pathlib import Path

import numpy as np

from cslearn.features import Feature, Kind
from cslearn.framework import run_object
from cslearn.learners import make_learner
from cslearn.learners.cs_opt import OptimalSearch
from cslearn.library import Example
from cslearn.lookahead import Lookahead as LookaheadSearch
from cslearn.measures import get_measure
from cslearn.probe import TableProbe
from cslearn.tree import build_tree, count_nodes

LABELS = [f"class-{k}" for k in range(6)]


def make_features() -> list[Feature]:
    feats = []
    for i in range(24):
        feats.append(Feature(f"bool{i}", Kind.BOOLEAN, cost=float(10 + i)))
        feats.append(Feature(f"nom{i}", Kind.NOMINAL, cost=float(20 + i)))
        feats.append(Feature(f"num{i}", Kind.NUMERIC, cost=float(30 + i), error=0.3, high=20.0))
    return feats


def make_data(n: int, feats: list[Feature], rng: np.random.Generator):
    """Integer matrix (n x F) of values and their classes."""
    cols = []
    for f in feats:
        if f.kind is Kind.BOOLEAN:
            cols.append(rng.integers(0, 2, n))
        elif f.kind is Kind.NOMINAL:
            cols.append(rng.integers(0, 4, n))
        else:
            cols.append(rng.integers(0, 21, n))
    x = np.stack(cols, axis=1)
    y = (x[:, 0] * 3 + x[:, 1] + (x[:, 2] > 10) * 2 + x[:, 4]) % len(LABELS)
    noise = rng.random(n) < 0.02
    y[noise] = rng.integers(0, len(LABELS), noise.sum())
    return x, y


def to_values(row, feats, mask=None) -> dict:
    out = {}
    for j, f in enumerate(feats):
        if mask is not None and not mask[j]:
            continue
        v = int(row[j])
        out[f.name] = (
            bool(v) if f.kind is Kind.BOOLEAN else (f"v{v}" if f.kind is Kind.NOMINAL else float(v))
        )
    return out


def _timed(method):
    def wrapper(self, *args):
        t = time.perf_counter()
        try:
            return method(self, *args)
        finally:
            TimedProbe.spent += time.perf_counter() - t

    return wrapper


class TimedProbe(TableProbe):
    """A table probe that keeps the time spent inside it (to subtract from the loop)."""

    spent = 0.0
    cost = _timed(TableProbe.cost)
    measure = _timed(TableProbe.measure)
    attempt = _timed(TableProbe.attempt)


def learner_ms(name, n, feats, x, y, partial, objects, rng, warmup=10, **params) -> float:
    learner = make_learner(name, feats, **params)
    mask = rng.random(x.shape) < 0.5 if partial else None
    for i in range(n):
        learner.library.add(
            Example(to_values(x[i], feats, None if mask is None else mask[i]), LABELS[y[i]])
        )
    xt, yt = make_data(objects + warmup, feats, rng)
    for i in range(warmup):  # not timed: a learner in use revisits its recent paths
        run_object(learner, TimedProbe(feats, to_values(xt[i], feats), LABELS[yt[i]], LABELS))
    TimedProbe.spent = 0.0
    start = time.perf_counter()
    for i in range(warmup, warmup + objects):
        probe = TimedProbe(feats, to_values(xt[i], feats), LABELS[yt[i]], LABELS)
        run_object(learner, probe, index=i + 1)
    total = time.perf_counter() - start - TimedProbe.spent
    return 1000.0 * total / objects


def plain_ibl_ms(n, feats, objects, rng, warmup=5) -> tuple[float, float]:
    """(vectorised, plain) CS-IBL milliseconds per object on one library of ``n`` partial
    examples, alternating object by object; raises if a decision differs."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from tests.cslearn.plain_cs_ibl import PlainCSIBL

    x, y = make_data(n, feats, rng)
    fast = make_learner("cs-ibl", feats)
    mask = rng.random(x.shape) < 0.5
    for i in range(n):
        fast.library.add(Example(to_values(x[i], feats, mask[i]), LABELS[y[i]]))
    plain = PlainCSIBL(feats)
    plain.library = copy.deepcopy(fast.library)
    xt, yt = make_data(objects + warmup, feats, rng)
    spent = {"fast": 0.0, "plain": 0.0}
    for i in range(objects + warmup):
        seen = []
        for which, learner in (("fast", fast), ("plain", plain)):
            probe = TimedProbe(feats, to_values(xt[i], feats), LABELS[yt[i]], LABELS)
            TimedProbe.spent = 0.0
            t = time.perf_counter()
            rec = run_object(learner, probe, index=i + 1)
            if i >= warmup:
                spent[which] += time.perf_counter() - t - TimedProbe.spent
            seen.append(([m.feature for m in rec.measurements], rec.predicted, rec.saved))
        if seen[0] != seen[1]:
            raise SystemExit(f"object {i + 1}: the vectorised CS-IBL decided otherwise")
    return 1000.0 * spent["fast"] / objects, 1000.0 * spent["plain"] / objects


def robot_like_features() -> list[Feature]:
    """The bench's 72 features grouped in 24 procedures of three (one per kind)."""
    feats = []
    for i in range(24):
        g = f"proc{i}"
        feats.append(Feature(f"bool{i}", Kind.BOOLEAN, cost=float(40 + i), group=g))
        feats.append(Feature(f"nom{i}", Kind.NOMINAL, cost=float(40 + i), group=g))
        feats.append(
            Feature(f"num{i}", Kind.NUMERIC, cost=float(40 + i), error=0.3, high=20.0, group=g)
        )
    return feats


class MovingProbe(TimedProbe):
    """Procedure i is made at position i % 12 on a ring; moving costs 5 s per step, from
    where the last measurement was made (position 0 at the start)."""

    def __init__(self, *a, **k):
        super().__init__(*a, **k)
        self.at = 0

    @staticmethod
    def _pos(name: str) -> int:
        return int("".join(ch for ch in name if ch.isdigit())) % 12

    @staticmethod
    def _move(a: int, b: int) -> float:
        d = abs(a - b) % 12
        return 5.0 * min(d, 12 - d)

    def cost(self, feature):
        base = TableProbe.cost(self, feature)
        return base + self._move(self.at, self._pos(feature)) if base else 0.0

    def cost_after(self, feature, tested):
        if TableProbe.cost(self, feature) == 0.0:
            return 0.0
        f = self._feature(feature)
        if any(self._feature(t).group_key == f.group_key for t in tested):
            return 0.0
        here = self._pos(tested[-1]) if tested else self.at
        return float(f.cost) + self._move(here, self._pos(feature))

    def measure(self, feature):
        m = TableProbe.measure(self, feature)
        self.at = self._pos(feature)
        return m


def lookahead_ms(n, k, objects, rng, warmup=5, name="cs-id3", search=None) -> tuple:
    """(mean ms per search, max ms per search, ms per object, searches, mean CPU ms per
    search, max CPU ms per search) at n examples (wall clock but for the last two).
    ``name="cs-opt"`` times cs-opt's exact search instead (``search`` its class)."""
    feats = robot_like_features()
    x, y = make_data(n, feats, rng)
    params = {"lookahead": k} if name == "cs-id3" else {}
    learner = make_learner(name, feats, identification="distance", fallback="nearest", **params)
    Lookahead = search or LookaheadSearch
    # partial examples as the robot saves them: whole procedures known or not
    mask = np.repeat(rng.random((n, 24)) < 0.5, 3, axis=1)
    for i in range(n):
        learner.library.add(Example(to_values(x[i], feats, mask[i]), LABELS[y[i]]))
    times: list[float] = []
    cpu: list[float] = []
    real = Lookahead.choose

    def timed(self, *a, **kw):
        t, c = time.perf_counter(), time.process_time()
        try:
            return real(self, *a, **kw)
        finally:
            times.append(time.perf_counter() - t)
            cpu.append(time.process_time() - c)

    xt, yt = make_data(objects + warmup, feats, rng)
    Lookahead.choose = timed
    try:
        for i in range(warmup):
            run_object(learner, MovingProbe(feats, to_values(xt[i], feats), LABELS[yt[i]], LABELS))
        times.clear()
        cpu.clear()
        TimedProbe.spent = 0.0
        start = time.perf_counter()
        for i in range(warmup, warmup + objects):
            probe = MovingProbe(feats, to_values(xt[i], feats), LABELS[yt[i]], LABELS)
            run_object(learner, probe, index=i + 1)
        total = time.perf_counter() - start - TimedProbe.spent
    finally:
        Lookahead.choose = real
    if not times:
        return 0.0, 0.0, 1000.0 * total / objects, 0, 0.0, 0.0
    return (
        1000.0 * float(np.mean(times)),
        1000.0 * float(np.max(times)),
        1000.0 * total / objects,
        len(times),
        1000.0 * float(np.mean(cpu)),
        1000.0 * float(np.max(cpu)),
    )


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[100, 1000, 10_000, 100_000])
    ap.add_argument("--objects", type=int, default=50, help="timed objects per learner")
    ap.add_argument("--warmup", type=int, default=10, help="untimed objects decided first")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--lookahead", type=int, default=2, help="K of the lookahead timing (0: skip)")
    ap.add_argument(
        "--lookahead-sizes", type=int, nargs="+", default=[1000], help="library sizes for it"
    )
    ap.add_argument("--only-lookahead", action="store_true", help="skip the other timings")
    ap.add_argument(
        "--cs-opt", action="store_true", help="also time cs-opt's exact search per decision"
    )
    ap.add_argument(
        "--plain-ibl", action="store_true", help="CS-IBL against its plain formulation, only"
    )
    args = ap.parse_args(argv)
    if args.plain_ibl:
        print(f"{'examples':>9} {'cs-ibl ms/obj':>14} {'plain ms/obj':>13} {'same':>5}")
        for n in args.sizes:
            fast, plain = plain_ibl_ms(
                n, make_features(), args.objects, np.random.default_rng([args.seed, n])
            )
            print(f"{n:>9} {fast:>14.1f} {plain:>13.1f} {'yes':>5}", flush=True)
        return 0
    if args.lookahead:
        print(
            f"{'examples':>9} {'lookahead':>9} {'ms/decision':>12} {'max ms':>8} "
            f"{'ms/object':>10} {'decisions':>10} {'CPU ms/dec.':>12} {'CPU max':>8}"
        )
        for n in args.lookahead_sizes:
            rng = np.random.default_rng([args.seed, n, 7])
            mean, top, per_obj, count, cpu, cpu_top = lookahead_ms(
                n, args.lookahead, args.objects, rng
            )
            print(
                f"{n:>9} {args.lookahead:>9} {mean:>12.1f} {top:>8.1f} {per_obj:>10.1f} "
                f"{count:>10} {cpu:>12.1f} {cpu_top:>8.1f}",
                flush=True,
            )
        if args.cs_opt:
            for n in args.lookahead_sizes:
                rng = np.random.default_rng([args.seed, n, 7])
                mean, top, per_obj, count, cpu, cpu_top = lookahead_ms(
                    n, 0, args.objects, rng, name="cs-opt", search=OptimalSearch
                )
                print(
                    f"{n:>9} {'cs-opt':>9} {mean:>12.1f} {top:>8.1f} {per_obj:>10.1f} "
                    f"{count:>10} {cpu:>12.1f} {cpu_top:>8.1f}",
                    flush=True,
                )
        if args.only_lookahead:
            return 0
    feats = make_features()
    try:
        from sklearn.tree import DecisionTreeClassifier
    except ImportError:
        DecisionTreeClassifier = None
        print(
            "scikit-learn not installed: no comparison (pip install -e '.[bench]')", file=sys.stderr
        )
    print(
        f"{'examples':>9} {'cs-id3 ms/obj':>14} {'by distance':>12} {'cs-ibl ms/obj':>14} "
        f"{'id3 ms/obj':>11} "
        f"{'id3 build s':>12} {'nodes':>7} {'sklearn s':>10} {'ratio':>7}"
    )
    for n in args.sizes:
        rng = np.random.default_rng([args.seed, n])
        x, y = make_data(n, feats, rng)
        same = copy.deepcopy(rng)  # the same library and objects for both CS-ID3 modes
        cs_id3 = learner_ms("cs-id3", n, feats, x, y, True, args.objects, rng, args.warmup)
        # The robot's CS-ID3 identifies by distance over every known value.
        cs_id3_d = learner_ms(
            "cs-id3",
            n,
            feats,
            x,
            y,
            True,
            args.objects,
            same,
            args.warmup,
            identification="distance",
            fallback="nearest",
        )
        cs_ibl = learner_ms("cs-ibl", n, feats, x, y, True, args.objects, rng, args.warmup)
        id3 = learner_ms("id3", n, feats, x, y, False, args.objects, rng, args.warmup)
        lib = make_learner("id3", feats).library
        for i in range(n):
            lib.add(Example(to_values(x[i], feats), LABELS[y[i]]))
        t = time.perf_counter()
        tree = build_tree(lib, get_measure("i"))
        build = time.perf_counter() - t
        sk, ratio = "-", "-"
        if DecisionTreeClassifier is not None:
            t = time.perf_counter()
            DecisionTreeClassifier(criterion="entropy", random_state=0).fit(x, y)
            sk_s = time.perf_counter() - t
            sk, ratio = f"{sk_s:.4f}", f"{build / sk_s:.1f}"
        print(
            f"{n:>9} {cs_id3:>14.2f} {cs_id3_d:>12.2f} {cs_ibl:>14.2f} {id3:>11.2f} {build:>12.4f} "
            f"{count_nodes(tree):>7} {sk:>10} {ratio:>7}",
            flush=True,
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
