"""Float64 range and result shapes, shared by the numeric modules.

Every projective quantity of the package (a projection, a cross ratio, a conic
or a homography up to scale) is unchanged when its homogeneous inputs are
scaled together. Scaling by a power of two is exact, so the helpers here bring
inputs to unit size before products could overflow or underflow, and undo the
scaling afterwards where a result has a size of its own.
"""

import numpy as np

#: Inputs beyond this magnitude are rescaled (by a power of two, which is exact)
#: before a projection, so that products of them cannot overflow float64.
LARGE = 2.0**500


def exponent(m):
    """The e with ``m = mant * 2**e``, mant in [0.5, 1): ``np.ldexp(a, -e)`` rescales exactly.

    (``np.ldexp`` applies the power of two in one step; forming ``2.0**-e`` first
    would overflow for a subnormal m.)
    """
    return int(np.frexp(m)[1])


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
    n = np.abs(v[..., 0])
    for k in range(1, v.shape[-1]):
        n = np.hypot(n, v[..., k])
    return n


def scalar_or_array(a):
    """A Python float for a 0-d result, the array otherwise."""
    return float(a) if np.ndim(a) == 0 else a
