"""Grasp success against clearance: user cans from 2.6 to 3.6 in across (the gripper
opens 3.5 in), each grasped by Front-Wrap from a random approach in perturbed trials
(the grasp matrix's execution noise: placement, base localisation, arm tracking, the
wrist sonar's noise in the centring scans). Prints, per diameter, the clearance per side,
the share of trials held and the centring error where the fingers closed (mean and worst,
mm; a can the fingertips met has been pushed toward the middle by then).

Then the sonar's own centring error, from the cans with clearance to spare (at least
:data:`UNTOUCHED_MM` per side, where nothing touches the can before the fingers close):
its median and 95th percentile (attempts where the can moved less than :data:`STILL_MM`
before the fingers closed), and per diameter the share of those errors below the
clearance -- the share of trials whose fingertips pass the can untouched. A trial whose
fingertip meets the can may still be held when the can slides aside less than the 10 mm
that counts as ``pushed``.

Usage: ``python tools/grasp_clearance.py [--trials N] [--seed S] [--diameters a,b,...]
[--mass KG]`` (``--mass``: every can weighs that much, e.g. 0.37 for a full soda can;
default the aluminium can's own thin-wall mass)
"""

from __future__ import annotations

import argparse

import numpy as np

from hero_sim.errors import ScenarioError
from hero_sim.grasping.noise import GraspNoise
from hero_sim.grasping.referee import Referee
from hero_sim.grasping.table5 import APPROACHES
from hero_sim.robot.kinematics import GRIPPER_OPEN
from hero_sim.world.catalog import object_from_table

DIAMETERS_IN = (2.6, 2.8, 3.0, 3.2, 3.3, 3.4, 3.42, 3.43, 3.45, 3.48, 3.5, 3.6)
UNTOUCHED_MM = 5.0  # clearance per side (mm) from which the centring error is the sonar's
STILL_MM = 0.5  # a can that moved less than this before the fingers closed was not pushed


def can(diameter_in: float, mass_kg: float | None = None):
    """A user can (aluminium, default wall) of that diameter, 4.8 in tall; its default
    mass unless ``mass_kg`` is given."""
    table: dict = {"name": f"can-{diameter_in:.2f}in", "shape": "can", "diameter": diameter_in}
    table["height"] = 4.8
    if mass_kg is not None:
        table["mass"] = mass_kg
    return object_from_table(table, "grasp_clearance.py", "objects[0]")


def trials_of(diameter_in: float, trials: int, seed: int, mass_kg: float | None = None):
    """``(held, centre errors mm where the fingers closed, causes, centre errors of the
    attempts nothing pushed)`` over ``trials`` perturbed Front-Wrap attempts."""
    spec = can(diameter_in, mass_kg)
    referee = Referee(user_objects=[spec])
    noise = GraspNoise(placement_yaw="random")
    rng = np.random.default_rng([seed, int(round(diameter_in * 1000))])
    held, errors, causes, clean = 0, [], {}, []
    for _ in range(trials):
        theta = float(rng.choice(APPROACHES))
        out = referee.attempt(spec, "Front-Wrap", theta, noise=noise, rng=rng)
        held += out.success
        if out.cause is not None:
            causes[out.cause] = causes.get(out.cause, 0) + 1
        if out.centre_error_mm is not None:  # the fingers closed
            errors.append(out.centre_error_mm)
            if out.pushed_mm < STILL_MM:
                clean.append(out.centre_error_mm)
    return held, errors, causes, clean


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--diameters", type=str, default=None, help="comma-separated, inches")
    ap.add_argument("--mass", type=float, default=None, help="every can's mass (kg)")
    args = ap.parse_args(argv)
    if args.trials < 1:
        ap.error("--trials must be at least 1")
    if args.mass is not None and not args.mass > 0:
        ap.error("--mass must be a mass in kg above 0, e.g. 0.37")
    diameters = DIAMETERS_IN
    if args.diameters:
        try:
            diameters = tuple(float(v) for v in args.diameters.split(","))
        except ValueError:
            ap.error("--diameters takes numbers in inches, e.g. 2.6,3.0,3.4")
    try:  # every can must be a plausible object (a clear line, not a traceback)
        for dia in diameters:
            can(dia, args.mass)
    except ScenarioError as e:
        ap.error(str(e))
    opening_in = 2 * GRIPPER_OPEN / 0.0254
    print(f"Front-Wrap, {args.trials} perturbed trials per can, opening {opening_in:.3f} in")
    head = f"{'diameter in':>11s} {'clearance/side mm':>17s} {'held':>6s} {'centre err mm':>14s}"
    print(f"{head}  causes")
    sonar: list[float] = []
    clearances = []
    for dia in diameters:
        held, errors, causes, clean = trials_of(dia, args.trials, args.seed, args.mass)
        clearance = (2 * GRIPPER_OPEN - dia * 0.0254) / 2 * 1000
        clearances.append((dia, clearance))
        if clearance >= UNTOUCHED_MM:
            sonar.extend(clean)
        err = f"{np.mean(errors):.2f} / {np.max(errors):.2f}" if errors else "-"
        why = ", ".join(f"{k} {v}" for k, v in sorted(causes.items()))
        print(f"{dia:11.2f} {clearance:17.2f} {held / args.trials:6.2f} {err:>14s}  {why}")
    if not sonar:
        print(f"(no can with {UNTOUCHED_MM:g} mm of clearance per side: no centring figures)")
        return
    e = np.asarray(sonar)
    print(
        f"the sonar's centring error ({len(e)} attempts on cans with at least "
        f"{UNTOUCHED_MM:g} mm per side, none moved {STILL_MM:g} mm): median {np.median(e):.2f} mm, "
        f"95th percentile {np.percentile(e, 95):.2f} mm, worst {e.max():.2f} mm"
    )
    print("share of those errors below the clearance (fingertips pass untouched):")
    for dia, clearance in clearances:
        print(f"{dia:11.2f} {clearance:17.2f} {float(np.mean(e < clearance)):6.2f}")


if __name__ == "__main__":
    main()
