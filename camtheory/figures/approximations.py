"""Figures of chapter 4: weak perspective, orthographic, scaled orthographic, para-perspective.

* :func:`depth_spread_figure` -- full versus weak perspective images of the
  same box as its depth spread ``dz / zbar`` grows.
* :func:`weak_error_figure` -- the weak-perspective pixel error against
  ``dz / zbar``, on and off the optical axis, quantifying the "dz < zbar/20"
  rule; and the same error relative to the distance from the principal point.
* :func:`model_gallery_figure` -- one off-axis box through every model, each
  image drawn over the full perspective image.
* :func:`offaxis_error_figure` -- weak perspective against para-perspective as
  the object moves away from the optical axis.
* :func:`projection_rays_scene` / :func:`projection_rays_figure` -- 3-D:
  converging perspective rays, parallel orthographic rays, and the oblique
  parallel rays of para-perspective.

All projections are :meth:`camtheory.camera.Camera.project`.
"""

import numpy as np

from camtheory._validate import as_scalar

from ._objects import IMAGE_SHAPE, box, default_camera, draw_wireframe, lattice
from ._style import COLORS, FIG_WIDTH, image_axes, label, new_animation, new_figure, style

#: Reference depth of the chapter's experiments (object centroid depth), scene units.
ZBAR = 5.0

#: Colours and display names of the models.
MODEL_STYLE = {
    "perspective": (COLORS["perspective"], "full perspective"),
    "weak_perspective": (COLORS["weak"], "weak perspective"),
    "orthographic": (COLORS["orthographic"], "orthographic"),
    "scaled_orthographic": (COLORS["scaled"], "scaled orthographic"),
    "paraperspective": (COLORS["para"], "para-perspective"),
    "affine": (COLORS["affine"], "affine (centroid)"),
}


def aligned_camera(offset=(0.0, 0.0), zbar=ZBAR):
    """The default interior parameters with R = I and the object centroid at ``(offset * zbar, zbar)``.

    With R = I the object's z axis is the optical axis, so a box of depth
    ``2 dz`` has exactly the depth spread ``dz`` about its centroid.

    Parameters
    ----------
    offset : (float, float)
        Centroid direction ``(xbar_c / zbar, ybar_c / zbar)`` (tangent of the
        off-axis angle).
    zbar : float
        Centroid depth, positive.
    """
    zbar = as_scalar(zbar, "zbar", positive=True)
    ox, oy = (float(o) for o in offset)
    return default_camera(T=(ox * zbar, oy * zbar, zbar), omega=0.0, phi=0.0, kappa=0.0)


def spread_box(rel_spread, size=1.0, zbar=ZBAR):
    """A box of side `size` whose depth is ``2 * rel_spread * zbar`` (half-depth dz = rel_spread * zbar).

    Returns
    -------
    X : ndarray, shape (8, 3)
    edges : ndarray, shape (12, 2)
    """
    rel_spread = as_scalar(rel_spread, "rel_spread", positive=True)
    if not rel_spread < 1:
        raise ValueError(f"rel_spread must be below 1 (the box must stay in front of the camera), got {rel_spread}")
    return box(size, size, 2 * rel_spread * as_scalar(zbar, "zbar", positive=True))


