"""Figures of chapter 7: perspective invariants.

* :func:`what_survives_figure` -- a tiled floor and a circle photographed at
  a slant: lines stay straight, lengths, angles and the circle do not.
* :func:`projected_circle_scene` / :func:`projected_circle_figure` -- the
  image of a circle is a conic (an ellipse here): 3-D rays, and three views
  with the fitted conic and the misplaced centre.
* :func:`cross_ratio_lines_figure` -- four points on a line and their central
  projection onto another line: the cross ratio survives, simple ratios do not.
* :func:`pencil_transversals_figure` -- a pencil of four lines cut by
  different transversals, all with the same cross ratio.
* :func:`chasles_figure` -- Chasles' theorem: four points of an ellipse seen
  from several points P of it, always with the same cross ratio.
* :func:`ground_plane_figure` -- the cross ratios of five ground points stay
  constant over a moving camera's frames; with a point off the ground they
  drift (ground-plane detection).
* :func:`ellipse_detection_figure` -- edge points that share the cross ratio
  of four points of an ellipse are the ellipse (ellipse detection).

All invariants come from :mod:`camtheory.invariants`, all projections from
:class:`camtheory.camera.Camera`.
"""

import numpy as np

from camtheory import invariants as inv
from camtheory._validate import as_array, as_points, as_scalar
from camtheory.camera import Camera
from camtheory.frames import look_at

from ._objects import IMAGE_SHAPE
from ._style import COLORS, CYCLE, FIG_WIDTH, image_axes, label, new_animation, new_figure, style

__all__ = [
    "look_at_camera",
    "circle_points",
    "what_survives_figure",
    "projected_circle_scene",
    "projected_circle_figure",
    "cross_ratio_lines_figure",
    "pencil_transversals_figure",
    "chasles_figure",
    "ground_plane_data",
    "ground_plane_figure",
    "edge_points",
    "ellipse_detection_figure",
    "cross_ratio_views",
    "cross_ratio_animation",
]

#: Viewpoints (eye positions in the object frame, z up) of the three views of a floor circle.
CIRCLE_VIEWS = ((0.0, -1.9, 1.0), (1.7, -1.5, 0.75), (-0.9, -1.3, 2.4))

#: Ellipse of the Chasles figures: centre, semi-axes, angle (radians).
ELLIPSE = ((0.0, 0.0), (3.0, 1.8), 0.3)


# ----------------------------------------------------------------------------- helpers


def look_at_camera(eye, target=(0.0, 0.0, 0.0), up=(0.0, 0.0, 1.0), f=1.0):
    """The book's camera (640 x 480, f = 1, 640 pixels per unit) placed at `eye`, looking at `target`.

    Parameters
    ----------
    eye, target : array_like, shape (3,)
        Camera centre and the point on the optical axis, object frame.
    up : array_like, shape (3,)
        Object-frame direction that should point up in the image (rows grow
        downwards, so the camera's y_c is turned towards ``-up``).
    f : float
        Image distance.

    Returns
    -------
    camtheory.camera.Camera
        With the pose of :func:`camtheory.frames.look_at`: ``R`` whose rows
        are the camera axes in the object frame and ``T = -R eye``, so that
        ``camera.center == eye``.
    """
    rows, cols = IMAGE_SHAPE
    return Camera(f, cols, cols, cols / 2, rows / 2, *look_at(eye, target, up))


