"""The 72-feature description does not depend on the object's yaw, up to its symmetry.

The full sweep (27 catalog objects x yaws 37, 90, 200 and a random one) takes minutes:
``python tools/check_yaw_invariance.py`` prints it. Here: one object of each kind of
footprint -- square box, rectangular box, round can, lying can, tapered lying tumbler --
at 37 and 200 deg and the sweep's seeded random yaw; the known sonar exception; and
``placement_yaw`` reaching vision, placement and the referee in a robot run.
"""

import numpy as np
import pytest

from hero_sim.senses import survey
from hero_sim.senses.procedures import POSITIONS
from hero_sim.units import in_to_m

pytestmark = pytest.mark.physics  # MuJoCo simulations

OBJECTS = {
    # slug: what vision must report at every yaw
    "closed-box-10x10x10": dict(round=False, symmetries=[0, 90, 180, 270]),
    "open-box-upright-side": dict(round=False, symmetries=[0, 180]),
    "soda-can-upright": dict(round=True, symmetries=[0, 90, 180, 270]),
    "soda-can-lying": dict(round=False, symmetries=[0, 180]),
    "tumbler-16oz-lying": dict(round=False, symmetries=[0]),
}
#: The full sweep's random yaw (tools/check_yaw_invariance.py --seed 0): 229.31 deg.
RANDOM_YAW = round(float(np.random.default_rng(0).uniform(0.0, 360.0)), 2)


@pytest.fixture(scope="module")
def reference():
    return {}


def _sense(slug, yaw, cache):
    key = (slug, yaw)
    if key not in cache:
        cache[key] = survey.sense(slug, POSITIONS, noise=False, seed=0, yaw_deg=yaw)
    return cache[key]


@pytest.mark.parametrize("yaw", [37.0, 200.0, RANDOM_YAW])
@pytest.mark.parametrize("slug", list(OBJECTS))
def test_description_is_yaw_invariant_up_to_symmetry(slug, yaw, reference):
    ref = _sense(slug, 0.0, reference)
    doc = _sense(slug, yaw, reference)
    want = OBJECTS[slug]
    for d in (ref, doc):
        assert d["vision"]["round"] is want["round"]
        assert d["vision"]["symmetries"] == want["symmetries"]
    rotation = survey.frame_rotation(ref, doc)
    assert rotation is not None, f"the frame did not follow the object: {doc['vision']}"
    assert rotation in doc["vision"]["symmetries"]
    assert len(doc["features"]) == 72
    assert survey.disagreements(ref, doc, rotation) == []


def test_known_sonar_exception_round_cup_at_200(reference):
    """Vision sees the round cup the same at 0 and 200 deg; only its 5 deg sweeps differ.

    The cause is the sonar, not vision: the 5 deg sweeps' edge pings echo or not
    depending on how the cup's mesh facets are turned (the 70 deg incidence cutoff at a
    grazing edge), so Width-Degree-5 reads 15 or 25 (each within 5 deg of the ~20 deg
    truth, 10 deg apart). Any other disagreement fails; none passes.
    """
    ref = _sense("coffee-cup-8oz", 0.0, reference)
    doc = _sense("coffee-cup-8oz", 200.0, reference)
    a, b = ref["vision"], doc["vision"]
    assert a["round"] and b["round"] and a["axis_deg"] == b["axis_deg"] == 0.0
    assert b["center_m"] == pytest.approx(a["center_m"], abs=1e-4)
    assert b["extent_in"] == pytest.approx(a["extent_in"], abs=0.01)
    bad = survey.disagreements(ref, doc, survey.frame_rotation(ref, doc))
    if bad and {b[0].split("@")[0] for b in bad} == {"Width-Degree-5"}:
        pytest.xfail("Width-Degree-5 of the round cup depends on its facets' yaw (sonar)")
    assert bad == []


def test_square_box_at_37_keeps_its_width(reference):
    """The issue's case: at yaw 37 a square box read Width 13.82 (its diagonal)."""
    doc = _sense("closed-box-10x10x10", 37.0, reference)
    assert doc["vision"]["frame_deg"] % 90.0 == pytest.approx(0.0, abs=0.5)
    assert doc["features"]["Width@6in,0deg"] == pytest.approx(10.0, abs=0.5)
    assert doc["features"]["Width-Degree-1@6in,0deg"] == pytest.approx(91.0, abs=3.0)


def test_open_box_at_200_is_its_half_turn(reference):
    """The issue's case: at yaw 200 the opening is at the frame's 180 deg, and vision says
    that the half-turn is a frame it cannot tell apart (the silhouette is symmetric)."""
    ref = _sense("open-box-upright-side", 0.0, reference)
    doc = _sense("open-box-upright-side", 200.0, reference)
    assert survey.frame_rotation(ref, doc) == 180 and 180 in doc["vision"]["symmetries"]
    assert ref["features"]["Front-Hole?@6in,0deg"] is True
    assert doc["features"]["Front-Hole?@6in,180deg"] is True
    assert doc["features"]["Front-Hole?@6in,0deg"] is False


def test_rotated_names():
    assert survey.rotated("Width@6in,90deg", 180) == "Width@6in,270deg"
    assert survey.rotated("Top-Hole?@24in,270deg", 90) == "Top-Hole?@24in,0deg"


def test_placement_yaw_reaches_vision_placement_and_the_referee():
    from hero_sim.task.environment import RobotEnvironment
    from hero_sim.world.catalog import get_object

    slug = "closed-box-10x10x10"
    env = RobotEnvironment({slug: get_object(slug)}, False, "ignore", placement_yaw=37.0)
    s = env.sighting(slug)
    assert env.world(slug).rest_pose == (0.0, 0.0, 37.0)
    assert env.referee().placement == (0.0, 0.0, 37.0)
    assert env.sighting(slug) is s  # seen once; the environment hands it to the referee
    assert (s.axis_deg - 37.0) % 90.0 == pytest.approx(0.0, abs=0.5)
    assert s.near_face(0) == pytest.approx(in_to_m(5.0), abs=in_to_m(0.06))
    values, _ = env.sense(slug, "H-Scan-0.3@6in,0deg", np.random.default_rng(0))
    assert values["Width@6in,0deg"] == pytest.approx(10.0, abs=0.5)
