"""Chapter 4: linear approximations of the perspective camera (eqs. 11-15).

Full perspective divides every point by its own depth ``zc``. When the depth
spread of the object is small next to its distance, every ``zc`` can be
replaced by a constant and the projection becomes an affine map of X, whose
3x4 matrix has last row ``(0, 0, 0, p34)``:

* weak perspective (eqs. 11-13): every depth replaced by the reference depth
  ``zbar`` (by default the depth of the centroid, ``zbar = r3 Xbar + tz``);
* orthographic (eqs. 14-15): the factor ``f / zc`` replaced by 1, so
  ``u = xc``, ``v = yc``;
* scaled orthographic: orthographic scaled by a constant ``s``; with
  ``s = f / zbar`` it *is* weak perspective;
* paraperspective (Szeliski, section 2.1.4): the first-order Taylor expansion
  of the perspective map about a reference point ``Xbar``. Unlike weak
  perspective it keeps the first-order effect of depth on position, so its
  error is quadratic in the depth spread where weak perspective's is linear.

Each function returns the 3x4 matrix; :class:`camtheory.camera.Camera`
dispatches to them, and :func:`project_affine_matrix` applies one to points.
:func:`relative_depth_spread` measures the quantity the rules of thumb are
stated in (weak perspective holds while ``dz < zbar / 20``).
The intrinsic matrix W may carry a skew ``W[0, 1]``; the formulas use the
upper-left 2x2 block of W, which for zero skew is ``diag(f sx, f sy)`` as in
the notes.
"""

import numpy as np

from camtheory._validate import as_array, as_intrinsic, as_points, as_pose, as_scalar, check_result, positive_depth
from camtheory.affine import AffineCamera

__all__ = [
    "weak_perspective_matrix",
    "orthographic_matrix",
    "scaled_orthographic_matrix",
    "paraperspective_matrix",
    "project_affine_matrix",
    "relative_depth_spread",
]


def weak_perspective_matrix(W, R, T, zbar, *, check=True):
    """Weak perspective projection matrix (eq. 13).

    Every depth ``zc`` in eq. 10 is replaced by the constant ``zbar``::

        P_weak = [[f sx r1, f sx tx + c0 zbar],
                  [f sy r2, f sy ty + r0 zbar],
                  [0 0 0,   zbar           ]]

    so that ``(c, r) = (f / zbar) (sx (r1 X + tx), sy (r2 X + ty)) + (c0, r0)``.

    Parameters
    ----------
    W : array_like, shape (3, 3)
        Intrinsic matrix (eq. 7).
    R : array_like, shape (3, 3)
        Rotation matrix.
    T : array_like, shape (3,)
        Translation ``(tx, ty, tz)``.
    zbar : float
        Reference depth, positive; usually the depth of the object's
        centroid, ``r3 Xbar + tz`` (eq. 11 evaluated at the centroid).
    check : bool
        Validate the arguments (the default). False is for a caller that
        has already validated them (:class:`~camtheory.camera.Camera`):
        they are then used as given, float arrays of the shapes above.

    Returns
    -------
    P_weak : ndarray, shape (3, 4)
        Last row ``(0, 0, 0, zbar)``.
    """
    if check:
        W = as_intrinsic(W)
        R, T = as_pose(R, T)
        zbar = positive_depth(as_scalar(zbar, "zbar"), "zbar")
    P = np.zeros((3, 4))
    P[:2, :3] = W[:2, :2] @ R[:2]
    P[:2, 3] = W[:2, :2] @ T[:2] + W[:2, 2] * zbar
    P[2, 3] = zbar
    return check_result(P, "W, T and zbar", "P_weak")


def orthographic_matrix(sx, sy, c0, r0, R, T, *, check=True):
    """Orthographic projection matrix (eq. 15).

    Rays parallel to the optical axis: ``u = xc`` and ``v = yc``, then eq. 4::

        P_orth = [[sx r1, c0 + sx tx],
                  [sy r2, r0 + sy ty],
                  [0 0 0, 1         ]]

    It is weak perspective with ``f / zbar = 1``.

    Parameters
    ----------
    sx, sy : float
        Nonzero scale factors, pixels per unit length.
    c0, r0 : float
        Principal point, in pixels.
    R : array_like, shape (3, 3)
        Rotation matrix.
    T : array_like, shape (3,)
        Translation ``(tx, ty, tz)``.
    check : bool
        Validate the arguments (the default). False is for a caller that
        has already validated them (:class:`~camtheory.camera.Camera`):
        they are then used as given, float arrays of the shapes above.

    Returns
    -------
    P_orth : ndarray, shape (3, 4)
        Last row ``(0, 0, 0, 1)``.
    """
    return scaled_orthographic_matrix(sx, sy, c0, r0, R, T, 1.0, check=check)


