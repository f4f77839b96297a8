"""Tests for camtheory.rotations.

Reference values come from the notes' formulas typed in here entry by entry,
from scipy.spatial.transform.Rotation and cv2.Rodrigues as independent
oracles, and from algebraic identities checked with hypothesis.
"""

import warnings

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation, Slerp

from camtheory import rotations as rot
from camtheory.rotations import GimbalLockWarning
from camtheory import rotations
from reference import MATRIX_R

PI = np.pi
SETTINGS = settings(max_examples=200, deadline=None)
#: The long batches below hold 2 BATCH + 5 rotations, edge cases spread over them.
BATCH = 8192

# ---------------------------------------------------------------------------
# strategies and helpers

angle = st.floats(-PI, PI, allow_nan=False)
tilt = st.floats(-PI / 2, PI / 2, allow_nan=False)
# Tilts away from gimbal lock, where omega and kappa are individually well conditioned.
tilt_free = st.floats(-PI / 2 + 1e-2, PI / 2 - 1e-2, allow_nan=False)
coord = st.floats(-1.0, 1.0, allow_nan=False)
vec3 = st.tuples(coord, coord, coord).map(np.array).filter(lambda v: np.linalg.norm(v) > 1e-3)
vec4 = st.tuples(coord, coord, coord, coord).map(np.array).filter(lambda v: np.linalg.norm(v) > 1e-3)
unit_quat = vec4.map(lambda v: v / np.linalg.norm(v))
rotation = unit_quat.map(lambda q: Rotation.from_quat(q, scalar_first=True).as_matrix())

AXES = [
    (1.0, 0.0, 0.0),
    (0.0, -1.0, 0.0),
    (0.0, 0.0, 1.0),
    (1.0, -2.0, 3.0),
    (-1.0, -1.0, -1.0),
    (-3.0, 0.5, 2.0),
    (0.0, -1.0, 2.0),
]
EDGE_THETAS = [1e-12, 1e-7, 0.5, PI - 1e-7]


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def wrap(a):
    """Angle difference mapped to [-pi, pi)."""
    return (np.asarray(a) + PI) % (2 * PI) - PI


def close_up_to_sign(q, p, atol):
    q, p = np.asarray(q), np.asarray(p)
    return min(np.abs(q - p).max(), np.abs(q + p).max()) <= atol


def rotation_angle_between(A, B):
    """Angle of the relative rotation A^T B, accurate for small angles (via scipy)."""
    return Rotation.from_matrix(np.swapaxes(A, -1, -2) @ B).magnitude()


@pytest.fixture
def no_gimbal_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error", GimbalLockWarning)
        yield


# ---------------------------------------------------------------------------
# the notes' equations, entry by entry


@pytest.mark.parametrize("a", [0.0, 0.3, -1.2, 2.9, PI])
def test_factors_are_the_notes_matrices(a):
    c, s = np.cos(a), np.sin(a)
    np.testing.assert_allclose(rot.rotation_x(a), [[1, 0, 0], [0, c, s], [0, -s, c]], atol=1e-15)
    np.testing.assert_allclose(rot.rotation_y(a), [[c, 0, -s], [0, 1, 0], [s, 0, c]], atol=1e-15)
    np.testing.assert_allclose(rot.rotation_z(a), [[c, s, 0], [-s, c, 0], [0, 0, 1]], atol=1e-15)


@SETTINGS
@given(angle, tilt, angle)
def test_euler_matrix_is_product_and_closed_form(w, p, k):
    R = rot.euler_to_matrix(w, p, k)
    np.testing.assert_allclose(R, rot.rotation_x(w) @ rot.rotation_y(p) @ rot.rotation_z(k), atol=1e-15)
    cw, sw, cp, sp, ck, sk = np.cos(w), np.sin(w), np.cos(p), np.sin(p), np.cos(k), np.sin(k)
    closed = [
        [cp * ck, cp * sk, -sp],
        [-cw * sk + sw * sp * ck, cw * ck + sw * sp * sk, sw * cp],
        [sw * sk + cw * sp * ck, -sw * ck + cw * sp * sk, cw * cp],
    ]
    np.testing.assert_allclose(R, closed, atol=1e-15)


@SETTINGS
@given(vec3, angle)
def test_rodrigues_is_the_notes_matrix(axis, theta):
    x, y, z = unit(axis)
    c, s = np.cos(theta), np.sin(theta)
    v = 1 - c
    notes = [
        [c + x * x * v, x * y * v - z * s, y * s + x * z * v],
        [z * s + x * y * v, c + y * y * v, -x * s + y * z * v],
        [-y * s + x * z * v, x * s + y * z * v, c + z * z * v],
    ]
    np.testing.assert_allclose(rot.axis_angle_to_matrix(axis, theta), notes, atol=1e-15)


@SETTINGS
@given(unit_quat)
def test_quaternion_matrix_is_the_notes_matrix(q):
    q0, q1, q2, q3 = q
    notes = [
        [q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
        [2 * (q2 * q1 + q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2 * (q2 * q3 - q0 * q1)],
        [2 * (q3 * q1 - q0 * q2), 2 * (q3 * q2 + q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3],
    ]
    np.testing.assert_allclose(rot.quaternion_to_matrix(q), notes, atol=1e-15)


@SETTINGS
@given(vec3, angle)
def test_axis_angle_quaternion_is_the_notes_formula(axis, theta):
    w = unit(axis)
    expected = [np.cos(theta / 2), *(w * np.sin(theta / 2))]
    np.testing.assert_allclose(rot.axis_angle_to_quaternion(axis, theta), expected, atol=1e-15)


@SETTINGS
@given(angle, tilt, angle)
def test_orthonormality_transpose_is_inverse(w, p, k):
    R = rot.euler_to_matrix(w, p, k)
    np.testing.assert_allclose(R.T, np.linalg.inv(R), atol=1e-14)
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-15)
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-14)


@pytest.mark.parametrize("a", [0.4, -2.0, 3.0])
def test_each_euler_factor_is_rodrigues_by_the_negative_angle(a):
    # The notes' factors rotate the frame; Rodrigues rotates points.
    np.testing.assert_allclose(rot.rotation_x(a), rot.axis_angle_to_matrix([1, 0, 0], -a), atol=1e-15)
    np.testing.assert_allclose(rot.rotation_y(a), rot.axis_angle_to_matrix([0, 1, 0], -a), atol=1e-15)
    np.testing.assert_allclose(rot.rotation_z(a), rot.axis_angle_to_matrix([0, 0, 1], -a), atol=1e-15)


def test_which_sequence_of_frame_rotations_gives_rx_ry_rz():
    """Erratum check: Rx Ry Rz is fixed-axis X, Y, Z (intrinsic Z, Y', X''), not intrinsic X, Y', Z''.

    A frame is a matrix E whose columns are its axes in object coordinates; the
    rows of R (object -> camera coordinates) are the camera axes, so R = E^T.
    Turning the frame about its own current k-th axis is E -> E A_k; about a
    fixed object axis it is E -> A_k E (A_k active, by Rodrigues).
    """
    w, p, k = 0.4, -0.7, 1.1
    A = {ax: (lambda ang, ax=ax: rot.axis_angle_to_matrix(np.eye(3)[ax], ang)) for ax in range(3)}
    R = rot.euler_to_matrix(w, p, k)

    intrinsic_xyz = A[0](w) @ A[1](p) @ A[2](k)  # about X, then Y', then Z''
    intrinsic_zyx = A[2](k) @ A[1](p) @ A[0](w)  # about Z, then Y', then X''
    fixed_xyz = A[2](k) @ A[1](p) @ A[0](w)  # about fixed X, then fixed Y, then fixed Z
    np.testing.assert_allclose(R, fixed_xyz.T, atol=1e-15)
    np.testing.assert_allclose(R, intrinsic_zyx.T, atol=1e-15)
    # The notes' wording (X, once-rotated Y, twice-rotated Z) gives Rz Ry Rx instead.
    np.testing.assert_allclose(
        intrinsic_xyz.T, rot.rotation_z(k) @ rot.rotation_y(p) @ rot.rotation_x(w), atol=1e-15
    )
    assert np.abs(intrinsic_xyz.T - R).max() > 0.1


# ---------------------------------------------------------------------------
# oracles: scipy and OpenCV


def test_euler_matches_scipy_inverse_from_euler():
    rng = np.random.default_rng(1)
    e = rng.uniform([-PI, -PI / 2, -PI], [PI, PI / 2, PI], size=(200, 3))
    ours = rot.euler_to_matrix(e[:, 0], e[:, 1], e[:, 2])
    np.testing.assert_allclose(ours, Rotation.from_euler("xyz", e).inv().as_matrix(), atol=1e-14)


def test_matrix_to_euler_matches_scipy(no_gimbal_warning):
    Rs = Rotation.random(200, random_state=2)
    omega, phi, kappa = rot.matrix_to_euler(Rs.inv().as_matrix())
    ref = Rs.as_euler("xyz")
    assert np.abs(wrap(np.stack([omega, phi, kappa], axis=-1) - ref)).max() < 1e-12


def test_axis_angle_matches_scipy_rotvec():
    rng = np.random.default_rng(3)
    axes = rng.normal(size=(200, 3))
    thetas = rng.uniform(-2 * PI, 2 * PI, size=200)
    ref = Rotation.from_rotvec(axes / np.linalg.norm(axes, axis=1, keepdims=True) * thetas[:, None]).as_matrix()
    np.testing.assert_allclose(rot.axis_angle_to_matrix(axes, thetas), ref, atol=1e-14)


def test_quaternions_match_scipy():
    Rs = Rotation.random(200, random_state=4)
    q_ref = Rs.as_quat(scalar_first=True, canonical=True)
    np.testing.assert_allclose(rot.matrix_to_quaternion(Rs.as_matrix()), q_ref, atol=1e-14)
    np.testing.assert_allclose(rot.quaternion_to_matrix(q_ref), Rs.as_matrix(), atol=1e-14)


def test_quaternion_multiply_matches_scipy_composition():
    P, Q = Rotation.random(50, random_state=5), Rotation.random(50, random_state=6)
    pq = rot.quaternion_multiply(P.as_quat(scalar_first=True), Q.as_quat(scalar_first=True))
    ref = (P * Q).as_quat(scalar_first=True)
    for a, b in zip(pq, ref):
        assert close_up_to_sign(a, b, 1e-14)


@pytest.mark.parametrize("seed", range(3))
def test_rodrigues_matches_opencv(seed):
    rng = np.random.default_rng(seed)
    for _ in range(20):
        axis, theta = rng.normal(size=3), rng.uniform(0, PI)
        R_cv, _ = cv2.Rodrigues(unit(axis) * theta)
        np.testing.assert_allclose(rot.axis_angle_to_matrix(axis, theta), R_cv, atol=1e-12)
        rvec, _ = cv2.Rodrigues(rot.axis_angle_to_matrix(axis, theta))
        a, t = rot.matrix_to_axis_angle(R_cv)
        np.testing.assert_allclose(a * t, rvec.ravel(), atol=1e-9)


# ---------------------------------------------------------------------------
# round trips and identities (hypothesis)


@SETTINGS
@given(angle, tilt_free, angle)
def test_euler_round_trip_angles(w, p, k):
    omega, phi, kappa = rot.matrix_to_euler(rot.euler_to_matrix(w, p, k))
    assert all(isinstance(x, float) for x in (omega, phi, kappa))
    assert abs(wrap(omega - w)) < 1e-12 and abs(phi - p) < 1e-12 and abs(wrap(kappa - k)) < 1e-12


@SETTINGS
@given(st.one_of(rotation, st.tuples(angle, st.sampled_from([PI / 2, -PI / 2]), angle).map(
    lambda e: rot.euler_to_matrix(*e))))
def test_matrix_euler_matrix_round_trip_and_ranges(R):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GimbalLockWarning)
        omega, phi, kappa = rot.matrix_to_euler(R)
    assert -PI < omega <= PI and -PI < kappa <= PI and -PI / 2 <= phi <= PI / 2
    np.testing.assert_allclose(rot.euler_to_matrix(omega, phi, kappa), R, atol=1e-12)


