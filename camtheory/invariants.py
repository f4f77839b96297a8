"""Chapter 7: perspective invariants -- the cross ratio of points, of pencils of lines and on conics.

Lengths, angles and even ratios of lengths change under perspective
projection; the cross ratio of four collinear points does not. This module
computes it for points (:func:`cross_ratio`, :func:`cross_ratio_1d`), for four
concurrent lines (:func:`pencil_cross_ratio`, :func:`pencil_cross_ratio_angles`)
and for four points seen from a fifth on a conic (:func:`conic_cross_ratio`,
Chasles' theorem; :func:`inscribed_cross_ratio` for a circle), and intersects
lines. The rest of the chapter's projective geometry has modules of its own:
:mod:`camtheory.conics` (building, fitting and testing conics) and
:mod:`camtheory.homographies` (applying a homography to points and conics).
Their public names are also importable from here, as they were before the
split.

Notes
-----
* The cross ratio of A, B, C, D is ``(AC / BC) / (AD / BD)`` with *signed*
  distances along the common line, i.e. for coordinates a, b, c, d on the
  line ``(c - a)(d - b) / ((c - b)(d - a))``. Its absolute value is the
  notes' unsigned formula. Both are invariant, but the sign carries
  information the unsigned version loses: it is negative exactly when the
  pair A, B separates the pair C, D, and only the signed value obeys the
  algebra of cross ratios (swapping B and C turns k into 1 - k).
  Example: A, B, C, D at 0, 1, 2, 3 give 4/3; a harmonic range gives -1.
* Points are arrays whose last axis holds the coordinates; leading axes are
  batch axes and broadcast against each other.
* A conic is a symmetric 3x3 matrix C with ``x^T C x = 0`` for the
  homogeneous points ``x = (x, y, 1)`` on it (see :mod:`camtheory.conics`).
* Tolerances are relative (dimensionless); `rtol` defaults to
  :data:`camtheory.conics.DEFAULT_RTOL`.
"""

import numpy as np

from camtheory._numeric import scalar_or_array, unit_size
from camtheory._validate import SYMMETRY_RTOL  # noqa: F401 (importable from here, as before the split)
from camtheory._validate import as_array, as_conic, as_point_arrays, as_scalar, as_value_arrays, check_result
from camtheory.projective import hartley_normalization
# The conic and homography names below (all but DEFAULT_RTOL and is_on_conic, conic_residual,
# which Chasles' check uses) are imported for code written before chapter 7 was split into three
# modules: camtheory.invariants.fit_conic and camtheory.invariants.apply_homography still work.
from camtheory.conics import (  # noqa: F401
    DEFAULT_RTOL,
    ROUNDING_SLACK,
    conic_from_ellipse,
    conic_length_scale,
    conic_residual,
    ellipse_points,
    fit_conic,
    is_on_conic,
)
from camtheory.homographies import SINGULAR_RTOL, apply_homography, transform_conic  # noqa: F401

__all__ = [
    "DEFAULT_RTOL",
    "cross_ratio",
    "cross_ratio_1d",
    "pencil_cross_ratio",
    "pencil_cross_ratio_angles",
    "line_intersection",
    "conic_cross_ratio",
    "inscribed_cross_ratio",
]

# What a coincidence of two of A, B, C, D does to (c - a)(d - b) / ((c - b)(d - a)).
_COINCIDENCE_EFFECT = {
    (0, 1): "makes the cross ratio 1 whatever C and D are",
    (2, 3): "makes the cross ratio 1 whatever A and B are",
    (0, 2): "makes the cross ratio 0",
    (1, 3): "makes the cross ratio 0",
    (1, 2): "makes the cross ratio infinite",
    (0, 3): "makes the cross ratio infinite",
}
_PAIRS = ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3))


# ----------------------------------------------------------------- input helpers


def _where(mask):
    """Describe where a batched condition holds, for error messages ('' when unbatched)."""
    mask = np.asarray(mask)
    if mask.ndim == 0:
        return ""
    first = tuple(int(i) for i in np.argwhere(mask)[0])
    return f" ({int(np.count_nonzero(mask))} of {mask.size} sets; first at batch index {first})"


