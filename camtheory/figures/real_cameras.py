"""Figures of chapter 9: lens distortion, what P does to lines and conics, and a chain of poses.

Drawing only: every point comes from :mod:`camtheory.distortion`,
:mod:`camtheory.finite`, :mod:`camtheory.projective` and :mod:`camtheory.poses`.

* :func:`distorted_grid_figure` -- a square grid through a barrel and a pincushion lens;
* :func:`undistortion_error_figure` -- how far a lens moves each pixel, and the error of the fixed-point
  inverse that ``cv2.undistortPoints`` runs by default, over the image;
* :func:`back_projection_figure` -- an image line back-projected to the plane ``P^T l``, an image conic to
  the cone ``P^T C P``;
* :func:`pose_chain_figure` -- world, body and camera frames, and the composed pose;
* :func:`lens_views_figure` -- two rendered views of chapter 10's calibration, corners detected and reprojected;
* :func:`distortion_animation` -- k1 from barrel to pincushion, the grid bending.
"""

import numpy as np

from camtheory import distortion, poses, projective
from camtheory.conics import ellipse_points

from ._style import COLORS, FIG_WIDTH, image_axes, label, new_animation, new_figure, style

__all__ = [
    "SENSOR",
    "CAMERA_W",
    "EXAMPLE_LENS",
    "grid_lines",
    "distorted_grid_figure",
    "undistortion_error_figure",
    "back_projection_figure",
    "pose_chain_figure",
    "lens_views_figure",
    "distortion_animation",
]

#: The sensor of the chapter, ``(cols, rows)``, its camera and its lens (:mod:`camtheory.distortion`'s examples).
SENSOR = (560, 420)
CAMERA_W = distortion.EXAMPLE_W
EXAMPLE_LENS = distortion.EXAMPLE_LENS


def grid_lines(n=9, samples=80, W=CAMERA_W, sensor=SENSOR):
    """The normalised coordinates of a square grid that fills the sensor: n lines each way, `samples` points a line.

    Returns
    -------
    list of ndarray, shape (samples, 2)
        Normalised coordinates ``W^-1 (c, r, 1)`` of each line.
    """
    cols, rows = sensor
    c, r = np.linspace(0, cols, n), np.linspace(0, rows, n)
    s = np.linspace(0, 1, samples)
    lines = [np.column_stack([np.full(samples, ci), rows * s]) for ci in c]
    lines += [np.column_stack([cols * s, np.full(samples, ri)]) for ri in r]
    return [distortion.normalize_pixels(p, W) for p in lines]


def _draw_grid(ax, k1, lines, color):
    """The grid through a lens with k1 alone (solid) over the ideal grid (dashed grey); returns the solid lines."""
    k = np.array([k1, 0.0, 0.0, 0.0, 0.0])
    drawn = []
    for i, xn in enumerate(lines):
        ideal = distortion.to_pixels(xn, CAMERA_W)
        seen = distortion.to_pixels(distortion.distort(xn, k), CAMERA_W)
        # Every solid line above every dashed one (as the animation's blitted frames draw them).
        ax.plot(ideal[:, 0], ideal[:, 1], color=COLORS["guide"], lw=0.8, ls="--", zorder=1.5)
        drawn += ax.plot(seen[:, 0], seen[:, 1], color=color, lw=1.6, zorder=2.5)
    cols, rows = SENSOR
    image_axes(ax, cols, rows)
    ax.set_xlim(-70, cols + 70)
    ax.set_ylim(rows + 70, -70)
    return drawn


def _grid_legend(fig):
    """One legend for the figure, below the panels: dashed, the grid without the lens; solid, through it."""
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=COLORS["guide"], lw=0.8, ls="--"), Line2D([], [], color="black", lw=1.6)]
    fig.legend(handles, ["the grid without the lens", "through the lens"], loc="outside lower center",
               ncol=2, fontsize=10)


