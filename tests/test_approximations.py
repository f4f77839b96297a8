"""Tests for camtheory.approximations: weak perspective, orthographic, scaled orthographic,
paraperspective (eqs. 11-15 and Szeliski 2.1.4), and how each approaches perspective."""

import re
import itertools
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from camtheory.approximations import (
    orthographic_matrix,
    paraperspective_matrix,
    project_affine_matrix,
    relative_depth_spread,
    scaled_orthographic_matrix,
    weak_perspective_matrix,
)
from camtheory.camera import Camera
from camtheory.frames import BehindCameraWarning

from reference import C0, F, LINEAR_MODELS, R0, ROW0, SX, SY, T_FAR, quaternions, reference_camera
from camtheory import affine, approximations
from camtheory.affine import AffineCamera
from reference import MATRIX_CAMERA, MATRIX_R, MATRIX_T, MATRIX_X, P_AFFINE

RNG = np.random.default_rng(11)
T0 = T_FAR
CAM = reference_camera(T0)
X0 = RNG.uniform(-1, 1, size=(30, 3))
CUBE = np.array(list(itertools.product([-1.0, 1.0], repeat=3)))  # centroid at the origin


def camera_coordinates(X):
    return X @ R0.T + T0


# -- weak perspective, eqs. 11-13 ---------------------------------------------------------


def test_eq11_default_reference_depth_is_the_centroid_depth():
    zbar = R0[2] @ X0.mean(axis=0) + T0[2]
    expected = weak_perspective_matrix(CAM.W, R0, T0, zbar)
    np.testing.assert_allclose(CAM.projection_matrix("weak_perspective", X0), expected)
    np.testing.assert_allclose(CAM.projection_matrix("weak_perspective", Xbar=X0.mean(axis=0)), expected)


def test_eq12_eq13_entries_written_out():
    zbar = 17.0
    r1, r2, _ = R0
    tx, ty, _ = T0
    expected = np.array(
        [
            [*(F * SX * r1), F * SX * tx + C0 * zbar],
            [*(F * SY * r2), F * SY * ty + ROW0 * zbar],
            [0, 0, 0, zbar],
        ]
    )
    np.testing.assert_allclose(weak_perspective_matrix(CAM.W, R0, T0, zbar), expected, rtol=1e-14, atol=1e-12)
    np.testing.assert_allclose(CAM.projection_matrix("weak_perspective", zbar=zbar), expected, rtol=1e-14, atol=1e-12)


def test_weak_perspective_is_one_common_scale_f_over_zbar():
    zbar = 19.0
    Xc = camera_coordinates(X0)
    expected = (F / zbar) * Xc[:, :2] * [SX, SY] + [C0, ROW0]
    np.testing.assert_allclose(CAM.project(X0, "weak_perspective", zbar=zbar), expected, rtol=1e-13)


def test_weak_perspective_is_exact_for_a_plane_parallel_to_the_image():
    # Points with one common depth zc: replacing zc by zbar changes nothing.
    Xc = np.column_stack([RNG.uniform(-2, 2, size=(10, 2)), np.full(10, 15.0)])
    X = (Xc - T0) @ R0  # R^T (Xc - T) for each row
    np.testing.assert_allclose(CAM.project(X, "weak_perspective"), CAM.project(X), rtol=1e-13)


# -- orthographic, eqs. 14-15 -------------------------------------------------------------


def test_eq15_entries_and_u_equals_xc():
    r1, r2, _ = R0
    tx, ty, _ = T0
    expected = np.array([[*(SX * r1), C0 + SX * tx], [*(SY * r2), ROW0 + SY * ty], [0, 0, 0, 1]])
    np.testing.assert_allclose(orthographic_matrix(SX, SY, C0, ROW0, R0, T0), expected, rtol=1e-14)
    Xc = camera_coordinates(X0)
    np.testing.assert_allclose(CAM.project(X0, "orthographic"), Xc[:, :2] * [SX, SY] + [C0, ROW0], rtol=1e-13)