def _cross2(a, b):
    """z-component of the cross product of 2-D vectors, shape (...)."""
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _check_distinct(sep, scale, names, rtol, what="points"):
    """Raise if any pair of the four items is closer than rtol * scale.

    `sep` has shape (..., 6), one separation per pair in `_PAIRS`; `scale`
    broadcasts against ``sep[..., 0]``.
    """
    for k, (i, j) in enumerate(_PAIRS):
        close = sep[..., k] <= rtol * scale
        if np.any(close):
            raise ValueError(
                f"{what} {names[i]} and {names[j]} must be distinct, got {names[i]} == {names[j]} "
                f"(to relative tolerance {rtol:g}){_where(close)}; {names[i]} == {names[j]} "
                f"{_COINCIDENCE_EFFECT[(i, j)]}, so four distinct {what} are needed"
            )


def _check_four_distinct(sep, names, rtol, what):
    """Raise if the four items all coincide, or if any pair is closer than rtol times their spread.

    `sep` has shape (..., 6), one separation per pair in `_PAIRS`; `what` names the items in the
    message ("points", "values").
    """
    spread = sep.max(axis=-1)
    if np.any(spread == 0):
        raise ValueError(
            f"{', '.join(names[:3])} and {names[3]} must not all coincide (the cross ratio is undefined), "
            f"got four equal {what}{_where(spread == 0)}"
        )
    _check_distinct(sep, spread, names, rtol, what)


def _cross_ratio_of_coordinates(a, b, c, d):
    return (c - a) * (d - b) / ((c - b) * (d - a))


# ----------------------------------------------------------------- cross ratio of points


def cross_ratio(A, B, C, D, rtol=DEFAULT_RTOL):
    """Cross ratio ``(AC / BC) / (AD / BD)`` of four collinear points.

    Distances are signed, measured along the common line (see the module
    docstring), so the result is the projective invariant
    ``(c - a)(d - b) / ((c - b)(d - a))`` for the points' coordinates a..d on
    the line. Its absolute value equals the unsigned formula of the notes.
    The result does not depend on the direction or origin chosen on the line.

    Parameters
    ----------
    A, B, C, D : array_like, shape (..., 2) or (..., 3)
        The points, all of the same dimension (2-D image points or 3-D
        points). Leading axes are batch axes and broadcast together.
    rtol : float
        Relative tolerance, measured against the largest distance among the
        four points, for deciding that two points coincide or that the four
        are not collinear.

    Returns
    -------
    float or ndarray, shape (...)
        The cross ratio of each set.

    Raises
    ------
    ValueError
        If a point is not (..., 2) or (..., 3), the dimensions differ, the
        batch shapes do not broadcast, a value is NaN or infinite, two of the
        points coincide (the message names them and what that does to the
        ratio), or the points are not collinear.
    """
    names = ("A", "B", "C", "D")
    rtol = as_scalar(rtol, "rtol", positive=True)
    pts = np.stack(as_point_arrays((A, B, C, D), names, dims=(2, 3)), axis=-2)  # (..., 4, d)
    pts = unit_size(pts, axis=(-2, -1))  # per set
    sep = np.stack([np.linalg.norm(pts[..., i, :] - pts[..., j, :], axis=-1) for i, j in _PAIRS], axis=-1)
    _check_four_distinct(sep, names, rtol, "points")
    # The line through the points is their principal direction; the second
    # singular value measures how far they stray from it.
    centred = pts - pts.mean(axis=-2, keepdims=True)
    _, s, vh = np.linalg.svd(centred)
    off_line = s[..., 1] / s[..., 0]
    if np.any(off_line > rtol):
        raise ValueError(
            f"A, B, C and D must be collinear (to relative tolerance {rtol:g}), got a relative "
            f"deviation from their common line of {float(np.max(off_line)):.3g}{_where(off_line > rtol)}"
        )
    t = np.einsum("...kd,...d->...k", centred, vh[..., 0, :])  # signed coordinates on the line
    return scalar_or_array(_cross_ratio_of_coordinates(t[..., 0], t[..., 1], t[..., 2], t[..., 3]))


