"""Chapter 3: homogeneous coordinates and the projection matrix P = W M (eqs. 5-10).

In homogeneous coordinates the whole chain of chapter 2 is one matrix::

    lambda (c, r, 1) = W (xc, yc, zc) = W [R T] (x, y, z, 1) = P (x, y, z, 1)

with the intrinsic matrix ``W`` (eq. 7), the exterior matrix ``M = [R T]``
(eq. 8) and ``lambda = zc`` (eq. 9). :class:`Camera` holds the interior
parameters ``f, sx, sy, c0, r0`` and the pose ``R, T``, and projects with the
full perspective model or any of the linear approximations of chapters 4
and 5 (:mod:`camtheory.approximations`, :mod:`camtheory.affine`).
"""

import math
from typing import NamedTuple

import numpy as np

from camtheory import affine as _affine
from camtheory import approximations as _approx
from camtheory import _kernels_projection as _kernels
from camtheory._depth import BehindCameraWarning
from camtheory._numeric import exponent
from camtheory._validate import (
    as_array,
    as_flag,
    as_points,
    as_projection_matrix,
    as_rotation,
    as_scalar,
    as_translation,
    check_finite,
    check_result,
    focal_products,
    rotation_rows,
    vector_floats,
)

__all__ = [
    "MODELS",
    "intrinsic_matrix",
    "exterior_matrix",
    "project_homogeneous",
    "ProjectionDecomposition",
    "decompose_projection_matrix",
    "Camera",
    "BehindCameraWarning",
]

#: Projection models understood by :meth:`Camera.project`.
MODELS = ("perspective", "weak_perspective", "orthographic", "scaled_orthographic", "paraperspective", "affine")

#: Relative size at or below which a matrix counts as rank deficient: a
#: determinant over the product of the row norms of its matrix (1 for
#: orthogonal rows, 0 for dependent ones, about 1e-16 from rounding alone).
#: :func:`decompose_projection_matrix` applies it to the left 3x3 block of P,
#: :func:`project_homogeneous` to the largest 3x3 minor of P after scaling
#: its rows and last column to unit size.
RANK_RTOL = _kernels.RANK_RTOL


def intrinsic_matrix(f, sx, sy, c0, r0):
    """The intrinsic matrix W (eq. 7).

    ::

        W = [[f sx, 0,    c0],
             [0,    f sy, r0],
             [0,    0,    1 ]]

    Parameters
    ----------
    f : float
        Image distance.
    sx, sy : float
        Scale factors, pixels per unit length.
    c0, r0 : float
        Principal point, in pixels.

    Returns
    -------
    W : ndarray, shape (3, 3)

    Raises
    ------
    ValueError
        If f, sx or sy is zero (then ``det W = f^2 sx sy = 0``), naming which,
        or if ``f sx`` or ``f sy`` overflows or underflows to 0 in float64.
    """
    values = {}
    for name, value in (("f", f), ("sx", sx), ("sy", sy)):
        values[name] = as_scalar(value, name)
        if values[name] == 0:
            raise ValueError(f"{name} must be nonzero: det W = f^2 sx sy would be 0, got {name} = 0")
    c0 = as_scalar(c0, "c0")
    r0 = as_scalar(r0, "r0")
    # f sx may overflow to inf (f = sx = 1e200) or underflow to 0 (W singular after all).
    fsx, fsy = focal_products(values["f"], values["sx"], values["sy"])
    return np.array([[fsx, 0.0, c0], [0.0, fsy, r0], [0.0, 0.0, 1.0]])


def exterior_matrix(R, T):
    """The exterior matrix ``M = [R T]`` (eq. 8), shape (3, 4).

    Parameters
    ----------
    R : array_like, shape (3, 3)
        Rotation matrix.
    T : array_like, shape (3,)
        Translation ``(tx, ty, tz)``.

    Returns
    -------
    M : ndarray, shape (3, 4)
        Maps homogeneous object points ``(x, y, z, 1)`` to ``(xc, yc, zc)``.
    """
    R = as_rotation(R, "R", allow_batch=False)
    T = as_translation(T)
    return np.hstack([R, T[:, None]])


def project_homogeneous(P, X, return_mask=False):
    """Project points with a 3x4 matrix: ``lambda (c, r, 1) = P (X, 1)`` (eq. 9).

    The formula as the book writes it is ``project_homogeneous_reference``;
    this function computes the same pixels with a blocked kernel and adds the
    checks and the depth rules.

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix. For ``P = W M``, ``lambda`` is the depth zc; for
        any other P it is a multiple of it, and "in front" means
        ``lambda > 0`` (so ``-P`` puts every point behind).
    X : array_like, shape (N, 3) or (3,)
        Points in the object frame.
    return_mask : bool
        If True, return ``(p, in_front)`` and do not warn.

    Returns
    -------
    p : ndarray, shape (N, 2)
        Pixel coordinates ``(c, r)``.
    in_front : ndarray of bool, shape (N,)
        ``lambda > 0``; only when `return_mask` is True.

    Raises
    ------
    ValueError
        For bad input; if P has a zero last row or rank below 3 (it maps
        space onto a line or a point: not a camera); or if ``lambda = 0`` for
        some point (it lies on the camera plane) to within
        ``ZERO_DEPTH_RTOL`` times the size of the terms summed into that
        point's lambda.

    Warns
    -----
    BehindCameraWarning
        If some ``lambda < 0`` and `return_mask` is False.
    """
    P = as_projection_matrix(P)
    _kernels.check_projection_rank(P)
    return_mask = as_flag(return_mask, "return_mask")
    X = as_points(X, "X", finite=False)  # the kernel checks finiteness on its way
    return _kernels.perspective(P, X, return_mask, stacklevel=2)


# ----------------------------------------------------------------------------
# Reference formulas. They read like the equations of chapters 3 to 5 and are what
# the book shows; the public functions compute the same numbers with the kernels of
# camtheory/_kernels_projection.py (tests/test_kernels.py holds them together). They
# check nothing: give them what the public functions accept after their checks.