def depth_spread_figure(spreads=(0.02, 0.1, 0.3), offset=(0.12, 0.08), size=1.5):
    """Full and weak perspective images of a box as its depth spread grows.

    One panel per relative depth spread ``dz / zbar``: the box (R = I, so its
    front and back faces are parallel to the image) is drawn under full
    perspective (blue) and weak perspective (orange, dashed). Under weak
    perspective every point is divided by the same depth, so the front and
    back faces come out the same size and coincide.

    Parameters
    ----------
    spreads : sequence of float
        Relative half-depths ``dz / zbar``, each in (0, 1).
    offset : (float, float)
        Off-axis direction of the centroid, see :func:`aligned_camera`.
    size : float
        Width and height of the box.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per spread, each with 12 perspective and 12 weak edges.
    """
    cam = aligned_camera(offset)
    rows, cols = IMAGE_SHAPE
    with style():
        fig, axes = new_figure(1, len(spreads), width=FIG_WIDTH, height=2.93)
        for ax, rel in zip(np.atleast_1d(axes), spreads):
            X, edges = spread_box(rel, size)
            p_full = cam.project(X)
            p_weak = cam.project(X, "weak_perspective")
            err = np.abs(p_full - p_weak).max()
            draw_wireframe(ax, p_full, edges, COLORS["perspective"], lw=2, label="full perspective")
            draw_wireframe(ax, p_weak, edges, COLORS["weak"], lw=2, ls="--", label="weak perspective")
            image_axes(ax, cols, rows, title=f"$dz/\\bar z$ = {rel:g}\nmax error {err:.0f} px",
                       xlabel="c (px)", ylabel="r (px)")
            ax.title.set_fontsize(10)
        # Below the panels: inside one it would cover the drawing.
        fig.legend(*np.atleast_1d(axes)[0].get_legend_handles_labels(), loc="outside lower center", ncol=2)
    return fig


def weak_errors(rel_spreads, offset=(0.0, 0.0), size=1.0, n=5):
    """Weak-perspective errors of a box-filling lattice, for each relative depth spread.

    Parameters
    ----------
    rel_spreads : array_like, shape (K,)
        Relative half-depths ``dz / zbar``.
    offset : (float, float)
        Off-axis direction of the centroid.
    size : float
        Width and height of the box.
    n : int
        Lattice points per axis.

    Returns
    -------
    max_px : ndarray, shape (K,)
        Largest pixel error ``|p_full - p_weak|`` over the lattice.
    max_rel : ndarray, shape (K,)
        Largest error relative to the distance of the true image point from
        the principal point, ``|p_full - p_weak| / |p_full - (c0, r0)|``.
    """
    cam = aligned_camera(offset)
    pp = np.array([cam.c0, cam.r0])
    max_px, max_rel = [], []
    for rel in np.asarray(rel_spreads, dtype=float):
        X = lattice(size, size, 2 * rel * ZBAR, n=n)
        p_full = cam.project(X)
        err = np.linalg.norm(p_full - cam.project(X, "weak_perspective"), axis=1)
        dist = np.linalg.norm(p_full - pp, axis=1)
        ok = dist > 1e-9 * cam.sx  # a point imaged at the principal point has no relative error to speak of
        max_px.append(err.max())
        max_rel.append((err[ok] / dist[ok]).max())
    return np.array(max_px), np.array(max_rel)


def weak_error_figure(offsets=((0.0, 0.0), (0.2, 0.15)), size=1.0):
    """The "dz < zbar / 20" rule, quantified.

    Left: the largest weak-perspective pixel error over a box (R = I, side
    `size`, at depth ``zbar = 5``) against its relative depth spread, for a
    box on the optical axis and one off it; the rule's threshold 1/20 and the
    1-pixel level are marked. Right: the same error divided by the distance
    of the true image point from the principal point. Its maximum is
    ``dz / zbar`` itself: the rule bounds the *relative* image error by 5 %,
    and the error in pixels is 5 % of how far from the image centre the
    point is imaged.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes with one curve per offset each (plus guide lines).
    """
    rel = np.geomspace(0.003, 0.5, 40)
    with style():
        fig, (ax1, ax2) = new_figure(1, 2, height=3.9)
        for k, off in enumerate(offsets):
            px, relerr = weak_errors(rel, off, size)
            name = "on axis" if np.allclose(off, 0) else f"off axis ($\\bar x_c/\\bar z$ = {off[0]:g})"
            ax1.loglog(rel, px, color=("#0072B2", "#D55E00", "#009E73")[k % 3], label=name)
            ax2.loglog(rel, 100 * relerr, color=("#0072B2", "#D55E00", "#009E73")[k % 3], label=name)
        for ax in (ax1, ax2):
            ax.axvline(1 / 20, color=COLORS["guide"], ls="--", lw=1.2)
            ax.text(1 / 20 * 1.08, 0.04, "$dz = \\bar z/20$", transform=ax.get_xaxis_transform(), fontsize=9)
        ax1.axhline(1.0, color="black", ls=":", lw=1)
        ax1.text(0.12, 1.1, "1 pixel", fontsize=9)
        ax2.axhline(5.0, color="black", ls=":", lw=1)
        ax2.text(0.0035, 5.6, "5 %", fontsize=9)
        # One legend for both panels (the same curves), under them: inside, it would cover a curve.
        fig.legend(*ax1.get_legend_handles_labels(), loc="outside lower center", ncol=2)
        label(ax1, "relative depth spread $dz/\\bar z$", "largest error (px)", "Weak perspective: pixel error")
        label(ax2, "relative depth spread $dz/\\bar z$", "error / distance from $(c_0, r_0)$ (%)",
              "Relative to the image offset")
    return fig


