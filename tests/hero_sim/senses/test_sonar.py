"""The beam model on a throwaway scene: what it sees, its gates, its noise."""

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from hero_sim.senses import sonar
from hero_sim.units import in_to_m, m_to_in
from tests.hero_sim.senses import toy_scene

pytestmark = pytest.mark.physics  # MuJoCo simulations


@pytest.fixture(scope="module")
def box_world():
    """A 4 x 4 x 4 in box at the origin; the stand-in robot stands at x = -1 m."""
    return toy_scene.box(4, 4, 4)


def quiet(model, data, origin, direction, **kw):
    return sonar.ping(
        model, data, np.asarray(origin, float), np.asarray(direction, float), noise=False, **kw
    )


def test_echo_is_the_nearest_return_and_ignores_the_robot(box_world):
    m, d = box_world.model, box_world.data
    # From behind the robot's box (group 2), through it, onto the object's face at x=-2 in.
    p = quiet(m, d, [-1.5, 0.0, in_to_m(2)], [1, 0, 0])
    assert p.range == pytest.approx(1.5 - in_to_m(2), abs=1e-6)
    assert p.geom == mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "object_visual")
    assert p.directions.shape == (sonar.BEAM.n_rays, 3) and p.echoes.any()


def test_beam_widening_sees_an_edge_within_the_half_angle(box_world):
    m, d = box_world.model, box_world.data
    origin = np.array([-in_to_m(14.0), 0.0, in_to_m(2.0)])
    edge = math.atan2(in_to_m(2.0), in_to_m(12.0))  # the box's side edge from the origin
    half = math.radians(sonar.BEAM.half_angle_deg)

    def aim(angle):
        return [math.cos(angle), math.sin(angle), 0.0]

    assert quiet(m, d, origin, aim(edge + 0.8 * half)).range is not None
    assert quiet(m, d, origin, aim(edge + 1.2 * half)).range is None


def test_incidence_cutoff_hides_the_floor_from_a_level_beam(box_world):
    m, d = box_world.model, box_world.data
    # Looking away from the box, 1 in above the floor: the cone grazes the floor.
    assert quiet(m, d, [0.3, 0.0, in_to_m(1.0)], [1, 0, 0]).range is None
    # Tilted well down, the floor is within the cutoff and echoes.
    p = quiet(m, d, [0.3, 0.0, 0.2], [math.cos(1.0), 0.0, -math.sin(1.0)])
    assert p.range is not None and p.range < 0.2 / math.sin(1.0)


def test_minimum_range_blanks_near_echoes(box_world):
    m, d = box_world.model, box_world.data
    lim = sonar.BEAM.min_range_in
    near = quiet(m, d, [-in_to_m(2 + lim - 1.0), 0, in_to_m(2)], [1, 0, 0])
    far = quiet(m, d, [-in_to_m(2 + lim + 1.0), 0, in_to_m(2)], [1, 0, 0])
    assert near.range is None
    assert m_to_in(far.range) == pytest.approx(lim + 1.0, abs=1e-6)


@pytest.mark.parametrize("engine, expected", [("mujoco", 5), ("embree", 0)])
def test_one_ray_cast_per_ping(box_world, monkeypatch, engine, expected):
    """One mj_multiRay per ping with the MuJoCo engine; none (and no mj_ray) with Embree."""
    calls = {"multi": 0, "single": 0}
    multi, single = mujoco.mj_multiRay, mujoco.mj_ray

    def count_multi(*a):
        calls["multi"] += 1
        return multi(*a)

    def count_single(*a, **k):
        calls["single"] += 1
        return single(*a, **k)

    monkeypatch.setattr(mujoco, "mj_multiRay", count_multi)
    monkeypatch.setattr(mujoco, "mj_ray", count_single)
    rng = np.random.default_rng(0)
    for _ in range(5):
        sonar.ping(
            box_world.model,
            box_world.data,
            np.array([-0.3, 0, 0.05]),
            np.array([1.0, 0, 0]),
            rng,
            engine=engine,
        )
    assert calls == {"multi": expected, "single": 0}


def test_both_ray_engines_give_the_same_pings(box_world):
    m, d = box_world.model, box_world.data
    for origin, axis in (([-0.3, 0.02, 0.05], [1, 0, 0]), ([0.01, 0.0, 0.3], [0, 0.2, -1])):
        a, b = (
            sonar.ping(m, d, origin, axis, np.random.default_rng(3), engine=e)
            for e in ("embree", "mujoco")
        )
        assert a.range == pytest.approx(b.range, abs=1e-9) and a.geom == b.geom
        assert np.array_equal(a.echoes, b.echoes)
        assert np.allclose(a.distances, b.distances, atol=1e-9)