def project_homogeneous_reference(P, X):
    """Eq. 9 as written: ``lambda (c, r, 1) = P (x, y, z, 1)``, then divide by lambda.

    P (3, 4), X (N, 3) finite; returns the pixels (N, 2).
    """
    X1 = np.column_stack([X, np.ones(len(X))])  # homogeneous object points (x, y, z, 1)
    lam_c_r_1 = X1 @ P.T  # each row is lambda (c, r, 1)
    lam = lam_c_r_1[:, 2:]
    return lam_c_r_1[:, :2] / lam


def project_linear_reference(P, X):
    """A linear model (eqs. 13, 15, 17): ``(c, r) = P[:2] (x, y, z, 1) / p34``, one depth for all.

    P (3, 4) with last row ``(0, 0, 0, p34)``, X (N, 3); returns the pixels (N, 2).
    """
    X1 = np.column_stack([X, np.ones(len(X))])
    return X1 @ P[:2].T / P[2, 3]


def project_reference(camera, X, model="perspective", *, zbar=None, s=None, Xbar=None):
    """:meth:`Camera.project` in equations: the model's matrix, then eq. 9 or its linear form.

    The references default to the centroid of X, as in :meth:`Camera.project`;
    the affine matrix of eq. 17 acts on centroid-relative points ``X - Xbar``.
    """
    if model == "affine":
        Xbar = X.mean(axis=0) if Xbar is None else np.asarray(Xbar, dtype=float)
        return project_linear_reference(camera.projection_matrix("affine", Xbar=Xbar), X - Xbar)
    P = camera.projection_matrix(model, X, zbar=zbar, s=s, Xbar=Xbar)
    if model == "perspective":
        return project_homogeneous_reference(P, X)
    return project_linear_reference(P, X)


class ProjectionDecomposition(NamedTuple):
    """Result of :func:`decompose_projection_matrix`: unpacks as ``W, R, T``.

    ``P = scale * W [R T]`` for some nonzero scalar ``scale``, which is
    ``P[2, :3] @ R[2]``.
    """

    W: np.ndarray
    R: np.ndarray
    T: np.ndarray

    @property
    def fsx(self):
        """float: ``W[0, 0] = f sx``."""
        return float(self.W[0, 0])

    @property
    def fsy(self):
        """float: ``W[1, 1] = f sy``."""
        return float(self.W[1, 1])

    @property
    def c0(self):
        """float: ``W[0, 2]``, the principal point column."""
        return float(self.W[0, 2])

    @property
    def r0(self):
        """float: ``W[1, 2]``, the principal point row."""
        return float(self.W[1, 2])

    @property
    def skew(self):
        """float: ``W[0, 1]``; zero for the notes' W, nonzero for a general P."""
        return float(self.W[0, 1])


def _rq(A):
    """RQ decomposition ``A = K Q`` (K upper triangular, Q orthogonal) via QR of the flipped matrix.

    With J the exchange matrix, ``(J A)^T = Q0 R0`` gives
    ``A = (J R0^T J)(J Q0^T)``, and J R0^T J is upper triangular.
    """
    Q0, R0 = np.linalg.qr(A[::-1].T)
    return R0.T[::-1, ::-1], Q0.T[::-1]


def decompose_projection_matrix(P):
    """Recover ``W, R, T`` from a projection matrix ``P = scale * W [R T]``.

    The left 3x3 block is ``scale * W R``; its RQ decomposition (computed with
    numpy's QR of the row-flipped matrix) gives the upper triangular factor and
    the rotation. P is only defined up to a nonzero scale, sign included, so
    the scale is fixed by:

    * ``W[2, 2] = 1``;
    * ``W[0, 0] = f sx > 0`` and ``W[1, 1] = f sy > 0``, with ``det R = +1``.
      This is always possible: P is first multiplied by the sign of the
      determinant of its left 3x3, and the RQ factors are then made to have
      a positive triangular diagonal, which leaves a factor of determinant +1.

    A P built from W with ``f sx, f sy > 0`` comes back exactly; one with
    both negative (negative f) comes back as the same camera turned by pi
    about its optical axis; one with a single negative entry (a mirrored
    image) comes back with the opposite depth sign (``scale < 0``).

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix, any nonzero scale; its left 3x3 must be invertible.

    Returns
    -------
    ProjectionDecomposition
        Named tuple ``(W, R, T)`` with ``W`` upper triangular, shape (3, 3),
        ``W[2, 2] = 1``, positive diagonal, and possibly a skew ``W[0, 1]``;
        ``R`` a rotation (3, 3); ``T`` shape (3,). Properties ``fsx``,
        ``fsy``, ``c0``, ``r0``, ``skew`` read the entries of W.

    Raises
    ------
    ValueError
        If P is not a finite (3, 4) array, or its left 3x3 is singular
        (``|det| <= RANK_RTOL`` times the product of its row norms).
    """
    P = as_projection_matrix(P)
    amax = float(np.abs(P[:, :3]).max())
    if amax == 0:
        raise ValueError("P must have an invertible left 3x3 block (rank 3), got a zero block")
    # P is defined up to scale: bring its left block to unit size (exactly, by a power of two) so
    # that neither det nor the products below overflow or underflow (P * 1e-200 is the same camera).
    P = np.ldexp(P, -exponent(amax))
    A = P[:, :3]
    rows = np.abs(A).max(axis=1)
    # |det| over the product of the row norms does not depend on the row scales: compute it on
    # rows of unit size, so that very unequal rows (f sx = 1e10 above r3) do not underflow.
    An = A / np.where(rows > 0, rows, 1.0)[:, None]
    det = float(np.linalg.det(An))
    hadamard = float(np.prod(np.linalg.norm(An, axis=1)))
    relative = abs(det) / hadamard if hadamard else 0.0
    if not relative > RANK_RTOL:
        raise ValueError(
            f"P must have an invertible left 3x3 block (rank 3), got |det| = {relative:.3g} "
            "of the product of its row norms"
        )
    sign = 1.0 if det > 0 else -1.0
    K, Q = _rq(sign * A)
    # Flip paired signs so that K has a positive diagonal; K D D Q = K Q.
    D = np.sign(np.diag(K))
    K = K * D
    Q = D[:, None] * Q
    # det(sign A) > 0 and det K > 0, hence det Q = +1: Q is a rotation.
    scale = sign * K[2, 2]
    W = K / K[2, 2]
    # The structural entries are exact by construction, not up to rounding.
    W[1, 0] = W[2, 0] = W[2, 1] = 0.0
    W[2, 2] = 1.0
    T = check_result(np.linalg.solve(W, P[:, 3] / scale), "P", "the translation T")
    return ProjectionDecomposition(W, Q, T)


