"""Chapter 1: the pinhole camera and the thin lens.

Two image-plane models share one centre of projection at the origin of the
camera frame, with the optical axis along +zc:

* ``"virtual"`` -- the computer-vision model. The image plane sits at
  ``zc = +f``, in front of the centre, and the image is upright::

      u = f xc / zc,   v = f yc / zc

* ``"physical"`` -- the real pinhole box. The image plane sits at
  ``zc = -f``, behind the centre, and the image is inverted::

      u = -f xc / zc,  v = -f yc / zc

Both are the same central projection; they differ only by the sign of (u, v).

Here ``f`` is the *image distance* (centre to image plane). For a lens it is
not the focal length, but the thin-lens equation ``1/f_lens = 1/zo + 1/zi``
shows it approaches the focal length as the object recedes; the thin-lens
helpers below quantify how close.
"""

import numpy as np

from camtheory._depth import ZERO_DEPTH_RTOL, report_in_front, screen_depths
from camtheory._numeric import exponent, scalar_or_array
from camtheory._validate import as_flag, as_float_array, as_points, as_scalar, check_finite, check_result

__all__ = [
    "IMAGE_PLANE_MODELS",
    "image_plane_point",
    "thin_lens_image_distance",
    "thin_lens_object_distance",
    "image_distance_excess",
]

#: The two image-plane models accepted by :func:`image_plane_point` (not to be confused with
#: the projection models of :data:`camtheory.camera.MODELS`).
IMAGE_PLANE_MODELS = ("virtual", "physical")

#: The former name of :data:`IMAGE_PLANE_MODELS`, kept so that old code still imports.
MODELS = IMAGE_PLANE_MODELS


def image_plane_point(Xc, f, model="virtual", return_mask=False):
    """Project camera-frame points onto the image plane of a pinhole camera.

    Parameters
    ----------
    Xc : array_like, shape (N, 3) or (3,)
        Points ``(xc, yc, zc)`` in the camera frame; the camera looks along +zc.
    f : float
        Image distance, the distance from the centre of projection to the
        image plane. Must be positive.
    model : {"virtual", "physical"}
        One of :data:`IMAGE_PLANE_MODELS`.
        ``"virtual"``: image plane in front of the centre, ``u = f xc / zc``.
        ``"physical"``: image plane behind the centre (inverted image),
        ``u = -f xc / zc``.
    return_mask : bool
        If True, also return the boolean ``in_front`` mask (``zc > 0``) and do
        not warn about points behind the camera.

    Returns
    -------
    U : ndarray, shape (N, 2)
        Image-plane coordinates ``(u, v)``, in the units of `f`.
    in_front : ndarray of bool, shape (N,)
        Only if `return_mask` is True: ``zc > 0`` for each point.

    Raises
    ------
    ValueError
        If `Xc` is not (N, 3) or (3,) and finite, `f` is not positive, `model`
        is unknown, or any point lies on the camera plane ``zc = 0`` (its
        image is at infinity). As everywhere in the package, a depth counts
        as zero when ``|zc| <= ZERO_DEPTH_RTOL * max(|xc|, |yc|, |zc|)`` of that point
        (:data:`camtheory.frames.ZERO_DEPTH_RTOL`).

    Warns
    -----
    camtheory.frames.BehindCameraWarning
        If some points have ``zc < 0`` and `return_mask` is False (the same
        warning as every other projection of the package). They are
        still projected (through the centre, onto the same plane) so the
        caller can decide what to do with them.
    """
    Xc = as_points(Xc, "Xc", dim=3)
    f = as_scalar(f, "f", positive=True)
    return_mask = as_flag(return_mask, "return_mask")
    if not isinstance(model, str) or model not in IMAGE_PLANE_MODELS:
        raise ValueError(f"model must be one of {IMAGE_PLANE_MODELS}, got {model!r}")
    zc = Xc[:, 2]
    # Per-point relative test, the same as in every projection: below it zc is rounding noise.
    in_front = screen_depths(zc, ZERO_DEPTH_RTOL * np.abs(Xc).max(axis=1), return_mask, name="Xc")
    sign = 1.0 if model == "virtual" else -1.0
    # xc / zc first: it is bounded by 1 / ZERO_DEPTH_RTOL, whereas f * xc alone may overflow.
    U = check_result(sign * f * (Xc[:, :2] / zc[:, None]), "f", "f xc / zc")
    in_front = report_in_front(in_front, return_mask)
    return (U, in_front) if return_mask else U


def _as_distances(z, name):
    """Return `z` as a finite float array (any shape) for the vectorised lens formulas."""
    return check_finite(as_float_array(z, name), name)


