"""The depth rules shared by every projection of the package.

A point with ``zc = 0`` lies on the camera plane: its image is at infinity and
a ValueError is raised. A point with ``zc < 0`` lies behind the camera: it is
projected anyway (the formula is well defined) and announced by a
:class:`BehindCameraWarning`, unless the caller asks for the ``in_front`` mask
with ``return_mask=True`` (which must be a bool). :mod:`camtheory.frames`
states these rules for the reader (chapter 2); :mod:`camtheory.pinhole`,
:mod:`camtheory.frames` and :mod:`camtheory.camera` apply them through the
functions here, so the error and the warning read the same everywhere.
"""

import warnings

import numpy as np

from camtheory._validate import as_flag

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


def screen_depths(zc, tol, return_mask, stacklevel, name="X"):
    """Apply the package's depth rules to the denominators of a projection.

    Parameters
    ----------
    zc : ndarray, shape (N,)
        Depths (or any positive multiple of them, such as lambda).
    tol : float or ndarray, shape (N,)
        Depths with ``|zc| <= tol`` count as zero; per point
        (``ZERO_DEPTH_RTOL`` times that point's scale), or one bound that
        is known to lie below every depth.
    return_mask : bool
        If True return the ``in_front`` mask instead of warning.
    stacklevel : int
        1 points a warning at the function calling this one, 2 at its caller.
    name : str
        The points' argument name, for the error message.

    Returns
    -------
    in_front : ndarray of bool, shape (N,), or None
        ``zc > 0``; None when `return_mask` is False.

    Raises
    ------
    ValueError
        If any depth is zero to within `tol`.
    """
    # Common case, every point clearly in front of a single bound: one reduction and no
    # full-size temporaries. (A NaN compares False and takes the full path.)
    if np.ndim(tol) == 0 and zc.size and float(zc.min()) > tol and not as_flag(return_mask, "return_mask"):
        return None
    n_zero = int(np.count_nonzero(np.abs(zc) <= tol))
    if n_zero:
        raise on_camera_plane(name, n_zero, zc.size)
    return report_in_front(zc > 0, return_mask, stacklevel + 1)


def on_camera_plane(name, n_zero, n):
    """The error for points with zc = 0, the same wherever it is raised."""
    return ValueError(
        f"{name} must not lie on the camera plane zc = 0 (the image is at infinity), got {n_zero} of {n} "
        f"point(s) on it (|zc| <= {ZERO_DEPTH_RTOL:g} times the point's own scale)"
    )


def report_in_front(in_front, return_mask, stacklevel):
    """Return the mask if asked for, else warn when some points are not in front (see :func:`screen_depths`)."""
    if as_flag(return_mask, "return_mask"):
        return in_front
    n_behind = int(in_front.size - np.count_nonzero(in_front))
    if n_behind:
        warnings.warn(
            f"{n_behind} of {in_front.size} point(s) lie behind the camera (zc <= 0); they were projected "
            "anyway. Pass return_mask=True to get the in_front mask instead of this warning.",
            BehindCameraWarning,
            stacklevel=stacklevel + 1,
        )
    return None