def _readonly(a):
    a = np.array(a, dtype=float)
    a.flags.writeable = False
    return a


class Camera:
    """A perspective camera with interior parameters and pose.

    Projection: ``lambda (c, r, 1) = P (x, y, z, 1)`` with ``P = W M`` (eq. 9),
    or one of the linear approximations (see :meth:`project`).

    Parameters
    ----------
    f : float
        Image distance, nonzero (negative gives the inverted physical image).
    sx, sy : float
        Nonzero scale factors, pixels per unit length.
    c0, r0 : float
        Principal point, in pixels.
    R : array_like, shape (3, 3)
        Rotation of the object frame relative to the camera frame.
    T : array_like, shape (3,)
        Translation: the object origin in camera coordinates.

    Attributes
    ----------
    f, sx, sy, c0, r0 : float
    R : ndarray, shape (3, 3)
    T : ndarray, shape (3,)
    W : ndarray, shape (3, 3)
        Intrinsic matrix (eq. 7).
    M : ndarray, shape (3, 4)
        Exterior matrix ``[R T]`` (eq. 8).
    P : ndarray, shape (3, 4)
        Projection matrix ``W M`` (eq. 9).
    center : ndarray, shape (3,)
        Camera centre in the object frame, ``-R^T T``.

    All are read-only.
    """

    def __init__(self, f, sx, sy, c0, r0, R, T):
        # Checked once, here; from then on the camera's own W, R, T are trusted by project.
        f, sx, sy, c0, r0 = (as_scalar(v, n) for v, n in ((f, "f"), (sx, "sx"), (sy, "sy"), (c0, "c0"), (r0, "r0")))
        for name, value in (("f", f), ("sx", sx), ("sy", sy)):
            if value == 0:
                raise ValueError(f"{name} must be nonzero: det W = f^2 sx sy would be 0, got {name} = 0")
        fsx, fsy = focal_products(f, sx, sy)
        rows = rotation_rows(R, "R")
        T = vector_floats(T, "T", 3)
        self._f, self._sx, self._sy, self._c0, self._r0, self._fsx, self._fsy = f, sx, sy, c0, r0, fsx, fsy
        # M = [R T] and P = W M (eqs. 8-9) in plain floats: W's rows are (f sx, 0, c0), (0, f sy, r0), (0, 0, 1).
        M = [r + [t] for r, t in zip(rows, T)]
        P = [[fsx * a + c0 * c for a, c in zip(M[0], M[2])], [fsy * b + r0 * c for b, c in zip(M[1], M[2])], M[2]]
        if not all(math.isfinite(x) for row in P for x in row):
            with np.errstate(over="ignore", invalid="ignore"):
                check_result(np.array(P), "T", "P = W M")  # raises
        self._W = _readonly([[fsx, 0.0, c0], [0.0, fsy, r0], [0.0, 0.0, 1.0]])
        self._M = _readonly(M)
        self._P = _readonly(P)
        self._R, self._T = self._M[:, :3], self._M[:, 3]
        # Per-camera constants of the kernels, computed once.
        self._pmax = max(abs(x) for row in P for x in row)
        self._rows = M  # (r_i, t_i) as plain floats, for the model matrices
        self._Prows = P
        self._orthographic = self._linear_rows(sx, sy, c0, r0)

    def _linear_rows(self, a, b, c, r, zc=None):
        """Kernel rows ``[a r1, a tx + c], [b r2, b ty + r], [r3, tz]`` (3, 4), or None on overflow.

        The first two are a linear model's ``P[:2] / p34``; the third gives the
        true depth of each point. `zc`, when given, replaces tz (the affine
        model, whose kernel works on X - Xbar).
        """
        (r11, r12, r13, tx), (r21, r22, r23, ty), (r31, r32, r33, tz) = self._rows
        rows = [[a * r11, a * r12, a * r13, a * tx + c], [b * r21, b * r22, b * r23, b * ty + r],
                [r31, r32, r33, tz if zc is None else zc]]
        if not math.isfinite(sum(rows[0]) + sum(rows[1])):  # (a NaN or inf entry makes the sum non-finite)
            return None
        return np.array(rows)

    # -- parameters ---------------------------------------------------------
    f = property(lambda self: self._f, doc="float: image distance.")
    sx = property(lambda self: self._sx, doc="float: column scale factor, pixels per unit length.")
    sy = property(lambda self: self._sy, doc="float: row scale factor, pixels per unit length.")
    c0 = property(lambda self: self._c0, doc="float: principal point column.")
    r0 = property(lambda self: self._r0, doc="float: principal point row.")
    R = property(lambda self: self._R, doc="ndarray (3, 3): rotation (read-only).")
    T = property(lambda self: self._T, doc="ndarray (3,): translation (read-only).")
    W = property(lambda self: self._W, doc="ndarray (3, 3): intrinsic matrix, eq. 7 (read-only).")
    M = property(lambda self: self._M, doc="ndarray (3, 4): exterior matrix [R T], eq. 8 (read-only).")
    P = property(lambda self: self._P, doc="ndarray (3, 4): projection matrix W M, eq. 9 (read-only).")

    @property
    def center(self):
        """ndarray, shape (3,): the camera centre in the object frame, ``-R^T T``."""
        return -self._R.T @ self._T

    # -- constructors -------------------------------------------------------
    @classmethod
    def from_P(cls, P, f=1.0, skew_rtol=1e-9):
        """Build a camera from a projection matrix by RQ decomposition.

        Parameters
        ----------
        P : array_like, shape (3, 4)
            Projection matrix, any nonzero scale.
        f : float
            P fixes only the products ``f sx`` and ``f sy``; the given f
            splits them (``sx = W[0, 0] / f``).
        skew_rtol : float
            Largest accepted ``|skew| / max(f sx, f sy)``; this camera model
            has no skew parameter.

        Returns
        -------
        Camera
            With ``f sx, f sy > 0`` (see :func:`decompose_projection_matrix`).

        Raises
        ------
        ValueError
            If P cannot be decomposed, or has a skew.
        """
        f = as_scalar(f, "f", nonzero=True)
        skew_rtol = as_scalar(skew_rtol, "skew_rtol")
        if skew_rtol < 0:
            raise ValueError(f"skew_rtol must be >= 0, got {skew_rtol}")
        d = decompose_projection_matrix(P)
        rel = abs(d.skew) / max(d.fsx, d.fsy)
        if rel > skew_rtol:
            raise ValueError(
                f"P must have no skew (Camera has no skew parameter; use decompose_projection_matrix), "
                f"got W[0, 1] = {d.skew:.6g} (relative {rel:.3g} > skew_rtol = {skew_rtol:g})"
            )
        return cls(f, d.fsx / f, d.fsy / f, d.c0, d.r0, d.R, d.T)

    @classmethod
    def from_euler(cls, f, sx, sy, c0, r0, omega, phi, kappa, T):
        """Build a camera whose rotation is ``R = Rx(omega) Ry(phi) Rz(kappa)``.

        The Euler angles omega, phi, kappa (omega a tilt about x_c, kappa a
        turn about the object's z axis, a swing only when omega = phi = 0;
        see erratum E16) follow the notes' frame-rotation matrices, see :func:`camtheory.rotations.euler_to_matrix`.

        Parameters
        ----------
        f, sx, sy, c0, r0 : float
            Interior parameters, as for :class:`Camera`.
        omega, phi, kappa : float
            Euler angles in radians.
        T : array_like, shape (3,)
            Translation.

        Returns
        -------
        Camera
        """
        # Imported here: rotations is a sibling chapter and not needed otherwise.
        from camtheory.rotations import euler_to_matrix

        # Scalars only: euler_to_matrix would turn arrays into a batch of R, and the error would blame R.
        omega, phi, kappa = (as_scalar(a, name) for a, name in ((omega, "omega"), (phi, "phi"), (kappa, "kappa")))
        return cls(f, sx, sy, c0, r0, euler_to_matrix(omega, phi, kappa), T)

    # -- frames -------------------------------------------------------------
    def to_camera(self, X):
        """Camera-frame coordinates ``Xc = R X + T`` (eq. 1), shape (N, 3)."""
        # (camtheory.frames.object_to_camera, without checking the camera's own R and T again)
        X = as_points(X, "X")
        return check_result(X @ self._R.T + self._T, "X", "R X + T")

    def depth(self, X):
        """Depths ``zc = r3 X + tz`` of object points, shape (N,)."""
        X = as_points(X, "X")
        return check_result(X @ self._R[2] + self._T[2], "X", "the depth r3 X + tz")

    # -- models -------------------------------------------------------------
    def _kernel_rows(self, model, X, zbar, s, Xbar):
        """The rows of :func:`camtheory._kernels_projection.linear` for a linear model, and its Xbar.

        The same matrices as :meth:`projection_matrix` (held to them by
        tests/test_kernels.py), from the camera's constants. Whenever a
        reference is refused, or a matrix overflows, the checked matrix
        functions are called instead: they raise the documented error.
        """
        if model == "orthographic":
            return self._orthographic, None
        if model == "weak_perspective" or model == "scaled_orthographic":
            if s is not None:
                s = as_scalar(s, "s", nonzero=True)
            else:
                if zbar is not None:
                    zbar = as_scalar(zbar, "zbar")
                else:
                    Xbar = _kernels.centroid(X) if Xbar is None else as_array(Xbar, "Xbar", (3,), allow_batch=False)
                    x, y, z = Xbar.tolist()
                    r31, r32, r33, tz = self._rows[2]
                    zbar = r31 * x + r32 * y + r33 * z + tz
                if not zbar > 0:
                    self._reference_depth(X, None if Xbar is not None else zbar, Xbar, model)  # raises
                if model == "weak_perspective":
                    A = self._linear_rows(self._fsx / zbar, self._fsy / zbar, self._c0, self._r0)
                    return A, None
                s = self._f / zbar
            return self._linear_rows(s * self._sx, s * self._sy, self._c0, self._r0), None
        Xbar = _kernels.centroid(X) if Xbar is None else as_array(Xbar, "Xbar", (3,), allow_batch=False)
        if model == "affine":
            x = Xbar.tolist()
            xc, yc, zc = (r[0] * x[0] + r[1] * x[1] + r[2] * x[2] + r[3] for r in self._rows)
            if not zc > 0:
                return None, Xbar
            # Eq. 17 divided by zbar_c, acting on X - Xbar; row 3 then gives r3 (X - Xbar) + zbar_c = zc.
            k = 1.0 / zc
            A = self._linear_rows(self._fsx * k, self._fsy * k, 0.0, 0.0, zc)
            if A is not None:
                A[0, 3], A[1, 3] = self._fsx * xc * k + self._c0, self._fsy * yc * k + self._r0
            return A, Xbar
        # Paraperspective: pbar = f(Xbar), J = (A - pbar r3) / dbar, P_para = [[J, pbar - J Xbar], [0, 1]].
        x = Xbar.tolist() + [1.0]
        rows = self._Prows  # [A a] in its first two rows, (r3, tz) in its last
        dbar = sum(pk * xk for pk, xk in zip(rows[2], x))
        if not dbar > 0:
            return None, Xbar
        out = []
        for row in rows[:2]:
            pbar = sum(pk * xk for pk, xk in zip(row, x)) / dbar
            J = [(row[j] - pbar * rows[2][j]) / dbar for j in range(3)]
            out.append(J + [pbar - (J[0] * x[0] + J[1] * x[1] + J[2] * x[2])])
        out.append(rows[2])
        if not math.isfinite(sum(out[0]) + sum(out[1])):
            return None, Xbar
        return np.array(out), None

    def _centroid(self, X, Xbar, model, need):
        if Xbar is not None:
            return as_array(Xbar, "Xbar", (3,), allow_batch=False)
        if X is None:
            raise ValueError(f"X or a reference must be given for model {model!r}, which needs {need}; got neither")
        return as_points(X, "X").mean(axis=0)

    def _reference_depth(self, X, zbar, Xbar, model):
        if zbar is not None:
            zbar = as_scalar(zbar, "zbar")
            what = "the reference depth"
        else:
            Xbar = self._centroid(X, Xbar, model, "a reference depth (zbar, Xbar or X)")
            zbar = float(self._R[2] @ Xbar + self._T[2])
            what = "the reference point (Xbar or the centroid of X)"
        if not zbar > 0:
            raise ValueError(f"zbar must be positive: {what} must lie in front of the camera, got zbar = {zbar:.6g}")
        return zbar

    def projection_matrix(self, model="perspective", X=None, *, zbar=None, s=None, Xbar=None):
        """The 3x4 projection matrix of a model.

        Parameters
        ----------
        model : str
            One of :data:`MODELS`:

            * ``"perspective"``: ``P = W M`` (eqs. 9-10);
            * ``"weak_perspective"``: eq. 13 with reference depth ``zbar``;
            * ``"orthographic"``: eq. 15;
            * ``"scaled_orthographic"``: eq. 15 scaled by ``s``
              (default ``s = f / zbar``);
            * ``"paraperspective"``: first-order Taylor expansion about ``Xbar``;
            * ``"affine"``: eq. 17, built from ``(xbar_c, ybar_c, zbar_c) = R Xbar + T``;
              it acts on centroid-relative coordinates ``(X - Xbar, 1)``.
        X : array_like, shape (N, 3), optional
            Points whose centroid is the default reference point.
        zbar : float, optional
            Reference depth (weak perspective, scaled orthographic); default
            ``r3 Xbar + tz``.
        s : float, optional
            Scale (scaled orthographic only).
        Xbar : array_like, shape (3,), optional
            Reference point in the object frame; default the centroid of X.

        Returns
        -------
        P : ndarray, shape (3, 4)

        Raises
        ------
        ValueError
            For an unknown model; if a needed reference is missing (none of
            the reference arguments nor X given); if an argument the model
            does not use is given, or more than one reference is given.
        """
        _check_references(model, zbar, s, Xbar)

        if model == "perspective":
            return self._P.copy()
        if model == "orthographic":
            return _approx.orthographic_matrix(self._sx, self._sy, self._c0, self._r0, self._R, self._T)
        if model == "weak_perspective":
            zbar = self._reference_depth(X, zbar, Xbar, model)
            return _approx.weak_perspective_matrix(self._W, self._R, self._T, zbar)
        if model == "scaled_orthographic":
            if s is None:
                s = self._f / self._reference_depth(X, zbar, Xbar, model)
            return _approx.scaled_orthographic_matrix(self._sx, self._sy, self._c0, self._r0, self._R, self._T, s)
        Xbar = self._centroid(X, Xbar, model, "a reference point (Xbar or X)")
        if model == "paraperspective":
            return _approx.paraperspective_matrix(self._W, self._R, self._T, Xbar)
        return _affine.affine_matrix(self._W, self._R, self._T, Xbar)

    def project(self, X, model="perspective", *, zbar=None, s=None, Xbar=None, return_mask=False):
        """Project object points to pixels ``(c, r)`` with the chosen model.

        Parameters
        ----------
        X : array_like, shape (N, 3) or (3,)
            Points in the object frame; a single point gives shape (1, 2).
        model : str
            One of :data:`MODELS`, see :meth:`projection_matrix`. For
            ``"affine"`` the eq. 17 matrix is applied to ``X - Xbar``, the
            coordinates it is written for.
        zbar, s, Xbar : optional
            Model references, see :meth:`projection_matrix`; by default they
            come from the centroid of X.
        return_mask : bool
            If True, return ``(p, in_front)`` and do not warn.

        Returns
        -------
        p : ndarray, shape (N, 2)
            Pixel coordinates ``(c, r)``.
        in_front : ndarray of bool, shape (N,)
            True depth ``zc > 0``, whatever the model; only with `return_mask`.

        Raises
        ------
        ValueError
            For bad input; for ``"perspective"`` if a point has ``zc = 0``.

        Warns
        -----
        BehindCameraWarning
            If some points are not in front of the camera and `return_mask`
            is False. The linear models do not divide by the point's own
            depth, so they project points at ``zc = 0`` too (and count them
            as not in front, as they do a depth within ``ZERO_DEPTH_RTOL``
            of the size of the terms summed into it).

        Notes
        -----
        The formulas are ``project_reference`` (the model's matrix, then
        eq. 9 or its linear form); this method computes the same pixels with
        the kernels of the package, from constants the camera computed when
        it was made, in one pass over X that gives the pixels and the depths
        together.
        """
        if not (type(model) is str and model == "perspective" and zbar is None and s is None and Xbar is None):
            _check_references(model, zbar, s, Xbar)
        return_mask = as_flag(return_mask, "return_mask")
        X = as_points(X, "X", finite=False)  # the kernels check finiteness on their way
        if model == "perspective":
            return _kernels.perspective(self._P, X, return_mask, 2, self._pmax)
        A, Xbar = self._kernel_rows(model, X, zbar, s, Xbar)
        if A is None:
            # Paraperspective, or a reference the fast rows refuse: the checked matrix (it raises
            # the documented error for a bad reference), brought to the kernel's rows.
            check_finite(X, "X")
            P = self.projection_matrix(model, X, zbar=zbar, s=s, Xbar=Xbar)
            A = np.vstack([P[:2] / P[2, 3], np.append(self._R[2], self._T[2])])
            if model == "affine":
                A[2, 3] = float(self._R[2] @ Xbar + self._T[2])
            Xbar = Xbar if model == "affine" else None
        return _kernels.linear(A, X, return_mask, 2, origin=Xbar)

    def affine_camera(self, model, X=None, *, zbar=None, s=None, Xbar=None):
        """The :class:`~camtheory.affine.AffineCamera` ``(M, v)`` of a linear model.

        ``affine_camera(model, X).project(X)`` equals ``project(X, model)``;
        for ``"affine"`` the centroid shift is folded into v, so the result
        acts on object coordinates X.

        Parameters
        ----------
        model : str
            Any of :data:`MODELS` except ``"perspective"``.
        X, zbar, s, Xbar : optional
            As for :meth:`projection_matrix`.

        Returns
        -------
        AffineCamera
        """
        model = _check_model(model)
        if model == "perspective":
            raise ValueError(
                f"model must be one of {', '.join(MODELS[1:])} (the affine cameras), got 'perspective'"
            )
        P = self.projection_matrix(model, X, zbar=zbar, s=s, Xbar=Xbar)
        cam = _affine.AffineCamera.from_P(P)
        if model == "affine":
            Xbar = self._centroid(X, Xbar, model, "a reference point (Xbar or X)")
            cam = _affine.AffineCamera(cam.M, cam.v - cam.M @ Xbar)
        return cam

    def __repr__(self):
        return (
            f"Camera(f={self._f!r}, sx={self._sx!r}, sy={self._sy!r}, c0={self._c0!r}, r0={self._r0!r}, "
            f"R={self._R.tolist()!r}, T={self._T.tolist()!r})"
        )