def circle_points(center=(0.0, 0.0, 0.0), radius=0.6, n=120, normal=(0.0, 0.0, 1.0)):
    """Points of a circle in 3-D.

    Parameters
    ----------
    center : array_like, shape (3,)
    radius : float
    n : int
        Number of points (the first is not repeated at the end).
    normal : array_like, shape (3,)
        Normal of the circle's plane (default: the floor z = 0).

    Returns
    -------
    ndarray, shape (n, 3)
    """
    center = as_array(center, "center", (3,), allow_batch=False)
    radius = as_scalar(radius, "radius", positive=True)
    normal = as_array(normal, "normal", (3,), allow_batch=False)
    nn = np.linalg.norm(normal)
    if nn == 0:
        raise ValueError("normal must be a nonzero vector, got (0, 0, 0)")
    normal = normal / nn
    helper = np.eye(3)[np.argmin(np.abs(normal))]
    e1 = np.cross(normal, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(normal, e1)
    t = np.linspace(0.0, 2 * np.pi, int(n), endpoint=False)
    return center + radius * (np.cos(t)[:, None] * e1 + np.sin(t)[:, None] * e2)


def _conic_center(C):
    """Centre of a central conic: the point where the gradient of x^T C x vanishes."""
    return np.linalg.solve(C[:2, :2], -C[:2, 2])


def _draw_conic(ax, C, xlim, ylim, color, lw=1.6, ls="-", n=400):
    """Draw the zero set of x^T C x inside the given limits (a contour, whatever the conic's type)."""
    x = np.linspace(*xlim, n)
    y = np.linspace(*ylim, n)
    X, Y = np.meshgrid(x, y)
    P = np.stack([X, Y, np.ones_like(X)], axis=-1)
    F = np.einsum("...i,ij,...j->...", P, C, P)
    return ax.contour(X, Y, F, levels=[0.0], colors=[color], linewidths=lw, linestyles=ls)


def _text_box(ax, text, loc=(0.02, 0.98), fontsize=9.5, **kw):
    return ax.text(*loc, text, transform=ax.transAxes, va="top", fontsize=fontsize,
                   bbox=dict(boxstyle="round", fc="white", ec="#CCCCCC", alpha=0.95), **kw)


def _angle_deg(p, q, r):
    """Angle at q between the segments q-p and q-r, degrees."""
    a, b = np.asarray(p) - q, np.asarray(r) - q
    return float(np.degrees(np.arctan2(abs(a[0] * b[1] - a[1] * b[0]), a @ b)))


# ----------------------------------------------------------------------------- what survives


def what_survives_figure(eye=(0.4, -2.7, 1.8), n_tiles=4):
    """A square-tiled floor with a circle, seen at a slant: what perspective keeps and what it breaks.

    Left: the floor in its own coordinates (x, y), with tiles of equal size,
    right angles and a circle. Right: the image (c, r) taken by
    :func:`look_at_camera` from `eye`. Straight lines stay straight (every
    tile edge is sampled densely and still lines up), but equal tile edges
    come out with different lengths, the right angle at a corner is no longer
    90 degrees, parallel edges converge, and the circle becomes an ellipse.

    Parameters
    ----------
    eye : array_like, shape (3,)
        Camera centre in the floor's frame (z up, floor at z = 0).
    n_tiles : int
        Tiles per side of the square floor (side 2).

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: the floor and its image.
    """
    n = int(n_tiles)
    if n < 2:
        raise ValueError(f"n_tiles must be at least 2, got {n_tiles!r}")
    cam = look_at_camera(eye)
    ticks = np.linspace(-1.0, 1.0, n + 1)
    s = np.linspace(-1.0, 1.0, 60)
    lines = [np.column_stack([np.full_like(s, t), s, np.zeros_like(s)]) for t in ticks]
    lines += [np.column_stack([s, np.full_like(s, t), np.zeros_like(s)]) for t in ticks]
    circle = circle_points(radius=0.5, n=200)
    # Two tile edges of equal length (near and far) and the corner angles (near left, far right).
    near = np.array([[ticks[0], ticks[0], 0], [ticks[1], ticks[0], 0]])
    far = np.array([[ticks[-2], ticks[-1], 0], [ticks[-1], ticks[-1], 0]])
    corner_near = np.array([[ticks[0], ticks[1], 0], [ticks[0], ticks[0], 0], [ticks[1], ticks[0], 0]])
    corner_far = np.array([[ticks[-1], ticks[-2], 0], [ticks[-1], ticks[-1], 0], [ticks[-2], ticks[-1], 0]])
    P = lambda X: cam.project(X)  # noqa: E731
    pn, pf = P(near), P(far)
    an, af = _angle_deg(*P(corner_near)), _angle_deg(*P(corner_far))
    # Straightness: largest distance of a projected line's samples from the chord through its ends.
    dev = 0.0
    for L in lines:
        p = P(L)
        d = p[-1] - p[0]
        nrm = np.array([-d[1], d[0]]) / np.linalg.norm(d)
        dev = max(dev, float(np.max(np.abs((p - p[0]) @ nrm))))
    tile = ticks[1] - ticks[0]
    with style():
        fig, (ax1, ax2) = new_figure(1, 2, width=FIG_WIDTH, height=3.56, width_ratios=[1, 1.25])
        for L in lines:
            ax1.plot(L[:, 0], L[:, 1], color=COLORS["object"], lw=1.2)
        ax1.plot(*np.vstack([circle, circle[:1]])[:, :2].T, color=COLORS["image"], lw=2)
        ax1.plot(*near[:, :2].T, color=COLORS["camera"], lw=4, solid_capstyle="butt")
        ax1.plot(*far[:, :2].T, color=COLORS["weak"], lw=4, solid_capstyle="butt")
        for q in (corner_near[1], corner_far[1]):
            ax1.plot(*q[:2], "o", color="black", ms=6)
        ax1.set_aspect("equal")
        ax1.set_xlim(-1.25, 1.25)
        ax1.set_ylim(-1.25, 1.8)
        _text_box(ax1, f"tile edges: {tile:g} and {tile:g}\ncorner angles (dots): 90$^\\circ$ and 90$^\\circ$")
        label(ax1, "x", "y", "the floor (z = 0)")
        rows, cols = IMAGE_SHAPE
        image_axes(ax2, cols, rows)
        for L in lines:
            p = P(L)
            ax2.plot(p[:, 0], p[:, 1], color=COLORS["object"], lw=1.2)
        pc = P(circle)
        ax2.plot(*np.vstack([pc, pc[:1]]).T, color=COLORS["image"], lw=2)
        ax2.plot(*pn.T, color=COLORS["camera"], lw=4, solid_capstyle="butt")
        ax2.plot(*pf.T, color=COLORS["weak"], lw=4, solid_capstyle="butt")
        for q in (corner_near[1], corner_far[1]):
            ax2.plot(*P(q)[0], "o", color="black", ms=6)
        ln, lf = np.linalg.norm(pn[1] - pn[0]), np.linalg.norm(pf[1] - pf[0])
        _text_box(ax2, f"tile edges: {ln:.0f} px and {lf:.0f} px\n"
                  f"corner angles (dots): {an:.0f}$^\\circ$ and {af:.0f}$^\\circ$\n"
                  f"largest bend of a line: {dev:.1e} px", loc=(0.02, 0.98))
        ax2.set_title("its image: lines stay lines")
        fig.suptitle("What survives a perspective projection")
    return fig


# ----------------------------------------------------------------------------- conics


def projected_circle_scene(eye=CIRCLE_VIEWS[0], radius=0.8, n_rays=12, window_size=None):
    """3-D scene: the rays from a floor circle to the camera centre meet the image plane in an ellipse.

    Drawn in the camera frame: the camera's viewing pyramid (image plane at
    ``z_c = f = 1``), the circle (``Xc = R X + T`` for points of the floor
    circle), `n_rays` rays from circle points to the centre, and the image
    curve where the cone of rays crosses the image plane.

    Parameters
    ----------
    eye : array_like, shape (3,)
        Camera centre in the floor's frame.
    radius : float
        Radius of the circle (centred at the floor origin).
    n_rays : int
        Number of rays drawn.
    window_size : tuple of int, optional

    Returns
    -------
    pyvista.Plotter
    """
    from camtheory.frames import camera_to_image

    from . import _scene

    cam = look_at_camera(eye)
    Xc = cam.to_camera(circle_points(radius=radius, n=180))
    U = camera_to_image(Xc, cam.f)
    image_curve = np.column_stack([U, np.full(len(U), cam.f)])
    rays = cam.to_camera(circle_points(radius=radius, n=int(n_rays)))
    rows, cols = IMAGE_SHAPE
    half_w, half_h = cols / 2 / cam.sx * cam.f, rows / 2 / cam.sy * cam.f

    pl = _scene.new_plotter(**({"window_size": window_size} if window_size else {}))
    centre = Xc.mean(axis=0)
    D = float(np.linalg.norm(centre))
    # From behind the camera, to its left and above: the image plane is seen at a slant.
    _scene.set_view(pl, (-0.9 * D, -0.55 * D, -0.6 * D), 0.45 * centre, up=(0.0, -1.0, 0.0), view_angle=30)
    r = 0.006 * D
    _scene.add_frustum(pl, cam.f, half_w, half_h, radius=0.6 * r)
    _scene.add_segments(pl, np.zeros_like(rays), rays, COLORS["guide"], 0.45 * r, opacity=0.8)
    loop = lambda P: (P, np.roll(P, -1, axis=0))  # noqa: E731
    _scene.add_segments(pl, *loop(Xc), COLORS["object"], 1.6 * r)
    _scene.add_segments(pl, *loop(image_curve), COLORS["image"], 0.9 * r)
    _scene.add_points(pl, [[0.0, 0.0, 0.0]], "black", 2.0 * r)
    h = 0.05 * D
    _scene.add_label(pl, "circle on the floor", Xc[np.argmin(Xc[:, 1])], h, COLORS["object"], offset=(0, -1.0 * h, 0))
    _scene.add_label(pl, "image: an ellipse", (0.0, -half_h, cam.f), 1.05 * h, COLORS["image"], offset=(0, -0.9 * h, 0))
    _scene.add_label(pl, "camera centre", (0.0, 0.0, 0.0), 0.7 * h, offset=(0, 1.6 * h, 0))
    _scene.fit_view(pl, zoom=1.3)
    return pl


def projected_circle_figure(views=CIRCLE_VIEWS, radius=0.8, n=24):
    """Three photographs of one floor circle: each image is a conic, and its centre is not the circle's.

    For each viewpoint, `n` points of the circle are projected; a conic is
    fitted through them (:func:`camtheory.invariants.fit_conic`) and drawn,
    and the largest distance of the points from it
    (:func:`camtheory.invariants.conic_residual`) is printed: rounding level,
    so the image really is a conic. The projected centre of the circle (x)
    and the centre of the image ellipse (+) differ: a projection keeps
    conics, not centres.

    Parameters
    ----------
    views : sequence of array_like, shape (3,)
        Camera centres (floor frame, z up), each looking at the origin.
    radius : float
        Circle radius.
    n : int
        Number of projected points per view (at least 5).

    Returns
    -------
    matplotlib.figure.Figure
        One image axes per view.
    """
    views = [as_array(v, "views", (3,), allow_batch=False) for v in views]
    if not views:
        raise ValueError("views must hold at least one viewpoint, got none")
    if int(n) < 5:
        raise ValueError(f"n must be at least 5 (a conic has 5 degrees of freedom), got {n!r}")
    X = circle_points(radius=radius, n=int(n))
    rows, cols = IMAGE_SHAPE
    with style():
        fig, axes = new_figure(1, len(views), width=FIG_WIDTH, height=3.5)
        axes = np.atleast_1d(axes)
        for ax, eye in zip(axes, views):
            cam = look_at_camera(eye)
            p = cam.project(X)
            C = inv.fit_conic(p)
            res = float(np.max(inv.conic_residual(C, p)))
            image_axes(ax, cols, rows, xlabel="c (px)", ylabel="r (px)")
            _draw_conic(ax, C, (0, cols), (0, rows), COLORS["image"])
            ax.plot(*p.T, "o", color=COLORS["object"], ms=3.5)
            centre_img = cam.project(np.zeros(3))[0]
            centre_conic = _conic_center(C)
            ax.plot(*centre_img, "x", color="black", ms=8, mew=2, label="image of the centre")
            ax.plot(*centre_conic, "+", color=COLORS["image"], ms=11, mew=2, label="centre of the ellipse")
            ax.set_title(f"eye ({eye[0]:g}, {eye[1]:g}, {eye[2]:g})\nconic fit within {res:.0e} px", fontsize=9.5)
        # Under the panels: inside one it would hide the points.
        fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", ncol=2, fontsize=9.5)
        fig.suptitle("A circle photographed three times")
    return fig


# ----------------------------------------------------------------------------- cross ratio on lines


def cross_ratio_lines_figure(t=(0.0, 0.9, 1.6, 3.0), O=(0.0, 0.0), line1=((-1.6, 1.4), (1.0, 0.12)),
                             line2=((-1.2, 3.6), (1.0, 0.55))):
    """Four points on a line, projected from a centre O onto a second line.

    The points ``A..D = P1 + t_i d1`` of line 1 are joined to O and the rays
    extended to meet line 2 (:func:`camtheory.invariants.line_intersection`)
    in A'..D'. This is the 1-D picture of a camera: line 2 plays the image.
    The printed lengths and the simple ratio AB/BC change; the cross ratio
    ``(AC/BC)/(AD/BD)`` (:func:`camtheory.invariants.cross_ratio`) does not.

    Parameters
    ----------
    t : sequence of 4 floats
        Positions of A, B, C, D along line 1 (in units of ``|d1|``).
    O : array_like, shape (2,)
        Centre of projection.
    line1, line2 : (point, direction)
        The two lines, each as a point and a direction.

    Returns
    -------
    matplotlib.figure.Figure
        One axes with the two lines, the four rays and both sets of points.
    """
    t = as_array(t, "t", (4,), allow_batch=False)
    O = as_array(O, "O", (2,), allow_batch=False)
    P1, d1 = (as_array(v, "line1", (2,), allow_batch=False) for v in line1)
    P2, d2 = (as_array(v, "line2", (2,), allow_batch=False) for v in line2)
    pts = P1 + t[:, None] * d1
    imgs = inv.line_intersection(O, pts - O, P2, d2)
    tau1 = inv.cross_ratio(*pts)
    tau2 = inv.cross_ratio(*imgs)
    names = "ABCD"
    with style():
        fig, ax = new_figure(width=8.0, height=5.0)
        span = np.vstack([pts, imgs, O[None]])
        lo, hi = span.min(axis=0) - 0.6, span.max(axis=0) + 0.6
        for P, d, color, name in ((P1, d1, COLORS["object"], "line 1 (the object)"),
                                  (P2, d2, COLORS["image"], "line 2 (the image)")):
            s = np.linspace(-4, 11, 2)
            seg = P + s[:, None] * d / np.linalg.norm(d)
            ax.plot(*seg.T, color=color, lw=2, label=name)
        for k in range(4):
            ext = O + 1.08 * (imgs[k] - O)
            ax.plot([O[0], ext[0]], [O[1], ext[1]], color=COLORS["guide"], lw=0.9, ls="--")
            ax.plot(*pts[k], "o", color=COLORS["object"], ms=7)
            ax.plot(*imgs[k], "o", color=COLORS["image"], ms=7)
            ax.annotate(names[k], pts[k], xytext=(-4, -15), textcoords="offset points", color=COLORS["object"],
                        fontsize=11, fontweight="bold")
            ax.annotate(names[k] + "'", imgs[k], xytext=(-6, 8), textcoords="offset points", color=COLORS["image"],
                        fontsize=11, fontweight="bold")
        ax.plot(*O, "s", color="black", ms=7)
        ax.annotate("O (centre)", O, xytext=(8, -4), textcoords="offset points")
        d = lambda P, Q: float(np.linalg.norm(Q - P))  # noqa: E731
        txt = (f"line 1: AB = {d(pts[0], pts[1]):.2f}, BC = {d(pts[1], pts[2]):.2f}, "
               f"AB/BC = {d(pts[0], pts[1]) / d(pts[1], pts[2]):.3f},  cross ratio = {tau1:.4f}\n"
               f"line 2: A'B' = {d(imgs[0], imgs[1]):.2f}, B'C' = {d(imgs[1], imgs[2]):.2f}, "
               f"A'B'/B'C' = {d(imgs[0], imgs[1]) / d(imgs[1], imgs[2]):.3f},  cross ratio = {tau2:.4f}")
        ax.text(0.5, -0.14, txt, transform=ax.transAxes, ha="center", va="top", fontsize=9.5,
                bbox=dict(boxstyle="round", fc="white", ec="#CCCCCC"))
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal")
        ax.legend(loc="upper left")
        label(ax, "x", "y", "Central projection of a line onto a line keeps the cross ratio")
    return fig


# ----------------------------------------------------------------------------- pencils


#: Default transversals of :func:`pencil_transversals_figure`: each joins the point at signed
#: distance s_i on pencil line i to the point at distance s_j on line j.
TRANSVERSAL_ANCHORS = (((0, 1.4), (3, 3.3)), ((0, 3.8), (3, 1.5)), ((0, 2.4), (2, -2.3)), ((1, -2.6), (3, -1.2)))


def pencil_transversals_figure(angles_deg=(20.0, 55.0, 95.0, 140.0), transversals=None):
    """A pencil of four lines through O, cut by several transversals, each with its cross ratio.

    Every transversal meets the four lines in points whose
    :func:`camtheory.invariants.cross_ratio` is printed next to it; all
    equal :func:`camtheory.invariants.pencil_cross_ratio_angles` of the
    lines' directions, whatever the transversal's position and slope, and
    also for a transversal that meets some lines on the far side of O.

    Parameters
    ----------
    angles_deg : sequence of 4 floats
        Directions of the four lines through the origin, degrees.
    transversals : sequence of (point, direction), optional
        Each transversal as a point and a direction. Default: lines through
        the points given by :data:`TRANSVERSAL_ANCHORS`.

    Returns
    -------
    matplotlib.figure.Figure
        One axes: 4 pencil lines plus one line per transversal.
    """
    th = np.radians(as_array(angles_deg, "angles_deg", (4,), allow_batch=False))
    O = np.zeros(2)
    dirs = np.column_stack([np.cos(th), np.sin(th)])
    if transversals is None:
        transversals = []
        for (i, si), (j, sj) in TRANSVERSAL_ANCHORS:
            P, Q = si * dirs[i], sj * dirs[j]
            transversals.append((P, Q - P))
    tau = inv.pencil_cross_ratio_angles(*th)
    with style():
        fig, ax = new_figure(width=8.0, height=6.2)
        xlim, ylim = (-4.6, 4.6), (-3.0, 4.4)
        for k, d in enumerate(dirs):
            ax.plot(*np.array([-9 * d, 9 * d]).T, color="black", lw=1.3)
            # Name each line near the top edge of the plot, on its upper half.
            reach = min((ylim[1] - 0.35) / d[1], (xlim[1] - 0.35) / abs(d[0]))
            ax.annotate("abcd"[k], reach * d, fontsize=12, fontweight="bold", ha="center", va="center",
                        bbox=dict(boxstyle="circle", fc="white", ec="black", lw=0.8))
        for j, (P, d) in enumerate(transversals):
            P = as_array(P, "transversals", (2,), allow_batch=False)
            d = as_array(d, "transversals", (2,), allow_batch=False)
            X = inv.line_intersection(P, d, O, dirs)
            tj = inv.cross_ratio(*X)
            color = CYCLE[(j + 1) % len(CYCLE)]
            u = d / np.linalg.norm(d)
            s = (X - P) @ u
            seg = P + np.array([s.min() - 0.6, s.max() + 0.6])[:, None] * u
            ax.plot(*seg.T, color=color, lw=2.4, label=f"transversal {j + 1}: cross ratio {tj:.6f}")
            ax.plot(*X.T, "o", color=color, ms=6.5, mec="black", mew=0.6, zorder=5)
        ax.plot(*O, "s", color="black", ms=7, zorder=6)
        ax.annotate("O", O, xytext=(8, -14), textcoords="offset points", fontsize=11)
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        ax.set_aspect("equal")
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=9, frameon=False)
        label(ax, "x", "y", f"One pencil, four transversals; from the angles: {tau:.6f}")
    return fig


