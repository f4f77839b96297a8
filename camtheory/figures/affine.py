"""Figures of chapter 5: the affine camera and non-perspective cameras (eqs. 16-17).

* :func:`error_field_figure` -- the error of the affine camera of eq. 17 and
  of para-perspective (the first-order Taylor expansion) over the image, as
  arrows coloured by their length.
* :func:`error_vs_distance_figure` -- how the largest error falls as the
  object recedes at a fixed viewing direction: first order for eq. 17,
  second order for the Taylor expansion and for a least-squares affine fit
  (:meth:`camtheory.affine.AffineCamera.fit`).
"""

import numpy as np
from matplotlib.ticker import NullFormatter

from camtheory._validate import as_scalar

from ._objects import default_camera, lattice
from ._style import COLORS, ERROR_CMAP, FIG_WIDTH, label, new_figure, style


def tilted_grid(n=9, size=2.4, tilt=1.0):
    """A square grid of points on a plane through the object origin, tilted about x by `tilt` radians.

    Returns
    -------
    ndarray, shape (n * n, 3)
        Object-frame points; the plane's depth varies along its y direction.
    """
    tilt = as_scalar(tilt, "tilt")
    s = np.linspace(-size / 2, size / 2, int(n))
    a, b = np.meshgrid(s, s, indexing="xy")
    return np.column_stack([a.ravel(), b.ravel() * np.cos(tilt), b.ravel() * np.sin(tilt)])


def error_field_camera(zbar=4.0, offset=(0.15, 0.05)):
    """The camera of the error-field figure: default interior parameters, R = I, centroid at ``(offset * zbar, zbar)``."""
    zbar = as_scalar(zbar, "zbar", positive=True)
    return default_camera(T=(offset[0] * zbar, offset[1] * zbar, zbar), omega=0.0, phi=0.0, kappa=0.0)


def model_errors(cam, X):
    """Pixel errors of eq. 17 and of para-perspective against full perspective.

    Parameters
    ----------
    cam : camtheory.camera.Camera
    X : array_like, shape (N, 3)
        Object points; their centroid is the reference point of both models.

    Returns
    -------
    p : ndarray, shape (N, 2)
        Full perspective pixels.
    d_affine, d_para : ndarray, shape (N, 2)
        ``p_model - p`` for eq. 17 and for para-perspective.
    """
    p = cam.project(X)
    return p, cam.project(X, "affine") - p, cam.project(X, "paraperspective") - p


def error_field_figure(zbar=5.0, offset=(0.22, 0.12), n=9, size=1.6, tilt=0.8):
    """The error field of the affine camera (eq. 17) and of para-perspective over the image.

    A grid on a plane tilted away from the camera (its depth spans about
    ``size * sin(tilt)``) is imaged by full perspective. At each grid point
    an arrow goes from the true pixel to the model's pixel, magnified by the
    same factor in both panels (given in the title), and the colour gives the
    error length in pixels (shared scale). The axes show the part of the
    image around the grid and the principal point.
    Eq. 17 replaces every depth by the centroid's: its error grows linearly
    with the depth offset and the distance from the principal point.
    Para-perspective is exact to first order around the centroid; its error
    is second order, smaller over most of the grid and largest at the near
    and far edges.

    Returns
    -------
    matplotlib.figure.Figure
        Two image axes with one quiver each, and a colour bar.
    """
    cam = error_field_camera(zbar, offset)
    X = tilted_grid(n, size, tilt)
    p, d_aff, d_para = model_errors(cam, X)
    e_aff, e_para = np.linalg.norm(d_aff, axis=1), np.linalg.norm(d_para, axis=1)
    vmax = float(e_aff.max())
    # One magnification for both panels, so that arrow lengths compare: the largest eq. 17 arrow is ~50 px long.
    gain = max(1.0, round(50.0 / max(vmax, 1e-12)))
    # Show the part of the image that holds the grid and the principal point, not the whole empty sensor.
    pts = np.vstack([p, p + gain * d_aff, p + gain * d_para, [[cam.c0, cam.r0]]])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.08 * (hi - lo).max()
    with style():
        fig, axes = new_figure(1, 2, width=FIG_WIDTH, height=3.47)
        for ax, d, e, name in ((axes[0], d_aff, e_aff, "affine camera of the centroid"), (axes[1], d_para, e_para, "para-perspective")):
            q = ax.quiver(p[:, 0], p[:, 1], d[:, 0], d[:, 1], e, cmap=ERROR_CMAP, clim=(0, vmax), angles="xy",
                          scale_units="xy", scale=1.0 / gain, width=0.006)
            ax.plot(p[:, 0], p[:, 1], ".", color="black", ms=2)
            ax.plot(cam.c0, cam.r0, "+", color=COLORS["image"], ms=12, mew=2)
            ax.set_xlim(lo[0] - pad, hi[0] + pad)
            ax.set_ylim(hi[1] + pad, lo[1] - pad)  # rows grow downwards
            ax.set_aspect("equal")
            label(ax, "c (px)", "r (px)", f"{name}: max {e.max():.1f} px")
            ax.title.set_fontsize(10)
        fig.colorbar(q, ax=axes, label="error (px)", shrink=0.9)
        fig.suptitle(f"Error arrows magnified {gain:g} times (same in both panels)", fontsize=11)
    return fig


