"""Chapter 9: lens distortion, applied and inverted.

A real lens bends the rays a little, so the pinhole model of the earlier
chapters holds only after a correction. The correction acts on the
**normalised image coordinates** ``xn = (xc / zc, yc / zc)``, the image plane
at ``f = 1`` (eq. 3 with f = 1), before the intrinsic matrix W turns them into
pixels::

    Xc = R X + T  ->  xn = (xc / zc, yc / zc)  ->  xd = D(xn)  ->  (c, r, 1) = W (xd, 1)

Two models of D, both as OpenCV writes them:

* **Brown-Conrady** (:func:`distort`), coefficients ``(k1, k2, p1, p2, k3)``
  in OpenCV's order. With ``r^2 = xn^2 + yn^2``::

      xd = xn (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 xn yn + p2 (r^2 + 2 xn^2)
      yd = yn (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 yn^2) + 2 p2 xn yn

  The radial factor moves a point along its radius: ``k1 < 0`` pulls the
  edges in (barrel distortion), ``k1 > 0`` pushes them out (pincushion).
  p1, p2 (tangential, decentring) come from lens elements that are not
  quite centred on the optical axis.
* **The equidistant fisheye** (:func:`fisheye_distort`), OpenCV's
  ``cv2.fisheye`` with ``(k1, k2, k3, k4)``: the distance from the centre is
  proportional to the angle ``theta = atan(r)`` of the ray, not to its
  tangent ``r``, ``theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6
  + k4 theta^8)``, ``xd = (theta_d / r) xn``. With every k zero it is the pure
  equidistant lens, ``r_d = theta``.

**Inverting** (:func:`undistort`, :func:`fisheye_undistort`) has no closed
form: Newton's method solves ``D(xn) = xd`` for xn, starting at ``xn = xd``,
with the Jacobian of :func:`distortion_jacobian`. The returned xn satisfies
``|D(xn) - xd| <= INVERSE_TOL (1 + |xd|)`` in every coordinate (normalised
units; at ``f sx = 1000`` pixels, 1e-14 is 1e-11 pixel); it is checked, not
assumed.

**Where the inverse fails.** D is one-to-one only where its Jacobian
determinant is positive. Barrel distortion eventually folds the image back:
``r (1 + k1 r^2)`` with ``k1 < 0`` grows until ``r^2 = -1 / (3 k1)`` and
shrinks after it, so a distorted radius beyond the fold's image has no
preimage and one inside it has two (one beyond the fold, which no lens
images). Pincushion distortion never folds for ``r > 0``, but k2, k3 and the
tangential terms can. The inverse returns the preimage on the unfolded sheet
around the centre (Newton's path starts at ``xd / radial(xd)``, inside the
fold, and moves monotonically towards the root for a radial D); a point with no such
preimage, or where Newton's method does not reach the tolerance in
:data:`MAX_ITERATIONS` steps, raises ValueError, or is masked with
``return_mask=True``. :func:`fold_radius` gives the undistorted radius of the
first fold of the radial part; the preimage must lie inside it, with a
positive Jacobian determinant (beyond the fold the determinant can turn
positive again, on a sheet no lens images). For the fisheye the angle must
stay below its first fold and below pi / 2 (a ray parallel to the image
plane has no normalised coordinates).
"""

import numpy as np

from camtheory._depth import ZERO_DEPTH_RTOL, report_in_front, screen_depths
from camtheory._numeric import blocks
from camtheory._validate import as_array, as_flag, as_intrinsic, as_points, as_pose, as_positive_int

__all__ = [
    "EXAMPLE_W",
    "EXAMPLE_LENS",
    "INVERSE_TOL",
    "MAX_ITERATIONS",
    "distort",
    "distortion_jacobian",
    "coefficient_jacobian",
    "undistort",
    "undistort_fixed_point",
    "fold_radius",
    "fisheye_distort",
    "fisheye_undistort",
    "normalize_pixels",
    "to_pixels",
    "project_distorted",
    "undistort_pixels",
]

