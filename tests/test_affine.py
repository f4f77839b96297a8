"""Tests for camtheory.affine: the affine camera matrix (eqs. 16-17) and AffineCamera."""

import warnings
import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from camtheory.affine import AffineCamera, affine_matrix
from camtheory.approximations import project_affine_matrix, weak_perspective_matrix

from reference import C0, F, LINEAR_MODELS, R0, ROW0, SX, SY, T_FAR, quaternions, reference_camera
from camtheory import approximations
from reference import MATRIX_X

RNG = np.random.default_rng(5)
T0 = T_FAR
CAM = reference_camera(T0)
X0 = RNG.uniform(-1, 1, size=(30, 3)) + [2.0, -1.0, 0.5]
XBAR = X0.mean(axis=0)
NON_PERSPECTIVE = LINEAR_MODELS


# -- eqs. 16-17 ---------------------------------------------------------------------------


def test_eq17_entries_from_the_centroid_camera_coordinates():
    xbar_c, ybar_c, zbar_c = R0 @ XBAR + T0
    r1, r2, _ = R0
    expected = np.array(
        [
            [*(SX * F * r1), SX * F * xbar_c + C0 * zbar_c],
            [*(SY * F * r2), SY * F * ybar_c + ROW0 * zbar_c],
            [0, 0, 0, zbar_c],
        ]
    )
    np.testing.assert_allclose(affine_matrix(CAM.W, R0, T0, XBAR), expected, rtol=1e-14, atol=1e-12)
    np.testing.assert_allclose(CAM.projection_matrix("affine", X0), expected, rtol=1e-14, atol=1e-12)


def test_eq16_is_weak_perspective_with_the_object_frame_at_the_centroid():
    # Moving the object frame to the centroid makes T the centroid's camera coordinates.
    T_centroid = R0 @ XBAR + T0
    zbar_c = T_centroid[2]
    np.testing.assert_allclose(
        affine_matrix(CAM.W, R0, T0, XBAR), weak_perspective_matrix(CAM.W, R0, T_centroid, zbar_c), rtol=1e-14
    )


def test_affine_on_relative_coordinates_equals_weak_perspective_at_zbar_c():
    zbar_c = R0[2] @ XBAR + T0[2]
    P = affine_matrix(CAM.W, R0, T0, XBAR)
    by_hand = project_affine_matrix(P, X0 - XBAR)
    weak = CAM.project(X0, "weak_perspective", zbar=zbar_c)
    np.testing.assert_allclose(by_hand, weak, rtol=1e-13)
    np.testing.assert_allclose(CAM.project(X0, "affine"), weak, rtol=1e-13)
    np.testing.assert_allclose(CAM.project(X0, "affine", Xbar=XBAR), weak, rtol=1e-13)
    # Applied to absolute coordinates it is wrong (off by the image of Xbar's shift): the frame matters.
    assert not np.allclose(project_affine_matrix(P, X0), weak)


def test_affine_reference_point_need_not_be_the_centroid():
    Xr = np.array([0.0, 0.5, 1.0])
    zr = R0[2] @ Xr + T0[2]
    np.testing.assert_allclose(CAM.project(X0, "affine", Xbar=Xr), CAM.project(X0, "weak_perspective", zbar=zr), rtol=1e-13)


# -- the non-perspective camera: (c, r) = M X + v ------------------------------------------


def test_from_P_divides_by_p34():
    P = CAM.projection_matrix("weak_perspective", X0)
    cam = AffineCamera.from_P(P)
    np.testing.assert_allclose(cam.M, P[:2, :3] / P[2, 3])
    np.testing.assert_allclose(cam.v, P[:2, 3] / P[2, 3])
    np.testing.assert_allclose(cam.project(X0), CAM.project(X0, "weak_perspective"), rtol=1e-13)
    np.testing.assert_allclose(AffineCamera.from_P(cam.P).M, cam.M)


def test_weak_perspective_M_is_f_over_zbar_diag_s_times_r1_r2():
    zbar = 18.0
    cam = AffineCamera.from_P(weak_perspective_matrix(CAM.W, R0, T0, zbar))
    np.testing.assert_allclose(cam.M, (F / zbar) * np.diag([SX, SY]) @ R0[:2], rtol=1e-14)
    # Orthonormal rows scaled by f sx / zbar and f sy / zbar: three rotation angles and two scales.
    np.testing.assert_allclose(cam.M @ cam.M.T, np.diag([(F * SX / zbar) ** 2, (F * SY / zbar) ** 2]), rtol=1e-13, atol=1e-10)