@SETTINGS
@given(rotation)
def test_matrix_quaternion_matrix_round_trip(R):
    q = rot.matrix_to_quaternion(R)
    assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-15) and q[0] >= 0
    np.testing.assert_allclose(rot.quaternion_to_matrix(q), R, atol=1e-12)


@SETTINGS
@given(unit_quat)
def test_quaternion_matrix_quaternion_round_trip_and_sign(q):
    R = rot.quaternion_to_matrix(q)
    np.testing.assert_allclose(rot.quaternion_to_matrix(-q), R, atol=0)
    back = rot.matrix_to_quaternion(R)
    assert back[0] >= 0
    assert close_up_to_sign(back, q, 1e-12)


@SETTINGS
@given(rotation)
def test_matrix_axis_angle_matrix_round_trip(R):
    axis, theta = rot.matrix_to_axis_angle(R)
    assert 0 <= theta <= PI and np.linalg.norm(axis) == pytest.approx(1.0, abs=1e-15)
    np.testing.assert_allclose(rot.axis_angle_to_matrix(axis, theta), R, atol=1e-12)


@SETTINGS
@given(vec3, st.floats(1e-3, PI - 1e-3))
def test_axis_angle_round_trip_exact_inside(axis, theta):
    a, t = rot.matrix_to_axis_angle(rot.axis_angle_to_matrix(axis, theta))
    np.testing.assert_allclose(a, unit(axis), atol=1e-12)
    assert abs(t - theta) < 1e-12
    a, t = rot.quaternion_to_axis_angle(rot.axis_angle_to_quaternion(axis, theta))
    np.testing.assert_allclose(a, unit(axis), atol=1e-12)
    assert abs(t - theta) < 1e-12


@SETTINGS
@given(vec3, st.floats(0, PI))
def test_axis_angle_round_trip_as_rotation(axis, theta):
    # At the ends the axis is not unique; the rotation it describes must be.
    q = rot.axis_angle_to_quaternion(axis, theta)
    a, t = rot.matrix_to_axis_angle(rot.axis_angle_to_matrix(axis, theta))
    assert close_up_to_sign(rot.axis_angle_to_quaternion(a, t), q, 1e-12)


@SETTINGS
@given(vec3, angle)
def test_rodrigues_equals_quaternion_route(axis, theta):
    R = rot.axis_angle_to_matrix(axis, theta)
    np.testing.assert_allclose(R, rot.quaternion_to_matrix(rot.axis_angle_to_quaternion(axis, theta)), atol=1e-15)
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-15)
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-14)
    # R turns points about the axis: the axis is fixed and the turn is right-handed.
    w = unit(axis)
    np.testing.assert_allclose(R @ w, w, atol=1e-15)


@SETTINGS
@given(unit_quat, unit_quat)
def test_hamilton_product_composes_matrices(p, q):
    pq = rot.quaternion_multiply(p, q)
    np.testing.assert_allclose(
        rot.quaternion_to_matrix(pq), rot.quaternion_to_matrix(p) @ rot.quaternion_to_matrix(q), atol=1e-14
    )
    assert np.linalg.norm(pq) == pytest.approx(1.0, abs=1e-14)


