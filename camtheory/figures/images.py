"""Figures of chapter 8: images formed through each model, and cameras and conics read back from them.

Each figure draws the result of one experiment of
:mod:`camtheory.images.experiments` (given, or run when left out), so that a
page can print the numbers its figure shows:

* :func:`model_images_figure` -- :func:`~camtheory.images.experiments.model_images`;
* :func:`calibration_figure` -- :func:`~camtheory.images.experiments.calibration_experiment`;
* :func:`single_plane_figure` -- :func:`~camtheory.images.experiments.single_plane_experiment`;
* :func:`affine_residual_figure` -- :func:`~camtheory.images.experiments.dolly_experiment`;
* :func:`ellipse_figure` -- :func:`~camtheory.images.experiments.ellipse_experiment`;
* :func:`ground_line_figure` -- :func:`~camtheory.images.experiments.ground_experiment`
  (four points on one line of the ground; chapter 7's five-point ground-plane
  test is :func:`camtheory.figures.invariants.ground_plane_figure`).

Every pixel comes from :mod:`camtheory.images`. The experiments and their
result types are importable from here too, as they were before they moved.
"""

import numpy as np

from camtheory.camera import project_homogeneous
from camtheory.conics import ellipse_points
from camtheory.homographies import apply_homography
from camtheory.images import IMAGE_SHAPE
from camtheory.images.experiments import (  # noqa: F401 (the experiments, importable from here as before)
    BLUR,
    GALLERY_MODELS,
    GROUND_LINE,
    GROUND_VIEWS,
    NOISE,
    CalibrationExperiment,
    DollyExperiment,
    EllipseExperiment,
    GroundView,
    ModelImages,
    SinglePlane,
    calibration_experiment,
    calibration_summary,
    dolly_experiment,
    ellipse_experiment,
    gallery_camera,
    ground_experiment,
    model_images,
    rough_guess,
    single_plane_experiment,
)
from camtheory.invariants import inscribed_cross_ratio  # noqa: F401 (moved to chapter 7)

from ._style import COLORS, FIG_WIDTH, image_axes, label, new_figure, style

__all__ = [
    "model_images_figure",
    "calibration_figure",
    "single_plane_figure",
    "affine_residual_figure",
    "ellipse_figure",
    "ground_line_figure",
]

_MODEL_COLORS = {"perspective": COLORS["perspective"], "weak_perspective": COLORS["weak"],
                 "paraperspective": COLORS["para"], "orthographic": COLORS["orthographic"]}
#: Colours of the rig's three faces (floor, wall x = 0, wall y = 0).
FACE_COLORS = (COLORS["camera"], COLORS["weak"], COLORS["object"])


def _grey(ax, img, window=None):
    """Show a grey image in pixel coordinates; `window` = (c_min, r_min, c_max, r_max), edge to edge."""
    rows, cols = img.shape
    c_min, r_min, c_max, r_max = window if window is not None else (-0.5, -0.5, cols - 0.5, rows - 0.5)
    ax.imshow(img, cmap="gray", vmin=0.0, vmax=1.0, extent=(c_min, c_max, r_max, r_min), interpolation="antialiased")
    ax.set_xlim(c_min, c_max)
    ax.set_ylim(r_max, r_min)
    ax.set_aspect("equal")
    ax.grid(False)


def _outline(ax, p, color, lw=1.6, ls="-", label_=None):
    q = np.vstack([p, p[:1]])
    ax.plot(q[:, 0], q[:, 1], color=color, lw=lw, ls=ls, label=label_)


# ----------------------------------------------------------------- image formation


