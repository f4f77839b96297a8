"""Tests for camtheory.camera: W, M, P = W M (eqs. 5-10), decomposition, the Camera class."""

import warnings

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from camtheory.camera import (
    MODELS,
    Camera,
    decompose_projection_matrix,
    exterior_matrix,
    intrinsic_matrix,
    project_homogeneous,
)
from camtheory.frames import BehindCameraWarning, camera_to_image, collinearity, image_to_pixel, object_to_camera
from camtheory._numeric import BLOCK

import reference
from reference import C0, F, R0, ROW0, SX, SY, T_NEAR, quaternions, reference_camera
from camtheory import approximations, camera, rotations
from reference import MATRIX_CAMERA, MATRIX_R, MATRIX_T, MATRIX_X, P_AFFINE

RNG = np.random.default_rng(7)
T0 = T_NEAR
CAM = reference_camera(T0)

interior = st.tuples(
    st.floats(0.5, 50),  # f
    st.floats(10, 1e3),  # sx
    st.floats(10, 1e3),  # sy
    st.floats(-1e3, 1e3),  # c0
    st.floats(-1e3, 1e3),  # r0
)


def points_in_front(n=20):
    return reference.points_in_front(RNG, n, R0, T0)


def homogeneous(X):
    return np.column_stack([X, np.ones(len(X))])


# -- eqs. 5-8 -----------------------------------------------------------------------------


def test_eq5_lambda_times_image_point_is_diag_f_f_1_times_Xc():
    Xc = object_to_camera(points_in_front(), R0, T0)
    U = camera_to_image(Xc, F)
    lhs = Xc[:, 2:3] * np.column_stack([U, np.ones(len(U))])  # lambda = zc
    np.testing.assert_allclose(lhs, Xc @ np.diag([F, F, 1.0]).T, rtol=1e-14)


def test_eq6_homogeneous_quantisation_matrix():
    U = RNG.normal(size=(9, 2))
    Q = np.array([[SX, 0, C0], [0, SY, ROW0], [0, 0, 1.0]])
    out = np.column_stack([U, np.ones(len(U))]) @ Q.T
    np.testing.assert_array_equal(out[:, 2], 1.0)
    np.testing.assert_allclose(out[:, :2], image_to_pixel(U, SX, SY, C0, ROW0), rtol=1e-15)


def test_eq7_intrinsic_matrix_entries_and_action():
    W = intrinsic_matrix(F, SX, SY, C0, ROW0)
    np.testing.assert_array_equal(W, [[F * SX, 0, C0], [0, F * SY, ROW0], [0, 0, 1]])
    Xc = object_to_camera(points_in_front(), R0, T0)
    lam_p = Xc @ W.T
    np.testing.assert_allclose(lam_p[:, 2], Xc[:, 2])  # lambda = zc
    chain = image_to_pixel(camera_to_image(Xc, F), SX, SY, C0, ROW0)
    np.testing.assert_allclose(lam_p[:, :2] / lam_p[:, 2:], chain, rtol=1e-13)


def test_eq8_exterior_matrix_acts_like_eq1():
    M = exterior_matrix(R0, T0)
    assert M.shape == (3, 4)
    X = points_in_front()
    np.testing.assert_allclose(homogeneous(X) @ M.T, object_to_camera(X, R0, T0), atol=1e-14)


# -- eqs. 9-10 ----------------------------------------------------------------------------


def test_eq9_P_block_form_written_out():
    r1, r2, r3 = R0
    tx, ty, tz = T0
    expected = np.array(
        [
            [*(SX * F * r1 + C0 * r3), SX * F * tx + C0 * tz],
            [*(SY * F * r2 + ROW0 * r3), SY * F * ty + ROW0 * tz],
            [*r3, tz],
        ]
    )
    np.testing.assert_allclose(CAM.P, expected, rtol=1e-14, atol=1e-12)
    np.testing.assert_allclose(CAM.P, CAM.W @ CAM.M, rtol=1e-15)


def test_eq9_lambda_is_the_depth():
    X = points_in_front()
    np.testing.assert_allclose((homogeneous(X) @ CAM.P.T)[:, 2], CAM.depth(X), rtol=1e-14)


def test_eq10_point_dependent_matrix_gives_the_same_image():
    X = points_in_front(5)
    r1, r2, _ = R0
    tx, ty, _ = T0
    for x in X:
        zc = CAM.depth(x)[0]
        P10 = np.array(
            [[*(SX * F * r1), SX * F * tx + C0 * zc], [*(SY * F * r2), SY * F * ty + ROW0 * zc], [0, 0, 0, zc]]
        )
        lam_p = P10 @ np.append(x, 1.0)
        np.testing.assert_allclose(lam_p, CAM.P @ np.append(x, 1.0), rtol=1e-13)


