"""Chapter 9: poses as 4x4 transforms in SE(3), other Euler conventions, small rotations and the exponential map.

The pose of eq. 1, ``Xc = R X + T``, is one matrix in homogeneous coordinates::

    (Xc, 1) = G (X, 1),    G = [[R, T], [0, 0, 0, 1]]      (pose_matrix)

``G`` maps object (world) coordinates to camera coordinates: the
**world-to-camera** pose, the one a projection needs. Chaining frames
multiplies their matrices (:func:`compose_poses`: ``G_ac = G_ab G_bc`` maps
frame c to frame a), and undoing one inverts it,
``G^-1 = [[R^T, -R^T T], [0, 1]]`` (:func:`invert_pose`): the rotation
*and* the translation change. The inverse of the world-to-camera pose is the
**camera-to-world** pose, ``(R^T, C)`` with ``C = -R^T T`` the centre and the
columns of ``R^T`` the camera's axes in the world (:func:`camera_to_world`);
confusing the two, or inverting R but not T, is the commonest bug in code
that handles cameras (:func:`world_to_camera` goes back).

Three ways to write a rotation with three angles, side by side:

* the book's ``R = Rx(omega) Ry(phi) Rz(kappa)`` of frame rotations
  (:func:`camtheory.rotations.euler_to_matrix`);
* **roll, pitch, yaw** (aerospace and robotics, z-y-x): the body-to-world
  rotation ``Az(yaw) Ay(pitch) Ax(roll)`` of point rotations
  (:func:`rpy_to_matrix`); it is the transpose of the book's matrix with
  ``(omega, phi, kappa) = (roll, pitch, yaw)``;
* **ZYZ** (mechanics, robot wrists): ``Az(alpha) Ay(beta) Az(gamma)``
  (:func:`zyz_to_matrix`), locked at ``beta = 0`` and ``beta = pi``.

Here ``A`` is a point rotation (active, right hand),
``Ax(a) = rotation_x(-a)``: the book's factors turn the frame.

For a small rotation vector w, ``R ~ I + [w]x`` (:func:`small_rotation`,
error of order ``|w|^2``); exactly, ``R = exp([w]x)`` (:func:`so3_exp`,
Rodrigues' formula for the axis ``w / |w|`` and the angle ``|w|``), whose
inverse is :func:`so3_log`. A pose has the same: a twist ``xi = (v, w)``
gives ``exp(xi) = [[exp([w]x), V v], [0, 1]]`` (:func:`se3_exp`,
:func:`se3_log`), the motion at constant velocity for unit time.
"""

import warnings

import numpy as np

from camtheory._numeric import norm
from camtheory._validate import INTRINSIC_RTOL, as_array, as_points, as_rotation, broadcast_shapes, check_result
from camtheory.rotations import (
    GimbalLockWarning,
    axis_angle_to_matrix,
    euler_to_matrix,
    matrix_to_axis_angle,
    matrix_to_euler,
    rotation_y,
    rotation_z,
)

__all__ = [
    "pose_matrix",
    "pose_parts",
    "compose_poses",
    "invert_pose",
    "transform_points",
    "camera_to_world",
    "world_to_camera",
    "rpy_to_matrix",
    "matrix_to_rpy",
    "zyz_to_matrix",
    "matrix_to_zyz",
    "skew_matrix",
    "small_rotation",
    "so3_exp",
    "so3_log",
    "se3_exp",
    "se3_log",
]

#: ``|sin beta|`` below which ZYZ angles are at gimbal lock (as ``GIMBAL_TOL`` for ``|cos phi|``).
ZYZ_GIMBAL_TOL = 1e-12

#: Below this angle the coefficients of ``V`` use their Taylor series (exact to rounding there).
_SERIES_ANGLE = 1e-2


# ----------------------------------------------------------------------------------------- 4x4 poses


def _translations(T, name="T"):
    return as_array(T, name, (3,))