# ----------------------------------------------------------------------------- Chasles


def chasles_figure(t_abcd=(0.3, 1.4, 2.6, 4.0), t_p=(5.2, 5.9, 2.0, 0.85), ellipse=ELLIPSE):
    """Chasles' theorem: the pencil from any point P of an ellipse to A, B, C, D has one cross ratio.

    Small multiples, one per position of P (parameters `t_p` on the
    ellipse), each with the four lines PA, PB, PC, PD and the value of
    :func:`camtheory.invariants.conic_cross_ratio` (checked against the
    ellipse's conic matrix). P may lie on any of the four arcs between the
    points; the signed value is the same everywhere.

    Parameters
    ----------
    t_abcd : sequence of 4 floats
        Parameters (eccentric anomaly, radians) of A, B, C, D.
    t_p : sequence of floats
        Parameters of the positions of P (up to 6 panels read well).
    ellipse : (center, axes, angle)
        As in :func:`camtheory.invariants.ellipse_points`.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per P.
    """
    t_abcd = as_array(t_abcd, "t_abcd", (4,), allow_batch=False)
    t_p = np.atleast_1d(as_array(t_p, "t_p", ()) if np.ndim(t_p) == 0 else as_array(t_p, "t_p", (len(t_p),)))
    center, axes_ab, angle = ellipse
    Cm = inv.conic_from_ellipse(center, axes_ab, angle)
    ABCD = inv.ellipse_points(center, axes_ab, angle, t_abcd)
    curve = inv.ellipse_points(center, axes_ab, angle, np.linspace(0, 2 * np.pi, 300))
    n = len(t_p)
    ncols = 2 if n == 4 else min(n, 3)
    nrows = int(np.ceil(n / ncols))
    with style():
        fig, axes = new_figure(nrows, ncols, width=FIG_WIDTH, height=(3.0 * nrows + 0.5) * 8 / 8.5)
        axes = np.atleast_1d(axes).ravel()
        for ax in axes[n:]:
            ax.set_visible(False)
        for ax, tp in zip(axes, t_p):
            P = inv.ellipse_points(center, axes_ab, angle, tp)
            tau = inv.conic_cross_ratio(P, *ABCD, conic=Cm)
            ax.plot(*curve.T, color=COLORS["guide"], lw=1.5)
            for k, Q in enumerate(ABCD):
                d = Q - P
                far = P + 1.35 * d
                ax.plot([P[0], far[0]], [P[1], far[1]], color=CYCLE[k], lw=1.4)
                ax.plot(*Q, "o", color=CYCLE[k], ms=6)
                out = (Q - np.asarray(center)) / np.linalg.norm(Q - np.asarray(center))
                ax.annotate("ABCD"[k], Q + 0.45 * out, ha="center", va="center", fontsize=10,
                            fontweight="bold", color=CYCLE[k])
            ax.plot(*P, "s", color="black", ms=7)
            out = (P - np.asarray(center)) / np.linalg.norm(P - np.asarray(center))
            ax.annotate("P", P + 0.5 * out, ha="center", va="center", fontsize=11, fontweight="bold")
            ax.set_aspect("equal")
            ax.set_xlim(-4.6, 4.6)
            ax.set_ylim(-3.2, 3.2)
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_title(f"cross ratio of PA, PB, PC, PD = {tau:.6f}", fontsize=10)
        fig.suptitle("Chasles: one cross ratio wherever P sits on the ellipse")
    return fig


