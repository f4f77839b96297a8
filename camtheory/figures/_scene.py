"""Shared pyvista building blocks for the book's 3-D scenes.

Every scene is built in the camera frame of the notes (x_c right, y_c down,
z_c along the optical axis), so that the numbers printed by ``camtheory`` and
the positions drawn here are the same numbers. The functions add meshes to a
:class:`pyvista.Plotter` created by :func:`new_plotter`; a finished scene is
turned into

* an image array with :func:`render` (for tests and static figures),
* a matplotlib figure with :func:`scene_figure` (what a book page shows),
* a self-contained vtk.js page with :func:`export_html`, embedded with
  :func:`~camtheory.figures._style.interactive_iframe` (re-exported here and
  as ``camtheory.figures.interactive_iframe``; it needs no pyvista).

Labels are real 3-D text meshes (:func:`add_label`), not screen overlays, so
that they survive the vtk.js export; each label is turned to face the camera
that is active when it is added, so set the view (:func:`set_view`) first.
Lines are drawn as tubes for the same reason (tube width is geometry and looks
the same in the screenshot and in the browser).

Importing this module imports pyvista and switches it to off-screen rendering.
"""

import io
import json
import os
import re
import zipfile
from pathlib import Path

import numpy as np

# Without a display VTK first tries X11 and logs an error before falling back;
# ask for the headless EGL window directly unless the caller chose otherwise.
if not os.environ.get("DISPLAY"):
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

import pyvista as pv  # noqa: E402

from .._validate import as_array, as_points, as_scalar  # noqa: E402
from ._style import COLORS, DPI, FIG_WIDTH, PNG_DPI, interactive_dir, interactive_iframe, new_figure, style  # noqa: E402,F401

pv.OFF_SCREEN = True

#: Window size (pixels) of a scene: the book's figure width in PNG pixels (twice the display width).
WINDOW_SIZE = (int(FIG_WIDTH * PNG_DPI), int(FIG_WIDTH * PNG_DPI * 0.62))
#: Supersampling factor: windows are this many times the requested size (drawn larger, shown smaller).
RENDER_SCALE = 2

#: Folder that :func:`export_html` writes to when none is given; None (the default) leaves it to
#: :func:`~camtheory.figures._style.interactive_dir`: the book being built (``book/_generated/interactive``,
#: copied to ``_build/html/interactive/`` by ``html_extra_path``), never the place camtheory is installed.
INTERACTIVE_DIR = None

#: Colours of the axes of a frame drawn with :func:`add_frame` when no colour is given.
AXIS_COLORS = ("#D55E00", "#009E73", "#0072B2")  # x, y, z: the Okabe-Ito red, green and blue


def new_plotter(window_size=WINDOW_SIZE):
    """Return an off-screen plotter with a white background and no default decorations.

    Parameters
    ----------
    window_size : tuple of int
        (width, height) in pixels of the figure; the window itself is
        :data:`RENDER_SCALE` times larger.

    Returns
    -------
    pyvista.Plotter
    """
    # Drawn RENDER_SCALE times larger and shown smaller: smooth edges. (A larger window is much
    # faster than screenshot(scale=...), which re-renders tile by tile.)
    pl = pv.Plotter(off_screen=True, window_size=[RENDER_SCALE * int(n) for n in window_size])
    pl.set_background("white")
    return pl


def set_view(pl, position, focal_point, up=(0.0, -1.0, 0.0), view_angle=30.0):
    """Place the viewer's camera (not the pinhole camera of the scene).

    Parameters
    ----------
    pl : pyvista.Plotter
    position, focal_point : array_like, shape (3,)
        Eye position and the point looked at, in scene coordinates.
    up : array_like, shape (3,)
        Screen-up direction. The default ``-y_c`` keeps the notes' y_c axis
        pointing down the screen, as in an image.
    view_angle : float
        Vertical field of view of the viewer, in degrees.
    """
    position = as_array(position, "position", (3,), allow_batch=False)
    focal_point = as_array(focal_point, "focal_point", (3,), allow_batch=False)
    up = as_array(up, "up", (3,), allow_batch=False)
    if np.allclose(position, focal_point):
        raise ValueError(f"position must differ from focal_point, got both {position.tolist()}")
    pl.camera_position = [tuple(position), tuple(focal_point), tuple(up)]
    pl.camera.view_angle = float(view_angle)
    return pl