def pose_matrix(R, T, *, check=True):
    """The 4x4 pose ``G = [[R, T], [0, 0, 0, 1]]``: ``(Xc, 1) = G (X, 1)`` is eq. 1.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotations (world-to-camera, as in eq. 1).
    T : array_like, shape (..., 3)
        Translations: the world origin in camera coordinates; broadcast against R.
    check : bool
        Validate the arguments (the default). False is for a caller that has
        validated them; they are then used as given.

    Returns
    -------
    G : ndarray, shape (..., 4, 4)
    """
    if check:
        R = as_rotation(R, "R")
        T = _translations(T)
    shape = broadcast_shapes({"R": R.shape[:-2], "T": T.shape[:-1]}, "leading shapes")
    G = np.zeros(shape + (4, 4))
    G[..., :3, :3] = R
    G[..., :3, 3] = T
    G[..., 3, 3] = 1.0
    return G


def _as_pose_matrix(G, name="G"):
    """Checked 4x4 poses: a rotation block and the last row (0, 0, 0, 1)."""
    G = as_array(G, name, (4, 4))
    last = np.abs(G[..., 3, :] - [0.0, 0.0, 0.0, 1.0]).max(initial=0.0)
    if last > INTRINSIC_RTOL:
        raise ValueError(f"{name} must be a 4x4 pose [[R, T], [0, 0, 0, 1]], got a last row off by {last:.3g}")
    as_rotation(G[..., :3, :3], f"{name}[:3, :3]")
    return G


def pose_parts(G, *, check=True):
    """The rotation and translation of 4x4 poses: ``(G[:3, :3], G[:3, 3])``.

    Parameters
    ----------
    G : array_like, shape (..., 4, 4)
    check : bool
        Validate the arguments (the default). False is for a caller that has
        validated them; they are then used as given.

    Returns
    -------
    R : ndarray, shape (..., 3, 3)
    T : ndarray, shape (..., 3)
    """
    if check:
        G = _as_pose_matrix(G)
    return G[..., :3, :3].copy(), G[..., :3, 3].copy()


def compose_poses(G_ab, G_bc):
    """The pose of frame c in frame a from the poses of b in a and c in b: ``G_ac = G_ab G_bc``.

    Read right to left: a point of frame c is first expressed in b, then in
    a. ``(R_ab R_bc, R_ab T_bc + T_ab)``: the second translation is rotated
    by the first rotation before the two are added.

    Parameters
    ----------
    G_ab, G_bc : array_like, shape (..., 4, 4)
        Poses; batches broadcast.

    Returns
    -------
    ndarray, shape (..., 4, 4)
    """
    G_ab = _as_pose_matrix(G_ab, "G_ab")
    G_bc = _as_pose_matrix(G_bc, "G_bc")
    broadcast_shapes({"G_ab": G_ab.shape[:-2], "G_bc": G_bc.shape[:-2]}, "leading shapes")
    return G_ab @ G_bc


def invert_pose(G, *, check=True):
    """The inverse pose, ``G^-1 = [[R^T, -R^T T], [0, 0, 0, 1]]`` (no matrix inverse needed).

    From ``Xc = R X + T``: ``X = R^T (Xc - T) = R^T Xc - R^T T``. Both parts
    change; inverting the rotation alone (``[[R^T, T], ...]``) is a
    different, wrong pose.

    Parameters
    ----------
    G : array_like, shape (..., 4, 4)
    check : bool
        Validate the arguments (the default). False is for a caller that has
        validated them; they are then used as given.

    Returns
    -------
    ndarray, shape (..., 4, 4)
    """
    if check:
        G = _as_pose_matrix(G)
    Rt = np.swapaxes(G[..., :3, :3], -1, -2)
    out = np.zeros_like(G)
    out[..., :3, :3] = Rt
    out[..., :3, 3] = -(Rt @ G[..., :3, 3:])[..., 0]
    out[..., 3, 3] = 1.0
    return out + 0.0