@SETTINGS
@given(vec4)
def test_conjugate_is_inverse(q):
    qc = rot.quaternion_conjugate(q)
    np.testing.assert_allclose(rot.quaternion_multiply(q, qc), [q @ q, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(rot.quaternion_to_matrix(qc), rot.quaternion_to_matrix(q).T, atol=1e-15)


@SETTINGS
@given(vec4)
def test_quaternion_to_axis_angle_same_for_q_and_minus_q(q):
    a1, t1 = rot.quaternion_to_axis_angle(q)
    a2, t2 = rot.quaternion_to_axis_angle(-q)
    np.testing.assert_allclose(a1, a2, atol=0)
    assert t1 == t2 and 0 <= t1 <= PI


def test_hamilton_units():
    one, i, j, k = np.eye(4)
    np.testing.assert_array_equal(rot.quaternion_multiply(i, j), k)
    np.testing.assert_array_equal(rot.quaternion_multiply(j, i), -k)
    np.testing.assert_array_equal(rot.quaternion_multiply(i, i), -one)
    np.testing.assert_array_equal(rot.quaternion_multiply(one, [0.1, 0.2, 0.3, 0.4]), [0.1, 0.2, 0.3, 0.4])


# ---------------------------------------------------------------------------
# edge cases: small angles, half turns, gimbal lock


@pytest.mark.parametrize("axis", AXES)
@pytest.mark.parametrize("theta", EDGE_THETAS)
def test_axis_angle_edge_angles(axis, theta):
    R = rot.axis_angle_to_matrix(axis, theta)
    np.testing.assert_allclose(R, Rotation.from_rotvec(unit(axis) * theta).as_matrix(), atol=1e-15)
    a, t = rot.matrix_to_axis_angle(R)
    # Relative accuracy for tiny angles, absolute near pi.
    assert abs(t - theta) <= 1e-12 * min(theta, 1.0)
    np.testing.assert_allclose(a, unit(axis), atol=1e-12)
    a, t = rot.quaternion_to_axis_angle(rot.axis_angle_to_quaternion(axis, theta))
    assert abs(t - theta) <= 1e-12 * min(theta, 1.0)
    np.testing.assert_allclose(a, unit(axis), atol=1e-12)


def test_tiny_angle_keeps_one_minus_cos():
    # 1 - cos(1e-8) is 0 in floating point; 2 sin^2(theta/2) keeps it.
    R = rot.axis_angle_to_matrix([1, 1, 0], 1e-8)
    assert R[0, 1] == pytest.approx(0.5 * (1e-8) ** 2 / 2, rel=1e-12, abs=0)


@pytest.mark.parametrize("axis", AXES)
def test_rounded_pi_gives_the_axis_up_to_sign(axis):
    R = rot.axis_angle_to_matrix(axis, PI)
    a, t = rot.matrix_to_axis_angle(R)
    assert abs(t - PI) < 1e-12
    assert close_up_to_sign(a, unit(axis), 1e-12)


@pytest.mark.parametrize("axis", AXES)
def test_exact_half_turn_picks_first_nonzero_component_positive(axis):
    w = unit(axis)
    R = 2 * np.outer(w, w) - np.eye(3)  # exactly symmetric: an exact half turn
    a, t = rot.matrix_to_axis_angle(R)
    assert t == PI
    first = np.flatnonzero(w)[0]
    expected = w if w[first] > 0 else -w
    np.testing.assert_allclose(a, expected, atol=1e-15)
    q = rot.matrix_to_quaternion(R)
    assert q[0] == 0 and q[1:][np.flatnonzero(q[1:])[0]] > 0


@pytest.mark.parametrize(
    "R, q",
    [
        (np.diag([1.0, -1.0, -1.0]), [0, 1, 0, 0]),
        (np.diag([-1.0, 1.0, -1.0]), [0, 0, 1, 0]),
        (np.diag([-1.0, -1.0, 1.0]), [0, 0, 0, 1]),
        (np.eye(3), [1, 0, 0, 0]),
    ],
)
def test_half_turns_about_axes_and_identity(R, q):
    np.testing.assert_array_equal(rot.matrix_to_quaternion(R), q)


def test_identity_axis_convention():
    a, t = rot.matrix_to_axis_angle(np.eye(3))
    np.testing.assert_array_equal(a, [1, 0, 0])
    assert t == 0.0 and isinstance(t, float)
    a, t = rot.quaternion_to_axis_angle([-2, 0, 0, 0])
    np.testing.assert_array_equal(a, [1, 0, 0])
    assert t == 0.0


def test_quaternion_angle_uses_atan2_not_acos():
    # cos(5e-13) == 1.0 exactly, so acos(q0) would give theta = 0.
    q = [np.cos(5e-13), 0, 0, np.sin(5e-13)]
    a, t = rot.quaternion_to_axis_angle(q)
    assert t == pytest.approx(1e-12, rel=1e-12, abs=0)
    np.testing.assert_array_equal(a, [0, 0, 1])


@pytest.mark.parametrize("branch_axis", [0, 1, 2])
def test_shepperd_branches_near_half_turns(branch_axis):
    # Near a half turn about x, y or z the trace is about -1 and a diagonal branch is used.
    axis = np.eye(3)[branch_axis] + 1e-3
    for theta in [PI - 1e-7, PI - 1e-3, 2.0]:
        R = rot.axis_angle_to_matrix(axis, theta)
        q = rot.matrix_to_quaternion(R)
        ref = Rotation.from_matrix(R).as_quat(scalar_first=True, canonical=True)
        np.testing.assert_allclose(q, ref, atol=1e-14)
        np.testing.assert_allclose(rot.quaternion_to_matrix(q), R, atol=1e-15)


@pytest.mark.parametrize("scale", [1e-200, 3.0, 1e200])
def test_non_unit_inputs_are_normalised(scale):
    q = unit([0.2, -0.4, 0.1, 0.5])
    np.testing.assert_allclose(rot.quaternion_to_matrix(scale * q), rot.quaternion_to_matrix(q), atol=1e-15)
    np.testing.assert_allclose(
        rot.axis_angle_to_matrix(scale * np.array([1.0, -2.0, 3.0]), 0.7),
        rot.axis_angle_to_matrix([1.0, -2.0, 3.0], 0.7),
        atol=1e-15,
    )
    a, t = rot.quaternion_to_axis_angle(scale * q)
    np.testing.assert_allclose(rot.axis_angle_to_quaternion(a, t), q, atol=1e-15)


@pytest.mark.parametrize("phi", [PI / 2, -PI / 2])
@pytest.mark.parametrize("w, k", [(0.3, 0.5), (-2.0, 1.0), (3.0, -3.0), (0.0, 0.0)])
def test_gimbal_lock(phi, w, k):
    R = rot.euler_to_matrix(w, phi, k)
    with pytest.warns(GimbalLockWarning, match="gimbal lock.*kappa = 0"):
        omega, phi_out, kappa = rot.matrix_to_euler(R)
    assert kappa == 0.0 and phi_out == pytest.approx(phi, abs=1e-15) and -PI < omega <= PI
    # Only omega - kappa (phi = pi/2) or omega + kappa (phi = -pi/2) is defined.
    combined = w - k if phi > 0 else w + k
    assert abs(wrap(omega - combined)) < 1e-12
    np.testing.assert_allclose(rot.euler_to_matrix(omega, phi_out, kappa), R, atol=1e-12)


def test_just_next_to_gimbal_lock(no_gimbal_warning):
    w, p, k = 0.3, PI / 2 - 1e-9, 0.5
    R = rot.euler_to_matrix(w, p, k)
    omega, phi, kappa = rot.matrix_to_euler(R)
    # asin(-R[0, 2]) would return pi/2 here (sin p rounds to 1): an error of 1e-9.
    assert abs(phi - p) < 1e-15
    np.testing.assert_allclose(rot.euler_to_matrix(omega, phi, kappa), R, atol=1e-15)
    # omega and kappa alone are conditioned like 1e-16 / cos(phi) = 1e-7.
    assert abs(omega - w) < 1e-6 and abs(kappa - k) < 1e-6


def test_near_gimbal_lock_from_noisy_matrix_still_reproduces(no_gimbal_warning):
    # A matrix from another route (quaternion) has rounding in R[0,0], R[0,1];
    # the angles may then be off by 1e-7 but the matrix must still come back.
    R = rot.quaternion_to_matrix(rot.matrix_to_quaternion(rot.euler_to_matrix(1.0, PI / 2 - 1e-9, -2.0)))
    np.testing.assert_allclose(rot.euler_to_matrix(*rot.matrix_to_euler(R)), R, atol=1e-14)


def test_gimbal_tol_and_batch_warning():
    e = np.array([[0.3, PI / 2 - 1e-9, 0.5], [0.1, 0.2, 0.3], [0.3, -PI / 2, 0.5]])
    R = rot.euler_to_matrix(e[:, 0], e[:, 1], e[:, 2])
    with pytest.warns(GimbalLockWarning, match="1 of 3"):
        omega, phi, kappa = rot.matrix_to_euler(R)
    assert omega.shape == (3,) and kappa[2] == 0 and kappa[0] != 0
    with pytest.warns(GimbalLockWarning, match="2 of 3"):
        omega, phi, kappa = rot.matrix_to_euler(R, gimbal_tol=1e-6)
    np.testing.assert_array_equal(kappa[[0, 2]], 0)
    np.testing.assert_allclose(rot.euler_to_matrix(omega, phi, kappa), R, atol=1e-8)


def test_euler_output_range_at_minus_pi(no_gimbal_warning):
    # atan2(-0.0, -1) is -pi; the documented range is (-pi, pi].
    R = np.array([[-1.0, -0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]])
    omega, phi, kappa = rot.matrix_to_euler(R)
    assert (omega, phi, kappa) == (0.0, 0.0, PI)
    omega, phi, kappa = rot.matrix_to_euler(np.diag([1.0, -1.0, -1.0]))
    assert (omega, phi, kappa) == (PI, 0.0, 0.0)


# ---------------------------------------------------------------------------
# interpolation


def test_slerp_matches_scipy_and_hits_end_points():
    P, Q = Rotation.random(2, random_state=7)
    t = np.linspace(0, 1, 11)
    q = rot.slerp(P.as_quat(scalar_first=True), Q.as_quat(scalar_first=True), t)
    assert q.shape == (11, 4)
    ref = Slerp([0, 1], Rotation.concatenate([P, Q]))(t).as_matrix()
    np.testing.assert_allclose(rot.quaternion_to_matrix(q), ref, atol=1e-14)
    np.testing.assert_allclose(rot.quaternion_to_matrix(q[0]), P.as_matrix(), atol=1e-15)
    np.testing.assert_allclose(rot.quaternion_to_matrix(q[-1]), Q.as_matrix(), atol=1e-15)


@SETTINGS
@given(unit_quat, unit_quat)
def test_slerp_shortest_path_constant_speed(p, q):
    t = np.linspace(0, 1, 5)
    path = rot.slerp(p, q, t)
    if abs(p @ q) > 1e-9:  # at p . q = 0 both ways round are equally short
        np.testing.assert_allclose(path, rot.slerp(p, -q, t), atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(path, axis=-1), 1, atol=1e-15)
    Rs = rot.quaternion_to_matrix(path)
    steps = rotation_angle_between(Rs[:-1], Rs[1:])
    total = rotation_angle_between(Rs[0], Rs[-1])
    assert total <= PI + 1e-12
    np.testing.assert_allclose(steps, total / 4, atol=1e-9)


def test_slerp_near_parallel_and_identical():
    q = unit([0.3, -0.1, 0.8, 0.2])
    same = rot.slerp(q, q, [0.0, 0.25, 1.0])
    np.testing.assert_allclose(same, np.tile(q, (3, 1)), atol=1e-15)
    np.testing.assert_allclose(rot.slerp(q, -q, 0.5), q, atol=1e-15)
    near = unit(q + [1e-12, 0, -1e-12, 0])
    mid = rot.slerp(q, near, 0.5)
    assert np.all(np.isfinite(mid))
    np.testing.assert_allclose(mid, unit(q + near), atol=1e-15)


def test_slerp_just_above_the_fallback_angle():
    # 2e-6 rad apart: the slerp formula is used and must agree with scipy.
    P = Rotation.from_rotvec([0.1, 0.2, 0.3])
    Q = Rotation.from_rotvec([0.1, 0.2, 0.3 + 4e-6])
    t = np.array([0.3, 0.7])
    q = rot.slerp(P.as_quat(scalar_first=True), Q.as_quat(scalar_first=True), t)
    ref = Slerp([0, 1], Rotation.concatenate([P, Q]))(t).as_matrix()
    np.testing.assert_allclose(rot.quaternion_to_matrix(q), ref, atol=1e-15)


def test_euler_interpolate_end_points_and_uneven_speed():
    e0, e1 = np.array([0.0, 1.0, 0.0]), np.array([2.0, 1.5, 2.0])
    t = np.linspace(0, 1, 9)
    Rs = rot.euler_interpolate(e0, e1, t)
    assert Rs.shape == (9, 3, 3)
    np.testing.assert_array_equal(Rs[0], rot.euler_to_matrix(*e0))
    np.testing.assert_array_equal(Rs[-1], rot.euler_to_matrix(*e1))
    np.testing.assert_allclose(Rs[4], rot.euler_to_matrix(*(e0 + e1) / 2), atol=1e-15)
    # The point of the book's figure: linear Euler angles do not turn at constant speed.
    steps = rotation_angle_between(Rs[:-1], Rs[1:])
    assert steps.max() > 1.5 * steps.min()


# ---------------------------------------------------------------------------
# batches


def test_batches_keep_leading_shape():
    rng = np.random.default_rng(8)
    shape = (2, 5)
    w, p, k = (rng.uniform(-1, 1, shape) for _ in range(3))
    for f, a in [(rot.rotation_x, w), (rot.rotation_y, p), (rot.rotation_z, k)]:
        out = f(a)
        assert out.shape == shape + (3, 3)
        np.testing.assert_array_equal(out[1, 3], f(a[1, 3]))

    R = rot.euler_to_matrix(w, p, k)
    assert R.shape == shape + (3, 3)
    np.testing.assert_allclose(R[1, 2], rot.euler_to_matrix(w[1, 2], p[1, 2], k[1, 2]), atol=0)
    omega, phi, kappa = rot.matrix_to_euler(R)
    assert omega.shape == phi.shape == kappa.shape == shape
    np.testing.assert_allclose(np.stack([omega, phi, kappa]), np.stack([w, p, k]), atol=1e-14)

    axes, thetas = rng.normal(size=shape + (3,)), rng.uniform(0, PI, shape)
    R = rot.axis_angle_to_matrix(axes, thetas)
    assert R.shape == shape + (3, 3)
    np.testing.assert_allclose(R[0, 4], rot.axis_angle_to_matrix(axes[0, 4], thetas[0, 4]), atol=0)
    a, t = rot.matrix_to_axis_angle(R)
    assert a.shape == shape + (3,) and t.shape == shape
    np.testing.assert_allclose(t, thetas, atol=1e-13)

    q = rot.axis_angle_to_quaternion(axes, thetas)
    assert q.shape == shape + (4,)
    np.testing.assert_allclose(rot.quaternion_to_matrix(q), R, atol=1e-15)
    np.testing.assert_allclose(rot.matrix_to_quaternion(R), q, atol=1e-14)  # q0 > 0 for theta < pi
    a, t = rot.quaternion_to_axis_angle(q)
    assert a.shape == shape + (3,) and t.shape == shape

    assert rot.quaternion_multiply(q, q[0, 0]).shape == shape + (4,)
    assert rot.quaternion_conjugate(q).shape == shape + (4,)
    assert rot.slerp(q, q[::-1], 0.5).shape == shape + (4,)
    assert rot.euler_interpolate(np.zeros(shape + (3,)), np.ones(3), 0.5).shape == shape + (3, 3)
    ok = rot.is_rotation(R)
    assert ok.shape == shape and ok.dtype == bool and ok.all()


def test_axis_angle_broadcast_one_axis_many_angles():
    thetas = np.linspace(0, PI, 7)
    R = rot.axis_angle_to_matrix([0, 0, 2], thetas)
    assert R.shape == (7, 3, 3)
    np.testing.assert_allclose(R, rot.rotation_z(-thetas), atol=1e-15)


# ---------------------------------------------------------------------------
# is_rotation


def test_is_rotation_accepts_and_rejects():
    R = rot.euler_to_matrix(0.1, 0.2, 0.3)
    assert rot.is_rotation(R) is True
    assert rot.is_rotation(np.diag([1.0, 1.0, -1.0])) is False  # reflection
    assert rot.is_rotation(2 * R) is False
    assert rot.is_rotation(np.zeros((3, 3))) is False
    nudged = R + 1e-7 * np.eye(3)
    assert rot.is_rotation(nudged) is False and rot.is_rotation(nudged, atol=1e-6) is True


def test_is_rotation_never_raises_on_numeric_matrices():
    bad = np.stack([np.eye(3)] * 4)
    bad[0, 0, 0] = np.nan
    bad[1, 1, 1] = np.inf
    bad[2] = 1e300
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no RuntimeWarning either
        np.testing.assert_array_equal(rot.is_rotation(bad), [False, False, False, True])
        assert rot.is_rotation(np.eye(3, dtype=int)) is True


@pytest.mark.parametrize(
    "R, atol, match",
    [
        (np.eye(3)[:2], 1e-9, r"R must have shape \(\.\.\., 3, 3\)"),
        ("abc", 1e-9, "R must be numeric"),
        (np.eye(3), -1.0, "atol must be >= 0"),
        (np.eye(3), np.nan, "atol must be finite"),
    ],
)
def test_is_rotation_bad_arguments(R, atol, match):
    with pytest.raises(ValueError, match=match):
        rot.is_rotation(R, atol=atol)


# ---------------------------------------------------------------------------
# bad input

_NON_ORTHO = np.array([[1.0, 0.1, 0], [0, 1, 0], [0, 0, 1]])
_REFLECTION = np.diag([1.0, 1.0, -1.0])
_NAN_R = np.where(np.eye(3) > 0, np.nan, 0.0)


@pytest.mark.parametrize("f", [rot.matrix_to_euler, rot.matrix_to_axis_angle, rot.matrix_to_quaternion])
@pytest.mark.parametrize(
    "R, match",
    [
        (_NON_ORTHO, "R must be orthonormal"),
        (_REFLECTION, r"R must have determinant \+1.*reflection"),
        (np.eye(3)[:, :2], r"R must have shape \(\.\.\., 3, 3\), got shape \(3, 2\)"),
        (np.ones(3), r"R must have shape"),
        (_NAN_R, "R must be finite"),
        (np.stack([np.eye(3), _REFLECTION]), "determinant"),
    ],
)
def test_bad_rotation_matrices(f, R, match):
    with pytest.raises(ValueError, match=match):
        f(R)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: rot.rotation_x("abc"), "omega must be numeric"),
        (lambda: rot.rotation_y(np.nan), "phi must be finite"),
        (lambda: rot.rotation_z([0.0, np.inf]), "kappa must be finite"),
        (lambda: rot.euler_to_matrix([1, 2], [1, 2, 3], 0), "omega, phi and kappa must have broadcastable"),
        (lambda: rot.matrix_to_euler(np.eye(3), gimbal_tol=-1), "gimbal_tol must be >= 0"),
        (lambda: rot.axis_angle_to_matrix([0, 0, 0], 1.0), "axis must be a nonzero vector"),
        (lambda: rot.axis_angle_to_matrix([[1, 0, 0], [0, 0, 0]], 1.0), r"nonzero.*1 of 2"),
        (lambda: rot.axis_angle_to_matrix([np.nan, 0, 1], 1.0), "axis must be finite"),
        (lambda: rot.axis_angle_to_matrix([np.inf, 0, 1], 1.0), "axis must be finite"),
        (lambda: rot.axis_angle_to_matrix([1, 0], 1.0), r"axis must have shape \(\.\.\., 3\), got shape \(2,\)"),
        (lambda: rot.axis_angle_to_matrix([1, 0, 0], np.inf), "theta must be finite"),
        (lambda: rot.axis_angle_to_matrix(np.ones((2, 3)), [1, 2, 3]), "axis and theta must have broadcastable"),
        (lambda: rot.axis_angle_to_quaternion([0, 0, 0], 1.0), "axis must be a nonzero vector"),
        (lambda: rot.quaternion_to_matrix([0, 0, 0, 0]), "q must be a nonzero vector of length 4"),
        (lambda: rot.quaternion_to_matrix([1, 0, 0]), r"q must have shape \(\.\.\., 4\)"),
        (lambda: rot.quaternion_to_matrix([1, np.nan, 0, 0]), "q must be finite"),
        (lambda: rot.quaternion_to_axis_angle([0, 0, 0, 0]), "q must be a nonzero"),
        (lambda: rot.quaternion_to_axis_angle(np.eye(3)), r"q must have shape"),
        (lambda: rot.quaternion_multiply([1, 0, 0], [1, 0, 0, 0]), r"p must have shape \(\.\.\., 4\)"),
        (lambda: rot.quaternion_multiply(np.ones((2, 4)), np.ones((3, 4))), "p and q must have broadcastable"),
        (lambda: rot.quaternion_conjugate([1, 0, np.inf, 0]), "q must be finite"),
        (lambda: rot.slerp([0, 0, 0, 0], [1, 0, 0, 0], 0.5), "q0 must be a nonzero"),
        (lambda: rot.slerp([1, 0, 0, 0], [1, 0, 0], 0.5), "q1 must have shape"),
        (lambda: rot.slerp([1, 0, 0, 0], [0, 1, 0, 0], np.nan), "t must be finite"),
        (lambda: rot.euler_interpolate([0, 0], [0, 0, 0], 0.5), r"e0 must have shape \(\.\.\., 3\)"),
        (lambda: rot.euler_interpolate([0, 0, 0], [0, 0, np.nan], 0.5), "e1 must be finite"),
    ],
)
def test_bad_input_raises_named_value_error(call, match):
    with pytest.raises(ValueError, match=match):
        call()


