"""Figures of chapter 2: the four frames and the projection process (eqs. 1-4).

* :func:`four_frames_scene` / :func:`four_frames_figure` -- 3-D: object,
  camera, image and row-column frames in one scene, with one object point
  followed from the object frame to its pixel (also exported as an
  interactive vtk.js view).
* :func:`pixel_grid_figure` -- the image frame (u, v) and the row-column
  frame (c, r) on a small sensor: eq. 4 drawn.
* :func:`projection_chain_figure` -- the coordinates of one point in each of
  the four frames, as numbers computed by :mod:`camtheory.frames`.

Everything is drawn in the camera frame of the notes: x_c right, y_c down,
z_c along the optical axis.
"""

import numpy as np

from camtheory import frames
from camtheory._validate import as_array, as_scalar

from ._objects import box, default_camera
from ._style import COLORS, label, new_figure, style

#: Pose of the object in the chapter-2 scene: 2 units in front of the camera (closer than the default camera, so
#: the frames read well in 3-D), above and to the left of the optical axis, so that its image falls in the
#: quarter of the sensor that the u, v and c, r arrows leave free.
SCENE_T = (-0.48, -0.70, 2.0)
SCENE_ANGLES = (0.25, 0.55, -0.25)
#: Viewer position of the scene, in units of the object's depth: behind the camera, to its left and above, about
#: 45 degrees off the optical axis, so that the image plane is seen from behind (u to the right, v down, as the
#: camera reads it) and the box shows three faces.
VIEW_POSITION = np.array([-0.9, -0.72, -1.1])


def scene_camera():
    """The camera of the four-frames scene: :func:`~._objects.default_camera` with the pose :data:`SCENE_T`, :data:`SCENE_ANGLES`."""
    return default_camera(T=SCENE_T, omega=SCENE_ANGLES[0], phi=SCENE_ANGLES[1], kappa=SCENE_ANGLES[2])