@settings(max_examples=150, deadline=None)
@given(
    q=quaternions,
    params=interior,
    X=st.lists(st.lists(st.floats(-1, 1), min_size=3, max_size=3), min_size=1, max_size=5),
    tz=st.floats(2, 1e3),
)
def test_P_projection_equals_collinearity(q, params, X, tz):
    R = Rotation.from_quat(q).as_matrix()
    T = np.array([0.1, -0.3, tz])
    cam = Camera(*params, R, T)
    expected = collinearity(X, *params, R, T)
    np.testing.assert_allclose(cam.project(X), expected, rtol=1e-10, atol=1e-9)
    np.testing.assert_allclose(project_homogeneous(cam.P, X), expected, rtol=1e-10, atol=1e-9)


def test_matches_cv2_projectPoints():
    cv2 = pytest.importorskip("cv2")
    X = points_in_front(200)
    K = np.array([[F * SX, 0, C0], [0, F * SY, ROW0], [0, 0, 1.0]])
    rvec, _ = cv2.Rodrigues(R0)
    expected, _ = cv2.projectPoints(X, rvec, T0, K, None)
    np.testing.assert_allclose(CAM.project(X), expected[:, 0, :], rtol=1e-9)


def test_large_batch_equals_the_plain_formula():
    X = RNG.uniform(-1, 1, size=(100_000, 3))
    H = np.column_stack([X, np.ones(len(X))]) @ CAM.P.T
    np.testing.assert_allclose(CAM.project(X), H[:, :2] / H[:, 2:], rtol=1e-14)


def test_single_point_gives_one_row():
    assert CAM.project([0.1, 0.2, 0.3]).shape == (1, 2)
    assert project_homogeneous(CAM.P, [0.1, 0.2, 0.3]).shape == (1, 2)


# -- depth rules --------------------------------------------------------------------------


def test_project_warns_for_points_behind_camera():
    X = np.array([[0.0, 0.0, 0.0], CAM.center + 3 * (CAM.center - [0.0, 0.0, 0.0])])
    with pytest.warns(BehindCameraWarning, match=r"1 of 2") as record:
        CAM.project(X)
    assert record[0].filename == __file__
    with pytest.warns(BehindCameraWarning) as record:
        project_homogeneous(CAM.P, X)
    assert record[0].filename == __file__


def test_project_mask_and_no_warning():
    X = np.array([[0.0, 0.0, 0.0], 4 * CAM.center])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        p, in_front = CAM.project(X, return_mask=True)
    np.testing.assert_array_equal(in_front, [True, False])
    np.testing.assert_allclose(p, collinearity(X, F, SX, SY, C0, ROW0, R0, T0, return_mask=True)[0])


def test_negated_P_puts_everything_behind():
    X = points_in_front(4)
    p, in_front = project_homogeneous(-CAM.P, X, return_mask=True)
    assert not in_front.any()
    np.testing.assert_allclose(p, CAM.project(X))


def test_point_on_camera_plane_raises():
    # Points on the plane through the centre parallel to the image plane: zc = 0.
    on_plane = CAM.center + np.array([R0[0], R0[1]])
    with pytest.raises(ValueError, match=r"X must not lie on the camera plane zc = 0 .*got 2 of 2 point\(s\) on it"):
        CAM.project(on_plane)
    with pytest.raises(ValueError, match="camera plane"):
        project_homogeneous(CAM.P, on_plane, return_mask=True)


# -- decomposition ------------------------------------------------------------------------


@settings(max_examples=150, deadline=None)
@given(q=quaternions, params=interior, scale=st.floats(1e-3, 1e3), negative=st.booleans(), tz=st.floats(-50, 50))
def test_decomposition_round_trip_with_any_scale(q, params, scale, negative, tz):
    R = Rotation.from_quat(q).as_matrix()
    T = np.array([0.5, -2.0, tz])
    cam = Camera(*params, R, T)
    kappa = -scale if negative else scale
    W, R2, T2 = decompose_projection_matrix(kappa * cam.P)
    np.testing.assert_allclose(W, cam.W, rtol=1e-9, atol=1e-9 * np.abs(cam.W).max())
    np.testing.assert_allclose(R2, R, atol=1e-9)
    np.testing.assert_allclose(T2, T, rtol=1e-9, atol=1e-9 * (1 + np.abs(T).max()))
    assert np.linalg.det(R2) > 0


