"""Overhead vision's shortcuts give exactly what they stand for: the image operations
equal scipy's, a room image that casts only the rays near the object and the robot
equals one that casts every ray, and the close-up window's background equals a fresh
cast against the scenery alone. Exactly, not approximately: the sightings feed every
feature and grasp, and the project's results are reproduced to the last bit."""

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy import ndimage

from hero_sim.senses import camera, silhouette, vision
from hero_sim.world.catalog import get_object
from hero_sim.world.scene import World

masks = arrays(bool, st.tuples(st.integers(1, 24), st.integers(1, 24)))


@settings(max_examples=200, deadline=None)
@given(masks)
def test_fill_holes_is_scipys(mask):
    assert np.array_equal(silhouette.fill_holes(mask), ndimage.binary_fill_holes(mask))


@settings(max_examples=200, deadline=None)
@given(masks)
def test_square_and_cross_are_scipys_erosion_and_dilation(mask):
    square = np.ones((3, 3), bool)
    cross = ndimage.generate_binary_structure(2, 1)
    assert np.array_equal(
        silhouette.square_filter(mask, np.logical_and), ndimage.binary_erosion(mask, square)
    )
    assert np.array_equal(
        silhouette.square_filter(mask, np.logical_or), ndimage.binary_dilation(mask, square)
    )
    assert np.array_equal(silhouette.erode_cross(mask), ndimage.binary_erosion(mask, cross))


@settings(max_examples=50, deadline=None)
@given(arrays(np.uint8, st.tuples(st.integers(1, 9), st.integers(1, 9))), st.integers(1, 5))
def test_blocks_are_kron(a, s):
    assert np.array_equal(silhouette.blocks(a, s), np.kron(a, np.ones((s, s), a.dtype)))


@pytest.fixture(scope="module")
def world():
    return World(get_object("magazine-box-lying-side"))


def _full_room(world, pitch):
    """The room image's ranges with every ray cast against everything the camera sees."""
    _, _, rays = camera.camera_view((0.0, 0.0), camera.ROOM_HALF, pitch)
    return camera.ray_ranges(world.model, world.data, rays, camera.CAMERA_GROUPS)[0]


@pytest.mark.physics
@pytest.mark.parametrize("pitch", [camera.ROOM_PIXEL, camera.ROOM_PIXEL_SMALL])
def test_room_image_casting_only_near_rays_is_the_full_cast(world, pitch):
    """Random placements of the object and the robot (yaws nobody tuned for): the rays
    spared by the bounding-sphere test see exactly the empty room's range."""
    rng = np.random.default_rng(2026)
    m, d = world.model, world.data
    key, grid, rays = camera.camera_view((0.0, 0.0), camera.ROOM_HALF, pitch)
    scenery, _ = camera.scenery_ranges(m, d, rays, key)
    spared = 0
    for _ in range(6):
        x, y = rng.uniform(-0.6, 0.6, 2)
        world.place_object(float(x), float(y), float(rng.uniform(0, 360)))
        bx, by = rng.uniform(-1.5, 1.5, 2)
        world.robot.set_base_pose(float(bx), float(by), float(rng.uniform(-np.pi, np.pi)))
        mujoco.mj_kinematics(m, d)
        near = camera.rays_near_movers(camera.movers_of(m), d, rays, grid, pitch)
        assert near is not None and 0 < len(near) < len(rays.vec)
        spared += len(rays.vec) - len(near)
        fast = camera.camera_ranges(m, d, rays, scenery, grid, pitch)
        assert np.array_equal(fast, _full_room(world, pitch))
    assert spared > 0
    world.place_object()


@pytest.mark.physics
def test_window_background_is_a_fresh_scenery_cast(world):
    """The close-up window re-casts only the rays that met the object or the robot; the
    background it builds equals casting every window ray against the scenery."""
    m, d = world.model, world.data
    world.place_object(0.05, -0.03, 37.0)
    mujoco.mj_kinematics(m, d)
    origin = np.array([0.05, -0.03, camera.CEILING_Z])
    _, _, _, floor = camera.floor_grid((0.05, -0.03), 0.2, camera.MID_PIXEL)
    rays = camera.camera_rays(origin, floor)
    dist, geomid = camera.ray_ranges(m, d, rays, camera.CAMERA_GROUPS)
    mover = np.flatnonzero(~camera.movers_of(m).scenery[geomid])
    assert len(mover) > 0
    scenery = dist.copy()
    scenery[mover] = camera.ray_ranges(m, d, rays, camera.SCENERY_GROUPS, mover)[0]
    assert np.array_equal(scenery, camera.ray_ranges(m, d, rays, camera.SCENERY_GROUPS)[0])
    world.place_object()


def test_near_face_memo_answers_like_the_support_function():
    """The memo keys by the angle's value: numpy angles and angles past 360 give the
    interpolated support, and a sighting pickled without the memo still answers."""
    import pickle

    s = vision.Sighting(
        center=(0.0, 0.0),
        axis_deg=0.0,
        robot_pose=(0.0, 0.0, 0.0),
        support_deg=np.arange(0.0, 360.0, 90.0),
        support_m=np.array([0.1, 0.2, 0.3, 0.4]),
    )
    assert s.near_face(np.float64(45.0)) == pytest.approx(0.15)
    assert s.near_face(np.array(90.0)) == s.near_face(450.0) == pytest.approx(0.2)
    old = pickle.loads(pickle.dumps(s))
    del old.__dict__["_faces"]  # as a sighting pickled before the memo existed
    assert old.near_face(315.0) == pytest.approx(0.25)
