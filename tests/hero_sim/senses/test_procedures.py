"""Table 4's procedures on the real scene: feature set, the issue's acceptance, noise."""

import functools
import math

import numpy as np
import pytest

from cslearn.errors import UnknownNameError
from cslearn.features import Kind
from hero_sim.senses import procedures as P
from hero_sim.senses import vision
from hero_sim.units import INCH
from tests.hero_sim.senses import toy_scene

pytestmark = pytest.mark.physics  # MuJoCo simulations


@functools.cache
def scene(slug):
    """(world, sighting, object spec) of a catalog object at rest at the origin."""
    from hero_sim.world.catalog import get_object
    from hero_sim.world.scene import World

    obj = get_object(slug)
    world = World(obj)
    return world, vision.observe(world, keep_images=False), obj


def measure(slug, procedure, d, theta, **kw):
    world, sighting, _ = scene(slug)
    kw.setdefault("noise", False)
    return P.run_procedure(world, procedure, d, theta, sighting=sighting, **kw).values


def value(slug, feature, d, theta, **kw):
    proc = next(p for p in P.PROCEDURES.values() if feature in p.features)
    return measure(slug, proc.name, d, theta, **kw)[P.feature_name(feature, d, theta)]


def true_extents(slug, theta):
    """(width, depth, height) in inches of the placed mesh as seen from object-frame theta."""
    from hero_sim.world.objects import placed_bounds

    _, sighting, obj = scene(slug)
    lo, hi = placed_bounds(obj)
    ex, ey, ez = (hi - lo) / INCH
    along_x = round(sighting.axis_deg) % 180 == 0  # the catalog lays major axes on world x
    looking_along_x = (theta % 180 == 0) == along_x
    return (ey, ex, ez) if looking_along_x else (ex, ey, ez)


# ----------------------------------------------------------------------- feature set


def test_position_features_are_the_72_of_section_3_1():
    feats = P.position_features()
    assert len(feats) == 72 and len({f.name for f in feats}) == 72
    by = {f.name: f for f in feats}
    top = by["Top-Hole?@6in,90deg"]
    assert (top.kind, top.cost, top.group) == (Kind.BOOLEAN, 84.0, "D-Scan-0.3@6in,90deg")
    w = by["Width-Degree-1@24in,180deg"]
    assert (w.kind, w.cost, w.error, w.group) == (Kind.NUMERIC, 100.0, 3.0, "H-Sweep-1@24in,180deg")
    assert by["Height-Degree-5@16in,0deg"].error == 5.0
    assert by["Depth@6in,270deg"].error == 0.5 and by["Depth@6in,270deg"].high > 12
    groups = {}
    for f in feats:
        groups.setdefault(f.group, []).append(f)
    assert len(groups) == 12 * 4 + 4 * 3
    assert sorted(g.name.split("@")[0] for g in groups["D-Scan-0.3@6in,0deg"]) == [
        "Depth",
        "Height",
        "Top-Hole?",
    ]
    # Sensing the whole object once costs Table 4's 4192 s.
    assert sum(g[0].cost for g in groups.values()) == 4192.0
    assert not any(
        f.name.startswith(("Width@", "Front-Hole?")) and "@16in" in f.name for f in feats
    )


def test_names_outside_table_4_are_clear_errors():
    assert P.parse_feature("Width-Degree-1@24in,180deg")[1:] == (
        P.PROCEDURES["H-Sweep-1"],
        24.0,
        180.0,
    )
    with pytest.raises(UnknownNameError, match="Width-Degree-1"):
        P.parse_feature("Widht@6in,0deg")
    with pytest.raises(UnknownNameError, match="6in"):
        P.parse_feature("Top-Hole?@16in,0deg")  # D-Scan runs at 6 in only
    world, sighting, _ = scene("soda-can-upright")
    with pytest.raises(UnknownNameError, match="H-Scan-0.3"):
        P.run_procedure(world, "H-Scan-9", 6, 0, sighting=sighting, noise=False)