#: The models of :func:`model_gallery_figure`, in the two figures of the book: the three that give one and
#: the same image (with the truth), then the two that differ from it.
GALLERY_GROUPS = (("perspective", "weak_perspective", "scaled_orthographic", "affine"),
                  ("paraperspective", "orthographic"))


def model_gallery_figure(offset=(0.25, 0.15), rel_spread=0.12, size=1.5, angles=(0.35, -0.5, 0.15),
                         models=GALLERY_GROUPS[0]):
    """One box, the approximations: each image over the full perspective image (grey).

    The box is off the optical axis and turned, with depth spread
    ``rel_spread``. Weak perspective and scaled orthographic (with
    ``s = f / zbar``) give the same image; the affine camera of eq. 17 is
    weak perspective written about the centroid and gives it too;
    para-perspective follows the perspective image much more closely off the
    axis; orthographic ignores depth altogether and images the box at its
    true size (``s = 1``), so it is drawn on its own, larger, scale.

    Parameters
    ----------
    models : sequence of str
        One to four of the keys of :data:`MODEL_STYLE` (one panel each; the book shows
        :data:`GALLERY_GROUPS`, two figures).

    Returns
    -------
    matplotlib.figure.Figure
        One axes per model: two by two for four models, else one row.
    """
    models = list(models)
    if not 1 <= len(models) <= 4 or any(m not in MODEL_STYLE for m in models):
        raise ValueError(f"models must be one to four of {sorted(MODEL_STYLE)}, got {models!r}")
    from camtheory.camera import Camera
    from camtheory.rotations import euler_to_matrix

    base = aligned_camera(offset)
    cam = Camera(base.f, base.sx, base.sy, base.c0, base.r0, euler_to_matrix(*angles), base.T)
    X, edges = box(size, size, 2 * rel_spread * ZBAR)
    p_full = cam.project(X)
    rows, cols = IMAGE_SHAPE
    shape = (2, 2) if len(models) == 4 else (1, len(models))
    with style():
        fig, axes = new_figure(*shape, width=FIG_WIDTH if len(models) > 1 else 5.0,
                               height=6.4 if shape[0] == 2 else 3.6)
        for ax, model in zip(np.ravel(axes), models):
            color, name = MODEL_STYLE[model]
            p = cam.project(X, model)
            if model != "perspective":
                draw_wireframe(ax, p_full, edges, COLORS["guide"], lw=1.2, ls="--", zorder=1)
            draw_wireframe(ax, p, edges, color if model != "scaled_orthographic" else "#B8A000", lw=2)
            err = np.linalg.norm(p - p_full, axis=1).max()
            title = f"{name}\n(the truth)" if model == "perspective" else f"{name}\nmax error {err:.0f} px"
            if model == "orthographic":
                # True size: the image is sx * (object size), several times the perspective image.
                lo, hi = np.minimum(p.min(0), p_full.min(0)), np.maximum(p.max(0), p_full.max(0))
                pad = 0.08 * (hi - lo).max()
                ax.set_xlim(lo[0] - pad, hi[0] + pad)
                ax.set_ylim(hi[1] + pad, lo[1] - pad)
                ax.set_aspect("equal")
                label(ax, "c (px)", "r (px)", f"{name} (own scale)\nmax error {err:.0f} px")
            else:
                image_axes(ax, cols, rows, title=title, xlabel="c (px)", ylabel="r (px)")
            ax.title.set_fontsize(10.5)
        fig.suptitle(f"An off-axis box ($dz/\\bar z$ = {rel_spread:g}); grey dashed: full perspective", fontsize=11)
    return fig