#: The camera of chapter 10's examples: a 560 x 420 sensor with its principal point near the centre.
EXAMPLE_W = np.array([[520.0, 0.0, 282.0], [0.0, 515.0, 207.5], [0.0, 0.0, 1.0]])
#: The lens of chapter 10's examples: strong barrel distortion with a little decentring, in OpenCV's order
#: (k1, k2, p1, p2, k3).
EXAMPLE_LENS = np.array([-0.25, 0.08, 0.0012, -0.0008, -0.01])
EXAMPLE_W.flags.writeable = EXAMPLE_LENS.flags.writeable = False

#: The inverse of D is accepted when ``|D(xn) - xd| <= INVERSE_TOL (1 + |xd|)`` in each coordinate.
INVERSE_TOL = 1e-14

#: Newton steps before a point counts as not invertible (from xn = xd, 3 to 6 are typical).
MAX_ITERATIONS = 50


# ----------------------------------------------------------------------------------------- checks


def _brown_coefficients(coefficients):
    return tuple(float(v) for v in as_array(coefficients, "coefficients", (5,), allow_batch=False))


def _fisheye_coefficients(coefficients):
    return tuple(float(v) for v in as_array(coefficients, "coefficients", (4,), allow_batch=False))


# ----------------------------------------------------------------------------------------- Brown-Conrady


def _radial(r2, k1, k2, k3):
    """The radial factor ``1 + k1 r^2 + k2 r^4 + k3 r^6`` of ``r^2``."""
    return 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3))


def _tangential(xx, yy, xy, p1, p2):
    """The tangential (decentring) shift ``(2 p1 x y + p2 (r^2 + 2 x^2), p1 (r^2 + 2 y^2) + 2 p2 x y)``."""
    r2 = xx + yy
    return 2.0 * p1 * xy + p2 * (r2 + 2.0 * xx), p1 * (r2 + 2.0 * yy) + 2.0 * p2 * xy


def _brown_conrady(x, y, k1, k2, p1, p2, k3, jacobian=False):
    """D(x, y) of the Brown-Conrady model, and with `jacobian` its entries ``a = dxd/dxn``, ``b``, ``d``.

    The Jacobian is symmetric (``dxd/dyn = dyd/dxn = b``): D is the gradient
    of a scalar function. ``d = dyd/dyn``.
    """
    xx, yy, xy = x * x, y * y, x * y
    r2 = xx + yy
    radial = _radial(r2, k1, k2, k3)
    tx, ty = _tangential(xx, yy, xy, p1, p2)
    xd, yd = x * radial + tx, y * radial + ty
    if not jacobian:
        return xd, yd
    slope = 2.0 * (k1 + r2 * (2.0 * k2 + 3.0 * k3 * r2))  # d radial / d (r^2), times 2
    a = radial + xx * slope + 2.0 * p1 * y + 6.0 * p2 * x
    b = xy * slope + 2.0 * p1 * x + 2.0 * p2 * y
    d = radial + yy * slope + 6.0 * p1 * y + 2.0 * p2 * x
    return xd, yd, a, b, d


def distort(xn, coefficients):
    """Brown-Conrady distortion of normalised image coordinates, as OpenCV applies it.

    Parameters
    ----------
    xn : array_like, shape (N, 2) or (2,)
        Normalised coordinates ``(xc / zc, yc / zc)`` (the image plane at
        f = 1), not pixels.
    coefficients : array_like, shape (5,)
        ``(k1, k2, p1, p2, k3)``, OpenCV's order.

    Returns
    -------
    xd : ndarray, shape (N, 2)
        ``xd = xn (1 + k1 r^2 + k2 r^4 + k3 r^6) + (2 p1 xn yn + p2 (r^2 + 2 xn^2),
        p1 (r^2 + 2 yn^2) + 2 p2 xn yn)``, ``r^2 = xn^2 + yn^2``.
    """
    xn = as_points(xn, "xn", dim=2)
    k = _brown_coefficients(coefficients)
    xd, yd = _brown_conrady(xn[:, 0], xn[:, 1], *k)
    return np.column_stack([xd, yd])


