"""Chapter 7: conics -- the curves ``x^T C x = 0`` that perspective maps to one another.

The image of a circle is an ellipse (or another conic): this module builds the
matrix of an ellipse, samples points on it, fits a conic through five or more
points, and decides whether points lie on a conic. :func:`camtheory.invariants.conic_cross_ratio`
(Chasles' theorem) uses these to check its five points, and
:func:`camtheory.homographies.transform_conic` maps a conic through a homography.

Notes
-----
* A conic is a symmetric 3x3 matrix C with ``x^T C x = 0`` for the
  homogeneous points ``x = (x, y, 1)`` on it. It is defined up to scale, and
  every test here is independent of that scale.
* Points are arrays whose last axis holds the coordinates ``(x, y)``;
  leading axes are batch axes.
* Tolerances are relative (dimensionless); `rtol` defaults to
  :data:`DEFAULT_RTOL`.
"""

import numpy as np

from camtheory._numeric import unit_size
from camtheory._validate import (
    as_array,
    as_conic,
    as_float_array,
    as_point_arrays,
    as_points,
    as_scalar,
    check_finite,
    check_result,
)
from camtheory.projective import hartley_normalization, homogeneous

__all__ = [
    "DEFAULT_RTOL",
    "ROUNDING_SLACK",
    "conic_from_ellipse",
    "ellipse_points",
    "fit_conic",
    "is_on_conic",
    "conic_residual",
    "conic_length_scale",
]

#: Default relative tolerance for coincidence, collinearity and conic membership
#: (here and in :mod:`camtheory.invariants`).
DEFAULT_RTOL = 1e-8

#: Smallest square of a ratio of coordinate scales that fit_conic accepts (far above the
#: float64 underflow limit of about 2**-1074, so products with it keep their digits).
_SMALLEST_SQUARE = 2.0**-960


# ----------------------------------------------------------------- building conics


def conic_from_ellipse(center, axes, angle):
    """Conic matrix of an ellipse.

    Parameters
    ----------
    center : array_like, shape (2,)
        Centre (x0, y0).
    axes : array_like, shape (2,)
        Semi-axes (a, b), positive; a lies along the direction `angle`.
    angle : float
        Angle of the a-axis from the x-axis, radians (counter-clockwise).

    Returns
    -------
    C : ndarray, shape (3, 3)
        Symmetric, scaled so that ``x^T C x = (p/a)^2 + (q/b)^2 - 1`` where
        (p, q) are the coordinates along the ellipse's axes: negative inside,
        zero on, positive outside the ellipse.

    Raises
    ------
    ValueError
        If a shape is wrong, a value is not finite, or a semi-axis is not
        positive.
    """
    c = as_array(center, "center", (2,), allow_batch=False)
    ab = as_array(axes, "axes", (2,), allow_batch=False)
    if np.any(ab <= 0):
        raise ValueError(f"axes must be positive semi-axes (a, b), got {ab.tolist()}")
    angle = as_scalar(angle, "angle")
    with np.errstate(over="ignore", under="ignore"):
        inv2 = (1.0 / ab) ** 2
    if not (np.all(np.isfinite(inv2)) and inv2.min() >= np.finfo(float).tiny):
        # With the constant term fixed at -1, 1 / a^2 must be a normal float64: a = 1e200 used to
        # give an all-but-zero Q, a pair of lines instead of an ellipse.
        raise ValueError(
            f"axes must be between about 1e-154 and 1e154 so that 1/a^2 and 1/b^2 fit in float64, got {ab.tolist()}"
        )
    Rt = _rotation2(angle)
    Q = Rt @ np.diag(inv2) @ Rt.T
    Qc = Q @ c
    C = np.empty((3, 3))
    C[:2, :2] = Q
    C[:2, 2] = C[2, :2] = -Qc
    C[2, 2] = c @ Qc - 1.0
    return check_result(C, "center", "the conic matrix")


def _rotation2(angle):
    ca, sa = np.cos(angle), np.sin(angle)
    return np.array([[ca, -sa], [sa, ca]])


def ellipse_points(center, axes, angle, t):
    """Points ``center + R(angle) (a cos t, b sin t)`` on an ellipse.

    Parameters
    ----------
    center, axes, angle
        As in :func:`conic_from_ellipse`.
    t : float or array_like, any shape
        Parameter values, radians (the eccentric anomaly, not the polar angle).

    Returns
    -------
    ndarray, shape ``t.shape + (2,)``
    """
    c = as_array(center, "center", (2,), allow_batch=False)
    ab = as_array(axes, "axes", (2,), allow_batch=False)
    if np.any(ab <= 0):
        raise ValueError(f"axes must be positive semi-axes (a, b), got {ab.tolist()}")
    angle = as_scalar(angle, "angle")
    t = check_finite(as_float_array(t, "t"), "t")
    local = np.stack([ab[0] * np.cos(t), ab[1] * np.sin(t)], axis=-1)
    return c + local @ _rotation2(angle).T