def transform_points(G, X):
    """Points mapped by a pose: ``R X + T`` for each row of X.

    Parameters
    ----------
    G : array_like, shape (4, 4)
    X : array_like, shape (N, 3) or (3,)

    Returns
    -------
    ndarray, shape (N, 3)
    """
    G = _as_pose_matrix(as_array(G, "G", (4, 4), allow_batch=False))
    X = as_points(X, "X")
    return check_result(X @ G[:3, :3].T + G[:3, 3], "X", "R X + T")


def camera_to_world(R, T):
    """The camera-to-world pose of a camera with the world-to-camera pose ``(R, T)`` of eq. 1.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    T : array_like, shape (..., 3)

    Returns
    -------
    R_wc : ndarray, shape (..., 3, 3)
        ``R^T``: its columns are the camera's x, y and z axes (the last the
        optical axis) in world coordinates.
    C : ndarray, shape (..., 3)
        ``-R^T T``: the camera's centre in the world.
    """
    G = pose_matrix(R, T)  # R and T checked here, once
    return pose_parts(invert_pose(G, check=False), check=False)


def world_to_camera(R_wc, C):
    """The world-to-camera pose ``(R, T)`` of eq. 1 of a camera placed at C with axes ``R_wc``.

    The inverse of :func:`camera_to_world`: ``R = R_wc^T`` and ``T = -R C``.

    Parameters
    ----------
    R_wc : array_like, shape (..., 3, 3)
        The camera's axes in world coordinates, as columns.
    C : array_like, shape (..., 3)
        The camera's centre in the world.

    Returns
    -------
    R : ndarray, shape (..., 3, 3)
    T : ndarray, shape (..., 3)
    """
    R_wc = as_rotation(R_wc, "R_wc")
    C = _translations(C, "C")
    G = pose_matrix(R_wc, C, check=False)
    return pose_parts(invert_pose(G, check=False), check=False)


# ----------------------------------------------------------------------------------------- Euler conventions


def rpy_to_matrix(roll, pitch, yaw):
    """Roll, pitch and yaw: the body-to-world rotation ``Az(yaw) Ay(pitch) Ax(roll)`` (z-y-x, point rotations).

    Read right to left on a point of the body: roll about the body's x (its
    forward axis), then pitch about y, then yaw about z, each about the
    world's fixed axes (equivalently: yaw, then pitch about the once-turned
    y, then roll about the twice-turned x). Equal to
    ``euler_to_matrix(roll, pitch, yaw).T``, the transpose of the book's R
    with ``(omega, phi, kappa) = (roll, pitch, yaw)``, and to scipy's
    ``Rotation.from_euler('ZYX', [yaw, pitch, roll])``.

    Parameters
    ----------
    roll, pitch, yaw : float or array_like, shape (...)
        Radians; broadcast against each other.

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    roll, pitch, yaw = (as_array(a, name, ()) for a, name in ((roll, "roll"), (pitch, "pitch"), (yaw, "yaw")))
    broadcast_shapes({"roll": roll.shape, "pitch": pitch.shape, "yaw": yaw.shape})
    # Az(a) = rotation_z(a)^T and so on: the product of the book's frame rotations, transposed.
    return np.swapaxes(euler_to_matrix(roll, pitch, yaw), -1, -2)


def matrix_to_rpy(R):
    """Roll, pitch and yaw of a rotation, the inverse of :func:`rpy_to_matrix`.

    ``matrix_to_euler(R^T)``: the book's angles of the transposed matrix,
    with the same care near gimbal lock (pitch = +-pi/2, where roll and yaw
    turn about one axis; yaw is then 0 and a GimbalLockWarning is issued).

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)

    Returns
    -------
    roll, pitch, yaw : float or ndarray, shape (...)
        pitch in [-pi/2, pi/2], roll and yaw in (-pi, pi].
    """
    R = as_rotation(R, "R")
    return matrix_to_euler(np.swapaxes(R, -1, -2))


def zyz_to_matrix(alpha, beta, gamma):
    """ZYZ Euler angles: ``Az(alpha) Ay(beta) Az(gamma)`` of point rotations.

    Equal to scipy's ``Rotation.from_euler('ZYZ', [alpha, beta, gamma])``
    (intrinsic axes).

    Parameters
    ----------
    alpha, beta, gamma : float or array_like, shape (...)
        Radians; broadcast against each other.

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    alpha, beta, gamma = (as_array(a, name, ()) for a, name in ((alpha, "alpha"), (beta, "beta"), (gamma, "gamma")))
    broadcast_shapes({"alpha": alpha.shape, "beta": beta.shape, "gamma": gamma.shape})
    A1, A2, A3 = rotation_z(alpha), rotation_y(beta), rotation_z(gamma)
    # The book's factors turn the frame; a point rotation by a is the frame rotation by -a, their transpose.
    return np.swapaxes(A1, -1, -2) @ np.swapaxes(A2, -1, -2) @ np.swapaxes(A3, -1, -2)


