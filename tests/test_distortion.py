"""Tests for camtheory.distortion: Brown-Conrady and fisheye distortion, their inverses, and pixels through W.

Oracles: OpenCV (``cv2.projectPoints`` with distortion coefficients, ``cv2.undistortPoints``,
``cv2.fisheye.projectPoints`` and ``cv2.fisheye.undistortPoints``, all on the same points),
central differences for the Jacobians, and the closed-form fold of ``r (1 + k1 r^2)``.

Where OpenCV and camtheory differ, and why: OpenCV's projections ignore the skew ``W[0, 1]`` of the
camera matrix (they read fx, fy, cx and cy only); camtheory applies W as it is. ``cv2.undistortPoints`` stops after 5 fixed-point
iterations at its default criteria, so on a lens with k1 = -0.28 it is off by about 1e-5 in
normalised coordinates (1e-2 pixel); with ``criteria=(COUNT | EPS, 100, 1e-15)`` it agrees with
camtheory's Newton inverse to 1e-12. ``cv2.fisheye.undistortPoints`` stops at 1e-8 by default.
"""

import warnings

import cv2
import numpy as np
import pytest

from camtheory import distortion as D
from camtheory.frames import BehindCameraWarning
from camtheory.rotations import euler_to_matrix

W = np.array([[800.0, 0.0, 320.0], [0.0, 780.0, 240.0], [0.0, 0.0, 1.0]])
W_SKEW = np.array([[800.0, 4.0, 320.0], [0.0, 780.0, 240.0], [0.0, 0.0, 1.0]])
BARREL = np.array([-0.28, 0.07, 0.001, -0.0005, 0.01])
PINCUSHION = np.array([0.22, 0.03, -0.0008, 0.0006, 0.0])
FISHEYE = np.array([0.05, -0.01, 0.002, -0.0003])
R0 = euler_to_matrix(0.1, -0.2, 0.05)
T0 = np.array([0.1, 0.2, 1.0])
LENSES = {"barrel": BARREL, "pincushion": PINCUSHION}


def scene(rng, n=400):
    return np.column_stack([rng.uniform(-2, 2, (n, 2)), rng.uniform(4, 6, n)])


def cv_project(X, W, R, T, k):
    return cv2.projectPoints(X, cv2.Rodrigues(R)[0], T, W, k)[0].reshape(-1, 2)


# -- the model, held to OpenCV ---------------------------------------------------------------------


@pytest.mark.parametrize("lens", LENSES)
def test_project_distorted_is_cv2_projectPoints(rng, lens):
    X = scene(rng)
    p = D.project_distorted(X, W, R0, T0, LENSES[lens])
    assert np.allclose(p, cv_project(X, W, R0, T0, LENSES[lens]), rtol=0, atol=1e-9)


def test_cv2_projectPoints_ignores_the_skew_and_camtheory_applies_it(rng):
    # OpenCV reads fx, fy, cx, cy of its camera matrix only: W[0, 1] is dropped without a word.
    X = scene(rng)
    p = D.project_distorted(X, W_SKEW, R0, T0, BARREL)
    theirs = cv_project(X, W_SKEW, R0, T0, BARREL)
    assert np.allclose(theirs, cv_project(X, W, R0, T0, BARREL), rtol=0, atol=1e-9)
    yd = (theirs[:, 1] - W[1, 2]) / W[1, 1]
    assert np.allclose(p, theirs + np.column_stack([W_SKEW[0, 1] * yd, np.zeros(len(X))]), rtol=0, atol=1e-9)


def test_distort_of_normalised_coordinates_is_projectPoints_with_the_identity_camera(rng):
    xn = rng.uniform(-0.6, 0.6, (200, 2))
    X = np.column_stack([xn, np.ones(len(xn))])
    expected = cv_project(X, np.eye(3), np.eye(3), np.zeros(3), BARREL)
    assert np.allclose(D.distort(xn, BARREL), expected, rtol=0, atol=1e-14)


def test_fisheye_is_cv2_fisheye(rng):
    X = scene(rng)
    p = D.project_distorted(X, W, R0, T0, FISHEYE, model="fisheye")
    expected = cv2.fisheye.projectPoints(X.reshape(-1, 1, 3), cv2.Rodrigues(R0)[0], T0, W, FISHEYE)[0]
    assert np.allclose(p, expected.reshape(-1, 2), rtol=0, atol=1e-9)


