"""Fast kernels behind :func:`camtheory.camera.project_homogeneous` and :meth:`camtheory.camera.Camera.project`.

The formulas are in :mod:`camtheory.camera` (``project_homogeneous_reference``,
``project_reference``), written as the book writes them; the functions here
compute the same numbers faster and are held to those references by
tests/test_kernels.py on random and edge inputs. What the speed is made of:

* one pass over X: the product, the pixels, the depths and the bounds that
  decide finiteness and the depth rules come block by block from data still
  in cache (:data:`BLOCK` points at a time);
* no whole-array temporaries in the common case (every point in front, no
  mask asked for);
* inputs are validated by the caller once (a camera's own W, R, T when it is
  made), never here.
"""

import math

import numpy as np

from camtheory._depth import ZERO_DEPTH_RTOL, report_in_front, screen_depths
from camtheory._numeric import LARGE, exponent
from camtheory._validate import check_finite, check_result

#: Points per block: a block of X and its rows H (24 bytes a point each) stay in the L2 cache
#: from the product to the division.
BLOCK = 32768

#: Up to this many points a projection is one expression over the whole array, not a block loop:
#: for a few points the cost is the number of numpy calls, not the passes over memory.
SMALL = 256

_max, _min = np.maximum.reduce, np.minimum.reduce  # ndarray.max without its Python wrapper

#: Relative size at or below which a matrix counts as rank deficient (see camera.RANK_RTOL).
RANK_RTOL = 1e-13


# ---------------------------------------------------------------------------------- perspective


def _perspective_blocks(P, X, xlimit, keep_lam):
    """The block loop of :func:`perspective`: pixels and the reductions gathered on the way.

    Returns None as soon as a block has a coordinate above `xlimit` in size or a
    non-finite one (NaN fails the comparison), before the product could overflow;
    otherwise ``(p, lam, xmax, lmin, finite)`` with ``lam`` None unless
    `keep_lam`, and ``finite`` False when the sum of some block of p is not
    finite (a NaN or inf in p, or, rarely, an overflowing sum of finite pixels:
    the caller then checks exactly).
    """
    n = X.shape[0]
    A, t = P[:, :3].T, P[:, 3:]
    p = np.empty((n, 2))
    lam = np.empty(n) if keep_lam else None
    H = np.empty((3, min(n, BLOCK)))
    xmax, lmin, finite = 0.0, math.inf, True
    # One BLAS call writes h = P (X, 1)^T as contiguous rows (3, b) (through its transposed
    # view), then 1-D passes; no (N, 4) copy of X. Zero depths are reported by screen_depths,
    # hence no division warnings here.
    with np.errstate(divide="ignore", invalid="ignore"):
        for a in range(0, n, BLOCK):
            Xb = X[a : a + BLOCK]
            b = a + len(Xb)
            xb = max(float(_max(Xb, None)), -float(_min(Xb, None)))
            if not xb <= xlimit:
                return None
            xmax = max(xmax, xb)
            h = H[:, : len(Xb)]
            np.matmul(Xb, A, out=h.T)
            h += t
            lmin = min(lmin, float(_min(h[2])))
            if keep_lam:
                lam[a:b] = h[2]
            pb = p[a:b]
            np.divide(h[0], h[2], out=pb[:, 0])
            np.divide(h[1], h[2], out=pb[:, 1])
            finite = finite and math.isfinite(float(pb.sum()))
    return p, lam, xmax, lmin, finite


def _perspective_small(P, X, pmax, return_mask):
    """:func:`perspective` for a few points in the common case, or None (then the general path runs).

    The common case: no coordinate large enough for the product to overflow,
    every lambda clearly positive, finite pixels.
    """
    xmax = max(float(_max(X, None)), -float(_min(X, None)))
    if not xmax * pmax <= LARGE:  # (NaN fails the comparison)
        return None
    h = X @ P[:, :3].T
    h += P[:, 3]
    lam = h[:, 2]
    p3 = P[2].tolist()
    if not float(lam.min()) > ZERO_DEPTH_RTOL * ((abs(p3[0]) + abs(p3[1]) + abs(p3[2])) * xmax + abs(p3[3])):
        return None
    p = h[:, :2] / h[:, 2:]
    if not math.isfinite(float(p.sum())):
        return None
    return (p, lam > 0) if return_mask else p