def test_noise_is_drawn_from_the_generator_and_sized_as_documented(box_world):
    m, d = box_world.model, box_world.data
    origin, axis = np.array([-in_to_m(22.0), 0, in_to_m(2)]), np.array([1.0, 0, 0])
    a = [sonar.ping(m, d, origin, axis, np.random.default_rng(7)).range for _ in range(3)]
    assert a[0] == a[1] == a[2]  # same seed, same ping
    rng = np.random.default_rng(1)
    r = np.array([sonar.ping(m, d, origin, axis, rng).range for _ in range(600)], dtype=float)
    r = r[~np.isnan(r)]
    true = in_to_m(20.0)
    sigma = sonar.BEAM.range_noise_frac * true + in_to_m(sonar.BEAM.range_noise_in)
    assert abs(r.mean() - true) < 4 * sigma / math.sqrt(len(r))
    assert r.std() == pytest.approx(sigma, rel=0.2)
    with pytest.raises(ValueError, match="Generator"):
        sonar.ping(m, d, origin, axis)  # noise on without a generator


def test_dropout_and_jitter_come_from_the_one_beam_model(box_world):
    m, d = box_world.model, box_world.data
    deaf = dataclasses.replace(sonar.BEAM, dropout=1.0)
    p = sonar.ping(
        m, d, np.array([-0.3, 0, 0.05]), np.array([1.0, 0, 0]), np.random.default_rng(0), beam=deaf
    )
    assert p.range is None and p.echoes.any()
    # Beam-edge jitter changes the cone from ping to ping; without noise it never does.
    rng = np.random.default_rng(0)
    cones = {
        round(
            float(sonar.ping(m, d, np.zeros(3) + [0, 0, 0.5], [0, 0, -1.0], rng).directions[-1, 0]),
            9,
        )
        for _ in range(4)
    }
    assert len(cones) == 4
    quiet_cones = {float(quiet(m, d, [0, 0, 0.5], [0, 0, -1]).directions[-1, 0]) for _ in range(3)}
    assert len(quiet_cones) == 1


@pytest.mark.parametrize("engine", ["embree", "mujoco"])
def test_ping_many_casts_what_single_pings_cast(box_world, engine):
    m, d = box_world.model, box_world.data
    xs = np.linspace(-0.12, 0.12, 9)
    origins = np.c_[xs, np.full(9, 0.01), np.full(9, 0.3)]
    down, side = np.array([0.0, 0.0, -1.0]), np.array([1.0, 0.0, 0.0])
    many = sonar.ping_many(m, d, origins, down, noise=False, sides=side, engine=engine)
    for o, p in zip(origins, many):
        q = quiet(m, d, o, down, side=side, engine=engine)
        assert p.range == q.range and p.geom == q.geom
        assert np.array_equal(p.echoes, q.echoes)
        assert np.allclose(p.directions, q.directions, atol=1e-15)
        assert np.allclose(p.distances, q.distances, atol=1e-12)
    # With noise: the same generator state gives the same pings.
    a, b = (
        [p.range for p in sonar.ping_many(m, d, origins, down, np.random.default_rng(5))]
        for _ in range(2)
    )
    assert a == b and any(r is not None for r in a)


def test_beam_frames_are_beam_frame_bit_for_bit():
    rng = np.random.default_rng(0)
    axes = rng.normal(size=(500, 3))
    axes[:20, :2] = 0.0  # vertical beams
    axes[20:40, :2] *= 1e-10
    for sides in (None, rng.normal(size=(500, 3))):
        frames = sonar.beam_frames(axes, sides)
        one = [sonar.beam_frame(axes[i], None if sides is None else sides[i]) for i in range(500)]
        assert np.array_equal(frames, np.stack(one))


def test_rotating_a_line_of_cones_is_einsum_bit_for_bit():
    """ping_many's rotation of each ping's cone into its frame adds the three terms in
    numpy einsum's order: the same directions, so the same rays, as before it."""
    rng = np.random.default_rng(1)
    for k in (1, 10, 57):
        frames = rng.normal(size=(k, 3, 3))
        for local in (rng.normal(size=(k, 81, 3)), np.broadcast_to(sonar.BEAM.cone(), (k, 81, 3))):
            want = np.einsum("knj,kij->kni", local, frames)
            assert np.array_equal(sonar.rotate_patterns(local, frames), want)