def test_pure_equidistant_fisheye_puts_a_ray_at_its_angle():
    # k = 0: the distance from the centre is the angle of the ray, theta = atan r.
    theta = np.radians([0.0, 10.0, 45.0, 80.0])
    xn = np.column_stack([np.tan(theta), np.zeros(4)])
    assert np.allclose(D.fisheye_distort(xn, np.zeros(4))[:, 0], theta, rtol=0, atol=1e-15)


def test_the_sign_of_k1_barrel_pulls_in_and_pincushion_pushes_out(rng):
    xn = rng.uniform(-0.5, 0.5, (100, 2))
    r, r_barrel = np.linalg.norm(xn, axis=1), np.linalg.norm(D.distort(xn, [-0.2, 0, 0, 0, 0]), axis=1)
    r_pin = np.linalg.norm(D.distort(xn, [0.2, 0, 0, 0, 0]), axis=1)
    assert np.all(r_barrel < r) and np.all(r_pin > r)
    # Radial distortion keeps each point on its radius.
    xd = D.distort(xn, [-0.2, 0.05, 0, 0, 0.01])
    assert np.allclose(xn[:, 0] * xd[:, 1] - xn[:, 1] * xd[:, 0], 0, atol=1e-15)


def test_distortion_acts_on_normalised_coordinates_not_on_pixels(rng):
    # Distorting the pixels themselves (a common mistake) gives absurd images: r^2 is then ~1e5.
    X = scene(rng, 20)
    right = D.project_distorted(X, W, R0, T0, BARREL)
    ideal = D.project_distorted(X, W, R0, T0, np.zeros(5))
    wrong = D.distort(ideal, BARREL)
    assert np.abs(right - ideal).max() < 60
    assert np.abs(wrong - ideal).max() > 1e6


def test_zero_coefficients_change_nothing(rng):
    xn = rng.normal(size=(50, 2))
    assert np.array_equal(D.distort(xn, np.zeros(5)), xn)
    assert np.array_equal(D.undistort(xn, np.zeros(5)), xn)


# -- Jacobians ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("lens", LENSES)
def test_distortion_jacobian_is_the_central_difference_and_symmetric(rng, lens):
    xn, h = rng.uniform(-0.5, 0.5, (30, 2)), 1e-6
    k = LENSES[lens]
    numeric = np.stack([(D.distort(xn + e, k) - D.distort(xn - e, k)) / (2 * h) for e in h * np.eye(2)], axis=-1)
    J = D.distortion_jacobian(xn, k)
    assert J.shape == (30, 2, 2)
    assert np.allclose(J, numeric, rtol=0, atol=1e-8)
    assert np.array_equal(J[:, 0, 1], J[:, 1, 0])


def test_distortion_is_linear_in_its_coefficients(rng):
    xn = rng.uniform(-0.5, 0.5, (30, 2))
    J = D.coefficient_jacobian(xn)
    for k in (BARREL, PINCUSHION):
        assert np.allclose(D.distort(xn, k), xn + J @ k, rtol=0, atol=1e-15)


# -- the inverse ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("lens", LENSES)
def test_undistort_meets_its_stated_tolerance(rng, lens):
    k = LENSES[lens]
    xd = D.distort(rng.uniform(-0.6, 0.6, (5000, 2)), k)
    xn = D.undistort(xd, k)
    residual = np.abs(D.distort(xn, k) - xd).max(axis=1)
    assert np.all(residual <= D.INVERSE_TOL * (1 + np.abs(xd).max(axis=1)))
    assert np.all(np.linalg.det(D.distortion_jacobian(xn, k)) > 0)


def test_undistort_is_at_least_as_accurate_as_cv2_at_its_default_criteria(rng):
    xn = rng.uniform(-0.45, 0.45, (20000, 2))
    p = D.to_pixels(D.distort(xn, BARREL), W)
    ours = D.normalize_pixels(D.undistort_pixels(p, W, BARREL), W)
    theirs = cv2.undistortPoints(p.reshape(-1, 1, 2), W, BARREL).reshape(-1, 2)
    err_ours, err_cv = np.abs(ours - xn).max(), np.abs(theirs - xn).max()
    assert err_ours <= 1e-14
    assert err_cv > 1e-7  # five fixed-point steps
    # With criteria tight enough, OpenCV converges to the same points.
    tight = cv2.undistortPointsIter(p.reshape(-1, 1, 2), W, BARREL, None, None,
                                    (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 100, 1e-15)).reshape(-1, 2)
    assert np.abs(tight - ours).max() < 1e-11