#: Optional reference arguments each model accepts.
_MODEL_REFERENCES = {
    "perspective": (),
    "orthographic": (),
    "weak_perspective": ("zbar", "Xbar"),
    "scaled_orthographic": ("s", "zbar", "Xbar"),
    "paraperspective": ("Xbar",),
    "affine": ("Xbar",),
}


def _check_model(model):
    if not isinstance(model, str) or model not in MODELS:
        raise ValueError(f"model must be one of {', '.join(MODELS)}; got {model!r}")
    return model


def _check_references(model, zbar, s, Xbar):
    """Reject unknown models, references a model does not use, and more than one reference."""
    _check_model(model)
    given = [k for k, v in (("zbar", zbar), ("s", s), ("Xbar", Xbar)) if v is not None]
    allowed = _MODEL_REFERENCES[model]
    unused = [k for k in given if k not in allowed]
    if unused:
        accepts = ", ".join(allowed) if allowed else "no reference"
        values = {"zbar": zbar, "s": s, "Xbar": Xbar}
        got = ", ".join(f"{k}={np.asarray(values[k]).tolist()!r}"[:40] for k in unused)
        raise ValueError(
            f"{', '.join(unused)} must not be given for model {model!r}, which does not use "
            f"{', '.join(unused)} (it accepts {accepts}); got {got}"
        )
    if len(given) > 1:
        raise ValueError(f"{' and '.join(given)}: at most one reference must be given for model {model!r}, got {len(given)}")