def fit_view(pl, zoom=1.0, dolly=False):
    """Move the viewer along its current direction until the whole scene fits, then zoom.

    The view direction is kept, so labels added after :func:`set_view` still
    face the viewer.

    Parameters
    ----------
    pl : pyvista.Plotter
    zoom : float
        Magnification after the fit (> 1 enlarges).
    dolly : bool
        If True, magnify by moving the viewer `zoom` times closer to the
        focal point instead of narrowing the view angle. The vtk.js export
        (:func:`export_html`) keeps the viewer's position but not a narrowed
        view angle, so a scene that is also shown interactively should be
        fitted with ``dolly=True`` to open at the same size.
    """
    zoom = as_scalar(zoom, "zoom", positive=True)
    pl.reset_camera()
    if dolly:
        pl.camera.Dolly(zoom)
        pl.reset_camera_clipping_range()
    else:
        pl.camera.zoom(zoom)
    return pl


def _unit(v, name):
    v = as_array(v, name, (3,), allow_batch=False)
    n = np.linalg.norm(v)
    if n == 0:
        raise ValueError(f"{name} must be a nonzero vector, got {v.tolist()}")
    return v / n


def add_arrow(pl, start, vector, color, radius=None, tip_fraction=0.18, opacity=1.0):
    """Add an arrow from `start` to ``start + vector``.

    Parameters
    ----------
    start, vector : array_like, shape (3,)
        Tail position and the arrow itself (its length is the drawn length).
    color : str
    radius : float, optional
        Shaft radius in scene units; default 1.5 % of the length.
    tip_fraction : float
        Length of the head as a fraction of the arrow.
    """
    start = as_array(start, "start", (3,), allow_batch=False)
    vector = as_array(vector, "vector", (3,), allow_batch=False)
    length = float(np.linalg.norm(vector))
    if length == 0:
        raise ValueError("vector must be nonzero, got a zero-length arrow")
    if radius is None:
        radius = 0.015 * length
    # pv.Arrow has unit length; its radii are relative to the length.
    arrow = pv.Arrow(start=start, direction=vector / length, scale=length, tip_length=tip_fraction,
                     tip_radius=2.6 * radius / length, shaft_radius=radius / length)
    return pl.add_mesh(arrow, color=color, opacity=opacity, smooth_shading=True)


def add_label(pl, text, position, height, color="black", offset=(0.0, 0.0, 0.0)):
    """Add flat 3-D text at `position`, turned to face the current view.

    Parameters
    ----------
    pl : pyvista.Plotter
        Its camera must already be placed (:func:`set_view`).
    text : str
        ASCII text, with the book's symbols written as in TeX: ``"z_c"`` is drawn as z with a lowered, smaller c
        (VTK's vector font has no subscripts of its own), and ``"theta"`` as the letter theta.
    position : array_like, shape (3,)
        Where the centre of the text's baseline goes.
    height : float
        Letter height in scene units.
    offset : array_like, shape (3,)
        Added to `position` (handy to move a label off a point).
    """
    height = as_scalar(height, "height", positive=True)
    position = as_array(position, "position", (3,), allow_batch=False) + as_array(offset, "offset", (3,), allow_batch=False)
    mesh = _symbol_text(str(text))
    # The text lies in the xy plane, about one unit high; scale it, centre it on its baseline.
    bounds = np.array(mesh.bounds)
    mesh.translate((-(bounds[0] + bounds[1]) / 2, -bounds[2], 0.0), inplace=True)
    mesh.scale(height / max(bounds[3] - bounds[2], 1e-9), inplace=True)
    # Turn the text so that it faces the viewer: text x -> screen right, y -> screen up.
    cam = pl.camera
    d = _unit(np.subtract(cam.focal_point, cam.position), "view direction")
    right = np.cross(d, cam.up)
    right /= np.linalg.norm(right)
    up = np.cross(right, d)
    M = np.eye(4)
    M[:3, :3] = np.column_stack([right, up, -d])
    M[:3, 3] = position
    mesh.transform(M, inplace=True)
    # Kept so that the figure can say how large each label is printed (label_heights, for the legibility test).
    if not hasattr(pl, "_camtheory_labels"):
        pl._camtheory_labels = []
    pl._camtheory_labels.append((str(text), np.asarray(mesh.points, dtype=float).copy()))
    return pl.add_mesh(mesh, color=color, lighting=False)