def test_procedures_need_no_catalog():
    """A box the catalog never heard of, in a bare scene, is measured from pings alone."""
    w = toy_scene.box(4, 6, 3)
    s = vision.observe(w)
    h = P.run_procedure(w, "H-Scan-0.3", 6, 0, sighting=s, noise=False).values
    d = P.run_procedure(w, "D-Scan-0.3", 6, 0, sighting=s, noise=False).values
    assert h["Width@6in,0deg"] == pytest.approx(4.0, abs=0.5)  # vision's axis is the 6 in side
    assert d["Depth@6in,0deg"] == pytest.approx(6.0, abs=0.5)
    assert d["Height@6in,0deg"] == pytest.approx(3.0, abs=0.5)


# ----------------------------------------------------------------------- acceptance

CANS = ["soda-can-upright", "soda-can-lying", "tennis-can-upright", "tennis-can-lying"]
TUMBLERS = [
    "tumbler-16oz-upright",
    "tumbler-16oz-lying",
    "tumbler-20oz-upright",
    "tumbler-20oz-lying",
    "tumbler-32oz-upright",
    "tumbler-32oz-lying",
    "tumbler-20oz-upside-down",
]
BOXES = [
    "closed-box-11x9x12",
    "closed-box-2x2x2",
    "closed-box-10x10x10",
    "open-box-upright-side",
    "open-box-lying-up",
    "open-box-lying-side",
    "magazine-box-upright-side",
    "magazine-box-upright-up",
]


@pytest.mark.parametrize("slug", CANS + TUMBLERS + BOXES)
def test_scans_measure_true_extents_within_half_an_inch(slug):
    for theta in (0, 90):
        width, depth, height = true_extents(slug, theta)
        h = measure(slug, "H-Scan-0.3", 6, theta)
        d = measure(slug, "D-Scan-0.3", 6, theta)
        at = f"@6in,{theta}deg"
        assert h["Width" + at] == pytest.approx(width, abs=0.5), "Width" + at
        assert d["Height" + at] == pytest.approx(height, abs=0.5), "Height" + at
        if slug != "tumbler-20oz-upside-down":
            # Upside down, the tumbler's flanks widen toward the floor at 85 deg to the
            # vertical: a downward beam meets them past the incidence cutoff and sees
            # only the 2.5 in base (README, "what the sonar cannot see").
            assert d["Depth" + at] == pytest.approx(depth, abs=0.5), "Depth" + at


TOP_HOLE = {
    True: [
        "coffee-cup-8oz",
        "tumbler-16oz-upright",
        "tumbler-20oz-upright",
        "tumbler-32oz-upright",
        "open-box-lying-up",
        "magazine-box-upright-up",
    ],
    False: [
        "soda-can-upright",
        "soda-can-lying",
        "tennis-can-upright",
        "tennis-can-lying",
        "soda-bottle-upright",
        "soda-bottle-lying",
        "closed-box-11x9x12",
        "closed-box-2x2x2",
        "closed-box-10x10x10",
        "tumbler-20oz-upside-down",
    ],
}


@pytest.mark.parametrize("slug,expected", [(s, v) for v, ss in TOP_HOLE.items() for s in ss])
def test_top_hole(slug, expected):
    assert [value(slug, "Top-Hole?", 6, t) for t in (0, 90)] == [expected, expected]


@pytest.mark.parametrize(
    "slug",
    [
        "open-box-upright-side",
        "open-box-upright-side-180",
        "open-box-lying-side",
        "open-box-lying-side-180",
        "magazine-box-upright-side",
    ],
)
def test_front_hole_when_the_opening_faces_the_sensor(slug):
    _, sighting, obj = scene(slug)
    facing = round(obj.facing - sighting.axis_deg) % 360  # the opening, in the object frame
    assert value(slug, "Front-Hole?", 6, facing) is True
    assert value(slug, "Front-Hole?", 6, (facing + 180) % 360) is False


def geometric_angular_width(slug, d_in, theta):
    """Angle (deg) the object's footprint subtends from sensing position (d, theta)."""
    _, _, obj = scene(slug)
    half_w = true_extents(slug, theta)[0] / 2 * INCH
    if obj.shape in ("can", "cup") and obj.placement == "upright":
        return 2 * math.degrees(math.asin(half_w / (half_w + d_in * INCH)))  # tangents
    return 2 * math.degrees(math.atan2(half_w, d_in * INCH))  # the near corners