# ----------------------------------------------------------------------------
# Points at infinity, lines, the centre and the rays of a camera (chapter 3).
#
# Plain, readable numpy: each function is the formula of the chapter, in its
# notation. Homogeneous image points and lines are 3-vectors x = (x1, x2, x3)
# and l = (l1, l2, l3); x lies on l when l . x = 0.

__all__ += [
    "INFINITY_RTOL",
    "point_at_infinity",
    "vanishing_point",
    "to_pixels",
    "join",
    "meet",
    "is_on_line",
    "camera_center",
    "back_project",
]

#: Relative size at or below which a homogeneous coordinate counts as zero: a
#: point (x1, x2, x3) is at infinity when ``|x3| <= INFINITY_RTOL * |x|``, a
#: direction d is parallel to the image plane when ``|p3 . d| <= INFINITY_RTOL
#: * |p3| |d|`` (p3 the left part of the last row of P), and a join or meet is
#: undefined when ``|x1 x x2| <= INFINITY_RTOL * |x1| |x2|``.
INFINITY_RTOL = 1e-12


def _homogeneous_vectors(x, name, length):
    """Finite homogeneous vectors, shape (N, length) (one vector gives (1, length)); none may be zero."""
    x = as_points(x, name, dim=length)
    zero = ~np.any(x != 0, axis=1)
    if np.any(zero):
        raise ValueError(
            f"{name} must hold nonzero homogeneous vectors (the zero vector is no point and no line), "
            f"got the zero vector at index {int(np.argmax(zero))}"
        )
    return x