def matrix_to_zyz(R):
    """ZYZ angles ``(alpha, beta, gamma)`` with ``zyz_to_matrix(alpha, beta, gamma) == R``.

    ``beta = atan2(hypot(R13, R23), R33)`` and ``gamma = atan2(R32, -R31)``;
    alpha is read from ``R Az(gamma)^T = Az(alpha) Ay(beta)``, whose entries
    are of size one, so that R is reproduced to rounding next to the lock.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)

    Returns
    -------
    alpha, beta, gamma : float or ndarray, shape (...)
        beta in [0, pi], alpha and gamma in (-pi, pi].

    Warns
    -----
    GimbalLockWarning
        At ``sin beta = 0`` (beta = 0 or pi) only ``alpha + gamma`` or
        ``alpha - gamma`` is defined; gamma is then 0.
    """
    R = as_rotation(R, "R")
    sin_beta = np.hypot(R[..., 0, 2], R[..., 1, 2])
    locked = sin_beta < ZYZ_GIMBAL_TOL
    beta = np.arctan2(sin_beta, R[..., 2, 2])
    gamma = np.where(locked, 0.0, np.arctan2(R[..., 2, 1], -R[..., 2, 0]))
    # M = R Az(gamma)^T = Az(alpha) Ay(beta): its column 1 is (-sin alpha, cos alpha, 0).
    cg, sg = np.cos(gamma), np.sin(gamma)
    m01 = R[..., 0, 0] * sg + R[..., 0, 1] * cg
    m11 = R[..., 1, 0] * sg + R[..., 1, 1] * cg
    alpha = np.arctan2(-m01, m11)
    if np.any(locked):
        n = int(np.count_nonzero(locked))
        warnings.warn(
            f"gimbal lock for {n} of {locked.size} matrices: sin beta < {ZYZ_GIMBAL_TOL:g} (beta = 0 or pi), so "
            "alpha and gamma turn about one axis; returning gamma = 0 with the whole turn in alpha",
            GimbalLockWarning,
            stacklevel=2,
        )
    out = (_wrap(alpha), beta + 0.0, _wrap(gamma))
    return tuple(float(a) if np.ndim(a) == 0 else a for a in out)


def _wrap(a):
    """atan2's [-pi, pi] as (-pi, pi], without -0.0."""
    return np.where(a <= -np.pi, np.pi, a) + 0.0


# ----------------------------------------------------------------------------------------- small rotations, exp and log


def skew_matrix(w):
    """The cross-product matrix ``[w]x`` with ``[w]x v = w x v``.

    Parameters
    ----------
    w : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``[[0, -w3, w2], [w3, 0, -w1], [-w2, w1, 0]]``.
    """
    w = as_array(w, "w", (3,))
    S = np.zeros(w.shape[:-1] + (3, 3))
    S[..., 0, 1], S[..., 0, 2] = -w[..., 2], w[..., 1]
    S[..., 1, 0], S[..., 1, 2] = w[..., 2], -w[..., 0]
    S[..., 2, 0], S[..., 2, 1] = -w[..., 1], w[..., 0]
    return S