def distorted_grid_figure(k1_values=(-0.3, 0.3), n=9):
    """A square grid seen through a barrel lens (k1 < 0) and a pincushion lens (k1 > 0).

    The grid fills the 560 x 420 sensor of the ideal camera (dashed grey);
    the solid lines are the same grid lines seen through the lens,
    ``W (D(xn), 1)`` with k1 alone. Barrel distortion pulls the edges in,
    most at the corners; pincushion pushes them out.

    Returns
    -------
    matplotlib.figure.Figure
        Two panels.
    """
    lines = grid_lines(n)
    with style():
        fig, axes = new_figure(1, 2, width=FIG_WIDTH, height=3.4)
        for ax, k1, colour in zip(axes, k1_values, (COLORS["camera"], COLORS["image"])):
            _draw_grid(ax, k1, lines, colour)
            kind = "barrel" if k1 < 0 else "pincushion"
            ax.set_title(f"{kind}: $k_1$ = {k1:+.2f}", fontsize=11)
        _grid_legend(fig)
    return fig


def _pixel_grid(step):
    cols, rows = SENSOR
    c, r = np.meshgrid(np.arange(0, cols + 1, step, dtype=float), np.arange(0, rows + 1, step, dtype=float))
    return c, r, np.column_stack([c.ravel(), r.ravel()])


def undistortion_error_figure(coefficients=EXAMPLE_LENS, iterations=5, step=4):
    """Over the image: how far the lens moves each pixel, and how far off a few fixed-point steps leave it.

    Left: ``|p - p_ideal|``, the distance from each observed pixel p to the
    pixel the ideal camera would have seen (Newton's inverse,
    :func:`camtheory.distortion.undistort_pixels`). Right: the error of
    `iterations` steps of the fixed-point inverse
    (:func:`camtheory.distortion.undistort_fixed_point`, what
    ``cv2.undistortPoints`` runs at its default criteria), against Newton's
    answer, on a log scale; Newton's own residual is below 1e-11 pixel everywhere.

    Returns
    -------
    matplotlib.figure.Figure
        Two panels with colour bars.
    """
    c, r, p = _pixel_grid(step)
    ideal = distortion.undistort_pixels(p, CAMERA_W, coefficients)
    xd = distortion.normalize_pixels(p, CAMERA_W)
    fixed = distortion.to_pixels(distortion.undistort_fixed_point(xd, coefficients, iterations), CAMERA_W)
    moved = np.linalg.norm(p - ideal, axis=1).reshape(c.shape)
    error = np.log10(np.maximum(np.linalg.norm(fixed - ideal, axis=1), 1e-16)).reshape(c.shape)
    cols, rows = SENSOR
    extent = (-step / 2, cols + step / 2, rows + step / 2, -step / 2)
    with style():
        fig, axes = new_figure(1, 2, width=FIG_WIDTH, height=3.0)
        for ax, field, title, bar in (
            (axes[0], moved, "moved by the lens", "distance (px)"),
            (axes[1], error, f"after {iterations} fixed-point steps", "log$_{10}$ of the error (px)"),
        ):
            im = ax.imshow(field, extent=extent, origin="upper", cmap="viridis", interpolation="nearest")
            ax.contour(c, r, field, levels=5, colors="white", linewidths=0.7, linestyles="solid")
            image_axes(ax, cols, rows)
            ax.set_title(title, fontsize=11)
            ax.set_xlim(extent[0], extent[1])
            ax.set_ylim(extent[2], extent[3])
            ax.grid(False)
            fig.colorbar(im, ax=ax, shrink=0.8, fraction=0.06, label=bar)
    return fig


# ----------------------------------------------------------------------------------------- back-projection

#: The camera of the back-projection figure: the centre at the origin, looking along +z, W with f = 1 (pixels
#: are normalised coordinates), so the image plane is z = 1.
_P_UNIT = np.hstack([np.eye(3), np.zeros((3, 1))])