def test_eq14_orthographic_is_weak_perspective_with_f_over_zbar_one():
    P_weak = CAM.projection_matrix("weak_perspective", zbar=F)
    np.testing.assert_allclose(F * CAM.projection_matrix("orthographic"), P_weak, rtol=1e-13)
    np.testing.assert_allclose(CAM.project(X0, "orthographic"), CAM.project(X0, "weak_perspective", zbar=F), rtol=1e-13)


def test_orthographic_ignores_depth():
    moved = X0 + 5.0 * R0[2]  # shift every point along the optical axis
    np.testing.assert_allclose(CAM.project(moved, "orthographic"), CAM.project(X0, "orthographic"), rtol=1e-13)
    assert not np.allclose(CAM.project(moved), CAM.project(X0))


# -- scaled orthographic ------------------------------------------------------------------


def test_scaled_orthographic_scales_the_whole_camera_point():
    s = 0.37
    Xc = camera_coordinates(X0)
    expected = s * Xc[:, :2] * [SX, SY] + [C0, ROW0]  # s (R X + T), translation scaled too
    np.testing.assert_allclose(CAM.project(X0, "scaled_orthographic", s=s), expected, rtol=1e-13)
    P = scaled_orthographic_matrix(SX, SY, C0, ROW0, R0, T0, s)
    assert P[0, 3] == pytest.approx(s * SX * T0[0] + C0)
    np.testing.assert_array_equal(P[2], [0, 0, 0, 1])


def test_scaled_orthographic_special_cases():
    np.testing.assert_allclose(
        scaled_orthographic_matrix(SX, SY, C0, ROW0, R0, T0, 1.0), orthographic_matrix(SX, SY, C0, ROW0, R0, T0)
    )
    # Default s = f / zbar: the same image as weak perspective, for every way of giving zbar.
    np.testing.assert_allclose(CAM.project(X0, "scaled_orthographic"), CAM.project(X0, "weak_perspective"), rtol=1e-13)
    np.testing.assert_allclose(
        CAM.project(X0, "scaled_orthographic", zbar=13.0), CAM.project(X0, "weak_perspective", zbar=13.0), rtol=1e-13
    )
    Xbar = np.array([0.5, 0.5, 0.5])
    np.testing.assert_allclose(
        CAM.project(X0, "scaled_orthographic", Xbar=Xbar), CAM.project(X0, "weak_perspective", Xbar=Xbar), rtol=1e-13
    )


# -- paraperspective ----------------------------------------------------------------------


def test_paraperspective_is_exact_at_the_reference_point():
    Xbar = np.array([0.3, -0.2, 0.4])
    np.testing.assert_allclose(CAM.project(Xbar, "paraperspective"), CAM.project(Xbar), rtol=1e-14)
    np.testing.assert_array_equal(paraperspective_matrix(CAM.W, R0, T0, Xbar)[2], [0, 0, 0, 1])


def test_paraperspective_jacobian_equals_finite_differences_of_perspective():
    Xbar = np.array([0.3, -0.2, 0.4])
    J = paraperspective_matrix(CAM.W, R0, T0, Xbar)[:2, :3]
    h = 1e-4
    steps = h * np.eye(3)
    central = (CAM.project(Xbar + steps) - CAM.project(Xbar - steps)) / (2 * h)  # row k: d(c, r)/dx_k
    np.testing.assert_allclose(J, central.T, rtol=1e-7)


def test_paraperspective_is_oblique_projection_then_weak_perspective():
    # Szeliski's construction: slide each point along the direction of the ray through the
    # reference point onto the plane zc = zbar_c, then project that plane with f / zbar_c.
    Xbar = X0.mean(axis=0)
    Xc = camera_coordinates(X0)
    Xbar_c = camera_coordinates(Xbar)
    zbar = Xbar_c[2]
    on_plane = Xc - np.outer(Xc[:, 2] - zbar, Xbar_c / zbar)
    expected = (F / zbar) * on_plane[:, :2] * [SX, SY] + [C0, ROW0]
    np.testing.assert_allclose(CAM.project(X0, "paraperspective"), expected, rtol=1e-12)


def test_paraperspective_beats_weak_perspective_off_axis():
    X = 3.0 * R0[0] + 0.5 * X0  # an object well off the optical axis
    err = {m: np.abs(CAM.project(X, m) - CAM.project(X)).max() for m in ("weak_perspective", "paraperspective")}
    assert err["paraperspective"] < 0.2 * err["weak_perspective"]


