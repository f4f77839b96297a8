"""Tests for camtheory.poses: 4x4 poses, camera-to-world and back, other Euler conventions, exp and log.

Oracles: scipy's Rotation (from_euler 'ZYX' and 'ZYZ', rotvec) and matrix exponential
(scipy.linalg.expm of the 4x4 twist matrix), OpenCV's Rodrigues, and the chain of eq. 1 applied
step by step.
"""

import warnings

import cv2
import numpy as np
import pytest
from scipy.linalg import expm
from scipy.spatial.transform import Rotation

from camtheory import poses as S
from camtheory.frames import look_at, object_to_camera
from camtheory.rotations import GimbalLockWarning, euler_to_matrix

R0, T0 = euler_to_matrix(0.3, -0.2, 0.9), np.array([1.0, 2.0, 3.0])


def random_pose(rng):
    return Rotation.random(random_state=rng.integers(1 << 31)).as_matrix(), rng.normal(size=3) * 5


# -- 4x4 poses ----------------------------------------------------------------------------------------


def test_pose_matrix_is_eq_1_in_homogeneous_coordinates(rng):
    X = rng.normal(size=(10, 3))
    G = S.pose_matrix(R0, T0)
    assert np.allclose((np.column_stack([X, np.ones(10)]) @ G.T)[:, :3], object_to_camera(X, R0, T0))
    assert np.array_equal(G[3], [0, 0, 0, 1])
    assert np.allclose(S.transform_points(G, X), object_to_camera(X, R0, T0))
    R, T = S.pose_parts(G)
    assert np.array_equal(R, R0) and np.array_equal(T, T0)


def test_composing_is_applying_one_pose_after_the_other(rng):
    (Rab, Tab), (Rbc, Tbc) = random_pose(rng), random_pose(rng)
    X = rng.normal(size=(5, 3))
    G_ac = S.compose_poses(S.pose_matrix(Rab, Tab), S.pose_matrix(Rbc, Tbc))
    step_by_step = object_to_camera(object_to_camera(X, Rbc, Tbc), Rab, Tab)
    assert np.allclose(S.transform_points(G_ac, X), step_by_step)
    # The order matters.
    G_ca = S.compose_poses(S.pose_matrix(Rbc, Tbc), S.pose_matrix(Rab, Tab))
    assert not np.allclose(G_ac, G_ca)


def test_the_inverse_pose_inverts_rotation_and_translation(rng):
    R, T = random_pose(rng)
    G = S.pose_matrix(R, T)
    Gi = S.invert_pose(G)
    assert np.allclose(Gi @ G, np.eye(4)) and np.allclose(G @ Gi, np.eye(4))
    assert np.allclose(Gi, np.linalg.inv(G))
    # Inverting the rotation alone (the common bug) is a different pose.
    half = S.pose_matrix(R.T, T)
    assert not np.allclose(half @ G, np.eye(4))


def test_camera_to_world_gives_the_centre_and_the_axes(rng):
    eye, target = np.array([4.0, -3.0, 2.0]), np.array([0.5, 0.2, 0.1])
    R, T = look_at(eye, target)
    R_wc, C = S.camera_to_world(R, T)
    assert np.allclose(C, eye)
    axis = (target - eye) / np.linalg.norm(target - eye)
    assert np.allclose(R_wc[:, 2], axis)  # the third column: the optical axis in the world
    R2, T2 = S.world_to_camera(R_wc, C)
    assert np.allclose(R2, R) and np.allclose(T2, T)
    # T is not the centre: it is the world origin seen from the camera.
    assert not np.allclose(T, eye)


def test_poses_broadcast_over_batches(rng):
    Rs = Rotation.random(6, random_state=1).as_matrix().reshape(2, 3, 3, 3)
    Ts = rng.normal(size=(2, 3, 3))
    G = S.pose_matrix(Rs, Ts)
    assert G.shape == (2, 3, 4, 4)
    Gi = S.invert_pose(G)
    assert np.allclose(S.compose_poses(G, Gi), np.eye(4))
    assert np.allclose(S.compose_poses(G[0, 0], Gi)[0, 0], np.eye(4))
    assert np.allclose(S.pose_matrix(Rs[0, 0], Ts)[1, 2, :3, 3], Ts[1, 2])


