"""Rotation representations: Euler angles, axis/angle, unit quaternions.

Conventions
-----------
Two kinds of matrices appear in the notes and must not be confused.

* The Euler factors :func:`rotation_x`, :func:`rotation_y`, :func:`rotation_z`
  rotate the *frame* (passive): ``rotation_x(omega)`` gives the coordinates of
  a fixed point in a frame that has been turned by ``omega`` about x. Each one
  equals the Rodrigues matrix about its axis by the *negative* angle.
* :func:`axis_angle_to_matrix` and :func:`quaternion_to_matrix` rotate
  *points* (active, right-hand rule): ``axis_angle_to_matrix(axis, theta) @ X``
  is X turned by theta about axis.

The Euler matrix of the notes is ``R = Rx(omega) Ry(phi) Rz(kappa)``. A
change of omega turns the camera about its own x_c axis (a tilt); a change of
kappa turns it about the object's z axis, which is the optical axis (a swing)
only when omega = phi = 0; phi pans about y_c when omega = 0 (the notes call
the three pan, tilt and swing: erratum E16 of the book). Read as a sequence of frame rotations, this product turns the
frame first about the fixed X axis by omega, then about the fixed Y axis by
phi, then about the fixed Z axis by kappa (equivalently: about Z by kappa,
then about the once-rotated Y by phi, then about the twice-rotated X by
omega). It is scipy's ``Rotation.from_euler('xyz', [omega, phi, kappa])``
inverted.

Quaternions are scalar first, ``q = (q0, q1, q2, q3)``, Hamilton product, and
``q`` and ``-q`` are the same rotation. Functions that return a quaternion
return the canonical one: unit length and first nonzero component positive
(so ``q0 >= 0``).

Every function accepts a single input or a batch with leading dimensions;
batches broadcast against each other the way numpy does.
"""

import math
import warnings

import numpy as np

from camtheory._numeric import blocks, norm, scalar_or_array, unit_size
from camtheory._validate import (
    as_array,
    as_float_array,
    as_rotation,
    as_scalar,
    as_unit_vectors,
    broadcast_shapes,
    rotation_error,
)

__all__ = [
    "GimbalLockWarning",
    "GIMBAL_TOL",
    "rotation_x",
    "rotation_y",
    "rotation_z",
    "euler_to_matrix",
    "matrix_to_euler",
    "axis_angle_to_matrix",
    "half_angle_from_tangent",
    "matrix_to_axis_angle",
    "quaternion_to_matrix",
    "matrix_to_quaternion",
    "axis_angle_to_quaternion",
    "quaternion_to_axis_angle",
    "quaternion_multiply",
    "quaternion_conjugate",
    "slerp",
    "euler_interpolate",
    "euler_angular_velocity_jacobian",
    "is_rotation",
    "rotation_difference",
]

#: Gimbal lock is declared when ``|cos phi|`` (read from the matrix) is below this.
#: Setting kappa = 0 there changes R by about ``|cos phi|`` at most, so the returned
#: angles still reproduce R to about this tolerance.
GIMBAL_TOL = 1e-12

#: Rotations per block of a batch formula (see :func:`_in_blocks`): its temporaries
#: (8 bytes a rotation each) stay in the processor's cache.
ROTATION_BLOCK = 2048

#: Below this angle between two quaternions slerp falls back to normalised lerp
#: (the two differ by O(angle**3), far below rounding).
_SLERP_NLERP_ANGLE = 1e-6


class GimbalLockWarning(UserWarning):
    """Euler angles were requested at phi = +-pi/2, where omega and kappa are not separately defined."""


# ----------------------------------------------------------------------------
# helpers


def _angle(x, name):
    """Return an angle (or an array of angles) as a finite float array."""
    return as_array(x, name, ())


def _broadcast(**shapes):
    """Broadcast the leading (batch) shapes of the named arguments, or raise ValueError naming them."""
    return broadcast_shapes(shapes, "leading shapes")


def _parts(a, k=1):
    """`a` with its last k axes first: ``a[i]`` (``a[i, j]``) is that component of every vector (matrix).

    For one vector or matrix the components are numbers, for a batch
    contiguous arrays over it (one transposing copy: the formula's passes then
    stream), so that a formula written with them serves both.
    """
    return a if a.ndim == k else np.ascontiguousarray(np.moveaxis(a, tuple(range(-k, 0)), tuple(range(k))))


