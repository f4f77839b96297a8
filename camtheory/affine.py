"""Chapter 5: the affine camera and non-perspective cameras in general (eqs. 16-17).

Every non-perspective model (weak perspective, orthographic, scaled
orthographic, paraperspective, affine) has a 3x4 matrix whose last row is
``(0, 0, 0, p34)``: the "depth" p34 is one constant for all points. Dividing by
it leaves an affine map of the plane::

    (c, r) = M X + v,    M = P[:2, :3] / p34 (2x3),   v = P[:2, 3] / p34.

Relative to a reference pair (an object point Xr and its image pr) the
translation drops out, ``p - pr = M (X - Xr)``. Any affine map sends the
centroid of a point set to the centroid of the images, so the centroids of X
and of p always form such a pair: that is why they are the default reference.

:func:`affine_matrix` is the notes' eq. 17: weak perspective written for an
object frame placed at the centroid. :class:`AffineCamera` holds a general
``(M, v)`` and can be fitted to point correspondences by least squares.
"""

import numpy as np

from camtheory._validate import (
    as_affine_projection_matrix,
    as_array,
    as_intrinsic,
    as_points,
    as_pose,
    check_result,
    positive_depth,
)

__all__ = ["affine_matrix", "AffineCamera"]

#: Centred points whose smallest singular value is below this fraction of the
#: largest count as coplanar (rank < 3) in :meth:`AffineCamera.fit`.
FIT_RCOND = 1e-10


def affine_matrix(W, R, T, Xbar, *, check=True):
    """Affine camera matrix of the notes (eq. 17), for centroid-relative points.

    The object frame is moved to the reference point Xbar (the centroid), so
    the translation becomes the centroid's camera coordinates
    ``(xbar_c, ybar_c, zbar_c) = R Xbar + T`` and every depth is replaced by
    ``zbar_c``::

        P_affine = [[f sx r1, f sx xbar_c + c0 zbar_c],
                    [f sy r2, f sy ybar_c + r0 zbar_c],
                    [0 0 0,   zbar_c                 ]]

    **The matrix acts on centroid-relative coordinates** ``(X - Xbar, 1)``,
    not on X. Applied that way it gives exactly the weak-perspective image
    with ``zbar = zbar_c`` (eq. 13).

    Parameters
    ----------
    W : array_like, shape (3, 3)
        Intrinsic matrix (eq. 7).
    R : array_like, shape (3, 3)
        Rotation matrix.
    T : array_like, shape (3,)
        Translation ``(tx, ty, tz)``.
    Xbar : array_like, shape (3,)
        Reference point (centroid) in the object frame; it must lie in front
        of the camera.
    check : bool
        Validate the arguments (the default). False is for a caller that
        has already validated them (:class:`~camtheory.camera.Camera`):
        they are then used as given, float arrays of the shapes above.

    Returns
    -------
    P_affine : ndarray, shape (3, 4)
        Last row ``(0, 0, 0, zbar_c)``.
    """
    if check:
        W = as_intrinsic(W)
        R, T = as_pose(R, T)
        Xbar = as_array(Xbar, "Xbar", (3,), allow_batch=False)
    xbar_c, ybar_c, zbar_c = R @ Xbar + T
    positive_depth(float(zbar_c), "Xbar", "zbar_c = r3 Xbar + tz")
    P = np.zeros((3, 4))
    P[:2, :3] = W[:2, :2] @ R[:2]
    P[:2, 3] = W[:2, :2] @ np.array([xbar_c, ybar_c]) + W[:2, 2] * zbar_c
    P[2, 3] = zbar_c
    return check_result(P, "W, T and Xbar", "P_affine")