@pytest.mark.parametrize(
    "slug", CANS + ["closed-box-11x9x12", "closed-box-2x2x2", "open-box-lying-up"]
)
def test_width_degree_at_16in_is_geometric_width_plus_the_beam(slug):
    for theta in (0, 90):
        measured = value(slug, "Width-Degree-1", 16, theta)
        expected = geometric_angular_width(slug, 16, theta) + P.SWEEP_WIDENING_DEG
        assert measured == pytest.approx(expected, abs=2.0), f"{slug} at 16in,{theta}deg"


# ----------------------------------------------------------------------- noise

NOISE_CASES = [
    ("soda-can-upright", 6, 0, list(P.PROCEDURES)),
    ("closed-box-11x9x12", 16, 90, ["H-Sweep-1", "H-Sweep-5", "V-Sweep-1", "V-Sweep-5"]),
    ("tumbler-16oz-upright", 6, 90, ["H-Scan-0.3", "D-Scan-0.3", "S-Sweep-1"]),
    ("open-box-upright-side", 6, 0, ["H-Scan-0.3", "D-Scan-0.3"]),
    ("coffee-cup-8oz", 24, 0, ["H-Sweep-1", "H-Sweep-5", "V-Sweep-1", "V-Sweep-5"]),
]


def test_noisy_measurements_stay_within_table_4_errors():
    """At least 95 % of repeated noisy measurements lie within the expected error of the
    noise-free value, for each kind of procedure (1 deg sweeps, 5 deg sweeps, scans);
    boolean features agree with the noise-free value as often."""
    rng = np.random.default_rng(2026)
    ok = {"1deg": [], "5deg": [], "scan": [], "bool": []}
    differs = []
    for slug, d, t, procs in NOISE_CASES:
        for name in procs:
            clean = measure(slug, name, d, t)
            for _ in range(25):
                noisy = measure(slug, name, d, t, rng=rng, noise=True)
                err = P.PROCEDURES[name].error
                for k, v in clean.items():
                    if isinstance(v, bool):
                        ok["bool"].append(noisy[k] == v)
                    else:
                        kind = (
                            "scan" if "Scan" in name else ("5deg" if name.endswith("5") else "1deg")
                        )
                        ok[kind].append(abs(noisy[k] - v) <= err + 1e-9)
                        differs.append(noisy[k] != v)
    rates = {k: float(np.mean(v)) for k, v in ok.items()}
    assert all(r >= 0.95 for r in rates.values()), rates
    # ... and the noise is real: most noisy values differ from the noise-free one.
    assert np.mean(differs) > 0.5


def test_same_seed_same_values_and_pings_come_from_the_arm():
    world, sighting, _ = scene("tumbler-16oz-upright")
    a = P.run_procedure(world, "D-Scan-0.3", 6, 90, sighting=sighting, rng=np.random.default_rng(5))
    b = P.run_procedure(world, "D-Scan-0.3@6in,90deg", sighting, rng=np.random.default_rng(5))
    assert a.values == b.values and len(a.pings) == len(b.pings)
    clean = P.run_procedure(world, "H-Sweep-1", 16, 0, sighting=sighting, noise=False)
    origins = np.array([p.origin for p in clean.pings])
    assert np.allclose(origins, clean.commanded, atol=1e-3)  # the arm reached every pose
    # The sweep stands 16 in beyond the near face, on the 0 deg ray, 1 in up.
    reach = np.linalg.norm(origins[0, :2] - sighting.center) - sighting.near_face(0)
    assert reach / INCH == pytest.approx(16.0, abs=0.05)
    assert origins[0, 2] / INCH == pytest.approx(P.SWEEP_HEIGHT_IN, abs=0.05)


def test_a_full_tour_measures_72_features_at_the_papers_cost():
    world, sighting, _ = scene("soda-can-upright")
    tour = P.measure_all(world, sighting=sighting, noise=False)
    assert len(tour.values) == 72 and set(tour.values) == {f.name for f in P.position_features()}
    assert tour.sensing_seconds == 4192.0
    assert tour.seconds == pytest.approx(5030, abs=100)


# ----------------------------------------------------------------------- poses, envelope


