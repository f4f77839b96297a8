"""Homogeneous coordinates and Hartley normalisation, shared by the invariants, conics and images.

A point ``(x, y)`` of the plane (or ``(x, y, z)`` of space) is written
``(x, y, 1)`` (or ``(x, y, z, 1)``) so that projective maps become matrix
products. Fitting such a matrix to data (a conic, a homography, a projection
matrix) is far better conditioned in Hartley's normalised coordinates, where
the points have their centroid at the origin and a mean distance ``sqrt(d)``
from it.
"""

import numpy as np

from camtheory._numeric import norm
from camtheory._validate import as_float_array, check_finite


def homogeneous(pts):
    """Points of shape (..., k) with a 1 appended: shape (..., k + 1)."""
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