# ----------------------------------------------------------------------------- uses: ground plane


def ground_plane_data(n_frames=30, height=0.4):
    """Five floor points and one raised point seen by a camera that drives and turns over the floor.

    Parameters
    ----------
    n_frames : int
        Number of camera positions (at least 2).
    height : float
        Height above the floor of the raised point (the top of an obstacle).

    Returns
    -------
    dict
        ``"X"`` (6, 3): floor points G1..G5 then the raised point H;
        ``"cameras"``: the list of :class:`~camtheory.camera.Camera`;
        ``"p"`` (n_frames, 6, 2): image points; ``"ground"`` and ``"mixed"``
        (n_frames, 2): the two five-point invariants (pencil cross ratios
        centred on the first and on the second point) of G1..G5 and of
        G1..G4 with H.
    """
    n = int(n_frames)
    if n < 2:
        raise ValueError(f"n_frames must be at least 2, got {n_frames!r}")
    height = as_scalar(height, "height", positive=True)
    G = np.array([[-0.8, 1.0, 0.0], [0.7, 1.3, 0.0], [0.9, 2.6, 0.0], [-0.6, 2.9, 0.0], [0.1, 2.0, 0.0]])
    H = G[4] + np.array([0.0, 0.0, height])
    X = np.vstack([G, H])
    s = np.linspace(0.0, 1.0, n)
    # The camera drives forward and to the right while it turns; the points stay in view.
    eyes = np.column_stack([-1.2 + 1.6 * s, -2.6 + 0.9 * s, 1.6 - 0.4 * s])
    targets = np.column_stack([0.3 * np.sin(2.5 * s), np.full(n, 1.95), np.zeros(n)])
    cameras = [look_at_camera(e, t) for e, t in zip(eyes, targets)]
    p = np.array([c.project(X) for c in cameras])

    def invariants(q):  # q: (n, 5, 2)
        a = inv.pencil_cross_ratio(q[:, 0], q[:, 1], q[:, 2], q[:, 3], q[:, 4])
        b = inv.pencil_cross_ratio(q[:, 1], q[:, 0], q[:, 2], q[:, 3], q[:, 4])
        return np.column_stack([a, b])

    return {"X": X, "cameras": cameras, "p": p, "ground": invariants(p[:, :5]),
            "mixed": invariants(p[:, [0, 1, 2, 3, 5]])}