def _matrix(rows, shape):
    """The matrices, shape ``shape + (3, 3)`` (or (4, 4)), whose entry (i, j) is ``rows[i][j]``.

    The entries are numbers or arrays that broadcast to `shape`: a formula
    written as the matrix of the notes works for one rotation and for a batch.
    """
    if not shape:  # one matrix: its entries are numbers
        return np.array(rows, dtype=float)
    out = np.empty(tuple(shape) + (len(rows), len(rows[0])))
    for i, row in enumerate(rows):
        for j, entry in enumerate(row):
            out[..., i, j] = entry
    return out


def _in_blocks(formula, shape, trailing, vectors, angles):
    """``formula(parts, angles, out)`` over the batch `shape`, :data:`ROTATION_BLOCK` rotations at a time.

    `vectors` has shape (..., k) and `angles` shape (...), leading shapes that
    broadcast to `shape`. `formula` gets a block's vectors as their k
    components (``_parts``: numbers for one rotation, arrays over the block
    otherwise) and its angles, and writes its result into `out`, shape
    ``block + trailing``. Returns the results, shape ``shape + trailing``.
    On a whole batch of 10,000 the formula's two dozen temporaries took fresh
    pages from the system on every call (about 350 page faults, two thirds of
    its time); blocks reuse the same few, in the processor's cache. One
    rotation or a small batch is one call.
    """
    out = np.empty(shape + trailing)
    n = math.prod(shape)
    if n <= ROTATION_BLOCK:
        formula(_parts(vectors), angles, out)
        return out
    vectors = np.broadcast_to(vectors, shape + vectors.shape[-1:]).reshape(n, -1)
    angles = np.broadcast_to(angles, shape).reshape(n)
    rows = out.reshape((n,) + trailing)  # a view: out is new and contiguous
    for b in blocks(n, ROTATION_BLOCK):
        formula(_parts(vectors[b]), angles[b], rows[b])
    return out


def _canonical(q):
    """Flip each quaternion so that its first nonzero component is positive (q0 >= 0)."""
    if (q[..., 0] > 0).all():  # the common case: q0 decides
        return q + 0.0
    first = np.argmax(q != 0, axis=-1)
    lead = np.take_along_axis(q, first[..., None], axis=-1)
    # "+ 0.0" turns -0.0 into +0.0 so the output is deterministic.
    return np.where(lead < 0, -q, q) + 0.0


def _wrap_pi(a):
    """Map atan2 output from [-pi, pi] into (-pi, pi]; also turn -0.0 into 0.0."""
    return np.where(a <= -np.pi, np.pi, a) + 0.0


# ----------------------------------------------------------------------------
# Euler angles


def rotation_x(omega):
    """Frame rotation about x by `omega` (passive), the notes' Rx.

    Parameters
    ----------
    omega : float or array_like, shape (...)
        Angle in radians.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``[[1, 0, 0], [0, cos w, sin w], [0, -sin w, cos w]]``. Applied to a
        point it turns the point by ``-omega`` about x.
    """
    w = _angle(omega, "omega")
    c, s = np.cos(w), np.sin(w)
    return _matrix([[1, 0, 0], [0, c, s], [0, -s, c]], w.shape)


def rotation_y(phi):
    """Frame rotation about y by `phi` (passive), the notes' Ry.

    Parameters
    ----------
    phi : float or array_like, shape (...)
        Angle in radians.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``[[cos p, 0, -sin p], [0, 1, 0], [sin p, 0, cos p]]``.
    """
    p = _angle(phi, "phi")
    c, s = np.cos(p), np.sin(p)
    return _matrix([[c, 0, -s], [0, 1, 0], [s, 0, c]], p.shape)


def rotation_z(kappa):
    """Frame rotation about z by `kappa` (passive), the notes' Rz.

    Parameters
    ----------
    kappa : float or array_like, shape (...)
        Angle in radians.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``[[cos k, sin k, 0], [-sin k, cos k, 0], [0, 0, 1]]``.
    """
    k = _angle(kappa, "kappa")
    c, s = np.cos(k), np.sin(k)
    return _matrix([[c, s, 0], [-s, c, 0], [0, 0, 1]], k.shape)