# -- batch code paths --------------------------------------------------------------------------------------


@pytest.mark.parametrize("shape", [(), (5,), (2, 3), (0,)])
def test_rotation_error_matches_matmul_and_det(shape):
    from camtheory._validate import rotation_error

    M = np.random.default_rng(3).normal(size=shape + (3, 3))
    err, det = rotation_error(M)
    assert np.shape(err) == shape and np.shape(det) == shape
    np.testing.assert_allclose(err, np.abs(np.swapaxes(M, -1, -2) @ M - np.eye(3)).max(axis=(-2, -1)), rtol=1e-12)
    np.testing.assert_allclose(det, np.linalg.det(M), rtol=1e-12, atol=1e-14)


def test_axis_angle_to_matrix_blocks_broadcasts_and_tiny_axes_match_scipy():
    rng = np.random.default_rng(4)
    n = 2 * BATCH + 5
    axis = rng.normal(size=(n, 3))
    axis[-1] *= 1e-300  # a tiny axis in the last block takes the scaled path
    theta = rng.uniform(-7, 7, size=n)
    theta[:4] = [0.0, np.pi, 2 * np.pi, 1e-300]
    R = rot.axis_angle_to_matrix(axis, theta)
    assert R.shape == (n, 3, 3) and R.flags.c_contiguous
    unit = axis / np.abs(axis).max(axis=-1, keepdims=True)
    unit /= np.linalg.norm(unit, axis=-1, keepdims=True)
    np.testing.assert_allclose(R, Rotation.from_rotvec(unit * theta[:, None]).as_matrix(), atol=1e-14)
    # Broadcast: (2, 1, 3) axes against (2, 4) angles.
    R = rot.axis_angle_to_matrix(axis[:2, None], theta[:8].reshape(2, 4))
    assert R.shape == (2, 4, 3, 3)
    np.testing.assert_allclose(R[1, 2], rot.axis_angle_to_matrix(axis[1], theta[6]), atol=0)
    with pytest.raises(ValueError, match=r"axis must be a nonzero vector.*\(1 of 3 in the batch\)"):
        rot.axis_angle_to_matrix([[1, 0, 0], [0, 0, 0], [0, 1, 0]], 0.5)


