"""Tests for camtheory.images: rendering through camera models, corners, DLT, homographies, ellipses.

Oracles are independent of the code under test wherever possible: the true
camera that rendered an image, Camera.project for where points must land,
OpenCV's findHomography, the shoelace area of projected outlines, the
inscribed-angle theorem for Chasles' cross ratio, and the exact image conic
``H^-T C H^-1`` of a circle.

Noise level of the image-based tests (stated once): Gaussian optical blur
sigma = 0.7 px and additive Gaussian noise sigma = 0.02 on grey levels in
[0, 1] (the checkerboard's black-white contrast is 0.84, so noise is 2.4 % of
it); fixed seeds.
"""

import subprocess
import sys

import cv2
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from camtheory import images as im
from camtheory.affine import AffineCamera
from camtheory.camera import Camera, project_homogeneous
from camtheory.invariants import (
    apply_homography,
    conic_cross_ratio,
    conic_from_ellipse,
    cross_ratio,
    ellipse_points,
    transform_conic,
)
from camtheory.rotations import rotation_y

BLUR, NOISE = 0.7, 0.02


def shoelace(p):
    x, y = p[:, 0], p[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def random_camera(rng, distance=8.0):
    R = Rotation.random(random_state=rng).as_matrix()
    return Camera(1.0, 650.0 + 50 * rng.random(), 600.0 + 50 * rng.random(), 280.0 + 10 * rng.random(),
                  210.0 + 10 * rng.random(), R, np.array([0.2, -0.3, distance]))


# ----------------------------------------------------------------- fixtures (rendered once per module)


@pytest.fixture(scope="module")
def rig():
    return im.calibration_rig()


@pytest.fixture(scope="module")
def rig_cam():
    return im.rig_camera()


@pytest.fixture(scope="module")
def rig_image(rig, rig_cam):
    return im.degrade(im.render_faces(rig_cam.P, rig.faces), blur=BLUR, noise=NOISE, rng=0)


@pytest.fixture(scope="module")
def guess(rig_cam):
    """A camera a few pixels off the truth: fsx, fsy +1.5 %, principal point moved, pose turned 0.2 deg."""
    c = rig_cam
    return Camera(c.f, 1.015 * c.sx, 1.015 * c.sy, c.c0 + 3.5, c.r0 - 3.0,
                  rotation_y(np.radians(0.2)) @ c.R, c.T + np.array([0.05, -0.03, 0.1]))


@pytest.fixture(scope="module")
def calibration(rig_image, rig, guess):
    return im.calibrate(rig_image, rig, guess.P)


# ----------------------------------------------------------------- import


def test_import_camtheory_does_not_load_images():
    code = "import sys, camtheory; print('camtheory.images' in sys.modules, 'skimage' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["False", "False"]


# ----------------------------------------------------------------- scene helpers


def test_checkerboard_and_disk_textures():
    tex = im.checkerboard(3, 2, texels=4, dark=0.1, light=0.9)
    assert tex.shape == (8, 12)
    assert tex[0, 0] == 0.1 and tex[0, 4] == 0.9 and tex[4, 0] == 0.9 and tex[7, 7] == 0.1 and tex[7, 11] == 0.9
    disk = im.disk_texture(1.0, 4.0, texels=400, ink=0.0, paper=1.0)
    dark_area = (1.0 - disk).sum() * (4.0 / 400) ** 2
    assert dark_area == pytest.approx(np.pi, rel=1e-3)
    with pytest.raises(ValueError, match="radius must be below"):
        im.disk_texture(2.0, 4.0)
    with pytest.raises(ValueError, match="n_a must be a positive integer"):
        im.checkerboard(0, 2)


def test_face_validation():
    with pytest.raises(ValueError, match="texture must be a non-empty 2-D"):
        im.Face.make(np.zeros((0, 3)), (0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1))
    with pytest.raises(ValueError, match="e1 and e2 must be independent"):
        im.Face.make(np.ones((2, 2)), (0, 0, 0), (1, 0, 0), (2, 0, 0), (1, 1))
    with pytest.raises(ValueError, match="extent must be a positive"):
        im.Face.make(np.ones((2, 2)), (0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 0))


# ----------------------------------------------------------------- image formation


def test_model_matrix_matches_camera_project_for_every_model():
    rng = np.random.default_rng(3)
    cam = random_camera(rng)
    X = rng.uniform(-1, 1, (20, 3))
    for model in ("perspective", "weak_perspective", "orthographic", "scaled_orthographic", "paraperspective",
                  "affine"):
        P = im.model_matrix(cam, model, X)
        np.testing.assert_allclose(project_homogeneous(P, X), cam.project(X, model), atol=1e-8, err_msg=model)
        if model != "perspective":
            np.testing.assert_allclose(P[2], [0, 0, 0, 1])  # an affine map


def test_plane_homography_is_P_restricted_to_the_plane():
    rng = np.random.default_rng(4)
    cam = random_camera(rng)
    o, e1, e2 = np.array([0.3, -0.2, 0.1]), np.array([1.0, 0.2, 0.0]), np.array([0.0, 0.5, 1.0])
    H = im.plane_homography(cam.P, o, e1, e2)
    ab = rng.uniform(-1, 1, (10, 2))
    X = o + ab[:, :1] * e1 + ab[:, 1:] * e2
    np.testing.assert_allclose(apply_homography(H, ab), cam.project(X), atol=1e-8)


def test_render_affine_view_samples_the_texture_exactly():
    # (c, r) = (40 a + 10.3, 40 b + 20.6): an axis-aligned affine view, each square 20 px wide.
    P = np.array([[40.0, 0, 0, 10.3], [0, 40.0, 0, 20.6], [0, 0, 0, 1.0]])
    face = im.Face.make(im.checkerboard(4, 3, texels=32, dark=0.0, light=1.0), (0, 0, 0), (1, 0, 0), (0, 1, 0),
                        (2.0, 1.5))
    img = im.render_faces(P, [face], (100, 120), background=0.5, supersample=1)
    r, c = np.mgrid[0:100, 0:120]
    a, b = (c - 10.3) / 40, (r - 20.6) / 40
    inside = (a >= 0) & (a <= 2) & (b >= 0) & (b <= 1.5)
    parity = (np.floor(a / 0.5) + np.floor(b / 0.5)) % 2
    # Away from the square edges (more than one texel) the sample is exactly the square's colour.
    margin = 1.5 / 64
    off_edge_a = np.abs(a / 0.5 - np.round(a / 0.5)) * 0.5 > margin
    off_edge_b = np.abs(b / 0.5 - np.round(b / 0.5)) * 0.5 > margin
    clean = inside & off_edge_a & off_edge_b
    np.testing.assert_allclose(img[clean], parity[clean], atol=1e-12)
    assert np.all(img[~inside] == 0.5)


def test_render_perspective_outline_has_the_projected_area():
    cam = Camera(1.0, 300, 300, 160, 120, *im.look_at([0.8, -1.5, 3.0], [0, 0, 0]))
    face = im.Face.make(np.zeros((4, 4)), (-0.6, -0.5, 0), (1, 0, 0), (0, 1, 0), (1.2, 1.0))
    img = im.render_faces(cam.P, [face], (240, 320), background=1.0, supersample=3)
    corners = face.point([[0, 0], [1.2, 0], [1.2, 1.0], [0, 1.0]])
    area = shoelace(cam.project(corners))
    assert (1.0 - img).sum() == pytest.approx(area, rel=2e-3)


def test_render_perspective_corners_land_where_camera_projects_them():
    cam = Camera(1.0, 600, 580, 275.3, 212.8, *im.look_at([1.5, -2.0, 3.5], [0.9, 0.8, 0.0], roll=0.2))
    face = im.Face.make(im.checkerboard(6, 5, texels=32), (0, 0, 0), (0.3, 0, 0), (0, 0.3, 0), (1.8, 1.5))
    img = im.render_faces(cam.P, [face])
    found = im.detect_corners(img)
    inner = face.point(np.stack(np.meshgrid(np.arange(1, 6) * 0.3, np.arange(1, 5) * 0.3), -1).reshape(-1, 2))
    q = cam.project(inner)
    d = np.linalg.norm(q[:, None] - found[None], axis=2).min(axis=1)
    assert len(q) == 20 and np.median(d) < 0.1 and d.max() < 0.25, d


def test_render_weak_perspective_parallelogram_centroid():
    # An affine model maps the rectangle to a parallelogram, whose area centroid is the mean of its vertices.
    cam = Camera(1.0, 300, 300, 160, 120, *im.look_at([0.8, -1.5, 3.0], [0.1, 0.1, 0]))
    face = im.Face.make(np.zeros((2, 2)), (-0.5, -0.4, 0), (1, 0, 0), (0, 1, 0), (1.0, 0.8))
    corners = face.point([[0, 0], [1, 0], [1, 0.8], [0, 0.8]])
    P = im.model_matrix(cam, "weak_perspective", corners)
    img = im.render_faces(P, [face], (240, 320), background=1.0, supersample=3)
    w = 1.0 - img
    r, c = np.mgrid[0:img.shape[0], 0:img.shape[1]]
    centroid = np.array([(w * c).sum(), (w * r).sum()]) / w.sum()
    np.testing.assert_allclose(centroid, cam.project(corners, "weak_perspective").mean(axis=0), atol=0.05)
    assert w.sum() == pytest.approx(shoelace(cam.project(corners, "weak_perspective")), rel=2e-3)


def test_render_depth_buffer_nearest_face_wins_in_any_order():
    cam = Camera(1.0, 300, 300, 50, 50, np.eye(3), [0, 0, 0])
    near = im.Face.make(np.zeros((2, 2)), (-0.5, -0.5, 4.0), (1, 0, 0), (0, 1, 0), (1.0, 1.0))
    far = im.Face.make(np.ones((2, 2)), (-1.0, -1.0, 6.0), (2, 0, 0), (0, 2, 0), (1.0, 1.0))
    for faces in ([near, far], [far, near]):
        img = im.render_faces(cam.P, faces, (100, 100), background=0.5, supersample=1)
        assert img[50, 50] == 0.0  # the near face covers the centre
        assert img[50, 2] == 1.0   # only the far face reaches the border


def test_render_ignores_planes_behind_the_camera():
    cam = Camera(1.0, 300, 300, 50, 50, np.eye(3), [0, 0, 0])
    behind = im.Face.make(np.zeros((2, 2)), (-1, -1, -3.0), (2, 0, 0), (0, 2, 0), (1.0, 1.0))
    img = im.render_faces(cam.P, [behind], (100, 100), background=0.5)
    assert np.all(img == 0.5)
    # A floor through the camera's own height only shows below the horizon, never mirrored above it.
    floor = im.Face.make(np.zeros((2, 2)), (-50, 1.0, -50), (100, 0, 0), (0, 0, 1000), (1.0, 1.0))
    img = im.render_faces(cam.P, [floor], (100, 100), background=0.5, supersample=1)
    assert np.all(img[:49] == 0.5) and np.all(img[52:] == 0.0)


def test_render_window_zooms_out():
    P = np.array([[40.0, 0, 0, 10.0], [0, 40.0, 0, 10.0], [0, 0, 0, 1.0]])
    face = im.Face.make(np.zeros((2, 2)), (0, 0, 0), (1, 0, 0), (0, 1, 0), (1.0, 1.0))
    img = im.render_faces(P, [face], (50, 50), background=1.0, window=(-0.5, -0.5, 99.5, 99.5), supersample=4)
    assert (1.0 - img).sum() == pytest.approx(40 * 40 / 4, rel=1e-3)  # each output pixel is 2 x 2 camera pixels


def test_render_rejects_bad_input():
    face = im.Face.make(np.zeros((2, 2)), (0, 0, 0), (1, 0, 0), (0, 1, 0), (1.0, 1.0))
    P = np.eye(3, 4)
    with pytest.raises(ValueError, match="output_shape"):
        im.render_faces(P, [face], (0, 10))
    with pytest.raises(ValueError, match="faces\\[0\\] must be a Face"):
        im.render_faces(P, [np.zeros((2, 2))])
    with pytest.raises(ValueError, match="window must be"):
        im.render_faces(P, [face], window=(5, 0, 1, 1))
    with pytest.raises(ValueError, match="supersample"):
        im.render_faces(P, [face], supersample=0)


def test_degrade_noise_and_blur():
    flat = np.full((200, 200), 0.5)
    noisy = im.degrade(flat, noise=0.02, rng=1)
    assert noisy.std() == pytest.approx(0.02, rel=0.05)
    np.testing.assert_array_equal(noisy, im.degrade(flat, noise=0.02, rng=1))
    edge = np.zeros((20, 20))
    edge[:, 10:] = 1.0
    blurred = im.degrade(edge, blur=1.0)
    assert 0 < blurred[5, 9] < 0.5 < blurred[5, 10] < 1
    with pytest.raises(ValueError, match="blur and noise must be >= 0"):
        im.degrade(flat, noise=-1)
    with pytest.raises(ValueError, match="non-empty 2-D"):
        im.degrade(np.zeros((0, 4)))


def test_rectify_undoes_the_perspective():
    cam = Camera(1.0, 600, 600, 280, 210, *im.look_at([1.0, -1.6, 2.5], [0.6, 0.5, 0]))
    tex = im.checkerboard(4, 4, texels=32, dark=0.0, light=1.0)
    face = im.Face.make(tex, (0, 0, 0), (0.3, 0, 0), (0, 0.3, 0), (4.0, 4.0))  # a, b in squares
    img = im.render_faces(cam.P, [face])
    H = im.plane_homography(cam.P, face.origin, face.e1, face.e2)
    front = im.rectify(img, H, (4.0, 4.0), (128, 128))
    truth = im.checkerboard(4, 4, texels=32, dark=0.0, light=1.0)
    interior = np.abs(((np.arange(128) + 0.5) / 32) % 1 - 0.5) < 0.35  # away from square edges
    m = interior[:, None] & interior[None, :]
    assert np.abs(front - truth)[m].max() < 0.02


# ----------------------------------------------------------------- corners and matching


def test_detect_corners_rejects_empty_blank_and_non_2d_images():
    with pytest.raises(ValueError, match="must not be empty"):
        im.detect_corners(np.zeros((0, 0)))
    with pytest.raises(ValueError, match="blank"):
        im.detect_corners(np.full((50, 50), 0.3))
    with pytest.raises(ValueError, match="2-D grey-level"):
        im.detect_corners(np.zeros((5, 5, 3)))
    with pytest.raises(ValueError, match="finite"):
        im.detect_corners(np.full((5, 5), np.nan))


def test_match_corners_labels_shuffled_detections_and_ignores_clutter():
    rng = np.random.default_rng(8)
    cam = random_camera(rng)
    X = np.stack(np.meshgrid(np.arange(4.0), np.arange(3.0), [0.0, 1.0]), -1).reshape(-1, 3) * 0.4
    truth = cam.project(X)
    noisy = truth + rng.normal(0, 0.3, truth.shape)
    clutter = truth[:5] + 40.0  # far from every corner
    order = rng.permutation(len(X))
    detected = np.vstack([noisy[order], clutter])
    m = im.match_corners(detected, X, cam.P, max_distance=3.0)
    assert sorted(m.index.tolist()) == list(range(len(X)))
    np.testing.assert_array_equal(m.p, noisy[m.index])  # the detected pixels, not the predictions
    np.testing.assert_array_equal(m.X, X[m.index])
    # A guess far off (beyond the radius) labels nothing.
    far = im.match_corners(detected + 50.0, X, cam.P, max_distance=3.0)
    assert len(far.index) == 0


# ----------------------------------------------------------------- DLT


def test_hartley_normalization():
    rng = np.random.default_rng(9)
    for d in (2, 3):
        pts = rng.normal(100, 30, (40, d))
        T = im.hartley_normalization(pts)
        n = (np.hstack([pts, np.ones((40, 1))]) @ T.T)[:, :d]
        np.testing.assert_allclose(n.mean(axis=0), 0, atol=1e-12)
        assert np.linalg.norm(n, axis=1).mean() == pytest.approx(np.sqrt(d))
    with pytest.raises(ValueError, match="must not all coincide"):
        im.hartley_normalization(np.ones((5, 2)))


def test_dlt_projection_matrix_recovers_P_from_exact_data():
    rng = np.random.default_rng(10)
    for _ in range(5):
        cam = random_camera(rng)
        X = rng.uniform(-1, 1, (12, 3))
        P = im.dlt_projection_matrix(X, cam.project(X))
        np.testing.assert_allclose(P, cam.P, rtol=1e-8, atol=1e-8 * np.abs(cam.P).max())


def test_normalised_dlt_does_not_depend_on_units_or_origin():
    # Same noisy pixels, object points in other units from another origin: the same camera (same pixels).
    rng = np.random.default_rng(16)
    cam = random_camera(rng)
    X = rng.uniform(-1, 1, (30, 3))
    p = cam.project(X) + rng.normal(0, 0.5, (30, 2))
    P1 = im.dlt_projection_matrix(X, p)
    X_mm = 1000.0 * X + np.array([5000.0, -3000.0, 8000.0])
    P2 = im.dlt_projection_matrix(X_mm, p)
    np.testing.assert_allclose(project_homogeneous(P2, X_mm), project_homogeneous(P1, X), atol=1e-7)
    assert not np.allclose(project_homogeneous(P1, X), p, atol=0.1)  # the pixels really are noisy


def test_dlt_projection_matrix_six_points_is_enough():
    rng = np.random.default_rng(11)
    cam = random_camera(rng)
    X = rng.uniform(-1, 1, (6, 3))
    P = im.dlt_projection_matrix(X, cam.project(X))
    Y = rng.uniform(-1, 1, (5, 3))  # points not used in the fit
    np.testing.assert_allclose(project_homogeneous(P, Y), cam.project(Y), atol=1e-6)


def test_dlt_projection_matrix_rejects_degenerate_input():
    rng = np.random.default_rng(12)
    cam = random_camera(rng)
    X = rng.uniform(-1, 1, (10, 3))
    p = cam.project(X)
    with pytest.raises(ValueError, match="at least 6 correspondences"):
        im.dlt_projection_matrix(X[:5], p[:5])
    with pytest.raises(ValueError, match="same number of points"):
        im.dlt_projection_matrix(X, p[:9])
    planar = X.copy()
    planar[:, 2] = 0.0
    with pytest.raises(ValueError, match="coplanar.*rank 2"):
        im.dlt_projection_matrix(planar, cam.project(planar))
    # A tilted plane is just as planar as z = 0.
    tilted = planar @ Rotation.from_euler("xy", [0.4, 0.3]).as_matrix().T
    with pytest.raises(ValueError, match="coplanar"):
        im.dlt_projection_matrix(tilted, cam.project(tilted))
    # Four distinct points repeated: 8 independent equations for 11 unknowns.
    rep = np.vstack([X[:4], X[:4]])
    with pytest.raises(ValueError, match="do not determine P"):
        im.dlt_projection_matrix(rep, cam.project(rep))


def test_dlt_homography_matches_opencv_and_the_truth():
    rng = np.random.default_rng(13)
    cam = random_camera(rng, distance=5.0)
    o, e1, e2 = np.zeros(3), np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    ab = rng.uniform(-1, 1, (15, 2))
    p = cam.project(np.column_stack([ab, np.zeros(15)]))
    p_noisy = p + rng.normal(0, 0.2, p.shape)
    H = im.dlt_homography(ab, p_noisy)
    Hcv, _ = cv2.findHomography(ab, p_noisy, 0)
    Hcv = Hcv / np.linalg.norm(Hcv) * np.sign(Hcv[2, 2] / H[2, 2])
    np.testing.assert_allclose(apply_homography(H, ab), apply_homography(Hcv, ab), atol=0.05)
    Ht = im.plane_homography(cam.P, o, e1, e2)
    exact = im.dlt_homography(ab[:4], p[:4])
    np.testing.assert_allclose(exact, Ht / np.linalg.norm(Ht), atol=1e-9)


def test_dlt_homography_rejects_degenerate_input():
    with pytest.raises(ValueError, match="at least 4 correspondences"):
        im.dlt_homography([[0, 0], [1, 0], [0, 1]], [[0, 0], [1, 0], [0, 1]])
    line = np.column_stack([np.arange(5.0), 2 * np.arange(5.0)])
    with pytest.raises(ValueError, match="xy must not be collinear"):
        im.dlt_homography(line, np.random.default_rng(0).random((5, 2)))
    square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    with pytest.raises(ValueError, match="p must not be collinear"):
        im.dlt_homography(square, line[:4])


def test_homography_intrinsics_and_pose_from_exact_H():
    rng = np.random.default_rng(14)
    for _ in range(5):
        cam = random_camera(rng, distance=4.0)
        H = im.plane_homography(cam.P, np.zeros(3), [1, 0, 0], [0, 1, 0])
        fsx, fsy = im.homography_intrinsics(7.0 * H, cam.c0, cam.r0)  # any scale
        assert fsx == pytest.approx(cam.W[0, 0], rel=1e-8) and fsy == pytest.approx(cam.W[1, 1], rel=1e-8)
        R, T = im.homography_pose(-3.0 * H, cam.W)  # any sign
        np.testing.assert_allclose(R, cam.R, atol=1e-9)
        np.testing.assert_allclose(T, cam.T, atol=1e-9)


def test_homography_intrinsics_degenerate_tilts():
    # Tilted only about the camera's x axis: H fixes only one relation between f sx and f sy.
    R = Rotation.from_euler("x", 40, degrees=True).as_matrix()
    cam = Camera(1.0, 700, 650, 300, 200, R, [0.1, 0.2, 5.0])
    H = im.plane_homography(cam.P, np.zeros(3), [1, 0, 0], [0, 1, 0])
    with pytest.raises(ValueError, match="does not determine f sx and f sy"):
        im.homography_intrinsics(H, cam.c0, cam.r0)
    front = Camera(1.0, 700, 650, 300, 200, np.eye(3), [0.1, 0.2, 5.0])
    Hf = im.plane_homography(front.P, np.zeros(3), [1, 0, 0], [0, 1, 0])
    with pytest.raises(ValueError, match="parallel to the image"):
        im.homography_intrinsics(Hf, front.c0, front.r0)


# ----------------------------------------------------------------- calibration from the rendered rig


def test_calibration_recovers_intrinsics_and_pose(calibration, rig, rig_cam, guess):
    """Tolerances at blur 0.7 px, noise 0.02: f sx, f sy within 1 %, principal point within 3 px,
    skew below 0.5 % of f sx, rotation within 0.5 degree, T within 1 % of |T|, rms below 0.3 px."""
    cal, cam = calibration, rig_cam
    assert len(cal.index) == len(rig.X) == 75
    assert cal.W[0, 0] == pytest.approx(cam.W[0, 0], rel=0.01)
    assert cal.W[1, 1] == pytest.approx(cam.W[1, 1], rel=0.01)
    assert abs(cal.W[0, 2] - cam.c0) < 3 and abs(cal.W[1, 2] - cam.r0) < 3
    assert abs(cal.W[0, 1]) < 0.005 * cam.W[0, 0]
    assert np.degrees(im.rotation_difference(cal.R, cam.R)) < 0.5
    assert np.linalg.norm(cal.T - cam.T) < 0.01 * np.linalg.norm(cam.T)
    assert 0 < cal.rms < 0.3
    # The estimate is the image's, not the guess's: it is much closer to the truth than the guess was.
    assert abs(cal.W[0, 0] - cam.W[0, 0]) < abs(guess.W[0, 0] - cam.W[0, 0]) / 3
    assert np.abs(cal.p - guess.project(cal.X)).max() > 3  # the guess really was pixels off


def test_calibration_uses_detected_not_predicted_pixels(calibration, rig_cam):
    d = np.linalg.norm(calibration.p - rig_cam.project(calibration.X), axis=1)
    assert 0 < np.median(d) < 0.3  # sub-pixel, but not the exact projections


def test_calibrate_from_one_plane_is_refused(rig_image, rig, guess):
    with pytest.raises(ValueError, match="coplanar"):
        im.calibrate(rig_image, rig.subset([0]), guess.P)


def test_calibrate_too_few_corners_and_blank_image(rig_image, rig, rig_cam, guess):
    q = rig_cam.project(rig.X)
    c, r = q[0]
    crop = np.full_like(rig_image, rig_image.mean())
    win = (slice(int(r) - 25, int(r) + 25), slice(int(c) - 25, int(c) + 25))
    crop[win] = rig_image[win]  # keep only a small patch around one corner
    with pytest.raises(ValueError, match="too few corners"):
        im.calibrate(crop, rig, guess.P)
    with pytest.raises(ValueError, match="blank"):
        im.calibrate(np.zeros_like(rig_image), rig, guess.P)
    with pytest.raises(ValueError, match="must be a Rig"):
        im.calibrate(rig_image, rig.faces, guess.P)


def test_single_plane_homography_determines_two_intrinsics_and_the_pose(calibration, rig, rig_cam):
    """One face (25 detected corners): f sx, f sy within 3 % given the principal point; pose within 0.5 degree."""
    cam = rig_cam
    for f in range(3):
        sel = rig.face[calibration.index] == f
        H = im.dlt_homography(rig.ab[calibration.index][sel], calibration.p[sel])
        fsx, fsy = im.homography_intrinsics(H, cam.c0, cam.r0)
        assert fsx == pytest.approx(cam.W[0, 0], rel=0.03) and fsy == pytest.approx(cam.W[1, 1], rel=0.03)
        face = rig.faces[f]
        R, T = im.homography_pose(H, cam.W)
        r1, r2 = cam.R @ face.e1, cam.R @ face.e2
        R_true = np.column_stack([r1, r2, np.cross(r1, r2)])
        assert np.degrees(im.rotation_difference(R, R_true)) < 0.5
        np.testing.assert_allclose(T, cam.R @ face.origin + cam.T, atol=0.01 * np.linalg.norm(cam.T))


def test_affine_residual_falls_in_proportion_to_the_depth_spread(rig):
    """Dolly zoom by 1, 3, 9: the affine rms shrinks about as the spread (ratio rms / spread within 25 %),
    and at the widest spread it is more than 10 times the perspective DLT's rms."""
    spreads, rms, dlt = [], [], []
    for k, dolly in enumerate((1.0, 3.0, 9.0)):
        cam = im.rig_camera(dolly)
        img = im.degrade(im.render_faces(cam.P, rig.faces), blur=BLUR, noise=NOISE, rng=k)
        cal = im.calibrate(img, rig, cam.P)
        spreads.append(im.relative_depth_spread(cam, rig.X))
        rms.append(AffineCamera.fit(cal.X, cal.p).rms)
        dlt.append(cal.rms)
    spreads, rms = np.array(spreads), np.array(rms)
    assert np.all(np.diff(spreads) < 0) and np.all(np.diff(rms) < 0)
    ratio = rms / spreads
    assert ratio.max() < 1.25 * ratio.min()
    assert rms[0] > 10 * dlt[0]


# ----------------------------------------------------------------- ellipses and Chasles


@pytest.fixture(scope="module")
def circle_scene():
    R, T = im.look_at((1.0, -3.2, 3.0), (0.1, 0.1, 0.0), roll=np.radians(10.0))
    cam = Camera(1.0, 600.0, 600.0, 280, 210, R, T)
    face = im.Face.make(im.disk_texture(1.0, 4.0, texels=400), (-2.0, -2.0, 0.0), (1, 0, 0), (0, 1, 0), (4.0, 4.0))
    img = im.degrade(im.render_faces(cam.P, [face], background=0.95), blur=BLUR, noise=NOISE, rng=0)
    H = im.plane_homography(cam.P, face.origin, face.e1, face.e2)
    return cam, H, img, im.detect_ellipse(img)


def test_detected_ellipse_matches_the_exact_image_of_the_circle(circle_scene):
    """Centre and semi-axes within 0.5 px, orientation within 0.5 degree, at blur 0.7 px and noise 0.02."""
    cam, H, img, det = circle_scene
    center, axes, angle = im.ellipse_from_conic(transform_conic(H, conic_from_ellipse((2, 2), (1, 1), 0)))
    assert np.linalg.norm(det.center - center) < 0.5
    np.testing.assert_allclose(det.axes, axes, atol=0.5)
    assert abs(np.degrees(np.angle(np.exp(2j * (det.angle - angle)))) / 2) < 0.5
    # The image of the circle's centre is not the ellipse's centre (here by more than 10 px).
    assert np.linalg.norm(apply_homography(H, [2.0, 2.0]) - det.center) > 10


def test_chasles_cross_ratio_from_detected_points(circle_scene):
    """From every edge pixel more than 20 px from A..D the cross ratio has median within 1 % of the circle's value
    (inscribed angles) and 90 % of values within 3 %; from the fitted ellipse it is constant to 1e-9."""
    cam, H, img, det = circle_scene
    ABCD = ellipse_points(det.center, det.axes, det.angle, np.array([0.3, 1.6, 3.0, 4.4]))
    pre = apply_homography(np.linalg.inv(H), ABCD) - 2.0
    th = np.arctan2(pre[:, 1], pre[:, 0])
    half = lambda x: np.sin(x / 2)  # noqa: E731
    truth = half(th[2] - th[0]) * half(th[3] - th[1]) / (half(th[2] - th[1]) * half(th[3] - th[0]))
    far = np.linalg.norm(det.edges[:, None] - ABCD[None], axis=2).min(axis=1) > 20
    P = det.edges[far]
    cr = conic_cross_ratio(P, *ABCD)
    assert np.median(cr) == pytest.approx(truth, rel=0.01)
    assert np.mean(np.abs(cr / truth - 1) < 0.03) > 0.9
    on_fit = ellipse_points(det.center, det.axes, det.angle, np.linspace(5.0, 6.0, 30))
    cr_fit = conic_cross_ratio(on_fit, *ABCD)
    assert np.ptp(cr_fit) < 1e-9 * abs(cr_fit[0])
    assert cr_fit[0] == pytest.approx(truth, rel=0.01)
    dist = np.linalg.norm(P - ABCD[0], axis=1)
    assert dist.max() > 5 * dist.min()  # while the distances change a lot


def test_detect_ellipse_rejects_bad_images():
    with pytest.raises(ValueError, match="must not be empty"):
        im.detect_ellipse(np.zeros((0, 10)))
    with pytest.raises(ValueError, match="blank"):
        im.detect_ellipse(np.ones((40, 40)))
    dot = np.zeros((40, 40))
    dot[20, 20] = 1.0
    with pytest.raises(ValueError, match="edge pixels, fewer than min_points"):
        im.detect_ellipse(dot, sigma=0.5, min_points=50)


def test_ellipse_from_conic_round_trip_and_errors():
    rng = np.random.default_rng(15)
    for _ in range(10):
        center, axes, angle = rng.uniform(-5, 5, 2), np.sort(rng.uniform(0.5, 3, 2))[::-1], rng.uniform(0, np.pi)
        c2, a2, t2 = im.ellipse_from_conic(-2.5 * conic_from_ellipse(center, axes, angle))
        np.testing.assert_allclose(c2, center, atol=1e-9)
        np.testing.assert_allclose(a2, axes, rtol=1e-9)
        assert abs(np.angle(np.exp(2j * (t2 - angle)))) < 1e-8
    # Axes given in the "wrong" order come back with a >= b and the angle turned by 90 degrees.
    c2, a2, t2 = im.ellipse_from_conic(conic_from_ellipse([0, 0], [1.0, 2.0], 0.0))
    np.testing.assert_allclose(a2, [2.0, 1.0])
    assert t2 == pytest.approx(np.pi / 2)
    with pytest.raises(ValueError, match="not an ellipse"):
        im.ellipse_from_conic(np.diag([1.0, -1.0, -1.0]))  # hyperbola
    with pytest.raises(ValueError, match="not a real ellipse"):
        im.ellipse_from_conic(np.diag([1.0, 1.0, 1.0]))  # x^2 + y^2 + 1 = 0
    with pytest.raises(ValueError, match="symmetric"):
        im.ellipse_from_conic([[1, 2, 0], [0, 1, 0], [0, 0, -1]])


def test_ground_plane_cross_ratio_is_kept_in_two_views_while_spacing_changes():
    """Corners at a = 1, 2, 4, 7 on the line b = 4 of a checkerboard floor: cross ratio 1.25 within 0.5 %
    in both views; the spacing ratio |AB|/|BC| (0.5 on the ground) differs by more than 0.2 between views."""
    floor = im.Face.make(im.checkerboard(8, 8, 64), (0, 0, 0), (1, 0, 0), (0, 1, 0), (8, 8))
    X = floor.point([[1, 4], [2, 4], [4, 4], [7, 4]])
    truth = (4 - 1) * (7 - 2) / ((4 - 2) * (7 - 1))
    spacings = []
    for k, (eye, target, roll) in enumerate((((-2.5, 4.6, 2.2), (4.5, 4.0, 0.0), 0.0),
                                            ((11.5, 1.0, 4.0), (3.5, 4.5, 0.0), -0.2))):
        cam = Camera(1.0, 520, 520, 280, 210, *im.look_at(eye, target, roll=roll))
        img = im.degrade(im.render_faces(cam.P, [floor]), blur=BLUR, noise=NOISE, rng=k)
        m = im.match_corners(im.detect_corners(img), X, cam.P, 6.0)
        assert m.index.tolist() == [0, 1, 2, 3]
        A, B, C, D = m.p
        assert cross_ratio(A, B, C, D, rtol=1e-2) == pytest.approx(truth, rel=0.005)
        spacings.append(np.linalg.norm(B - A) / np.linalg.norm(C - B))
    assert abs(spacings[0] - spacings[1]) > 0.2
    assert all(abs(s - 0.5) > 0.05 for s in spacings)