def test_orthographic_M_has_f_over_zbar_one():
    cam = CAM.affine_camera("orthographic")
    np.testing.assert_allclose(cam.M, np.diag([SX, SY]) @ R0[:2], rtol=1e-14)


@pytest.mark.parametrize("model", NON_PERSPECTIVE)
def test_camera_affine_camera_matches_project(model):
    cam = CAM.affine_camera(model, X0)
    np.testing.assert_allclose(cam.project(X0), CAM.project(X0, model), rtol=1e-13)


def test_perspective_has_no_affine_camera():
    with pytest.raises(ValueError, match="model must be one of weak_perspective.*got .perspective."):
        CAM.affine_camera("perspective")


def test_relative_coordinates_drop_the_translation():
    cam = CAM.affine_camera("weak_perspective", X0)
    p = cam.project(X0)
    Xrel, prel = AffineCamera.relative(X0, p)
    np.testing.assert_allclose(Xrel.mean(axis=0), 0, atol=1e-14)
    np.testing.assert_allclose(cam.project_relative(Xrel), prel, atol=1e-10)
    # Any corresponding pair works as reference, not just the centroids.
    Xr = X0[3]
    Xrel, prel = AffineCamera.relative(X0, p, Xr=Xr, pr=cam.project(Xr)[0])
    np.testing.assert_allclose(cam.project_relative(Xrel), prel, atol=1e-10)


@settings(max_examples=60, deadline=None)
@given(
    M=st.lists(st.floats(-100, 100), min_size=6, max_size=6),
    v=st.lists(st.floats(-1e3, 1e3), min_size=2, max_size=2),
    X=st.lists(st.lists(st.floats(-10, 10), min_size=3, max_size=3), min_size=1, max_size=10),
)
def test_affine_camera_preserves_the_centroid(M, v, X):
    cam = AffineCamera(np.reshape(M, (2, 3)), v)
    X = np.array(X)
    np.testing.assert_allclose(cam.project(X.mean(axis=0))[0], cam.project(X).mean(axis=0), rtol=1e-12, atol=1e-9)


# -- fitting ------------------------------------------------------------------------------


@settings(max_examples=40, deadline=None)
@given(q=quaternions, s=st.floats(0.1, 100), n=st.integers(4, 30))
def test_fit_recovers_an_exact_camera(q, s, n):
    M = s * Rotation.from_quat(q).as_matrix()[:2] * [[1.0], [1.3]]
    v = np.array([310.0, 250.0])
    X = np.random.default_rng(n).normal(size=(n, 3))
    cam = AffineCamera.fit(X, X @ M.T + v)
    np.testing.assert_allclose(cam.M, M, rtol=1e-9, atol=1e-9 * s)
    np.testing.assert_allclose(cam.v, v, rtol=1e-9)
    assert cam.rms == pytest.approx(0.0, abs=1e-9 * s)


def test_fit_is_least_squares_and_reports_rms():
    X = RNG.normal(size=(40, 3))
    p = CAM.project(X)  # perspective images: no affine camera fits them exactly
    cam = AffineCamera.fit(X, p)
    # Oracle: scipy least squares on the homogeneous design matrix [X 1].
    A = np.column_stack([X, np.ones(len(X))])
    sol, *_ = scipy.linalg.lstsq(A, p)
    np.testing.assert_allclose(cam.M, sol[:3].T, rtol=1e-9)
    np.testing.assert_allclose(cam.v, sol[3], rtol=1e-9)
    residual = p - A @ sol
    assert cam.rms == pytest.approx(np.sqrt(np.mean(np.sum(residual**2, axis=1))), rel=1e-9)
    assert cam.rms > 0
    assert AffineCamera(cam.M, cam.v).rms is None


@pytest.mark.parametrize(
    "X, match",
    [
        (np.eye(3), "X must hold at least 4 non-coplanar points to fit an affine camera, got 3"),
        (np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [2, 3, 0.0]]), "rank 2 < 3"),
        (np.outer(np.arange(6.0), [1.0, 2.0, 3.0]), "rank 1 < 3"),
    ],
)
def test_fit_rejects_degenerate_points(X, match):
    with pytest.raises(ValueError, match=match):
        AffineCamera.fit(X, np.zeros((len(X), 2)))