def distortion_jacobian(xn, coefficients):
    """The Jacobian ``d xd / d xn`` of Brown-Conrady distortion, one 2x2 matrix per point.

    Parameters
    ----------
    xn : array_like, shape (N, 2) or (2,)
        Normalised coordinates.
    coefficients : array_like, shape (5,)
        ``(k1, k2, p1, p2, k3)``.

    Returns
    -------
    J : ndarray, shape (N, 2, 2)
        ``J[i] = [[dxd/dxn, dxd/dyn], [dyd/dxn, dyd/dyn]]``; symmetric. Where
        ``det J <= 0`` the map folds and has no local inverse.
    """
    xn = as_points(xn, "xn", dim=2)
    k = _brown_coefficients(coefficients)
    _, _, a, b, d = _brown_conrady(xn[:, 0], xn[:, 1], *k, jacobian=True)
    return np.stack([np.stack([a, b], axis=-1), np.stack([b, d], axis=-1)], axis=-2)


def coefficient_jacobian(xn):
    """The derivatives of Brown-Conrady distortion with respect to its coefficients, ``d xd / d (k1, k2, p1, p2, k3)``.

    D is linear in the coefficients, so this is also the matrix with
    ``distort(xn, k) = xn + J k``::

        [[xn r^2, xn r^4, 2 xn yn,        r^2 + 2 xn^2, xn r^6],
         [yn r^2, yn r^4, r^2 + 2 yn^2,   2 xn yn,      yn r^6]]

    Parameters
    ----------
    xn : array_like, shape (N, 2) or (2,)
        Normalised coordinates.

    Returns
    -------
    ndarray, shape (N, 2, 5)
    """
    xn = as_points(xn, "xn", dim=2)
    x, y = xn[:, 0], xn[:, 1]
    r2 = x * x + y * y
    J = np.empty((len(xn), 2, 5))
    J[:, 0] = np.column_stack([x * r2, x * r2 * r2, 2.0 * x * y, r2 + 2.0 * x * x, x * r2 ** 3])
    J[:, 1] = np.column_stack([y * r2, y * r2 * r2, r2 + 2.0 * y * y, 2.0 * x * y, y * r2 ** 3])
    return J


def _blockwise(points, solve, lens, W=None):
    """Apply ``solve(u, v, lens) -> (x, y, ok)`` to checked points (N, 2), a cache-sized block at a time.

    With W the points are pixels: each block is normalised first and turned
    back into pixels after, while it is still in the processor's cache.
    Returns ``(out, valid)``, out of shape (N, 2) and NaN where not valid.
    """
    out = np.empty(points.shape)
    valid = np.empty(len(points), dtype=bool)
    for b in blocks(len(points)):
        u, v = points[b, 0], points[b, 1]
        if W is not None:
            u, v = _normalized(u, v, W)
        x, y, ok = solve(u, v, lens)
        if W is not None:
            x, y = _pixels(x, y, W)
        out[b, 0], out[b, 1], valid[b] = x, y, ok
    out[~valid] = np.nan
    return out, valid


#: After this many Newton steps, a block also stops when every point left is converged or stuck beyond a fold.
_CHECK_EACH_POINT_AFTER = 6


def _invert_brown(u, v, lens):
    """Newton's method for ``D(x, y) = (u, v)`` inside the fold, ``x^2 + y^2 < fold``: ``(x, y, ok)``.

    ``lens = (k, fold)``. Newton starts at ``(u, v) / radial(u^2 + v^2)``
    (one step closer than (u, v)), which lies inside the fold for every
    point that has a preimage there.
    """
    k, fold = lens
    radial = _radial(u * u + v * v, k[0], k[1], k[4])
    with np.errstate(divide="ignore", invalid="ignore"):
        x, y = np.where(radial > 0, u / radial, u), np.where(radial > 0, v / radial, v)
    size = np.maximum(np.abs(u), np.abs(v))
    tol = INVERSE_TOL * (1.0 + size)
    tol_all = INVERSE_TOL * (1.0 + float(size.min()))  # the smallest tolerance: enough for every point
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for i in range(MAX_ITERATIONS + 1):
            ex, ey, a, b, d = _brown_conrady(x, y, *k, jacobian=True)
            fx, fy = ex - u, ey - v
            det = a * d - b * b
            r2 = x * x + y * y
            if (max(float(np.abs(fx).max()), float(np.abs(fy).max())) <= tol_all and float(det.min()) > 0
                    and float(r2.max()) < fold):
                return x, y, np.ones(len(u), dtype=bool)
            unfolded = (det > 0) & (r2 < fold)
            if i >= _CHECK_EACH_POINT_AFTER:
                ok = (np.maximum(np.abs(fx), np.abs(fy)) <= tol) & unfolded
                if i == MAX_ITERATIONS or (ok | ~unfolded).all():
                    return x, y, ok
            if not unfolded.all():
                # Beyond a fold (det <= 0) an iterate stays where it is, and fails.
                det = np.where(unfolded, det, np.inf)
            x -= (d * fx - b * fy) / det
            y -= (a * fy - b * fx) / det
    raise AssertionError("unreachable: the last iteration returns")