def four_frames_scene(camera=None, size=0.6, point_index=7, window_size=None):
    """3-D scene of the four frames of the projection process.

    A box sits with one corner at the origin of the object frame; the pose
    ``(R, T)`` of eq. 1 places that frame in front of the camera. One corner
    P is followed: ``Xc = R X + T`` (:func:`camtheory.frames.object_to_camera`),
    its ray to the centre crosses the image plane ``z_c = f`` at
    ``U = (u, v)`` (:func:`camtheory.frames.camera_to_image`), and eq. 4 gives
    its pixel ``(c, r)`` (:func:`camtheory.frames.image_to_pixel`), measured
    from the row-column origin at the top-left corner of the sensor.

    The viewer stands behind the camera, to its left and above it, so the
    image plane is seen from behind, the way the camera reads it (u to the
    right, v down). Each frame's name is written on a side of its origin
    that its axes leave free.

    Parameters
    ----------
    camera : camtheory.camera.Camera, optional
        Default :func:`scene_camera`.
    size : float
        Side of the box.
    point_index : int
        Which corner (0-7) of the box to follow.
    window_size : tuple of int, optional
        Render size in pixels, default (880, 600).

    Returns
    -------
    pyvista.Plotter
    """
    from . import _scene

    cam = scene_camera() if camera is None else camera
    size = as_scalar(size, "size", positive=True)
    if not 0 <= int(point_index) < 8:
        raise ValueError(f"point_index must be a corner index 0-7, got {point_index!r}")
    X, edges = box(size, size, size, center=(size / 2, size / 2, size / 2))
    Xc = frames.object_to_camera(X, cam.R, cam.T)
    U = frames.camera_to_image(Xc, cam.f)
    f = cam.f
    cols, rows = 2 * cam.c0, 2 * cam.r0  # sensor size in pixels (principal point at the centre)
    half_u, half_v = cols / (2 * cam.sx), rows / (2 * cam.sy)
    P, Ui = Xc[point_index], np.append(U[point_index], f)

    pl = _scene.new_plotter(window_size=window_size or (880, 520))
    depth = float(cam.T[2])
    _scene.set_view(pl, position=VIEW_POSITION * depth, focal_point=(0.15, 0.0, 0.55 * depth), view_angle=18)
    right, up = _scene.screen_right(pl), _scene.screen_up(pl)
    r = 0.005 * depth       # tube radius
    h = 0.05 * depth       # letter height
    # Camera frame at the centre of projection, and the viewing pyramid up to the image plane.
    # Thin edges: they cross the image plane in this view and must not compete with what is drawn on it.
    _scene.add_frustum(pl, f, half_u, half_v, color=COLORS["camera"], radius=0.25 * r, opacity=0.08)
    _scene.add_frame(pl, (0, 0, 0), length=0.4 * f, labels=("x_c", "y_c", None), color=COLORS["camera"],
                     label_height=0.65 * h, radius=1.1 * r)
    # z_c runs inside the pyramid: its label goes above the axis, clear of the pyramid's edges.
    _scene.add_label(pl, "z_c", (0, 0, 0.4 * f), 0.65 * h, COLORS["camera"], offset=0.5 * h * up)
    # The axes leave the screen-lower-right of the centre free (x_c goes right, y_c down, z_c left).
    # (Drawn smaller than the object's labels: the camera is nearer the viewer, so its labels look larger.)
    _scene.add_label(pl, "camera frame", (0, 0, 0), 0.6 * h, COLORS["camera"],
                     offset=0.45 * f * right - 0.3 * f * up)
    # The optical axis, through the principal point and on past the object.
    _scene.add_segments(pl, (0, 0, 0), (0, 0, 1.45 * depth), COLORS["guide"], 0.25 * r)
    # Image plane: the image frame at the principal point, the row-column frame at the sensor's top-left
    # corner. Both are drawn a hair in front of the plane so that its translucent fill does not hide them.
    lift = -0.01 * f
    _scene.add_frame(pl, (0, 0, f + lift), np.diag([1.0, 1.0, 0.0]), length=0.2 * f, labels=("u", "v", None),
                     color=COLORS["image"], label_height=0.75 * h, radius=0.8 * r)
    corner = (-cam.c0 / cam.sx, -cam.r0 / cam.sy, f + lift)  # where c = 0 and r = 0 (eq. 4)
    _scene.add_frame(pl, corner, np.diag([1.0, 1.0, 0.0]), length=0.22 * f, labels=None,
                     color=COLORS["pixel"], radius=0.8 * r)
    # Their arrows run along the sensor's edges: labels outside the sensor, c above and r to the left.
    _scene.add_label(pl, "c", np.add(corner, (0.22 * f, 0, 0)), 0.75 * h, COLORS["pixel"], offset=0.3 * h * up)
    _scene.add_label(pl, "r", np.add(corner, (0, 0.22 * f, 0)), 0.75 * h, COLORS["pixel"],
                     offset=-0.5 * h * right - 0.5 * h * up)
    _scene.add_label(pl, "image plane z_c = f", (0.35 * half_u, -half_v, f), 0.8 * h, COLORS["camera"],
                     offset=0.4 * h * up)
    # The object and its frame; the frame's name goes opposite to its axes, which all leave the corner
    # into the box's octant.
    _scene.add_segments(pl, Xc[edges[:, 0]], Xc[edges[:, 1]], COLORS["object"], 1.1 * r)
    _scene.add_frame(pl, cam.T, cam.R, length=1.45 * size, labels=("x", "y", "z"), color=COLORS["object"],
                     label_height=h, radius=1.0 * r)
    away = -cam.R.sum(axis=1)
    _scene.add_label(pl, "object frame", cam.T, h, COLORS["object"], offset=0.35 * size * away / np.linalg.norm(away))
    # The projected box on the image plane, and the followed point and its ray.
    _scene.add_segments(pl, np.column_stack([U[edges[:, 0]], np.full(len(edges), f + lift)]),
                        np.column_stack([U[edges[:, 1]], np.full(len(edges), f + lift)]), COLORS["object"], 0.45 * r)
    _scene.add_segments(pl, P, (0, 0, 0), "black", 0.35 * r)
    _scene.add_points(pl, [P], "black", 2.4 * r)
    _scene.add_points(pl, [Ui], "black", 1.8 * r)
    toward = np.cross(right, up)  # from the scene to the viewer: keeps the label in front of the box's edges
    _scene.add_label(pl, "P", P, h, offset=-1.0 * h * right + 0.35 * h * up + 0.2 * size * toward)
    _scene.add_label(pl, "U", Ui, 0.75 * h, offset=-0.3 * h * right + 0.5 * h * up)
    _scene.fit_view(pl, zoom=1.6, dolly=True)
    return pl