def offaxis_errors(offsets, rel_spread=0.05, size=1.0, n=5):
    """Largest pixel errors of weak perspective and para-perspective for a box moved off axis.

    Parameters
    ----------
    offsets : array_like, shape (K,)
        ``xbar_c / zbar`` of the centroid (moved along x_c).
    rel_spread : float
        Relative half-depth of the box.

    Returns
    -------
    weak, para : ndarray, shape (K,)
        Largest ``|p_full - p_model|`` over a lattice filling the box, pixels.
    """
    X = lattice(size, size, 2 * rel_spread * ZBAR, n=n)
    weak, para = [], []
    for o in np.asarray(offsets, dtype=float):
        cam = aligned_camera((o, 0.0))
        p = cam.project(X)
        weak.append(np.linalg.norm(cam.project(X, "weak_perspective") - p, axis=1).max())
        para.append(np.linalg.norm(cam.project(X, "paraperspective") - p, axis=1).max())
    return np.array(weak), np.array(para)


def offaxis_error_figure(rel_spread=0.05, size=1.0):
    """Weak perspective against para-perspective as the object leaves the optical axis.

    The box (depth spread ``rel_spread``, the 1/20 rule's limit by default)
    slides along x_c at constant depth. The weak-perspective error grows in
    proportion to the off-axis distance (it is the relative depth times the
    image offset); para-perspective, which projects along the ray to the
    centroid instead of along the optical axis, keeps its error at second
    order in the object's size and stays nearly flat.

    Returns
    -------
    matplotlib.figure.Figure
        One axes with two curves.
    """
    offsets = np.linspace(0.0, 0.3, 31)
    weak, para = offaxis_errors(offsets, rel_spread, size)
    with style():
        fig, ax = new_figure(height=3.8)
        ax.plot(offsets, weak, color=COLORS["weak"], label="weak perspective")
        ax.plot(offsets, para, color=COLORS["para"], label="para-perspective")
        ax.axhline(1.0, color="black", ls=":", lw=1)
        ax.text(0.3, 1.15, "1 pixel", ha="right", va="bottom", fontsize=9)
        ax.legend(loc="upper left")
        ax.set_ylim(bottom=0)
        label(ax, "centroid off-axis direction $\\bar x_c / \\bar z$ (field angle tangent)", "largest error (px)",
              f"Moving off the axis at $dz/\\bar z$ = {rel_spread:g}")
    return fig


#: Colour of each model's projection lines in the 3-D scenes.
RAY_COLORS = {"perspective": COLORS["perspective"], "orthographic": COLORS["orthographic"],
              "paraperspective": COLORS["para"]}


def rays_object(zbar=4.0, offset=0.35):
    """The box of the projection-ray scenes, in camera coordinates, and its centroid.

    A unit box, 1.2 deep, turned and centred at ``(offset * zbar, 0, zbar)``.

    Returns
    -------
    Xc : ndarray, shape (8, 3)
    edges : ndarray, shape (12, 2)
    centroid : ndarray, shape (3,)
    """
    from camtheory.rotations import euler_to_matrix

    zbar = as_scalar(zbar, "zbar", positive=True)
    X, edges = box(1.0, 1.0, 1.2)
    centroid = np.array([float(offset) * zbar, 0.0, zbar])
    return X @ euler_to_matrix(0.4, -0.6, 0.2).T + centroid, edges, centroid


