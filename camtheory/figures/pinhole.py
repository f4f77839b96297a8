"""Figures of chapter 1: the pinhole camera and the thin lens.

* :func:`image_planes_scene` / :func:`image_planes_figure` -- 3-D: the
  physical image plane behind the pinhole (inverted image) and the virtual
  image plane in front of it (upright image), with the rays through the centre.
* :func:`image_planes_2d_figure` -- the two images side by side, as (u, v).
* :func:`thin_lens_diagram_figure` -- the thin lens ray diagram: where the
  image forms and why the pinhole's ``f`` is the image distance.
* :func:`thin_lens_figure` -- image distance against object distance for a
  few focal lengths, and how fast it approaches the focal length.

All numbers come from :mod:`camtheory.pinhole`.
"""

import numpy as np

from camtheory import pinhole
from camtheory._validate import as_points, as_scalar

from ._style import COLORS, label, new_figure, style

#: An asymmetric letter "F" (camera-frame x_c, y_c; y_c points down), so that
#: a flip about either axis is visible in its image.
F_SHAPE = np.array([
    [-0.30, 0.80], [-0.30, -0.80], [0.45, -0.80],   # stem and top bar
    [-0.30, -0.10], [0.25, -0.10],                   # middle bar
])
#: Polyline segments of :data:`F_SHAPE` as index pairs.
F_EDGES = np.array([[0, 1], [1, 2], [3, 4]])


def letter_f(zo, scale=1.0, offset=(0.0, 0.0)):
    """Return the vertices of the letter F at depth `zo` in the camera frame.

    Parameters
    ----------
    zo : float
        Depth z_c of the letter's plane (positive: in front of the camera).
    scale : float
        Size factor (the letter is 1.6 * scale high).
    offset : sequence of 2 floats
        Shift in (x_c, y_c).

    Returns
    -------
    ndarray, shape (5, 3)
        Vertices; connect them with :data:`F_EDGES`.
    """
    zo = as_scalar(zo, "zo", nonzero=True)
    scale = as_scalar(scale, "scale", positive=True)
    xy = scale * F_SHAPE + np.asarray(offset, dtype=float)
    return np.column_stack([xy, np.full(len(xy), zo)])