#: A subscript's size and drop, relative to the height of a capital letter.
SUBSCRIPT_SCALE, SUBSCRIPT_DROP = 0.62, 0.28


def _glyphs(text):
    """VTK's vector text for one run of characters, with its pen start at x = 0 and its baseline at y = 0 (leading
    spaces keep their width), or None for a blank run; "theta" becomes a zero crossed by a bar.

    ``pv.Text3D`` centres its text, which loses the baseline; a capital X written first, whose bottom is the
    baseline, is measured and then cut away."""
    if text == "theta":
        ring = _glyphs("0")
        bar = pv.Text3D("-", depth=0.0)
        rb, bb = ring.bounds, bar.bounds
        bar.scale((0.55 * (rb[1] - rb[0]) / (bb[1] - bb[0]), 1.0, 1.0), inplace=True)
        bb = bar.bounds
        bar.translate(((rb[0] + rb[1]) / 2 - (bb[0] + bb[1]) / 2, (rb[2] + rb[3]) / 2 - (bb[2] + bb[3]) / 2, 0.0),
                      inplace=True)
        return ring.merge(bar)
    if text in GREEK:
        return _greek_glyph(text)
    if not text.strip():
        return None
    x1 = pv.Text3D("X", depth=0.0).bounds
    xx = pv.Text3D("XX", depth=0.0).bounds
    width = x1[1] - x1[0]
    advance = (xx[1] - xx[0]) - width  # the pen's step from one X to the next
    both = pv.Text3D("X" + text.rstrip(), depth=0.0)
    b = both.bounds
    pts = np.asarray(both.points)
    baseline = pts[pts[:, 0] < b[0] + 0.9 * width, 1].min()
    run = both.clip(normal=(1.0, 0.0, 0.0), origin=(b[0] + width + 0.02 * width, 0.0, 0.0), invert=False)
    return run.translate((-(b[0] + advance), -baseline, 0.0), inplace=False).extract_surface()


#: Greek letters a label may name (VTK's vector font has none), drawn from matplotlib's outline of the letter.
GREEK = {"omega": "\u03c9"}


def _greek_glyph(name):
    """The filled outline of one Greek letter (a single closed curve), scaled to VTK's letters: pen at x = 0,
    baseline at y = 0. The outline comes from matplotlib's own font, the one the 2-D figures use."""
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextPath

    font = FontProperties(family="DejaVu Sans")
    (outline,) = TextPath((0, 0), GREEK[name], size=1.0, prop=font).to_polygons()  # one ring: no holes
    cap = TextPath((0, 0), "X", size=1.0, prop=font).get_extents()
    vtk_cap = pv.Text3D("X", depth=0.0).bounds
    k = (vtk_cap[3] - vtk_cap[2]) / cap.height
    ring = np.asarray(outline[:-1], dtype=float) * k  # the last point repeats the first
    points = np.column_stack([ring[:, 0] - ring[:, 0].min(), ring[:, 1], np.zeros(len(ring))])
    return pv.PolyData(points, faces=np.r_[len(ring), np.arange(len(ring))]).triangulate()