def projection_lines(model, Xc, centroid, f):
    """Where the projection line of each point meets the image plane ``z_c = f``, and the line's far end.

    * ``"perspective"``: the line through the centre; it meets the plane at
      ``f X_c / z_c`` and ends at the centre.
    * ``"orthographic"``: parallel to the optical axis; it meets the plane
      at ``(x_c, y_c, f)`` (u = x_c, the true size).
    * ``"paraperspective"``: parallel to the ray through the centroid; it
      meets the plane at ``X_c - (z_c - f) / zbar * centroid``. This oblique
      parallel projection has the object's size; para-perspective shrinks it
      by ``f / zbar`` about the centroid's image, just as weak perspective
      shrinks the orthographic image (the shape does not depend on which
      fronto-parallel plane the parallel lines are cut by).

    Parameters
    ----------
    model : {"perspective", "orthographic", "paraperspective"}
    Xc : array_like, shape (N, 3)
        Points in the camera frame, in front of the image plane.
    centroid : array_like, shape (3,)
        The reference point of para-perspective (its depth is zbar).
    f : float

    Returns
    -------
    hits : ndarray, shape (N, 3)
        Image points on the plane ``z_c = f``.
    paths : list of (starts, ends)
        The segments to draw, each an (N, 3) pair.
    """
    Xc = np.asarray(Xc, dtype=float)
    centroid = np.asarray(centroid, dtype=float)
    if model == "perspective":
        hits = f * Xc / Xc[:, 2:3]
        return hits, [(Xc, np.zeros_like(Xc))]
    if model == "orthographic":
        hits = np.column_stack([Xc[:, :2], np.full(len(Xc), f)])
        return hits, [(Xc, hits)]
    if model == "paraperspective":
        hits = Xc - ((Xc[:, 2:3] - f) / centroid[2]) * centroid  # along the centroid ray, to z_c = f
        return hits, [(Xc, hits)]
    raise ValueError(f"model must be 'perspective', 'orthographic' or 'paraperspective', got {model!r}")