def euler_to_matrix(omega, phi, kappa):
    """Rotation ``R = Rx(omega) Ry(phi) Rz(kappa)`` of the notes' Euler angles.

    Parameters
    ----------
    omega, phi, kappa : float or array_like, shape (...)
        Angles of the X, Y and Z factors in radians; broadcast against each
        other. omega turns about the camera's x_c axis (tilt), kappa about
        the object's z axis (a swing only when omega = phi = 0), erratum E16.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        Explicitly::

            [[ cp ck,             cp sk,            -sp   ],
             [-cw sk + sw sp ck,  cw ck + sw sp sk,  sw cp],
             [ sw sk + cw sp ck, -sw ck + cw sp sk,  cw cp]]

        with ``c* = cos``, ``s* = sin`` of omega (w), phi (p), kappa (k).
        Equal to scipy's ``Rotation.from_euler('xyz', [omega, phi, kappa]).inv()``.
    """
    Rx, Ry, Rz = rotation_x(omega), rotation_y(phi), rotation_z(kappa)
    _broadcast(omega=Rx.shape[:-2], phi=Ry.shape[:-2], kappa=Rz.shape[:-2])
    return Rx @ Ry @ Rz


def matrix_to_euler(R, gimbal_tol=GIMBAL_TOL):
    """Euler angles (omega, phi, kappa) with ``euler_to_matrix(omega, phi, kappa) == R``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices (checked with :func:`camtheory._validate.as_rotation`).
    gimbal_tol : float, optional
        Gimbal lock is declared where ``|cos phi| = hypot(R[0,0], R[0,1])`` is
        below this value (default :data:`GIMBAL_TOL`, 1e-12).

    Returns
    -------
    omega, phi, kappa : float or ndarray, shape (...)
        Floats for a single R. ``phi`` in [-pi/2, pi/2]; ``omega`` and
        ``kappa`` in (-pi, pi].

    Warns
    -----
    GimbalLockWarning
        At gimbal lock (phi = +-pi/2) only ``omega - kappa`` (phi = pi/2) or
        ``omega + kappa`` (phi = -pi/2) is defined. Then ``kappa = 0`` and the
        whole rotation about the common axis goes into ``omega``.

    Notes
    -----
    Every angle comes from ``atan2`` of entries of size O(1) or of the
    matrix after ``Rz(kappa)`` has been taken off (Day's method), never from
    ``asin(-R[0,2])``, which loses half the digits near phi = +-pi/2. As a
    result the returned angles reproduce R to rounding even just next to
    gimbal lock, although there omega and kappa on their own are determined
    only to about ``1e-16 / |cos phi|`` (their difference or sum stays exact).
    """
    R = as_rotation(R, "R")
    gimbal_tol = as_scalar(gimbal_tol, "gimbal_tol")
    if gimbal_tol < 0:
        raise ValueError(f"gimbal_tol must be >= 0, got {gimbal_tol}")
    # Row 0 is (cp ck, cp sk, -sp), so its first two entries give cos(phi) >= 0 and kappa.
    cos_phi = np.hypot(R[..., 0, 0], R[..., 0, 1])
    locked = cos_phi < gimbal_tol
    kappa = np.where(locked, 0.0, np.arctan2(R[..., 0, 1], R[..., 0, 0]))
    phi = np.arctan2(-R[..., 0, 2], cos_phi)
    # M = R Rz(kappa)^T = Rx(omega) Ry(phi); its column 1 is (0, cw, -sw).
    ck, sk = np.cos(kappa), np.sin(kappa)
    m11 = R[..., 1, 1] * ck - R[..., 1, 0] * sk
    m21 = R[..., 2, 1] * ck - R[..., 2, 0] * sk
    omega = np.arctan2(-m21, m11)
    if np.any(locked):
        _warn_gimbal_lock(locked, gimbal_tol)
    return scalar_or_array(_wrap_pi(omega)), scalar_or_array(phi + 0.0), scalar_or_array(_wrap_pi(kappa))


def _warn_gimbal_lock(locked, gimbal_tol):
    n = int(np.count_nonzero(locked))
    where = "" if np.ndim(locked) == 0 else f" for {n} of {locked.size} matrices"
    warnings.warn(
        f"gimbal lock{where}: |cos phi| < {gimbal_tol:g} (phi = +-pi/2), so omega and kappa are "
        "not separately determined; returning kappa = 0 with the whole rotation about the "
        "common axis in omega",
        GimbalLockWarning,
        stacklevel=3,
    )


# ----------------------------------------------------------------------------
# axis / angle (Rodrigues)