def ground_plane_figure(n_frames=30, height=0.4):
    """Ground-plane detection with cross ratios: five floor points keep their invariants, a raised one does not.

    Left: the first and last frames of a camera driving over the floor, with
    the five floor points (green), the raised point H (vermillion, above G5)
    and the pencil from G1. Right: the two five-point invariants (pencil
    cross ratios from G1 and from G2) over the frames: constant for the five
    floor points, drifting when G5 is swapped for H. A set of image points
    whose invariants stay put as the camera moves lies on one plane.

    Parameters
    ----------
    n_frames : int
        Number of frames.
    height : float
        Height of H above the floor.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes.
    """
    d = ground_plane_data(n_frames, height)
    p = d["p"]
    rows, cols = IMAGE_SHAPE
    frames = np.arange(len(p))
    with style():
        fig, (ax1, ax2) = new_figure(1, 2, width=FIG_WIDTH, height=3.73, width_ratios=[1.45, 1])
        image_axes(ax1, cols, rows, title=f"frame 1 of {len(p)} (a detail)")
        q = p[0]
        for k in (1, 2, 3, 4):  # the pencil from G1 through the floor points
            ext = q[0] + 1.15 * (q[k] - q[0])
            ax1.plot([q[0, 0], ext[0]], [q[0, 1], ext[1]], color=COLORS["guide"], lw=1.0)
        ext = q[0] + 1.15 * (q[5] - q[0])  # ... and through H, which takes G5's place in the second set
        ax1.plot([q[0, 0], ext[0]], [q[0, 1], ext[1]], color=COLORS["image"], lw=1.0, ls="--")
        ax1.plot(*q[:5].T, "o", color=COLORS["object"], ms=7)
        ax1.plot(*q[5], "^", color=COLORS["image"], ms=9)
        ax1.plot([q[4, 0], q[5, 0]], [q[4, 1], q[5, 1]], color=COLORS["image"], lw=2)
        for k in range(5):
            ax1.annotate(f"G{k + 1}", q[k], xytext=(6, 4), textcoords="offset points", fontsize=10.5,
                         color=COLORS["object"])
        ax1.annotate("H", q[5], xytext=(8, 0), textcoords="offset points", fontsize=10.5, color=COLORS["image"],
                     va="center")
        # The points fill a small part of the frame: show that part (the same for every frame), so the
        # labels have room.
        lo, hi = p.reshape(-1, 2).min(axis=0), p.reshape(-1, 2).max(axis=0)
        pad = 0.12 * (hi - lo).max()
        ax1.set_xlim(lo[0] - pad, hi[0] + 2 * pad)
        ax1.set_ylim(hi[1] + pad, lo[1] - pad)
        for j, ls in enumerate(("-", "--")):
            centre = "G1" if j == 0 else "G2"
            ax2.plot(frames, d["ground"][:, j], color=COLORS["object"], ls=ls, lw=2,
                     label=f"G1..G5, pencil from {centre}")
            ax2.plot(frames, d["mixed"][:, j], color=COLORS["image"], ls=ls, lw=2,
                     label=f"G1..G4 + H, pencil from {centre}")
        label(ax2, "frame", "cross ratio", "Invariants over the frames")
        fig.legend(*ax2.get_legend_handles_labels(), loc="outside lower center", ncol=2, fontsize=10)
        fig.suptitle("Only coplanar points keep their cross ratios as the camera moves", fontsize=12)
    return fig