def model_images_figure(distance=12.0, output_width=300):
    """The same tilted plane through four models, from one distance (one depth spread).

    Perspective, weak and para-perspective share one window around their
    images (the 560 x 420 sensor's border is dashed where it shows); the
    perspective outline (dotted blue) is drawn over the approximations.
    The orthographic image has its own window: it has the object's metric
    size (``s_x`` pixels per unit) and lies at the object's metric offset
    from the optical axis. The book shows two distances, two figures: a small
    depth spread (12 units away) and a large one (1.6 units).

    Returns
    -------
    matplotlib.figure.Figure
        Four axes in a row, each with one image.
    """
    data = model_images(distance, output_width)
    rows, cols = IMAGE_SHAPE
    with style():
        fig, axes = new_figure(1, 4, width=FIG_WIDTH, height=2.9)
        for j, (model, name) in enumerate(GALLERY_MODELS):
            ax = axes[j]
            _grey(ax, data.images[model], data.windows[model])
            ax.plot([-0.5, cols - 0.5, cols - 0.5, -0.5, -0.5], [-0.5, -0.5, rows - 0.5, rows - 0.5, -0.5],
                    ls="--", lw=1.0, color=COLORS["guide"])
            _outline(ax, data.outlines[model], _MODEL_COLORS[model], lw=1.4)
            if model in ("weak_perspective", "paraperspective"):
                _outline(ax, data.outlines["perspective"], COLORS["perspective"], lw=1.0, ls=":")
            err = np.abs(data.outlines[model] - data.outlines["perspective"]).max()
            sub = f"$\\delta z/\\bar z$ = {data.spread:.2f}" if model == "perspective" else (
                f"corners off {err:.0f} px" if model != "orthographic" else "own window")
            ax.set_title(f"{name}\n{sub}", fontsize=10)
            ax.tick_params(labelsize=9.5)
            ax.set_xlabel("c (px)", fontsize=9.5)
            if j == 0:
                ax.set_ylabel("r (px)", fontsize=9.5)
        fig.suptitle(f"One plane, four cameras, from {distance:g} units away", fontsize=11)
    return fig


# ----------------------------------------------------------------- calibration


def calibration_figure(exp=None, magnify=100.0):
    """The rig's image with its detected corners, and the reprojection residuals of the estimated P.

    Left: every detected corner (grey crosses), the matched ones coloured by
    face, and the reprojections of the rig's corners by the estimated P.
    Right: the residual vectors (detected minus reprojected), magnified.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes.
    """
    exp = calibration_experiment() if exp is None else exp
    cal, rig = exp.calibration, exp.rig
    q = project_homogeneous(cal.P, rig.X)
    face = rig.face[cal.index]
    rows, cols = exp.image.shape
    with style():
        fig, (ax, ax2) = new_figure(1, 2, width=FIG_WIDTH, height=4.1)
        _grey(ax, exp.image)
        ax.plot(cal.detected[:, 0], cal.detected[:, 1], "x", color=COLORS["guide"], ms=5, mew=1.0,
                label="detected, not on the rig")
        for f in range(len(rig.faces)):
            sel = face == f
            ax.plot(cal.p[sel, 0], cal.p[sel, 1], "o", mfc="none", mec=FACE_COLORS[f], ms=6, mew=1.4,
                    label=f"matched, face {f}")
        ax.plot(q[:, 0], q[:, 1], "+", color=COLORS["image"], ms=6, mew=1.0, label="reprojected by estimated P")
        # Under the panels: over the image it would hide corners.
        fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center", ncol=3, fontsize=9.5)
        label(ax, "c (px)", "r (px)", f"{len(cal.index)} of {len(rig.X)} rig corners found")
        res = cal.p - project_homogeneous(cal.P, cal.X)
        for f in range(len(rig.faces)):
            sel = face == f
            ax2.quiver(cal.p[sel, 0], cal.p[sel, 1], magnify * res[sel, 0], magnify * res[sel, 1], angles="xy",
                       scale_units="xy", scale=1.0, color=FACE_COLORS[f], width=0.004)
        image_axes(ax2, cols, rows, title=f"residuals x {magnify:g}: rms {cal.rms:.3f} px",
                   xlabel="c (px)", ylabel="r (px)")
        ax2.set_xlim(-0.5, cols - 0.5)
        ax2.set_ylim(rows - 0.5, -0.5)
    return fig


# ----------------------------------------------------------------- one plane


def single_plane_figure(exp=None, plane=None):
    """One face: its grid mapped by the estimated homography, and the face rectified by it.

    Left: the image with the face's grid lines (plane lines ``a = k``,
    ``b = k``) drawn through H. Right: the image resampled on the face's
    coordinates with H (:func:`camtheory.images.rectify`): the face seen
    head-on, its squares square again.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes.
    """
    exp = calibration_experiment() if exp is None else exp
    plane = single_plane_experiment(exp) if plane is None else plane
    face = exp.rig.faces[plane.face_index]
    n = int(round(face.extent[0]))
    s = np.linspace(0, face.extent[0], 50)
    with style():
        fig, (ax, ax2) = new_figure(1, 2, width=FIG_WIDTH, height=3.47, width_ratios=(1.35, 1.0))
        _grey(ax, exp.image)
        for k in range(n + 1):
            for line in (np.column_stack([np.full_like(s, k), s]), np.column_stack([s, np.full_like(s, k)])):
                p = apply_homography(plane.H, line)
                ax.plot(p[:, 0], p[:, 1], color=FACE_COLORS[plane.face_index], lw=1.0)
        label(ax, "c (px)", "r (px)", f"face {plane.face_index}: its grid through the estimated H")
        w, h = face.extent
        # b up, as the face is seen head-on from the camera's side (b is z on the walls).
        ax2.imshow(plane.rectified, cmap="gray", vmin=0, vmax=1, extent=(0, w, 0, h), origin="lower")
        ax2.grid(False)
        ax2.set_aspect("equal")
        label(ax2, "a (plane units)", "b (plane units)", "the face rectified by H")
    return fig


