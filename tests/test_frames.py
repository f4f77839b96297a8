"""Tests for camtheory.frames: eqs. 1-4 and the collinearity equations."""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import camtheory
from camtheory.camera import Camera
from camtheory.frames import (
    ZERO_DEPTH_RTOL,
    BehindCameraWarning,
    camera_to_image,
    collinearity,
    image_to_pixel,
    look_at,
    object_to_camera,
    pixel_to_image,
)
from camtheory.rotations import rotation_difference

import reference
from reference import C0, F, R0, ROW0, SX, SY, T_NEAR, quaternions

RNG = np.random.default_rng(20240601)
T0 = T_NEAR

finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)


def points_in_front(n=20):
    return reference.points_in_front(RNG, n, R0, T0)


# -- eq. 1 and eq. 2 ----------------------------------------------------------------------


def test_eq1_object_to_camera_is_R_X_plus_T_point_by_point():
    X = points_in_front()
    Xc = object_to_camera(X, R0, T0)
    for x, xc in zip(X, Xc):
        np.testing.assert_allclose(xc, R0 @ x + T0, rtol=0, atol=1e-14)


def test_eq2_entries_written_out():
    X = points_in_front()
    Xc = object_to_camera(X, R0, T0)
    x, y, z = X.T
    (r11, r12, r13), (r21, r22, r23), (r31, r32, r33) = R0
    tx, ty, tz = T0
    np.testing.assert_allclose(Xc[:, 0], r11 * x + r12 * y + r13 * z + tx, atol=1e-14)
    np.testing.assert_allclose(Xc[:, 1], r21 * x + r22 * y + r23 * z + ty, atol=1e-14)
    np.testing.assert_allclose(Xc[:, 2], r31 * x + r32 * y + r33 * z + tz, atol=1e-14)


def test_object_origin_lands_on_T_and_single_point_shape():
    out = object_to_camera([0.0, 0.0, 0.0], R0, T0)
    assert out.shape == (1, 3)
    np.testing.assert_array_equal(out[0], T0)


# -- eq. 3 --------------------------------------------------------------------------------


def test_eq3_image_point_scaled_by_lambda_gives_camera_point():
    Xc = object_to_camera(points_in_front(), R0, T0)
    U = camera_to_image(Xc, F)
    lam = Xc[:, 2] / F  # eq. 3: Xc = lambda (u, v, f)
    np.testing.assert_allclose(lam[:, None] * np.column_stack([U, np.full(len(U), F)]), Xc, rtol=1e-14)


def test_eq3_known_value():
    # A point 2 units right, 1 down, 10 deep, seen with f = 5: u = 1, v = 0.5.
    np.testing.assert_allclose(camera_to_image([2.0, 1.0, 10.0], 5.0), [[1.0, 0.5]])


def test_negative_f_gives_the_inverted_physical_image():
    Xc = object_to_camera(points_in_front(), R0, T0)
    np.testing.assert_allclose(camera_to_image(Xc, -F), -camera_to_image(Xc, F))


# -- eq. 4 --------------------------------------------------------------------------------


def test_eq4_pixel_is_scaled_and_shifted():
    U = RNG.normal(size=(7, 2))
    p = image_to_pixel(U, SX, SY, C0, ROW0)
    np.testing.assert_allclose(p[:, 0], SX * U[:, 0] + C0)
    np.testing.assert_allclose(p[:, 1], SY * U[:, 1] + ROW0)


def test_principal_point_is_the_image_of_the_optical_axis():
    U = camera_to_image([0.0, 0.0, 3.0], F)
    np.testing.assert_allclose(image_to_pixel(U, SX, SY, C0, ROW0), [[C0, ROW0]])


@settings(max_examples=100, deadline=None)
@given(u=finite, v=finite, sx=st.floats(0.1, 1e3), sy=st.floats(-1e3, -0.1), c0=finite, r0=finite)
def test_pixel_to_image_inverts_image_to_pixel(u, v, sx, sy, c0, r0):
    U = np.array([[u, v]])
    back = pixel_to_image(image_to_pixel(U, sx, sy, c0, r0), sx, sy, c0, r0)
    np.testing.assert_allclose(back, U, rtol=1e-9, atol=1e-9 * (1 + abs(c0) + abs(r0)))


# -- collinearity -------------------------------------------------------------------------


def test_collinearity_equals_the_chain_of_eqs_1_to_4():
    X = points_in_front(50)
    chain = image_to_pixel(camera_to_image(object_to_camera(X, R0, T0), F), SX, SY, C0, ROW0)
    np.testing.assert_allclose(collinearity(X, F, SX, SY, C0, ROW0, R0, T0), chain, rtol=1e-12)


