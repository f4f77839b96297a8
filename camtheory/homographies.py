"""Chapter 7: homographies -- projective maps of the plane, applied to points and to conics.

A homography ``x' ~ H x`` (H a non-singular 3x3 matrix, defined up to scale)
is how a plane is seen by a perspective camera: the plane-to-image map of
:mod:`camtheory.images`, the maps under which :mod:`camtheory.invariants` are
invariant. It sends lines to lines and conics to conics.
"""

import numpy as np

from camtheory._numeric import exponent, unit_size
from camtheory._validate import as_array, as_conic, as_point_arrays, check_result
from camtheory.projective import homogeneous

__all__ = ["SINGULAR_RTOL", "apply_homography", "transform_conic"]

#: Relative tolerance below which a matrix counts as singular, or a point as mapped to infinity.
SINGULAR_RTOL = 1e-12


def _as_homography(H, name="H"):
    """A non-singular 3x3 matrix (singular values not in a ratio below SINGULAR_RTOL)."""
    H = as_array(H, name, (3, 3), allow_batch=False)
    s = np.linalg.svd(unit_size(H, axis=None), compute_uv=False)
    if s[0] == 0:
        raise ValueError(f"{name} must be non-singular, got the zero matrix")
    if s[-1] <= SINGULAR_RTOL * s[0]:
        raise ValueError(
            f"{name} must be non-singular, got singular values in the ratios {np.array2string(s / s[0], precision=3)}"
        )
    return H


def apply_homography(H, pts):
    """Apply a 2-D projective map to points: ``x' ~ H (x, y, 1)``.

    Parameters
    ----------
    H : array_like, shape (3, 3)
        Non-singular homography (any scale).
    pts : array_like, shape (..., 2)

    Returns
    -------
    ndarray, shape (..., 2)
        The mapped points, dehomogenised.

    Raises
    ------
    ValueError
        If H is singular or malformed, `pts` is malformed or non-finite, or a
        point is mapped to infinity (it lies on the line H^-1 sends to the line
        at infinity): ``w = h3 . (x, y, 1)`` is zero to within
        ``SINGULAR_RTOL`` times the sum of the magnitudes of its terms.
    """
    H = unit_size(_as_homography(H), axis=None)
    (p,) = as_point_arrays((pts,), ("pts",), dims=(2,))
    # (x, y, 1) is homogeneous too: bring each point to unit size so that H x cannot overflow.
    xh0 = unit_size(homogeneous(p), axis=-1)
    xh = xh0 @ H.T
    w = xh[..., 2]
    # w = h31 x + h32 y + h33 is zero (to rounding) relative to the terms summed into it, not to |H x|:
    # measured against |H x|, any image farther out than 1e12 "lay at infinity", even under H = I.
    at_infinity = np.abs(w) <= SINGULAR_RTOL * (np.abs(xh0) @ np.abs(H[2]))
    if np.any(at_infinity):
        raise ValueError(
            f"pts must not lie on the vanishing line of H (they map to infinity), got "
            f"{int(np.count_nonzero(at_infinity))} such point(s)"
        )
    return check_result(xh[..., :2] / w[..., None], "pts", "the mapped points")


def transform_conic(H, C):
    """Image of the conic C under the homography H: ``C' = H^-T C H^-1``.

    If ``x^T C x = 0`` then ``x' = H x`` satisfies ``x'^T C' x' = 0``: a
    projective map sends conics to conics (an ellipse may become a
    hyperbola or parabola if H sends some of its points to infinity).

    Parameters
    ----------
    H : array_like, shape (3, 3)
        Non-singular homography.
    C : array_like, shape (3, 3)
        Symmetric conic matrix.

    Returns
    -------
    ndarray, shape (3, 3)
        Symmetric; the scale follows from H and C (not normalised).
    """
    H = _as_homography(H)
    C = as_conic(C, "C")
    # Work with unit-size H and C, then restore the scale exactly (H -> 2^a H and C -> 2^b C
    # multiply C' by 2^(b - 2a)), so that a C' outside float64 is reported instead of coming back
    # as inf (with only a RuntimeWarning) or as the zero matrix.
    a = exponent(np.abs(H).max())
    b = exponent(np.abs(C).max())
    Hinv = np.linalg.inv(np.ldexp(H, -a))
    Cp = Hinv.T @ np.ldexp(C, -b) @ Hinv
    with np.errstate(over="ignore"):  # reported by check_result
        Cp = np.ldexp(0.5 * (Cp + Cp.T), b - 2 * a)  # symmetrised: rounding asymmetry removed
    check_result(Cp, "H and C", "the transformed conic")
    if not np.any(Cp):
        raise ValueError("H and C must be large enough for the transformed conic to fit in float64, "
                         "got a result that underflows to the zero matrix")
    return Cp