def axis_angle_to_matrix(axis, theta):
    """Rotation by `theta` about `axis` (active, right hand): Rodrigues' formula.

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Rotation axis; need not be unit (it is normalised), must be nonzero.
    theta : float or array_like, shape (...)
        Angle in radians; broadcast against the leading shape of `axis`.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``R = cos(theta) I + sin(theta) [w]_x + (1 - cos(theta)) w w^T`` with
        ``w`` the unit axis, entry by entry the notes' matrix.

    Notes
    -----
    ``1 - cos(theta)`` is computed as ``2 sin^2(theta / 2)``, its equal: for
    ``theta = 1e-8`` the difference ``1 - cos(theta)`` is 0 in float64, and
    the off-diagonal entries of order ``theta^2`` would be lost. ``sin(theta)``
    and ``cos(theta)`` follow from the same half angle. Its sine and cosine
    come from one tangent, ``t = tan(theta / 4)``, by the half-angle
    formulas (:func:`half_angle_from_tangent`): one transcendental call instead of two, and
    numpy evaluates float64 ``tan`` with vector instructions where the
    processor has them, ``sin`` and ``cos`` one number at a time (on the
    benchmark machine 2.5 us against 19 us each for 2,048 angles). The
    result is within 2.3e-16 of the exact sine and cosine, as close as
    ``np.sin`` and ``np.cos`` to a bit.
    """
    w = as_unit_vectors(axis, "axis", 3)
    theta = _angle(theta, "theta")
    shape = _broadcast(axis=w.shape[:-1], theta=theta.shape)

    def rodrigues(w, theta, R):  # eq. rodrigues, for one rotation or a block of them, written into R
        wx, wy, wz = w
        s2, c2 = half_angle_from_tangent(np.tan(theta / 4), check=False)  # sin, cos of theta / 2: see Notes
        k = 2 * s2 * s2  # 1 - cos(theta)
        c, s = 1 - k, 2 * s2 * c2  # cos(theta), sin(theta)
        kx, ky, kz = k * wx, k * wy, k * wz  # (1 - cos(theta)) w
        sx, sy, sz = s * wx, s * wy, s * wz  # sin(theta) w
        kxy, kxz, kyz = kx * wy, kx * wz, ky * wz  # each used twice, once on each side of the diagonal
        R[..., 0, 0], R[..., 0, 1], R[..., 0, 2] = c + kx * wx, kxy - sz, kxz + sy
        R[..., 1, 0], R[..., 1, 1], R[..., 1, 2] = kxy + sz, c + ky * wy, kyz - sx
        R[..., 2, 0], R[..., 2, 1], R[..., 2, 2] = kxz - sy, kyz + sx, c + kz * wz

    return _in_blocks(rodrigues, shape, (3, 3), w, theta)


def half_angle_from_tangent(t, *, check=True):
    """Sine and cosine of half an angle from the tangent of a quarter of it.

    Parameters
    ----------
    t : float or array_like, shape (...)
        ``tan(theta / 4)``.
    check : bool
        Validate `t` as finite real numbers (the default). False is for a
        caller that has (:func:`axis_angle_to_matrix`) and for sympy
        expressions, which :mod:`camtheory.symbolic` passes.

    Returns
    -------
    (s2, c2)
        The half-angle formulas ``sin(theta / 2) = 2 t / (1 + t^2)`` and
        ``cos(theta / 2) = (1 - t^2) / (1 + t^2)``, the latter with
        ``1 - t^2`` written ``(1 - t) (1 + t)``, exact near t = 1. Plain
        arithmetic, so that sympy proves this very function on symbols:
        :func:`camtheory.symbolic.rotations.check_half_angle_tangent`.
    """
    if check:
        t = _angle(t, "t")
    u = 1 + t * t
    return 2 * t / u, (1 - t) * (1 + t) / u


def matrix_to_axis_angle(R):
    """Axis and angle of a rotation matrix (inverse of :func:`axis_angle_to_matrix`).

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices (checked with :func:`camtheory._validate.as_rotation`).

    Returns
    -------
    axis : ndarray, shape (..., 3)
        Unit axis. For theta = 0 (the identity) it is (1, 0, 0) by convention.
        For theta = pi, where ``axis`` and ``-axis`` give the same matrix, the
        axis has its first nonzero component positive.
    theta : float or ndarray, shape (...)
        Angle in [0, pi]; a float for a single R.

    Notes
    -----
    Computed through the quaternion (:func:`matrix_to_quaternion`, then
    :func:`quaternion_to_axis_angle`), which stays accurate at theta -> 0 and
    theta -> pi, where formulas based on ``acos((trace - 1) / 2)`` do not.
    Within rounding of pi the sign of the axis follows the sign of the tiny
    q0 that the matrix carries; both signs describe R to rounding.
    """
    return _axis_angle(_shepperd(as_rotation(R, "R")))


