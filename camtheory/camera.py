"""Chapter 3: homogeneous coordinates and the projection matrix P = W M (eqs. 5-10).

In homogeneous coordinates the whole chain of chapter 2 is one matrix::

    lambda (c, r, 1) = W (xc, yc, zc) = W [R T] (x, y, z, 1) = P (x, y, z, 1)

with the intrinsic matrix ``W`` (eq. 7), the exterior matrix ``M = [R T]``
(eq. 8) and ``lambda = zc`` (eq. 9). :func:`project_homogeneous` is eq. 9.
:class:`Camera` holds the interior parameters ``f, sx, sy, c0, r0`` and the
pose ``R, T``, and projects with the full perspective model or any of the
linear approximations of chapters 4 and 5: :data:`MODELS` names them, and
each model's matrix comes from the formula of its chapter
(:mod:`camtheory.approximations`, :mod:`camtheory.affine`). The projective
geometry of P (points at infinity, vanishing points, lines, the centre and
the rays) is :mod:`camtheory.projective`.
"""

import math
from typing import Callable, NamedTuple

import numpy as np

from camtheory._depth import BehindCameraWarning, report_in_front, screen_linear_depths
from camtheory._numeric import blocks, centroid, exponent, in_range, relative_determinant
from camtheory._validate import (
    RANK_RTOL,
    as_array,
    as_camera_matrix,
    as_flag,
    as_interior,
    as_points,
    as_pose,
    as_projection_matrix,
    as_scalar,
    check_finite,
    check_result,
    positive_depth,
)
from camtheory.affine import AffineCamera, affine_matrix
from camtheory.approximations import (
    orthographic_matrix,
    paraperspective_matrix,
    scaled_orthographic_matrix,
    weak_perspective_matrix,
)
from camtheory.frames import object_to_camera

# The projective geometry of P had its home here before camtheory.projective; its names still import.
from camtheory.projective import (  # noqa: F401
    INFINITY_RTOL,
    back_project,
    camera_center,
    is_on_line,
    join,
    meet,
    point_at_infinity,
    to_pixels,
    vanishing_point,
)

__all__ = [
    "MODELS",
    "MODEL_TABLE",
    "Model",
    "intrinsic_matrix",
    "exterior_matrix",
    "project_homogeneous",
    "ProjectionDecomposition",
    "decompose_projection_matrix",
    "Camera",
    "BehindCameraWarning",
]


def intrinsic_matrix(f, sx, sy, c0, r0, *, check=True):
    """The intrinsic matrix W (eq. 7).

    Parameters
    ----------
    f : float
        Image distance.
    sx, sy : float
        Scale factors, pixels per unit length.
    c0, r0 : float
        Principal point, in pixels.
    check : bool
        Validate the arguments (the default). False is for a caller that has
        validated them; they are then used as given.

    Returns
    -------
    W : ndarray, shape (3, 3)

    Raises
    ------
    ValueError
        If f, sx or sy is zero (then ``det W = f^2 sx sy = 0``), naming which,
        or if ``f sx`` or ``f sy`` overflows or underflows to 0 in float64.
    """
    if check:
        f, sx, sy, c0, r0 = as_interior(f, sx, sy, c0, r0)
    return np.array([[f * sx, 0.0, c0],
                     [0.0, f * sy, r0],
                     [0.0, 0.0, 1.0]])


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
    R, T = as_pose(R, T)
    return np.column_stack([R, T])