def projection_rays_scene(model="perspective", f=1.5, zbar=4.0, offset=0.35, window_size=(400, 560), view="top"):
    """3-D scene of the projection lines of one or more models, seen from above or at a slant.

    The object is a box off the optical axis at depth `zbar`; each corner's
    projection line is drawn to the image plane ``z_c = f``, where the
    lines draw the box (see :func:`projection_lines`): converging lines for
    perspective (the image is small, each point scaled by its own f / z_c),
    lines parallel to the optical axis for orthographic projection (the
    image has the box's true size; weak perspective shrinks it by f / zbar),
    lines parallel to the ray through the centroid (grey) for
    para-perspective (again at true size; the model shrinks it by f / zbar).

    ``view="top"``: the viewer looks straight down on the x_c z_c plane (along
    y_c, with a parallel projection: a plan), the optical axis running up the
    screen and x_c to the right, so converging and parallel lines read at a
    glance; the image plane is seen edge-on, as a line. ``view="oblique"``:
    from above, behind and a little to the side, in perspective, so that the
    images drawn on the image plane show (the interactive view starts there).

    Parameters
    ----------
    model : str or sequence of str
        ``"perspective"``, ``"orthographic"``, ``"paraperspective"``, or
        several of them drawn in one scene.
    f, zbar : float
        Image distance and centroid depth.
    offset : float
        ``xbar_c / zbar`` of the centroid.
    window_size : tuple of int
    view : {"top", "oblique"}

    Returns
    -------
    pyvista.Plotter
    """
    from . import _scene

    if view not in ("top", "oblique"):
        raise ValueError(f"view must be 'top' or 'oblique', got {view!r}")
    models = (model,) if isinstance(model, str) else tuple(model)
    if not models:
        raise ValueError("model must name at least one model, got an empty sequence")
    for m in models:
        if m not in RAY_COLORS:
            raise ValueError(f"model must be 'perspective', 'orthographic' or 'paraperspective', got {m!r}")
    f = as_scalar(f, "f", positive=True)
    zbar = as_scalar(zbar, "zbar", positive=True)
    Xc, edges, centroid = rays_object(zbar, offset)
    if Xc[:, 2].min() <= f:
        raise ValueError(f"zbar = {zbar} puts the box across the image plane z_c = f = {f}; use a larger zbar")

    pl = _scene.new_plotter(window_size=window_size)
    focus = np.array([0.45 * centroid[0], 0.0, 0.5 * zbar])
    if view == "top":
        # Straight down the y_c axis (y_c points down, away from this viewer), as a plan: z_c up the screen,
        # x_c to the right.
        _scene.set_view(pl, position=focus + np.array([0.0, -3.0 * zbar, 0.0]), focal_point=focus,
                        up=(0.0, 0.0, 1.0), view_angle=20)
        pl.enable_parallel_projection()
    else:
        # From above, behind and a little to the side: z_c runs up the screen, x_c to the right.
        _scene.set_view(pl, position=focus + np.array([0.3 * zbar, -1.9 * zbar, -1.5 * zbar]), focal_point=focus,
                        up=(0.0, 0.0, 1.0), view_angle=20)
    up, right = _scene.screen_up(pl), _scene.screen_right(pl)
    r = 0.006 * zbar
    h = (0.1 if view == "top" else 0.07) * zbar
    # y_c points away from the viewer (down): only x_c and z_c are drawn.
    _scene.add_frame(pl, (0, 0, 0), np.diag([1.0, 0.0, 1.0]), length=(0.35 * zbar, 0.0, 0.6 * f), labels=("x_c", None, "z_c"),
                     color=COLORS["camera"], label_height=0.8 * h, radius=1.2 * r)
    _scene.add_segments(pl, (0, 0, 0), (0, 0, 1.3 * zbar), "black", 0.3 * r)  # optical axis
    _scene.add_points(pl, [[0.0, 0.0, 0.0]], "black", 2.0 * r)
    _scene.add_label(pl, "centre", (0, 0, 0), 0.8 * h, offset=-0.8 * h * up - 1.2 * h * right)
    _scene.add_segments(pl, Xc[edges[:, 0]], Xc[edges[:, 1]], COLORS["object"], 1.6 * r)
    all_hits = []
    for m in models:
        hits, paths = projection_lines(m, Xc, centroid, f)
        all_hits.append(hits)
        for a, b in paths:
            _scene.add_segments(pl, a, b, RAY_COLORS[m], 0.5 * r, opacity=0.9)
        _scene.add_segments(pl, hits[edges[:, 0]], hits[edges[:, 1]], RAY_COLORS[m], 1.0 * r)
    if "paraperspective" in models:
        # The ray through the centroid, which every para-perspective line is parallel to.
        _scene.add_segments(pl, (0, 0, 0), 1.3 * centroid, COLORS["guide"], 0.45 * r)
        _scene.add_points(pl, [centroid], "black", 1.8 * r)
        _scene.add_label(pl, "centroid ray", 1.3 * centroid, 1.12 * h, COLORS["guide"], offset=0.6 * h * up)
    hits = np.vstack(all_hits)
    lo, hi = np.minimum(hits[:, :2].min(axis=0), 0.0), np.maximum(hits[:, :2].max(axis=0), 0.0)
    center = np.append((lo + hi) / 2, f)
    half = 0.5 * (hi - lo) + 0.15 * f
    _scene.add_rectangle(pl, center, (1, 0, 0), (0, 1, 0), half[0], half[1], COLORS["image"], opacity=0.15,
                         edge_radius=0.4 * r)
    _scene.add_label(pl, "z_c = f", (center[0] + half[0], 0.0, f), 1.12 * h, COLORS["image"],
                     offset=1.2 * h * right - 1.0 * h * up)
    if view == "top":
        _scene.fit_view(pl, zoom=1.05)
    else:
        # A tall window is limited by its width and can be magnified more than a wide one (limited by its height).
        _scene.fit_view(pl, zoom=1.35 if window_size[1] > window_size[0] else 1.0, dolly=True)
    return pl


