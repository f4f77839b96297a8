"""Tests for camtheory.images.pose and camtheory.images.lens_calibration: PnP, and calibration with distortion.

Oracles: OpenCV on the same data, ``cv2.solvePnP`` (default iterative method) and
``cv2.calibrateCamera`` (default flags and criteria) on the corners that camtheory detects in the
images it renders through a distorting lens; the true camera of the synthetic views.

Where OpenCV and camtheory differ, and why: ``cv2.calibrateCamera`` takes float32 points, so both
are given the detected corners rounded to float32 (a rounding of 3e-5 pixel moves k3 by about 1e-4
of itself); on the same points both reach the same minimum, to 1e-8 relative and better.
``cv2.solvePnP`` and :func:`solve_pnp` minimise the same reprojection error from different
starting points and agree to 1e-9.
"""

import cv2
import numpy as np
import pytest

from camtheory import distortion as D
from camtheory import images as im
from camtheory.images import lens_calibration as LC
from camtheory.rotations import euler_to_matrix, rotation_difference

W = np.array([[800.0, 0.0, 320.0], [0.0, 780.0, 240.0], [0.0, 0.0, 1.0]])
K = np.array([-0.2, 0.05, 0.001, -0.0005, 0.0])
R0, T0 = euler_to_matrix(0.3, -0.2, 0.5), np.array([0.2, -0.1, 6.0])


def observed(rng, planar, n=30, noise=0.3, size=1.0):
    X = rng.uniform(-size, size, (n, 3))
    if planar:
        X[:, 2] = 0.0
    return X, D.project_distorted(X, W, R0, T0, K) + rng.normal(0, noise, (n, 2))


# -- PnP --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("planar", [False, True], ids=["3-D points", "one plane"])
def test_solve_pnp_finds_cv2_solvePnPs_pose(rng, planar):
    X, p = observed(rng, planar)
    est = im.solve_pnp(X, p, W, K)
    ok, rvec, tvec = cv2.solvePnP(X, p, W, K)
    assert ok
    assert np.allclose(est.R, cv2.Rodrigues(rvec)[0], rtol=0, atol=1e-8)
    assert np.allclose(est.T, tvec.ravel(), rtol=0, atol=1e-8)
    assert 0.2 < est.rms < 0.5  # the noise, 0.3 pixel per coordinate


@pytest.mark.parametrize("planar", [False, True], ids=["3-D points", "one plane"])
def test_pnp_linear_is_exact_on_exact_data_and_close_on_noisy(rng, planar):
    X, p = observed(rng, planar, noise=0.0)
    R, T = im.pnp_linear(X, p, W, K)
    assert np.allclose(R, R0, atol=1e-9) and np.allclose(T, T0, atol=1e-8)
    X, p = observed(rng, planar)
    R, T = im.pnp_linear(X, p, W, K)
    assert np.degrees(rotation_difference(R, R0)) < 2.0
    # The refinement lowers the reprojection error below the linear solution's.
    linear = np.sqrt(np.mean(np.sum((D.project_distorted(X, W, R, T, K) - p) ** 2, axis=1)))
    assert im.refine_pose(X, p, W, R, T, K).rms < linear


def test_pose_without_the_lens_is_wrong_for_a_distorting_lens(rng):
    # Forgetting the distortion coefficients: the pose absorbs the lens and misses by pixels.
    X, p = observed(rng, False, noise=0.0, size=2.5)  # across the image, where the lens moves points by pixels
    assert im.solve_pnp(X, p, W).rms > 1.0
    assert im.solve_pnp(X, p, W, K).rms < 1e-9