def small_rotation(w):
    """The first-order rotation ``I + [w]x`` of a small rotation vector w (not exactly a rotation).

    ``exp([w]x) = I + [w]x + O(|w|^2)``: it turns points by ``|w|`` radians
    about ``w / |w|`` to first order; ``R^T R = I + O(|w|^2)``. Small
    changes of pose (a refinement step, a calibration's correction) are
    written this way and then mapped back onto the rotations with
    :func:`so3_exp`.

    Parameters
    ----------
    w : array_like, shape (..., 3)
        Radians.

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    return np.eye(3) + skew_matrix(w)


def _angles(w):
    """``theta = |w|`` (no overflow) and the axes ``w / theta``, (1, 0, 0) where w = 0."""
    theta = norm(w)
    axis = np.where(theta[..., None] > 0, w / np.where(theta > 0, theta, 1.0)[..., None], [1.0, 0.0, 0.0])
    return theta, axis


def so3_exp(w):
    """The rotation ``exp([w]x)``: a turn by ``|w|`` about ``w / |w|`` (Rodrigues' formula), I for w = 0.

    Parameters
    ----------
    w : array_like, shape (..., 3)
        Rotation vectors, radians.

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    w = as_array(w, "w", (3,))
    theta, axis = _angles(w)
    return axis_angle_to_matrix(axis, theta)


def so3_log(R):
    """The rotation vector ``w`` with ``exp([w]x) = R``, ``|w|`` in [0, pi]: the inverse of :func:`so3_exp`.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)

    Returns
    -------
    ndarray, shape (..., 3)
        ``theta * axis`` of :func:`camtheory.rotations.matrix_to_axis_angle`.
    """
    axis, theta = matrix_to_axis_angle(R)
    return np.asarray(theta)[..., None] * axis


def _V(w):
    """``V = I + ((1 - cos t) / t^2) [w]x + ((t - sin t) / t^3) [w]x^2``, t = |w|: ``exp`` of a twist's translation."""
    t = norm(w)[..., None, None]
    small = t < _SERIES_ANGLE
    t2 = t * t
    ts = np.where(small, 1.0, t)  # no division by 0 on the series branch
    a = np.where(small, 0.5 - t2 / 24.0 + t2 * t2 / 720.0, 2.0 * np.sin(ts / 2.0) ** 2 / ts**2)
    b = np.where(small, 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0, (ts - np.sin(ts)) / ts**3)
    S = skew_matrix(w)
    return np.eye(3) + a * S + b * (S @ S)


def se3_exp(xi):
    """The pose ``exp(xi) = [[exp([w]x), V v], [0, 1]]`` of a twist ``xi = (v, w)``.

    The motion of a frame that moves with the constant velocity v and turns
    with the constant angular velocity w (both in its own frame) for unit
    time; ``V`` sums the translation over the turning (``V = I`` for w = 0).

    Parameters
    ----------
    xi : array_like, shape (..., 6)
        ``(v1, v2, v3, w1, w2, w3)``: translational part first.

    Returns
    -------
    ndarray, shape (..., 4, 4)
    """
    xi = as_array(xi, "xi", (6,))
    v, w = xi[..., :3], xi[..., 3:]
    return pose_matrix(so3_exp(w), (_V(w) @ v[..., None])[..., 0], check=False)  # a rotation by construction


def se3_log(G):
    """The twist ``xi = (v, w)`` with ``se3_exp(xi) = G``: ``w = so3_log(R)``, v solving ``V v = T``.

    Parameters
    ----------
    G : array_like, shape (..., 4, 4)

    Returns
    -------
    ndarray, shape (..., 6)
        ``|w|`` in [0, pi].
    """
    R, T = pose_parts(G)
    w = so3_log(R)
    v = np.linalg.solve(_V(w), T[..., None])[..., 0]
    return np.concatenate([v, w], axis=-1)