def _symbol_text(text):
    """The mesh of a label: plain runs side by side, ``_c`` (or ``_{...}``) lowered and smaller, ``theta`` as θ, ``omega`` as ω."""
    import re

    cap = pv.Text3D("X", depth=0.0).bounds
    cap_h = cap[3] - cap[2]
    space = 0.35 * cap_h
    gap = 0.08 * cap_h
    parts = [p for p in re.split(r"(_\{[^}]*\}|_[A-Za-z0-9+-]|theta|omega)", text) if p]
    meshes, x = [], 0.0
    for part in parts:
        sub = part.startswith("_")
        body = part[2:-1] if part.startswith("_{") else part[1:] if sub else part
        glyphs = _glyphs(body)
        if glyphs is None:
            x += space * len(body)
            continue
        if sub:
            glyphs.scale(SUBSCRIPT_SCALE, inplace=True)
            glyphs.translate((x + gap, -SUBSCRIPT_DROP * cap_h, 0.0), inplace=True)
        else:
            glyphs.translate((x, 0.0, 0.0), inplace=True)
        meshes.append(glyphs)
        x = glyphs.bounds[1] + gap + space * (len(body) - len(body.rstrip()))
    if not meshes:
        return pv.Text3D(" ", depth=0.0)
    mesh = meshes[0]
    for m in meshes[1:]:
        mesh = mesh.merge(m)
    return mesh


def label_heights(pl):
    """How tall each :func:`add_label` text is drawn in a render of `pl`, in pixels of :func:`render`'s image.

    The labels face the viewer with their up along the screen's up, so a label's height is the vertical
    extent of its projected glyphs.

    Returns
    -------
    list of (str, float)
        (text, height in image pixels), in the order the labels were added.
    """
    width, height = pl.window_size
    cam = pl.camera
    M = cam.GetCompositeProjectionTransformMatrix(width / height, -1.0, 1.0)
    P = np.array([[M.GetElement(i, j) for j in range(4)] for i in range(4)])
    found = []
    for text, points in getattr(pl, "_camtheory_labels", []):
        h = np.c_[points, np.ones(len(points))] @ P.T
        y = h[:, 1] / h[:, 3]  # normalised device coordinates, -1 .. 1 over the window's height
        found.append((text, float(np.ptp(y)) * height / 2))
    return found


def record_label_heights(fig, ax, image_width, heights):
    """Note on `fig` how tall the labels of a rendered scene shown in `ax` are printed, in figure pixels.

    `image_width` is the width in pixels of the (cropped) render that `ax` shows, `heights` what
    :func:`label_heights` measured on it. Appends (text, height) pairs to ``fig.camtheory_scene_labels``
    (heights in pixels of the figure at its dpi), which ``tests/test_figures_legibility.py`` reads.
    """
    fig.draw_without_rendering()  # lays the figure out (the axes' size) without rasterising it
    box = ax.get_window_extent()
    img = ax.get_images()[0].get_array()
    shown = min(box.width, box.height * img.shape[1] / img.shape[0])  # the image keeps its aspect
    scale = shown / image_width
    labels = getattr(fig, "camtheory_scene_labels", [])
    fig.camtheory_scene_labels = labels + [(text, h * scale) for text, h in heights]
    return fig