# ----------------------------------------------------------------- affine fit against depth spread


def affine_residual_figure(data=None):
    """Residual of the least-squares affine camera against the relative depth spread (log-log).

    Returns
    -------
    matplotlib.figure.Figure
        One axes with three curves (affine on detections, affine on exact
        projections, perspective DLT on detections) and the 1/20 rule.
    """
    data = dolly_experiment() if data is None else data
    with style():
        fig, ax = new_figure(width=8.0, height=4.2)
        ax.loglog(data.spread, data.affine_rms, "o-", color=COLORS["affine"], label="affine fit, detected corners")
        ax.loglog(data.spread, data.affine_rms_exact, "s--", color=COLORS["weak"], ms=4,
                  label="affine fit, exact projections (model error only)")
        ax.loglog(data.spread, data.dlt_rms, "^-", color=COLORS["perspective"],
                  label="perspective DLT, detected corners (detection noise)")
        # Slope of the model error on the log-log plot (1 means: proportional to the spread).
        slope = np.polyfit(np.log(data.spread), np.log(data.affine_rms_exact), 1)[0]
        ax.text(0.97, 0.3, f"model error: slope {slope:.2f}\non log-log axes", transform=ax.transAxes,
                ha="right", va="bottom", fontsize=10, color=COLORS["weak"])
        ax.axvline(1 / 20, color=COLORS["guide"], ls=":", lw=1.5)
        ax.annotate("$\\delta z = \\bar z / 20$", (1 / 20, ax.get_ylim()[1]), xytext=(4, -14),
                    textcoords="offset points", color=COLORS["guide"])
        ax.legend(loc="upper left", fontsize=10)
        label(ax, "relative depth spread $\\max|z_c - \\bar z_c| / \\bar z_c$", "rms residual (px)",
              "An affine camera fitted to the rig")
    return fig


# ----------------------------------------------------------------- ellipse and Chasles