def scaled_orthographic_matrix(sx, sy, c0, r0, R, T, s, *, check=True):
    """Scaled orthographic projection matrix: orthographic scaled by ``s``.

    ::

        P = [[s sx r1, s sx tx + c0],
             [s sy r2, s sy ty + r0],
             [0 0 0,   1           ]]

    i.e. ``(c, r) = s (sx xc, sy yc) + (c0, r0)``: the whole camera-frame
    point, translation included, is scaled (``s (R X + T)``, not ``s R X + T``).
    With ``s = f / zbar`` this equals :func:`weak_perspective_matrix` up to the
    overall factor ``zbar``; with ``s = 1`` it is :func:`orthographic_matrix`.

    Parameters
    ----------
    sx, sy : float
        Nonzero scale factors, pixels per unit length.
    c0, r0 : float
        Principal point, in pixels.
    R : array_like, shape (3, 3)
        Rotation matrix.
    T : array_like, shape (3,)
        Translation ``(tx, ty, tz)``.
    s : float
        Nonzero scale, e.g. ``f / zbar``.
    check : bool
        Validate the arguments (the default). False is for a caller that
        has already validated them (:class:`~camtheory.camera.Camera`):
        they are then used as given, float arrays of the shapes above.

    Returns
    -------
    P : ndarray, shape (3, 4)
        Last row ``(0, 0, 0, 1)``.
    """
    if check:
        sx = as_scalar(sx, "sx", nonzero=True)
        sy = as_scalar(sy, "sy", nonzero=True)
        c0 = as_scalar(c0, "c0")
        r0 = as_scalar(r0, "r0")
        R, T = as_pose(R, T)
        s = as_scalar(s, "s", nonzero=True)
    P = np.zeros((3, 4))
    P[0, :3] = s * sx * R[0]
    P[1, :3] = s * sy * R[1]
    P[0, 3] = s * sx * T[0] + c0
    P[1, 3] = s * sy * T[1] + r0
    P[2, 3] = 1.0
    return check_result(P, "sx, sy, T and s", "P")


def paraperspective_matrix(W, R, T, Xbar, *, check=True):
    """Paraperspective matrix: first-order Taylor expansion of perspective about Xbar.

    Write the perspective map as the notes do, ``f(X) = ([w1; w2] R X +
    [w1; w2] T) / (r3 X + tz)`` (w_i the rows of W). About the reference point
    ``Xbar``, with ``dbar = r3 Xbar + tz`` and ``pbar = (cbar, rbar) = f(Xbar)``::

        (c, r) = pbar + J (X - Xbar),   J = [I2, -pbar] [[w1; w2] R; r3] / dbar
                                          = ([w1; w2] R - pbar r3) / dbar

    which is the last expression of the notes' affine section. This is
    Szeliski's paraperspective (section 2.1.4): projection along the
    direction of the ray through Xbar, then a weak-perspective scaling.
    It is exact at Xbar and its error is second order in ``X - Xbar``.

    Parameters
    ----------
    W : array_like, shape (3, 3)
        Intrinsic matrix (eq. 7).
    R : array_like, shape (3, 3)
        Rotation matrix.
    T : array_like, shape (3,)
        Translation ``(tx, ty, tz)``.
    Xbar : array_like, shape (3,)
        Reference point (usually the centroid) in the object frame; it must
        lie in front of the camera.
    check : bool
        Validate the arguments (the default). False is for a caller that
        has already validated them (:class:`~camtheory.camera.Camera`):
        they are then used as given, float arrays of the shapes above.

    Returns
    -------
    P_para : ndarray, shape (3, 4)
        ``[[J, pbar - J Xbar], [0, 0, 0, 1]]``.
    """
    if check:
        W = as_intrinsic(W)
        R, T = as_pose(R, T)
        Xbar = as_array(Xbar, "Xbar", (3,), allow_batch=False)
    w12 = W[:2]  # the rows w1, w2 of W
    dbar = positive_depth(float(R[2] @ Xbar + T[2]), "Xbar", "r3 Xbar + tz")
    pbar = (w12 @ R @ Xbar + w12 @ T) / dbar
    J = (w12 @ R - np.outer(pbar, R[2])) / dbar
    P = np.zeros((3, 4))
    P[:2, :3] = J
    P[:2, 3] = pbar - J @ Xbar
    P[2, 3] = 1.0
    return check_result(P, "W, T and Xbar", "P_para")


def project_affine_matrix(P, X):
    """Apply a non-perspective 3x4 matrix to points: ``(c, r) = (P[:2] (X, 1)) / p34``.

    That is the affine camera ``(c, r) = M X + v`` of chapter 5 with
    ``M = P[:2, :3] / p34`` and ``v = P[:2, 3] / p34``
    (:meth:`camtheory.affine.AffineCamera.from_P`), which projects the points.

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Matrix with last row ``(0, 0, 0, p34)``, p34 nonzero (eqs. 13, 15, 17
        and the paraperspective and scaled orthographic matrices).
    X : array_like, shape (N, 3) or (3,)
        Points; the coordinates the matrix was built for (centroid-relative
        for the notes' affine matrix, eq. 17).

    Returns
    -------
    p : ndarray, shape (N, 2)
        Pixel coordinates ``(c, r)``.
    """
    return AffineCamera.from_P(P).project(X)


def relative_depth_spread(camera, X):
    """Relative depth spread ``max |zc - zbar| / zbar`` of points, zbar the depth of their centroid.

    The quantity of the weak-perspective rule ``dz < zbar / 20``: the smaller
    it is, the closer every linear approximation comes to perspective.

    Parameters
    ----------
    camera : camtheory.camera.Camera
        Any object with the camera's ``depth(X)`` method.
    X : array_like, shape (N, 3)

    Returns
    -------
    float

    Raises
    ------
    ValueError
        For bad or empty X, or a centroid that does not lie in front of the camera.
    """
    X = as_points(X, "X")
    zc = camera.depth(X)
    zbar = float(camera.depth(X.mean(axis=0))[0])
    if not zbar > 0:
        raise ValueError(f"the centroid of X must lie in front of the camera, got zbar = {zbar:.6g}")
    return float(np.abs(zc - zbar).max() / zbar)
