"""Chapter 2: the four frames of the projection process (eqs. 1-4).

A point travels through four frames on its way to a pixel:

1. object frame, ``X = (x, y, z)``;
2. camera frame, ``Xc = R X + T`` (eq. 1, written out in eq. 2); the camera
   looks along +zc;
3. image frame, ``u = f xc / zc``, ``v = f yc / zc`` (eq. 3, the
   computer-vision model with the image plane in front of the centre);
4. row-column frame, ``c = sx u + c0``, ``r = sy v + r0`` (eq. 4), with ``c``
   the column and ``r`` the row, in pixels.

Chaining the four gives the collinearity equations. :func:`collinearity`
writes them out entry by entry, independently of the matrix form ``P = W M``
of :mod:`camtheory.camera`, so that each can check the other (their symbolic
derivation is ``camtheory.symbolic.collinearity``). :func:`look_at` gives
the pose ``(R, T)`` of a camera placed at a point and aimed at another.

Depth conventions shared by every projection in the package: a point with
``zc = 0`` lies on the camera plane, its image is at infinity and a
ValueError is raised; a point with ``zc < 0`` lies behind the camera, it is
projected anyway (the formula is well defined) and announced by a
:class:`BehindCameraWarning`, unless the caller asks for the ``in_front``
mask with ``return_mask=True`` (which must be a bool). Every projection
applies these rules through one private module, ``camtheory._depth``.

Point arrays must hold at least one point: an empty ``(0, 3)`` array raises
ValueError, in every module of the numeric core, rather than returning an
empty result that hides a mistake upstream.
"""

import numpy as np

from camtheory import _depth
from camtheory._depth import BehindCameraWarning, report_in_front, screen_depths, screen_linear_depths
from camtheory._numeric import LARGE, exponent
from camtheory._validate import as_array, as_flag, as_interior, as_points, as_pose, as_scalar, check_result

__all__ = [
    "BehindCameraWarning",
    "ZERO_DEPTH_RTOL",
    "object_to_camera",
    "camera_to_image",
    "image_to_pixel",
    "pixel_to_image",
    "collinearity",
    "look_at",
]

#: A depth counts as zero when ``|zc| <= ZERO_DEPTH_RTOL * scale``, where
#: ``scale`` bounds the magnitudes that entered that point's ``zc`` (its own
#: coordinates, never the rest of the batch); see the module docstring.
ZERO_DEPTH_RTOL = _depth.ZERO_DEPTH_RTOL


def object_to_camera(X, R, T, *, check=True):
    """Transform object-frame points to the camera frame, ``Xc = R X + T`` (eq. 1).

    Parameters
    ----------
    X : array_like, shape (N, 3) or (3,)
        Points in the object frame.
    R : array_like, shape (3, 3)
        Rotation matrix (orthonormal, determinant +1) of the object frame
        relative to the camera frame.
    T : array_like, shape (3,)
        Translation ``(tx, ty, tz)``: the object-frame origin in camera coordinates.
    check : bool
        Validate the arguments (the default). False is for a caller that has
        (:meth:`camtheory.camera.Camera.to_camera`): X is then a float array
        of shape (N, 3), R and T float arrays, used as given.

    Returns
    -------
    Xc : ndarray, shape (N, 3)
        Points ``(xc, yc, zc)`` in the camera frame.
    """
    if check:
        X = as_points(X, "X")
        R, T = as_pose(R, T)
    # Row-vector form of R X + T for a stack of points.
    return check_result(X @ R.T + T, "X", "R X + T")