# ----------------------------------------------------------------------------
# quaternions


def quaternion_to_matrix(q):
    """Rotation matrix of a quaternion ``q = (q0, q1, q2, q3)``, scalar first.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion(s). A non-unit q is normalised first (the notes assume
        ``|q| = 1``); zero or non-finite q raises ValueError.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        The notes' matrix; ``q`` and ``-q`` give the same one.
    """
    q = as_unit_vectors(q, "q", 4)
    q0, q1, q2, q3 = _parts(q)
    return _matrix([
        [q0**2 + q1**2 - q2**2 - q3**2, 2 * (q1*q2 - q0*q3), 2 * (q1*q3 + q0*q2)],
        [2 * (q2*q1 + q0*q3), q0**2 - q1**2 + q2**2 - q3**2, 2 * (q2*q3 - q0*q1)],
        [2 * (q3*q1 - q0*q2), 2 * (q3*q2 + q0*q1), q0**2 - q1**2 - q2**2 + q3**2],
    ], q.shape[:-1])


def matrix_to_quaternion(R):
    """Unit quaternion of a rotation matrix (inverse of :func:`quaternion_to_matrix`).

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices (checked with :func:`camtheory._validate.as_rotation`).

    Returns
    -------
    ndarray, shape (..., 4)
        Unit quaternion, scalar first, with ``q0 >= 0``; when ``q0 == 0`` (a
        half turn) the first nonzero component is positive.

    Notes
    -----
    Shepperd's method: of ``4 q0^2 = 1 + tr R`` and ``4 qi^2 = 1 + 2 Rii - tr R``
    the largest is picked, and the other components come from sums and
    differences of off-diagonal entries, so nothing divides by a small number.
    """
    return _shepperd(as_rotation(R, "R"))


def _shepperd(R):
    """Shepperd's method on checked rotations: the largest row of ``S = 4 q q^T``, read off R, over its norm.

    ``S[0, 0] = 1 + tr R`` and ``S[i, i] = 1 + 2 R[i-1, i-1] - tr R``; the
    off-diagonal entries are sums and differences of R's. Row k is ``4 q_k q``;
    the largest diagonal entry is at least 1, so nothing small is divided by.
    """
    r = _parts(R, 2)
    tr = r[0, 0] + r[1, 1] + r[2, 2]
    S = _matrix([
        [1 + tr, r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]],
        [r[2, 1] - r[1, 2], 1 + 2 * r[0, 0] - tr, r[0, 1] + r[1, 0], r[0, 2] + r[2, 0]],
        [r[0, 2] - r[2, 0], r[0, 1] + r[1, 0], 1 + 2 * r[1, 1] - tr, r[1, 2] + r[2, 1]],
        [r[1, 0] - r[0, 1], r[0, 2] + r[2, 0], r[1, 2] + r[2, 1], 1 + 2 * r[2, 2] - tr],
    ], R.shape[:-2])
    k = np.argmax(np.diagonal(S, axis1=-2, axis2=-1), axis=-1)  # the largest 4 q_k^2
    row = np.take_along_axis(S, k[..., None, None], axis=-2)[..., 0, :]
    return _canonical(row / np.sqrt(np.einsum("...i,...i->...", row, row))[..., None])


def axis_angle_to_quaternion(axis, theta):
    """Quaternion ``(cos(theta/2), w sin(theta/2))`` of the notes, w the unit axis.

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Rotation axis; normalised, must be nonzero and finite.
    theta : float or array_like, shape (...)
        Angle in radians; broadcast against the leading shape of `axis`.

    Returns
    -------
    ndarray, shape (..., 4)
        Unit quaternion, exactly the formula (not sign-canonicalised, so
        theta in (pi, 2 pi) gives q0 < 0; it is still the same rotation).
    """
    w = as_unit_vectors(axis, "axis", 3)
    theta = _angle(theta, "theta")
    shape = _broadcast(axis=w.shape[:-1], theta=theta.shape)
    half = theta / 2
    q = np.empty(shape + (4,))
    q[..., 0] = np.cos(half)
    q[..., 1:] = w * np.sin(half)[..., None]
    return q


def quaternion_to_axis_angle(q):
    """Axis and angle of a quaternion (inverse of :func:`axis_angle_to_quaternion`).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion(s), scalar first; normalised, must be nonzero and finite.
        ``q`` and ``-q`` give the same result.

    Returns
    -------
    axis : ndarray, shape (..., 3)
        Unit axis; (1, 0, 0) for the identity, first nonzero component positive
        for a half turn (q0 = 0).
    theta : float or ndarray, shape (...)
        Angle in [0, pi], ``2 atan2(|(q1, q2, q3)|, |q0|)``.
    """
    return _axis_angle(_canonical(as_unit_vectors(q, "q", 4)))