class AffineCamera:
    """A non-perspective camera ``(c, r) = M X + v``.

    Parameters
    ----------
    M : array_like, shape (2, 3)
        Linear part.
    v : array_like, shape (2,)
        Translation ``(v_x, v_y)``, in pixels: the image of the object origin.

    Attributes
    ----------
    rms : float or None
        Root-mean-square reprojection residual,
        ``sqrt(mean_i ||p_i - (M X_i + v)||^2)``, for a camera made by
        :meth:`fit`; None otherwise.
    """

    def __init__(self, M, v):
        M = as_array(M, "M", (2, 3), allow_batch=False).copy()
        v = as_array(v, "v", (2,), allow_batch=False).copy()
        M.setflags(write=False)
        v.setflags(write=False)
        self._M = M
        self._v = v
        self.rms = None

    @property
    def M(self):
        """ndarray, shape (2, 3): the linear part (read-only)."""
        return self._M

    @property
    def v(self):
        """ndarray, shape (2,): the translation (read-only)."""
        return self._v

    @property
    def P(self):
        """ndarray, shape (3, 4): the matrix ``[[M, v], [0, 0, 0, 1]]``."""
        P = np.zeros((3, 4))
        P[:2, :3] = self._M
        P[:2, 3] = self._v
        P[2, 3] = 1.0
        return P

    def project(self, X):
        """Project object points, ``(c, r) = M X + v``.

        Parameters
        ----------
        X : array_like, shape (N, 3) or (3,)
            Points in the object frame.

        Returns
        -------
        p : ndarray, shape (N, 2)
            Pixel coordinates ``(c, r)``.
        """
        X = as_points(X, "X")
        return check_result(X @ self._M.T + self._v, "X", "M X + v")

    def project_relative(self, Xrel):
        """Project relative coordinates, ``(c', r') = M X'``.

        Parameters
        ----------
        Xrel : array_like, shape (N, 3) or (3,)
            Object points relative to a reference point, ``X' = X - Xr``.

        Returns
        -------
        prel : ndarray, shape (N, 2)
            Image points relative to the image of the reference, ``p' = p - pr``.
        """
        Xrel = as_points(Xrel, "Xrel")
        return check_result(Xrel @ self._M.T, "Xrel", "M X'")

    @staticmethod
    def relative(X, p, Xr=None, pr=None):
        """Coordinates relative to a reference point: ``X - Xr`` and ``p - pr``.

        Parameters
        ----------
        X : array_like, shape (N, 3) or (3,)
            Object points.
        p : array_like, shape (N, 2) or (2,)
            Their images ``(c, r)``.
        Xr : array_like, shape (3,), optional
            Object reference point; default the centroid of X.
        pr : array_like, shape (2,), optional
            Image reference point; default the centroid of p. It must be the
            image of Xr for ``p' = M X'`` to hold; the two centroids always
            correspond under an affine camera.

        Returns
        -------
        Xrel : ndarray, shape (N, 3)
        prel : ndarray, shape (N, 2)
        """
        X = as_points(X, "X")
        p = as_points(p, "p", dim=2)
        if len(X) != len(p):
            raise ValueError(f"X and p must hold the same number of points, got {len(X)} and {len(p)}")
        Xr = X.mean(axis=0) if Xr is None else as_array(Xr, "Xr", (3,), allow_batch=False)
        pr = p.mean(axis=0) if pr is None else as_array(pr, "pr", (2,), allow_batch=False)
        return X - Xr, p - pr

    @classmethod
    def from_P(cls, P):
        """Build the camera from a non-perspective 3x4 matrix.

        ``M = P[:2, :3] / p34`` and ``v = P[:2, 3] / p34``.

        Parameters
        ----------
        P : array_like, shape (3, 4)
            Matrix whose last row is ``(0, 0, 0, p34)`` with p34 nonzero (the
            first three entries must be zero to within 1e-12 of ``|p34|``).

        Returns
        -------
        AffineCamera
        """
        P = as_affine_projection_matrix(P)
        with np.errstate(over="ignore"):  # reported by check_result
            Mv = P[:2] / P[2, 3]
        Mv = check_result(Mv, "P", "P[:2] / p34")
        return cls(Mv[:, :3], Mv[:, 3])

    @classmethod
    def fit(cls, X, p):
        """Fit ``(M, v)`` to correspondences by linear least squares.

        In centroid-relative coordinates the model is ``p' = M X'`` (the
        centroids correspond), so M is the least-squares solution of
        ``X' M^T = p'`` and ``v = pbar - M Xbar``.

        Parameters
        ----------
        X : array_like, shape (N, 3)
            Object points, N >= 4, not coplanar.
        p : array_like, shape (N, 2)
            Their observed images ``(c, r)``.

        Returns
        -------
        AffineCamera
            With ``.rms`` the root-mean-square residual.

        Raises
        ------
        ValueError
            If fewer than 4 points are given, or the centred points have rank
            below 3 (all points coplanar or collinear): then M is not unique,
            since any component of M normal to the points' plane is invisible.
        """
        X = as_points(X, "X")
        p = as_points(p, "p", dim=2)
        if len(X) != len(p):
            raise ValueError(f"X and p must hold the same number of points, got {len(X)} and {len(p)}")
        if len(X) < 4:
            raise ValueError(f"X must hold at least 4 non-coplanar points to fit an affine camera, got {len(X)}")
        Xbar = X.mean(axis=0)
        pbar = p.mean(axis=0)
        Xrel = X - Xbar
        sv = np.linalg.svd(Xrel, compute_uv=False)
        if sv[-1] <= FIT_RCOND * sv[0]:
            rank = int(np.count_nonzero(sv > FIT_RCOND * sv[0]))
            raise ValueError(
                f"X must not be coplanar (M would not be determined), got centred points of rank {rank} < 3 "
                f"(singular values {np.array2string(sv, precision=3)})"
            )
        Mt, *_ = np.linalg.lstsq(Xrel, p - pbar, rcond=None)
        M = Mt.T
        cam = cls(M, pbar - M @ Xbar)
        residual = p - cam.project(X)
        # Scaled by the largest residual so that squaring neither overflows (p ~ 1e200) nor underflows.
        big = float(np.abs(residual).max())
        cam.rms = big * float(np.sqrt(np.mean(np.sum((residual / big) ** 2, axis=1)))) if big > 0 else 0.0
        return cam

    def __repr__(self):
        return f"AffineCamera(M={self._M.tolist()}, v={self._v.tolist()})"
