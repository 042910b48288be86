"""What checking sonar poses costs, and what it finds.

Prints, in one run:

* the wall time of one ``Robot.pose_sonar`` with and without the clearance check, of
  ``Clearance.distance`` alone and of the independent ``mj_collision`` verification, and
  per pose of ``Robot.sonar_poses`` on a D-Scan line (as the procedures pose the sonar);
* for catalog objects (default three, ``--all`` for the 27), a noise-free tour of all 72
  features: poses checked, refused, colliding, the deepest penetration, and the tour's
  wall time with the check on and off.

    python tools/bench_poses.py [--all]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from hero_sim.robot.kinematics import Clearance, Robot
from hero_sim.senses import procedures
from hero_sim.world.catalog import CATALOG, get_object
from hero_sim.world.scene import World


def per_call(fn, n: int = 2000) -> float:
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n * 1e6


def tour(slug: str, check: bool):
    world = World(get_object(slug))
    original, close = Robot.pose_sonar, Clearance.close
    if not check:

        def unchecked(self, *a, **k):
            k["check"] = False
            return original(self, *a, **k)

        def verify_only(self, xpos, xmat, scene, within, pairs="clearance"):
            # No pose is found close (none is planned again), every pose taken goes
            # through mj_collision: kinematics alone, verified.
            return np.full(len(xpos), pairs == "contact")

        Robot.pose_sonar = unchecked
        Clearance.close = verify_only
    try:
        t0 = time.perf_counter()
        result = procedures.measure_all(world, noise=False)
        return result, time.perf_counter() - t0
    finally:
        Robot.pose_sonar, Clearance.close = original, close


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--all", action="store_true", help="all 27 catalog objects")
    args = ap.parse_args()
    world = World(get_object("closed-box-11x9x12"))
    robot = world.robot
    above = (0.1, 0.0, 0.46)
    print("per pose (us):")

    def fresh_pose():
        robot.clearance._measured.clear()  # a pose that repeats no earlier measurement
        return robot.pose_sonar(above, (0, 0, -1), math.pi)

    print(f"  pose_sonar, checked      {per_call(fresh_pose):7.1f}")
    slid = iter(np.linspace(-0.05, 0.05, 1_000_000))
    along = per_call(lambda: robot.pose_sonar((next(slid), 0.0, 0.46), (0, 0, -1), math.pi))
    print(f"  pose_sonar, along a line {along:7.1f}  (slid 0.1 um per call from the last)")
    print(
        f"  pose_sonar, unchecked    "
        f"{per_call(lambda: robot.pose_sonar(above, (0, 0, -1), math.pi, check=False)):7.1f}"
    )
    print(
        f"  Clearance.distance       {per_call(lambda: robot.clearance.distance(world.data)):7.1f}"
    )
    print(f"  contact_depth (verify)   {per_call(robot.contact_depth):7.1f}")
    # A D-Scan line over the box: 40 poses planned, taken with the arm's error, verified.
    xs = np.linspace(0.25, -0.25, 40)
    line = np.c_[xs, np.zeros(40), np.full(40, 0.46)]
    err = np.random.default_rng(0).normal(0.0, 0.00127, line.shape)
    batch = per_call(lambda: robot.sonar_poses(line, (0, 0, -1), math.pi, line + err), 200) / 40
    print(f"  sonar_poses, a line of 40 (planned, taken, verified) {batch:7.1f} per pose")
    slugs = (
        list(CATALOG)
        if args.all
        else ["closed-box-11x9x12", "tumbler-16oz-lying", "soda-can-upright"]
    )
    total = procedures.PoseStats()
    on_s = off_s = 0.0
    head = ("object", "checked", "refused", "colliding", "pen mm", "on s", "off s")
    print("\n{:<30} {:>8} {:>8} {:>9} {:>7} {:>6} {:>6}  unchecked: colliding".format(*head))
    for slug in slugs:
        r_on, t_on = tour(slug, True)
        r_off, t_off = tour(slug, False)
        total.add(r_on.poses)
        on_s, off_s = on_s + t_on, off_s + t_off
        p, q = r_on.poses, r_off.poses
        print(
            f"{slug:<30} {p.checked:>8} {p.refused:>8} {p.colliding:>9} "
            f"{1000 * p.max_penetration_m:>7.1f} {t_on:>6.2f} {t_off:>6.2f} "
            f"{q.colliding:>11} ({1000 * q.max_penetration_m:.0f} mm)"
        )
    j = total.to_json()
    print(f"\ntotal: {j}; tours {on_s:.1f} s checked, {off_s:.1f} s unchecked")


if __name__ == "__main__":
    main()