def cross_ratio_1d(a, b, c, d, rtol=DEFAULT_RTOL):
    """Cross ratio ``(c - a)(d - b) / ((c - b)(d - a))`` of four coordinates on a line.

    Parameters
    ----------
    a, b, c, d : float or array_like, broadcastable shapes
        Coordinates of A, B, C, D on a common line (any origin and unit).
    rtol : float
        Two coordinates closer than ``rtol`` times the largest separation
        of the four count as coinciding.

    Returns
    -------
    float or ndarray
        The cross ratio, with the broadcast shape of the inputs.

    Raises
    ------
    ValueError
        For NaN or infinite values, shapes that do not broadcast, or
        coinciding points (the message names them).
    """
    names = ("a", "b", "c", "d")
    rtol = as_scalar(rtol, "rtol", positive=True)
    t = unit_size(np.stack(as_value_arrays((a, b, c, d), names), axis=-1), axis=-1)
    sep = np.stack([np.abs(t[..., i] - t[..., j]) for i, j in _PAIRS], axis=-1)
    _check_four_distinct(sep, names, rtol, "values")
    return scalar_or_array(_cross_ratio_of_coordinates(t[..., 0], t[..., 1], t[..., 2], t[..., 3]))


# ----------------------------------------------------------------- pencils of lines


def _pencil(O, points, names, rtol):
    """Cross ratio of the lines from O through four 2-D points (validated, broadcast arrays)."""
    centre, pnames = names[0], names[1:]
    stacked = unit_size(np.stack([O, *points], axis=-2), axis=(-2, -1))  # (..., 5, 2), per set
    v = [stacked[..., k, :] - stacked[..., 0, :] for k in range(1, 5)]
    norms = [np.linalg.norm(vi, axis=-1) for vi in v]
    scale = np.max(np.stack(norms, axis=-1), axis=-1)
    for vi_norm, name in zip(norms, pnames):
        at_centre = vi_norm <= rtol * scale
        if np.any(at_centre):
            raise ValueError(
                f"{name} must differ from the centre {centre} (the line {centre}{name} is undefined), "
                f"got {name} == {centre}{_where(at_centre)}"
            )
    # |sin| of the angle between two pencil lines: cross / (|a| |b|).
    sines = np.stack(
        [np.abs(_cross2(v[i], v[j])) / (norms[i] * norms[j]) for i, j in _PAIRS], axis=-1
    )
    line_names = tuple(centre + n for n in pnames)
    _check_distinct(sines, 1.0, line_names, rtol, what="lines")
    # sin(AOC) sin(BOD) / (sin(BOC) sin(AOD)); the norms cancel, and so does the
    # sign of each vector, so A..D may lie on either side of O.
    a, b, c, d = v
    return _cross2(a, c) * _cross2(b, d) / (_cross2(b, c) * _cross2(a, d))


def pencil_cross_ratio(O, A, B, C, D, rtol=DEFAULT_RTOL):
    """Cross ratio of the four lines OA, OB, OC, OD through the centre O.

    Computed from signed angles as
    ``sin(AOC) sin(BOD) / (sin(BOC) sin(AOD))``, where XOY is the signed angle
    from line OX to line OY. Any transversal (a line not through O and
    parallel to none of the four) meets the lines in four points whose
    :func:`cross_ratio` equals this value. Each point only selects its line:
    it may lie on either side of O, and A..D need not be collinear.

    Parameters
    ----------
    O, A, B, C, D : array_like, shape (..., 2)
        The centre and one point on each line. Leading axes broadcast.
    rtol : float
        A point within ``rtol`` times the largest distance ``|OX|`` of O
        counts as coinciding with O; two lines whose angle has a sine of at
        most `rtol` count as the same line.

    Returns
    -------
    float or ndarray, shape (...)

    Raises
    ------
    ValueError
        For malformed, non-finite or non-broadcastable input, a point equal to
        O, or two coinciding lines (the message names them).
    """
    names = ("O", "A", "B", "C", "D")
    rtol = as_scalar(rtol, "rtol", positive=True)
    O, A, B, C, D = as_point_arrays((O, A, B, C, D), names, dims=(2,))
    return scalar_or_array(_pencil(O, (A, B, C, D), names, rtol))


