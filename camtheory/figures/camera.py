"""Figures of chapter 3: homogeneous coordinates and the projection matrix P = W M.

* :func:`homogeneous_ray_figure` -- every point ``lambda (u, v, 1)`` of a ray
  through the centre is the same image point: why the scale lambda of eq. 5
  can be divided out.
* :func:`parameter_effects_figure` -- the same box photographed after changing
  one interior parameter (f, c0, sy) or one exterior parameter (a rotation, a
  translation): what W and M each control.
* :func:`camera_image_figure` -- the image of the box in the row-column frame,
  from :meth:`camtheory.camera.Camera.project`.
"""

import numpy as np

from camtheory._validate import as_scalar

from ._objects import IMAGE_SHAPE, box, default_camera, draw_wireframe
from ._style import COLORS, FIG_WIDTH, image_axes, label, new_figure, style


def homogeneous_ray_figure(u=0.6, lambdas=(0.5, 1.0, 2.0, 3.0)):
    """A ray through the centre and the plane w = 1: homogeneous coordinates in one picture.

    Drawn in a slice (u, w) of the homogeneous space. The points
    ``lambda (u, 1)`` for different lambda lie on one ray through the
    origin; they all stand for the single image point where the ray meets
    the plane ``w = 1``. Dividing by the last coordinate (lambda, which is
    z_c in eq. 5) picks that representative.

    Parameters
    ----------
    u : float
        Image coordinate of the point (on the plane w = 1).
    lambdas : sequence of float
        Scales of the drawn representatives (nonzero).

    Returns
    -------
    matplotlib.figure.Figure
        One axes: the plane w = 1, the ray, one marker per lambda.
    """
    u = as_scalar(u, "u")
    lambdas = np.asarray(lambdas, dtype=float)
    if lambdas.ndim != 1 or lambdas.size == 0 or np.any(lambdas == 0) or np.any(~np.isfinite(lambdas)):
        raise ValueError(f"lambdas must be a non-empty sequence of finite nonzero numbers, got {lambdas!r}")
    top = 1.15 * lambdas.max()
    with style():
        fig, ax = new_figure(height=4.2)
        ax.axhline(1.0, color=COLORS["image"], lw=2.5, label="the line $w = 1$, where points are read")
        ax.plot([0, u * top], [0, top], color=COLORS["guide"], lw=1.5, label="ray through the centre")
        for lam in lambdas:
            ax.plot(lam * u, lam, "o", color=COLORS["camera"], ms=8, zorder=3)
            ax.annotate(f"$\\lambda = {lam:g}$: $({lam * u:g}, {lam:g})$", (lam * u, lam), xytext=(10, -4),
                        textcoords="offset points", fontsize=10)
        ax.plot(0, 0, "ko", ms=6)
        ax.annotate("centre", (0, 0), xytext=(8, -2), textcoords="offset points")
        ax.plot(u, 1.0, "o", ms=14, mfc="none", mec=COLORS["image"], mew=2, label=f"the image point $u = {u:g}$")
        ax.set_xlim(-0.3 * u * top, 1.25 * u * top)
        ax.set_ylim(-0.15, top)
        ax.legend(loc="upper left")
        label(ax, "first coordinate $\\lambda u$", "last coordinate $w = \\lambda$",
              "Homogeneous coordinates: one ray, one image point")
    return fig


def _variants(cam):
    """The one-parameter changes of the baseline camera shown by :func:`parameter_effects_figure`."""
    from camtheory.camera import Camera
    from camtheory.rotations import rotation_z

    def with_(**kw):
        p = dict(f=cam.f, sx=cam.sx, sy=cam.sy, c0=cam.c0, r0=cam.r0, R=cam.R, T=cam.T)
        p.update(kw)
        return Camera(**p)

    return [
        ("interior: f x 1.4 (zoom)", with_(f=1.4 * cam.f)),
        ("interior: $c_0$ + 120 px", with_(c0=cam.c0 + 120)),
        ("interior: $s_y$ x 0.7 (pixel aspect)", with_(sy=0.7 * cam.sy)),
        # rotation_z is the notes' frame rotation; composing it on the left turns the camera about z_c.
        ("exterior: R turned 20 deg about $z_c$", with_(R=rotation_z(np.radians(20.0)) @ cam.R)),
        ("exterior: $t_x$ + 0.5", with_(T=cam.T + np.array([0.5, 0.0, 0.0]))),
        ("exterior: $t_z$ x 1.5 (farther)", with_(T=cam.T * np.array([1.0, 1.0, 1.5]))),
    ]


def parameter_effects_figure(camera=None, size=1.0, kind="interior"):
    """What the interior (W) or the exterior (M) parameters do to the image.

    Three panels, each the image of the same box by the baseline camera (grey,
    dashed) and by a camera with one parameter changed (colour). ``kind="interior"``:
    f, c0 and sy, which act in the image plane only (a scaling, a shift, a
    stretch) and never change which points are hidden or how the box is
    foreshortened. ``kind="exterior"``: a turn about z_c, t_x and t_z, which move
    the object relative to the camera and change the perspective itself.

    Parameters
    ----------
    camera : camtheory.camera.Camera, optional
        Baseline; default :func:`~._objects.default_camera`.
    size : float
        Side of the box, centred on the object origin.
    kind : {"interior", "exterior"}
        Which parameters are changed.

    Returns
    -------
    matplotlib.figure.Figure
        Three axes; each has 12 baseline and 12 changed edges.
    """
    if kind not in ("interior", "exterior"):
        raise ValueError(f"kind must be 'interior' or 'exterior', got {kind!r}")
    cam = default_camera() if camera is None else camera
    X, edges = box(size, size, size)
    base = cam.project(X)
    rows, cols = IMAGE_SHAPE
    variants = [(t.split(": ", 1)[1], v) for t, v in _variants(cam) if t.startswith(kind)]
    color = COLORS["image"] if kind == "interior" else COLORS["object"]
    with style():
        fig, axes = new_figure(1, 3, width=FIG_WIDTH, height=2.9)
        for ax, (title, variant) in zip(axes, variants):
            draw_wireframe(ax, base, edges, COLORS["guide"], lw=1.2, ls="--")
            draw_wireframe(ax, variant.project(X), edges, color, lw=1.8)
            image_axes(ax, cols, rows, title=title, xlabel="c (px)", ylabel="r (px)")
            ax.title.set_fontsize(10.5)
        fig.suptitle("Interior parameters (W) change the image only" if kind == "interior" else
                     "Exterior parameters (M) move the object relative to the camera", fontsize=11)
    return fig


def camera_image_figure(camera=None, size=1.0, title=None):
    """The image of a box in the row-column frame, with the principal point marked.

    Returns
    -------
    matplotlib.figure.Figure
        One axes with the 12 projected edges.
    """
    cam = default_camera() if camera is None else camera
    X, edges = box(size, size, size)
    p = cam.project(X)
    rows, cols = IMAGE_SHAPE
    with style():
        fig, ax = new_figure(width=6.0, height=4.8)
        draw_wireframe(ax, p, edges, COLORS["object"], lw=2)
        ax.plot(cam.c0, cam.r0, "+", color=COLORS["image"], ms=14, mew=2, label="principal point $(c_0, r_0)$")
        ax.legend(loc="lower right")
        image_axes(ax, cols, rows, title=title or "The box in the row-column frame")
    return fig