# -- agreement with perspective as the depth spread vanishes ------------------------------


def scene(q, zbar, a, b, f, sx, sy):
    """A camera and a cube of corners about a centroid at camera coordinates (a zbar, b zbar, zbar)."""
    R = Rotation.from_quat(q).as_matrix()
    T = np.array([0.3, -0.2, 0.1 * zbar])
    cam = Camera(f, sx, sy, 250.0, 200.0, R, T)
    Xbar_c = np.array([a * zbar, b * zbar, zbar])
    Xbar = R.T @ (Xbar_c - T)
    return cam, Xbar, Xbar_c


def max_error(cam, X, model):
    return np.abs(cam.project(X, model) - cam.project(X)).max()


scene_args = dict(
    q=quaternions,
    zbar=st.floats(5, 50),
    a=st.floats(0.1, 0.5) | st.floats(-0.5, -0.1),
    b=st.floats(-0.5, 0.5),
    f=st.floats(1, 50),
    sx=st.floats(10, 1e3),
    sy=st.floats(10, 1e3),
)


@settings(max_examples=60, deadline=None)
@given(**scene_args)
def test_error_orders_linear_for_weak_quadratic_for_paraperspective(q, zbar, a, b, f, sx, sy):
    cam, Xbar, Xbar_c = scene(q, zbar, a, b, f, sx, sy)
    e1, e2 = 1e-3 * zbar, 1e-4 * zbar  # depth spreads, dz / zbar = 1e-3 and 1e-4
    weak = [max_error(cam, Xbar + e * CUBE, "weak_perspective") for e in (e1, e2)]
    para = [max_error(cam, Xbar + e * CUBE, "paraperspective") for e in (e1, e2)]
    assert 0.09 < weak[1] / weak[0] < 0.11  # tenfold smaller spread, tenfold smaller error
    assert 0.005 < para[1] / para[0] < 0.02  # ... hundredfold smaller error

    # Leading term: c_persp - c_weak = -f sx xbar_c dz / zbar^2 (and likewise for r).
    dz = e2 * CUBE @ cam.R[2]
    lead = np.abs(np.outer(dz, [f * sx * Xbar_c[0], f * sy * Xbar_c[1]])).max() / zbar**2
    assert weak[1] == pytest.approx(lead, rel=0.02)


@settings(max_examples=30, deadline=None)
@given(**scene_args)
def test_every_linear_model_converges_to_perspective(q, zbar, a, b, f, sx, sy):
    cam, Xbar, _ = scene(q, zbar, a, b, f, sx, sy)
    spreads = zbar * np.array([1e-1, 1e-2, 1e-3, 1e-4])
    for model in ("weak_perspective", "scaled_orthographic", "paraperspective", "affine"):
        err = [max_error(cam, Xbar + e * CUBE, model) for e in spreads]
        assert all(later < earlier for earlier, later in zip(err, err[1:])), (model, err)
        # At dz / zbar = 1e-4 the error is a tiny fraction of the image scale f s (pixels per
        # unit of xc / zc). Not of the object's image size: for weak perspective off axis both
        # shrink linearly with the spread, so their ratio tends to a constant.
        assert err[-1] < 1e-3 * f * max(sx, sy)


def test_orthographic_is_exact_only_for_an_object_at_depth_f():
    # u = xc requires f / zc = 1: a flat object in the plane zc = f.
    Xc = np.column_stack([RNG.uniform(-1, 1, size=(10, 2)), np.full(10, F)])
    X = (Xc - T0) @ R0
    np.testing.assert_allclose(CAM.project(X, "orthographic"), CAM.project(X), rtol=1e-13)
    Xc[:, 2] = 4 * F
    X = (Xc - T0) @ R0
    assert not np.allclose(CAM.project(X, "orthographic"), CAM.project(X))


# -- the centroid -------------------------------------------------------------------------