def test_the_fixed_point_inverse_is_what_cv2_undistortPoints_runs_by_default(rng):
    # Five steps of xn <- (xd - tangential(xn)) / radial(xn): OpenCV's default criteria, to rounding.
    xn = rng.uniform(-0.45, 0.45, (2000, 2))
    p = D.to_pixels(D.distort(xn, BARREL), W)
    ours = D.undistort_fixed_point(D.normalize_pixels(p, W), BARREL)
    theirs = cv2.undistortPoints(p.reshape(-1, 1, 2), W, BARREL).reshape(-1, 2)
    assert np.abs(ours - theirs).max() < 1e-14
    # It converges linearly: each step gains about a digit here, Newton's method doubles the digits.
    errors = [np.abs(D.undistort_fixed_point(D.distort(xn, BARREL), BARREL, n) - xn).max() for n in (2, 4, 8)]
    assert errors[0] > 10 * errors[1] > 100 * errors[2] > 0


@pytest.mark.parametrize("W_", [W, W_SKEW], ids=["no skew", "skew"])
def test_undistort_pixels_returns_the_pixels_of_the_ideal_camera(rng, W_):
    X = scene(rng)
    p = D.project_distorted(X, W_, R0, T0, BARREL)
    ideal = D.project_distorted(X, W_, R0, T0, np.zeros(5))
    assert np.allclose(D.undistort_pixels(p, W_, BARREL), ideal, rtol=0, atol=1e-9)


def test_fisheye_undistort_matches_cv2_and_its_tolerance(rng):
    X = scene(rng)
    p = D.project_distorted(X, W, R0, T0, FISHEYE, model="fisheye")
    ideal = D.project_distorted(X, W, R0, T0, np.zeros(5))
    ours = D.undistort_pixels(p, W, FISHEYE, model="fisheye")
    theirs = cv2.fisheye.undistortPoints(p.reshape(-1, 1, 2), W, FISHEYE, P=W).reshape(-1, 2)
    assert np.abs(ours - ideal).max() < 1e-9
    assert np.abs(theirs - ideal).max() < 1e-5
    xd = D.normalize_pixels(p, W)
    back = D.fisheye_distort(D.fisheye_undistort(xd, FISHEYE), FISHEYE)
    assert np.all(np.abs(back - xd).max(axis=1) <= D.INVERSE_TOL * (1 + np.abs(xd).max(axis=1)))


def test_normalize_pixels_and_to_pixels_are_inverse_with_a_skew(rng):
    p = rng.uniform(0, 640, (20, 2))
    xn = D.normalize_pixels(p, W_SKEW)
    assert np.allclose(np.column_stack([xn, np.ones(20)]) @ W_SKEW.T, np.column_stack([p, np.ones(20)]))
    assert np.allclose(D.to_pixels(xn, W_SKEW), p, rtol=0, atol=1e-12)


# -- where the inverse fails: the fold -----------------------------------------------------------------


def test_fold_radius_of_k1_alone_is_closed_form():
    for k1 in (-0.05, -0.3, -1.0):
        assert D.fold_radius([k1, 0, 0, 0, 0]) == pytest.approx(np.sqrt(-1 / (3 * k1)), rel=1e-12)
    assert D.fold_radius([0.3, 0, 0, 0, 0]) == np.inf
    assert D.fold_radius(np.zeros(5)) == np.inf
    # k2 > 0 can keep a barrel lens from folding: 1 - 0.6 s + 0.5 s^2 > 0 for every s.
    assert D.fold_radius([-0.2, 0.1, 0, 0, 0]) == np.inf


def test_a_point_beyond_the_image_of_the_fold_has_no_inverse():
    k = [-0.3, 0, 0, 0, 0]
    r_fold = D.fold_radius(k)
    r_max = r_fold * (1 - 0.3 * r_fold**2)  # the largest distorted radius: 0.702
    inside, outside = [[0.99 * r_max, 0.0]], [[0.9, 0.0]]
    assert D.undistort(inside, k)[0, 0] < r_fold
    with pytest.raises(ValueError, match=r"xd must lie where the distortion is invertible.*got 1 of 1"):
        D.undistort(outside, k)
    xn, valid = D.undistort(outside + inside, k, return_mask=True)
    assert valid.tolist() == [False, True] and np.isnan(xn[0]).all() and np.isfinite(xn[1]).all()


