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


# ----------------------------------------------------------------------------
# points at infinity and vanishing points

#: The ground-plane scene of :func:`vanishing_points_figure`: a camera 1.5 above a 4 x 4 grid, looking down at it.
VANISHING_EYE = (3.6, -2.6, 1.5)
VANISHING_TARGET = (0.0, 0.0, 0.0)


def vanishing_points_scene(eye=VANISHING_EYE, target=VANISHING_TARGET, n=5, half=2.0):
    """What :func:`vanishing_points_figure` draws: a ground grid, its image, its vanishing points and horizon.

    Parameters
    ----------
    eye, target : array_like, shape (3,)
        Camera centre and a point it looks at (:func:`camtheory.frames.look_at`, up = +z).
    n : int
        Grid lines in each direction.
    half : float
        Half side of the square grid on the ground plane z = 0, centred on the origin.

    Returns
    -------
    dict
        ``"camera"``: the :class:`~camtheory.camera.Camera` (f = 1, 640 x 480,
        f sx = f sy = 500); ``"x_lines"``, ``"y_lines"``: the images of the grid
        lines along x and along y, each a list of two pixels (the ends on the
        grid); ``"vx"``, ``"vy"``: the vanishing points of the x and y
        directions (the first two columns of P, dehomogenised); ``"horizon"``:
        the line ``vx x vy``, the vanishing line of the ground plane;
        ``"origin"``: the image of the origin (the fourth column of P).
    """
    from camtheory.camera import Camera, project_homogeneous
    from camtheory.projective import join, to_pixels, vanishing_point
    from camtheory.frames import look_at

    R, T = look_at(eye, target, up=(0.0, 0.0, 1.0))
    rows, cols = IMAGE_SHAPE
    cam = Camera(1.0, 500.0, 500.0, cols / 2, rows / 2, R, T)
    ticks = np.linspace(-half, half, n)
    x_lines = [project_homogeneous(cam.P, [[-half, t, 0.0], [half, t, 0.0]]) for t in ticks]
    y_lines = [project_homogeneous(cam.P, [[t, -half, 0.0], [t, half, 0.0]]) for t in ticks]
    vx, vy = vanishing_point(cam.P, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    horizon = join(np.append(vx, 1.0), np.append(vy, 1.0))[0]
    origin = to_pixels(cam.P[:, 3])[0]
    return {"camera": cam, "x_lines": x_lines, "y_lines": y_lines, "vx": vx, "vy": vy, "horizon": horizon,
            "origin": origin}


def vanishing_points_figure(eye=VANISHING_EYE, target=VANISHING_TARGET):
    """Parallel lines on the ground meet in the image at the vanishing points, which lie on the horizon.

    The grid lines along x (solid blue) and along y (dashed orange) are drawn
    as the camera sees them, then continued (thin) to where they meet: the
    vanishing points ``v_x`` and ``v_y``, which are the first two columns of
    P. The line through them (grey, dash-dotted) is the horizon, the image of
    the ground plane's line at infinity. The image frame (640 x 480) is the
    black rectangle; the circle is the image of the origin, the fourth column
    of P.

    Returns
    -------
    matplotlib.figure.Figure
        One axes, in the row-column frame (rows down).
    """
    from matplotlib.patches import Rectangle

    s = vanishing_points_scene(eye, target)
    rows, cols = IMAGE_SHAPE
    vx, vy = s["vx"], s["vy"]
    with style():
        fig, ax = new_figure(height=5.2)
        ax.add_patch(Rectangle((0, 0), cols, rows, fill=False, ec="black", lw=1.5, zorder=1))
        for lines, v, colour, ls, name in ((s["x_lines"], vx, COLORS["camera"], "-", "x"),
                                           (s["y_lines"], vy, COLORS["weak"], "--", "y")):
            for i, (a, b) in enumerate(lines):
                far = a if np.linalg.norm(a - v) > np.linalg.norm(b - v) else b
                ax.plot(*np.column_stack([far, v]), color=colour, lw=0.8, ls=ls, alpha=0.8, zorder=2)
                ax.plot(*np.column_stack([a, b]), color=colour, lw=2.2, ls=ls, zorder=3,
                        label=f"grid lines along ${name}$, continued to $v_{name}$" if i == 0 else None)
        # The horizon: the line l = vx x vy, drawn between and a little beyond the two points.
        t = np.linspace(-0.15, 1.15, 2)
        h = vx[None, :] + t[:, None] * (vy - vx)[None, :]
        ax.plot(h[:, 0], h[:, 1], color=COLORS["guide"], ls="-.", lw=1.6, zorder=2,
                label=r"horizon $l = v_x \times v_y$")
        ax.plot(*vx, "s", color=COLORS["camera"], ms=10, mec="black", zorder=5, label="$v_x$: column 1 of $P$")
        ax.plot(*vy, "^", color=COLORS["weak"], ms=11, mec="black", zorder=5, label="$v_y$: column 2 of $P$")
        ax.plot(*s["origin"], "o", ms=10, mfc="white", mec="black", mew=2, zorder=5,
                label="origin: column 4 of $P$")
        for v, name, dx in ((vx, "x", 10), (vy, "y", -34)):
            ax.annotate(f"$v_{name}$", v, xytext=(dx, 10), textcoords="offset points", fontsize=12)
        ax.annotate("image (640 x 480)", (0, rows), xytext=(6, 6), textcoords="offset points")
        pts = np.vstack([vx, vy, [0, 0], [cols, rows]])
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        pad = 0.06 * (hi - lo)
        ax.set_xlim(lo[0] - pad[0], hi[0] + pad[0])
        ax.set_ylim(hi[1] + 2 * pad[1], lo[1] - 2 * pad[1])  # rows grow downwards
        ax.set_aspect("equal")
        fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center", ncol=2)
        label(ax, "c (px)", "r (px)", "Vanishing points of the ground's x and y directions")
    return fig