def test_decomposition_agrees_with_scipy_rq():
    # A general P with skew: compare the triangular factor with scipy's RQ, up to its sign convention.
    A = RNG.normal(size=(3, 3))
    P = np.hstack([A, RNG.normal(size=(3, 1))])
    d = decompose_projection_matrix(P)
    K, Q = scipy.linalg.rq(A)
    D = np.diag(np.sign(np.diag(K)))
    K, Q = K @ D, D @ Q
    sign = np.sign(np.linalg.det(Q))
    np.testing.assert_allclose(d.W, K / K[2, 2], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(d.R, sign * Q, atol=1e-12)
    np.testing.assert_allclose(d.skew, K[0, 1] / K[2, 2], rtol=1e-12)
    assert d.fsx > 0 and d.fsy > 0
    # The scale of P is recoverable from the stated formula.
    scale = P[2, :3] @ d.R[2]
    np.testing.assert_allclose(scale * d.W @ np.hstack([d.R, d.T[:, None]]), P, atol=1e-12)


def test_decomposition_exposes_interior_parameters():
    d = decompose_projection_matrix(2.5 * CAM.P)
    assert d.fsx == pytest.approx(F * SX) and d.fsy == pytest.approx(F * SY)
    assert d.c0 == pytest.approx(C0) and d.r0 == pytest.approx(ROW0)
    assert d.skew == pytest.approx(0, abs=1e-9)


def test_negative_f_decomposes_to_the_same_camera_turned_half_a_turn():
    neg = Camera(-F, SX, SY, C0, ROW0, R0, T0)
    back = Camera.from_P(neg.P, f=F)
    assert back.f * back.sx > 0 and back.f * back.sy > 0
    np.testing.assert_allclose(back.R, np.diag([-1.0, -1.0, 1.0]) @ R0, atol=1e-12)
    X = points_in_front()
    np.testing.assert_allclose(back.project(X), neg.project(X), rtol=1e-12)
    np.testing.assert_allclose(back.depth(X), neg.depth(X), rtol=1e-12)


def test_mirrored_camera_decomposes_with_negated_depths():
    mirror = Camera(F, -SX, SY, C0, ROW0, R0, T0)
    back = Camera.from_P(mirror.P, f=F)
    X = points_in_front()
    np.testing.assert_allclose(back.depth(X), -mirror.depth(X), rtol=1e-12)
    with pytest.warns(BehindCameraWarning):
        np.testing.assert_allclose(back.project(X), mirror.project(X), rtol=1e-12)


def test_from_P_recovers_camera_and_splits_with_f():
    back = Camera.from_P(-4.0 * CAM.P, f=F)
    for name in ("f", "sx", "sy", "c0", "r0"):
        assert getattr(back, name) == pytest.approx(getattr(CAM, name), rel=1e-12)
    np.testing.assert_allclose(back.R, R0, atol=1e-13)
    np.testing.assert_allclose(back.T, T0, atol=1e-12)


def test_from_P_rejects_skew():
    W = CAM.W.copy()
    W[0, 1] = 3.0
    with pytest.raises(ValueError, match=r"P must have no skew .*got W\[0, 1\] = 3"):
        Camera.from_P(W @ CAM.M)


@pytest.mark.parametrize(
    "P, match",
    [
        (np.hstack([np.ones((3, 3)), np.ones((3, 1))]), "invertible"),
        (np.zeros((3, 4)), "invertible"),
        (np.eye(3), r"P must have shape \(3, 4\)"),
        (np.full((3, 4), np.nan), "P must be finite"),
    ],
)
def test_decomposition_rejects_bad_P(P, match):
    with pytest.raises(ValueError, match=match):
        decompose_projection_matrix(P)


# -- Camera -------------------------------------------------------------------------------


def test_camera_properties_are_read_only():
    for name in ("f", "sx", "sy", "c0", "r0", "R", "T", "W", "M", "P"):
        with pytest.raises(AttributeError):
            setattr(CAM, name, 1.0)
    for name in ("R", "T", "W", "M", "P"):
        with pytest.raises(ValueError, match="read-only"):
            getattr(CAM, name)[0] = 0.0


def test_camera_does_not_alias_caller_arrays():
    R, T = R0.copy(), T0.copy()
    cam = Camera(F, SX, SY, C0, ROW0, R, T)
    T[2] = 100.0
    assert cam.T[2] == T0[2]


def test_center_is_the_camera_frame_origin():
    np.testing.assert_allclose(CAM.to_camera(CAM.center), [[0.0, 0.0, 0.0]], atol=1e-14)
    X = points_in_front()
    np.testing.assert_allclose(CAM.depth(X), CAM.to_camera(X)[:, 2], rtol=1e-14)


def test_repr_round_trips():
    back = eval(repr(CAM), {"Camera": Camera})
    np.testing.assert_array_equal(back.P, CAM.P)


def test_from_euler_uses_the_notes_frame_rotations():
    pytest.importorskip("camtheory.rotations")
    angles = (0.3, -0.5, 1.1)
    cam = Camera.from_euler(F, SX, SY, C0, ROW0, *angles, T0)
    expected = Rotation.from_euler("xyz", angles).inv().as_matrix()
    np.testing.assert_allclose(cam.R, expected, atol=1e-14)


def test_perspective_projection_matrix_is_P():
    np.testing.assert_array_equal(CAM.projection_matrix(), CAM.P)
    np.testing.assert_array_equal(CAM.projection_matrix("perspective"), CAM.P)


def test_unknown_model_lists_the_valid_ones():
    for call in (lambda: CAM.project([0, 0, 0], "fisheye"), lambda: CAM.projection_matrix("fisheye")):
        with pytest.raises(ValueError, match="model must be one of perspective, weak_perspective"):
            call()


@pytest.mark.parametrize("model", ["weak_perspective", "scaled_orthographic", "paraperspective", "affine"])
def test_missing_reference_point_raises(model):
    with pytest.raises(ValueError, match=f"X or a reference must be given for model '{model}', which needs a reference"):
        CAM.projection_matrix(model)
    with pytest.raises(ValueError, match="X must hold at least one point"):
        CAM.projection_matrix(model, np.zeros((0, 3)))


@pytest.mark.parametrize("model", MODELS)
def test_project_refuses_missing_points_even_with_a_reference(model):
    # projection_matrix takes X as optional; project does not, whatever reference is given
    references = {"weak_perspective": {"zbar": 5.0}, "scaled_orthographic": {"s": 0.2},
                  "paraperspective": {"Xbar": [0, 0, 0]}, "affine": {"Xbar": [0, 0, 0]}}
    for kwargs in ({}, references.get(model, {})):
        with pytest.raises(ValueError, match="X must be numeric \\(real numbers\\), got None"):
            CAM.project(None, model, **kwargs)


@pytest.mark.parametrize(
    "model, kwargs, match",
    [
        ("perspective", {"zbar": 5.0}, "does not use zbar"),
        ("orthographic", {"Xbar": [0, 0, 0]}, "does not use Xbar"),
        ("affine", {"zbar": 5.0}, "does not use zbar"),
        ("paraperspective", {"s": 2.0}, "does not use s"),
        ("weak_perspective", {"zbar": 5.0, "Xbar": [0, 0, 0]}, "at most one"),
    ],
)
def test_unused_or_conflicting_references_raise(model, kwargs, match):
    with pytest.raises(ValueError, match=match):
        CAM.projection_matrix(model, **kwargs)
    with pytest.raises(ValueError, match=match):
        CAM.project(points_in_front(), model, **kwargs)


def test_models_constant():
    assert MODELS[0] == "perspective" and len(set(MODELS)) == 6



# -- each argument checked once -------------------------------------------------------------------
# The camera's W, R and T are checked when it is made, X and the references once per call: the
# chapter formulas and eq. 9 that Camera calls take them through check=False.

_POSE_CHECKS = ("as_pose", "as_intrinsic", "as_camera_matrix", "as_rotation", "as_interior")


def _refuse_pose_checks(monkeypatch):
    """Make every check of W, R, T and P fail, in each module Camera reaches."""
    from camtheory import affine, frames

    def refuse(*args, **kwargs):
        raise AssertionError("checked again: W, R, T and P were checked when the camera was made")

    for module in (camera, approximations, affine, frames):
        for name in _POSE_CHECKS:
            if hasattr(module, name):
                monkeypatch.setattr(module, name, refuse)


@pytest.mark.parametrize("model", MODELS)
def test_project_does_not_check_the_camera_again(model, monkeypatch):
    X = points_in_front()
    expected = CAM.project(X, model)
    matrix = CAM.projection_matrix(model, X)
    _refuse_pose_checks(monkeypatch)
    np.testing.assert_array_equal(CAM.project(X, model), expected)
    np.testing.assert_array_equal(CAM.projection_matrix(model, X), matrix)
    np.testing.assert_array_equal(CAM.to_camera(X), X @ CAM.R.T + CAM.T)


@pytest.mark.parametrize("model", MODELS)
def test_project_checks_X_once(model, calls_of):
    calls = calls_of(camera, "as_points")
    CAM.project(points_in_front(), model)
    assert [args[1] for args in calls] == ["X"]


def test_camera_checks_its_interior_parameters_once(calls_of):
    calls = calls_of(camera, "as_interior")
    Camera(F, SX, SY, C0, ROW0, R0, T0)
    assert len(calls) == 1


@pytest.mark.parametrize(
    "function, args",
    [
        (approximations.weak_perspective_matrix, (CAM.W, CAM.R, CAM.T, 5.5)),
        (approximations.orthographic_matrix, (SX, SY, C0, ROW0, CAM.R, CAM.T)),
        (approximations.scaled_orthographic_matrix, (SX, SY, C0, ROW0, CAM.R, CAM.T, 0.01)),
        (approximations.paraperspective_matrix, (CAM.W, CAM.R, CAM.T, np.array([0.1, 0.2, 0.3]))),
        (camera.affine_matrix, (CAM.W, CAM.R, CAM.T, np.array([0.1, 0.2, 0.3]))),
    ],
    ids=lambda a: getattr(a, "__name__", ""),
)
def test_unchecked_formula_is_the_same_formula(function, args):
    np.testing.assert_array_equal(function(*args, check=False), function(*args))


def test_unchecked_eq9_is_the_same_formula():
    X = points_in_front()
    for depth in (None, CAM.M[2]):
        checked = project_homogeneous(CAM.P, X, True, depth=depth)
        unchecked = project_homogeneous(CAM.P, X, True, depth=depth, check=False)
        for a, b in zip(checked, unchecked):
            np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("reference, match", [
    (dict(zbar=-1.0), "zbar must be positive"),
    (dict(zbar="far"), "zbar must be"),
    (dict(Xbar=[0, 0]), r"Xbar must have shape \(3,\)"),
    (dict(Xbar=[0, 0, -99.0]), "Xbar"),
])
def test_given_reference_is_still_checked(reference, match):
    model = "weak_perspective" if "zbar" in reference else "paraperspective"
    with pytest.raises(ValueError, match=match):
        CAM.project(points_in_front(), model, **reference)
    with pytest.raises(ValueError, match=match):
        CAM.projection_matrix(model, **reference)


# -- bad input ----------------------------------------------------------------------------


@pytest.mark.parametrize("name, index", [("f", 0), ("sx", 1), ("sy", 2)])
def test_singular_W_names_the_parameter(name, index):
    args = [F, SX, SY, C0, ROW0]
    args[index] = 0.0
    with pytest.raises(ValueError, match=f"{name} must be nonzero: det W"):
        intrinsic_matrix(*args)
    with pytest.raises(ValueError, match=f"{name} must be nonzero"):
        Camera(*args, R0, T0)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"f": np.nan}, "f must be finite"),
        ({"c0": "x"}, "c0 must be numeric"),
        ({"R": 1.01 * R0}, "R must be orthonormal"),
        ({"R": -R0}, "determinant"),
        ({"T": [1.0, 2.0]}, r"T must have shape \(3,\)"),
    ],
)
def test_camera_rejects_bad_parameters(kwargs, match):
    args = {"f": F, "sx": SX, "sy": SY, "c0": C0, "r0": ROW0, "R": R0, "T": T0} | kwargs
    with pytest.raises(ValueError, match=match):
        Camera(**args)


