"""Float64 range, cache-sized blocks and result shapes, shared by the numeric modules.

Every projective quantity of the package (a projection, a cross ratio, a conic
or a homography up to scale) is unchanged when its homogeneous inputs are
scaled together. Scaling by a power of two is exact, so the helpers here bring
inputs to unit size before products could overflow or underflow, and undo the
scaling afterwards where a result has a size of its own.
"""

import math

import numpy as np

#: Inputs beyond this magnitude are rescaled (by a power of two, which is exact)
#: before a projection, so that products of them cannot overflow float64.
LARGE = 2.0**500

#: Points per block of a projection: a block of X (24 bytes a point) and the rows computed
#: from it (up to 32 bytes a point) stay in the processor's cache from the product to the
#: division, where whole-array numpy would send every intermediate result to memory and back.
BLOCK = 32768


def blocks(n, size=BLOCK):
    """Slices cutting ``range(n)`` into blocks of `size` (default :data:`BLOCK` points)."""
    return [slice(a, min(a + size, n)) for a in range(0, n, size)]


def exponent(m):
    """The e with ``m = mant * 2**e``, mant in [0.5, 1): ``np.ldexp(a, -e)`` rescales exactly.

    (``np.ldexp`` applies the power of two in one step; forming ``2.0**-e`` first
    would overflow for a subnormal m.)
    """
    return int(np.frexp(m)[1])


def in_range(P, X):
    """``P`` and ``X`` scaled by powers of two (exactly) so that ``P (X, 1)`` cannot overflow or underflow.

    ``P (X, 1)`` is homogeneous: dividing P by k and X together with the last
    column of P by m gives ``P (X, 1) / (k m)``, the same point of the image.
    Returns ``(P, X, xmax)`` with xmax a bound of ``max |X|`` after the scaling
    (NaN or infinite when X is not finite); P and X come back unchanged (not
    copied) when their products are safe.
    """
    with np.errstate(over="ignore", invalid="ignore"):
        squares = X.ravel() @ X.ravel()  # one pass over X; NaN or infinite when X is
    if 1e-290 < squares < 1e290:
        # The largest square is one term of the sum; (1 + 1e-12) covers the sum's rounding.
        xmax = math.sqrt(squares) * (1 + 1e-12)
    else:  # the squares underflow or overflow (or X is not finite): the exact bound
        xmax = max(float(X.max()), -float(X.min()))
    pmax = float(np.abs(P).max())
    if 1.0 / LARGE <= pmax <= LARGE and xmax * pmax <= LARGE:
        return P, X, xmax
    P = np.ldexp(P, -exponent(pmax))
    if xmax > 1.0:
        e = exponent(xmax)
        X, P = np.ldexp(X, -e), np.column_stack([P[:, :3], np.ldexp(P[:, 3], -e)])
        xmax = np.ldexp(xmax, -e)
    return P, X, xmax


def centroid(X):
    """Mean of the points X (N, 3), in one streaming pass; NaN or infinity in X gives a NaN or infinite mean.

    ``X.mean(axis=0)`` runs numpy's inner loop over the three coordinates of
    each point, about twenty times slower than a pass over contiguous memory;
    read as rows of 256 points, ``(N / 256, 768)``, the sum streams.
    """
    n = len(X)
    m = n - n % 256
    total = np.add.reduce(X[m:], axis=0)
    if m:
        total += np.add.reduce(X[:m].reshape(-1, 768), axis=0).reshape(256, 3).sum(axis=0)
    if not np.isfinite(total).all():
        xmax = max(float(X.max()), -float(X.min()))
        if np.isfinite(xmax):  # finite points whose sum overflowed: the mean of X scaled down (exactly)
            e = exponent(xmax)
            return np.ldexp(centroid(np.ldexp(X, -e)), e)
    return total / n


def relative_determinant(A):
    """``|det A|`` over the product of the row norms of the 3x3 matrix A: 1 for orthogonal rows, 0 for dependent ones.

    Hadamard's inequality bounds it by 1, and it does not change when a row is
    scaled: computed on rows of unit size, so that very unequal rows (f sx =
    1e10 above r3) neither overflow nor underflow.
    """
    rows = np.abs(A).max(axis=1)
    if not rows.all():
        return 0.0
    A = A / rows[:, None]
    return abs(float(np.linalg.det(A))) / float(np.prod(np.linalg.norm(A, axis=1)))


def unit_size(a, axis):
    """`a` divided by a power of two so that max|a| over `axis` lies in [0.5, 1); all-zero sets stay zero.

    Every quantity of chapter 7 (cross ratios, pencils, conics up to scale,
    homographies) is unchanged by such a scaling, and powers of two make it
    exact. It stops sums of squares underflowing (points 1e-200 apart
    "coincided") or products overflowing (points 1e200 apart gave NaN).
    """
    return np.ldexp(a, -np.frexp(np.abs(a).max(axis=axis, keepdims=True))[1])


def norm(v):
    """Euclidean norm over the last axis without overflow or underflow (hypot chain)."""
    components = v if v.ndim == 1 else np.moveaxis(v, -1, 0)
    n = np.abs(components[0])
    for x in components[1:]:
        n = np.hypot(n, x)
    return n


def scalar_or_array(a):
    """A Python float for a 0-d result, the array otherwise."""
    return float(a) if np.ndim(a) == 0 else a