def image_planes_scene(f=1.5, zo=3.5, scale=1.0, window_size=None):
    """3-D scene: the physical (inverted) and virtual (upright) image planes of a pinhole.

    The pinhole is at the origin of the camera frame and looks along +z_c.
    An "F" stands at depth `zo`; each of its corners sends a ray through the
    pinhole. The ray meets the physical image plane ``z_c = -f`` behind the
    pinhole, where the image is upside down and mirrored, and crosses the
    virtual image plane ``z_c = +f`` in front of it, where the same image is
    upright. The image points are computed with
    :func:`camtheory.pinhole.image_plane_point` in both models.

    Parameters
    ----------
    f : float
        Image distance (pinhole to image plane), positive.
    zo : float
        Depth of the object, larger than `f`.
    scale : float
        Size of the letter.
    window_size : tuple of int, optional
        Render size in pixels.

    Returns
    -------
    pyvista.Plotter
    """
    from . import _scene

    f = as_scalar(f, "f", positive=True)
    zo = as_scalar(zo, "zo", positive=True)
    if zo <= f:
        raise ValueError(f"zo must be larger than f = {f} so the object stands beyond the virtual plane, got {zo}")
    X = letter_f(zo, scale)
    U_phys = pinhole.image_plane_point(X, f, model="physical")
    U_virt = pinhole.image_plane_point(X, f, model="virtual")
    # 3-D positions of the image points: (u, v) on the plane z_c = -f or +f.
    P_phys = np.column_stack([U_phys, np.full(len(X), -f)])
    P_virt = np.column_stack([U_virt, np.full(len(X), f)])

    pl = _scene.new_plotter(**({"window_size": window_size} if window_size else {}))
    # Seen from the side and a little above, so the optical axis runs left to right.
    _scene.set_view(pl, position=(-1.5 * zo, -0.7 * zo, -0.9 * zo), focal_point=(0.0, 0.0, 0.35 * zo), view_angle=18)
    r = 0.012 * zo  # tube radius, proportional to the scene size
    half = 1.15 * scale * f / zo + 0.05 * f   # image planes a little larger than the images
    _scene.add_rectangle(pl, (0, 0, -f), (1, 0, 0), (0, 1, 0), half, half, COLORS["image"], opacity=0.18,
                         edge_radius=0.4 * r)
    _scene.add_rectangle(pl, (0, 0, f), (1, 0, 0), (0, 1, 0), half, half, COLORS["camera"], opacity=0.18,
                         edge_radius=0.4 * r)
    # Object, rays and the two images.
    for a, b in F_EDGES:
        _scene.add_segments(pl, X[a], X[b], COLORS["object"], 1.6 * r)
        _scene.add_segments(pl, P_phys[a], P_phys[b], COLORS["image"], 0.8 * r)
        _scene.add_segments(pl, P_virt[a], P_virt[b], COLORS["camera"], 0.8 * r)
    _scene.add_segments(pl, X, P_phys, COLORS["guide"], 0.25 * r, opacity=0.8)
    # The optical axis, from behind the physical plane to past the object, with an arrow head at +z_c.
    _scene.add_segments(pl, (0, 0, -1.6 * f), (0, 0, 1.3 * zo), "black", 0.3 * r)
    _scene.add_arrow(pl, (0, 0, 1.3 * zo), (0, 0, 0.12 * zo), "black", radius=0.3 * r, tip_fraction=0.6)
    _scene.add_points(pl, [[0.0, 0.0, 0.0]], "black", 1.6 * r)
    h = 0.06 * zo
    down = 1.5 * h * np.array([0.0, 1.0, 0.0])  # y_c points down the screen
    left = -1.5 * h * _scene.screen_right(pl)
    # Straight above the pinhole the rays leave a gap (they come from the upper left and leave to the lower right).
    _scene.add_label(pl, "pinhole", (0, 0, 0), 0.95 * h, offset=-1.0 * down)
    # Plane names above the planes: below them the rays from the foot of the F cross.
    _scene.add_label(pl, "physical plane", (0, -half, -f), 0.95 * h, COLORS["image"], offset=-1.75 * down)
    _scene.add_label(pl, "z_c = -f", (0, -half, -f), 0.95 * h, COLORS["image"], offset=-0.8 * down)
    _scene.add_label(pl, "virtual plane", (0, -half, f), 0.95 * h, COLORS["camera"], offset=-1.75 * down)
    _scene.add_label(pl, "z_c = +f", (0, -half, f), 0.95 * h, COLORS["camera"], offset=-0.8 * down)
    _scene.add_label(pl, "object", X[0], 1.1 * h, COLORS["object"], offset=1.3 * down)
    _scene.add_label(pl, "optical axis z_c", (0, 0, 1.42 * zo), 1.15 * h, offset=3.4 * left + 0.3 * down)
    _scene.fit_view(pl, zoom=1.6, dolly=True)
    return pl