def _unit_rows(x):
    """Each row divided by its Euclidean norm (no overflow: the largest entry is divided out first)."""
    x = x / np.abs(x).max(axis=1, keepdims=True)
    return x / np.linalg.norm(x, axis=1, keepdims=True)


def point_at_infinity(d):
    """The point at infinity ``(d, 0)`` of the direction d: where parallel lines along d meet.

    A point ``X0 + t d`` of a line has the homogeneous coordinates
    ``(X0 + t d, 1) ~ (X0 / t + d, 1 / t)``, which tend to ``(d, 0)`` as t
    grows: every line with direction d, whatever its X0, ends there.

    Parameters
    ----------
    d : array_like, shape (N, 3) or (3,)
        Directions; any nonzero length (``d`` and ``k d`` give the same point).

    Returns
    -------
    ndarray, shape (N, 4)
        ``(d / |d|, 0)``.

    Raises
    ------
    ValueError
        If a direction is zero or not finite.
    """
    d = _unit_rows(_homogeneous_vectors(d, "d", 3))
    return np.hstack([d, np.zeros((len(d), 1))])


def vanishing_point(P, d, homogeneous=False):
    """The image of the direction d: ``x = P (d, 0) = P[:, :3] d`` (the vanishing point).

    The images of all lines with direction d converge there. The first three
    columns of P are the vanishing points of the object's x, y and z axes
    (``d = e1, e2, e3``); the fourth column is the image of the origin
    ``(0, 0, 0, 1)``, not a vanishing point.

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix (rank 3).
    d : array_like, shape (N, 3) or (3,)
        Directions in the object frame, nonzero.
    homogeneous : bool
        If False (the default), return pixels and refuse a direction parallel
        to the image plane. If True, return the homogeneous 3-vectors, whose
        last coordinate is 0 for such a direction (a vanishing point at
        infinity: the images of the lines are parallel).

    Returns
    -------
    ndarray, shape (N, 2) or (N, 3)
        Pixels ``(c, r)``, or unit homogeneous vectors ``x`` with the sign
        of ``P[:, :3] d``.

    Raises
    ------
    ValueError
        For bad input; if P has rank below 3; without `homogeneous`, if a
        direction is parallel to the image plane: ``|p3 . d| <= INFINITY_RTOL
        |p3| |d|`` with p3 = ``P[2, :3]``.
    """
    P = as_projection_matrix(P)
    _kernels.check_projection_rank(P)
    d = _unit_rows(_homogeneous_vectors(d, "d", 3))
    x = point_at_infinity(d) @ P.T  # = d @ P[:, :3].T
    if homogeneous:
        return _unit_rows(x)
    p3 = P[2, :3]
    parallel = np.abs(d @ p3) <= INFINITY_RTOL * np.linalg.norm(p3)
    if np.any(parallel):
        i = int(np.argmax(parallel))
        raise ValueError(
            "d must not be parallel to the image plane for a vanishing point in pixels (its vanishing point is "
            f"at infinity: the images of the lines are parallel; pass homogeneous=True), got d = {d[i].tolist()} "
            f"at index {i}, with p3 . d = {float(d[i] @ p3):.3g}"
        )
    return x[:, :2] / x[:, 2:]