def test_a_4x4_that_is_no_pose_is_refused():
    bad = S.pose_matrix(R0, T0)
    bad[3, 0] = 0.5
    with pytest.raises(ValueError, match=r"G must be a 4x4 pose .*last row"):
        S.invert_pose(bad)
    mirror = S.pose_matrix(R0, T0)
    mirror[:3, 0] *= -1
    with pytest.raises(ValueError, match=r"G\[:3, :3\] must have determinant \+1"):
        S.pose_parts(mirror)


# -- other Euler conventions ---------------------------------------------------------------------------


def test_roll_pitch_yaw_is_scipys_ZYX_and_the_books_R_transposed(rng):
    a = rng.uniform(-1.5, 1.5, (20, 3))
    R = S.rpy_to_matrix(a[:, 0], a[:, 1], a[:, 2])
    assert np.allclose(R, Rotation.from_euler("ZYX", a[:, ::-1]).as_matrix())
    assert np.allclose(R, np.swapaxes(euler_to_matrix(a[:, 0], a[:, 1], a[:, 2]), -1, -2))
    back = np.array(S.matrix_to_rpy(R)).T
    assert np.allclose(back, a)


def test_zyz_is_scipys_ZYZ_and_comes_back(rng):
    a = np.column_stack([rng.uniform(-3, 3, 20), rng.uniform(0.01, 3.1, 20), rng.uniform(-3, 3, 20)])
    R = S.zyz_to_matrix(*a.T)
    assert np.allclose(R, Rotation.from_euler("ZYZ", a).as_matrix())
    assert np.allclose(np.array(S.matrix_to_zyz(R)).T, a)


@pytest.mark.parametrize("beta", [0.0, np.pi, 1e-14])
def test_zyz_at_gimbal_lock_warns_and_still_reproduces_R(beta):
    R = S.zyz_to_matrix(0.3, beta, 0.4)
    with pytest.warns(GimbalLockWarning, match="gimbal lock"):
        alpha, b, gamma = S.matrix_to_zyz(R)
    assert gamma == 0.0
    # Setting gamma = 0 changes R by about sin(beta) at most (below ZYZ_GIMBAL_TOL).
    assert np.abs(S.zyz_to_matrix(alpha, b, gamma) - R).max() <= 2 * abs(np.sin(beta)) + 1e-15


def test_zyz_next_to_gimbal_lock_reproduces_R_to_rounding():
    R = S.zyz_to_matrix(0.3, 1e-9, 0.4)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        angles = S.matrix_to_zyz(R)
    assert np.abs(S.zyz_to_matrix(*angles) - R).max() < 4e-16


def test_roll_pitch_yaw_at_gimbal_lock_warns():
    with pytest.warns(GimbalLockWarning):
        roll, pitch, yaw = S.matrix_to_rpy(S.rpy_to_matrix(0.3, np.pi / 2, 0.2))
    assert pitch == pytest.approx(np.pi / 2) and yaw == 0.0


def test_angle_names_are_in_the_errors():
    with pytest.raises(ValueError, match="pitch must be"):
        S.rpy_to_matrix(0.1, "x", 0.3)
    with pytest.raises(ValueError, match="gamma must be"):
        S.zyz_to_matrix(0.1, 0.2, np.nan)


# -- small rotations, exp and log ---------------------------------------------------------------------


def test_skew_matrix_is_the_cross_product(rng):
    w, v = rng.normal(size=(5, 3)), rng.normal(size=(5, 3))
    assert np.allclose((S.skew_matrix(w) @ v[..., None])[..., 0], np.cross(w, v))