def distance_errors(zbars, offset=(0.15, 0.1), size=1.0, n=4):
    """Largest pixel errors of eq. 17, para-perspective and a fitted affine camera, per distance.

    The object (a lattice filling a cube of side `size`, turned so its
    depth varies) keeps its direction from the camera, ``offset``, while its
    centroid depth takes each value in `zbars`.

    Returns
    -------
    affine, para, fit : ndarray, shape (K,)
        Largest ``|p_model - p|`` in pixels. ``fit`` is the least-squares
        :meth:`camtheory.affine.AffineCamera.fit` to the perspective pixels.
    """
    from camtheory.affine import AffineCamera

    X = lattice(size, size, size, n=n)
    out = []
    for zbar in np.asarray(zbars, dtype=float):
        cam = default_camera(T=(offset[0] * zbar, offset[1] * zbar, zbar))
        p, d_aff, d_para = model_errors(cam, X)
        fitted = AffineCamera.fit(X, p)
        out.append((np.linalg.norm(d_aff, axis=1).max(), np.linalg.norm(d_para, axis=1).max(),
                    np.linalg.norm(fitted.project(X) - p, axis=1).max()))
    return tuple(np.array(col) for col in zip(*out))


def error_vs_distance_figure(offset=(0.15, 0.1), size=1.0):
    """How the affine approximations improve with distance (log-log).

    For a unit cube seen in a fixed direction, the largest pixel error of
    eq. 17 falls like ``1 / zbar`` (first order: relative depth times image
    offset), that of para-perspective and of the best affine fit like
    ``1 / zbar^2`` (second order). A dotted line of slope -1 and a dash-dotted one of slope -2 are drawn
    through the last (farthest) point of each curve for comparison.

    Returns
    -------
    matplotlib.figure.Figure
        One axes: three error curves and two slope guides.
    """
    zbars = np.geomspace(2.5, 80.0, 16)
    aff, para, fit = distance_errors(zbars, offset, size)
    with style():
        fig, ax = new_figure(height=4.2)
        ax.loglog(zbars, aff, "o-", color=COLORS["affine"], ms=4, label="affine camera of the centroid (= weak perspective)")
        ax.loglog(zbars, para, "s-", color=COLORS["para"], ms=4, label="para-perspective (first-order Taylor)")
        ax.loglog(zbars, fit, "^-", color=COLORS["object"], ms=4, label="least-squares affine fit")
        ax.loglog(zbars, aff[-1] * zbars[-1] / zbars, ":", color=COLORS["affine"], lw=1.2, label="slope -1")
        ax.loglog(zbars, para[-1] * (zbars[-1] / zbars) ** 2, "-.", color=COLORS["para"], lw=1.2, label="slope -2")
        ax.axhline(1.0, color="black", ls="--", lw=0.8)
        ax.text(zbars[0], 1.1, "1 pixel", fontsize=9)
        ax.legend(loc="lower left", fontsize=9)
        # Plain-number ticks: a log axis spanning less than two decades shows only "10^1" otherwise.
        ax.set_xticks([3, 5, 10, 20, 40, 80])
        ax.set_xticklabels(["3", "5", "10", "20", "40", "80"])
        ax.xaxis.set_minor_formatter(NullFormatter())
        label(ax, "centroid depth $\\bar z_c$ (object sizes)", "largest error (px)",
              "Affine approximations of a unit cube, fixed viewing direction")
    return fig