def project_homogeneous(P, X, return_mask=False, *, depth=None, check=True):
    """Project points with a 3x4 matrix: eq. 9, ``lambda (c, r, 1) = P (x, y, z, 1)``.

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix of rank 3. For ``P = W M``, ``lambda`` is the depth
        zc; for any other P it is a multiple of it, and "in front" means
        ``lambda > 0`` (so ``-P`` puts every point behind).
    X : array_like, shape (N, 3) or (3,)
        Points in the object frame.
    return_mask : bool
        If True, return ``(p, in_front)`` and do not warn.
    depth : array_like, shape (4,), optional
        The row ``d`` of the depth ``zc = d (x, y, z, 1)`` that says which
        points are in front, when that is not lambda: a linear model of
        chapters 4 and 5 has the same ``lambda = p34`` for every point, and
        :meth:`Camera.project` passes its camera's ``(r3, tz)`` here. A point
        with ``zc = 0`` is then projected, and counts as not in front.
    check : bool
        Validate the arguments (the default). False is for a caller that has
        validated them (:meth:`Camera.project`, whose matrices have rank 3 by
        construction): P and `depth` are then float arrays, X a float array
        of shape (N, 3), used as given.

    Returns
    -------
    p : ndarray, shape (N, 2)
        Pixel coordinates ``(c, r)``.
    in_front : ndarray of bool, shape (N,)
        ``lambda > 0`` (or ``zc > 0``, with `depth`); only when `return_mask`
        is True.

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
        If some point is not in front and `return_mask` is False.
    """
    if check:
        P = as_camera_matrix(P)
        X = as_points(X, finite=False)  # NaN or infinity in X shows in its bound below
        return_mask = as_flag(return_mask, "return_mask")
        if depth is not None:
            depth = as_array(depth, "depth", (4,), allow_batch=False)
    # The depth row, if any, goes under P, into the same product.
    rows = P if depth is None else np.vstack([P, depth])
    rows, X, xmax = in_range(rows, X)  # powers of two: the same pixels, no overflow
    if not math.isfinite(xmax):
        check_finite(X, "X")
    p, zc = np.empty((len(X), 2)), np.empty(len(X))
    with np.errstate(all="ignore"):  # lambda = 0, an overflow: reported below
        for b in blocks(len(X)):  # a block of points at a time, read once from memory
            H = rows[:, :3] @ X[b].T
            H += rows[:, 3:]  # column i: lambda_i (c_i, r_i, 1) = P (X_i, 1)
            np.multiply(H[:2], 1 / H[2], out=p[b].T)  # (c, r): divided by lambda
            zc[b] = H[-1]  # the depth: lambda itself, or the row `depth`
    # lambda = 0: no image; with one lambda for all (`depth`), every point has one.
    one_lambda = depth is not None
    in_front = screen_linear_depths(zc, X, rows[-1], xmax, return_mask, one_lambda)
    p = check_result(p, "X", "the projection")
    in_front = report_in_front(in_front, return_mask)
    return (p, in_front) if return_mask else p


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


def _rq(B):
    """RQ decomposition ``B = K Q`` (K upper triangular, Q orthogonal) via QR of the flipped matrix.

    With J the exchange matrix, ``(J B)^T = Q0 R0`` gives
    ``B = (J R0^T J)(J Q0^T)``, and J R0^T J is upper triangular.
    """
    Q0, R0 = np.linalg.qr(B[::-1].T)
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
    WR = P[:, :3]  # P = scale [WR WT]
    relative = relative_determinant(WR)
    if not relative > RANK_RTOL:
        raise ValueError(
            f"P must have an invertible left 3x3 block (rank 3), got |det| = {relative:.3g} "
            "of the product of its row norms"
        )
    sign = 1.0 if np.linalg.det(WR) > 0 else -1.0
    K, Q = _rq(sign * WR)
    # Flip paired signs so that K has a positive diagonal; K D D Q = K Q.
    D = np.sign(np.diag(K))
    K = K * D
    Q = D[:, None] * Q
    # det(sign WR) > 0 and det K > 0, hence det Q = +1: Q is a rotation.
    scale = sign * K[2, 2]
    W = K / K[2, 2]
    # The structural entries are exact by construction, not up to rounding.
    W[1, 0] = W[2, 0] = W[2, 1] = 0.0
    W[2, 2] = 1.0
    T = check_result(np.linalg.solve(W, P[:, 3] / scale), "P", "the translation T")
    return ProjectionDecomposition(W, Q, T)