def _image_plane(ax, half=(0.8, 0.6)):
    u, v = half
    corners = np.array([[-u, -v, 1], [u, -v, 1], [u, v, 1], [-u, v, 1], [-u, -v, 1]])
    ax.plot(*corners.T, color=COLORS["image"], lw=1.2, ls="--")
    ax.text(u, -v - 0.1, 1.0, "image plane", color=COLORS["image"], fontsize=10, ha="right")
    ax.scatter([0], [0], [0], color="black", s=25, depthshade=False)
    ax.text(0.0, 0.08, -0.25, "centre C", fontsize=11, color="black")


def _unclipped(ax):
    """Draw every line and patch of a 3-D axes in full: a zoomed 3-D box is wider than its square 2-D axes,
    whose edges would otherwise cut the lines (not the panes) off at the sides."""
    for artist in [*ax.lines, *ax.collections, *ax.texts]:
        artist.set_clip_on(False)
        artist.set_in_layout(False)  # the layout keeps to the axes; these may reach past them


def _view3d(ax, title):
    ax.set_proj_type("persp", focal_length=0.4)
    ax.view_init(elev=-150, azim=-55, roll=0)
    ax.set_box_aspect((1, 1, 1.6), zoom=1.05)
    ax.set_xlim(-1.6, 1.6)
    ax.set_ylim(-1.3, 1.3)
    ax.set_zlim(0.0, 3.0)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_zticks([])
    ax.set_title(title, fontsize=11)


def back_projection_figure(line=(1.0, -0.6, -0.3), center=(0.05, 0.05), axes=(0.4, 0.22), angle=0.4, depth=2.6):
    """An image line and an image conic, and what projects onto them: the plane ``P^T l`` and the cone ``P^T C P``.

    The camera is the centre C at the origin with the image plane z = 1
    (``P = [I | 0]``). Left: the line l on the image plane and the plane of
    its rays, drawn between C and the depth `depth`; every point of it
    projects onto l. Right: an ellipse on the image plane and the cone of its
    rays, vertex at C; every rung of the cone is a ray of one of its pixels.

    Returns
    -------
    matplotlib.figure.Figure
        Two 3-D panels.
    """
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    l = np.asarray(line, dtype=float)
    a, b, cst = l
    # Two pixels of the line at the plane's edges, and their rays (projective.back_project).
    ends = np.array([[(-cst - b * y) / a, y] for y in (-0.5, 0.45)])
    _, rays = projective.back_project(_P_UNIT, ends)
    far = depth * rays / rays[:, 2:]
    pixels = ellipse_points(center, axes, angle, np.linspace(0, 2 * np.pi, 33))
    _, cone = projective.back_project(_P_UNIT, pixels)
    rim = depth * cone / cone[:, 2:]
    with style():
        fig, axs = new_figure(1, 2, width=FIG_WIDTH, height=3.6, subplot_kw={"projection": "3d"})
        ax = axs[0]
        ax.add_collection3d(Poly3DCollection([np.vstack([[0, 0, 0], far])], alpha=0.25, facecolor=COLORS["camera"],
                                             edgecolor=COLORS["camera"]))
        ax.plot(*np.column_stack([ends, np.ones(2)]).T, color="black", lw=2.2)
        ax.text(*(np.append(ends[1], 1.0) + [0.05, 0.05, 0]), "line l", fontsize=11)
        ax.text(*(far.mean(axis=0) * 0.8), "plane $\\pi = P^T l$", color=COLORS["camera"], fontsize=11)
        _image_plane(ax)
        _view3d(ax, "a line: the plane of its rays")
        ax = axs[1]
        for ray in rim[::2]:
            ax.plot([0, ray[0]], [0, ray[1]], [0, ray[2]], color=COLORS["camera"], lw=0.8, alpha=0.7)
        ax.plot(*rim.T, color=COLORS["camera"], lw=1.4)
        ax.plot(*np.column_stack([pixels, np.ones(len(pixels))]).T, color="black", lw=2.2)
        ax.text(center[0] + axes[0] + 0.05, center[1], 1.0, "conic C'", fontsize=11)
        ax.text(*(rim[24] * [1.6, 1.6, 1.0]), "cone $P^T C' P$", color=COLORS["camera"], fontsize=11, ha="right")
        _image_plane(ax)
        _view3d(ax, "a conic: the cone of its rays")
        for ax in axs:
            _unclipped(ax)
    return fig


