"""The wrist sonar's height profile as a grasp plan reads it: where the top's front edge
is when the returns carry the sonar's range error."""

from __future__ import annotations

import numpy as np
import pytest

from hero_sim.grasping.scans import PROFILE_STEP, Profile

NEAR = 0.09  # m: the near face, from the object's centre
TOP = 0.1016  # m: a flat top 4 in up
FOOT = 0.016  # m: the beam's footprint radius at the top's range


def flat_top(noise_mm: np.ndarray, sigma: float) -> Profile:
    """Returns from a flat top up to the ping one footprint beyond the near face, then
    the floor, each return off by ``noise_mm``."""
    s = np.arange(0.0, NEAR + 0.05, PROFILE_STEP)
    on = s <= NEAR + FOOT
    z = np.where(on, TOP + noise_mm / 1000.0, 0.0)
    foot = np.where(on, FOOT, 0.0)
    return Profile(s=s, z=z, footprint=foot, range_sigma=np.where(on, sigma, 0.0))


def test_a_high_return_does_not_move_the_edge_inside_the_object():
    """The band's innermost return reads 5 mm high, the others 1-2 mm low (all within
    3 sigmas of a 1.8 mm range error of one another): the edge is still the outermost
    return's, brought back by its footprint, not a return 3 cm inside the face."""
    s = np.arange(0.0, NEAR + 0.05, PROFILE_STEP)
    outer = float(s[s <= NEAR + FOOT].max())
    rng = np.random.default_rng(7)
    noise = -rng.uniform(1.0, 2.0, len(s))
    noise[np.flatnonzero(s >= NEAR - 0.025)[0]] = 5.0  # the band's innermost return
    profile = flat_top(noise, sigma=0.0018)
    window = 0.025
    height, edge = profile.front_edge(NEAR, window)
    assert height == pytest.approx(TOP + 0.005)
    assert edge == pytest.approx(outer - FOOT)
    assert abs(edge - NEAR) < PROFILE_STEP
    # Without the range error's margin the same returns put the edge far inside: only
    # the high return is within EDGE_TOLERANCE of the highest.
    _, naive = Profile(profile.s, profile.z, profile.footprint).front_edge(NEAR, window)
    assert naive < edge - 0.02


def test_exact_returns_keep_the_tight_margin():
    """The ideal beam (no range error): a step down of 5 mm at the front is not the
    top, and the edge is where the top's own returns end."""
    s = np.arange(0.0, NEAR + 0.05, PROFILE_STEP)
    z = np.where(s <= NEAR + FOOT, TOP, 0.0)
    lip = (s > NEAR - 0.01) & (s <= NEAR + FOOT)
    z[lip] = TOP - 0.005  # a lower lip at the front
    foot = np.where(s <= NEAR + FOOT, FOOT, 0.0)
    _, edge = Profile(s=s, z=z, footprint=foot).front_edge(NEAR, 0.025)
    inner = float(s[(s <= NEAR + FOOT) & ~lip].max())
    assert edge == pytest.approx(inner - FOOT)