@settings(max_examples=100, deadline=None)
@given(q=quaternions, X=st.lists(st.floats(-1, 1), min_size=3, max_size=3), tz=st.floats(3, 100))
def test_collinearity_matches_cv2_projectPoints(q, X, tz):
    cv2 = pytest.importorskip("cv2")
    rot = Rotation.from_quat(q)
    R = rot.as_matrix()
    T = np.array([0.3, -0.2, tz])
    K = np.array([[F * SX, 0, C0], [0, F * SY, ROW0], [0, 0, 1.0]])
    # rvec from scipy: cv2.Rodrigues(R) returns 0 for angles below 1e-5 and loses digits near pi.
    rvec = rot.as_rotvec()
    np.testing.assert_allclose(cv2.Rodrigues(rvec)[0], R, atol=1e-14)
    expected, _ = cv2.projectPoints(np.array([X], dtype=float), rvec, T, K, None)
    np.testing.assert_allclose(collinearity(X, F, SX, SY, C0, ROW0, R, T), expected[:, 0, :], rtol=1e-9)


# -- depth rules --------------------------------------------------------------------------


def test_behind_camera_warns_with_count_and_still_projects():
    Xc = np.array([[1.0, 2.0, 4.0], [1.0, 2.0, -4.0], [0.5, 0.5, -1.0]])
    with pytest.warns(BehindCameraWarning, match=r"2 of 3 point\(s\) lie behind") as record:
        U = camera_to_image(Xc, 2.0)
    # The warning points at the caller, not at camtheory's internals.
    assert record[0].filename == __file__
    np.testing.assert_allclose(U, [[0.5, 1.0], [-0.5, -1.0], [-1.0, -1.0]])


def test_return_mask_gives_in_front_and_no_warning():
    Xc = np.array([[1.0, 2.0, 4.0], [1.0, 2.0, -4.0]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        U, in_front = camera_to_image(Xc, 2.0, return_mask=True)
    np.testing.assert_array_equal(in_front, [True, False])
    np.testing.assert_allclose(U, [[0.5, 1.0], [-0.5, -1.0]])


def test_all_in_front_gives_no_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        camera_to_image(object_to_camera(points_in_front(), R0, T0), F)


def test_collinearity_behind_warning_and_mask():
    X = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, -20.0]])  # second point 14 units behind the camera
    R = np.eye(3)
    with pytest.warns(BehindCameraWarning, match=r"1 of 2"):
        collinearity(X, F, SX, SY, C0, ROW0, R, T0)
    _, in_front = collinearity(X, F, SX, SY, C0, ROW0, R, T0, return_mask=True)
    np.testing.assert_array_equal(in_front, [True, False])