def perspective(P, X, return_mask, stacklevel, pmax=None):
    """``lambda (c, r, 1) = P (X, 1)`` for validated P (3, 4) and X (N, 3) of any finiteness.

    `pmax` is ``max |P|`` when the caller has it (a camera keeps it). Returns
    ``p`` or ``(p, in_front)``; raises and warns as
    :func:`camtheory.camera.project_homogeneous` documents.
    """
    if pmax is None:
        pmax = float(np.abs(P).max())
    if len(X) <= SMALL and pmax >= 1.0 / LARGE:
        out = _perspective_small(P, X, pmax, return_mask)
        if out is not None:
            return out
    out = None
    if pmax >= 1.0 / LARGE:
        # Fast path: no rescaling while max(|X|, 1) * max|P| stays below LARGE.
        out = _perspective_blocks(P, X, LARGE / pmax if pmax <= LARGE else -1.0, return_mask)
    if out is None:
        check_finite(X, "X")
        xmax = max(float(X.max()), -float(X.min()))
        # (X, 1) and P are homogeneous: P (X, 1) / k / m gives the same pixels, and powers of
        # two make the rescaling exact. Then no product below can overflow, nor a tiny P underflow.
        P = np.ldexp(P, -exponent(pmax))
        if xmax > 1.0:
            e = exponent(xmax)
            X, P = np.ldexp(X, -e), np.column_stack([P[:, :3], np.ldexp(P[:, 3], -e)])
        out = _perspective_blocks(P, X, math.inf, return_mask)
    p, lam, xmax, lmin, finite = out
    # Bound on the terms summed into lambda, the scale of its rounding error: first one bound
    # for the whole batch, which is cheap and clears almost every point ...
    p3 = P[2].tolist()
    tol = ZERO_DEPTH_RTOL * ((abs(p3[0]) + abs(p3[1]) + abs(p3[2])) * xmax + abs(p3[3]))
    if return_mask is False and lmin > tol:
        in_front = None  # every point clearly in front and no mask wanted: nothing more to do
    else:
        if lam is None:  # (not kept by the loop: some depth is small, a rare case worth a second pass)
            lam = X @ P[2, :3] + P[2, 3]
        if not (lmin > tol or float(lam.max()) < -tol) and np.any(np.abs(lam) <= tol):
            # ... then, if some point is under it, the bound of each point's own terms.
            tol = ZERO_DEPTH_RTOL * (np.abs(X) @ np.abs(P[2, :3]) + abs(p3[3]))
        in_front = screen_depths(lam, tol, return_mask, stacklevel + 1)
    if not finite:
        check_result(p, "X", "the projection")
    return (p, in_front) if return_mask else p


def check_projection_rank(P, name="P"):
    """Refuse a P whose last row is zero (lambda = 0 everywhere) or whose rank is below 3.

    A rank-2 P sends all of space onto one image line, a rank-1 P onto one
    pixel: such a matrix is not a camera, and its "images" would be garbage.
    P has rank 3 exactly when one of its four 3x3 minors is nonzero.
    """
    rows = P.tolist()  # plain floats: for a 3x4 matrix this is several times faster than numpy calls
    if not any(rows[2]):
        raise ValueError(
            f"{name} must have a nonzero last row (it gives the depth lambda of every point), got {rows[2]}"
        )
    sizes = [max(map(abs, row)) for row in rows]
    if not all(sizes):
        raise ValueError(f"{name} must have rank 3 (a camera), got a zero row {sizes.index(0.0)}")
    # The rank does not change when rows (pixel units) or the last column (the unit of X) are
    # scaled: equilibrate both, so that a large translation does not pass for a small minor.
    B = [[x / size for x in row] for row, size in zip(rows, sizes)]
    left, last = max(max(map(abs, row[:3])) for row in B), max(abs(row[3]) for row in B)
    if left == 0:
        raise ValueError(f"{name} must have rank 3 (a camera), got a zero left 3x3 block (rank 1)")
    if last > 0:
        for row in B:
            row[3] *= left / last
    B = [[x / m for x in row] for row, m in ((row, max(map(abs, row))) for row in B)]  # rows at unit size again
    minors = [det3([[row[j] for j in cols] for row in B]) for cols in ((1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2))]
    # Hadamard: no minor exceeds the product of the row norms; rounding alone leaves about 1e-16 of it.
    relative = max(abs(m) for m in minors) / math.prod(math.hypot(*row) for row in B)
    if relative <= RANK_RTOL:
        raise ValueError(
            f"{name} must have rank 3 (a camera), got a matrix whose 3x3 minors all vanish "
            f"(largest {relative:.3g} of the Hadamard bound, after scaling its rows and last column)"
        )


def det3(a):
    """Determinant of a 3x3 nested list."""
    return (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))


# -------------------------------------------------------------------------------- linear models


def _linear_small(A, X, return_mask, origin):
    """:func:`linear` for a few points in the common case (finite, every point clearly in front), or None."""
    xmax = max(float(_max(X, None)), -float(_min(X, None)))
    if not xmax < 1e300:
        return None
    if origin is not None:
        X = X - origin
        xmax += float(np.abs(origin).max())
    p = X @ A[:2, :3].T
    p += A[:2, 3]
    zc = X @ A[2, :3]
    a3 = A[2].tolist()
    if not float(zc.min()) + a3[3] > ZERO_DEPTH_RTOL * ((abs(a3[0]) + abs(a3[1]) + abs(a3[2])) * xmax + abs(a3[3])):
        return None
    if not math.isfinite(float(p.sum())):
        return None
    return (p, np.ones(len(X), dtype=bool)) if return_mask else p