def _axis_angle(q):
    """``w = v / |v|`` and ``theta = 2 atan2(|v|, q0)`` of unit quaternions ``q = (q0, v)`` with q0 >= 0."""
    v = q[..., 1:]
    n = norm(v)
    # atan2 of the vector norm and q0 >= 0 is accurate at both ends, unlike acos(q0).
    theta = 2.0 * np.arctan2(n, q[..., 0])
    turn = n > 0  # not the identity, whose axis is (1, 0, 0) by convention
    if np.any(turn & (n < 1e-290)):  # parts so small that |v| lost bits: scaled up exactly (by 2^k) first
        v = unit_size(v, axis=-1)
        n = norm(v)
    axis = np.where(turn[..., None], v / np.where(turn, n, 1.0)[..., None], [1.0, 0.0, 0.0]) + 0.0
    return axis, scalar_or_array(theta)


def quaternion_multiply(p, q, *, check=True):
    """Hamilton product ``p q``, so that ``R(p q) = R(p) @ R(q)``.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions, scalar first (not normalised); broadcast against each other.
    check : bool
        Validate the arguments (the default). False is for a caller that has
        validated them; they are then used as given.

    Returns
    -------
    ndarray, shape (..., 4)
        ``(p0 q0 - pv . qv, p0 qv + q0 pv + pv x qv)``.
    """
    if check:
        p = as_array(p, "p", (4,))
        q = as_array(q, "q", (4,))
        _broadcast(p=p.shape[:-1], q=q.shape[:-1])
    p0, pv = p[..., :1], p[..., 1:]
    q0, qv = q[..., :1], q[..., 1:]
    scalar = p0 * q0 - np.sum(pv * qv, axis=-1, keepdims=True)
    vector = p0 * qv + q0 * pv + np.cross(pv, qv)
    return np.concatenate([scalar, vector], axis=-1)


def quaternion_conjugate(q, *, check=True):
    """Conjugate ``(q0, -q1, -q2, -q3)``; for a unit q it is the inverse rotation.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions, scalar first.
    check : bool
        Validate the arguments (the default). False is for a caller that has
        validated them; they are then used as given.

    Returns
    -------
    ndarray, shape (..., 4)
    """
    if check:
        q = as_array(q, "q", (4,))
    return q * np.array([1.0, -1.0, -1.0, -1.0])


# ----------------------------------------------------------------------------
# interpolation


def slerp(q0, q1, t):
    """Spherical linear interpolation between two rotations, along the shortest path.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        Start and end quaternions (normalised; must be nonzero and finite).
        If ``q0 . q1 < 0``, ``-q1`` is used so the path is the short one.
    t : float or array_like, shape (...)
        Interpolation parameter, 0 at q0 and 1 at q1 (values outside [0, 1]
        extrapolate along the same great circle).

    Returns
    -------
    ndarray, shape (..., 4)
        Unit quaternions; the shape is the broadcast of ``q0.shape[:-1]``,
        ``q1.shape[:-1]`` and ``t.shape``, plus (4,).

    Notes
    -----
    The angle between the quaternions is ``2 atan2(|q0 - q1|, |q0 + q1|)``,
    accurate for nearly equal quaternions; below 1e-6 rad the normalised lerp
    is used, which differs from slerp by far less than rounding there.
    """
    q0 = as_unit_vectors(q0, "q0", 4)
    q1 = as_unit_vectors(q1, "q1", 4)
    t = _angle(t, "t")
    _broadcast(q0=q0.shape[:-1], q1=q1.shape[:-1], t=t.shape)
    t = t[..., None]
    # The short way round: -q1 is the same rotation as q1.
    q1 = np.where(np.sum(q0 * q1, axis=-1, keepdims=True) < 0, -q1, q1)
    Omega = 2.0 * np.arctan2(norm(q0 - q1), norm(q0 + q1))[..., None]
    near = Omega < _SLERP_NLERP_ANGLE
    sin_Omega = np.where(near, 1.0, np.sin(Omega))
    w0 = np.where(near, 1.0 - t, np.sin((1.0 - t) * Omega) / sin_Omega)
    w1 = np.where(near, t, np.sin(t * Omega) / sin_Omega)
    q = w0 * q0 + w1 * q1
    return q / norm(q)[..., None]