def projection_rays_figure(models=("perspective", "orthographic", "paraperspective"), interactive=None):
    """Rendered :func:`projection_rays_scene` for each model, side by side.

    Parameters
    ----------
    models : sequence of str
        One panel per model.
    interactive : str, optional
        If given, one scene with the perspective and orthographic lines
        together is also exported to
        ``<interactive>.html`` in :func:`camtheory.figures.interactive_dir` (the book's own
        ``book/_generated/interactive`` while it is built).

    Returns
    -------
    matplotlib.figure.Figure
        One image axes per model.
    """
    from . import _scene

    titles = {"perspective": "perspective", "orthographic": "orthographic", "paraperspective": "para-perspective"}
    size = (400, 560)
    images, heights = [], []
    for m in models:
        pl = projection_rays_scene(m, window_size=size)
        images.append(_scene.render(pl))
        heights.append(_scene.label_heights(pl))
        pl.close()
    if interactive:
        pl = projection_rays_scene(("perspective", "orthographic"), window_size=(880, 560), view="oblique")
        _scene.export_html(pl, interactive)
        pl.close()
    # One crop for all panels (the union of their contents), so that they keep the same scale.
    r0, r1, c0, c1 = _scene.content_box(np.minimum.reduce(images))
    images = [img[r0:r1, c0:c1] for img in images]
    aspect = (r1 - r0) / (c1 - c0)
    with style():
        fig, axes = new_figure(1, len(models), width=FIG_WIDTH, height=8.0 / len(models) * aspect + 0.5)
        for ax, m, img in zip(np.atleast_1d(axes), models, images):
            ax.imshow(img, interpolation="antialiased")
            ax.set_axis_off()
            ax.set_title(titles[m], fontsize=11)
    for ax, img, h in zip(np.atleast_1d(axes), images, heights):
        _scene.record_label_heights(fig, ax, img.shape[1], h)
    return fig


# ----------------------------------------------------------------------------- animations


def dolly_zoom_distances(n_frames=48, near=1.8, far=150.0):
    """Camera distances (to the box's front face) of :func:`dolly_zoom_animation`, geometric from near to far."""
    near = as_scalar(near, "near", positive=True)
    far = as_scalar(far, "far", positive=True)
    if not far > near:
        raise ValueError(f"far must be larger than near, got near = {near}, far = {far}")
    return np.geomspace(near, far, int(n_frames))


def dolly_zoom_animation(n_frames=48, near=1.8, far=150.0, size=1.0, lateral=(0.25, 0.12), f_near=0.8):
    """A dolly zoom: the camera backs away from a box while its focal length grows, so the front face keeps
    its image; the back face grows towards it, and full perspective turns into weak perspective.

    The camera (R = I) looks at a cube of side `size` whose front face is at depth ``d`` and lateral
    position `lateral`; ``f = f_near * d / near`` keeps ``f / d`` and hence the front face's image fixed.
    Left: the perspective image (blue) and the weak-perspective image (orange, dashed) of the cube.
    Right: the largest difference between them (px) against the distance, with the current frame marked.
    Both come from :meth:`camtheory.camera.Camera.project`.

    Parameters
    ----------
    n_frames : int
        Frames (camera distances :func:`dolly_zoom_distances`).
    near, far : float
        First and last distance of the camera from the front face.
    size : float
        Side of the cube.
    lateral : (float, float)
        ``(x_c, y_c)`` of the cube's centre (fixed while the camera backs away along its optical axis).
    f_near : float
        Focal length at the nearest distance.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        ``n_frames`` frames of a two-panel figure.
    """

    d = dolly_zoom_distances(n_frames, near, far)
    size = as_scalar(size, "size", positive=True)
    X0, edges = box(size, size, size)
    rows, cols = IMAGE_SHAPE

    def images(dist):
        f = f_near * dist / near
        zbar = dist + size / 2
        cam = default_camera(T=(lateral[0], lateral[1], zbar), omega=0.0, phi=0.0, kappa=0.0, f=f)
        return cam.project(X0), cam.project(X0, "weak_perspective"), f, zbar

    errors = np.array([np.linalg.norm(a - b, axis=1).max() for a, b, _, _ in map(images, d)])
    with style():
        fig, (ax, axe) = new_figure(1, 2, width=7.6, height=3.5, width_ratios=[1.25, 1])
        full = draw_wireframe(ax, images(d[0])[0], edges, COLORS["perspective"], lw=2, label="full perspective")
        weak = draw_wireframe(ax, images(d[0])[1], edges, COLORS["weak"], lw=2, ls="--", label="weak perspective")
        image_axes(ax, cols, rows, xlabel="c (px)", ylabel="r (px)")
        ax.legend(loc="lower left", fontsize=10)
        axe.loglog(d, errors, color="black", lw=1.6)
        (marker,) = axe.plot([d[0]], [errors[0]], "o", color=COLORS["error"], ms=8, zorder=3)  # over the guides
        axe.axhline(1.0, color=COLORS["guide"], ls=":", lw=1.2)
        axe.text(d[0], 1.15, "1 pixel", fontsize=10, color=COLORS["guide"])
        label(axe, "camera distance d", "largest difference (px)", "Full minus weak")

    def set_wire(lines, p):
        for line, (i, j) in zip(lines, edges):
            line.set_data([p[i, 0], p[j, 0]], [p[i, 1], p[j, 1]])

    def update(k):
        p_full, p_weak, f, zbar = images(d[k])
        set_wire(full, p_full)
        set_wire(weak, p_weak)
        marker.set_data([d[k]], [errors[k]])
        ax.set_title(f"d = {d[k]:.1f}, f = {f:.2f}: depth spread $dz/\\bar z$ = {size / 2 / zbar:.3f}",
                     fontsize=11)
        return []

    return new_animation(fig, update, len(d), animated=[*full, *weak, marker, ax.title])