def image_planes_figure(f=1.5, zo=3.5, scale=1.0, interactive=None):
    """Rendered :func:`image_planes_scene` as a matplotlib figure; optionally also an interactive page.

    Parameters
    ----------
    f, zo, scale : float
        As for :func:`image_planes_scene`.
    interactive : str, optional
        If given, the scene is also exported to
        ``<interactive>.html`` in :func:`camtheory.figures.interactive_dir` (the book's own
        ``book/_generated/interactive`` while it is built).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from . import _scene

    pl = image_planes_scene(f=f, zo=zo, scale=scale)
    return _scene.scene_figure(pl, crop=True, interactive=interactive)


def image_planes_2d_figure(f=1.0, zo=4.0, scale=1.0):
    """The object and its two pinhole images, each drawn in its own (u, v) axes.

    Left: the object in (x_c, y_c). Middle: the image on the physical plane,
    ``u = -f x_c / z_c``, as seen from behind the camera (looking along
    +z_c, the way the sensor is read out). Right: the virtual image,
    ``u = f x_c / z_c``. v points down in all three, as in an image.

    Returns
    -------
    matplotlib.figure.Figure
        Three axes, each with the three strokes of the letter F.
    """
    X = letter_f(zo, scale)
    U_phys = pinhole.image_plane_point(X, f, model="physical")
    U_virt = pinhole.image_plane_point(X, f, model="virtual")
    panels = [
        (X[:, :2], COLORS["object"], f"object at $z_c = {zo:g}$", "$x_c$", "$y_c$"),
        (U_phys, COLORS["image"], "physical: $u = -f\\,x_c/z_c$", "u", "v"),
        (U_virt, COLORS["camera"], "virtual: $u = +f\\,x_c/z_c$", "u", "v"),
    ]
    with style():
        fig, axes = new_figure(1, 3, height=3.2)
        for ax, (pts, color, title, xl, yl) in zip(axes, panels):
            for a, b in F_EDGES:
                ax.plot(pts[[a, b], 0], pts[[a, b], 1], color=color, lw=3, solid_capstyle="round")
            ax.plot(*pts[0], "o", color=color, ms=6)  # the foot of the stem, to follow it through the flip
            lim = 1.2 * np.abs(pts).max()
            ax.set_xlim(-lim, lim)
            ax.set_ylim(lim, -lim)  # v (and y_c) downwards
            ax.set_aspect("equal")
            ax.axhline(0, color=COLORS["guide"], lw=0.8)
            ax.axvline(0, color=COLORS["guide"], lw=0.8)
            units = " (units of f)" if xl == "u" else ""
            label(ax, xl + units, yl + units, title)
        fig.suptitle(f"The same central projection, two image planes (f = {f:g})")
    return fig


def thin_lens_diagram_figure(f=1.0, zo=3.0, h=0.6):
    """Thin-lens ray diagram: an object arrow, its image and the three principal rays.

    The lens sits at x = 0 with its optical axis horizontal; the object is
    an arrow of height `h` at distance `zo` on the left. The image forms at
    the image distance ``zi`` of :func:`camtheory.pinhole.thin_lens_image_distance`,
    inverted, with height ``-h zi / zo``. The ray through the lens centre is
    the pinhole ray; a pinhole camera with image distance ``zi`` (not `f`)
    reproduces this image.

    Parameters
    ----------
    f : float
        Focal length of the lens (f_lens in the figure's labels; the pinhole model's f is zi).
    zo : float
        Object distance, larger than `f` (a real image).
    h : float
        Object height.

    Returns
    -------
    matplotlib.figure.Figure
        One axes with the lens, the two arrows and three rays.
    """
    f = as_scalar(f, "f", positive=True)
    zo = as_scalar(zo, "zo", positive=True)
    h = as_scalar(h, "h", positive=True)
    if zo <= f:
        raise ValueError(f"zo must be larger than f = {f} for a real image, got {zo}")
    zi = pinhole.thin_lens_image_distance(f, zo)
    hi = -h * zi / zo  # magnification -zi/zo
    top_o, top_i = np.array([-zo, h]), np.array([zi, hi])
    with style():
        fig, ax = new_figure(height=4.0)
        ax.axhline(0, color="black", lw=0.8)
        lens_h = 1.5 * max(h, abs(hi))
        ax.annotate("", xy=(0, lens_h), xytext=(0, -lens_h),
                    arrowprops=dict(arrowstyle="<->", color=COLORS["camera"], lw=2.5))
        ax.text(0, lens_h * 1.04, "thin lens", ha="center", va="bottom", color=COLORS["camera"])
        for x in (-f, f):
            ax.plot(x, 0, "o", color="black", ms=4)
        ax.text(-f, -0.12 * lens_h, "F", ha="center", va="top")
        ax.text(f, -0.12 * lens_h, "F'", ha="center", va="top")
        ax.annotate("", xy=top_o, xytext=(-zo, 0), arrowprops=dict(arrowstyle="-|>", color=COLORS["object"], lw=2.5))
        ax.annotate("", xy=top_i, xytext=(zi, 0), arrowprops=dict(arrowstyle="-|>", color=COLORS["image"], lw=2.5))
        ax.text(-zo, h * 1.08, "object", ha="center", va="bottom", color=COLORS["object"])
        ax.text(zi, hi * 1.1, "image", ha="center", va="top", color=COLORS["image"])
        # 1: parallel to the axis, refracted through F'.  2: straight through the centre (the pinhole ray).
        # 3: through F, leaves parallel to the axis.
        ray = dict(lw=1.3)
        ax.plot([-zo, 0, zi], [h, h, hi], color=CYCLE_RAYS[0], label="parallel ray, then through F'", **ray)
        ax.plot([-zo, zi], [h, hi], color=CYCLE_RAYS[1], label="central ray (the pinhole ray)", **ray)
        ax.plot([-zo, 0, zi], [h, hi, hi], color=CYCLE_RAYS[2], label="ray through F, then parallel", **ray)
        ax.annotate("", xy=(0, -1.25 * lens_h), xytext=(zi, -1.25 * lens_h),
                    arrowprops=dict(arrowstyle="<->", color="black", lw=1))
        ax.text(zi / 2, -1.22 * lens_h, f"image distance $z_i = {zi:.3g}$", ha="center", va="bottom")
        ax.annotate("", xy=(-zo, -1.25 * lens_h), xytext=(0, -1.25 * lens_h),
                    arrowprops=dict(arrowstyle="<->", color="black", lw=1))
        ax.text(-zo / 2, -1.22 * lens_h, f"object distance $z_o = {zo:.3g}$", ha="center", va="bottom")
        ax.set_xlim(-zo * 1.12, zi * 1.12 + 0.1 * zo)
        ax.set_ylim(-1.4 * lens_h, 1.25 * lens_h)
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=3, fontsize=9, frameon=False)
        label(ax, "distance along the optical axis (units of $f_\\mathrm{lens}$)", "height",
              f"Thin lens, $f_\\mathrm{{lens}} = {f:g}$: $1/f_\\mathrm{{lens}} = 1/z_o + 1/z_i$")
        ax.grid(False)
    return fig


#: Colours of the three principal rays.
CYCLE_RAYS = ("#E69F00", "#000000", "#56B4E9")


def thin_lens_figure(focal_lengths_mm=(8.0, 25.0, 50.0), zo_range_m=(0.1, 100.0)):
    """Image distance of a thin lens against object distance, and its excess over the focal length.

    The lens's focal length is written f_lens throughout (the pinhole model's f is the image distance zi).
    Left: ``zi`` (mm) against ``zo`` (m, log scale) for each focal length,
    with the focal length as a dashed asymptote. Right: the relative excess
    ``(zi - f_lens) / f_lens = f_lens / (zo - f_lens)`` against ``zo / f_lens`` (log-log), the error
    made by taking the pinhole's image distance equal to the focal length;
    the 1 % and 5 % levels are marked.

    Parameters
    ----------
    focal_lengths_mm : sequence of float
        Focal lengths in millimetres.
    zo_range_m : (float, float)
        Object distances plotted on the left, in metres; values not beyond
        the focal length are skipped.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes; the left has one solid curve and one dashed asymptote per
        focal length, the right has the single excess curve.
    """
    focal = np.atleast_1d(np.asarray(focal_lengths_mm, dtype=float))
    if focal.ndim != 1 or focal.size == 0 or np.any(~np.isfinite(focal)) or np.any(focal <= 0):
        raise ValueError(f"focal_lengths_mm must be a non-empty sequence of positive numbers, got {focal_lengths_mm!r}")
    lo, hi = (as_scalar(v, "zo_range_m", positive=True) for v in zo_range_m)
    if not hi > lo:
        raise ValueError(f"zo_range_m must be (low, high) with high > low, got {zo_range_m!r}")
    zo_mm = np.geomspace(lo, hi, 400) * 1000.0
    ratio = np.geomspace(2.0, 1e4, 400)  # zo / f_lens
    with style():
        fig, (ax1, ax2) = new_figure(1, 2, height=3.8)
        for k, fmm in enumerate(focal):
            zo = zo_mm[zo_mm > 1.05 * fmm]
            zi = pinhole.thin_lens_image_distance(fmm, zo)
            line, = ax1.plot(zo / 1000.0, zi, label=f"$f_\\mathrm{{lens}}$ = {fmm:g} mm")
            ax1.axhline(fmm, color=line.get_color(), ls="--", lw=1)
        ax1.set_xscale("log")
        ax1.set_ylim(0, 2.2 * focal.max())
        ax1.legend(title="dashed: $z_i = f_\\mathrm{lens}$")
        label(ax1, "object distance $z_o$ (m)", "image distance $z_i$ (mm)", "Image distance falls to $f_\\mathrm{lens}$")
        excess = pinhole.image_distance_excess(1.0, ratio)
        ax2.loglog(ratio, 100 * excess, color=COLORS["error"])
        for level in (5, 1):
            ax2.axhline(level, color=COLORS["guide"], ls=":", lw=1)
            zo_level = 1 + 100 / level  # f_lens / (zo - f_lens) = level %
            ax2.plot(zo_level, level, "o", color="black", ms=4)
            ax2.annotate(f"{level} % at $z_o = {zo_level:.0f}\\,f_\\mathrm{{lens}}$", (zo_level, level), xytext=(8, 6),
                         textcoords="offset points")
        label(ax2, "$z_o / f_\\mathrm{lens}$", "$(z_i - f_\\mathrm{lens})/f_\\mathrm{lens}$ (%)",
              "Excess of $z_i$ over $f_\\mathrm{lens}$")
    return fig