def _report(valid, return_mask, name, what):
    """Raise for points with no inverse unless the caller asked for the mask."""
    if return_mask or valid.all():
        return
    n = int(valid.size - np.count_nonzero(valid))
    i = int(np.argmin(valid))
    raise ValueError(
        f"{name} must lie where the {what} is invertible (the image of the region inside its first fold, "
        f"where its Jacobian determinant is positive), got {n} of {valid.size} point(s) with no preimage "
        f"there, the first at index {i}; pass return_mask=True to mask them instead"
    )


def undistort(xd, coefficients, return_mask=False):
    """Invert Brown-Conrady distortion: the normalised xn with ``distort(xn) = xd``, by Newton's method.

    Parameters
    ----------
    xd : array_like, shape (N, 2) or (2,)
        Distorted normalised coordinates (``W^-1 (c, r, 1)`` of a pixel).
    coefficients : array_like, shape (5,)
        ``(k1, k2, p1, p2, k3)``.
    return_mask : bool
        If True, return ``(xn, valid)`` and mark points with no preimage
        (NaN in xn) instead of raising.

    Returns
    -------
    xn : ndarray, shape (N, 2)
        ``|distort(xn) - xd| <= INVERSE_TOL (1 + |xd|)`` in each coordinate,
        with ``det distortion_jacobian(xn) > 0``.
    valid : ndarray of bool, shape (N,)
        Only with `return_mask`.

    Raises
    ------
    ValueError
        For bad input, or (without `return_mask`) for a point outside the
        region where D has an inverse: beyond the image of the fold of barrel
        distortion, or wherever Newton's method does not converge in
        :data:`MAX_ITERATIONS` steps on the sheet around the centre.
    """
    return _inverse("brown", as_points(xd, "xd", dim=2), coefficients, return_mask, "xd")


def undistort_fixed_point(xd, coefficients, iterations=5):
    """The fixed-point inverse that ``cv2.undistortPoints`` runs: ``xn <- (xd - tangential(xn)) / radial(xn)``.

    Each step solves ``xd = xn radial + tangential`` for the xn outside the
    factors, with the factors taken at the previous xn (starting at xd). It
    converges linearly, at a rate of about ``|1 - 1 / radial|`` (slower
    where the distortion is larger, towards the image's corners), and
    OpenCV's default criteria stop it after 5 steps. :func:`undistort`
    (Newton's method) is the inverse of this module; this one is here to be
    compared with it.

    Parameters
    ----------
    xd : array_like, shape (N, 2) or (2,)
        Distorted normalised coordinates.
    coefficients : array_like, shape (5,)
        ``(k1, k2, p1, p2, k3)``.
    iterations : int
        Number of steps (OpenCV's default: 5).

    Returns
    -------
    xn : ndarray, shape (N, 2)
        Not checked: after a few steps ``distort(xn)`` differs from xd by
        the error of the iteration, which this function does not bound.
    """
    xd = as_points(xd, "xd", dim=2)
    k1, k2, p1, p2, k3 = _brown_coefficients(coefficients)
    iterations = as_positive_int(iterations, "iterations")
    u, v = xd[:, 0], xd[:, 1]
    x, y = u.copy(), v.copy()
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(iterations):
            tx, ty = _tangential(x * x, y * y, x * y, p1, p2)
            radial = _radial(x * x + y * y, k1, k2, k3)
            x, y = (u - tx) / radial, (v - ty) / radial
    return np.column_stack([x, y])