def camera_to_image(Xc, f, return_mask=False):
    """Project camera-frame points onto the image plane (eq. 3).

    ``u = f xc / zc`` and ``v = f yc / zc``, i.e. ``Xc = lambda (u, v, f)``
    with ``lambda = zc / f``.

    Parameters
    ----------
    Xc : array_like, shape (N, 3) or (3,)
        Points in the camera frame; the camera looks along +zc.
    f : float
        Image distance (nonzero). A negative f gives the inverted image of
        the physical pinhole, ``u = -|f| xc / zc``.
    return_mask : bool
        If True, return ``(U, in_front)`` and do not warn about points
        behind the camera.

    Returns
    -------
    U : ndarray, shape (N, 2)
        Image-plane coordinates ``(u, v)``, in the units of f.
    in_front : ndarray of bool, shape (N,)
        ``zc > 0``; only when `return_mask` is True.

    Raises
    ------
    ValueError
        For bad input, or if a point lies on the camera plane
        (``|zc| <= ZERO_DEPTH_RTOL * max(|xc|, |yc|, |zc|)`` of that point).

    Warns
    -----
    BehindCameraWarning
        If some ``zc < 0`` and `return_mask` is False.
    """
    Xc = as_points(Xc, "Xc")
    f = as_scalar(f, "f", nonzero=True)
    return_mask = as_flag(return_mask, "return_mask")
    zc = Xc[:, 2]
    scale = np.abs(Xc).max(axis=1)  # per point
    in_front = screen_depths(zc, ZERO_DEPTH_RTOL * scale, return_mask, name="Xc")
    # xc / zc first: it is bounded by 1 / ZERO_DEPTH_RTOL, whereas f / zc alone may overflow.
    U = check_result(f * (Xc[:, :2] / zc[:, None]), "f", "f xc / zc")
    in_front = report_in_front(in_front, return_mask)
    return (U, in_front) if return_mask else U


def _pixel_parameters(sx, sy, c0, r0):
    return (
        as_scalar(sx, "sx", nonzero=True),
        as_scalar(sy, "sy", nonzero=True),
        as_scalar(c0, "c0"),
        as_scalar(r0, "r0"),
    )


def image_to_pixel(U, sx, sy, c0, r0):
    """Digitise image-plane points into the row-column frame (eq. 4).

    ``c = sx u + c0`` (column) and ``r = sy v + r0`` (row).

    Parameters
    ----------
    U : array_like, shape (N, 2) or (2,)
        Image-plane points ``(u, v)``.
    sx, sy : float
        Nonzero scale factors, pixels per unit of u and v (e.g. pixels/mm).
    c0, r0 : float
        Principal point, in pixels, in the row-column frame.

    Returns
    -------
    p : ndarray, shape (N, 2)
        Pixel coordinates ``(c, r)``.
    """
    U = as_points(U, "U", dim=2)
    sx, sy, c0, r0 = _pixel_parameters(sx, sy, c0, r0)
    return check_result(U * np.array([sx, sy]) + np.array([c0, r0]), "U", "sx u + c0")


def pixel_to_image(p, sx, sy, c0, r0):
    """Invert eq. 4: ``u = (c - c0) / sx`` and ``v = (r - r0) / sy``.

    Parameters
    ----------
    p : array_like, shape (N, 2) or (2,)
        Pixel coordinates ``(c, r)``.
    sx, sy : float
        Nonzero scale factors, pixels per unit of u and v.
    c0, r0 : float
        Principal point, in pixels.

    Returns
    -------
    U : ndarray, shape (N, 2)
        Image-plane points ``(u, v)``.
    """
    p = as_points(p, "p", dim=2)
    sx, sy, c0, r0 = _pixel_parameters(sx, sy, c0, r0)
    return check_result((p - np.array([c0, r0])) / np.array([sx, sy]), "p", "(c - c0) / sx")