class Model(NamedTuple):
    """One projection model of :class:`Camera`: an entry of :data:`MODEL_TABLE`.

    Attributes
    ----------
    matrix : callable
        ``matrix(camera, reference)``: the model's 3x4 matrix, from the
        formula of its chapter (``reference`` is None for a model without),
        called with ``check=False``: the camera's W, R and T were checked when
        it was made and the reference once per call by the camera.
    references : tuple of str
        The reference arguments the model takes, from the one its matrix uses
        to the one every other follows from: ``s = f / zbar``,
        ``zbar = r3 Xbar + tz``; by default Xbar is the centroid of X.
    linear : bool
        The matrix has last row ``(0, 0, 0, p34)``: one lambda for every point.
    relative : bool
        The matrix acts on ``(X - Xbar, 1)`` (eq. 17), not on ``(X, 1)``.
    """

    matrix: Callable
    references: tuple = ()
    linear: bool = True
    relative: bool = False


#: The models of :meth:`Camera.project`, by name. Adding one is an entry here and its chapter's function.
MODEL_TABLE = {
    "perspective": Model(lambda cam, _: cam.P.copy(), linear=False),
    "weak_perspective": Model(
        lambda cam, zbar: weak_perspective_matrix(cam.W, cam.R, cam.T, zbar, check=False), ("zbar", "Xbar")
    ),
    "orthographic": Model(
        lambda cam, _: orthographic_matrix(cam.sx, cam.sy, cam.c0, cam.r0, cam.R, cam.T, check=False)
    ),
    "scaled_orthographic": Model(
        lambda cam, s: scaled_orthographic_matrix(cam.sx, cam.sy, cam.c0, cam.r0, cam.R, cam.T, s, check=False),
        ("s", "zbar", "Xbar"),
    ),
    "paraperspective": Model(
        lambda cam, Xbar: paraperspective_matrix(cam.W, cam.R, cam.T, Xbar, check=False), ("Xbar",)
    ),
    "affine": Model(lambda cam, Xbar: affine_matrix(cam.W, cam.R, cam.T, Xbar, check=False), ("Xbar",), relative=True),
}

#: Projection models understood by :meth:`Camera.project`.
MODELS = tuple(MODEL_TABLE)


#: How a reference given by the caller is checked.
_CHECK_GIVEN = {
    "Xbar": lambda Xbar: as_array(Xbar, "Xbar", (3,), allow_batch=False),
    "zbar": lambda zbar: positive_depth(as_scalar(zbar, "zbar"), "zbar"),
    "s": lambda s: as_scalar(s, "s", nonzero=True),
}


def _depth_of(camera, Xbar):
    """The reference depth ``zbar = r3 Xbar + tz`` of a reference point, which must lie in front."""
    return positive_depth(float(camera.R[2] @ Xbar + camera.T[2]), "Xbar", "zbar = r3 Xbar + tz")


def _scale_of(camera, zbar):
    """The scale ``s = f / zbar`` of scaled orthography that makes it weak perspective."""
    return camera.f / zbar


#: How a reference follows from the next one: zbar from Xbar, s from zbar.
_FOLLOWS = {"zbar": _depth_of, "s": _scale_of}