# ----------------------------------------------------------------------------- uses: ellipse detection


def edge_points(seed=7, noise=0.005, ellipse=ELLIPSE):
    """A synthetic edge map: points of one ellipse, of a second ellipse, of a line, and clutter.

    Parameters
    ----------
    seed : int
        Seed of the random generator (the figure is reproducible).
    noise : float
        Standard deviation of the position noise, in the units of the
        coordinates (the target ellipse is 6 x 3.6 units).
    ellipse : (center, axes, angle)
        The target ellipse.

    Returns
    -------
    points : ndarray, shape (N, 2)
    kind : ndarray of str, shape (N,)
        ``"target"``, ``"other ellipse"``, ``"line"`` or ``"clutter"``.
    """
    rng = np.random.default_rng(int(seed))
    noise = as_scalar(noise, "noise")
    if noise < 0:
        raise ValueError(f"noise must be >= 0, got {noise}")
    center, axes_ab, angle = ellipse
    target = inv.ellipse_points(center, axes_ab, angle, rng.uniform(0, 2 * np.pi, 40))
    other = inv.ellipse_points((3.2, 2.4), (1.4, 0.9), -0.6, rng.uniform(0, 2 * np.pi, 25))
    s = rng.uniform(0, 1, 20)
    line = np.column_stack([-4.5 + 3.0 * s, -3.0 + 5.5 * s])
    clutter = rng.uniform((-5.0, -3.5), (5.0, 3.5), size=(35, 2))
    pts = np.vstack([target, other, line, clutter])
    pts = pts + noise * rng.standard_normal(pts.shape)
    kind = np.array(["target"] * len(target) + ["other ellipse"] * len(other) + ["line"] * len(line)
                    + ["clutter"] * len(clutter))
    return pts, kind


