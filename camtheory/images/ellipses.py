"""Conics in images: the one ellipse of an image, detected, and the ellipse of a conic matrix.

:func:`detect_ellipse` (Canny edges and ``skimage.measure.EllipseModel``) and
:func:`ellipse_from_conic`, to compare a detected ellipse with the exact image
of a circle (:func:`camtheory.homographies.transform_conic`).
"""

from typing import NamedTuple

import numpy as np
from skimage.feature import canny
from skimage.measure import EllipseModel

from camtheory._validate import as_array, as_image, as_positive_int, as_scalar

__all__ = ["EllipseDetection", "detect_ellipse", "ellipse_from_conic"]


class EllipseDetection(NamedTuple):
    """Result of :func:`detect_ellipse`.

    Attributes
    ----------
    center : ndarray, shape (2,)
        ``(c, r)`` of the centre.
    axes : ndarray, shape (2,)
        Semi-axes ``(a, b)``, ``a >= b``, pixels.
    angle : float
        Direction of the a-axis from the c-axis towards the r-axis, radians in [0, pi).
    edges : ndarray, shape (M, 2)
        The edge pixels ``(c, r)`` the ellipse was fitted to.
    rms : float
        Root-mean-square distance of the edge pixels from the ellipse.
    """

    center: np.ndarray
    axes: np.ndarray
    angle: float
    edges: np.ndarray
    rms: float


def _canonical_ellipse(center, a, b, angle):
    if a < b:
        a, b, angle = b, a, angle + np.pi / 2
    return np.asarray(center, dtype=float), np.array([a, b], dtype=float), float(np.mod(angle, np.pi))


def detect_ellipse(image, *, sigma=2.0, low_threshold=None, high_threshold=None, min_points=20):
    """Find the one ellipse of an image: Canny edges, then a least-squares ellipse.

    ``skimage.feature.canny`` marks the edge pixels and
    ``skimage.measure.EllipseModel`` fits an ellipse to all of them
    (Halir and Flusser's direct least squares). The image should contain the
    edges of one ellipse only, e.g. a dark disk on a light plane whose border
    is outside the picture or has the plane's own grey level.

    Parameters
    ----------
    image : array_like, shape (rows, cols)
    sigma : float
        Gaussian scale of the edge detector, pixels.
    low_threshold, high_threshold : float, optional
        Canny hysteresis thresholds (scikit-image defaults if None).
    min_points : int
        Fewest edge pixels accepted.

    Returns
    -------
    EllipseDetection

    Raises
    ------
    ValueError
        For an empty, blank or non-2-D image, fewer than `min_points` edge
        pixels, or a failed fit.
    """
    img = as_image(image)
    min_points = max(5, as_positive_int(min_points, "min_points"))
    edges = canny(img, sigma=as_scalar(sigma, "sigma", positive=True),
                  low_threshold=low_threshold, high_threshold=high_threshold)
    xy = np.argwhere(edges)[:, ::-1].astype(float)
    if len(xy) < min_points:
        raise ValueError(f"found {len(xy)} edge pixels, fewer than min_points = {min_points}: no ellipse to fit")
    model = EllipseModel()
    if not model.estimate(xy):
        raise ValueError(f"the ellipse fit to {len(xy)} edge pixels failed (they do not look like an ellipse)")
    xc, yc, a, b, theta = model.params
    center, axes, angle = _canonical_ellipse((xc, yc), a, b, theta)
    rms = float(np.sqrt(np.mean(model.residuals(xy) ** 2)))
    return EllipseDetection(center, axes, angle, xy, rms)


def ellipse_from_conic(C):
    """Centre, semi-axes and angle of the ellipse ``x^T C x = 0``.

    Parameters
    ----------
    C : array_like, shape (3, 3)
        Symmetric conic matrix, any scale.

    Returns
    -------
    center : ndarray, shape (2,)
    axes : ndarray, shape (2,)
        ``(a, b)`` with ``a >= b``.
    angle : float
        Direction of the a-axis, radians in [0, pi).

    Raises
    ------
    ValueError
        If C is not symmetric, or is not a real ellipse (a hyperbola,
        parabola, degenerate or imaginary conic).
    """
    C = as_array(C, "C", (3, 3), allow_batch=False)
    size = np.abs(C).max()
    if size == 0 or np.abs(C - C.T).max() > 1e-9 * size:
        raise ValueError(f"C must be a nonzero symmetric matrix, got {C.tolist()}")
    C = 0.5 * (C + C.T) / size
    Q = C[:2, :2]
    if not np.linalg.det(Q) > 0:
        raise ValueError(f"C is not an ellipse: det of its quadratic part is {np.linalg.det(Q):.3g} <= 0")
    center = -np.linalg.solve(Q, C[:2, 2])
    k = float(C[2, 2] + C[:2, 2] @ center)  # value of x^T C x at the centre
    lam, V = np.linalg.eigh(Q)
    if not k * lam[0] < 0:
        raise ValueError("C is not a real ellipse: it is imaginary or degenerate (a single point)")
    semi = np.sqrt(-k / lam)  # the smaller eigenvalue gives the larger axis
    angle = np.arctan2(V[1, 0], V[0, 0])
    return _canonical_ellipse(center, semi[0], semi[1], angle)