def _model(model, zbar=None, s=None, Xbar=None):
    """The table entry of `model`; refuses unknown models, references it does not take, and more than one."""
    entry = MODEL_TABLE.get(model) if isinstance(model, str) else None
    if entry is None:
        raise ValueError(f"model must be one of {', '.join(MODELS)}; got {model!r}")
    given = {k: v for k, v in (("zbar", zbar), ("s", s), ("Xbar", Xbar)) if v is not None}
    unused = [k for k in given if k not in entry.references]
    if unused:
        accepts = ", ".join(entry.references) if entry.references else "no reference"
        got = ", ".join(f"{k}={np.asarray(given[k]).tolist()!r}"[:40] for k in unused)
        raise ValueError(
            f"{', '.join(unused)} must not be given for model {model!r}, which does not use "
            f"{', '.join(unused)} (it accepts {accepts}); got {got}"
        )
    if len(given) > 1:
        raise ValueError(f"{' and '.join(given)}: at most one reference must be given for model {model!r}, "
                         f"got {len(given)}")
    return entry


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
        self._f, self._sx, self._sy, self._c0, self._r0 = as_interior(f, sx, sy, c0, r0)
        self._W = _readonly(intrinsic_matrix(self._f, self._sx, self._sy, self._c0, self._r0, check=False))
        self._M = _readonly(exterior_matrix(R, T))
        with np.errstate(over="ignore", invalid="ignore"):  # an overflow is reported by check_result
            self._P = _readonly(check_result(self._W @ self._M, "T", "P = W M"))
        self._R, self._T = self._M[:, :3], self._M[:, 3]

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
        return object_to_camera(as_points(X, "X"), self._R, self._T, check=False)  # R, T: checked when made

    def depth(self, X):
        """Depths ``zc = r3 X + tz`` of object points (eq. 11), shape (N,)."""
        X = as_points(X, "X")
        return check_result(X @ self._R[2] + self._T[2], "X", "the depth r3 X + tz")

    # -- models -------------------------------------------------------------
    def _reference(self, model, X, zbar, s, Xbar, points=False):
        """The points X and the reference of the model's matrix, each checked here, once.

        The reference is the one given, or the one that follows from it or from
        X: along ``Xbar -> zbar -> s`` each follows from the next
        (:data:`_FOLLOWS`), and Xbar is by default the centroid of X.
        Returns ``(X, reference)``: X None when not given (refused if `points`,
        the caller projects them), the reference None for a model without one.
        """
        if X is not None or points:
            X = as_points(X, "X", finite=False)  # NaN or infinity shows in the centroid or in eq. 9's bounds
        names = MODEL_TABLE[model].references
        if not names:
            return X, None
        given = {"zbar": zbar, "s": s, "Xbar": Xbar}
        k = next((i for i, name in enumerate(names) if given[name] is not None), None)
        if k is not None:
            value = _CHECK_GIVEN[names[k]](given[names[k]])
        elif X is None:
            raise ValueError(f"X or a reference must be given for model {model!r}, which needs a reference "
                             f"({', '.join(names)} or the points X); got neither")
        else:
            k, value = len(names) - 1, centroid(X)
            if not np.isfinite(value).all():
                check_finite(X, "X")
        for name in reversed(names[:k]):
            value = _FOLLOWS[name](self, value)
        return X, value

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
        entry = _model(model, zbar, s, Xbar)
        _, reference = self._reference(model, X, zbar, s, Xbar)
        return entry.matrix(self, reference)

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
        """
        entry = _model(model, zbar, s, Xbar)
        X, reference = self._reference(model, X, zbar, s, Xbar, points=True)
        P = self._object_matrix(entry, reference)
        return_mask = as_flag(return_mask, "return_mask")
        # X is checked and P has rank 3 by construction: eq. 9 need not check them again.
        return project_homogeneous(P, X, return_mask, depth=self._M[2] if entry.linear else None, check=False)

    def _object_matrix(self, entry, reference):
        """The model's matrix acting on object points ``(X, 1)``: eq. 17's ``(X - Xbar, 1)`` folded in."""
        P = entry.matrix(self, reference)
        if entry.relative:
            P[:, 3] -= P[:, :3] @ reference
        return P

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
        entry = _model(model, zbar, s, Xbar)
        if not entry.linear:
            linear = ", ".join(name for name, m in MODEL_TABLE.items() if m.linear)
            raise ValueError(f"model must be one of {linear} (the affine cameras), got {model!r}")
        _, reference = self._reference(model, X, zbar, s, Xbar)
        return AffineCamera.from_P(self._object_matrix(entry, reference))

    def __repr__(self):
        return (
            f"Camera(f={self._f!r}, sx={self._sx!r}, sy={self._sy!r}, c0={self._c0!r}, r0={self._r0!r}, "
            f"R={self._R.tolist()!r}, T={self._T.tolist()!r})"
        )