def fit_conic(points, rtol=DEFAULT_RTOL):
    """Least-squares conic through five or more 2-D points.

    Minimises the algebraic error ``sum (x_i^T C x_i)^2`` over conics with
    ``|C| = 1``, by SVD, in Hartley-normalised coordinates (centroid at the
    origin, mean distance sqrt(2)) for good conditioning. Five points in
    general position give the exact conic through them.

    Parameters
    ----------
    points : array_like, shape (N, 2), N >= 5
    rtol : float
        Relative tolerance for deciding that the points do not determine a
        unique conic, or that the conic is degenerate.

    Returns
    -------
    C : ndarray, shape (3, 3)
        Symmetric, unit Frobenius norm, sign chosen so that
        ``C[0, 0] + C[1, 1] >= 0`` (for an ellipse this makes x^T C x
        negative inside).

    Raises
    ------
    ValueError
        For fewer than 5 points, non-finite values, point sets that do not
        determine a unique conic (repeated points, four or more collinear
        points), or points on a degenerate conic (a pair of lines, e.g. three
        collinear points and two more).
    """
    pts = as_points(points, "points", dim=2, allow_empty=False)
    rtol = as_scalar(rtol, "rtol", positive=True)
    n = len(pts)
    if n < 5:
        raise ValueError(f"points must hold at least 5 points (a conic has 5 degrees of freedom), got {n}")
    if np.all(pts == pts[0]):
        raise ValueError(f"points must not all coincide, got {n} copies of {pts[0].tolist()}")
    T = hartley_normalization(pts)
    x, y = (homogeneous(pts) @ T.T)[:, :2].T
    design = np.stack([x * x, x * y, y * y, x, y, np.ones_like(x)], axis=1)
    _, s, vh = np.linalg.svd(design)
    # The solution is the last right singular vector; it is unique only if
    # the design matrix has rank 5.
    if s[4] <= rtol * s[0]:
        raise ValueError(
            "points must determine a unique conic, got a design matrix of rank < 5 (to relative "
            f"tolerance {rtol:g}): repeated points, or four or more collinear points"
        )
    a, b, c, d, e, f = vh[-1]
    Cn = np.array([[a, b / 2, d / 2], [b / 2, c, e / 2], [d / 2, e / 2, f]])
    sc = np.linalg.svd(Cn, compute_uv=False)
    if sc[-1] <= rtol * sc[0]:
        raise ValueError(
            "points must not lie on a degenerate conic (a pair of lines, e.g. three collinear points "
            f"and two more), got a conic whose smallest singular value is below {rtol:g} of the largest"
        )
    # x_n = T x, so x_n^T Cn x_n = x^T (T^T Cn T) x. The entries of T (s, s m and 1) may differ by
    # hundreds of orders of magnitude: use T at unit size, and refuse a conic whose coefficients
    # float64 cannot hold together (the squared smallest entry of T would underflow).
    Tu = unit_size(T, axis=None)
    if min(Tu[0, 0], Tu[2, 2]) ** 2 < _SMALLEST_SQUARE:
        s_ = T[0, 0]
        raise ValueError(
            "points must have a size and an offset from the origin whose conic coefficients fit in "
            f"float64 together, got a mean distance {np.sqrt(2) / s_:.3g} from a centroid at "
            f"{(-T[:2, 2] / s_).tolist()}"
        )
    C = Tu.T @ Cn @ Tu
    C /= np.linalg.norm(C)
    if C[0, 0] + C[1, 1] < 0:
        C = -C
    return C


# ----------------------------------------------------------------- points on a conic


def conic_length_scale(C, *, check=True):
    """Intrinsic length scale of a conic, used as the unit of :func:`is_on_conic`.

    ``L = sqrt(|det C| / (|tr Q|^3 + |det Q|^(3/2)))`` with Q the upper-left
    2x2 block. L does not depend on the scale of C, is unchanged by
    rotations and translations, and scales with the coordinates. It is the
    radius of curvature at the vertex for a parabola, ``r / 3`` for a circle
    of radius r, about the smallest radius of curvature ``b^2 / a`` for a
    long ellipse, and 0 for a degenerate conic (a line pair).

    Parameters
    ----------
    C : array_like, shape (3, 3)
        Symmetric conic matrix.
    check : bool
        Validate C (the default). False is for a caller that has validated
        it (:func:`is_on_conic`); it is then used as given.

    Returns
    -------
    float
    """
    if check:
        C = as_conic(C, "C")
    C = unit_size(C, axis=None)  # C * 1e-200 used to give L = 0, C * 1e200 an overflow
    Q = C[:2, :2]
    denom = abs(np.trace(Q)) ** 3 + abs(np.linalg.det(Q)) ** 1.5
    if denom == 0:
        # Q == 0: the "conic" is a line (plus the line at infinity).
        return 0.0
    return float(np.sqrt(abs(np.linalg.det(C)) / denom))