def _lens_map(f, z, name, what):
    """``f z / (z - f)``, the thin-lens map in either direction, without overflow or underflow.

    The formula is homogeneous of degree 1 in (f, z), so both are first divided
    by the power of two nearest f. That is exact, keeps the rounding of the
    plain formula, and stops ``f z`` overflowing (f = 1e200, z = 1e300) or
    underflowing to 0 (f = 1e-200, z = 2e-200).
    """
    e = exponent(f)
    fk = np.ldexp(f, -e)
    with np.errstate(over="ignore", invalid="ignore"):
        zk = np.ldexp(z, -e)
        out = np.ldexp(fk * zk / (zk - fk), e)
    # z / f beyond float64: the other distance equals f to rounding.
    out = np.where(np.isinf(zk), f, out)
    return check_result(out, name, what)


def _check_object_distance(f, zo):
    if np.any(zo <= 0):
        bad = int(np.count_nonzero(zo <= 0))
        raise ValueError(
            f"zo must be positive (a real object in front of the lens), got {bad} value(s) <= 0, "
            f"minimum {float(np.min(zo))}"
        )
    at_focus = int(np.count_nonzero(zo == f))
    if at_focus:
        raise ValueError(
            f"zo must differ from the focal length f = {f} (an object in the focal plane "
            f"images at infinity), got {at_focus} value(s) equal to f"
        )


def thin_lens_image_distance(f, zo):
    """Image distance of a thin lens, from ``1/f = 1/zo + 1/zi``.

    ``zi = f zo / (zo - f)``.

    Parameters
    ----------
    f : float
        Focal length of the lens, positive.
    zo : float or array_like, any shape
        Object distances (from the lens), positive.

    Returns
    -------
    zi : float or ndarray, same shape as `zo`
        Image distances. For ``zo > f`` the image is real, behind the lens,
        and ``zi > f``; ``zi`` decreases towards ``f`` as ``zo`` grows. For
        ``zo < f`` the image is virtual, on the object's side of the lens,
        and ``zi`` is negative.

    Raises
    ------
    ValueError
        If `f` is not positive, `zo` is not finite and positive, or any
        ``zo == f`` (the image is at infinity).
    """
    f = as_scalar(f, "f", positive=True)
    zo = _as_distances(zo, "zo")
    _check_object_distance(f, zo)
    return scalar_or_array(_lens_map(f, zo, "zo", "the image distance"))


def thin_lens_object_distance(f, zi):
    """Object distance that a thin lens images at distance `zi`.

    The inverse of :func:`thin_lens_image_distance`: ``zo = f zi / (zi - f)``.

    Parameters
    ----------
    f : float
        Focal length of the lens, positive.
    zi : float or array_like, any shape
        Image distances: ``zi > f`` for a real image, ``zi < 0`` for a
        virtual image.

    Returns
    -------
    zo : float or ndarray, same shape as `zi`
        Object distances, positive.

    Raises
    ------
    ValueError
        If `f` is not positive, `zi` is not finite, any ``zi == f`` (the
        object is at infinity), or any ``0 <= zi < f``: no real object forms
        an image there (it would need a virtual object, ``zo <= 0``).
    """
    f = as_scalar(f, "f", positive=True)
    zi = _as_distances(zi, "zi")
    at_focus = int(np.count_nonzero(zi == f))
    if at_focus:
        raise ValueError(
            f"zi must differ from the focal length f = {f} (that image belongs to an object "
            f"at infinity), got {at_focus} value(s) equal to f"
        )
    # zi in [0, f) corresponds to zo <= 0: no real object.
    no_object = (zi >= 0) & (zi < f)
    if np.any(no_object):
        raise ValueError(
            f"zi must be > f = {f} (real image) or < 0 (virtual image), got "
            f"{int(np.count_nonzero(no_object))} value(s) in [0, f)"
        )
    return scalar_or_array(_lens_map(f, zi, "zi", "the object distance"))


def image_distance_excess(f, zo):
    """Relative excess of the image distance over the focal length.

    ``(zi - f) / f = f / (zo - f)``, which is close to ``f / zo`` for far
    objects: the image distance of the pinhole model equals the focal
    length to within this fraction. For example an object at ``zo = 100 f``
    gives an excess of about 1 %.

    Parameters
    ----------
    f : float
        Focal length of the lens, positive.
    zo : float or array_like, any shape
        Object distances, positive.

    Returns
    -------
    excess : float or ndarray, same shape as `zo`
        ``(zi - f) / f``; positive for ``zo > f``, below -1 for ``zo < f``
        (virtual image).

    Raises
    ------
    ValueError
        As :func:`thin_lens_image_distance`.
    """
    f = as_scalar(f, "f", positive=True)
    zo = _as_distances(zo, "zo")
    _check_object_distance(f, zo)
    # f / (zo - f) rather than (zi - f) / f: no cancellation for large zo.
    return scalar_or_array(f / (zo - f))