def euler_interpolate(e0, e1, t):
    """Rotation matrices along a straight line in Euler-angle space.

    This is the naive interpolation that the book contrasts with :func:`slerp`:
    each angle moves linearly, so the rotation speed is not constant and the
    path is not the shortest one.

    Parameters
    ----------
    e0, e1 : array_like, shape (..., 3)
        Start and end angles (omega, phi, kappa) in radians.
    t : float or array_like, shape (...)
        Interpolation parameter, 0 at e0 and 1 at e1.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``euler_to_matrix(*((1 - t) e0 + t e1))``; the leading shape is the
        broadcast of ``e0.shape[:-1]``, ``e1.shape[:-1]`` and ``t.shape``.
    """
    e0 = as_array(e0, "e0", (3,))
    e1 = as_array(e1, "e1", (3,))
    t = _angle(t, "t")
    _broadcast(e0=e0.shape[:-1], e1=e1.shape[:-1], t=t.shape)
    t = t[..., None]
    # (1 - t) e0 + t e1 hits both end points exactly, unlike e0 + t (e1 - e0).
    e = (1.0 - t) * e0 + t * e1
    return euler_to_matrix(e[..., 0], e[..., 1], e[..., 2])


def euler_angular_velocity_jacobian(omega, phi, kappa, h=1e-6):
    """Angular velocity of the camera per unit change of each Euler angle.

    Column j is the axis (times rate) about which the camera frame turns when
    the j-th of (omega, phi, kappa) grows, in object coordinates. It is read
    from ``dQ Q^T`` with ``Q = R^T`` the camera axes
    (``R = euler_to_matrix(omega, phi, kappa)``), by central differences.

    Parameters
    ----------
    omega, phi, kappa : float
        Angles in radians.
    h : float
        Finite-difference step in radians.

    Returns
    -------
    J : ndarray, shape (3, 3)
        ``|det J| = |cos phi|``: J is singular exactly at gimbal lock.
    """
    angles = np.array([as_scalar(a, n) for a, n in ((omega, "omega"), (phi, "phi"), (kappa, "kappa"))])
    h = as_scalar(h, "h", positive=True)
    Q = euler_to_matrix(*angles).T
    J = np.empty((3, 3))
    for j in range(3):
        step = np.zeros(3)
        step[j] = h
        dQ = (euler_to_matrix(*(angles + step)).T - euler_to_matrix(*(angles - step)).T) / (2 * h)
        S = dQ @ Q.T  # skew-symmetric: [w]_x
        J[:, j] = (S[2, 1], S[0, 2], S[1, 0])
    return J


# ----------------------------------------------------------------------------
# checks


def is_rotation(R, atol=1e-9):
    """Whether each matrix is a rotation: ``R^T R = I`` to within `atol` and ``det R > 0``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Any numeric matrices; NaN or infinite entries give False, never an error.
    atol : float, optional
        Largest allowed entry of ``|R^T R - I|`` (default 1e-9, stricter than
        the 1e-6 that the input checks accept).

    Returns
    -------
    bool or ndarray of bool, shape (...)
        A bool for a single matrix.

    Raises
    ------
    ValueError
        Only if `R` is not numeric or not of shape (..., 3, 3), or `atol` is
        negative or not a finite scalar.
    """
    R = as_float_array(R, "R")
    if R.ndim < 2 or R.shape[-2:] != (3, 3):
        raise ValueError(f"R must have shape (..., 3, 3), got shape {R.shape}")
    atol = as_scalar(atol, "atol")
    if atol < 0:
        raise ValueError(f"atol must be >= 0, got {atol}")
    finite = np.all(np.isfinite(R), axis=(-2, -1))
    # Replace bad matrices by zeros (not a rotation) so det/matmul see finite input.
    with np.errstate(all="ignore"):
        err, det = rotation_error(np.where(finite[..., None, None], R, 0.0))
        ok = finite & (err <= atol) & (det > 0)
    return bool(ok) if ok.ndim == 0 else ok


def rotation_difference(Ra, Rb):
    """Angle, radians, of the rotation ``Ra Rb^T`` that turns Rb into Ra.

    Parameters
    ----------
    Ra, Rb : array_like, shape (3, 3)
        Two rotation matrices (``Ra Rb^T`` is checked as a rotation).

    Returns
    -------
    float
        In [0, pi]: how far apart two estimates of one orientation are.
    """
    Ra = as_array(Ra, "Ra", (3, 3), allow_batch=False)
    Rb = as_array(Rb, "Rb", (3, 3), allow_batch=False)
    return float(matrix_to_axis_angle(Ra @ Rb.T)[1])