def test_pnp_refuses_degenerate_input(rng):
    X, p = observed(rng, False)
    with pytest.raises(ValueError, match="at least 4 correspondences"):
        im.pnp_linear(X[:3], p[:3], W)
    with pytest.raises(ValueError, match="at least 6 correspondences for points not on one plane"):
        im.pnp_linear(X[:5], p[:5], W)
    line = np.outer(np.linspace(0, 1, 8), [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="X must not lie on one line"):
        im.pnp_linear(line, p[:8], W)
    with pytest.raises(ValueError, match="X and p must hold the same number"):
        im.solve_pnp(X, p[:-1], W)


# -- calibration with distortion, on rendered images -----------------------------------------------------


@pytest.fixture(scope="module")
def calibration_data():
    """Ten views of a board rendered through the chapter's lens, corners detected and rounded to float32."""
    views = LC.board_views(10)
    images = LC.render_board_views(views)
    X_views, p_views = [], []
    for i, image in enumerate(images):
        index, p = LC.detect_board(image, views.pixels(i))
        X_views.append(views.X[index].astype(np.float32))
        p_views.append(p.astype(np.float32))
    return views, images, X_views, p_views


def test_rendered_corners_are_where_the_lens_puts_them(calibration_data):
    views, _, X_views, p_views = calibration_data
    for i, (X, p) in enumerate(zip(X_views, p_views)):
        assert len(X) == len(views.X)  # every corner found
        index = [int(np.flatnonzero((views.X == x).all(axis=1))[0]) for x in X]
        err = np.linalg.norm(p - views.pixels(i)[index], axis=1)
        assert err.max() < 0.15 and np.median(err) < 0.06


def test_calibrate_lens_matches_cv2_calibrateCamera(calibration_data):
    views, images, X_views, p_views = calibration_data
    ours = im.calibrate_lens([x.astype(float) for x in X_views], [p.astype(float) for p in p_views])
    rms, Kcv, dist, rvecs, tvecs = cv2.calibrateCamera(X_views, p_views, images[0].shape[::-1], None, None)
    a = np.array([ours.W[0, 0], ours.W[1, 1], ours.W[0, 2], ours.W[1, 2], *ours.coefficients])
    b = np.array([Kcv[0, 0], Kcv[1, 1], Kcv[0, 2], Kcv[1, 2], *dist.ravel()])
    assert np.all(np.abs(a - b) <= 1e-8 * np.abs(b)), np.abs(a - b) / np.abs(b)
    assert ours.rms == pytest.approx(rms, rel=1e-9)
    for i in range(len(X_views)):
        assert np.allclose(ours.R[i], cv2.Rodrigues(rvecs[i])[0], atol=1e-7)
        assert np.allclose(ours.T[i], tvecs[i].ravel(), atol=1e-6)


def test_calibrate_lens_recovers_the_true_camera(calibration_data):
    views, _, X_views, p_views = calibration_data
    cal = im.calibrate_lens(X_views, p_views)
    assert np.allclose(cal.W, views.W, rtol=2e-3)
    # The lens: its effect where the corners were seen, not each coefficient (k3 trades with k1 and k2).
    p = np.vstack([views.pixels(i) for i in range(len(views.R))])
    xn = D.undistort(D.normalize_pixels(p, views.W), views.coefficients)
    assert np.abs(D.to_pixels(D.distort(xn, cal.coefficients), cal.W) - p).max() < 0.2
    assert cal.rms < 0.06


def test_zhang_intrinsics_is_exact_on_exact_homographies():
    views = LC.board_views(5, coefficients=np.zeros(5))
    H = [views.W @ np.column_stack([R[:, 0], R[:, 1], T]) for R, T in zip(views.R, views.T)]
    assert np.allclose(LC.zhang_intrinsics(H), views.W, rtol=1e-9)
    skewed = views.W.copy()
    skewed[0, 1] = 5.0
    assert np.allclose(LC.zhang_intrinsics([skewed @ h for h in np.linalg.solve(views.W, np.array(H))]), skewed,
                       rtol=1e-9)


def test_zhang_needs_three_views_in_different_orientations():
    views = LC.board_views(3, coefficients=np.zeros(5))
    H = [views.W @ np.column_stack([R[:, 0], R[:, 1], T]) for R, T in zip(views.R, views.T)]
    with pytest.raises(ValueError, match="at least 3 views"):
        LC.zhang_intrinsics(H[:2])
    same = [H[0], H[0] @ np.diag([1.0, 1.0, 2.0]), 3.0 * H[0]]
    with pytest.raises(ValueError, match="homographies must fix omega"):
        LC.zhang_intrinsics(same)
    with pytest.raises(ValueError, match=r"X_views\[0\] must be points of the board's plane z = 0"):
        im.calibrate_lens([views.X + [0, 0, 1]] * 3, [views.pixels(i) for i in range(3)])