@settings(max_examples=50, deadline=None)
@given(
    X=st.lists(st.lists(st.floats(-1, 1), min_size=3, max_size=3), min_size=2, max_size=12),
    model=st.sampled_from(LINEAR_MODELS),
)
def test_centroid_is_preserved_by_every_linear_model(X, model):
    X = np.array(X)
    Xbar = X.mean(axis=0)
    P = CAM.projection_matrix(model, X)
    images = CAM.project(X, model)
    if model == "affine":  # eq. 17 acts on coordinates relative to the centroid
        image_of_centroid = project_affine_matrix(P, np.zeros(3))
    else:
        image_of_centroid = project_affine_matrix(P, Xbar)
    np.testing.assert_allclose(image_of_centroid[0], images.mean(axis=0), rtol=1e-12, atol=1e-9)


def test_perspective_does_not_preserve_the_centroid():
    X = np.array([[0.0, 0.0, -15.0], [3.0, 0.0, 10.0]])  # depths 5 and 30: very unequal
    cam = Camera(F, SX, SY, C0, ROW0, np.eye(3), T0)
    gap = np.abs(cam.project(X.mean(axis=0))[0] - cam.project(X).mean(axis=0)).max()
    assert gap > 10.0


# -- depth rules under the linear models --------------------------------------------------


def test_linear_models_report_true_depth():
    X = np.vstack([X0[:3], [2 * CAM.center], [CAM.center + R0[0]]])  # one behind, one on the camera plane
    for model in LINEAR_MODELS:
        # A reference in front of the camera: the object's points, not the stray two.
        kwargs = {} if model == "orthographic" else {"Xbar": X0.mean(axis=0)}
        with pytest.warns(BehindCameraWarning, match=r"2 of 5") as record:
            p = CAM.project(X, model, **kwargs)
        assert record[0].filename == __file__
        assert np.all(np.isfinite(p))
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            p_masked, in_front = CAM.project(X, model, return_mask=True, **kwargs)
        np.testing.assert_array_equal(in_front, [True, True, True, False, False])
        np.testing.assert_array_equal(p_masked, p)


# -- bad input ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "zbar, match", [(0.0, "zbar must be positive"), (-3.0, "zbar must be positive"), (np.nan, "zbar must be finite")]
)
def test_bad_reference_depth(zbar, match):
    with pytest.raises(ValueError, match=match):
        weak_perspective_matrix(CAM.W, R0, T0, zbar)
    with pytest.raises(ValueError, match=match):
        CAM.project(X0, "weak_perspective", zbar=zbar)
    with pytest.raises(ValueError, match=match):
        CAM.project(X0, "scaled_orthographic", zbar=zbar)


def test_reference_behind_the_camera_raises():
    behind = 2 * CAM.center
    for model in ("weak_perspective", "scaled_orthographic"):
        with pytest.raises(ValueError, match="must lie in front of the camera"):
            CAM.project(X0, model, Xbar=behind)
    with pytest.raises(ValueError, match="Xbar must lie in front of the camera"):
        paraperspective_matrix(CAM.W, R0, T0, behind)


@pytest.mark.parametrize("s, match", [(0.0, "s must be nonzero"), (np.inf, "s must be finite")])
def test_bad_scale(s, match):
    with pytest.raises(ValueError, match=match):
        CAM.project(X0, "scaled_orthographic", s=s)


@pytest.mark.parametrize(
    "W, match",
    [
        (np.diag([1.0, 1.0, 2.0]), "intrinsic matrix"),
        (np.array([[1.0, 0, 0], [0.5, 1, 0], [0, 0, 1]]), "intrinsic matrix"),
        (np.diag([0.0, 1.0, 1.0]), r"W is singular: W\[0, 0\] = f sx"),
        (np.eye(4), r"W must have shape \(3, 3\)"),
    ],
)
def test_bad_intrinsic_matrix(W, match):
    with pytest.raises(ValueError, match=match):
        weak_perspective_matrix(W, R0, T0, 10.0)
    with pytest.raises(ValueError, match=match):
        paraperspective_matrix(W, R0, T0, np.zeros(3))