def _first_positive_root(poly):
    """The smallest real positive root of the polynomial with coefficients `poly` (constant first), or inf."""
    poly = np.trim_zeros(np.asarray(poly, dtype=float), "b")
    if len(poly) < 2:
        return float("inf")
    roots = np.polynomial.polynomial.polyroots(poly)
    real = roots.real[(np.abs(roots.imag) <= 1e-12 * np.maximum(1.0, np.abs(roots))) & (roots.real > 0)]
    return float(real.min()) if real.size else float("inf")


def _brown_fold(k):
    """``r^2`` at the first fold of the radial part: ``d r_d / d r = 1 + 3 k1 r^2 + 5 k2 r^4 + 7 k3 r^6 = 0``."""
    k1, k2, _, _, k3 = k
    return _first_positive_root([1.0, 3.0 * k1, 5.0 * k2, 7.0 * k3])


def fold_radius(coefficients):
    """The undistorted radius where radial distortion folds: the first ``r > 0`` with ``d r_d / d r = 0``.

    ``r_d = r (1 + k1 r^2 + k2 r^4 + k3 r^6)``, so ``d r_d / d r = 1 + 3 k1 r^2
    + 5 k2 r^4 + 7 k3 r^6``, a cubic in ``r^2`` (p1 and p2 are left out: the
    radial part alone). For k1 alone it is ``sqrt(-1 / (3 k1))`` when
    ``k1 < 0`` and inf when ``k1 >= 0``. :func:`undistort` returns
    preimages inside this radius only.

    Parameters
    ----------
    coefficients : array_like, shape (5,)
        ``(k1, k2, p1, p2, k3)``.

    Returns
    -------
    float
        The radius, or ``inf`` when the radial map never folds.
    """
    return float(np.sqrt(_brown_fold(_brown_coefficients(coefficients))))


# ----------------------------------------------------------------------------------------- fisheye


def _theta_d(theta, k1, k2, k3, k4):
    """``theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8)`` and ``d theta_d / d theta``."""
    t2 = theta * theta
    theta_d = theta * (1.0 + t2 * (k1 + t2 * (k2 + t2 * (k3 + t2 * k4))))
    slope = 1.0 + t2 * (3.0 * k1 + t2 * (5.0 * k2 + t2 * (7.0 * k3 + t2 * 9.0 * k4)))
    return theta_d, slope


def _fisheye(x, y, k1, k2, k3, k4):
    """The equidistant fisheye of OpenCV: ``xd = (theta_d / r) xn`` with ``theta = atan r``."""
    r = np.hypot(x, y)
    theta_d, _ = _theta_d(np.arctan(r), k1, k2, k3, k4)
    # theta_d / r -> 1 as r -> 0 (theta = atan r ~ r).
    scale = np.divide(theta_d, r, out=np.ones_like(r), where=r > 0)
    return scale * x, scale * y


def fisheye_distort(xn, coefficients):
    """The equidistant fisheye model of ``cv2.fisheye``: ``theta_d = theta (1 + k1 theta^2 + ... + k4 theta^8)``.

    Parameters
    ----------
    xn : array_like, shape (N, 2) or (2,)
        Normalised coordinates ``(xc / zc, yc / zc)`` of points in front of
        the camera; ``theta = atan(r)``, ``r = |xn|``, is the angle of the ray
        from the optical axis.
    coefficients : array_like, shape (4,)
        ``(k1, k2, k3, k4)``; all zero is the pure equidistant lens, ``r_d = theta``.

    Returns
    -------
    xd : ndarray, shape (N, 2)
        ``(theta_d / r) xn``: the distorted point on the same radius, at
        distance theta_d from the centre.
    """
    xn = as_points(xn, "xn", dim=2)
    k = _fisheye_coefficients(coefficients)
    xd, yd = _fisheye(xn[:, 0], xn[:, 1], *k)
    return np.column_stack([xd, yd])