def four_frames_figure(camera=None, interactive=None):
    """Rendered :func:`four_frames_scene`; optionally also written as an interactive page.

    Parameters
    ----------
    camera : camtheory.camera.Camera, optional
    interactive : str, optional
        If given, the scene is also exported to
        ``<interactive>.html`` in :func:`camtheory.figures.interactive_dir` (the book's own
        ``book/_generated/interactive`` while it is built).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from . import _scene

    pl = four_frames_scene(camera)
    return _scene.scene_figure(pl, crop=True, interactive=interactive)


def pixel_grid_figure(sx=4.0, sy=4.0, c0=6.5, r0=4.5, size=(12, 9), U=(0.55, 0.4)):
    """The image frame and the row-column frame on a small sensor (eq. 4).

    The sensor is drawn in image-plane units (u, v); the grid lines are the
    pixel boundaries ``c = 0, 1, ...`` and ``r = 0, 1, ...``. The principal
    point (c0, r0) is the origin of (u, v); the row-column origin is the
    top-left corner. One point U is followed to its pixel coordinates with
    :func:`camtheory.frames.image_to_pixel`.

    Parameters
    ----------
    sx, sy : float
        Pixels per unit length along u and v.
    c0, r0 : float
        Principal point, pixels.
    size : (int, int)
        Sensor size in pixels, (columns, rows).
    U : (float, float)
        An image point (u, v) to follow.

    Returns
    -------
    matplotlib.figure.Figure
        One axes: grid lines, both frames' axes, the principal point and U.
    """
    sx = as_scalar(sx, "sx", positive=True)
    sy = as_scalar(sy, "sy", positive=True)
    cols, rows = (int(n) for n in size)
    if cols < 1 or rows < 1:
        raise ValueError(f"size must be two positive pixel counts, got {size!r}")
    U = as_array(U, "U", (2,), allow_batch=False)
    c, r = frames.image_to_pixel(U, sx, sy, c0, r0)[0]
    # Pixel boundaries in image units: u = (c - c0) / sx (inverse of eq. 4).
    ucols = (np.arange(cols + 1) - c0) / sx
    vrows = (np.arange(rows + 1) - r0) / sy
    with style():
        fig, ax = new_figure(height=5.6)
        for uu in ucols:
            ax.plot([uu, uu], [vrows[0], vrows[-1]], color="#BBBBBB", lw=0.8, zorder=1)
        for vv in vrows:
            ax.plot([ucols[0], ucols[-1]], [vv, vv], color="#BBBBBB", lw=0.8, zorder=1)
        ax.grid(False)
        # Pixel indices along the top and left edges.
        for k in range(cols):
            ax.text((k + 0.5 - c0) / sx, vrows[0] - 0.04, str(k), ha="center", va="bottom", fontsize=9.5,
                    color=COLORS["pixel"])
        for k in range(rows):
            ax.text(ucols[0] - 0.04, (k + 0.5 - r0) / sy, str(k), ha="right", va="center", fontsize=9.5,
                    color=COLORS["pixel"])
        arrow = dict(arrowstyle="-|>", lw=2.2, mutation_scale=16)
        L = 0.45 * min(ucols[-1] - ucols[0], vrows[-1] - vrows[0])
        o = (ucols[0], vrows[0])
        ax.annotate("", xy=(o[0] + L, o[1]), xytext=o, arrowprops=dict(color=COLORS["pixel"], **arrow))
        ax.annotate("", xy=(o[0], o[1] + L), xytext=o, arrowprops=dict(color=COLORS["pixel"], **arrow))
        # Beside the arrows, outside the row of column indices and the column of row indices.
        ax.text(o[0] + L / 2, o[1] - 0.2, "c (column)", color=COLORS["pixel"], ha="center", va="bottom")
        ax.text(o[0] - 0.25, o[1] + L / 2, "r (row)", color=COLORS["pixel"], ha="right", va="center",
                rotation=90)
        Lu = 0.6 * L
        ax.annotate("", xy=(Lu, 0), xytext=(0, 0), arrowprops=dict(color=COLORS["image"], **arrow))
        ax.annotate("", xy=(0, Lu), xytext=(0, 0), arrowprops=dict(color=COLORS["image"], **arrow))
        ax.text(Lu + 0.03, 0.02, "u", color=COLORS["image"], ha="left", va="center", fontsize=13)
        ax.text(0.02, Lu + 0.03, "v", color=COLORS["image"], ha="left", va="top", fontsize=13)
        ax.plot(0, 0, "o", color=COLORS["image"], ms=7, zorder=4)
        ax.annotate(f"principal point\n$(c_0, r_0) = ({c0:g}, {r0:g})$", (0, 0), xytext=(-12, -14),
                    textcoords="offset points", ha="right", va="bottom", color=COLORS["image"], fontsize=9)
        ax.plot(*U, "o", color="black", ms=7, zorder=4)
        ax.plot([U[0], U[0]], [vrows[0], U[1]], ls="--", color="black", lw=1)
        ax.plot([ucols[0], U[0]], [U[1], U[1]], ls="--", color="black", lw=1)
        ax.annotate(f"U = (u, v) = ({U[0]:g}, {U[1]:g})\n(c, r) = ({c:g}, {r:g})", U, xytext=(10, 8),
                    textcoords="offset points", fontsize=10)
        pad = 0.5
        ax.set_xlim(ucols[0] - pad, ucols[-1] + 0.25)
        ax.set_ylim(vrows[-1] + 0.25, vrows[0] - pad)  # v and r point down
        ax.set_aspect("equal")
        label(ax, "u (length units)", "v (length units)",
              f"Pixels: $c = s_x u + c_0$, $r = s_y v + r_0$ with $s_x = {sx:g}$, $s_y = {sy:g}$ pixels per unit")
    return fig


def projection_chain_figure(camera=None, X=(0.6, 0.6, 0.6)):
    """One object point through the four frames: four small panels with its coordinates.

    Panel 1: the object point X (x, y, z). Panel 2: Xc = R X + T (eq. 1).
    Panel 3: U = (u, v) = f (x_c, y_c) / z_c (eq. 3). Panel 4: the pixel
    (c, r) of eq. 4, on the 640 x 480 sensor of :func:`scene_camera`. The
    numbers are computed with :mod:`camtheory.frames`.

    Returns
    -------
    matplotlib.figure.Figure
        One axes with four text boxes joined by arrows.
    """
    cam = scene_camera() if camera is None else camera
    X = as_array(X, "X", (3,), allow_batch=False)
    Xc = frames.object_to_camera(X, cam.R, cam.T)[0]
    U = frames.camera_to_image(Xc, cam.f)[0]
    p = frames.image_to_pixel(U, cam.sx, cam.sy, cam.c0, cam.r0)[0]
    boxes = [
        ("object frame", COLORS["object"], f"x = {X[0]:.3f}\ny = {X[1]:.3f}\nz = {X[2]:.3f}"),
        ("camera frame", COLORS["camera"], f"$x_c$ = {Xc[0]:.3f}\n$y_c$ = {Xc[1]:.3f}\n$z_c$ = {Xc[2]:.3f}"),
        ("image frame", COLORS["image"], f"u = {U[0]:.4f}\nv = {U[1]:.4f}"),
        ("row-column frame", COLORS["pixel"], f"c = {p[0]:.1f}\nr = {p[1]:.1f}"),
    ]
    steps = ["pose\n$X_c = RX + T$", "pinhole\n$u = f x_c / z_c$", "pixels\n$c = s_x u + c_0$"]
    with style():
        fig, ax = new_figure(height=2.4)
        ax.set_axis_off()
        ax.set_xlim(0, 4)
        ax.set_ylim(0, 1)
        for k, (title, color, text) in enumerate(boxes):
            xm = 0.5 + k
            ax.text(xm, 0.88, title, ha="center", va="center", color=color, fontweight="semibold")
            ax.text(xm, 0.42, text, ha="center", va="center", fontsize=11, linespacing=1.5,
                    bbox=dict(boxstyle="round,pad=0.5", fc="white", ec=color, lw=2))
        for k, s in enumerate(steps):
            ax.annotate("", xy=(1.28 + k, 0.42), xytext=(0.72 + k, 0.42),
                        arrowprops=dict(arrowstyle="-|>", color="black", lw=1.5))
            ax.text(1.0 + k, 0.08, s, ha="center", va="center", fontsize=9)
    return fig