# ----------------------------------------------------------------------------------------- poses


def _triad(ax, G, name, colour, length=0.6, names=True, name_at=(0.0, -0.2, -0.3)):
    """The axes of the frame with pose G (its own coordinates into those of the drawing), labelled."""
    R, T = poses.pose_parts(G)
    for i, axis_name in enumerate("xyz"):
        tip = T + length * R[:, i]
        # Lines and a dot at the tip (mplot3d's quiver loses some arrows once the limits change).
        ax.plot(*np.array([T, tip]).T, color=colour, lw=2.4 if i == 2 else 1.4)
        ax.plot(*tip, marker="o", ms=3.5, color=colour, ls="none")
        if names:
            ax.text(*(T + 1.25 * length * R[:, i]), f"${axis_name}_{{{name}}}$", color=colour, fontsize=10,
                    ha="center", va="center")
    ax.text(*(T + name_at), name, color=colour, fontsize=12, fontweight="bold", ha="center")


#: The camera on the robot: its axes, as columns, in the body's frame (x forward, y left, z up): x_c to the
#: right, z_c (the optical axis) forward and 25 degrees down, y_c = z_c x x_c.
_TILT = np.radians(25.0)
_R_BC = np.column_stack([[0.0, -1.0, 0.0], np.cross([np.cos(_TILT), 0.0, -np.sin(_TILT)], [0.0, -1.0, 0.0]),
                         [np.cos(_TILT), 0.0, -np.sin(_TILT)]])


def pose_chain_figure():
    """Frames chained by poses: the world w, a robot body b on it and a camera c on the body.

    ``G_wb`` places the body in the world (turned 30 degrees about z),
    ``G_bc`` the camera on the body (on a mast 1.4 high, looking forward and
    25 degrees down); the camera in the world is ``G_wc = G_wb G_bc``
    (:func:`camtheory.poses.compose_poses`), and what a projection needs is
    its inverse, the world-to-camera pose ``(R, T)`` of eq. 1
    (:func:`camtheory.poses.invert_pose`). The dotted line is the camera's
    optical axis, its z.

    Returns
    -------
    matplotlib.figure.Figure
        One 3-D panel.
    """
    G_wb = poses.pose_matrix(poses.rpy_to_matrix(0.0, 0.0, np.radians(30.0)), [3.0, 1.2, 0.0])
    G_bc = poses.pose_matrix(_R_BC, [0.3, 0.0, 1.4])
    G_wc = poses.compose_poses(G_wb, G_bc)
    R_wc, C = poses.pose_parts(G_wc)
    ahead = C + 1.8 * R_wc[:, 2]  # a stretch of the optical axis
    with style():
        fig, ax = new_figure(width=FIG_WIDTH, height=4.0, subplot_kw={"projection": "3d"})
        _triad(ax, np.eye(4), "w", COLORS["guide"], length=0.8)
        _triad(ax, G_wb, "b", COLORS["object"], length=0.55)
        _triad(ax, G_wc, "c", COLORS["camera"], length=0.5, name_at=(-0.1, 0.0, 0.22))
        origins = [np.zeros(3), G_wb[:3, 3], C]
        for (p, q), name, ls, shift in (((0, 1), "$G_{wb}$", "-", [0.3, -0.45, 0.0]),
                                        ((1, 2), "$G_{bc}$", "-", [0.45, 0.0, 0.0]),
                                        ((0, 2), "$G_{wc} = G_{wb}\\,G_{bc}$", "--", [-0.6, 0.0, 0.45])):
            a, b = origins[p], origins[q]
            ax.plot(*np.array([a, b]).T, color="black", lw=1.2, ls=ls)
            ax.text(*((a + b) / 2 + shift), name, fontsize=11, ha="center")
        ax.plot(*np.array([C, ahead]).T, color=COLORS["camera"], lw=1.0, ls=":")
        ax.view_init(elev=22, azim=-70)
        ax.set_box_aspect((1.5, 1.0, 0.55), zoom=1.45)
        ax.set_xlim(-0.5, 5.0)
        ax.set_ylim(-0.8, 3.0)
        ax.set_zlim(0, 2.0)
        for setter in (ax.set_xticks, ax.set_yticks, ax.set_zticks):
            setter([])
        ax.set_title("a camera on a robot: poses compose right to left", fontsize=11)
        _unclipped(ax)
    return fig