def linear(A, X, return_mask, stacklevel, origin=None):
    """Pixels ``p = A[:2] (X, 1)`` and true depths ``zc = A[2] (X, 1)`` of every point, in one pass.

    Parameters
    ----------
    A : ndarray, shape (3, 4)
        Rows 0 and 1: a linear model's ``P[:2] / p34`` (pixels without a
        division); row 2: ``(r3, tz)``, which gives the true depth of each point.
    X : ndarray, shape (N, 3)
        Points, finiteness not yet checked.
    origin : ndarray, shape (3,), optional
        Subtracted from X first (eq. 17 acts on centroid-relative points).
    return_mask : bool
    stacklevel : int

    Returns
    -------
    p or (p, in_front)
        ``in_front`` is ``zc > 0``; without the mask a BehindCameraWarning
        reports the points with ``zc <= 0``.
    """
    n = X.shape[0]
    if n <= SMALL:
        out = _linear_small(A, X, return_mask, origin)
        if out is not None:
            return out
    M, t = A[:, :3].T, A[:, 3:]
    p = np.empty((n, 2))
    zc = np.empty(n) if return_mask is True else None
    H = np.empty((3, min(n, BLOCK)))
    # X - origin goes into one buffer reused by every block (a fresh block-sized temporary would
    # be fresh memory, page faults included, each time).
    Xo = np.empty((min(n, BLOCK), 3)) if origin is not None else None
    # (N, 3) minus a (3,) row runs an inner loop of length 3 per point; as rows of 256 points
    # minus the origin repeated 256 times, the loop streams.
    wide = np.tile(origin, 256) if origin is not None else None
    zmin, xmax, finite = math.inf, 0.0, True
    for a in range(0, n, BLOCK):
        Xb = X[a : a + BLOCK]
        h = H[:, : len(Xb)]
        xb = max(float(Xb.max()), -float(Xb.min()))
        # Not finite: NaN fails the comparison. The bound keeps the product finite for finite X.
        if not xb < 1e300:
            check_finite(X, "X")
        xmax = max(xmax, xb)
        if origin is not None:
            xo = Xo[: len(Xb)]
            if len(Xb) % 256 == 0:
                np.subtract(Xb.reshape(-1, 768), wide, out=xo.reshape(-1, 768))
            else:
                np.subtract(Xb, origin, out=xo)
            Xb = xo
        np.matmul(Xb, M, out=h.T)
        h += t
        pb = p[a : a + len(Xb)].T
        pb[:] = h[:2]
        zmin = min(zmin, float(h[2].min()))
        if zc is not None:
            zc[a : a + len(Xb)] = h[2]
        finite = finite and math.isfinite(float(h[:2].sum()))
    if not finite:
        check_result(p, "X", "the projection")
    # The depth rules of the package: a depth within ZERO_DEPTH_RTOL of the terms summed into it
    # counts as zero, hence not in front. One bound for the whole batch first (|X - origin| is
    # at most xmax + |origin|) ...
    r3, t3 = A[2, :3], float(A[2, 3])
    if origin is not None:
        xmax += float(np.abs(origin).max())
    tol = ZERO_DEPTH_RTOL * (float(np.abs(r3).sum()) * xmax + abs(t3))
    if zmin > tol:
        return (p, zc > 0) if zc is not None else p
    # ... then each point's own terms.
    Xo = X if origin is None else X - origin
    if zc is None:
        zc = Xo @ r3 + t3
    in_front = zc > ZERO_DEPTH_RTOL * (np.abs(Xo) @ np.abs(r3) + abs(t3))
    in_front = report_in_front(in_front, return_mask, stacklevel + 1)
    return (p, in_front) if return_mask else p


def centroid(X):
    """Mean of the points X (N, 3), in one streaming pass; NaN or inf in X is reported as such."""
    # X.sum(axis=0) on an (N, 3) array runs an inner loop of length 3 per point (about 40 times
    # the time of X.max()). Read as rows of 256 points, (N / 256, 768), the reduction streams over
    # long contiguous rows instead, and the 256 partial sums are added at the end.
    n = len(X)
    m = n - n % 256
    c = np.add.reduce(X[m:], 0)
    if m:
        c += np.add.reduce(X[:m].reshape(-1, 768), 0).reshape(256, 3).sum(axis=0)
    c /= n
    if not (math.isfinite(c[0]) and math.isfinite(c[1]) and math.isfinite(c[2])):
        check_finite(X, "X")
        # Finite points whose sum overflowed: the mean of the points scaled down (exactly).
        e = exponent(max(float(X.max()), -float(X.min())))
        c = np.ldexp(centroid(np.ldexp(X, -e)), e)
    return c