@pytest.mark.parametrize("X, match", [(np.zeros((3, 4)), "X must have shape"), ([[np.inf, 0, 0]], "X must be finite")])
def test_project_rejects_bad_points(X, match):
    with pytest.raises(ValueError, match=match):
        CAM.project(X)
    with pytest.raises(ValueError, match=match):
        project_homogeneous(CAM.P, X)


def test_project_homogeneous_rejects_bad_P():
    with pytest.raises(ValueError, match=r"P must have shape \(3, 4\)"):
        project_homogeneous(np.eye(4), [0, 0, 1])


def test_from_P_rejects_zero_f():
    with pytest.raises(ValueError, match="f must be nonzero"):
        Camera.from_P(CAM.P, f=0.0)


@pytest.mark.parametrize("skew_rtol, match", [(None, "skew_rtol must be numeric"), ("1e-9", "skew_rtol must be numeric"),
                                              (np.nan, "skew_rtol must be finite"), (-1e-9, "skew_rtol must be >= 0")])
def test_from_P_rejects_bad_skew_rtol(skew_rtol, match):
    # It used to reach a bare comparison: TypeError for None or text, and NaN accepted every skew.
    with pytest.raises(ValueError, match=match):
        Camera.from_P(CAM.P, f=F, skew_rtol=skew_rtol)