@pytest.mark.parametrize("n", [rot.ROTATION_BLOCK - 1, rot.ROTATION_BLOCK, rot.ROTATION_BLOCK + 1, 3 * rot.ROTATION_BLOCK + 7])
def test_axis_angle_to_matrix_in_blocks_is_the_formula_rotation_by_rotation(n):
    # Blocks cut the flattened batch: every rotation, broadcast or not, equals the formula on it alone.
    rng = np.random.default_rng(n)
    axis, theta = rng.normal(size=(n, 3)), rng.uniform(-7, 7, size=n)
    picks = [0, n // 2, rot.ROTATION_BLOCK - 1, n - 1] + ([rot.ROTATION_BLOCK] if n > rot.ROTATION_BLOCK else [])
    one_axis_many_angles = rot.axis_angle_to_matrix(axis[0], theta)
    many_axes_one_angle = rot.axis_angle_to_matrix(axis, theta[0])
    grid = rot.axis_angle_to_matrix(axis[:, None], np.stack([theta, -theta], axis=1))  # (n, 1, 3) x (n, 2)
    assert one_axis_many_angles.shape == many_axes_one_angle.shape == (n, 3, 3) and grid.shape == (n, 2, 3, 3)
    for i in picks:  # a batch of one normalises its axis as the whole batch does, bit for bit
        one = slice(i, i + 1)
        np.testing.assert_array_equal(one_axis_many_angles[one], rot.axis_angle_to_matrix(axis[0], theta[one]))
        np.testing.assert_array_equal(many_axes_one_angle[one], rot.axis_angle_to_matrix(axis[one], theta[0]))
        np.testing.assert_array_equal(grid[one, 1], rot.axis_angle_to_matrix(axis[one], -theta[one]))
    np.testing.assert_allclose(one_axis_many_angles, Rotation.from_rotvec(
        np.outer(theta, axis[0] / np.linalg.norm(axis[0]))).as_matrix(), atol=1e-14)


def test_matrix_to_quaternion_across_blocks_with_half_turns():
    # A batch longer than two blocks, with exact half turns (q0 == 0, sign from the first nonzero
    # component) and -0.0 entries placed in the second and last blocks, given as a strided view.
    rng = np.random.default_rng(11)
    n = 2 * BATCH + 5
    Rs = Rotation.random(n, random_state=rng)
    R = Rs.as_matrix()
    half = {BATCH + 3: (0.0, -1.0, 0.0), n - 1: (0.6, -0.8, 0.0), n - 2: (0.0, 0.0, -1.0)}
    for i, w in half.items():
        w = np.array(w)
        R[i] = 2 * np.outer(w, w) - np.eye(3)
    big = np.zeros((n, 3, 5))
    big[:, :, ::2] = R
    q = rot.matrix_to_quaternion(big[:, :, ::2])
    assert q.shape == (n, 4)
    ref = Rotation.from_matrix(R).as_quat(scalar_first=True, canonical=True)
    np.testing.assert_allclose(q, ref, atol=1e-14)
    for i, w in half.items():
        first = np.flatnonzero(w)[0]
        expected = np.array(w) if w[first] > 0 else -np.array(w)
        assert q[i, 0] == 0
        np.testing.assert_allclose(q[i, 1:], expected, atol=1e-15)
        assert not np.signbit(q[i][q[i] == 0]).any()  # zeros are +0.0, never -0.0
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=4e-16)
    assert (q[:, 0] >= 0).all() and not np.signbit(q[:, 0]).any()