def ellipse_figure(exp=None):
    """The detected ellipse of a projected circle, and Chasles' cross ratio measured on its edge pixels.

    Left: the image, its edge pixels, the fitted ellipse, the exact image of
    the circle (dashed), the ellipse's centre and the image of the circle's
    centre, and the pencil from one edge pixel to A, B, C, D. Right, top: the
    cross ratio of the pencil from each edge pixel P (dots) and from points
    of the fitted ellipse (line) against P's position; bottom: the lengths
    PA and PC, which change all the time.

    Returns
    -------
    matplotlib.figure.Figure
        Three axes.
    """
    exp = ellipse_experiment() if exp is None else exp
    det = exp.detection
    with style():
        fig, axes = new_figure(2, 2, width=FIG_WIDTH, height=4.9, width_ratios=(1.2, 1.0))
        # The left column becomes one tall axes for the image.
        gs = axes[0, 0].get_subplotspec().get_gridspec()
        for a in axes[:, 0]:
            a.remove()
        ax = fig.add_subplot(gs[:, 0])
        ax_cr, ax_d = axes[:, 1]
        ax_d.sharex(ax_cr)
        _grey(ax, exp.image)
        ax.plot(det.edges[::3, 0], det.edges[::3, 1], ".", color=COLORS["weak"], ms=2, label="edge pixels (every 3rd)")
        t = np.linspace(0, 2 * np.pi, 300)
        fit = ellipse_points(det.center, det.axes, det.angle, t)
        ax.plot(fit[:, 0], fit[:, 1], color=COLORS["perspective"], lw=1.4, label="fitted ellipse")
        true = ellipse_points(*exp.true_ellipse, t)
        ax.plot(true[:, 0], true[:, 1], color=COLORS["image"], lw=1.2, ls="--", label="exact image of the circle")
        ax.plot(*det.center, "+", color=COLORS["perspective"], ms=10, mew=2, label="ellipse centre")
        ax.plot(*exp.centre_image, "x", color=COLORS["image"], ms=8, mew=2, label="image of the circle's centre")
        P0 = exp.P_edges[np.argmin(np.abs(exp.t_edges - 5.5))]  # on the free arc between D and A
        for name, A in zip("ABCD", exp.ABCD):
            ax.plot([P0[0], A[0]], [P0[1], A[1]], color=COLORS["object"], lw=1.0)
            ax.annotate(name, A, xytext=(4, -10), textcoords="offset points", color=COLORS["object"],
                        fontweight="bold")
        ax.annotate("P", P0, xytext=(4, 4), textcoords="offset points", color=COLORS["object"], fontweight="bold")
        # Zoom on the ellipse and the sight lines.
        lo, hi = det.edges.min(axis=0), det.edges.max(axis=0)
        ax.set_xlim(lo[0] - 30, hi[0] + 30)
        ax.set_ylim(hi[1] + 30, lo[1] - 30)
        label(ax, "c (px)", "r (px)", "Detected ellipse")
        deg = np.degrees
        ax_cr.plot(deg(exp.t_edges), exp.cr_edges, ".", ms=2.5, color=COLORS["weak"], label="edge pixels")
        ax_cr.plot(deg(exp.t_fit), exp.cr_fit, color=COLORS["perspective"], lw=1.6, label="fitted ellipse")
        ax_cr.axhline(exp.cr_true, color=COLORS["image"], ls="--", lw=1.2, label="circle (truth)")
        for tt in exp.t_abcd:
            ax_cr.axvline(deg(tt), color=COLORS["guide"], lw=0.8, ls=":")
            ax_d.axvline(deg(tt), color=COLORS["guide"], lw=0.8, ls=":")
        spread = np.percentile(exp.cr_edges, [1, 99])
        pad = 0.6 * (spread[1] - spread[0])
        ax_cr.set_ylim(spread[0] - pad, spread[1] + pad)
        label(ax_cr, None, "cross ratio from P", "Chasles' theorem")
        for name, A, color in (("PA", exp.ABCD[0], COLORS["object"]), ("PC", exp.ABCD[2], COLORS["para"])):
            ax_d.plot(deg(exp.t_edges), np.linalg.norm(exp.P_edges - A, axis=1), ".", ms=2.5, color=color,
                      label=f"|{name}|")
        label(ax_d, "position of P on the ellipse (deg)", "length (px)")
        ax_d.set_xlim(0, 360)
        # One legend for the three panels, under them: inside a panel it would cover the data.
        handles, labels = [], []
        for a in (ax, ax_cr, ax_d):
            for h, lab in zip(*a.get_legend_handles_labels()):
                if lab not in labels:
                    handles.append(h)
                    labels.append(lab)
        legend = fig.legend(handles, labels, loc="outside lower center", ncol=3, fontsize=9.5, handlelength=1.5,
                            columnspacing=1.0)
        for h in legend.legend_handles:  # the dots of the point clouds, large enough to see in the legend
            if h.get_marker() == ".":
                h.set_markersize(8)
    return fig


# ----------------------------------------------------------------- ground line


def ground_line_figure(data=None):
    """Two views of a floor with four points on one line: the cross ratio is kept, the spacing is not.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per view.
    """
    views, truth, spacing = ground_experiment() if data is None else data
    with style():
        fig, axes = new_figure(1, len(views), width=FIG_WIDTH, height=3.64)
        for k, (ax, v) in enumerate(zip(np.atleast_1d(axes), views)):
            _grey(ax, v.image)
            ax.plot(v.points[:, 0], v.points[:, 1], "-", color=COLORS["image"], lw=1.2)
            ax.plot(v.points[:, 0], v.points[:, 1], "o", mfc="none", mec=COLORS["image"], ms=9, mew=2)
            d = (v.points[3] - v.points[0]) / np.linalg.norm(v.points[3] - v.points[0])
            normal = np.array([-d[1], d[0]])
            for i, (name, p) in enumerate(zip("ABCD", v.points)):
                # Labels on alternate sides of the line, so close points stay readable.
                off = (14 if i % 2 else -14) * normal
                ax.annotate(name, p, xytext=(off[0], -off[1]), textcoords="offset points", color=COLORS["image"],
                            ha="center", va="center",
                            fontweight="bold", fontsize=11,
                            bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8))
            label(ax, "c (px)", "r (px)",
                  f"view {k + 1}: cross ratio {v.cross_ratio:.4f}\n|AB|/|BC| = {v.spacing:.2f}")
            ax.title.set_fontsize(10)
        fig.suptitle(f"On the ground: cross ratio {truth:.4f}, |AB|/|BC| = {spacing:.2f}", fontsize=11)
    return fig