# ----------------------------------------------------------------------------------------- calibration


def lens_views_figure(experiment=None, which=(0, 3)):
    """Two of the rendered views of chapter 10's calibration, with the corners found in them.

    Circles: the detected corners; plus signs: the corners reprojected by the calibrated camera and lens
    (:func:`camtheory.distortion.project_distorted` with the estimated W, coefficients and pose of the view).
    The board's edges bend: the lens is a barrel lens.

    Parameters
    ----------
    experiment : LensExperiment, optional
        :func:`camtheory.images.lens_experiment`; run when not given.
    which : (int, int)
        The views shown.

    Returns
    -------
    matplotlib.figure.Figure
        Two panels.
    """
    from camtheory.images import lens_experiment

    exp = lens_experiment() if experiment is None else experiment
    cal = exp.calibration
    with style():
        fig, axes = new_figure(1, 2, width=FIG_WIDTH, height=2.9)
        for ax, i in zip(axes, which):
            image = exp.images[i]
            rows, cols = image.shape
            ax.imshow(image, cmap="gray", vmin=0, vmax=1, extent=(-0.5, cols - 0.5, rows - 0.5, -0.5))
            back = distortion.project_distorted(exp.X[i], cal.W, cal.R[i], cal.T[i], cal.coefficients)
            ax.plot(exp.p[i][:, 0], exp.p[i][:, 1], "o", ms=6, mfc="none", mec=COLORS["weak"], mew=1.3,
                    ls="none", label="detected")
            ax.plot(back[:, 0], back[:, 1], "+", ms=6, color=COLORS["camera"], mew=1.3, ls="none",
                    label="reprojected")
            image_axes(ax, cols, rows)
            ax.grid(False)
            ax.set_title(f"view {i + 1} of {len(exp.images)}", fontsize=11)
        fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", ncol=2, fontsize=10)
    return fig


# ----------------------------------------------------------------------------------------- animation


def distortion_animation(k1_range=(-0.4, 0.4), n_frames=49, n=9):
    """The grid of :func:`distorted_grid_figure` as k1 moves from barrel through zero to pincushion.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        `n_frames` frames, k1 evenly spaced over `k1_range` (through 0 for an odd count over a symmetric range).
    """
    k1s = np.linspace(*k1_range, int(n_frames))
    lines = grid_lines(n)
    with style():
        fig, ax = new_figure(width=5.2, height=4.2)
        drawn = _draw_grid(ax, k1s[0], lines, COLORS["camera"])
        _grid_legend(fig)
        title = ax.set_title(" ", fontsize=11)

    def update(i):
        k = np.array([k1s[i], 0.0, 0.0, 0.0, 0.0])
        for artist, xn in zip(drawn, lines):
            seen = distortion.to_pixels(distortion.distort(xn, k), CAMERA_W)
            artist.set_data(seen[:, 0], seen[:, 1])
        kind = "barrel" if k1s[i] < 0 else ("pincushion" if k1s[i] > 0 else "no distortion")
        title.set_text(f"$k_1$ = {k1s[i]:+.3f}: {kind}")
        return drawn + [title]

    return new_animation(fig, update, len(k1s), interval=100, animated=drawn + [title])
