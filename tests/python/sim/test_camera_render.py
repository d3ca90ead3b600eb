"""Pinhole projection by hand, labels checked against an independent ray cast, occlusion, determinism."""

from __future__ import annotations

import numpy as np
import pytest
from hybridtrav.semantics import ontology
from hybridtrav.sim import (
    Appearance,
    PinholeCamera,
    Primitives,
    World,
    flat_terrain,
    generate_world,
    mount,
    render,
)
from hybridtrav.sim.drive import drive_poses
from hybridtrav.sim.geometry import transform
from hybridtrav.sim.objects import BOX
from sim_reference import ground_class_vote, march

SKY = ontology.by_name("sky").raw_id


def test_known_point_projects_to_the_pixel_computed_by_hand():
    cam = PinholeCamera.rellis()
    uv, z = cam.project(np.array([[1.0, 0.5, 10.0]]))
    # u = fx X / Z + cx = 2813.643275 * 0.1 + 969.285772; v = 2808.326079 * 0.05 + 624.049972
    assert uv[0, 0] == pytest.approx(1250.6500995, abs=1e-6)
    assert uv[0, 1] == pytest.approx(764.46627595, abs=1e-6)
    assert z[0] == 10.0


def test_scaled_intrinsics_keep_pixel_centres():
    cam = PinholeCamera.rellis(640, 400)
    assert cam.fx == pytest.approx(2813.643275 / 3) and cam.fy == pytest.approx(2808.326079 / 3)
    assert cam.cx == pytest.approx((969.285772 + 0.5) / 3 - 0.5)
    assert cam.cy == pytest.approx((624.049972 + 0.5) / 3 - 0.5)
    with pytest.raises(ValueError, match="size"):
        cam.scaled(0, 10)


def test_pixel_rays_project_back_to_their_pixels():
    cam = PinholeCamera.rellis(64, 40)
    rays = cam.pixel_rays()
    uv, _ = cam.project(rays * 7.0)
    u, v = np.meshgrid(np.arange(64), np.arange(40))
    np.testing.assert_allclose(uv, np.stack([u.ravel(), v.ravel()], 1), atol=1e-9)


def _level_camera_pose(height: float) -> np.ndarray:
    """Camera at (0, 0, height) looking along world +x, image right = -y, image down = -z."""
    rot = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
    return transform(rot, (0.0, 0.0, height))


def test_occlusion_depth_and_sky_on_a_box_in_front_of_a_plane():
    vehicle = ontology.by_name("vehicle").raw_id
    box = (BOX, vehicle, (8.0, 0.0, 1.0), (0.5, 1.0, 1.0), 0.0)  # near face at x = 7.5
    world = World(flat_terrain(400.0, 0.25, height=0.0), Primitives.from_rows([box]))
    cam = PinholeCamera.rellis(96, 60)
    rng = np.random.default_rng(0)
    view = render(world, cam, _level_camera_pose(1.0), Appearance(rng), rng)
    # The box's face spans y in [-1, 1], z in [0, 2]: project its centre (7.5, 0, 1) = camera (0, 0, 7.5).
    u, v = round(cam.cx), round(cam.cy)
    assert view.label[v, u] == vehicle
    ray = cam.pixel_rays()[v * 96 + u]
    assert view.depth[v, u] == pytest.approx(
        7.5 / ray[2], abs=1e-5
    )  # distance along the ray to x = 7.5
    assert view.label[0, 0] == SKY and view.label[-1, 0] == ontology.by_name("grass").raw_id
    # Pixels of the box region (face projected by hand) are all vehicle.
    half_w = cam.fx * 1.0 / 7.5
    assert (view.label[v, int(u - 0.8 * half_w) : int(u + 0.8 * half_w)] == vehicle).all()
    assert view.rgb.shape == (60, 96, 3) and view.rgb.dtype == np.uint8


@pytest.fixture(scope="module")
def small_scene():
    world = generate_world(2, size=60.0)
    pose = drive_poses(world, 31)[30] @ mount.t_body_camera()
    cam = PinholeCamera.rellis(160, 100)
    rng = np.random.default_rng(0)
    return world, pose, cam, render(world, cam, pose, Appearance(rng), rng)


def test_label_pixels_match_an_independent_ray_cast(small_scene):
    world, pose, cam, view = small_scene
    rng = np.random.default_rng(1)
    picks = rng.choice(cam.width * cam.height, 200, replace=False)
    agree = 0
    for k in picks:
        v, u = divmod(int(k), cam.width)
        d_cam = np.array([(u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0])
        d = pose[:3, :3] @ (d_cam / np.linalg.norm(d_cam))
        t, kind, index = march(world, pose[:3, 3], d, 80.0, step=0.005)
        if kind is None:
            expected = SKY if d[2] >= 0 else ontology.by_name("void").raw_id
        elif kind == "prim":
            expected = int(world.primitives.class_id[index])
        else:
            p = pose[:3, 3] + t * d
            expected = ground_class_vote(world.terrain, p[0], p[1])
        agree += int(view.label[v, u]) == expected
    assert agree >= 0.98 * len(
        picks
    )  # misses allowed only where the reference steps over a class edge


def test_render_is_deterministic_and_shows_several_classes(small_scene):
    world, pose, cam, view = small_scene
    rng = np.random.default_rng(0)
    again = render(world, cam, pose, Appearance(rng), rng)
    np.testing.assert_array_equal(view.rgb, again.rgb)
    np.testing.assert_array_equal(view.label, again.label)
    assert len(np.unique(view.label)) >= 4
    # Distinct classes look different: mean colours of the two commonest classes differ clearly.
    ids, counts = np.unique(view.label, return_counts=True)
    a, b = ids[np.argsort(counts)[-2:]]
    diff = view.rgb[view.label == a].mean(0) - view.rgb[view.label == b].mean(0)
    assert np.abs(diff).max() > 20