def pencil_cross_ratio_angles(t1, t2, t3, t4, rtol=DEFAULT_RTOL):
    """Cross ratio of four concurrent lines given by their direction angles.

    ``sin(t3 - t1) sin(t4 - t2) / (sin(t3 - t2) sin(t4 - t1))``: the same value
    as :func:`pencil_cross_ratio` for lines at angles t1..t4 (radians) through
    a common point. A line's angle matters only modulo pi.

    Parameters
    ----------
    t1, t2, t3, t4 : float or array_like, broadcastable shapes
        Direction angles of the lines, radians.
    rtol : float
        Two lines whose angle has a sine of at most `rtol` count as the same
        line.

    Returns
    -------
    float or ndarray

    Raises
    ------
    ValueError
        For NaN or infinite angles, shapes that do not broadcast, or two lines
        that coincide (angles equal modulo pi).
    """
    names = ("t1", "t2", "t3", "t4")
    rtol = as_scalar(rtol, "rtol", positive=True)
    t = np.stack(as_value_arrays((t1, t2, t3, t4), names), axis=-1)
    sines = np.stack([np.abs(np.sin(t[..., j] - t[..., i])) for i, j in _PAIRS], axis=-1)
    _check_distinct(sines, 1.0, names, rtol, what="lines")
    a, b, c, d = (t[..., k] for k in range(4))
    return scalar_or_array(np.sin(c - a) * np.sin(d - b) / (np.sin(c - b) * np.sin(d - a)))


def line_intersection(P1, d1, P2, d2, rtol=DEFAULT_RTOL):
    """Intersection of the 2-D lines ``P1 + s d1`` and ``P2 + t d2``.

    Parameters
    ----------
    P1, P2 : array_like, shape (..., 2)
        A point on each line.
    d1, d2 : array_like, shape (..., 2)
        Direction of each line (any nonzero length). Leading axes broadcast.
    rtol : float
        Lines whose directions make an angle with a sine of at most `rtol`
        count as parallel.

    Returns
    -------
    X : ndarray, shape (..., 2)
        The intersection points.

    Raises
    ------
    ValueError
        For malformed or non-finite input, a zero direction, or parallel
        (including coincident) lines, which have no single intersection.
    """
    names = ("P1", "d1", "P2", "d2")
    rtol = as_scalar(rtol, "rtol", positive=True)
    P1, d1, P2, d2 = as_point_arrays((P1, d1, P2, d2), names, dims=(2,))
    # Only a direction's orientation matters: unit-size components keep the products below finite.
    d1, d2 = unit_size(d1, axis=-1), unit_size(d2, axis=-1)
    n1, n2 = np.linalg.norm(d1, axis=-1), np.linalg.norm(d2, axis=-1)
    for n, name in ((n1, "d1"), (n2, "d2")):
        if np.any(n == 0):
            raise ValueError(f"{name} must be a nonzero direction, got a zero vector{_where(n == 0)}")
    det = _cross2(d1, d2)
    parallel = np.abs(det) <= rtol * n1 * n2
    if np.any(parallel):
        raise ValueError(
            f"d1 and d2 must not be parallel (parallel lines do not meet in a single point), got "
            f"|d1 x d2| <= {rtol:g} |d1| |d2|{_where(parallel)}"
        )
    # Cramer's rule for P1 + s d1 = P2 + t d2.
    s = _cross2(P2 - P1, d2) / det
    return check_result(P1 + s[..., None] * d1, "P1 and P2", "the intersection")


# ----------------------------------------------------------------- five points of a conic (Chasles)


