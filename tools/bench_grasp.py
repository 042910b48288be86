"""Benchmark the grasp controllers: speed inside the controller vs bare ``mj_step``.

For a few representative attempts it prints, in the same run and on the same model:

* the wall time of the attempt, the part of it spent on the wrist-sonar scans and on the
  rest of the set-up (both timed in the attempt itself), and the physics steps per second
  of the controller loop (from its first step to the verdict);
* the steps per second of a bare Python ``mj_step`` loop that replays the very same
  controls from the very same start state (so the contacts are the same), and of
  ``mujoco.rollout`` doing the same in C;
* the controller's rate as a percentage of the bare loop's (target: at least 50 %).

It prints the median wall time of one attempt (target: at most 0.1 s), and its CPU time
(which other jobs on the machine do not inflate). Then it times the
unperturbed grasp matrix (27 objects x 5 procedures x 4 approaches, plus overhead vision
per object) and prints the mean wall time per attempt. The perturbed matrix's time is
``cshero grasp-matrix --objects all --trials 10 --workers 2``'s own summary (target: at
most 5 minutes on 2 cores).

Usage: ``python tools/bench_grasp.py [--skip-matrix] [--repeat N]``
"""

from __future__ import annotations

import argparse
import contextlib
import statistics
import time

import mujoco
import numpy as np
from mujoco import rollout

from hero_sim.grasping import controllers as grasping
from hero_sim.grasping.attempt import GraspRun
from hero_sim.grasping.referee import Referee

CASES = (
    ("soda-can-upright", "Front-Wrap", 0),
    ("tumbler-16oz-upright", "Top-Pinch", 0),
    ("open-box-lying-side", "Front-Pinch", 90),
    ("tennis-can-lying", "Top-Hor-Grip", 0),
    ("closed-box-10x10x10", "Front-Wrap", 0),
)


def record_controls(world, procedure, theta, sighting):
    """Run the attempt once more, recording the start state and every control update."""
    state_spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    real_step = mujoco.mj_step
    log = {"state": None, "ctrl": [], "nstep": []}

    def recording_step(m, d, nstep=1):
        if log["state"] is None:
            state = np.empty(mujoco.mj_stateSize(m, state_spec))
            mujoco.mj_getState(m, d, state, state_spec)
            log["state"] = state
        log["ctrl"].append(d.ctrl.copy())
        log["nstep"].append(nstep)
        real_step(m, d, nstep=nstep)

    world.place_object()
    grasping.mujoco.mj_step = recording_step
    try:
        outcome = grasping.run_grasp(world, procedure, theta, sighting)
    finally:
        grasping.mujoco.mj_step = real_step
    return log, outcome, world.data.qpos.copy()


def bare_replay(world, log, repeat):
    """Steps/s of a bare mj_step loop and of rollout replaying the recorded controls."""
    m, d = world.model, world.data
    state_spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    ctrl, nstep = log["ctrl"], log["nstep"]
    total = sum(nstep)
    best_loop = 0.0
    final = None
    for _ in range(repeat):
        # A reset first wakes every body, as placing the object does (the state vector
        # does not hold MuJoCo's sleep states).
        mujoco.mj_resetData(m, d)
        mujoco.mj_setState(m, d, log["state"], state_spec)
        t = time.perf_counter()
        for u, n in zip(ctrl, nstep):
            d.ctrl[:] = u
            mujoco.mj_step(m, d, nstep=n)
        best_loop = max(best_loop, total / (time.perf_counter() - t))
        final = d.qpos.copy()
    per_step = np.repeat(np.array(ctrl), nstep, axis=0)[None]
    best_roll = 0.0
    for _ in range(repeat):
        t = time.perf_counter()
        rollout.rollout(m, mujoco.MjData(m), log["state"][None], per_step)
        best_roll = max(best_roll, total / (time.perf_counter() - t))
    return best_loop, best_roll, final


SCANS = ("look_height", "centre_on_object", "sonar_profile")


@contextlib.contextmanager
def timed_scans():
    """Time the attempt's wrist-sonar scans (first look, centring, height profile) as it
    runs them, and note when its controller loop starts (the ``GraspRun`` is made just before
    the first physics step): yields ``[scan seconds, loop start]``, filled in as it runs."""
    total = [0.0, None]
    saved = {name: getattr(grasping, name) for name in SCANS}
    run_init = GraspRun.__init__

    def loop_start(self, *args, **kwargs):
        run_init(self, *args, **kwargs)
        total[1] = time.perf_counter()

    def timed(fn):
        def call(*args, **kwargs):
            t = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                total[0] += time.perf_counter() - t

        return call

    for name, fn in saved.items():
        setattr(grasping, name, timed(fn))
    GraspRun.__init__ = loop_start
    try:
        yield total
    finally:
        for name, fn in saved.items():
            setattr(grasping, name, fn)
        GraspRun.__init__ = run_init