@pytest.mark.parametrize("name", ["omega", "phi", "kappa"])
def test_from_euler_rejects_array_angles_naming_them(name):
    # Arrays made a batch of rotations and the error blamed R, an argument the caller never passed.
    angles = dict(omega=0.1, phi=0.2, kappa=0.3)
    angles[name] = [0.1, 0.2]
    with pytest.raises(ValueError, match=rf"{name} must be a scalar, got shape \(2,\)"):
        Camera.from_euler(F, SX, SY, C0, ROW0, T=T0, **angles)


# -- large batches: the blocked perspective projection ---------------------------------------------------


def test_project_homogeneous_across_block_boundaries():
    n = 2 * BLOCK + 7
    X = RNG.uniform(-1, 1, size=(n, 3))
    Xc = X @ R0.T + T0
    expected = np.column_stack([F * SX * Xc[:, 0] / Xc[:, 2] + C0, F * SY * Xc[:, 1] / Xc[:, 2] + ROW0])
    p, in_front = project_homogeneous(CAM.P, X, return_mask=True)
    np.testing.assert_allclose(p, expected, rtol=1e-12)
    assert p.shape == (n, 2) and p.flags.c_contiguous and in_front.all()
    np.testing.assert_array_equal(CAM.project(X), p)


def test_project_homogeneous_screens_every_block():
    n = 2 * BLOCK + 7
    X = RNG.uniform(-1, 1, size=(n, 3))
    X[-1] = -CAM.R.T @ CAM.T + [0, 0, -1]  # behind the camera, in the last (partial) block
    with pytest.warns(BehindCameraWarning, match=f"1 of {n} point"):
        project_homogeneous(CAM.P, X)
    _, in_front = project_homogeneous(CAM.P, X, return_mask=True)
    assert np.count_nonzero(~in_front) == 1 and not in_front[-1]
    X[BLOCK + 3] = CAM.center + CAM.R[0]  # on the camera plane, in the second block
    with pytest.raises(ValueError, match=f"1 of {n} point"):
        project_homogeneous(CAM.P, X)
    with pytest.raises(ValueError, match=f"1 of {n} point"):
        project_homogeneous(-CAM.P, X)  # every other point behind: the other early exit


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_project_finds_non_finite_points_in_a_later_block(bad):
    # The finiteness of X is checked inside the block loop: a bad value in the last
    # (partial) block must still raise the usual error, with its count, and no warning.
    n = 2 * BLOCK + 7
    X = RNG.uniform(-1, 1, size=(n, 3))
    X[-2, 1] = bad
    X[BLOCK + 1, 2] = bad
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for project in (lambda: CAM.project(X), lambda: project_homogeneous(CAM.P, X)):
            with pytest.raises(ValueError, match="X must be finite, got 2 NaN or infinite"):
                project()