def to_pixels(x):
    """Pixels ``(x1 / x3, x2 / x3)`` of homogeneous image points.

    Parameters
    ----------
    x : array_like, shape (N, 3) or (3,)
        Homogeneous image points, nonzero.

    Returns
    -------
    ndarray, shape (N, 2)

    Raises
    ------
    ValueError
        If a point is at infinity, ``|x3| <= INFINITY_RTOL |x|`` (it has no
        pixel: it is a direction in the image).
    """
    x = _unit_rows(_homogeneous_vectors(x, "x", 3))
    at_infinity = np.abs(x[:, 2]) <= INFINITY_RTOL
    if np.any(at_infinity):
        i = int(np.argmax(at_infinity))
        raise ValueError(
            f"x must not be a point at infinity (last coordinate 0: a direction, with no pixel), "
            f"got x = {x[i].tolist()} (unit length) at index {i}"
        )
    return x[:, :2] / x[:, 2:]


def _cross_checked(a, b, names, what):
    """``a x b`` for unit rows a, b; refuse (near-)parallel pairs, for which it is undefined."""
    a = _unit_rows(_homogeneous_vectors(a, names[0], 3))
    b = _unit_rows(_homogeneous_vectors(b, names[1], 3))
    if len(a) != len(b) and 1 not in (len(a), len(b)):
        raise ValueError(f"{names[0]} and {names[1]} must hold as many vectors (or one), got {len(a)} and {len(b)}")
    out = np.cross(a, b)
    size = np.linalg.norm(out, axis=1)
    same = size <= INFINITY_RTOL
    if np.any(same):
        i = int(np.argmax(same))
        raise ValueError(
            f"{names[0]} and {names[1]} must be distinct {what} (their cross product is zero, so the result is "
            f"undefined), got {a[min(i, len(a) - 1)].tolist()} and {b[min(i, len(b) - 1)].tolist()} (unit length) "
            f"at index {i}"
        )
    return out / size[:, None]


def join(x1, x2):
    """The line through two image points: ``l = x1 x x2``.

    ``l . x1 = l . x2 = 0`` because a cross product is perpendicular to both
    factors, so both points lie on l.

    Parameters
    ----------
    x1, x2 : array_like, shape (N, 3) or (3,)
        Homogeneous image points (a pixel (c, r) is ``(c, r, 1)``); either
        may be a single point, used with every point of the other.

    Returns
    -------
    l : ndarray, shape (N, 3)
        Unit homogeneous lines; the points ``x`` with ``l . x = 0``.

    Raises
    ------
    ValueError
        If two points coincide (``|x1 x x2| <= INFINITY_RTOL``, unit vectors):
        the line through them is undefined.
    """
    return _cross_checked(x1, x2, ("x1", "x2"), "points")


def meet(l1, l2):
    """The intersection of two image lines: ``x = l1 x l2``.

    Parallel lines meet too, at a point at infinity (last coordinate 0),
    which :func:`to_pixels` refuses.

    Parameters
    ----------
    l1, l2 : array_like, shape (N, 3) or (3,)
        Homogeneous lines; either may be a single line.

    Returns
    -------
    x : ndarray, shape (N, 3)
        Unit homogeneous points.

    Raises
    ------
    ValueError
        If two lines coincide: they meet everywhere, not in one point.
    """
    return _cross_checked(l1, l2, ("l1", "l2"), "lines")