def test_a_small_rotation_is_first_order(rng):
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    t = np.array([1e-2, 1e-3, 1e-4])
    errors = np.array([np.abs(S.small_rotation(a * axis) - S.so3_exp(a * axis)).max() for a in t])
    # The error is [w]x^2 / 2 to leading order: it falls with |w|^2, and stays below |w|^2 / 2.
    assert np.allclose(errors / t**2, errors[-1] / t[-1] ** 2, rtol=1e-3)
    assert np.all(errors <= t**2 / 2)
    R = S.small_rotation(1e-3 * axis)
    # Not a rotation: R^T R = I - [w]x^2 = I + |w|^2 I - w w^T, off by |w|^2 at most.
    assert 1e-7 < np.abs(R.T @ R - np.eye(3)).max() <= 1e-6


def test_so3_exp_is_rodrigues_and_log_comes_back(rng):
    w = rng.normal(size=(20, 3))
    w *= (rng.uniform(0, np.pi, 20) / np.linalg.norm(w, axis=1))[:, None]
    R = S.so3_exp(w)
    assert np.allclose(R, Rotation.from_rotvec(w).as_matrix())
    assert np.allclose(R[0], cv2.Rodrigues(w[0])[0])
    assert np.allclose(S.so3_log(R), w)
    assert np.array_equal(S.so3_exp([0.0, 0.0, 0.0]), np.eye(3))
    assert np.array_equal(S.so3_log(np.eye(3)), np.zeros(3))
    tiny = np.array([1e-300, 0.0, 0.0])
    assert np.allclose(S.so3_exp(tiny), np.eye(3)) and np.allclose(S.so3_log(S.so3_exp([1e-9, 2e-9, 0])), [1e-9, 2e-9, 0])


def _twist_matrix(xi):
    M = np.zeros((4, 4))
    M[:3, :3] = S.skew_matrix(xi[3:])
    M[:3, 3] = xi[:3]
    return M


@pytest.mark.parametrize("angle", [0.0, 1e-9, 1e-3, 9.99e-3, 1.001e-2, 0.5, 3.0])
def test_se3_exp_is_the_matrix_exponential_and_log_comes_back(rng, angle):
    # Around the switch to the Taylor series (1e-2) as well as far from it.
    w = rng.normal(size=3)
    w *= angle / np.linalg.norm(w)
    xi = np.concatenate([rng.normal(size=3) * 3, w])
    G = S.se3_exp(xi)
    assert np.allclose(G, expm(_twist_matrix(xi)), rtol=0, atol=1e-14)
    assert np.allclose(S.se3_log(G), xi, rtol=0, atol=1e-12)


def test_se3_exp_without_turning_is_a_translation():
    G = S.se3_exp([1.0, 2.0, 3.0, 0.0, 0.0, 0.0])
    assert np.array_equal(G, S.pose_matrix(np.eye(3), [1.0, 2.0, 3.0]))


# -- each argument checked once ------------------------------------------------------------------


@pytest.mark.parametrize("convert", [S.camera_to_world, S.world_to_camera])
def test_pose_conversions_check_the_rotation_once(convert, calls_of):
    R = euler_to_matrix(0.3, -0.2, 1.1)
    expected = convert(R, [0.5, -1.0, 4.0])
    calls = calls_of(S, "as_rotation")
    for a, b in zip(convert(R, [0.5, -1.0, 4.0]), expected):
        np.testing.assert_array_equal(a, b)
    assert len(calls) == 1


@pytest.mark.parametrize("function, args", [
    (S.pose_matrix, (euler_to_matrix(0.3, -0.2, 1.1), np.array([0.5, -1.0, 4.0]))),
    (S.invert_pose, (S.pose_matrix(euler_to_matrix(0.3, -0.2, 1.1), [0.5, -1.0, 4.0]),)),
    (S.pose_parts, (S.pose_matrix(euler_to_matrix(0.3, -0.2, 1.1), [0.5, -1.0, 4.0]),)),
], ids=lambda a: getattr(a, "__name__", ""))
def test_unchecked_pose_formula_is_the_same_formula(function, args):
    # The unchecked call takes float arrays, as a checking caller hands them on.
    np.testing.assert_equal(function(*args, check=False), function(*args))