def bench_cases(repeat: int) -> None:
    referee = Referee()
    print(
        f"{'attempt':44s} {'result':10s} {'wall s':>7s} {'scan s':>7s} {'setup s':>7s} "
        f"{'sim s':>6s} "
        f"{'steps':>6s} {'ctrl st/s':>10s} {'bare st/s':>10s} {'rollout':>9s} {'ctrl/bare':>9s}"
    )
    ratios = []
    medians, cpu_medians = [], []
    for slug, proc, theta in CASES:
        world = referee.world(slug)
        sighting = referee.sighting(slug)
        world.place_object()
        grasping.run_grasp(world, proc, theta, sighting)  # warm-up (caches, CPU clocks)
        walls, cpus, scans, loops = [], [], [], []
        for _ in range(repeat):
            world.place_object()
            with timed_scans() as timing:
                t, c = time.perf_counter(), time.process_time()
                outcome = grasping.run_grasp(world, proc, theta, sighting)
                end = time.perf_counter()
                walls.append(end - t)
                cpus.append(time.process_time() - c)
            scans.append(timing[0])
            loops.append(end - timing[1] if timing[1] is not None else float("nan"))
        best = min(range(repeat), key=lambda i: walls[i])
        wall, scan, loop = walls[best], scans[best], loops[best]
        medians.append(statistics.median(walls))
        cpu_medians.append(statistics.median(cpus))
        ctrl_rate = outcome.steps / loop
        log, again, final_ctrl = record_controls(world, proc, theta, sighting)
        loop_rate, roll_rate, final_bare = bare_replay(world, log, repeat)
        same = np.allclose(final_ctrl, final_bare, atol=1e-9)
        ratios.append(ctrl_rate / loop_rate)
        result = "success" if outcome.success else outcome.cause
        print(
            f"{slug + ' ' + proc + ' @' + str(theta):44s} {result:10s} {wall:7.3f} "
            f"{scan:7.4f} {wall - scan - loop:7.4f} {outcome.sim_time:6.2f} {outcome.steps:6d} "
            f"{ctrl_rate:10.0f} "
            f"{loop_rate:10.0f} "
            f"{roll_rate:9.0f} {100 * ctrl_rate / loop_rate:8.0f}%"
            + ("" if same else "  (replay diverged)")
        )
    print(
        f"controller rate vs bare mj_step loop: mean {100 * statistics.mean(ratios):.0f} %, "
        f"min {100 * min(ratios):.0f} % (target >= 50 %)"
    )
    print(
        f"one grasp attempt, median wall time over the cases: "
        f"{statistics.median(medians):.3f} s (target <= 0.1 s); CPU time "
        f"{statistics.median(cpu_medians):.3f} s; mean over the cases "
        f"{statistics.mean(medians):.3f} s wall, {statistics.mean(cpu_medians):.3f} s CPU"
    )
    print(
        "(wall: the whole attempt, best of the repeats; scan: its wrist-sonar first look, "
        "centring and height scans, timed in that attempt; setup: the rest before the "
        "first physics step (planning, placing the robot); ctrl st/s: physics steps per "
        "second of the controller loop, from its first step to the verdict)"
    )


def bench_matrix() -> None:
    from hero_sim.cli.grasp_matrix import select_objects
    from hero_sim.reports.grasp_matrix import agrees, object_row

    referee = Referee()
    slugs = select_objects("all")
    t = time.perf_counter()
    rows = {slug: object_row(referee, slug) for slug in slugs}
    total = time.perf_counter() - t
    attempts = referee.simulated
    agreement = sum(agrees(r) for r in rows.values()) / len(rows)
    print(
        f"full grasp matrix: {len(slugs)} objects, {attempts} attempts in {total:.1f} s "
        f"; {total / attempts:.3f} s per attempt including vision; "
        f"agreement with Table 7 {agreement:.3f}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-matrix", action="store_true", help="skip the full matrix timing")
    parser.add_argument("--repeat", type=int, default=5, help="timing repeats (best is kept)")
    args = parser.parse_args()
    bench_cases(args.repeat)
    if not args.skip_matrix:
        bench_matrix()


if __name__ == "__main__":
    main()