def conic_cross_ratio(P, A, B, C, D, conic=None, rtol=DEFAULT_RTOL):
    """Cross ratio of the pencil PA, PB, PC, PD for five points of a conic (Chasles).

    Chasles' theorem: if A, B, C, D are distinct points of a non-singular
    conic, this value is the same for every further point P of the conic. It
    is :func:`pencil_cross_ratio` with centre P.

    Parameters
    ----------
    P : array_like, shape (..., 2)
        Centre of the pencil; may be batched to evaluate many P at once.
    A, B, C, D : array_like, shape (..., 2)
        The four points. Leading axes broadcast.
    conic : array_like, shape (3, 3), optional
        If given, the function first checks that the conic is non-degenerate
        and that P, A, B, C, D all lie on it (:func:`camtheory.conics.is_on_conic` with
        `rtol`). Without it the cross ratio is just computed.
    rtol : float
        Relative tolerance for coincidence, collinearity, conic membership and
        degeneracy.

    Returns
    -------
    float or ndarray, shape (...)

    Raises
    ------
    ValueError
        For malformed or non-finite input, P equal to one of A..D, two of
        A..D coinciding, or -- when `conic` is given -- a degenerate conic or
        a point not on it.
    """
    names = ("P", "A", "B", "C", "D")
    rtol = as_scalar(rtol, "rtol", positive=True)
    pts = as_point_arrays((P, A, B, C, D), names, dims=(2,))
    stacked = np.stack(pts, axis=-2)  # (..., 5, 2)
    unit = unit_size(stacked, axis=(-2, -1))  # so that the distances below cannot underflow
    spread = np.ptp(unit, axis=-2).max(axis=-1)  # per set; 0 only if all five coincide
    for i in range(5):
        for j in range(i + 1, 5):
            same = np.linalg.norm(unit[..., i, :] - unit[..., j, :], axis=-1) <= rtol * spread
            if np.any(same):
                raise ValueError(
                    f"{names[i]} and {names[j]} must be distinct points of the conic, "
                    f"got {names[i]} == {names[j]}{_where(same)}"
                )
    if conic is not None:
        Cm = unit_size(as_conic(conic, "conic"), axis=None)
        flat = stacked.reshape(-1, 2)
        degeneracy = _degeneracy(Cm, flat)
        if degeneracy <= rtol:
            raise ValueError(
                f"conic must be non-degenerate (Chasles' theorem needs a non-singular conic), got "
                f"smallest/largest singular value {degeneracy:.3g} in normalised coordinates"
            )
        for p, name in zip(pts, names):
            off = ~is_on_conic(Cm, p, rtol=rtol)
            if np.any(off):
                raise ValueError(
                    f"{name} must lie on conic, got a distance of "
                    f"{float(np.max(conic_residual(Cm, p))):.3g} from it{_where(off)}"
                )
    return scalar_or_array(_pencil(pts[0], pts[1:], names, rtol))


def _degeneracy(C, pts):
    """sigma_min / sigma_max of C in coordinates normalised by `pts`: 0 for a line pair or double line."""
    T = hartley_normalization(pts)
    Tinv = np.linalg.inv(T)
    s = np.linalg.svd(Tinv.T @ C @ Tinv, compute_uv=False)
    return s[-1] / s[0]


def inscribed_cross_ratio(theta):
    """Cross ratio of the pencil from any fifth point of a circle to the points at angles `theta`.

    By the inscribed angle theorem the angle between two pencil lines is half
    the arc between their points, so the cross ratio (Chasles' constant of
    the circle, :func:`conic_cross_ratio`) is
    ``sin((c-a)/2) sin((d-b)/2) / (sin((c-b)/2) sin((d-a)/2))``.

    Parameters
    ----------
    theta : array_like, shape (4,)
        Polar angles ``(a, b, c, d)`` of A, B, C, D about the circle's centre, radians.

    Returns
    -------
    float
    """
    a, b, c, d = as_array(theta, "theta", (4,), allow_batch=False)
    s = lambda x: np.sin(x / 2)  # noqa: E731
    return float(s(c - a) * s(d - b) / (s(c - b) * s(d - a)))