def test_fit_rejects_mismatched_lengths():
    with pytest.raises(ValueError, match="same number of points, got 5 and 4"):
        AffineCamera.fit(RNG.normal(size=(5, 3)), np.zeros((4, 2)))


# -- bad input ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "P, match",
    [
        (CAM.P, r"last row \(0, 0, 0, p34\)"),
        (np.vstack([np.ones((2, 4)), [0, 0, 0, 0]]), r"p34 nonzero"),
        (np.ones((2, 4)), r"P must have shape \(3, 4\)"),
    ],
)
def test_from_P_rejects_bad_matrices(P, match):
    with pytest.raises(ValueError, match=match):
        AffineCamera.from_P(P)


@pytest.mark.parametrize(
    "M, v, match",
    [
        (np.ones((3, 3)), [0, 0], r"M must have shape \(2, 3\)"),
        (np.ones((2, 3)), [0, 0, 0], r"v must have shape \(2,\)"),
        (np.full((2, 3), np.nan), [0, 0], "M must be finite"),
    ],
)
def test_constructor_rejects_bad_input(M, v, match):
    with pytest.raises(ValueError, match=match):
        AffineCamera(M, v)


def test_bad_points_and_references():
    cam = AffineCamera(np.ones((2, 3)), [0, 0])
    with pytest.raises(ValueError, match=r"X must have shape \(N, 3\)"):
        cam.project(np.zeros((4, 2)))
    with pytest.raises(ValueError, match=r"Xrel must have shape"):
        cam.project_relative(np.zeros(2))
    with pytest.raises(ValueError, match=r"Xr must have shape \(3,\)"):
        AffineCamera.relative(X0, np.zeros((30, 2)), Xr=[1.0, 2.0])
    with pytest.raises(ValueError, match="X must hold at least one point"):
        AffineCamera.relative(np.zeros((0, 3)), np.zeros((0, 2)))


def test_affine_matrix_rejects_reference_behind_camera():
    with pytest.raises(ValueError, match=r"Xbar must lie in front of the camera \(zbar_c = r3 Xbar \+ tz > 0\)"):
        affine_matrix(CAM.W, R0, T0, 2 * CAM.center)


def test_read_only_and_repr():
    cam = CAM.affine_camera("orthographic")
    with pytest.raises(ValueError, match="read-only"):
        cam.M[0, 0] = 1.0
    back = eval(repr(cam), {"AffineCamera": AffineCamera})
    np.testing.assert_array_equal(back.M, cam.M)
    np.testing.assert_array_equal(back.v, cam.v)

# -- hostile input: the adversarial QA's regression tests for this module (the cross-module input
# -- matrix is test_adversarial.py; the scene is reference.py's matrix scene) ------------------------


def test_affine_P_depth_row_is_checked_against_p34_not_the_pixel_scale():
    # Last row (1e-3, 0, 0, 10) under pixel rows of size 1e10 used to count as (0, 0, 0, 10): the
    # depth's dependence on x was dropped without a word.
    P = np.array([[1e10, 0, 0, 5.0], [0, 1e10, 0, 7.0], [1e-3, 0, 0, 10.0]])
    for call in (lambda: AffineCamera.from_P(P), lambda: approximations.project_affine_matrix(P, MATRIX_X)):
        with pytest.raises(ValueError, match=r"last row \(0, 0, 0, p34\)"):
            call()
    P[2, 0] = 1e-15  # rounding-level entries are still accepted
    np.testing.assert_allclose(AffineCamera.from_P(P).M, P[:2, :3] / 10.0)


@pytest.mark.parametrize("scale", [1e-200, 1e200])
def test_affine_fit_reports_rms_at_any_scale(scale):
    # The residuals were squared directly: rms came back 0.0 at 1e-200 and inf (with an overflow
    # warning) at 1e200, although the fit itself was fine.
    rng = np.random.default_rng(5)
    X = rng.normal(size=(9, 3))
    p = X @ np.array([[1.0, 2, 3], [-1, 0.5, 2]]).T + rng.normal(scale=1e-3, size=(9, 2))
    unit = AffineCamera.fit(X, p)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        scaled = AffineCamera.fit(X * scale, p * scale)
    np.testing.assert_allclose(scaled.M, unit.M, rtol=1e-10)
    np.testing.assert_allclose(scaled.rms / scale, unit.rms, rtol=1e-10)
