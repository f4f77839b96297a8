"""The pose of a known object from its image (PnP): a linear solution, then its refinement.

Given points X of an object, their pixels p and the camera's interior (W
and, for a real lens, its distortion coefficients), find R and T of eq. 1.
Undistorting the pixels and applying ``W^-1`` gives the normalised
coordinates ``xn ~ [R T] (X, 1)``: a projection matrix with ``W = I``.

* :func:`pnp_linear`: for six or more points not in one plane, the
  normalised DLT (:func:`camtheory.images.dlt_projection_matrix`) gives
  ``s [R T]``; its left block is made a rotation (the nearest one, by SVD)
  and T divided by the scale s. For four or more points on one plane, the
  plane's homography gives the pose instead
  (:func:`camtheory.images.homography_pose`): a plane fixes a homography
  only, and that is enough once W is known.
* :func:`refine_pose`: the linear solution minimises an algebraic error; the
  pose that minimises the squared reprojection error in pixels, the
  maximum-likelihood pose for Gaussian noise, is found from it by
  Levenberg-Marquardt (as ``cv2.solvePnP`` does by default).
* :func:`solve_pnp`: both, one after the other.
"""

from typing import NamedTuple

import numpy as np

from camtheory._validate import as_intrinsic, as_points, as_pose
from camtheory.distortion import normalize_pixels, undistort
from camtheory.images import _refine
from camtheory.images.calibration import SUBSPACE_RTOL, dlt_homography, dlt_projection_matrix, homography_pose

__all__ = ["PoseEstimate", "pnp_linear", "refine_pose", "solve_pnp"]


class PoseEstimate(NamedTuple):
    """Result of :func:`refine_pose` and :func:`solve_pnp`.

    Attributes
    ----------
    R : ndarray, shape (3, 3)
    T : ndarray, shape (3,)
        The pose of eq. 1, ``Xc = R X + T``.
    rms : float
        Root-mean-square reprojection error, pixels.
    steps : int
        Levenberg-Marquardt steps tried.
    """

    R: np.ndarray
    T: np.ndarray
    rms: float
    steps: int


def _correspondences(X, p, minimum):
    X = as_points(X, "X", allow_empty=True)
    p = as_points(p, "p", dim=2, allow_empty=True)
    if len(X) != len(p):
        raise ValueError(f"X and p must hold the same number of points, got {len(X)} and {len(p)}")
    if len(X) < minimum:
        raise ValueError(f"X and p must hold at least {minimum} correspondences for a pose, got {len(X)}")
    return X, p


def _coefficients(coefficients):
    return np.zeros(5) if coefficients is None else coefficients


def _nearest_rotation(A):
    """The rotation nearest to A (Frobenius norm) and the mean singular value of A: ``A ~ s R``."""
    U, S, Vt = np.linalg.svd(A)
    R = U @ np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))]) @ Vt
    return R, float(S.mean())


def pnp_linear(X, p, W, coefficients=None):
    """A linear estimate of the pose ``(R, T)`` from points X and their pixels p (no iteration).

    Parameters
    ----------
    X : array_like, shape (N, 3)
        Object points: N >= 6 not all on one plane, or N >= 4 on one plane
        (not all on one line).
    p : array_like, shape (N, 2)
        Their pixels ``(c, r)``, as observed (distorted).
    W : array_like, shape (3, 3)
        Intrinsic matrix (a skew allowed).
    coefficients : array_like, shape (5,), optional
        Brown-Conrady ``(k1, k2, p1, p2, k3)``; None for a lens without
        distortion.

    Returns
    -------
    R : ndarray, shape (3, 3)
    T : ndarray, shape (3,)

    Raises
    ------
    ValueError
        For bad input, too few points, points all on one line, or pixels
        outside the lens's invertible region.
    """
    X, p = _correspondences(X, p, 4)
    W = as_intrinsic(W)
    xn = undistort(normalize_pixels(p, W), _coefficients(coefficients))
    centred = X - X.mean(axis=0)
    U, S, Vt = np.linalg.svd(centred, full_matrices=False)
    if S[1] <= SUBSPACE_RTOL * S[0]:
        raise ValueError(f"X must not lie on one line (a line fixes no pose), got singular values {S.round(6).tolist()}")
    if S[2] > SUBSPACE_RTOL * S[0]:
        if len(X) < 6:
            raise ValueError(f"X and p must hold at least 6 correspondences for points not on one plane, got {len(X)}")
        P = dlt_projection_matrix(X, xn)  # s [R T], s > 0 (the points in front)
        R, s = _nearest_rotation(P[:, :3])
        return R, P[:, 3] / s
    # On one plane: its own frame B = (e1, e2, e1 x e2) at the centroid o; X = o + B (a, b, 0).
    B = Vt.T * np.array([1.0, 1.0, np.sign(np.linalg.det(Vt))])
    o = X.mean(axis=0)
    ab = centred @ B[:, :2]
    R_plane, T_plane = homography_pose(dlt_homography(ab, xn), np.eye(3))
    # Xc = R_plane B^T (X - o) + T_plane.
    R = R_plane @ B.T
    return R, T_plane - R @ o


def refine_pose(X, p, W, R, T, coefficients=None):
    """The pose that minimises the squared reprojection error, by Levenberg-Marquardt from ``(R, T)``.

    Parameters
    ----------
    X : array_like, shape (N, 3)
        Object points, N >= 3, in front of the camera at the start.
    p : array_like, shape (N, 2)
        Observed pixels.
    W : array_like, shape (3, 3)
        Intrinsic matrix.
    R, T : array_like, shapes (3, 3), (3,)
        The starting pose (:func:`pnp_linear`).
    coefficients : array_like, shape (5,), optional
        Brown-Conrady coefficients; None for none.

    Returns
    -------
    PoseEstimate
    """
    X, p = _correspondences(X, p, 3)
    W = as_intrinsic(W)
    R, T = as_pose(R, T)
    k = _coefficients(coefficients)

    def evaluate(pose):
        proj = _refine.reproject(X, W, *pose, k)
        return (proj.p - p).ravel(), proj.pose.reshape(-1, 6)

    (R, T), cost, steps = _refine.levenberg_marquardt(
        evaluate, lambda pose, step: _refine.moved(*pose, step), (R, T), np.concatenate([np.ones(3), np.abs(T)])
    )
    return PoseEstimate(R, T, float(np.sqrt(cost / len(X))), steps)


def solve_pnp(X, p, W, coefficients=None):
    """The pose of an object from its points and their pixels: :func:`pnp_linear`, then :func:`refine_pose`.

    ``cv2.solvePnP(X, p, W, coefficients)`` (its default, iterative method)
    finds the same minimum.

    Parameters
    ----------
    X, p, W, coefficients
        As for :func:`pnp_linear`.

    Returns
    -------
    PoseEstimate
    """
    R, T = pnp_linear(X, p, W, coefficients)
    return refine_pose(X, p, W, R, T, coefficients)