def test_every_pose_of_every_feature_of_every_object_is_clear():
    """All 27 catalog objects, all 72 features, noise-free: no sonar pose the robot takes
    touches the object or the world (by MuJoCo's own collision pass), and every feature
    but one the sonar cannot hear is measurable at the catalog's sizes."""
    from hero_sim.world.catalog import CATALOG

    total = P.PoseStats()
    unavailable = {}
    for slug in CATALOG:
        world, sighting, _ = scene(slug)
        tour = P.measure_all(world, sighting=sighting, noise=False)
        total.add(tour.poses)
        unavailable[slug] = [k for k, v in tour.values.items() if v is None]
        assert len(tour.values) == 72
    assert total.checked > 50_000
    assert total.colliding == 0 and total.max_penetration_m == 0.0, total
    # One reading hears no echo at all: from 24 in, the lying 16 oz tumbler's round
    # side echoes over 2 deg of the 1 deg sweep only, between two 5 deg steps. What the
    # sonar did not hear is unknown, not an extent of 0.
    unseen = {k: v for k, v in unavailable.items() if v}
    assert unseen == {"tumbler-16oz-lying": ["Height-Degree-5@24in,0deg"]}, unseen


def test_a_pose_the_robot_cannot_take_makes_the_feature_unavailable():
    """With a margin no pose near the floor keeps, the sweep's first pose is refused:
    the feature reads None (cannot be measured here), never a value."""
    world, sighting, _ = scene("soda-can-upright")
    robot = world.robot
    robot.margin = 0.03  # the hand is 7 mm above the floor in an H-Sweep
    try:
        r = P.run_procedure(world, "H-Sweep-1", 6, 0, sighting=sighting, noise=False)
    finally:
        robot.margin = 0.005
    assert r.values == {"Width-Degree-1@6in,0deg": None}
    assert r.poses.refused >= 1 and not r.pings
    clean = P.run_procedure(world, "H-Sweep-1", 6, 0, sighting=sighting, noise=False)
    assert clean.values["Width-Degree-1@6in,0deg"] > 0 and clean.poses.refused == 0


def user_object(table):
    from hero_sim.world.catalog import object_from_table

    return object_from_table(table, "test.toml", "objects[0]")


def test_a_24_in_can_reads_its_height():
    """The survey starts from a first look, not a fixed 24 in: Height 24 +- 0.5 in."""
    from hero_sim.world.scene import World

    obj = user_object({"name": "tall-can", "shape": "can", "diameter": 4, "height": 24})
    world = World(obj)
    sighting = vision.observe(world, keep_images=False)
    for theta in (0, 90):
        r = P.run_procedure(world, "D-Scan-0.3", 6, theta, sighting=sighting, noise=False)
        assert r.values[f"Height@6in,{theta}deg"] == pytest.approx(24.0, abs=0.5)
        assert r.values[f"Depth@6in,{theta}deg"] == pytest.approx(4.0, abs=0.5)
        assert r.poses.colliding == 0
    s = P.run_procedure(world, "S-Sweep-1", 6, 0, sighting=sighting, noise=False)
    assert s.values["Depth-Degree-1@6in,0deg"] > 0
    # The S-Sweep stood above the can's top (24 in), not at 18 in beside it.
    assert max(p.origin[2] for p in s.pings) / INCH >= 24 + P.SCAN_STANDOFF_IN - 0.1


def test_objects_the_arm_cannot_sense_are_refused_naming_the_limit():
    from hero_sim.errors import ScenarioError
    from hero_sim.robot.kinematics import reach
    from hero_sim.world import catalog

    r = reach()
    ceiling = r.ceiling(r.preferred) / INCH
    tallest = ceiling - catalog.MIN_RANGE_IN
    with pytest.raises(ScenarioError, match=rf"objects\[0\].*at most {tallest:.1f} in tall"):
        user_object({"name": "pole", "shape": "can", "diameter": 2, "height": tallest + 0.5})
    user_object({"name": "pole", "shape": "can", "diameter": 2, "height": tallest - 3})
    with pytest.raises(ScenarioError, match="beyond the arm's reach"):
        user_object({"name": "crate", "shape": "box", "size": [30, 30, 20]})
    # The limits are the procedures' own.
    assert catalog.SCAN_STANDOFF_IN == P.SCAN_STANDOFF_IN
    assert catalog.SCAN_MARGIN_IN == P.D_SCAN_MARGIN_IN
    assert P.BEAM.min_range_in == catalog.MIN_RANGE_IN