# ----------------------------------------------------------------------------
# Rodrigues' formula step by step, and rotation as q v q* (chapter 6).
#
# Plain, readable numpy: the two derivations of the chapter, in its notation.

__all__ += ["rodrigues_parts", "rodrigues_rotate", "quaternion_rotate"]


def rodrigues_parts(axis, v):
    """The three vectors Rodrigues' formula is built from: ``v_par``, ``v_perp`` and ``w x v``.

    Seen along the unit axis w, a vector v splits into its part along the
    axis, ``v_par = (w . v) w``, which the rotation leaves alone, and its part
    across it, ``v_perp = v - v_par``, which turns in the plane perpendicular
    to w. ``w x v`` (equal to ``w x v_perp``) is ``v_perp`` turned by a quarter
    turn in that plane, and has the same length: the two are the axes of the
    circle the tip of v runs on.

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Rotation axis; normalised, must be nonzero and finite.
    v : array_like, shape (..., 3)
        Vectors; broadcast against `axis`.

    Returns
    -------
    v_par, v_perp, w_cross_v : ndarray, shape (..., 3)
        ``v_par + v_perp = v``; ``v_perp . w = 0``; ``w_cross_v . v_perp = 0``
        and ``|w_cross_v| = |v_perp|``.
    """
    w = as_unit_vectors(axis, "axis", 3)
    v = as_array(v, "v", (3,))
    _broadcast(axis=w.shape[:-1], v=v.shape[:-1])
    v_par = np.sum(w * v, axis=-1, keepdims=True) * w
    v_perp = v - v_par
    return v_par, v_perp, np.cross(w, v)


def rodrigues_rotate(axis, theta, v):
    """Turn v by theta about the unit axis w, as derived: ``v_par + cos(theta) v_perp + sin(theta) w x v``.

    The part along the axis stays; the part across it turns by theta in its
    plane, where ``v_perp`` and ``w x v`` are two perpendicular axes of equal
    length. Written with matrices (``v_par = w w^T v``, ``v_perp = (I - w w^T) v``,
    ``w x v = [w]_x v``) this is Rodrigues' matrix
    ``cos(theta) I + sin(theta) [w]_x + (1 - cos(theta)) w w^T`` applied to v
    (:func:`axis_angle_to_matrix`).

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Rotation axis; normalised, must be nonzero and finite.
    theta : float or array_like, shape (...)
        Angle in radians, right-hand rule (active: the vector turns).
    v : array_like, shape (..., 3)
        Vectors; all three broadcast against each other.

    Returns
    -------
    ndarray, shape (..., 3)
    """
    v_par, v_perp, w_cross_v = rodrigues_parts(axis, v)
    theta = _angle(theta, "theta")[..., None]
    _broadcast(parts=v_par.shape[:-1], theta=theta.shape[:-1])
    return v_par + np.cos(theta) * v_perp + np.sin(theta) * w_cross_v


def quaternion_rotate(q, v):
    """Turn v with the quaternion q: the vector part of ``q (0, v) q^-1`` (``q (0, v) q*`` for a unit q).

    A vector is written as the pure quaternion ``(0, v)``; the sandwich
    ``q (0, v) q*`` is again pure, and its vector part is ``R(q) v`` with the
    notes' matrix (:func:`quaternion_to_matrix`). q enters twice, which is why
    the half angle: each factor turns by theta / 2. And ``-q`` gives the same
    result, since the two signs cancel.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion(s), scalar first. A non-unit q is normalised (``q^-1 =
        q* / |q|^2``, so ``q (0, v) q^-1`` is the rotation of ``q / |q|``);
        q = 0 has no inverse and raises ValueError.
    v : array_like, shape (..., 3)
        Vectors; broadcast against q.

    Returns
    -------
    ndarray, shape (..., 3)
    """
    q = as_unit_vectors(q, "q", 4)
    v = as_array(v, "v", (3,))
    _broadcast(q=q.shape[:-1], v=v.shape[:-1])
    pure = np.concatenate([np.zeros(v.shape[:-1] + (1,)), v], axis=-1)
    q_pure = quaternion_multiply(q, pure, check=False)  # q and v checked above, once
    return quaternion_multiply(q_pure, quaternion_conjugate(q, check=False), check=False)[..., 1:]