def weak_error_animation(n_frames=48, offset=(0.15, 0.1), size=1.0, max_spread=0.4):
    """Weak perspective's error growing with the depth spread: one box stretched in depth, frame by frame.

    A box of side `size` at ``zbar = 5`` (R = I, centroid off the axis by `offset`) gets the relative
    half-depth ``dz / zbar`` from 0.01 to `max_spread`. Left: its full perspective image (blue), its weak
    perspective image (orange, dashed) and the error of each corner (vermillion arrows from the weak to
    the true image). Right: the largest error over a lattice filling the box (:func:`weak_errors`) against
    ``dz / zbar``, the rule's threshold ``dz = zbar / 20`` and the current frame.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        ``n_frames`` frames of a two-panel figure.
    """

    max_spread = as_scalar(max_spread, "max_spread", positive=True)
    rel = np.linspace(0.01, max_spread, int(n_frames))
    cam = aligned_camera(offset)
    px, _ = weak_errors(rel, offset, size)
    rows, cols = IMAGE_SHAPE
    X, edges = spread_box(rel[0], size)
    with style():
        fig, (ax, axe) = new_figure(1, 2, width=7.6, height=3.5, width_ratios=[1.25, 1])
        full = draw_wireframe(ax, cam.project(X), edges, COLORS["perspective"], lw=2, label="full perspective")
        weak = draw_wireframe(ax, cam.project(X, "weak_perspective"), edges, COLORS["weak"], lw=2, ls="--",
                              label="weak perspective")
        arrows = ax.quiver(np.zeros(8), np.zeros(8), np.zeros(8), np.zeros(8), color=COLORS["error"],
                           angles="xy", scale_units="xy", scale=1, width=0.008, zorder=4, label="error")
        image_axes(ax, cols, rows, xlabel="c (px)", ylabel="r (px)")
        ax.legend(loc="lower left", fontsize=10)
        axe.plot(rel, px, color="black", lw=1.6)
        (marker,) = axe.plot([rel[0]], [px[0]], "o", color=COLORS["error"], ms=8, zorder=3)  # over the guides
        axe.axvline(1 / 20, color=COLORS["guide"], ls="--", lw=1.2)
        axe.text(1 / 20 + 0.008, 0.92, "$dz = \\bar z/20$", transform=axe.get_xaxis_transform(), fontsize=10)
        axe.set_xlim(0, max_spread * 1.02)
        axe.set_ylim(0, px.max() * 1.08)
        label(axe, "relative depth spread $dz/\\bar z$", "largest error (px)", "Error against depth spread")

    def update(k):
        Xk, _ = spread_box(rel[k], size)
        p_full, p_weak = cam.project(Xk), cam.project(Xk, "weak_perspective")
        for lines, p in ((full, p_full), (weak, p_weak)):
            for line, (i, j) in zip(lines, edges):
                line.set_data([p[i, 0], p[j, 0]], [p[i, 1], p[j, 1]])
        arrows.set_offsets(p_weak)
        arrows.set_UVC(*(p_full - p_weak).T)
        marker.set_data([rel[k]], [px[k]])
        ax.set_title(f"$dz/\\bar z$ = {rel[k]:.2f}: largest error {px[k]:.0f} px", fontsize=11)
        return []

    return new_animation(fig, update, len(rel), animated=[*full, *weak, arrows, marker, ax.title])
