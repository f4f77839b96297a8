"""The depth rules shared by every projection of the package.

A point with ``zc = 0`` lies on the camera plane: its image is at infinity and
a ValueError is raised. A point with ``zc < 0`` lies behind the camera: it is
projected anyway (the formula is well defined) and announced by a
:class:`BehindCameraWarning`, unless the caller asks for the ``in_front`` mask
with ``return_mask=True``. :mod:`camtheory.frames` states these rules for the
reader (chapter 2); :mod:`camtheory.pinhole`, :mod:`camtheory.frames` and
:mod:`camtheory.camera` apply them through the functions here, so the error
and the warning read the same everywhere. The callers have checked their
arguments (``return_mask`` is a bool); nothing here checks them again.
"""

import os
import sys
import warnings

import numpy as np

#: The folder of the package: a warning points at the first frame outside it, the caller's line.
_PACKAGE = os.path.dirname(__file__) + os.sep

#: A depth counts as zero when ``|zc| <= ZERO_DEPTH_RTOL * scale``, where
#: ``scale`` bounds the magnitudes that entered that point's ``zc`` (its own
#: coordinates, never the rest of the batch, so a point's fate does not depend
#: on the points projected with it). At that size the rounding error of ``zc``
#: (about 1e-16 * scale) is no longer negligible and the image coordinate, of
#: order ``f / ZERO_DEPTH_RTOL``, means nothing.
ZERO_DEPTH_RTOL = 1e-12


class BehindCameraWarning(UserWarning):
    """Some points lie behind the camera (``zc < 0``).

    They were projected anyway: the central projection sends them through
    the centre to the image plane, where they land point-reflected, and no
    real camera would see them. Ask for ``return_mask=True`` to get the
    ``in_front`` mask instead of this warning.
    """


BehindCameraWarning.__module__ = "camtheory.frames"  # where readers meet it (chapter 2, the API page)


def screen_linear_depths(d, X, row, xmax, return_mask, zero_has_image=False):
    """The depth rules for depths of the linear form ``d = row (X, 1)`` of the points X (N, 3), ``max |X| = xmax``.

    A depth counts as zero within ``ZERO_DEPTH_RTOL`` times the size of the
    terms summed into it, ``|row[:3]| . |X| + |row[3]|``. That point's own
    tolerance is computed only when some ``|d|`` falls under the bound of the
    whole batch (xmax for every coordinate): otherwise no point can fall under
    its own. A zero depth raises (the point has no image) unless
    `zero_has_image` (a linear model divides by a constant, not by d), and then
    counts as not in front. Returns what :func:`screen_depths` returns.
    """
    tol = ZERO_DEPTH_RTOL * (float(np.abs(row[:3]).sum()) * xmax + abs(float(row[3])))
    if float(d.min()) > tol and not return_mask:  # the common case: one reduction
        return None
    if np.any(np.abs(d) <= tol):
        tol = ZERO_DEPTH_RTOL * (np.abs(X) @ np.abs(row[:3]) + abs(float(row[3])))
    return d > tol if zero_has_image else screen_depths(d, tol, return_mask)


def screen_depths(zc, tol, return_mask, name="X"):
    """Apply the zero-depth rule to the denominators of a projection, and say which points lie in front.

    Parameters
    ----------
    zc : ndarray, shape (N,)
        Depths (or any positive multiple of them, such as lambda).
    tol : float or ndarray, shape (N,)
        Depths with ``|zc| <= tol`` count as zero; per point
        (``ZERO_DEPTH_RTOL`` times that point's scale), or one bound that
        is known to lie below every depth.
    return_mask : bool
        Whether the caller wants the mask (otherwise None may stand for
        "every point in front").
    name : str
        The points' argument name, for the error message.

    Returns
    -------
    in_front : ndarray of bool, shape (N,), or None
        ``zc > 0``; None when `return_mask` is False and every depth clears a
        single bound. :func:`report_in_front` turns it into the caller's mask
        or warning.

    Raises
    ------
    ValueError
        If any depth is zero to within `tol`.
    """
    # Common case, every point clearly in front of a single bound: one reduction and no
    # full-size temporary. (A NaN compares False and takes the full path.)
    if np.ndim(tol) == 0 and zc.size and float(zc.min()) > tol and not return_mask:
        return None
    n_zero = int(np.count_nonzero(np.abs(zc) <= tol))
    if n_zero:
        raise ValueError(
            f"{name} must not lie on the camera plane zc = 0 (the image is at infinity), got {n_zero} of "
            f"{zc.size} point(s) on it (|zc| <= {ZERO_DEPTH_RTOL:g} times the point's own scale)"
        )
    return zc > tol


def report_in_front(in_front, return_mask):
    """The ``in_front`` mask if the caller asked for it; otherwise a warning for the points not in front.

    `in_front` is a boolean array, or None for "every point in front" (from
    :func:`screen_depths`). The warning points at the caller's line: the
    first frame of the call stack outside camtheory, however many of the
    package's functions the points went through.
    """
    if return_mask:
        return in_front
    if in_front is None:
        return None
    n_behind = int(in_front.size - np.count_nonzero(in_front))
    if n_behind:
        warnings.warn(
            f"{n_behind} of {in_front.size} point(s) lie behind the camera (zc <= 0); they were projected "
            "anyway. Pass return_mask=True to get the in_front mask instead of this warning.",
            BehindCameraWarning,
            stacklevel=_caller_level(),
        )
    return None


def _caller_level():
    """The ``stacklevel`` of a warning issued by this module's caller that names the first frame outside camtheory."""
    frame, level = sys._getframe(1), 1
    while frame is not None and frame.f_code.co_filename.startswith(_PACKAGE):
        frame, level = frame.f_back, level + 1
    return level