def test_bad_pose_and_reference_point():
    with pytest.raises(ValueError, match="R must be orthonormal"):
        orthographic_matrix(SX, SY, C0, ROW0, 2 * R0, T0)
    with pytest.raises(ValueError, match=r"Xbar must have shape \(3,\)"):
        paraperspective_matrix(CAM.W, R0, T0, np.zeros((1, 3)))
    with pytest.raises(ValueError, match=r"Xbar must have shape \(3,\)"):
        CAM.project(X0, "paraperspective", Xbar=[1.0, 2.0])
    with pytest.raises(ValueError, match="sx must be nonzero"):
        orthographic_matrix(0.0, SY, C0, ROW0, R0, T0)


def test_project_affine_matrix_rejects_a_perspective_matrix():
    with pytest.raises(ValueError, match=r"last row \(0, 0, 0, p34\)"):
        project_affine_matrix(CAM.P, X0)


# -- the depth spread the rules are stated in ----------------------------------------------


def test_relative_depth_spread_of_a_box_on_the_axis():
    cam = Camera(1.0, 100, 100, 0, 0, np.eye(3), [0, 0, 10])
    X = np.array([[0, 0, -1.0], [0, 0, 1.0], [1, 1, 0.5], [-1, -1, -0.5]])  # centroid at depth 10
    assert relative_depth_spread(cam, X) == pytest.approx(0.1)

# -- hostile input: the adversarial QA's regression tests for this module (the cross-module input
# -- matrix is test_adversarial.py; the scene is reference.py's matrix scene) ------------------------


@pytest.mark.parametrize("W", [
    np.array([[1e13, 0, 0], [0, 1e13, 0], [0, 0, 1.5]]),
    np.array([[1e13, 0, 0], [0, 1e13, 0], [1e-3, 0, 1.0]]),
    np.array([[1e13, 0, 0], [1e3, 1e13, 0], [0, 0, 1.0]]),
], ids=["W22_not_1", "W20_not_0", "W10_not_0"])
def test_intrinsic_matrix_structure_is_checked_whatever_the_pixel_scale(W):
    # The tolerance was relative to max|W|, so with f sx = 1e13 a last row (0, 0, 1.5) passed and the
    # approximation matrices silently used a wrong W.
    for call in (lambda: approximations.weak_perspective_matrix(W, MATRIX_R, MATRIX_T, 6.0),
                 lambda: approximations.paraperspective_matrix(W, MATRIX_R, MATRIX_T, [0, 0, 0]),
                 lambda: affine.affine_matrix(W, MATRIX_R, MATRIX_T, [0, 0, 0])):
        with pytest.raises(ValueError, match="W must be an intrinsic matrix"):
            call()
    W_ok = W.copy()
    W_ok[1, 0] = W_ok[2, 0] = 0.0
    W_ok[2, 2] = 1.0
    approximations.weak_perspective_matrix(W_ok, MATRIX_R, MATRIX_T, 6.0)


@pytest.mark.parametrize("call, name", [
    (lambda: AffineCamera(np.full((2, 3), 1e300), [0, 0]).project([[1e10, 0, 0]]), "X"),
    (lambda: AffineCamera(np.full((2, 3), 1e300), [0, 0]).project_relative([[1e10, 0, 0]]), "Xrel"),
    (lambda: AffineCamera.from_P([[1e300, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 1e-300]]), "P"),
    (lambda: approximations.project_affine_matrix(P_AFFINE, MATRIX_X * 1e307), "X"),
    (lambda: approximations.weak_perspective_matrix(MATRIX_CAMERA.W, MATRIX_R, MATRIX_T * 1e307, 6.0), "W, T and zbar"),
    (lambda: approximations.scaled_orthographic_matrix(SX, SY, C0, ROW0, MATRIX_R, MATRIX_T, 1e307), "sx, sy, T and s"),
    (lambda: affine.affine_matrix(MATRIX_CAMERA.W, MATRIX_R, MATRIX_T * 1e306, [0, 0, 0]), "W, T and Xbar"),
], ids=["project", "project_relative", "from_P", "project_affine_matrix", "weak_perspective_matrix",
        "scaled_orthographic_matrix", "affine_matrix"])
def test_linear_model_overflow_raises_instead_of_returning_inf(call, name):
    with pytest.raises(ValueError, match=rf"{re.escape(name)} must be small enough for .* to fit in float64"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            call()