def fisheye_undistort(xd, coefficients, return_mask=False):
    """Invert the fisheye model: solve ``theta_d(theta) = |xd|`` by Newton's method, then ``xn = (tan theta / |xd|) xd``.

    Parameters
    ----------
    xd : array_like, shape (N, 2) or (2,)
        Distorted normalised coordinates.
    coefficients : array_like, shape (4,)
        ``(k1, k2, k3, k4)``.
    return_mask : bool
        If True, return ``(xn, valid)`` instead of raising for points with no
        preimage.

    Returns
    -------
    xn : ndarray, shape (N, 2)
        ``|fisheye_distort(xn) - xd| <= INVERSE_TOL (1 + |xd|)``, NaN where not valid.
    valid : ndarray of bool, shape (N,)
        Only with `return_mask`.

    Raises
    ------
    ValueError
        For a point whose angle would reach ``theta >= pi / 2`` (a ray at or
        behind the camera plane: normalised coordinates cannot hold it), or
        lies beyond a fold (``d theta_d / d theta <= 0`` on the way), unless
        `return_mask`.
    """
    return _inverse("fisheye", as_points(xd, "xd", dim=2), coefficients, return_mask, "xd")


def _fisheye_fold(k):
    """The angle where ``theta_d`` stops growing (``1 + 3 k1 t + 5 k2 t^2 + 7 k3 t^3 + 9 k4 t^4 = 0``,
    ``t = theta^2``), or pi / 2 if that comes first: the rays that normalised coordinates can hold."""
    k1, k2, k3, k4 = k
    return min(float(np.sqrt(_first_positive_root([1.0, 3.0 * k1, 5.0 * k2, 7.0 * k3, 9.0 * k4]))), np.pi / 2)


def _invert_fisheye(u, v, lens):
    """Newton's method for ``theta_d(theta) = |(u, v)|`` below the fold angle, then ``tan theta``: ``(x, y, ok)``.

    ``lens = (k, fold)``, from ``theta = |(u, v)|``.
    """
    k, fold = lens
    rd = np.hypot(u, v)
    tol = INVERSE_TOL * (1.0 + np.maximum(np.abs(u), np.abs(v)))
    theta = rd.copy()
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(MAX_ITERATIONS + 1):
            theta_d, slope = _theta_d(theta, *k)
            g = theta_d - rd
            # Normalised coordinates hold rays in front only (theta < pi / 2), on the unfolded sheet (slope > 0).
            inside = (slope > 0) & (theta < fold) & (theta >= 0)
            ok = (np.abs(g) <= tol) & inside
            if (ok | ~inside).all():
                break
            theta = np.where(inside, theta - g / slope, theta)
        scale = np.divide(np.tan(theta), rd, out=np.ones_like(rd), where=rd > 0)
    return scale * u, scale * v, ok


# ----------------------------------------------------------------------------------------- pixels


def normalize_pixels(p, W):
    """Normalised coordinates of pixels: ``(xn, 1) = W^-1 (c, r, 1)`` (W may have a skew).

    Parameters
    ----------
    p : array_like, shape (N, 2) or (2,)
        Pixels ``(c, r)``.
    W : array_like, shape (3, 3)
        Intrinsic matrix ``[[f sx, skew, c0], [0, f sy, r0], [0, 0, 1]]``.

    Returns
    -------
    ndarray, shape (N, 2)
    """
    p = as_points(p, "p", dim=2)
    return np.column_stack(_normalized(p[:, 0], p[:, 1], as_intrinsic(W)))


def _normalized(c, r, W):
    """``(x, y, 1) = W^-1 (c, r, 1)`` for a checked W, by back substitution (W is upper triangular)."""
    y = (r - W[1, 2]) / W[1, 1]
    return (c - W[0, 2] - W[0, 1] * y) / W[0, 0], y


def to_pixels(xn, W):
    """Pixels of normalised coordinates: ``(c, r, 1) = W (xn, 1)``.

    Parameters
    ----------
    xn : array_like, shape (N, 2) or (2,)
    W : array_like, shape (3, 3)
        Intrinsic matrix (a skew allowed).

    Returns
    -------
    ndarray, shape (N, 2)
        ``(c, r)``.
    """
    xn = as_points(xn, "xn", dim=2)
    return np.column_stack(_pixels(xn[:, 0], xn[:, 1], as_intrinsic(W)))


def _pixels(x, y, W):
    """``(c, r, 1) = W (x, y, 1)`` for a checked W."""
    return W[0, 0] * x + W[0, 1] * y + W[0, 2], W[1, 1] * y + W[1, 2]