# -- rates of the Euler angles and the distance between two rotations ----------------------


@pytest.mark.parametrize("phi", [-1.2, -0.3, 0.0, 0.8, 1.5])
def test_jacobian_columns_are_the_turn_axes(phi):
    omega, kappa = 0.35, -0.8
    J = rot.euler_angular_velocity_jacobian(omega, phi, kappa)
    # Oracle: the camera axes Q = R^T are scipy's extrinsic xyz rotation, Rz(k) Ry(p) Rx(w) (active):
    # kappa turns about z, phi about Rz(k) y, omega about Rz(k) Ry(p) x.
    Rz = Rotation.from_euler("z", kappa)
    Rzy = Rz * Rotation.from_euler("y", phi)
    np.testing.assert_allclose(J[:, 2], [0, 0, 1], atol=1e-8)
    np.testing.assert_allclose(J[:, 1], Rz.apply([0, 1, 0]), atol=1e-8)
    np.testing.assert_allclose(J[:, 0], Rzy.apply([1, 0, 0]), atol=1e-8)
    assert abs(np.linalg.det(J)) == pytest.approx(abs(np.cos(phi)), abs=1e-8)

def test_rank_drops_at_gimbal_lock():
    sv = np.linalg.svd(rot.euler_angular_velocity_jacobian(0.2, np.pi / 2, 0.5), compute_uv=False)
    assert sv[-1] < 1e-8 and sv[-2] > 0.5


def test_rotation_difference():
    R = Rotation.from_rotvec([0.1, -0.2, 0.3]).as_matrix()
    assert rot.rotation_difference(R, np.eye(3)) == pytest.approx(np.linalg.norm([0.1, -0.2, 0.3]))
    assert rot.rotation_difference(R, R) == pytest.approx(0.0, abs=1e-7)

# -- hostile input: the adversarial QA's regression tests for this module (the cross-module input
# -- matrix is test_adversarial.py; the scene is reference.py's matrix scene) ------------------------


@pytest.mark.parametrize("scale", [1e150, 1e200, 1e300])
def test_huge_R_is_refused_before_R_transpose_R_overflows(scale):
    # R^T R and det R overflowed first (RuntimeWarnings, and inf or NaN in the comparison).
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match=r"R must be orthonormal .*got an entry of size .* \(> 1\)"):
            rotations.matrix_to_quaternion(MATRIX_R * scale)


# ---------------------------------------------------------------------------
# Rodrigues step by step, and q v q*


def test_rodrigues_parts_split_v_along_and_across_the_axis():
    axis, v = np.array([0.3, -0.2, 1.0]), np.array([[1.0, 2.0, -0.5], [0.0, 0.0, 3.0]])
    v_par, v_perp, wxv = rot.rodrigues_parts(axis, v)
    w = axis / np.linalg.norm(axis)
    np.testing.assert_allclose(v_par + v_perp, v)
    np.testing.assert_allclose(v_perp @ w, 0.0, atol=1e-15)
    np.testing.assert_allclose(np.cross(v_par, w), 0.0, atol=1e-15)
    np.testing.assert_allclose(np.sum(wxv * v_perp, axis=1), 0.0, atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(wxv, axis=1), np.linalg.norm(v_perp, axis=1))


def test_rodrigues_parts_of_a_vector_along_the_axis():
    v_par, v_perp, wxv = rot.rodrigues_parts([0, 0, 2.0], [0, 0, 5.0])
    np.testing.assert_allclose(v_par, [0, 0, 5.0])
    assert not v_perp.any() and not wxv.any()
    # ... which every rotation about that axis leaves where it is.
    np.testing.assert_allclose(rot.rodrigues_rotate([0, 0, 2.0], 1.234, [0, 0, 5.0]), [0, 0, 5.0])


@SETTINGS
@given(st.lists(st.floats(-3, 3), min_size=3, max_size=3).filter(lambda a: np.linalg.norm(a) > 1e-3),
       st.floats(-2 * PI, 2 * PI), st.lists(st.floats(-10, 10), min_size=3, max_size=3))
def test_rodrigues_rotate_is_the_rodrigues_matrix_and_cv2(axis, theta, v):
    got = rot.rodrigues_rotate(axis, theta, v)
    np.testing.assert_allclose(got, rot.axis_angle_to_matrix(axis, theta) @ v, atol=1e-12 * (1 + np.abs(v).max()))
    rvec = theta * np.asarray(axis) / np.linalg.norm(axis)
    np.testing.assert_allclose(got, cv2.Rodrigues(rvec)[0] @ v, atol=1e-9 * (1 + np.abs(v).max()))


def test_rodrigues_rotate_broadcasts_angles_and_vectors():
    thetas = np.linspace(0, 2 * PI, 5)
    out = rot.rodrigues_rotate([0, 0, 1.0], thetas, [1.0, 0, 0])
    np.testing.assert_allclose(out[:, :2], np.column_stack([np.cos(thetas), np.sin(thetas)]), atol=1e-15)
    with pytest.raises(ValueError, match="axis must be a nonzero vector"):
        rot.rodrigues_rotate([0, 0, 0], 1.0, [1.0, 0, 0])
    with pytest.raises(ValueError, match="leading shapes"):
        rot.rodrigues_rotate(np.ones((2, 3)), np.ones(3), [1.0, 0, 0])


@SETTINGS
@given(st.lists(st.floats(-2, 2), min_size=4, max_size=4).filter(lambda q: np.linalg.norm(q) > 1e-3),
       st.lists(st.floats(-10, 10), min_size=3, max_size=3))
def test_quaternion_rotate_is_R_of_q_and_scipy(q, v):
    got = rot.quaternion_rotate(q, v)
    np.testing.assert_allclose(got, rot.quaternion_to_matrix(q) @ v, atol=1e-12 * (1 + np.abs(v).max()))
    qs = np.asarray(q) / np.linalg.norm(q)
    scipy_q = np.array([qs[1], qs[2], qs[3], qs[0]])  # scipy is scalar last
    np.testing.assert_allclose(got, Rotation.from_quat(scipy_q).apply(v), atol=1e-9 * (1 + np.abs(v).max()))
    np.testing.assert_allclose(rot.quaternion_rotate(-np.asarray(q), v), got, atol=1e-12 * (1 + np.abs(v).max()))


def test_quaternion_rotate_uses_the_half_angle():
    theta = deg = np.radians(70.0)
    q = rot.axis_angle_to_quaternion([1.0, 1.0, 0], theta)
    np.testing.assert_allclose(rot.quaternion_rotate(q, [0, 0, 1.0]), rot.rodrigues_rotate([1.0, 1.0, 0], theta, [0, 0, 1.0]),
                               atol=1e-15)
    # A quaternion built with the full angle turns by twice the angle.
    wrong = np.concatenate([[np.cos(deg)], np.sin(deg) * np.array([1.0, 1.0, 0]) / np.sqrt(2)])
    np.testing.assert_allclose(rot.quaternion_rotate(wrong, [0, 0, 1.0]),
                               rot.rodrigues_rotate([1.0, 1.0, 0], 2 * theta, [0, 0, 1.0]), atol=1e-15)


def test_quaternion_rotate_normalises_and_refuses_zero():
    q = np.array([0.9, 0.1, -0.3, 0.2])
    v = np.array([1.0, -2.0, 0.5])
    np.testing.assert_allclose(rot.quaternion_rotate(1e-150 * q, v), rot.quaternion_rotate(q, v), atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(rot.quaternion_rotate(7.0 * q, v)), np.linalg.norm(v))
    with pytest.raises(ValueError, match="q must be a nonzero vector of length 4, got the zero vector"):
        rot.quaternion_rotate([0.0, 0.0, 0.0, 0.0], v)
    with pytest.raises(ValueError, match=r"v must have shape \(\.\.\., 3\)"):
        rot.quaternion_rotate(q, [1.0, 2.0])