def is_on_line(x, l, rtol=1e-9):
    """Whether the points x lie on the lines l: ``l . x = 0``.

    Parameters
    ----------
    x : array_like, shape (N, 3) or (3,)
        Homogeneous points.
    l : array_like, shape (N, 3) or (3,)
        Homogeneous lines; either argument may be a single vector.
    rtol : float
        Tolerance on ``|l . x| / (|l| |x|)``, the cosine of the angle
        between the two 3-vectors.

    Returns
    -------
    ndarray of bool, shape (N,)
    """
    rtol = as_scalar(rtol, "rtol")
    if rtol < 0:
        raise ValueError(f"rtol must be >= 0, got {rtol}")
    x = _unit_rows(_homogeneous_vectors(x, "x", 3))
    l = _unit_rows(_homogeneous_vectors(l, "l", 3))
    if len(x) != len(l) and 1 not in (len(x), len(l)):
        raise ValueError(f"x and l must hold as many vectors (or one), got {len(x)} and {len(l)}")
    return np.abs(np.sum(x * l, axis=1)) <= rtol


def _centre_at_infinity(P):
    """Whether the left 3x3 block of P is singular (the test of decompose_projection_matrix)."""
    A = P[:, :3]
    rows = np.abs(A).max(axis=1)
    An = A / np.where(rows > 0, rows, 1.0)[:, None]
    hadamard = float(np.prod(np.linalg.norm(An, axis=1)))
    return not (hadamard > 0 and abs(float(np.linalg.det(An))) / hadamard > RANK_RTOL)


def camera_center(P, homogeneous=False):
    """The centre of projection: the null vector C of P, ``P C = 0``.

    The centre is the one point with no image (every ray passes through it).
    For ``P = W [R T]`` it is ``(-R^T T, 1)``. An affine camera (eqs. 13, 15,
    17: left 3x3 block singular) has its centre at infinity, ``(D, 0)``: all
    its rays are parallel to D.

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix of rank 3.
    homogeneous : bool
        If True, return the unit 4-vector C (last coordinate >= 0; for a
        centre at infinity, the direction D with ``det([P[0, :3]; P[1, :3];
        D]) > 0``, which is r3 for a weak-perspective camera). If False, the
        centre in the object frame, which must be finite.

    Returns
    -------
    ndarray, shape (3,) or (4,)

    Raises
    ------
    ValueError
        For bad input or rank below 3; without `homogeneous`, if the centre is
        at infinity (an affine camera).
    """
    P = as_projection_matrix(P)
    _kernels.check_projection_rank(P)
    # The null vector: the right singular vector of the zero singular value (rank 3 leaves one).
    P = np.ldexp(P, -exponent(float(np.abs(P).max())))
    C = np.linalg.svd(P)[2][-1]
    if _centre_at_infinity(P):
        D = np.cross(P[0, :3], P[1, :3])
        C = np.append(C[:3], 0.0)
        if C[:3] @ D < 0:
            C = -C
        if homogeneous:
            return C + 0.0
        raise ValueError(
            "P must have an invertible left 3x3 block for a finite centre (this camera is affine: its centre is "
            f"at infinity, all rays parallel to D; pass homogeneous=True), got C = {C.tolist()}"
        )
    # Finite centre: solve the left block exactly rather than divide the rounded null vector.
    c = np.linalg.solve(P[:, :3], -P[:, 3])
    if homogeneous:
        return np.append(c, 1.0) / np.linalg.norm(np.append(c, 1.0))
    return c


def back_project(P, p):
    """The ray of each pixel: every object point that projects to it (the inverse of eq. 9 up to depth).

    ``X+ = P^+ x``, with ``P^+ = P^T (P P^T)^-1`` the pseudo-inverse and
    ``x = (c, r, 1)``, is one point of the ray (``P X+ = x``), and the
    centre C is another (``P C = 0``), so the ray is the line through them:
    ``X(mu) = X+ + mu C``. For a finite camera, with ``X+ = (a, b)`` and
    ``C = (c, 1)``, the ray starts at the centre and leaves it along
    ``a - b c``, towards the points in front (``lambda > 0``). For an affine
    camera (centre ``(D, 0)`` at infinity) the rays are parallel to D and
    pass through the points ``a / b``.

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix of rank 3.
    p : array_like, shape (N, 2) or (2,)
        Pixels ``(c, r)``.

    Returns
    -------
    origin : ndarray, shape (N, 3)
        A point of each ray: the centre (finite camera), or the point
        ``a / b`` of ``X+`` (affine camera).
    direction : ndarray, shape (N, 3)
        Unit directions; ``origin + mu direction`` projects to the pixel for
        every mu > 0 (every mu, for an affine camera).

    Raises
    ------
    ValueError
        For bad input or rank below 3; if the camera's centre is at infinity
        and a pixel's ray lies at infinity too (b = 0: no finite point
        projects to it, which happens when the left block is singular but
        the last row of P is not ``(0, 0, 0, p34)``).
    """
    P = as_projection_matrix(P)
    _kernels.check_projection_rank(P)
    p = as_points(p, "p", dim=2)
    x = np.column_stack([p, np.ones(len(p))])
    X_plus = x @ np.linalg.pinv(P).T  # rows: P^+ x, shape (N, 4)
    a, b = X_plus[:, :3], X_plus[:, 3]
    C = camera_center(P, homogeneous=True)
    if C[3] != 0:
        c = C[:3] / C[3]
        direction = a - b[:, None] * c
        origin = np.broadcast_to(c, a.shape).copy()
    else:
        size = np.linalg.norm(X_plus, axis=1)
        undefined = np.abs(b) <= INFINITY_RTOL * size
        if np.any(undefined):
            i = int(np.argmax(undefined))
            raise ValueError(
                f"p must be pixels with a finite ray: P's centre is at infinity and no finite point projects to "
                f"pixel {p[i].tolist()} (index {i}; P^+ x has last coordinate {b[i]:.3g})"
            )
        origin = a / b[:, None]
        direction = np.broadcast_to(C[:3], a.shape).copy()
    return origin, _unit_rows(direction)