def test_the_inverse_never_returns_a_preimage_beyond_the_fold():
    # (0.9, 0) has a preimage near x = -2.17 on the far sheet, where det J > 0 again (both factors negative).
    k = [-0.3, 0, 0, 0, 0]
    far = np.array([[-2.1696, 0.0]])
    from scipy.optimize import brentq
    far[0, 0] = brentq(lambda x: x - 0.3 * x**3 - 0.9, -2.5, -2.0)
    assert np.allclose(D.distort(far, k), [[0.9, 0.0]])
    assert np.linalg.det(D.distortion_jacobian(far, k))[0] > 0
    _, valid = D.undistort([[0.9, 0.0]], k, return_mask=True)
    assert not valid[0]


def test_pixels_outside_the_lens_region_are_named_p():
    with pytest.raises(ValueError, match=r"^p must lie where the distortion is invertible"):
        D.undistort_pixels([[320.0 + 0.9 * 800, 240.0]], W, [-0.3, 0, 0, 0, 0])


def test_fisheye_inverse_refuses_rays_at_or_behind_the_camera_plane():
    # theta_d = theta for k = 0: theta_d = 1.6 > pi / 2 has no ray in front.
    with pytest.raises(ValueError, match="fisheye distortion is invertible"):
        D.fisheye_undistort([[1.6, 0.0]], np.zeros(4))
    xn, valid = D.fisheye_undistort([[1.6, 0.0], [1.5, 0.0]], np.zeros(4), return_mask=True)
    assert valid.tolist() == [False, True] and xn[1, 0] == pytest.approx(np.tan(1.5))


def test_inverse_handles_the_centre_and_one_point():
    assert np.array_equal(D.undistort([0.0, 0.0], BARREL), [[0.0, 0.0]])
    assert np.array_equal(D.fisheye_undistort([0.0, 0.0], FISHEYE), [[0.0, 0.0]])


def test_a_points_inverse_does_not_depend_on_the_points_inverted_with_it(rng):
    # Three blocks, and points with no inverse among them: the others converge all the same (a block stops when
    # its last point has converged, so the rest may take a step more: near the fold, where the inverse is
    # ill-conditioned, two answers within the tolerance can differ by 1e-14).
    k = [-0.3, 0, 0, 0, 0]
    xd = rng.uniform(-0.75, 0.75, (70000, 2))
    whole, valid = D.undistort(xd, k, return_mask=True)
    assert 0 < valid.sum() < len(xd)
    some = rng.choice(len(xd), 40, replace=False)
    alone = [D.undistort(xd[i], k, return_mask=True) for i in some]
    assert [bool(v[0]) for _, v in alone] == valid[some].tolist()
    ok = valid[some]
    assert np.allclose(np.vstack([x for x, _ in alone])[ok], whole[some][ok], rtol=0, atol=1e-12)


# -- depth rules and hostile input -----------------------------------------------------------------------


def test_project_distorted_follows_the_depth_rules():
    X = np.array([[0.1, 0.2, 5.0], [0.1, 0.2, -5.0]])
    with pytest.warns(BehindCameraWarning):
        D.project_distorted(X, W, np.eye(3), np.zeros(3), BARREL)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        _, in_front = D.project_distorted(X, W, np.eye(3), np.zeros(3), BARREL, return_mask=True)
    assert in_front.tolist() == [True, False]
    with pytest.raises(ValueError, match="camera plane"):
        D.project_distorted([[1.0, 1.0, 0.0]], W, np.eye(3), np.zeros(3), BARREL)


@pytest.mark.parametrize("call, message", [
    (lambda: D.distort([[0.1, 0.2]], [0.1, 0.0, 0.0, 0.0]), r"coefficients must have shape \(5,\)"),
    (lambda: D.fisheye_distort([[0.1, 0.2]], BARREL), r"coefficients must have shape \(4,\)"),
    (lambda: D.project_distorted([[0, 0, 1.0]], W, np.eye(3), np.zeros(3), BARREL, model="opencv"),
     "model must be one of 'brown', 'fisheye'"),
    (lambda: D.undistort([[0.1, 0.2]], BARREL, return_mask="yes"), "return_mask must be True or False"),
    (lambda: D.normalize_pixels([[1.0, 2.0]], np.diag([800.0, 780.0, 2.0])), "W must be an intrinsic matrix"),
    (lambda: D.undistort(np.zeros((0, 2)), BARREL), "xd must hold at least one point"),
])
def test_bad_input_is_refused_by_name(call, message):
    with pytest.raises(ValueError, match=message):
        call()