# ---------------------------------------------------------------------------
# the edges of the float64 range, batch and one at a time, against independent oracles
#
# Angles at and near 0, pi and 2 pi, half turns, gimbal lock, axes and quaternions from 1e-300 to
# 1e300. The oracles are scipy's Rotation (given unit axes and quaternions, normalised here) and the
# notes' formulas typed into the test. Every conversion is one formula, run on a batch and on each
# element alone: both must agree with the oracle to EDGE_ATOL.

#: Entries of rotation matrices and unit quaternions are O(1): rounding is a few 1e-16.
EDGE_ATOL = 1e-14

EDGE_ANGLES = np.array([0.0, 1e-300, 1e-12, 1e-8, 0.5, PI - 1e-12, PI, PI + 1e-12, -PI, 2 * PI - 1e-12, 2 * PI,
                        -3.0, 100.0])


def units(v):
    """Unit vectors, the largest component divided out first (the test's own normalisation)."""
    v = np.asarray(v, dtype=float)
    u = v / np.abs(v).max(axis=-1, keepdims=True)
    return u / np.linalg.norm(u, axis=-1, keepdims=True)


def edge_axis_angle(rng, n=200):
    """Axes of every size (1e-300 to 1e300) and angles including the edges, n random ones first."""
    axis = rng.normal(size=(n + len(EDGE_ANGLES) + 4, 3))
    theta = np.concatenate([rng.uniform(-7, 7, n), EDGE_ANGLES, [0.3, 0.3, 2.0, 2.0]])
    axis[-4:] *= np.array([1e-300, 1e300, 1e-160, 1e160])[:, None]
    return axis, theta


def edge_quaternions(rng, n=200):
    """Non-unit quaternions, half turns (q0 = 0), the identity, tiny and huge scales."""
    q = rng.normal(size=(n, 4))
    edges = np.array([[1, 0, 0, 0], [-1, 0, 0, 0], [0, 0, -1, 0], [0, 0.6, -0.8, 0], [0, 0, 0, -2],
                      [1, 1e-12, 0, 0], [1e-12, 1, 0, 0], [3e-300, 1e-300, 0, 2e-300], [1e300, 2e300, 0, -1e300]])
    return np.vstack([q, edges])


def edge_matrices(rng, n=200):
    """Random rotations, the identity, turns near and at pi (half turns) and tiny turns (scipy's matrices)."""
    Rs = [Rotation.from_quat(units(rng.normal(size=(n, 4)))).as_matrix()]
    for theta in (0.0, 1e-12, 1e-6, PI - 1e-9, PI - 1e-12, PI):
        Rs.append(Rotation.from_rotvec(units(rng.normal(size=(3, 3))) * theta).as_matrix())
    Rs.append([2 * np.outer([0.6, -0.8, 0], [0.6, -0.8, 0]) - np.eye(3)])  # an exact half turn
    return np.concatenate(Rs)


def batch_and_each(fn, *args):
    """fn on the whole batch, and fn on each element alone (floats for angles), stacked."""
    batch = fn(*args)
    each = [fn(*(float(a[i]) if np.ndim(a) == 1 else a[i] for a in args)) for i in range(len(args[0]))]
    if isinstance(batch, tuple):
        return batch, tuple(np.array([e[k] for e in each]) for k in range(len(batch)))
    return batch, np.array(each)


def canonical(q):
    """The test's canonical sign: first nonzero component positive."""
    q = np.array(q, dtype=float)
    for row in q.reshape(-1, 4):
        if row[np.flatnonzero(row)[0]] < 0:
            row *= -1
    return q


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_axis_angle_at_the_edges_matches_scipy_and_the_half_angle_formula(seed):
    axis, theta = edge_axis_angle(np.random.default_rng(seed))
    w = units(axis)
    for got in batch_and_each(rot.axis_angle_to_matrix, axis, theta):
        np.testing.assert_allclose(got, Rotation.from_rotvec(w * theta[:, None]).as_matrix(), rtol=0, atol=EDGE_ATOL)
    half = np.column_stack([np.cos(theta / 2), w * np.sin(theta / 2)[:, None]])  # the notes' (cos, w sin)
    for got in batch_and_each(rot.axis_angle_to_quaternion, axis, theta):
        np.testing.assert_allclose(got, half, rtol=0, atol=EDGE_ATOL)


@pytest.mark.parametrize("seed", [0, 1])
def test_quaternions_at_the_edges_match_scipy_and_the_atan2_angle(seed):
    q = edge_quaternions(np.random.default_rng(seed))
    u = units(q)
    for got in batch_and_each(rot.quaternion_to_matrix, q):
        np.testing.assert_allclose(got, Rotation.from_quat(u, scalar_first=True).as_matrix(), rtol=0, atol=EDGE_ATOL)
    c = canonical(u)
    v = c[:, 1:]
    expected_theta = 2 * np.arctan2(np.linalg.norm(v, axis=1), c[:, 0])
    turns = np.abs(v).max(axis=1) > 0  # not the identity, whose axis is (1, 0, 0) by convention
    expected_axis = np.tile([1.0, 0.0, 0.0], (len(q), 1))
    expected_axis[turns] = units(v[turns])
    for axis, theta in batch_and_each(rot.quaternion_to_axis_angle, q):
        np.testing.assert_allclose(theta, expected_theta, rtol=0, atol=EDGE_ATOL)
        np.testing.assert_allclose(axis, expected_axis, rtol=0, atol=EDGE_ATOL)


@pytest.mark.parametrize("seed", [0, 1])
def test_matrices_at_the_edges_match_scipy_quaternions_and_angles(seed):
    R = edge_matrices(np.random.default_rng(seed))
    expected = canonical(Rotation.from_matrix(R).as_quat(scalar_first=True, canonical=True))
    for got in batch_and_each(rot.matrix_to_quaternion, R):
        np.testing.assert_allclose(got, expected, rtol=0, atol=EDGE_ATOL)
    # Within rounding of pi the axis and its negative describe R equally well (the sign follows a q0 of
    # size 1e-16), so the axis is judged by the matrix it gives.
    for axis, theta in batch_and_each(rot.matrix_to_axis_angle, R):
        np.testing.assert_allclose(theta, Rotation.from_matrix(R).magnitude(), rtol=0, atol=EDGE_ATOL)
        np.testing.assert_allclose(Rotation.from_rotvec(axis * theta[:, None]).as_matrix(), R, rtol=0, atol=EDGE_ATOL)


@pytest.mark.parametrize("seed", [0, 1])
def test_euler_angles_match_scipy_away_from_gimbal_lock(seed, no_gimbal_warning):
    rng = np.random.default_rng(seed)
    omega, kappa = rng.uniform(-PI, PI, (2, 200))
    phi = rng.uniform(-PI / 2 + 1e-3, PI / 2 - 1e-3, 200)
    angles = np.column_stack([omega, phi, kappa])
    R = Rotation.from_euler("xyz", angles).inv().as_matrix()  # the notes' Rx Ry Rz
    for got in batch_and_each(rot.euler_to_matrix, omega, phi, kappa):
        np.testing.assert_allclose(got, R, rtol=0, atol=EDGE_ATOL)
    for got in batch_and_each(rot.matrix_to_euler, R):
        np.testing.assert_allclose(np.column_stack(got), angles, rtol=0, atol=1e-12)  # atan2 of O(1) entries