def add_frame(pl, origin, axes=None, length=1.0, labels=("x", "y", "z"), color=None, label_height=None,
              name=None, radius=None):
    """Add a coordinate frame: three arrows, their labels and optionally the frame's name.

    Parameters
    ----------
    pl : pyvista.Plotter
    origin : array_like, shape (3,)
        Origin of the frame in scene coordinates.
    axes : array_like, shape (3, 3), optional
        Columns are the directions of the frame's x, y, z axes in scene
        coordinates (for the object frame seen from the camera this is R of
        eq. 1, since R maps object axes to camera axes). Default identity.
        Columns are normalised; a 2-column frame is drawn when the third
        column is zero (the image and row-column frames are planar).
    length : float or sequence of 3 floats
        Arrow length(s) in scene units.
    labels : sequence of str
        Axis labels placed past the arrow tips.
    color : str, optional
        One colour for the three arrows; default red, green, blue for x, y, z.
    label_height : float, optional
        Default 0.14 of the (largest) arrow length.
    name : str, optional
        Frame name written near the origin.
    """
    origin = as_array(origin, "origin", (3,), allow_batch=False)
    axes = np.eye(3) if axes is None else as_array(axes, "axes", (3, 3), allow_batch=False)
    lengths = np.broadcast_to(np.asarray(length, dtype=float), (3,))
    if label_height is None:
        label_height = 0.14 * float(lengths.max())
    for i in range(3):
        direction = axes[:, i]
        n = np.linalg.norm(direction)
        if n == 0:
            continue  # planar frame: no third axis
        direction = direction / n
        c = color or AXIS_COLORS[i]
        add_arrow(pl, origin, lengths[i] * direction, c, radius=radius)
        if labels and labels[i]:
            tip = origin + (lengths[i] + 0.6 * label_height) * direction
            add_label(pl, labels[i], tip - 0.5 * label_height * screen_up(pl), label_height, color=c)
    if name:
        # Just above the origin, clear of the arrows' tails.
        add_label(pl, name, origin, label_height, color=color or "black",
                  offset=0.6 * label_height * screen_up(pl))
    return pl


def screen_up(pl):
    cam = pl.camera
    d = _unit(np.subtract(cam.focal_point, cam.position), "view direction")
    right = np.cross(d, cam.up)
    right /= np.linalg.norm(right)
    return np.cross(right, d)


def screen_right(pl):
    cam = pl.camera
    d = _unit(np.subtract(cam.focal_point, cam.position), "view direction")
    right = np.cross(d, cam.up)
    return right / np.linalg.norm(right)


def add_segments(pl, starts, ends, color, radius, opacity=1.0):
    """Add straight segments (rays, edges) as tubes of the given radius.

    Parameters
    ----------
    starts, ends : array_like, shape (N, 3)
        Segment end points; a single (3,) point is accepted for either.
    color : str
    radius : float
        Tube radius in scene units.

    Returns
    -------
    pyvista.Actor or None
        None when there is no segment to draw.
    """
    starts = as_points(starts, "starts", allow_empty=True)
    ends = as_points(ends, "ends", allow_empty=True)
    starts, ends = np.broadcast_arrays(starts, ends)
    radius = as_scalar(radius, "radius", positive=True)
    keep = np.linalg.norm(ends - starts, axis=1) > 0
    if not np.any(keep):
        return None
    pts = np.empty((2 * int(keep.sum()), 3))
    pts[0::2], pts[1::2] = starts[keep], ends[keep]
    n = len(pts) // 2
    lines = np.column_stack([np.full(n, 2), np.arange(0, 2 * n, 2), np.arange(1, 2 * n, 2)]).ravel()
    poly = pv.PolyData(pts, lines=lines)
    return pl.add_mesh(poly.tube(radius=radius, n_sides=10), color=color, opacity=opacity, smooth_shading=True)


def add_points(pl, points, color, radius):
    """Add points as small spheres of the given radius (scene units)."""
    points = as_points(points, "points", allow_empty=True)
    radius = as_scalar(radius, "radius", positive=True)
    glyphs = pv.PolyData(points).glyph(geom=pv.Sphere(radius=radius, theta_resolution=16, phi_resolution=12),
                                       scale=False, orient=False)
    return pl.add_mesh(glyphs, color=color, smooth_shading=True)