def collinearity(X, f, sx, sy, c0, r0, R, T, return_mask=False):
    """Project object points to pixels with the collinearity equations.

    Eqs. 1-4 combined and written out entry by entry::

        c = sx f (r11 x + r12 y + r13 z + tx) / (r31 x + r32 y + r33 z + tz) + c0
        r = sy f (r21 x + r22 y + r23 z + ty) / (r31 x + r32 y + r33 z + tz) + r0

    This deliberately avoids matrix products so that it is an independent
    implementation of ``lambda (c, r, 1) = P (x, y, z, 1)`` (eq. 9).

    Parameters
    ----------
    X : array_like, shape (N, 3) or (3,)
        Points in the object frame.
    f : float
        Image distance (nonzero).
    sx, sy : float
        Nonzero scale factors, pixels per unit length.
    c0, r0 : float
        Principal point, in pixels.
    R : array_like, shape (3, 3)
        Rotation matrix.
    T : array_like, shape (3,)
        Translation ``(tx, ty, tz)``.
    return_mask : bool
        If True, return ``(p, in_front)`` and do not warn.

    Returns
    -------
    p : ndarray, shape (N, 2)
        Pixel coordinates ``(c, r)``.
    in_front : ndarray of bool, shape (N,)
        ``zc > 0``; only when `return_mask` is True.

    Raises
    ------
    ValueError
        For bad input, or if a point lies on the camera plane.

    Warns
    -----
    BehindCameraWarning
        If some ``zc < 0`` and `return_mask` is False.
    """
    X = as_points(X, "X")
    f, sx, sy, c0, r0 = as_interior(f, sx, sy, c0, r0)
    R, T = as_pose(R, T)
    return_mask = as_flag(return_mask, "return_mask")
    big = max(float(np.abs(X).max()), float(np.abs(T).max()))
    if big > LARGE:
        # Numerator and denominator are both linear in (X, T): scaling the two together (by a
        # power of two, exactly) leaves the ratio alone and keeps the sums from overflowing.
        e = exponent(big)
        X, T = np.ldexp(X, -e), np.ldexp(T, -e)
    tx, ty, tz = T
    (r11, r12, r13), (r21, r22, r23), (r31, r32, r33) = R
    x, y, z = X[:, 0], X[:, 1], X[:, 2]

    den = r31 * x + r32 * y + r33 * z + tz
    in_front = screen_linear_depths(den, X, np.append(R[2], tz), float(np.abs(X).max()), return_mask)

    c = sx * f * ((r11 * x + r12 * y + r13 * z + tx) / den) + c0
    r = sy * f * ((r21 * x + r22 * y + r23 * z + ty) / den) + r0
    p = check_result(np.stack([c, r], axis=1), "X", "the projection")
    in_front = report_in_front(in_front, return_mask)
    return (p, in_front) if return_mask else p


def look_at(eye, target, up=(0.0, 0.0, 1.0), roll=0.0):
    """Pose ``(R, T)`` of a camera at `eye` looking at `target`.

    The optical axis z_c points from eye to target; x_c is horizontal
    (perpendicular to `up`) and y_c points "down" in the picture, so that
    rows grow downwards as in an image. A `roll` then turns the camera about
    its optical axis.

    Parameters
    ----------
    eye, target : array_like, shape (3,)
        Camera centre and a point on the optical axis, object frame.
    up : array_like, shape (3,)
        A direction that should appear upwards in the image; not parallel to
        the viewing direction.
    roll : float
        Turn about the optical axis, radians (positive turns the picture
        clockwise on the screen).

    Returns
    -------
    R : ndarray, shape (3, 3)
        Rows are the camera axes x_c, y_c, z_c in object coordinates.
    T : ndarray, shape (3,)
        ``-R eye``: the object origin in the camera frame (eq. 1).

    Raises
    ------
    ValueError
        For bad input, ``eye == target``, or `up` parallel to the viewing
        direction.
    """
    eye = as_array(eye, "eye", (3,), allow_batch=False)
    target = as_array(target, "target", (3,), allow_batch=False)
    up = as_array(up, "up", (3,), allow_batch=False)
    roll = as_scalar(roll, "roll")
    z = target - eye
    if not np.linalg.norm(z) > 0:
        raise ValueError(f"eye and target must differ, got both {eye.tolist()}")
    z /= np.linalg.norm(z)
    x = np.cross(z, up)
    if np.linalg.norm(x) <= 1e-9 * np.linalg.norm(up):
        raise ValueError(f"up must not be parallel to the viewing direction, got up = {up.tolist()}")
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    R = np.array([x, y, z])
    c, s = np.cos(roll), np.sin(roll)
    R = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]) @ R
    return R, -R @ eye