def test_euler_angles_at_and_next_to_gimbal_lock_reproduce_the_matrix():
    rng = np.random.default_rng(3)
    n = 40
    phi = np.concatenate([np.full(n // 4, PI / 2), np.full(n // 4, -PI / 2), np.full(n // 4, PI / 2 - 1e-9),
                          np.full(n - 3 * (n // 4), -PI / 2 + 1e-11)])
    omega, kappa = rng.uniform(-PI, PI, (2, n))
    R = Rotation.from_euler("xyz", np.column_stack([omega, phi, kappa])).inv().as_matrix()
    for got in batch_and_each(rot.euler_to_matrix, omega, phi, kappa):
        np.testing.assert_allclose(got, R, rtol=0, atol=EDGE_ATOL)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GimbalLockWarning)
        results = batch_and_each(rot.matrix_to_euler, R)
    # At lock only omega -+ kappa is defined: the angles are judged by the matrix they give back.
    for got in results:
        np.testing.assert_allclose(Rotation.from_euler("xyz", np.column_stack(got)).inv().as_matrix(), R,
                                   rtol=0, atol=1e-13)


@pytest.mark.parametrize("seed", [0, 1])
def test_slerp_at_the_edges_matches_the_sine_formula(seed):
    rng = np.random.default_rng(seed)
    q0, q1 = rng.normal(size=(2, 200, 4))
    t = rng.uniform(-0.5, 1.5, 200)
    # The ends, opposite hemispheres, nearly equal and nearly opposite quaternions, huge and tiny scales.
    t[:4] = [0.0, 1.0, 0.5, 0.5]
    q1[2] = -q0[2] + 1e-3
    q1[3] = q0[3] * (1 + 1e-9) + 1e-7
    q0[4], q1[4] = q0[4] * 1e-300, q1[4] * 1e300
    a, b = units(q0), units(q1)
    b = np.where(np.sum(a * b, axis=1, keepdims=True) < 0, -b, b)
    Omega = 2 * np.arctan2(np.linalg.norm(a - b, axis=1), np.linalg.norm(a + b, axis=1))[:, None]
    far = Omega[:, 0] > 1e-6
    expected = (np.sin((1 - t[:, None]) * Omega) * a + np.sin(t[:, None] * Omega) * b) / np.sin(Omega)
    for got in batch_and_each(rot.slerp, q0, q1, t):
        np.testing.assert_allclose(got[far], expected[far], rtol=0, atol=EDGE_ATOL)
        near = units((1 - t[~far, None]) * a[~far] + t[~far, None] * b[~far])  # the normalised lerp
        np.testing.assert_allclose(got[~far], near, rtol=0, atol=EDGE_ATOL)


# -- each argument checked once ------------------------------------------------------------------


def test_quaternion_rotate_checks_q_and_v_once(calls_of):
    q, v = rot.axis_angle_to_quaternion([0.0, 0.6, 0.8], 1.2), np.array([[1.0, 2.0, 3.0], [-1.0, 0.5, 0.0]])
    expected = rot.quaternion_rotate(q, v)
    calls = calls_of(rot, "as_array")
    np.testing.assert_array_equal(rot.quaternion_rotate(q, v), expected)
    assert [args[1] for args in calls] == ["v"]
    np.testing.assert_allclose(expected, v @ rot.quaternion_to_matrix(q).T, atol=1e-15)


def test_unchecked_quaternion_products_are_the_same_formula():
    p, q = np.array([0.5, -0.1, 0.7, 0.2]), np.array([[0.1, 0.2, 0.3, 0.4], [1.0, 0.0, 0.0, 0.0]])
    np.testing.assert_array_equal(rot.quaternion_multiply(p, q, check=False), rot.quaternion_multiply(p, q))
    np.testing.assert_array_equal(rot.quaternion_conjugate(q, check=False), rot.quaternion_conjugate(q))


# -- one rotation: the checks' number paths ------------------------------------------------------


@pytest.mark.parametrize("scale", [5e-324, 1e-320, 1e-300, 1e-150, 1.0, 1e150, 1e300, 1.7e308])
def test_one_axis_normalises_as_a_batch_does(scale):
    axis = np.array([0.2, -0.3, 0.9]) * scale if scale > 1e-300 else np.array([1.0, 1.0, 0.0]) * scale
    one = rot.axis_angle_to_matrix(axis, 0.7)
    batch = rot.axis_angle_to_matrix(axis[None], [0.7])[0]
    np.testing.assert_allclose(one, batch, rtol=0, atol=4e-16)
    unit = axis / scale / np.linalg.norm(axis / scale)  # subnormal axes: the direction their bits still hold
    np.testing.assert_allclose(one, Rotation.from_rotvec(0.7 * unit).as_matrix(), atol=1e-15)


@pytest.mark.parametrize("theta", [float("nan"), float("inf"), -float("inf")])
def test_one_python_float_angle_is_still_checked(theta):
    with pytest.raises(ValueError, match=r"theta must be finite, got 1 NaN or infinite value"):
        rot.axis_angle_to_matrix([0.0, 0.0, 1.0], theta)


def test_one_zero_axis_is_still_refused():
    for axis in ([0.0, 0.0, 0.0], np.zeros(3), [0.0, -0.0, 0.0]):
        with pytest.raises(ValueError, match="axis must be a nonzero vector of length 3, got the zero vector"):
            rot.axis_angle_to_matrix(axis, 0.3)


@pytest.mark.parametrize("tiny", [5e-324, 1e-323, 3e-320, 1e-310, 1e-300])
def test_axis_of_a_subnormal_turn_is_a_unit_vector(tiny):
    # Found by hypothesis: |v| of parts 5e-324 rounds to 5e-324 itself, and the axis came out as (1, 1, 0).
    R = np.array([[1.0, 0.0, 2 * tiny], [0.0, 1.0, -2 * tiny], [-2 * tiny, 2 * tiny, 1.0]])
    for axis in (rot.matrix_to_axis_angle(R)[0], rot.matrix_to_axis_angle(np.stack([R, np.eye(3)]))[0][0]):
        assert np.linalg.norm(axis) == pytest.approx(1.0, abs=1e-15)
        np.testing.assert_allclose(axis, [1 / np.sqrt(2), 1 / np.sqrt(2), 0.0], atol=1e-15)


# ---------------------------------------------------------------------------
# the half angle from one tangent (axis_angle_to_matrix's sine and cosine)

#: Angles where sine or cosine of the half angle is 0 or 1, each side of them, tiny and huge ones.
TANGENT_THETAS = np.concatenate([
    np.pi * np.arange(-8, 9) / 2,
    np.pi * np.arange(-8, 9) / 2 + 1e-9,
    np.pi * np.arange(-8, 9) / 2 - 1e-9,
    [1e-300, 1e-8, -1e-8, np.nextafter(np.pi, 0), np.nextafter(2 * np.pi, 0), 1e3, 1e6, 1e10],
    np.random.default_rng(7).uniform(-20, 20, 2000),
])


def test_half_angle_from_tangent_is_exact_to_two_units_in_the_last_place():
    mpmath = pytest.importorskip("mpmath")
    mpmath.mp.dps = 40
    s2, c2 = rot.half_angle_from_tangent(np.tan(TANGENT_THETAS / 4))
    exact = np.array([(float(mpmath.sin(mpmath.mpf(x) / 2)), float(mpmath.cos(mpmath.mpf(x) / 2)))
                      for x in TANGENT_THETAS])
    np.testing.assert_allclose(s2, exact[:, 0], rtol=0, atol=2.3e-16)
    np.testing.assert_allclose(c2, exact[:, 1], rtol=0, atol=2.3e-16)
    tiny = np.abs(TANGENT_THETAS) < 1e-7  # relative accuracy where the sine is tiny (k = 2 s2^2 is of order theta^2)
    np.testing.assert_allclose(s2[tiny], exact[tiny, 0], rtol=4.5e-16, atol=0)


def test_axis_angle_to_matrix_through_the_tangent_matches_sin_and_cos_at_every_edge_angle():
    axis = np.random.default_rng(3).normal(size=(len(TANGENT_THETAS), 3))
    R = rot.axis_angle_to_matrix(axis, TANGENT_THETAS)
    x, y, z = units(axis).T
    c, s = np.cos(TANGENT_THETAS), np.sin(TANGENT_THETAS)
    v = 2 * np.sin(TANGENT_THETAS / 2) ** 2  # 1 - cos, to full relative accuracy for tiny angles
    notes = np.array([
        [c + x * x * v, x * y * v - z * s, y * s + x * z * v],
        [z * s + x * y * v, c + y * y * v, -x * s + y * z * v],
        [-y * s + x * z * v, x * s + y * z * v, c + z * z * v],
    ]).transpose(2, 0, 1)
    np.testing.assert_allclose(R, notes, rtol=0, atol=2e-15)
    # scipy takes theta * w, whose length is theta only to rounding: a fair peer up to a whole turn.
    turns = np.abs(TANGENT_THETAS) <= 2 * np.pi
    peer = Rotation.from_rotvec(units(axis[turns]) * TANGENT_THETAS[turns, None]).as_matrix()
    np.testing.assert_allclose(R[turns], peer, rtol=0, atol=2e-15)
    one = [rot.axis_angle_to_matrix(a, float(t)) for a, t in zip(axis[::97], TANGENT_THETAS[::97])]
    # One rotation takes np.tan of a number, a batch its vector loop: they may differ in the last bit.
    np.testing.assert_allclose(np.array(one), R[::97], rtol=0, atol=4.5e-16)