def add_rectangle(pl, center, axis_u, axis_v, half_u, half_v, color, opacity=0.25, edge_radius=None):
    """Add a flat rectangle (an image plane, a sensor) with optional tube edges.

    Parameters
    ----------
    center : array_like, shape (3,)
    axis_u, axis_v : array_like, shape (3,)
        In-plane directions of the two sides (normalised here).
    half_u, half_v : float
        Half side lengths along `axis_u` and `axis_v`.
    color : str
    opacity : float
        Fill opacity; the edges are opaque.
    edge_radius : float, optional
        Radius of the edge tubes; no edges when None.

    Returns
    -------
    ndarray, shape (4, 3)
        The corners, counter-clockwise from (-u, -v).
    """
    center = as_array(center, "center", (3,), allow_batch=False)
    eu, ev = _unit(axis_u, "axis_u"), _unit(axis_v, "axis_v")
    hu = as_scalar(half_u, "half_u", positive=True)
    hv = as_scalar(half_v, "half_v", positive=True)
    corners = np.array([center - hu * eu - hv * ev, center + hu * eu - hv * ev,
                        center + hu * eu + hv * ev, center - hu * eu + hv * ev])
    face = pv.PolyData(corners, faces=[4, 0, 1, 2, 3])
    pl.add_mesh(face, color=color, opacity=opacity, lighting=False)
    if edge_radius is not None:
        add_segments(pl, corners, np.roll(corners, -1, axis=0), color, edge_radius)
    return corners


def add_frustum(pl, f, half_width, half_height, color=COLORS["camera"], radius=None, opacity=0.12):
    """Add the viewing pyramid of a camera at the scene origin looking along +z_c.

    Parameters
    ----------
    f : float
        Distance of the drawn image rectangle from the centre (positive, in
        front: the virtual image plane of the computer-vision model).
    half_width, half_height : float
        Half sizes of that rectangle along x_c and y_c.
    color : str
    radius : float, optional
        Edge tube radius; default 1 % of `f`.

    Returns
    -------
    ndarray, shape (4, 3)
        The rectangle's corners.
    """
    f = as_scalar(f, "f", positive=True)
    radius = 0.01 * f if radius is None else radius
    corners = add_rectangle(pl, (0.0, 0.0, f), (1, 0, 0), (0, 1, 0), half_width, half_height, color,
                            opacity=opacity, edge_radius=radius)
    add_segments(pl, np.zeros((4, 3)), corners, color, radius)
    return corners


def add_mesh(pl, mesh, color=COLORS["object"], opacity=1.0, show_edges=False):
    """Add an object mesh (a :class:`pyvista.DataSet`) with the book's object colour."""
    return pl.add_mesh(mesh, color=color, opacity=opacity, show_edges=show_edges, smooth_shading=not show_edges)


def render(pl):
    """Render the scene off screen and return the image.

    The window of :func:`new_plotter` is already :data:`RENDER_SCALE` times
    the requested size, so the image is that much larger (supersampled).

    Returns
    -------
    ndarray, shape (H, W, 3), dtype uint8
    """
    return np.asarray(pl.screenshot(return_img=True))


def content_box(img, pad=0.03, threshold=250):
    """The bounding box of the non-white content of a rendered scene, with a thin border.

    Parameters
    ----------
    img : ndarray, shape (H, W, 3) or (H, W, 4)
    pad : float
        Border kept around the content, as a fraction of the content's
        larger side.
    threshold : int
        A pixel with any RGB channel below this value is content.

    Returns
    -------
    (r0, r1, c0, c1) : tuple of int
        Row and column slice bounds; the whole image if it has no content.
    """
    img = np.asarray(img)
    if img.ndim != 3 or img.shape[2] not in (3, 4):
        raise ValueError(f"img must have shape (H, W, 3) or (H, W, 4), got shape {img.shape}")
    if not 0 <= pad < 1:
        raise ValueError(f"pad must be a fraction in [0, 1), got {pad!r}")
    content = (img[..., :3] < threshold).any(axis=2)
    rows, cols = np.flatnonzero(content.any(axis=1)), np.flatnonzero(content.any(axis=0))
    if rows.size == 0:
        return 0, img.shape[0], 0, img.shape[1]
    border = int(round(pad * max(rows[-1] - rows[0], cols[-1] - cols[0])))
    return (max(rows[0] - border, 0), min(rows[-1] + 1 + border, img.shape[0]),
            max(cols[0] - border, 0), min(cols[-1] + 1 + border, img.shape[1]))