def test_points_on_camera_plane_raise_with_count():
    Xc = np.array([[1.0, 1.0, 0.0], [1.0, 2.0, 3.0], [2.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match=r"Xc must not lie on the camera plane zc = 0 .*got 2 of 3 point\(s\) on it"):
        camera_to_image(Xc, 1.0)
    # return_mask does not turn the error into a mask: the image is at infinity.
    with pytest.raises(ValueError, match="camera plane"):
        camera_to_image(Xc, 1.0, return_mask=True)


def test_zero_depth_tolerance_is_relative_to_the_scene_scale():
    tiny = 0.1 * ZERO_DEPTH_RTOL
    with pytest.raises(ValueError, match="camera plane"):
        camera_to_image([[1.0, 1.0, tiny]], 1.0)
    # The same depth is well resolved in a scene a million times smaller.
    U = camera_to_image([[1e-6, 1e-6, tiny]], 1.0)
    np.testing.assert_allclose(U, [[1e-6 / tiny, 1e-6 / tiny]])


def test_collinearity_point_on_camera_plane_raises():
    # With R = I the camera plane is z = -tz.
    with pytest.raises(ValueError, match=r"X must not lie on the camera plane zc = 0 .*got 1 of 1 point\(s\) on it"):
        collinearity([0.5, 0.5, -T0[2]], F, SX, SY, C0, ROW0, np.eye(3), T0)


def test_warning_class_is_a_user_warning():
    assert issubclass(BehindCameraWarning, UserWarning)


@pytest.mark.skipif(not hasattr(camtheory, "BehindCameraWarning"), reason="not yet re-exported by camtheory/__init__.py")
def test_warning_is_re_exported_at_package_level():
    assert camtheory.BehindCameraWarning is BehindCameraWarning


# -- bad input ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "X, match",
    [
        (np.zeros((4, 2)), r"X must have shape \(N, 3\)"),
        (np.zeros((2, 3, 1)), r"X must have shape"),
        ([[0.0, np.nan, 1.0]], "X must be finite"),
        ([["a", "b", "c"]], "X must be numeric"),
    ],
)
def test_object_to_camera_rejects_bad_points(X, match):
    with pytest.raises(ValueError, match=match):
        object_to_camera(X, R0, T0)


@pytest.mark.parametrize(
    "R, match",
    [
        (2 * np.eye(3), "R must be orthonormal"),
        (np.diag([1.0, 1.0, -1.0]), "determinant"),
        (np.eye(2), r"R must have shape \(3, 3\)"),
        (np.stack([np.eye(3)] * 2), r"R must have shape \(3, 3\)"),
        (np.full((3, 3), np.nan), "R must be finite"),
    ],
)
def test_rejects_bad_rotation(R, match):
    with pytest.raises(ValueError, match=match):
        object_to_camera(points_in_front(), R, T0)
    with pytest.raises(ValueError, match=match):
        collinearity(points_in_front(), F, SX, SY, C0, ROW0, R, T0)


@pytest.mark.parametrize("T", [np.zeros(2), np.zeros((1, 3)), [0.0, np.inf, 1.0]])
def test_rejects_bad_translation(T):
    with pytest.raises(ValueError, match="T must"):
        object_to_camera(points_in_front(), R0, T)


@pytest.mark.parametrize("f, match", [(0.0, "f must be nonzero"), (np.nan, "f must be finite"), ([1.0, 2.0], "f must be a scalar")])
def test_rejects_bad_f(f, match):
    with pytest.raises(ValueError, match=match):
        camera_to_image([[0.0, 0.0, 1.0]], f)
    with pytest.raises(ValueError, match=match):
        collinearity([[0.0, 0.0, 1.0]], f, SX, SY, C0, ROW0, R0, T0)


@pytest.mark.parametrize(
    "args, match",
    [
        ((0.0, SY, C0, ROW0), "sx must be nonzero"),
        ((SX, 0.0, C0, ROW0), "sy must be nonzero"),
        ((SX, SY, np.nan, ROW0), "c0 must be finite"),
        ((SX, SY, C0, np.inf), "r0 must be finite"),
    ],
)
def test_rejects_bad_pixel_parameters(args, match):
    with pytest.raises(ValueError, match=match):
        image_to_pixel([[0.0, 0.0]], *args)
    with pytest.raises(ValueError, match=match):
        pixel_to_image([[0.0, 0.0]], *args)


def test_rejects_bad_image_and_pixel_points():
    with pytest.raises(ValueError, match=r"U must have shape \(N, 2\)"):
        image_to_pixel(np.zeros((3, 3)), SX, SY, C0, ROW0)
    with pytest.raises(ValueError, match=r"p must have shape \(N, 2\)"):
        pixel_to_image(np.zeros(3), SX, SY, C0, ROW0)
    with pytest.raises(ValueError, match=r"Xc must have shape \(N, 3\)"):
        camera_to_image(np.zeros((3, 2)), F)


# -- look_at: the pose of a camera aimed at a point ----------------------------------------


def test_look_at_points_the_optical_axis_at_the_target():
    eye, target = np.array([3.0, -2.0, 1.5]), np.array([0.5, 0.4, 0.2])
    R, T = look_at(eye, target)
    cam = Camera(1.0, 500, 500, 100, 80, R, T)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)
    np.testing.assert_allclose(cam.center, eye, atol=1e-12)
    np.testing.assert_allclose(cam.project(target)[0], [100, 80], atol=1e-9)
    # "Up" in the world is up in the picture: smaller row.
    assert cam.project(target + [0, 0, 0.5])[0, 1] < 80
    # A roll turns the picture about the principal point and keeps the target on the axis.
    R2, T2 = look_at(eye, target, roll=0.3)
    np.testing.assert_allclose(Camera(1.0, 500, 500, 100, 80, R2, T2).project(target)[0], [100, 80], atol=1e-9)
    assert np.degrees(rotation_difference(R2, R)) == pytest.approx(np.degrees(0.3))


def test_look_at_rejects_degenerate_input():
    with pytest.raises(ValueError, match="eye and target must differ"):
        look_at([1, 2, 3], [1, 2, 3])
    with pytest.raises(ValueError, match="up must not be parallel"):
        look_at([0, 0, 5], [0, 0, 0], up=[0, 0, 1])