def test_project_rescales_when_a_later_block_is_huge():
    # A coordinate of 1e300 in the last block only: the loop must switch to the rescaled
    # path (X @ A would overflow), and every pixel must equal the one of the scaled-down scene.
    n = BLOCK + 5
    X = RNG.uniform(-1, 1, size=(n, 3))
    X[-1] = CAM.center + 1e300 * CAM.R[2] + 3e299 * CAM.R[0]  # far in front, off axis
    p, in_front = CAM.project(X, return_mask=True)
    assert np.isfinite(p).all() and in_front.all()
    np.testing.assert_allclose(p[-1], [F * SX * 0.3 + C0, ROW0], rtol=1e-12)
    np.testing.assert_array_equal(p[:-1], CAM.project(X[:-1]))  # power-of-two rescaling is exact

# -- hostile input: the adversarial QA's regression tests for this module (the cross-module input
# -- matrix is test_adversarial.py; the scene is reference.py's matrix scene) ------------------------


def test_camera_whose_P_overflows_is_refused():
    # W T overflowed silently: P held inf and every projection was NaN.
    with pytest.raises(ValueError, match="T must be small enough for P = W M to fit in float64"):
        Camera(F, SX, SY, C0, ROW0, MATRIX_R, MATRIX_T * 2.0**1015)


@pytest.mark.parametrize("P, match", [
    (np.vstack([MATRIX_CAMERA.P[:2], np.zeros(4)]), r"P must have a nonzero last row .*got \[0.0, 0.0, 0.0, 0.0\]"),
    (np.vstack([MATRIX_CAMERA.P[:2], MATRIX_CAMERA.P[0] + 2 * MATRIX_CAMERA.P[1]]), r"P must have rank 3 .*minors all vanish"),
    (np.outer([1.0, 2.0, 3.0], MATRIX_CAMERA.P[2]), r"P must have rank 3 .*minors all vanish"),
    (np.outer([1.0, 2.0, 3.0], MATRIX_CAMERA.P[2]) * 1e-200, r"P must have rank 3 .*minors all vanish"),
    (np.vstack([np.zeros(4), MATRIX_CAMERA.P[1:]]), r"P must have rank 3 .*got a zero row 0"),
    (np.column_stack([np.zeros((3, 3)), [1.0, 2.0, 3.0]]), r"P must have rank 3 .*got a zero left 3x3 block"),
], ids=["zero_last_row", "rank_2", "rank_1", "rank_1_tiny", "zero_first_row", "zero_left_block"])
def test_project_homogeneous_rejects_P_that_is_not_a_camera(P, match):
    # A zero last row used to be blamed on X ("points on the camera plane"); rank 1 or 2 P were
    # applied silently, sending every point onto one pixel or one line.
    with pytest.raises(ValueError, match=match):
        camera.project_homogeneous(P, MATRIX_X)


def test_project_homogeneous_accepts_affine_P_of_rank_3():
    # The left 3x3 of an affine P is singular, but P itself has rank 3: it is a camera (at infinity).
    np.testing.assert_allclose(camera.project_homogeneous(P_AFFINE, MATRIX_X),
                               approximations.project_affine_matrix(P_AFFINE, MATRIX_X), rtol=1e-14)