def crop_margins(img, pad=0.03, threshold=250):
    """Cut the white margins off a rendered scene, keeping a thin border (see :func:`content_box`).

    Returns
    -------
    ndarray
        A view of `img`.
    """
    r0, r1, c0, c1 = content_box(img, pad, threshold)
    return np.asarray(img)[r0:r1, c0:c1]


def image_figure(img, title=None, width=FIG_WIDTH, crop=False):
    """Show an RGB image (a rendered scene) in a styled figure without axes.

    Parameters
    ----------
    img : ndarray, shape (H, W, 3) or (H, W, 4)
    title : str, optional
    width : float
        Figure width in inches; the height follows the image's aspect ratio.
    crop : bool
        Cut the white margins first (:func:`crop_margins`), so that the scene
        fills the figure's width.

    Returns
    -------
    matplotlib.figure.Figure
    """
    img = np.asarray(img)
    if img.ndim != 3 or img.shape[2] not in (3, 4):
        raise ValueError(f"img must have shape (H, W, 3) or (H, W, 4), got shape {img.shape}")
    if crop:
        img = crop_margins(img)
    h, w = img.shape[:2]
    with style():
        fig, ax = new_figure(width=width, height=width * h / w + (0.35 if title else 0.0))
        ax.imshow(img, interpolation="antialiased")
        ax.set_axis_off()
        if title:
            ax.set_title(title)
    return fig


def scene_figure(pl, title=None, width=FIG_WIDTH, close=True, crop=False, interactive=None):
    """Render `pl` and return it as a matplotlib figure (see :func:`image_figure`).

    ``interactive``, a file stem, also writes the scene with
    :func:`export_html` after the render. The plotter is closed afterwards
    unless ``close=False`` (keep it open to export it elsewhere).
    ``crop=True`` cuts the white margins of the render.
    """
    img = render(pl)
    heights = label_heights(pl)
    if interactive:
        export_html(pl, interactive)
    if close:
        pl.close()
    fig = image_figure(img, title=title, width=width, crop=crop)
    shown = crop_margins(img) if crop else img
    return record_label_heights(fig, fig.axes[0], shown.shape[1], heights)


def vtkjs_scene(pl):
    """Serialise the plotter's render window to the vtk.js offline scene format.

    This is what :meth:`pyvista.Plotter.export_vtksz` does, without starting a
    trame server (which needs packages and an event loop a book build does not
    have): trame-vtk's serialisers are called directly.

    Returns
    -------
    bytes
        A zip archive holding ``index.json``.
    """
    from trame_vtk.modules.vtk.serializers import (SynchronizationContext, extract_array_hash,
                                                   initialize_serializers, reference_id, serialize)

    pl.render()
    initialize_serializers()
    context = SynchronizationContext()
    context.set_ignore_last_dependencies(True)
    window = pl.render_window
    scene = serialize(None, window, reference_id(window), context, 1)
    camera = pl.renderer.GetActiveCamera()
    scene["extra"] = {"vtkRefId": reference_id(window), "centerOfRotation": camera.GetFocalPoint(),
                      "camera": reference_id(camera)}
    hashes = {}
    for entry in extract_array_hash(scene):
        key = entry["hash"]
        hashes[key] = dict(**entry, content=context.get_cached_data_array(key, False))
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as archive:
        archive.writestr("index.json", json.dumps({"hashes": hashes, "scene": scene}),
                         compress_type=zipfile.ZIP_DEFLATED)
    return buf.getvalue()


