"""Chapter 3: the projective geometry of a camera matrix P.

In homogeneous coordinates a point at infinity is as ordinary as any other:
the direction d is the point ``(d, 0)``, and ``P (d, 0)`` is its image, the
vanishing point of every line along d. Image points and lines are 3-vectors
``x = (x1, x2, x3)`` and ``l = (l1, l2, l3)``; x lies on l when ``l . x = 0``;
the line through two points and the meet of two lines are cross products. The
centre of P is its null vector, and the ray of a pixel joins the centre to
one point that projects there. Each function is the formula of the chapter, in
its notation; :func:`camtheory.camera.project_homogeneous` is eq. 9 itself.

Two helpers of the later chapters live here too: ``homogeneous`` (append the
1 of homogeneous coordinates, for modules that have checked their points) and
:func:`hartley_normalization` (the conditioning of every fit of a projective
matrix to points, re-exported by :mod:`camtheory.images`).
"""

import numpy as np

from camtheory._numeric import exponent, norm, relative_determinant
from camtheory._validate import RANK_RTOL, as_camera_matrix, as_float_array, as_points, as_scalar, check_finite

__all__ = [
    "INFINITY_RTOL",
    "point_at_infinity",
    "vanishing_point",
    "to_pixels",
    "join",
    "meet",
    "is_on_line",
    "camera_center",
    "back_project",
    "hartley_normalization",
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
    P = as_camera_matrix(P)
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
    C = _center(as_camera_matrix(P))
    if homogeneous:
        return C / np.linalg.norm(C) if C[3] else C
    if not C[3]:
        raise ValueError(
            "P must have an invertible left 3x3 block for a finite centre (this camera is affine: its centre is "
            f"at infinity, all rays parallel to D; pass homogeneous=True), got C = {C.tolist()}"
        )
    return C[:3]


def _center(P):
    """The centre of a checked P: ``(c, 1)``, c the centre in the object frame, or ``(D, 0)`` at infinity (|D| = 1)."""
    P = np.ldexp(P, -exponent(float(np.abs(P).max())))
    if relative_determinant(P[:, :3]) > RANK_RTOL:
        # A finite centre: solve the left block exactly rather than divide the rounded null vector.
        return np.append(np.linalg.solve(P[:, :3], -P[:, 3]), 1.0)
    # At infinity: the null vector of P, the right singular vector of its zero singular value (rank 3
    # leaves one), with its rounded last coordinate set to 0 and oriented along P[0, :3] x P[1, :3].
    C = np.append(np.linalg.svd(P)[2][-1][:3], 0.0)
    return (-C if C[:3] @ np.cross(P[0, :3], P[1, :3]) < 0 else C) + 0.0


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
    P = as_camera_matrix(P)
    p = as_points(p, "p", dim=2)
    x = np.column_stack([p, np.ones(len(p))])
    X_plus = x @ np.linalg.pinv(P).T  # rows: P^+ x, shape (N, 4)
    a, b = X_plus[:, :3], X_plus[:, 3]
    C = _center(P)
    if C[3]:
        c = C[:3]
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


# ----------------------------------------------------------------------------
# Homogeneous coordinates and Hartley's normalisation (chapters 7 and 8)


def homogeneous(pts):
    """Checked points of shape (..., k) with a 1 appended: shape (..., k + 1)."""
    return np.concatenate([pts, np.ones(pts.shape[:-1] + (1,))], axis=-1)


def hartley_normalization(pts):
    """Hartley's normalising similarity for d-D points: centroid to 0, mean distance sqrt(d).

    Working in these coordinates makes every entry of the DLT system of order
    1, instead of mixing pixel coordinates of order 10^2 with their squares
    and with 1; the solution is then far less sensitive to noise.

    Parameters
    ----------
    pts : array_like, shape (N, d)
        Points, d = 2 or 3.

    Returns
    -------
    T : ndarray, shape (d + 1, d + 1)
        ``x_normalised = T (x, 1)``.

    Raises
    ------
    ValueError
        If the points all coincide.
    """
    arr = as_float_array(pts, "pts")
    if arr.ndim != 2 or arr.shape[1] not in (2, 3) or len(arr) == 0:
        raise ValueError(f"pts must have shape (N, 2) or (N, 3) with N >= 1, got shape {arr.shape}")
    check_finite(arr, "pts")
    d = arr.shape[1]
    m = arr.mean(axis=0)
    mean_dist = float(norm(arr - m).mean())  # hypot: no underflow for points 1e-200 apart
    if mean_dist == 0:
        raise ValueError(f"pts must not all coincide, got {len(arr)} copies of {m.tolist()}")
    s = np.sqrt(d) / mean_dist
    T = np.eye(d + 1) * s
    T[:d, d] = -s * m
    T[d, d] = 1.0
    return T