#: model: (formula, its inverse on checked input, the coefficients' check, the fold)
_MODELS = {
    "brown": (_brown_conrady, _invert_brown, _brown_coefficients, _brown_fold),
    "fisheye": (_fisheye, _invert_fisheye, _fisheye_coefficients, _fisheye_fold),
}


def _lens(model):
    if not isinstance(model, str) or model not in _MODELS:
        raise ValueError(f"model must be one of {', '.join(map(repr, _MODELS))}, got {model!r}")
    return _MODELS[model]


def project_distorted(X, W, R, T, coefficients, model="brown", return_mask=False):
    """Pixels of object points through a camera with a distorting lens.

    ``Xc = R X + T`` (eq. 1), ``xn = (xc / zc, yc / zc)``, ``xd = D(xn)``
    (:func:`distort` or :func:`fisheye_distort`), ``(c, r, 1) = W (xd, 1)``:
    ``cv2.projectPoints`` with distortion coefficients, or
    ``cv2.fisheye.projectPoints``.

    Parameters
    ----------
    X : array_like, shape (N, 3) or (3,)
        Object points.
    W : array_like, shape (3, 3)
        Intrinsic matrix (a skew allowed).
    R, T : array_like, shapes (3, 3), (3,)
        The pose of eq. 1.
    coefficients : array_like, shape (5,) or (4,)
        ``(k1, k2, p1, p2, k3)`` for ``"brown"``, ``(k1, k2, k3, k4)`` for ``"fisheye"``.
    model : str
        ``"brown"`` (Brown-Conrady) or ``"fisheye"``.
    return_mask : bool
        If True, return ``(p, in_front)`` and do not warn.

    Returns
    -------
    p : ndarray, shape (N, 2)
    in_front : ndarray of bool, shape (N,)
        Only with `return_mask`.

    Raises
    ------
    ValueError
        For bad input, or a point on the camera plane (``zc = 0``).

    Warns
    -----
    BehindCameraWarning
        For points behind the camera, unless `return_mask`.
    """
    apply, _, check, _ = _lens(model)
    X = as_points(X, "X")
    k = check(coefficients)
    W = as_intrinsic(W)
    R, T = as_pose(R, T)
    return_mask = as_flag(return_mask, "return_mask")
    Xc = X @ R.T + T
    zc = Xc[:, 2]
    in_front = screen_depths(zc, ZERO_DEPTH_RTOL * np.abs(Xc).max(axis=1), return_mask)
    with np.errstate(divide="ignore", invalid="ignore"):  # zc = 0 was refused above
        xd, yd = apply(Xc[:, 0] / zc, Xc[:, 1] / zc, *k)
    p = np.column_stack(_pixels(xd, yd, W))
    in_front = report_in_front(in_front, return_mask)
    return (p, in_front) if return_mask else p


def undistort_pixels(p, W, coefficients, model="brown", return_mask=False):
    """The pixels an ideal (distortion-free) camera with the same W would have seen.

    ``xd = W^-1 (c, r, 1)``, ``xn = D^-1(xd)``, ``(c', r', 1) = W (xn, 1)``:
    ``cv2.undistortPoints(p, W, coefficients, P=W)``.

    Parameters
    ----------
    p : array_like, shape (N, 2) or (2,)
        Observed (distorted) pixels.
    W : array_like, shape (3, 3)
    coefficients : array_like, shape (5,) or (4,)
    model : str
        ``"brown"`` or ``"fisheye"``.
    return_mask : bool
        As for :func:`undistort`.

    Returns
    -------
    ndarray, shape (N, 2), and with `return_mask` the valid mask (N,).
    """
    return _inverse(model, as_points(p, "p", dim=2), coefficients, return_mask, "p", as_intrinsic(W))


def _inverse(model, points, coefficients, return_mask, name, W=None):
    """The inverse of the lens `model` at checked points (pixels, with W), reported as `name`."""
    _, invert, check, fold = _lens(model)
    k = check(coefficients)
    return_mask = as_flag(return_mask, "return_mask")
    out, valid = _blockwise(points, invert, (k, fold(k)), W)
    _report(valid, return_mask, name, "fisheye distortion" if model == "fisheye" else "distortion")
    return (out, valid) if return_mask else out