def export_html(pl, name, directory=None, title=None):
    """Write the scene as a self-contained, offline vtk.js page.

    Parameters
    ----------
    pl : pyvista.Plotter
    name : str
        File stem: letters, digits, ``-`` and ``_`` only.
    directory : path-like, optional
        Default :data:`INTERACTIVE_DIR` if set, else
        :func:`~camtheory.figures._style.interactive_dir` (while the book is
        built: its ``book/_generated/interactive``).
    title : str, optional
        The page's ``<title>`` (what a browser tab shows when the view is opened on its own).

    Returns
    -------
    pathlib.Path
        The written ``NAME.html``: it requests nothing from the network (:func:`offline_html`).
    """
    from trame_vtk.tools.vtksz2html import write_html

    if not name or not all(ch.isalnum() or ch in "-_" for ch in name):
        raise ValueError(f"name must be a non-empty file stem of letters, digits, '-' or '_', got {name!r}")
    if directory is None:
        directory = interactive_dir() if INTERACTIVE_DIR is None else INTERACTIVE_DIR
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / f"{name}.html"
    data = vtkjs_scene(pl)
    out = io.StringIO()
    write_html(data, out)
    html = offline_html(out.getvalue(), title=title or f"Interactive 3-D view: {name.replace('_', ' ')}")
    tmp = path.with_suffix(".html.tmp")
    # Several builds may run at once: write aside, then rename atomically.
    tmp.write_text(html, encoding="utf-8")
    os.replace(tmp, path)
    return path


#: The icons that vtk.js's viewer links into the page it runs in (fetched from kitware.github.io when the
#: view is opened on its own, e.g. in a new tab), and what they become: an empty inline icon.
_VTKJS_ICON = "https://kitware.github.io/vtk-js/icon/favicon-${e}x${e}.png"
#: URLs that vtk.js's bundle names but never requests: its licence comments, the base it parses relative
#: paths against, a reference in a comment. Any other URL in an exported view makes :func:`offline_html` fail.
INERT_URLS = frozenset({
    "http://www.kitware.com/Copyright.htm", "http://any",
    "https://karthikkaranth.me/blog/generating-random-points-in-a-sphere/#better-choice-of-spherical-coordinates",
})
_URL = re.compile(r"https?://[^\s\"'`<>()\\]*")


def network_urls(html):
    """The URLs in an HTML page that could reach the network: every http(s) URL but :data:`INERT_URLS`."""
    return sorted({u for u in _URL.findall(html) if u.rstrip(".,;") not in INERT_URLS})


def offline_html(html, title):
    """Make a vtk.js export work on its own, offline: no icon from the network, a title and a language.

    vtk.js adds ``<link rel="icon">`` elements pointing to kitware.github.io to the page it runs in; opened
    in a frame of a book page the browser ignores them, opened on its own it fetches them. They become an
    empty ``data:`` icon, and the page gets its own (so that the browser does not ask for ``/favicon.ico``
    either), a ``<title>`` and ``lang="en"``.

    Raises
    ------
    ValueError
        If the page still names a URL outside :data:`INERT_URLS` (a new vtk.js that fetches something).
    """
    from html import escape

    html = html.replace(_VTKJS_ICON, "data:,")
    head = f'<title>{escape(title)}</title>\n    <link rel="icon" href="data:,">\n'
    html = re.sub(r"<head>\s*", lambda m: m.group(0) + head + "    ", html, count=1)
    html = re.sub(r"<html(?![^>]*\blang=)", '<html lang="en"', html, count=1)
    left = network_urls(html)
    if left:
        raise ValueError(f"the exported view would fetch from the network: expected no URL outside INERT_URLS, "
                         f"got {left[:5]}")
    return html