def _conic_terms(C, points):
    """x^T C x, |grad|, a rounding bound of x^T C x and the scale k, for validated C and points (..., 2).

    The homogeneous point ``x = k (x, y, 1)`` is taken at unit size (k a power of
    two, at most 1): far points used to overflow F and its gradient to inf, and
    inf <= inf declared a point at 1e200 to lie on a unit ellipse. All three
    results refer to that scaled x: F and the rounding bound carry a factor k^2,
    the gradient a factor k, so distances are ``|F| / (k grad)``.
    """
    x = unit_size(homogeneous(points), axis=-1)
    k = x[..., 2]
    Cx = x @ C  # C is symmetric
    F = np.einsum("...i,...i->...", x, Cx)
    grad = 2.0 * np.hypot(Cx[..., 0], Cx[..., 1])
    # |x|^T |C| |x| bounds the terms that cancel in F; eps times it is the size of its rounding error.
    rounding = np.finfo(float).eps * np.einsum("...i,ij,...j->...", np.abs(x), np.abs(C), np.abs(x))
    return F, grad, rounding, k


def _distance(num, grad):
    with np.errstate(divide="ignore", invalid="ignore"):
        d = np.abs(num) / grad
    return np.where(num == 0, 0.0, d)


def conic_residual(C, points):
    """First-order (Sampson) distance of 2-D points from the conic C.

    ``|x^T C x| / |grad(x^T C x)|`` with ``x = (x, y, 1)``: the geometric
    distance to first order, in the units of the coordinates.

    Parameters
    ----------
    C : array_like, shape (3, 3)
        Symmetric conic matrix.
    points : array_like, shape (..., 2)

    Returns
    -------
    ndarray, shape (...)
        0 on the conic; infinite where the gradient vanishes off the conic
        (e.g. the centre of an ellipse).
    """
    C = unit_size(as_conic(C, "C"), axis=None)
    (pts,) = as_point_arrays((points,), ("points",), dims=(2,))
    F, grad, _, k = _conic_terms(C, pts)
    return _distance(F, k * grad)


#: Multiple of the rounding error of x^T C x that :func:`is_on_conic` always tolerates.
#: Multiple of the rounding error of x^T C x that :func:`is_on_conic` always tolerates.
ROUNDING_SLACK = 32.0


def is_on_conic(C, points, rtol=DEFAULT_RTOL, atol=0.0):
    """Whether 2-D points lie on the conic C.

    A point is on the conic when its :func:`conic_residual` is at most
    ``atol + rtol * L + e``, with L the :func:`conic_length_scale` and e
    the distance that rounding alone can produce when evaluating
    ``x^T C x`` (:data:`ROUNDING_SLACK` times ``eps |x|^T |C| |x|``,
    converted to a distance). The rounding term matters for thin conics far
    from the origin, whose L is small while ``x^T C x`` cancels large terms.
    For a degenerate conic L is 0, so only `atol` (in coordinate units) and
    rounding apply.

    Parameters
    ----------
    C : array_like, shape (3, 3)
        Symmetric conic matrix (any scale).
    points : array_like, shape (..., 2)
    rtol, atol : float
        Relative (to L) and absolute tolerances on the distance, >= 0.

    Returns
    -------
    ndarray of bool, shape (...)
    """
    rtol = as_scalar(rtol, "rtol")
    atol = as_scalar(atol, "atol")
    if rtol < 0 or atol < 0:
        raise ValueError(f"rtol and atol must be >= 0, got rtol={rtol}, atol={atol}")
    C = unit_size(as_conic(C, "C"), axis=None)
    (pts,) = as_point_arrays((points,), ("points",), dims=(2,))
    F, grad, rounding, k = _conic_terms(C, pts)
    # residual <= tol + slack, multiplied through by |grad| so that a zero gradient
    # (the centre of an ellipse) does not turn the rounding allowance infinite.
    # With x scaled by k, the distance tolerance enters as tol * k (see _conic_terms).
    return np.abs(F) <= (atol + rtol * conic_length_scale(C, check=False)) * k * grad + ROUNDING_SLACK * rounding