def ellipse_detection_figure(seed=7, noise=0.005, rtol=0.05):
    """Ellipse detection with Chasles' theorem.

    Four points A..D of the target ellipse are taken as a hypothesis. For
    every other edge point P the pencil cross ratio from P to A..D
    (:func:`camtheory.invariants.conic_cross_ratio`, without a conic: the
    conic is unknown) is compared with that of a fifth point of the
    hypothesis. Points whose value agrees to within `rtol` (relative) are
    accepted as on the ellipse. Left: the edge map, accepted points in blue,
    rejected ones grey. Right: the distribution of the cross ratios; the
    target's points pile up at one value.

    Parameters
    ----------
    seed, noise
        As in :func:`edge_points`.
    rtol : float
        Relative tolerance of the acceptance test.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes.
    """
    rtol = as_scalar(rtol, "rtol", positive=True)
    pts, kind = edge_points(seed, noise)
    target_idx = np.flatnonzero(kind == "target")
    # The hypothesis: four target points spread around the ellipse, and a fifth as the reference centre.
    order = target_idx[np.argsort(np.arctan2(*(pts[target_idx] - ELLIPSE[0]).T[::-1]))]
    pick = order[(np.arange(5) * len(order)) // 5]  # evenly spread around the ellipse
    A, B, C, D, P0 = (pts[i] for i in pick)
    tau0 = inv.conic_cross_ratio(P0, A, B, C, D)
    rest = np.setdiff1d(np.arange(len(pts)), pick[:4])
    tau = inv.conic_cross_ratio(pts[rest], A, B, C, D)
    accepted = np.abs(tau - tau0) <= rtol * abs(tau0)
    kinds = kind[rest]
    with style():
        fig, (ax1, ax2) = new_figure(1, 2, width=FIG_WIDTH, height=4.3, width_ratios=[1.25, 1])
        ax1.plot(*pts[rest][~accepted].T, "o", color="#BBBBBB", ms=4, label="rejected")
        ax1.plot(*pts[rest][accepted].T, "o", color=COLORS["camera"], ms=5, label="same cross ratio")
        ax1.plot(*np.array([A, B, C, D]).T, "s", color="black", ms=7, label="hypothesis A, B, C, D")
        ax1.set_aspect("equal")
        hits = int(np.sum(accepted & (kinds == "target")))
        false = int(np.sum(accepted & (kinds != "target")))
        label(ax1, "x", "y", f"edge points: {hits} of {int(np.sum(kinds == 'target'))} on the ellipse\n"
              f"and {false} of {int(np.sum(kinds != 'target'))} others accepted")
        ax1.title.set_fontsize(10.5)
        # Zoom on the reference value, where the test is decided; the rest is counted, not drawn.
        lo, hi = tau0 - 0.8, tau0 + 0.8
        inside = (tau >= lo) & (tau <= hi)
        bins = np.linspace(lo, hi, 81)
        groups = (("target", COLORS["camera"]), ("other ellipse", COLORS["weak"]), ("line", COLORS["object"]),
                  ("clutter", COLORS["guide"]))
        ax2.hist([tau[inside & (kinds == name)] for name, _ in groups], bins=bins, stacked=True,
                 color=[c for _, c in groups], label=[name for name, _ in groups])
        ax2.axvspan(tau0 * (1 - rtol), tau0 * (1 + rtol), color=COLORS["camera"], alpha=0.12, lw=0,
                    label=f"accepted ($\\pm${100 * rtol:g} %)")
        ax2.set_xlim(lo, hi)
        label(ax2, "cross ratio of PA, PB, PC, PD", "number of edge points",
              f"reference {tau0:.3f}\n({int(np.sum(~inside))} points off this range)")
        ax2.title.set_fontsize(10.5)
        # One legend under both panels: inside either it would cover points.
        handles, labels = [], []
        for a in (ax1, ax2):
            h, lab = a.get_legend_handles_labels()
            handles, labels = handles + h, labels + lab
        fig.legend(handles, labels, loc="outside lower center", ncol=4, fontsize=9.5, columnspacing=1.0)
        fig.suptitle("Ellipse detection by the cross ratio of A, B, C, D")
    return fig


# ----------------------------------------------------------------------------- animations


#: Positions of the four points A, B, C, D on the floor line y = 1 of :func:`cross_ratio_animation` (x).
CROSS_RATIO_POINTS = (-1.2, -0.3, 0.5, 1.6)


def cross_ratio_views(n_frames=48, t=CROSS_RATIO_POINTS):
    """Four floor points on a line photographed by a camera that circles and climbs around them.

    Returns
    -------
    dict
        ``"X"`` (4, 3) the points A, B, C, D; ``"p"`` (n_frames, 4, 2) their images;
        ``"cross_ratio"`` (n_frames,) :func:`camtheory.invariants.cross_ratio` of each image;
        ``"simple_ratio"`` (n_frames,) the image's AB / BC; ``"true"`` the cross ratio of the 3-D points.
    """
    n = int(n_frames)
    if n < 2:
        raise ValueError(f"n_frames must be at least 2, got {n_frames!r}")
    t = as_array(t, "t", (4,), allow_batch=False)
    X = np.column_stack([t, np.ones(4), np.zeros(4)])
    s = np.linspace(0.0, 1.0, n)
    az = np.radians(-120.0 + 95.0 * s)
    eyes = np.column_stack([3.2 * np.cos(az), 1.0 + 3.2 * np.sin(az), 1.0 + 1.8 * s])
    targets = np.column_stack([0.25 * np.sin(2 * np.pi * s), np.ones(n), np.zeros(n)])
    p = np.array([look_at_camera(e, g).project(X) for e, g in zip(eyes, targets)])
    cr = np.asarray(inv.cross_ratio(p[:, 0], p[:, 1], p[:, 2], p[:, 3]))
    ab = np.linalg.norm(p[:, 1] - p[:, 0], axis=1)
    bc = np.linalg.norm(p[:, 2] - p[:, 1], axis=1)
    return {"X": X, "p": p, "cross_ratio": cr, "simple_ratio": ab / bc,
            "true": float(inv.cross_ratio(*X))}


def cross_ratio_animation(n_frames=48, t=CROSS_RATIO_POINTS):
    """A cross ratio that stays put while the camera moves (data of :func:`cross_ratio_views`).

    Left: the image of the four collinear floor points A, B, C, D as the camera circles and climbs; their
    spacing changes from frame to frame. Right: over the frames, the cross ratio of the four image points
    (solid) and the simple ratio AB / BC (dashed), with the current frame marked: the first stays on the
    cross ratio of the points themselves (grey dotted), the second does not.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        ``n_frames`` frames of a two-panel figure.
    """

    d = cross_ratio_views(n_frames, t)
    p = d["p"]
    rows, cols = IMAGE_SHAPE
    frames = np.arange(len(p))
    with style():
        fig, (ax, axr) = new_figure(1, 2, width=7.6, height=3.5, width_ratios=[1.25, 1])
        image_axes(ax, cols, rows, xlabel="c (px)", ylabel="r (px)")
        (line,) = ax.plot([], [], color=COLORS["guide"], lw=1.2)
        (dots,) = ax.plot([], [], "o", color=COLORS["object"], ms=8)
        names = [ax.text(0, 0, n, fontsize=12, color=COLORS["object"], ha="center", va="bottom")
                 for n in "ABCD"]
        axr.plot(frames, d["cross_ratio"], color="black", lw=2, label="cross ratio (A, B; C, D)")
        axr.plot(frames, d["simple_ratio"], color=COLORS["image"], lw=2, ls="--", label="simple ratio AB / BC")
        axr.axhline(d["true"], color=COLORS["guide"], ls=":", lw=1.2)
        (m1,) = axr.plot([], [], "o", color="black", ms=8, zorder=3)  # over the guides
        (m2,) = axr.plot([], [], "s", color=COLORS["image"], ms=8, zorder=3)
        hi = max(d["simple_ratio"].max(), d["cross_ratio"].max())
        axr.set_ylim(0, 1.45 * hi)
        axr.legend(loc="upper center", fontsize=10)
        label(axr, "frame", "ratio", "Over the frames")

    def update(k):
        q = p[k]
        ext = np.array([q[0] - 0.25 * (q[3] - q[0]), q[3] + 0.25 * (q[3] - q[0])])
        line.set_data(*ext.T)
        dots.set_data(*q.T)
        for txt, point in zip(names, q):
            txt.set_position((point[0], point[1] - 14))
        m1.set_data([k], [d["cross_ratio"][k]])
        m2.set_data([k], [d["simple_ratio"][k]])
        ax.set_title(f"frame {k + 1}: cross ratio {d['cross_ratio'][k]:.3f}, AB/BC {d['simple_ratio'][k]:.2f}",
                     fontsize=11)
        return []

    return new_animation(fig, update, len(p), interval=150, animated=[line, dots, *names, m1, m2, ax.title])