@pytest.mark.parametrize("scale", [1e-200, 1e-150, 1e150, 1e200, -1e-300, -1e300, 2.0**-1000])
def test_decomposition_round_trip_at_extreme_scales(scale):
    # P is defined up to scale, but det(P * 1e-200) underflowed to 0 ("not invertible") and
    # det(P * 1e200) overflowed: valid cameras were refused.
    d = camera.decompose_projection_matrix(MATRIX_CAMERA.P * scale)
    np.testing.assert_allclose(d.W, MATRIX_CAMERA.W, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(d.R, MATRIX_R, atol=1e-13)
    np.testing.assert_allclose(d.T, MATRIX_T, rtol=1e-12, atol=1e-13)
    cam = Camera.from_P(MATRIX_CAMERA.P * scale, f=F)
    np.testing.assert_allclose(cam.project(MATRIX_X), MATRIX_CAMERA.project(MATRIX_X), rtol=1e-12)


def test_depth_overflow_raises():
    # r3 X + tz overflowed to inf without a word.
    cam = Camera(F, SX, SY, C0, ROW0, rotations.rotation_x(-np.pi / 4), MATRIX_T)
    with pytest.raises(ValueError, match="X must be small enough for the depth r3 X"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            cam.depth([[0.0, 1.7e308, 1.7e308]])


# ---------------------------------------------------------------------------
# points at infinity, vanishing points, lines, the centre and back-projection


def test_vanishing_points_of_the_axes_are_the_first_three_columns_of_P():
    P = CAM.P
    v = camera.vanishing_point(P, np.eye(3))
    np.testing.assert_allclose(v, (P[:2, :3] / P[2, :3]).T, rtol=1e-12)
    # ... and the fourth column is the image of the origin, not a vanishing point.
    np.testing.assert_allclose(project_homogeneous(P, [0, 0, 0])[0], P[:2, 3] / P[2, 3], rtol=1e-12)


def test_images_of_parallel_lines_meet_at_the_vanishing_point():
    d = np.array([0.3, -0.5, 0.8])
    vp = camera.vanishing_point(CAM.P, d)[0]
    starts = RNG.normal(size=(5, 3)) * 0.5
    lines = []
    for X0 in starts:
        a, b = project_homogeneous(CAM.P, np.array([X0, X0 + 0.4 * d]))
        lines.append(camera.join(np.append(a, 1), np.append(b, 1))[0])
    for i in range(1, 5):
        meet = camera.to_pixels(camera.meet(lines[0], lines[i]))[0]
        np.testing.assert_allclose(meet, vp, rtol=1e-7)
    # Far along each line its image tends to the vanishing point.
    far = project_homogeneous(CAM.P, starts + 1e7 * d)
    np.testing.assert_allclose(far, np.broadcast_to(vp, far.shape), rtol=1e-5)


def test_vanishing_point_does_not_depend_on_the_translation_or_the_length_of_d():
    other = Camera(CAM.f, CAM.sx, CAM.sy, CAM.c0, CAM.r0, CAM.R, CAM.T + [1.0, -2.0, 3.0])
    d = np.array([[1.0, 2.0, 3.0], [-1.0, 0.5, 2.0]])
    np.testing.assert_allclose(camera.vanishing_point(other.P, d), camera.vanishing_point(CAM.P, 7.5 * d), rtol=1e-12)


def test_direction_parallel_to_the_image_plane_has_its_vanishing_point_at_infinity():
    d = CAM.R[0] + 2 * CAM.R[1]  # perpendicular to r3, the optical axis
    with pytest.raises(ValueError, match=r"d must not be parallel to the image plane.*homogeneous=True.*got d"):
        camera.vanishing_point(CAM.P, d)
    x = camera.vanishing_point(CAM.P, d, homogeneous=True)[0]
    assert abs(x[2]) < 1e-12 and np.isclose(np.linalg.norm(x), 1.0)
    with pytest.raises(ValueError, match="x must not be a point at infinity"):
        camera.to_pixels(x)
    # Tilted a little away from the image plane: finite, and far out.
    near = camera.vanishing_point(CAM.P, d + 1e-6 * CAM.R[2])
    assert np.all(np.isfinite(near)) and np.abs(near).max() > 1e8


def test_zero_direction_and_rank_deficient_P_are_refused():
    with pytest.raises(ValueError, match="d must hold nonzero homogeneous vectors.*got the zero vector"):
        camera.vanishing_point(CAM.P, [[1, 0, 0], [0, 0, 0]])
    with pytest.raises(ValueError, match="P must have rank 3"):
        camera.vanishing_point(np.ones((3, 4)), [1, 0, 0])
    with pytest.raises(ValueError, match="d must hold nonzero"):
        camera.point_at_infinity([0, 0, 0])


def test_point_at_infinity_is_the_limit_of_points_along_the_direction():
    d = np.array([2.0, -1.0, 2.0])
    X = camera.point_at_infinity(d)[0]
    np.testing.assert_allclose(X, [2 / 3, -1 / 3, 2 / 3, 0.0])
    far = np.append([1.0, 2.0, 3.0] + 1e12 * d, 1.0)
    np.testing.assert_allclose(far / np.linalg.norm(far), X, atol=1e-11)


def test_join_and_meet_satisfy_incidence():
    x = np.column_stack([RNG.normal(size=(6, 2)) * 100, np.ones(6)])
    l = camera.join(x[:3], x[3:])
    assert camera.is_on_line(x[:3], l).all() and camera.is_on_line(x[3:], l).all()
    assert not camera.is_on_line(x[[3, 4, 5]], l[[1, 2, 0]]).any()
    m = camera.join(x[0], x[4])
    p = camera.meet(l[0], m[0])
    np.testing.assert_allclose(camera.to_pixels(p)[0], x[0, :2], rtol=1e-9)


def test_parallel_lines_meet_at_infinity_and_coincident_ones_are_refused():
    p = camera.meet([1.0, 2.0, -3.0], [2.0, 4.0, 5.0])[0]  # both have normal (1, 2)
    assert abs(p[2]) < 1e-15
    np.testing.assert_allclose(abs(p[:2] @ [1.0, 2.0]), 0.0, atol=1e-15)  # along the lines
    with pytest.raises(ValueError, match="l1 and l2 must be distinct lines"):
        camera.meet([1.0, 2.0, -3.0], [-2.0, -4.0, 6.0])
    with pytest.raises(ValueError, match="x1 and x2 must be distinct points"):
        camera.join([10.0, 20.0, 1.0], [30.0, 60.0, 3.0])
    with pytest.raises(ValueError, match="x1 and x2 must hold as many vectors"):
        camera.join(np.ones((2, 3)), np.ones((3, 3)))


def test_camera_center_is_the_null_vector_of_P():
    C = camera.camera_center(CAM.P)
    np.testing.assert_allclose(C, -CAM.R.T @ CAM.T, atol=1e-12)
    Ch = camera.camera_center(3.0 * CAM.P, homogeneous=True)
    np.testing.assert_allclose(CAM.P @ Ch, 0.0, atol=1e-9)
    np.testing.assert_allclose(Ch[:3] / Ch[3], C, atol=1e-12)
    assert Ch[3] > 0


def test_affine_camera_has_its_centre_at_infinity_along_the_optical_axis():
    P = CAM.projection_matrix("weak_perspective", zbar=5.0)
    with pytest.raises(ValueError, match="P must have an invertible left 3x3 block for a finite centre"):
        camera.camera_center(P)
    C = camera.camera_center(P, homogeneous=True)
    np.testing.assert_allclose(C, np.append(CAM.R[2], 0.0), atol=1e-12)


def test_back_projected_rays_project_back_to_their_pixels():
    X = RNG.normal(size=(8, 3)) * 0.5
    p = project_homogeneous(CAM.P, X)
    origin, direction = camera.back_project(CAM.P, p)
    np.testing.assert_allclose(origin, np.broadcast_to(CAM.center, origin.shape), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(direction, axis=1), 1.0)
    # The true points lie on their rays, in front (mu > 0).
    mu = np.sum((X - origin) * direction, axis=1)
    assert (mu > 0).all()
    np.testing.assert_allclose(origin + mu[:, None] * direction, X, atol=1e-9)
    for m in (0.1, 3.0, 50.0):
        np.testing.assert_allclose(project_homogeneous(CAM.P, origin + m * direction), p, atol=1e-8)
    # The pseudo-inverse point P^+ x is on the ray too.
    Xp = np.linalg.pinv(CAM.P) @ np.append(p[0], 1.0)
    np.testing.assert_allclose(project_homogeneous(CAM.P, Xp[:3] / Xp[3])[0], p[0], atol=1e-8)


def test_back_project_of_minus_P_points_to_minus_P_front():
    p = project_homogeneous(CAM.P, [0.1, 0.2, 0.3])
    _, d_plus = camera.back_project(CAM.P, p)
    _, d_minus = camera.back_project(-CAM.P, p)
    np.testing.assert_allclose(d_minus, -d_plus, atol=1e-12)


def test_back_project_with_an_affine_camera_gives_parallel_rays():
    P = CAM.projection_matrix("weak_perspective", zbar=5.0)
    p = np.array([[100.0, 200.0], [-50.0, 400.0]])
    origin, direction = camera.back_project(P, p)
    np.testing.assert_allclose(direction, np.broadcast_to(CAM.R[2], (2, 3)), atol=1e-12)
    for m in (-10.0, 0.0, 7.0):
        Xh = np.column_stack([origin + m * direction, np.ones(2)]) @ P.T
        np.testing.assert_allclose(Xh[:, :2] / Xh[:, 2:], p, atol=1e-8)


def test_pixels_whose_ray_lies_at_infinity_are_refused():
    # Centre at infinity, but lambda varies: the pixels on the image of the plane at infinity have no finite ray.
    P = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [1.0, 0, 0, 1.0]])
    origin, direction = camera.back_project(P, [[0.5, 0.2]])
    Xh = P @ np.append(origin[0] + 2.0 * direction[0], 1.0)
    np.testing.assert_allclose(Xh[:2] / Xh[2], [0.5, 0.2], atol=1e-12)
    with pytest.raises(ValueError, match=r"p must be pixels with a finite ray.*pixel \[1.0, 0.3\]"):
        camera.back_project(P, [[0.5, 0.2], [1.0, 0.3]])


def test_is_on_line_checks_rtol():
    with pytest.raises(ValueError, match="rtol must be >= 0"):
        camera.is_on_line([0, 0, 1], [1, 0, 0], rtol=-1)
    assert camera.is_on_line([1e-10, 0, 1], [1, 0, 0], rtol=1e-9)[0]
    assert not camera.is_on_line([1e-8, 0, 1], [1, 0, 0], rtol=1e-9)[0]
