"""Figures of chapter 6: rotations.

* :func:`active_passive_figure` -- the same matrix read two ways: turning a
  point (active) or turning the frame (passive).
* :func:`euler_frames` / :func:`euler_sequence_figure` -- 3-D small
  multiples: a frame turned about x, then y, then z, once about the moving
  (once and twice rotated) axes, as the notes describe it, and once about the
  fixed axes, which is what the notes' product ``Rx Ry Rz`` does.
* :func:`axis_angle_scene` / :func:`axis_angle_figure` -- 3-D: a vector turned
  about an axis (Rodrigues), with the cone it sweeps and the arc of its tip.
* :func:`gimbal_lock_figure` -- at phi = pi/2, omega and kappa turn the camera
  about the same axis; the Euler map loses a direction there.
* :func:`interpolation_figure` -- slerp against straight-line interpolation
  of the Euler angles: the path of the optical axis and the angular speed.

Conventions are those of :mod:`camtheory.rotations`: ``R`` maps object
coordinates to camera coordinates (``Xc = R X``), so the *rows* of R are the
camera axes written in the object frame; the scenes are drawn in the object
frame with z up.
"""

import numpy as np

from camtheory import rotations as rot
from camtheory._validate import as_array, as_scalar
from camtheory.rotations import euler_angular_velocity_jacobian  # noqa: F401 (moved to chapter 6)

from ._style import COLORS, FIG_WIDTH, label, make_accessible, new_animation, new_figure, style

__all__ = [
    "active_passive_figure",
    "euler_frames",
    "euler_sequence_figure",
    "axis_angle_scene",
    "axis_angle_figure",
    "gimbal_lock_figure",
    "interpolation_paths",
    "interpolation_figure",
    "gimbal_lock_animation",
    "slerp_animation",
]

#: Default Euler angles of the figures (radians): distinct enough that each step shows.
EULER_ANGLES = (np.radians(40.0), np.radians(35.0), np.radians(60.0))

#: Colours of the x, y, z axes of a rotated frame (the shared scene colours).
AXIS_COLORS = ("#D55E00", "#009E73", "#0072B2")  # x, y, z: the Okabe-Ito red, green and blue

#: Viewer placement for the 3-D scenes (object frame, z up).
_VIEW_POSITION = (4.2, 2.6, 2.3)


# ----------------------------------------------------------------------------- helpers


def _angles(omega, phi, kappa):
    return tuple(as_scalar(a, n) for a, n in ((omega, "omega"), (phi, "phi"), (kappa, "kappa")))


def _sweep(axis, v, angles):
    """Points ``axis_angle_to_matrix(axis, a) @ v`` for each angle a, shape (len(angles), 3)."""
    return rot.axis_angle_to_matrix(axis, np.asarray(angles, dtype=float)) @ np.asarray(v, dtype=float)


def _sphere_wireframe(ax, color="#CCCCCC"):
    """Draw a light unit-sphere wireframe (meridians and parallels) on a 3-D matplotlib axes."""
    t = np.linspace(0, 2 * np.pi, 121)
    for lat in np.radians([-60, -30, 0, 30, 60]):
        ax.plot(np.cos(lat) * np.cos(t), np.cos(lat) * np.sin(t), np.full_like(t, np.sin(lat)),
                color=color, lw=0.6, zorder=0)
    s = np.linspace(-np.pi / 2, np.pi / 2, 61)
    for lon in np.radians(np.arange(0, 180, 30)):
        for sign in (1, -1):
            ax.plot(sign * np.cos(s) * np.cos(lon), sign * np.cos(s) * np.sin(lon), np.sin(s),
                    color=color, lw=0.6, zorder=0)


def _setup_sphere_axes(ax, title, elev=22, azim=35):
    """Orthographic 3-D axes showing the unit sphere, the x, y, z axes and no box."""
    ax.set_proj_type("ortho")
    ax.view_init(elev=elev, azim=azim)
    ax.set_box_aspect((1, 1, 1), zoom=1.2)
    for setlim in (ax.set_xlim, ax.set_ylim, ax.set_zlim):
        setlim(-1.0, 1.0)
    ax.set_axis_off()
    ax.set_title(title, fontsize=11)
    _sphere_wireframe(ax, color="#DDDDDD")
    for i, name in enumerate("xyz"):
        e = np.eye(3)[i]
        ax.plot(*np.array([-1.15 * e, 1.15 * e]).T, color=COLORS["guide"], lw=0.8)
        ax.text(*(1.27 * e), name, color=COLORS["guide"], fontsize=10, ha="center", va="center")


def _replace_with_3d(fig, ax):
    """Swap a 2-D axes of a grid for a 3-D axes in the same slot."""
    spec = ax.get_subplotspec()
    ax.remove()
    return fig.add_subplot(spec, projection="3d")


# ----------------------------------------------------------------------------- active vs passive


def active_passive_figure(theta=np.radians(30.0), point=(1.6, 0.6)):
    """The two readings of a 2-D rotation by `theta`: turn the point, or turn the frame.

    Left (active): the point p is turned by theta counter-clockwise inside a
    fixed frame; its new coordinates are ``A(theta) p`` with the Rodrigues
    matrix ``A`` (:func:`camtheory.rotations.axis_angle_to_matrix` about z).
    Right (passive): the point stays, the frame turns by theta; the point's
    coordinates in the turned frame are ``Rz(theta) p`` with the notes'
    factor :func:`camtheory.rotations.rotation_z`, which equals ``A(-theta)``.

    Parameters
    ----------
    theta : float
        Rotation angle in radians.
    point : sequence of 2 floats
        The point p (x, y).

    Returns
    -------
    matplotlib.figure.Figure
        Two axes, titled "active" and "passive", each with the coordinates
        printed in a text box.
    """
    theta = as_scalar(theta, "theta")
    p2 = as_array(point, "point", (2,), allow_batch=False)
    p = np.array([p2[0], p2[1], 0.0])
    A = rot.axis_angle_to_matrix((0.0, 0.0, 1.0), theta)
    p_active = A @ p
    p_passive = rot.rotation_z(theta) @ p
    # The turned frame's axes, drawn in the old frame: columns of A.
    ex, ey = A[:2, 0], A[:2, 1]
    arc = np.linspace(0.0, theta, 40)
    r = np.hypot(*p[:2])
    a0 = np.arctan2(p[1], p[0])
    lim = 1.25 * max(r, 1.0) + 0.2
    with style():
        fig, (ax1, ax2) = new_figure(1, 2, height=4.0)
        for ax in (ax1, ax2):
            ax.set_aspect("equal")
            ax.set_xlim(-0.35 * lim, lim)
            ax.set_ylim(-0.35 * lim, lim)
            ax.grid(False)
            for d, name in ((np.array([1.0, 0.0]), "x"), (np.array([0.0, 1.0]), "y")):
                ax.annotate("", xy=1.0 * d, xytext=(0, 0),
                            arrowprops=dict(arrowstyle="-|>", color="black", lw=1.6))
                ax.text(*(1.08 * d + np.array([0.02, 0.02])), name, fontsize=12)
        # Active: the point moves, the frame stays.
        ax1.plot(*p[:2], "o", color=COLORS["guide"], ms=8)
        ax1.text(p[0] + 0.05, p[1] - 0.17, "p", color=COLORS["guide"], fontsize=12)
        ax1.plot(*p_active[:2], "o", color=COLORS["camera"], ms=8)
        ax1.text(p_active[0] + 0.06, p_active[1] + 0.04, "p'", color=COLORS["camera"], fontsize=12)
        ax1.plot(r * np.cos(a0 + arc), r * np.sin(a0 + arc), color=COLORS["camera"], lw=1.4, ls="--")
        ax1.text(0.02, 0.98, "point turned by $+\\theta$\n"
                 f"$p' = A(\\theta)\\,p = ({p_active[0]:.3f},\\ {p_active[1]:.3f})$",
                 transform=ax1.transAxes, va="top", fontsize=10,
                 bbox=dict(boxstyle="round", fc="white", ec="#CCCCCC"))
        label(ax1, None, None, "active (alibi): the point moves")
        # Passive: the frame turns, the point stays.
        for d, name in ((ex, "x'"), (ey, "y'")):
            ax2.annotate("", xy=1.0 * d, xytext=(0, 0),
                         arrowprops=dict(arrowstyle="-|>", color=COLORS["image"], lw=1.8))
            ax2.text(*(1.12 * d), name, color=COLORS["image"], fontsize=12)
        ax2.plot(0.45 * np.cos(arc), 0.45 * np.sin(arc), color=COLORS["image"], lw=1.2)
        ax2.plot(*p[:2], "o", color=COLORS["camera"], ms=8)
        ax2.text(p[0] + 0.05, p[1] - 0.17, "p", color=COLORS["camera"], fontsize=12)
        # Dotted projections of p onto the turned axes: its new coordinates.
        for d in (ex, ey):
            foot = (p[:2] @ d) * d
            ax2.plot([p[0], foot[0]], [p[1], foot[1]], color=COLORS["image"], lw=0.9, ls=":")
        ax2.text(0.02, 0.98, "frame turned by $+\\theta$\n"
                 f"$R_z(\\theta)\\,p = ({p_passive[0]:.3f},\\ {p_passive[1]:.3f})$",
                 transform=ax2.transAxes, va="top", fontsize=10,
                 bbox=dict(boxstyle="round", fc="white", ec="#CCCCCC"))
        label(ax2, None, None, "passive (alias): the frame moves")
        fig.suptitle(f"One rotation, two readings ($\\theta = {np.degrees(theta):.0f}^\\circ$, "
                     f"$p = ({p[0]:g},\\ {p[1]:g})$)")
    return fig


# ----------------------------------------------------------------------------- Euler sequence


def euler_frames(omega, phi, kappa, moving_axes=True):
    """The frame after each of the three Euler turns, by x, then y, then z.

    The frame starts aligned with the object frame and is turned (actively,
    as a rigid body) by `omega` about x, then by `phi` about y, then by
    `kappa` about z. With ``moving_axes=True`` the y and z of the second and
    third turns are the frame's own, once and twice rotated, axes (the notes'
    wording); with ``moving_axes=False`` they are the fixed object axes.

    Parameters
    ----------
    omega, phi, kappa : float
        Angles in radians.
    moving_axes : bool
        Turn about the frame's current axes (True) or the fixed axes (False).

    Returns
    -------
    frames : ndarray, shape (4, 3, 3)
        ``frames[k]`` holds, as columns, the frame's x, y, z axes in object
        coordinates after k turns. Since ``Xc = R X`` puts the camera axes in
        the rows of R, ``frames[3].T`` is the R that the sequence describes:
        ``Rx(omega) Ry(phi) Rz(kappa)`` (:func:`camtheory.rotations.euler_to_matrix`)
        for fixed axes, ``Rz(kappa) Ry(phi) Rx(omega)`` for moving axes.
    turn_axes : ndarray, shape (3, 3)
        Row k is the unit axis of turn k + 1 in object coordinates.
    """
    angles = _angles(omega, phi, kappa)
    B = np.eye(3)
    frames, turn_axes = [B], []
    for i, a in enumerate(angles):
        axis = B[:, i].copy() if moving_axes else np.eye(3)[i]
        B = rot.axis_angle_to_matrix(axis, a) @ B
        frames.append(B)
        turn_axes.append(axis)
    return np.array(frames), np.array(turn_axes)


_PRIMES = ("", "'", "''", "'''")


def _arrow3d(ax, v, color, lw, alpha=1.0, length=1.0):
    """A 3-D arrow from the origin to ``length * v`` on a matplotlib 3-D axes."""
    v = length * np.asarray(v, dtype=float)
    ax.quiver(0, 0, 0, *v, color=color, lw=lw, alpha=alpha, arrow_length_ratio=0.12, normalize=False)


def _euler_panel(ax, frames, turn_axes, angles, k):
    """Draw panel k (0: start, 1..3: after turn k) of one Euler sequence on a 3-D axes."""
    ax.set_proj_type("ortho")
    ax.view_init(elev=20, azim=32)
    ax.set_box_aspect((1, 1, 1), zoom=1.35)
    for setlim in (ax.set_xlim, ax.set_ylim, ax.set_zlim):
        setlim(-1.0, 1.0)
    ax.set_axis_off()
    # The object frame, grey and longer, for reference.
    for i, name in enumerate("xyz"):
        e = np.eye(3)[i]
        _arrow3d(ax, e, COLORS["guide"], 1.0, length=1.3)
        # No grey label where a turned axis lies along this one (at the start, or the axis of
        # the first turn): the two labels would print on top of each other.
        if np.max(frames[k].T @ e) < np.cos(np.radians(12.0)):
            # z is labelled beside its tip, not above it, clear of the panel title.
            pos, ha = ((1.3 * e + (0.12, -0.12, 0.0)), "left") if i == 2 else (1.42 * e, "center")
            ax.text(*pos, name, color=COLORS["guide"], fontsize=11, ha=ha, va="center")
    if k > 0:
        axis, a = turn_axes[k - 1], angles[k - 1]
        # Both halves of the turn's axis, the positive one past the arrows that lie along it (it would hide there).
        ax.plot(*np.array([-1.25 * axis, 1.6 * axis]).T, color="black", lw=1.6)
        t = np.linspace(0.0, a, 40)
        for i in range(3):
            tip = frames[k - 1][:, i]
            if abs(tip @ axis) > 0.999:
                continue  # the axis of the turn does not move
            # The frame before the turn (faint) and the arc its tip sweeps.
            _arrow3d(ax, tip, AXIS_COLORS[i], 1.2, alpha=0.4)
            ax.plot(*_sweep(axis, tip, t).T, color=AXIS_COLORS[i], lw=1.2, ls="--")
    for i, name in enumerate("xyz"):
        e = frames[k][:, i]
        _arrow3d(ax, e, AXIS_COLORS[i], 2.6)
        ax.text(*(1.2 * e), f"${name}{_PRIMES[k]}$", color=AXIS_COLORS[i], fontsize=14, ha="center",
                va="center", fontweight="bold")


def euler_sequence_figure(omega=EULER_ANGLES[0], phi=EULER_ANGLES[1], kappa=EULER_ANGLES[2], moving_axes=True):
    """Small multiples: the three Euler turns about moving axes, or about fixed axes.

    Four panels start from the object frame (grey) and turn a frame by omega
    about x, phi about y, kappa about z. ``moving_axes=True``: about x, the
    once-rotated y' and the twice-rotated z'' (how the notes describe R).
    ``moving_axes=False``: about the fixed x, y, z (what the notes' product
    ``R = Rx Ry Rz`` does). The turn axis is drawn in black, the frame before
    the turn faint and the arcs traced by the moving axis tips dashed. The two
    sequences end in different frames; only the fixed-axes one has the rows of
    ``euler_to_matrix(omega, phi, kappa)`` as its axes (the title says which).

    Parameters
    ----------
    omega, phi, kappa : float
        Angles in radians.
    moving_axes : bool
        Which sequence (the book shows both, one figure each).

    Returns
    -------
    matplotlib.figure.Figure
        Four 3-D axes in two rows of two.
    """
    angles = _angles(omega, phi, kappa)
    deg = [f"{np.degrees(a):.0f}^\\circ" for a in angles]
    R = rot.euler_to_matrix(*angles)
    if moving_axes:
        titles = ["start", f"1. about $x$ by $\\omega = {deg[0]}$", f"2. about $y'$ by $\\phi = {deg[1]}$",
                  f"3. about $z''$ by $\\kappa = {deg[2]}$"]
        row = "Moving axes x, y', z''"
    else:
        titles = ["start", f"1. about fixed $x$ by $\\omega = {deg[0]}$",
                  f"2. about fixed $y$ by $\\phi = {deg[1]}$", f"3. about fixed $z$ by $\\kappa = {deg[2]}$"]
        row = "Fixed axes x, y, z ($R = R_x R_y R_z$)"
    with style():
        fig = new_figure(width=6.4, height=6.4)[0]
        fig.clear()
        frames, turn_axes = euler_frames(*angles, moving_axes=moving_axes)
        axes = fig.subplots(2, 2, subplot_kw={"projection": "3d"}).ravel()
        for k, ax in enumerate(axes):
            _euler_panel(ax, frames, turn_axes, angles, k)
            ax.set_title(titles[k], fontsize=12, pad=4)
        match = np.allclose(frames[3].T, R)
        verdict = ("final axes = rows of $R_x R_y R_z = R$" if match
                   else "final axes = rows of $R_z R_y R_x \\neq R$")
        fig.suptitle(f"{row}:\n{verdict}", fontsize=12, color=COLORS["camera"] if match else COLORS["error"])
    return fig


# ----------------------------------------------------------------------------- axis-angle


def axis_angle_scene(axis=(0.3, 0.2, 1.0), theta=np.radians(120.0), v=(1.0, 0.0, 0.5), window_size=None):
    """3-D scene of Rodrigues' rotation: a vector turned by `theta` about `axis`.

    The unit axis is drawn in black from the origin. The vector ``v`` (blue)
    is turned to ``R v`` (vermillion) with
    :func:`camtheory.rotations.axis_angle_to_matrix`. Every intermediate
    position lies on a cone around the axis (drawn faint); the tip runs on a
    circle centred on the axis, whose swept arc is drawn with a few
    intermediate positions of the vector. The component of v along the axis
    does not change, only the perpendicular part turns.

    Parameters
    ----------
    axis : array_like, shape (3,)
        Rotation axis (normalised here; must be nonzero).
    theta : float
        Rotation angle in radians (right-hand rule about the axis).
    v : array_like, shape (3,)
        The vector that is turned; must not be parallel to the axis.
    window_size : tuple of int, optional
        Render size in pixels.

    Returns
    -------
    pyvista.Plotter
    """
    import pyvista as pv

    from . import _scene

    axis = as_array(axis, "axis", (3,), allow_batch=False)
    n = np.linalg.norm(axis)
    if n == 0:
        raise ValueError("axis must be a nonzero vector, got (0, 0, 0)")
    w = axis / n
    theta = as_scalar(theta, "theta")
    v = as_array(v, "v", (3,), allow_batch=False)
    along = (v @ w) * w
    perp = v - along
    rho = np.linalg.norm(perp)
    if rho <= 1e-9 * max(np.linalg.norm(v), 1e-300):
        raise ValueError(f"v must not be parallel to axis (it would not move), got v = {v.tolist()}")
    Rv = rot.axis_angle_to_matrix(w, theta) @ v
    L = max(1.3 * np.linalg.norm(v), 1.2 * abs(v @ w) + 0.3)

    pl = _scene.new_plotter(**({"window_size": window_size} if window_size else {}))
    # Look down on the circle from 50 degrees above its plane, facing the middle of the swept arc, with the
    # rotation axis pointing up on the screen: the swept angle opens towards the viewer instead of lying
    # edge-on along the line of sight.
    mid = _sweep(w, perp / rho, [theta / 2])[0]
    eye = 3.0 * L * (np.cos(np.radians(50)) * mid + np.sin(np.radians(50)) * w)
    _scene.set_view(pl, eye, 0.5 * along, up=w, view_angle=30)
    r = 0.012 * L
    # Object frame, faint and unlabelled (the axis, not the frame, is the subject).
    _scene.add_frame(pl, (0, 0, 0), np.eye(3), length=0.35 * L, labels=("x", "y", "z"), color=COLORS["guide"],
                     radius=0.35 * r, label_height=0.045 * L)
    # Axis.
    _scene.add_arrow(pl, (0, 0, 0), 1.15 * L * w, "black", radius=0.8 * r)
    _scene.add_label(pl, "axis omega", 1.15 * L * w, 0.07 * L, offset=0.12 * L * _scene.screen_right(pl) + 0.02 * L * w)
    # The cone swept by v in a full turn, and the circle of its tip.
    full = _sweep(w, v, np.linspace(0.0, 2 * np.pi, 73))
    cone = pv.PolyData(np.vstack([np.zeros(3), full]),
                       faces=np.hstack([[3, 0, i + 1, i + 2] for i in range(len(full) - 1)]))
    pl.add_mesh(cone, color=COLORS["camera"], opacity=0.10, lighting=False)
    _scene.add_segments(pl, full[:-1], full[1:], COLORS["guide"], 0.35 * r, opacity=0.8)
    # The swept arc, the angle theta as a filled sector of the tip's circle, and a few intermediate
    # positions of v.
    arc = _sweep(w, v, np.linspace(0.0, theta, 60))
    _scene.add_segments(pl, arc[:-1], arc[1:], COLORS["image"], 0.9 * r)
    sector = pv.PolyData(np.vstack([along, arc]),
                         faces=np.hstack([[3, 0, i + 1, i + 2] for i in range(len(arc) - 1)]))
    pl.add_mesh(sector, color=COLORS["image"], opacity=0.22, lighting=False)
    for t in np.linspace(0.0, theta, 5)[1:-1]:
        _scene.add_arrow(pl, (0, 0, 0), _sweep(w, v, [t])[0], COLORS["image"], radius=0.55 * r, opacity=0.6)
    # Centre of the circle on the axis, and the radii to the start and end tips.
    _scene.add_segments(pl, [along, along], [v, Rv], COLORS["guide"], 0.45 * r)
    _scene.add_points(pl, [along], "black", 1.6 * r)
    _scene.add_arrow(pl, (0, 0, 0), v, COLORS["camera"], radius=1.1 * r)
    _scene.add_arrow(pl, (0, 0, 0), Rv, COLORS["image"], radius=1.1 * r)
    h = 0.08 * L
    _scene.add_label(pl, "v", v, h, COLORS["camera"], offset=0.1 * L * perp / rho)
    _scene.add_label(pl, "R v", Rv, h, COLORS["image"], offset=0.1 * L * (Rv - along) / rho)
    _scene.add_label(pl, "theta", along + 0.62 * rho * mid, 0.9 * h, "black")
    _scene.fit_view(pl, zoom=1.45)
    return pl


def axis_angle_figure(axis=(0.3, 0.2, 1.0), theta=np.radians(120.0), v=(1.0, 0.0, 0.5), interactive=None):
    """Rendered :func:`axis_angle_scene`; optionally also written as an interactive page.

    Parameters
    ----------
    axis, theta, v
        As in :func:`axis_angle_scene`.
    interactive : str, optional
        If given, the scene is also exported to
        ``<interactive>.html`` in :func:`camtheory.figures.interactive_dir` (the book's own
        ``book/_generated/interactive`` while it is built).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from . import _scene

    pl = axis_angle_scene(axis=axis, theta=theta, v=v)
    return _scene.scene_figure(pl, interactive=interactive)


# ----------------------------------------------------------------------------- gimbal lock


def gimbal_lock_figure(omega=np.radians(20.0), kappa=np.radians(30.0), phis=(np.radians(35.0), np.pi / 2),
                       sweep=np.radians(80.0)):
    """Gimbal lock: at phi = 90 deg, changing omega or kappa turns the camera about the same axis.

    Left two panels (3-D, unit sphere): the path of the camera's optical axis
    (the third row of R) as omega alone sweeps by +-`sweep` (blue) and as
    kappa alone sweeps (orange), at two values of phi. At a generic phi the
    paths cross at an angle (two independent directions); at phi = 90 deg they
    lie on the same circle. Right: the singular values of the angular
    velocity Jacobian (:func:`camtheory.rotations.euler_angular_velocity_jacobian`) against phi;
    the smallest falls to zero at +-90 deg, where one direction of turning
    cannot be reached by any small change of the angles.

    Parameters
    ----------
    omega, kappa : float
        Angles (radians) around which the sweeps are made.
    phis : sequence of 2 floats
        The two values of phi (radians) of the 3-D panels.
    sweep : float
        Half range of each sweep, radians.

    Returns
    -------
    matplotlib.figure.Figure
        Two 3-D axes and one 2-D axes.
    """
    omega = as_scalar(omega, "omega")
    kappa = as_scalar(kappa, "kappa")
    sweep = as_scalar(sweep, "sweep", positive=True)
    phis = as_array(phis, "phis", (2,), allow_batch=False)
    s = np.linspace(-sweep, sweep, 61)
    phi_grid = np.linspace(-np.pi / 2, np.pi / 2, 181)
    sv = np.array([np.linalg.svd(rot.euler_angular_velocity_jacobian(omega, p, kappa), compute_uv=False)
                   for p in phi_grid])
    with style():
        fig, axes = new_figure(1, 3, width=FIG_WIDTH, height=3.2, width_ratios=[1, 1, 1.15])
        for ax2d, phi in zip(axes[:2], phis):
            ax = _replace_with_3d(fig, ax2d)
            _setup_sphere_axes(ax, f"$\\phi = {np.degrees(phi):.0f}^\\circ$", elev=28, azim=40)
            path_w = rot.euler_to_matrix(omega + s, phi, kappa)[:, 2, :]
            path_k = rot.euler_to_matrix(omega, phi, kappa + s)[:, 2, :]
            ax.plot(*path_w.T, color=COLORS["camera"], lw=4.0, alpha=0.85, label="vary $\\omega$")
            ax.plot(*path_k.T, color=COLORS["weak"], lw=1.8, ls="--", label="vary $\\kappa$")
            z0 = rot.euler_to_matrix(omega, phi, kappa)[2]
            ax.scatter(*z0, color="black", s=18, depthshade=False)
            ax.legend(loc="lower left", fontsize=9.5)
        ax = axes[2]
        for k, ls in zip(range(3), ("-", "--", ":")):
            ax.plot(np.degrees(phi_grid), sv[:, k], color="black" if k < 2 else COLORS["error"], ls=ls,
                    lw=1.6 if k < 2 else 2.4, label=f"$\\sigma_{k + 1}$")
        det = [abs(np.linalg.det(rot.euler_angular_velocity_jacobian(omega, p, kappa))) for p in phi_grid]
        ax.plot(np.degrees(phi_grid), det, color=COLORS["guide"], lw=6, alpha=0.3,
                label="$|\\det J| = |\\cos\\phi|$")
        ax.set_xticks([-90, -45, 0, 45, 90])
        # Head room above the curves, so the legend covers none of them.
        ax.set_ylim(-0.05, 2.3)
        ax.set_yticks([0.0, 0.5, 1.0, 1.5])
        ax.legend(fontsize=9.5, loc="upper center", ncol=2)
        label(ax, "$\\phi$ (degrees)", "singular values of $J$", "One direction is lost")
        fig.suptitle("Gimbal lock: the optical axis under a change of $\\omega$ or of $\\kappa$ alone")
    return fig


# ----------------------------------------------------------------------------- interpolation


def interpolation_paths(e0, e1, n=41):
    """Rotations along slerp and along straight-line Euler interpolation, and their angular speeds.

    Parameters
    ----------
    e0, e1 : array_like, shape (3,)
        Start and end Euler angles (omega, phi, kappa), radians.
    n : int
        Number of samples of t in [0, 1] (at least 3).

    Returns
    -------
    dict
        ``"t"`` (n,); ``"R_slerp"``, ``"R_euler"`` (n, 3, 3) the rotation
        matrices; ``"speed_slerp"``, ``"speed_euler"`` (n - 1,) the angle
        turned between consecutive samples divided by the step in t (rad per
        unit t), at the midpoints ``"t_mid"``; ``"angle"`` the angle of the
        shortest rotation from start to end (slerp's constant speed).
    """
    e0 = as_array(e0, "e0", (3,), allow_batch=False)
    e1 = as_array(e1, "e1", (3,), allow_batch=False)
    if int(n) != n or n < 3:
        raise ValueError(f"n must be an integer >= 3, got {n!r}")
    t = np.linspace(0.0, 1.0, int(n))
    R0, R1 = rot.euler_to_matrix(*e0), rot.euler_to_matrix(*e1)
    q = rot.slerp(rot.matrix_to_quaternion(R0), rot.matrix_to_quaternion(R1), t)
    R_slerp = rot.quaternion_to_matrix(q)
    R_euler = rot.euler_interpolate(e0, e1, t)
    dt = t[1] - t[0]

    def speed(Rs):
        # Angle of the relative rotation between consecutive samples.
        _, ang = rot.matrix_to_axis_angle(Rs[1:] @ np.swapaxes(Rs[:-1], -1, -2))
        return np.asarray(ang) / dt

    _, angle = rot.matrix_to_axis_angle(R1 @ R0.T)
    return {"t": t, "t_mid": 0.5 * (t[1:] + t[:-1]), "R_slerp": R_slerp, "R_euler": R_euler,
            "speed_slerp": speed(R_slerp), "speed_euler": speed(R_euler), "angle": float(angle)}


#: Default start and end Euler angles of :func:`interpolation_figure` (radians).
INTERPOLATION_ENDS = (np.radians((-60.0, 10.0, -40.0)), np.radians((120.0, 75.0, 150.0)))


def interpolation_figure(e0=INTERPOLATION_ENDS[0], e1=INTERPOLATION_ENDS[1], n=41):
    """Slerp versus Euler-angle interpolation, side by side.

    Left (3-D): the path of the tip of the camera's optical axis (third row
    of R) from the start to the end orientation, with a marker at every
    tenth of t: slerp (blue) moves along one great-circle-like arc with even
    spacing; the Euler path (orange) bends and its markers bunch up and spread
    out. Right: the angular speed (angle turned per unit t) against t. Slerp's
    is constant and equal to the angle of the shortest rotation; the Euler
    path's varies and its total (the area) is larger.

    Parameters
    ----------
    e0, e1 : array_like, shape (3,)
        Start and end Euler angles (omega, phi, kappa), radians.
    n : int
        Samples along each path.

    Returns
    -------
    matplotlib.figure.Figure
        One 3-D axes and one 2-D axes with two speed curves.
    """
    d = interpolation_paths(e0, e1, n)
    marks = np.linspace(0, len(d["t"]) - 1, 11).round().astype(int)
    total_s = float(np.sum(d["speed_slerp"]) * (d["t"][1] - d["t"][0]))
    total_e = float(np.sum(d["speed_euler"]) * (d["t"][1] - d["t"][0]))
    with style():
        fig, (axl, axr) = new_figure(1, 2, width=FIG_WIDTH, height=3.73, width_ratios=[1.1, 1])
        ax = _replace_with_3d(fig, axl)
        _setup_sphere_axes(ax, "path of the optical axis $\\mathbf{r}_3$", elev=24, azim=20)
        for key, color, name in (("R_slerp", COLORS["camera"], "slerp"), ("R_euler", COLORS["weak"], "Euler")):
            z = d[key][:, 2, :]
            ax.plot(*z.T, color=color, lw=2.2, label=name)
            ax.scatter(*z[marks].T, color=color, s=16, depthshade=False)
        start, end = d["R_slerp"][0, 2], d["R_slerp"][-1, 2]
        # Drawn last and outlined in white, so the path markers do not hide the two ends.
        ax.computed_zorder = False
        ax.scatter(*start, color="black", edgecolors="white", s=60, marker="s", depthshade=False, zorder=5)
        ax.scatter(*end, color="black", edgecolors="white", s=150, marker="*", depthshade=False, zorder=5)
        ax.text(*(1.15 * start), "start", fontsize=10, zorder=6)
        ax.text(*(1.15 * end), "end", fontsize=10, zorder=6)
        ax.legend(loc="lower left", fontsize=9)
        axr.plot(d["t_mid"], d["speed_slerp"], color=COLORS["camera"], lw=2.2,
                 label=f"slerp (total {np.degrees(total_s):.0f}$^\\circ$)")
        axr.plot(d["t_mid"], d["speed_euler"], color=COLORS["weak"], lw=2.2,
                 label=f"Euler angles (total {np.degrees(total_e):.0f}$^\\circ$)")
        axr.axhline(d["angle"], color=COLORS["guide"], ls=":", lw=1)
        axr.set_ylim(0, 1.15 * max(d["speed_euler"].max(), d["speed_slerp"].max()))
        axr.legend(loc="lower center", fontsize=9)
        label(axr, "t", "angular speed (rad per unit t)", "Rotation speed along the way")
        fig.suptitle("Two orientations joined by slerp and by Euler angles")
    return fig


# ----------------------------------------------------------------------------- animations


#: Euler angles (radians) of :func:`gimbal_lock_animation`: phi = 90 deg carries the first turn's axis onto z.
GIMBAL_ANGLES = (np.radians(40.0), np.pi / 2, np.radians(60.0))


def _frame_axes3d(ax, title):
    ax.set_proj_type("ortho")
    ax.set_box_aspect((1, 1, 1), zoom=1.25)
    for setlim in (ax.set_xlim, ax.set_ylim, ax.set_zlim):
        setlim(-1.0, 1.0)
    ax.set_axis_off()
    ax.set_title(title, fontsize=11)


def gimbal_lock_animation(omega=GIMBAL_ANGLES[0], phi=GIMBAL_ANGLES[1], kappa=GIMBAL_ANGLES[2], steps=16):
    """The book's R = Rx(omega) Ry(phi) Rz(kappa) built turn by turn, into gimbal lock.

    R is the sequence of turns about the fixed axes x, then y, then z (:func:`euler_frames` with
    ``moving_axes=False``, whose last frame is the rows of R), `steps` frames a turn. The object frame is grey,
    the turned frame coloured (x red, y green, z blue), the axis of the current turn a thick black line, and
    the axis of the first turn as the later turns have carried it a dashed grey line. The title reads the angle
    between that carried axis and the axis of the third turn, the fixed z: with ``phi = 90 deg`` the second
    turn brings it down onto z, and the third turn spins the frame about the same line as the first did: the
    angles have lost a direction.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        ``3 * steps + 1`` frames (the start, then `steps` per turn).
    """

    angles = _angles(omega, phi, kappa)
    steps = int(steps)
    if steps < 1:
        raise ValueError(f"steps must be a positive integer, got {steps!r}")
    names = ("fixed $x$ by $\\omega$", "fixed $y$ by $\\phi$", "fixed $z$ by $\\kappa$")
    with style():
        fig, ax2d = new_figure(width=5.0, height=4.2)
        ax = _replace_with_3d(fig, ax2d)

    def update(k):
        turn = 0 if k == 0 else (k - 1) // steps + 1  # 1, 2, 3: the turn under way
        done = [1.0 if i + 1 < turn else (((k - 1) % steps + 1) / steps if i + 1 == turn else 0.0)
                for i in range(3)]
        partial = [a * t for a, t in zip(angles, done)]
        frames, turn_axes = euler_frames(*partial, moving_axes=False)
        B = frames[3]
        ax.cla()
        deg = [np.degrees(a) for a in partial]
        state = (f"$\\omega$ = {deg[0]:.0f}°, $\\phi$ = {deg[1]:.0f}°, $\\kappa$ = {deg[2]:.0f}°")
        # The first turn's axis, carried by the later turns (about fixed axes, each turn moves what came before).
        carried = rot.axis_angle_to_matrix(turn_axes[2], partial[2]) @ rot.axis_angle_to_matrix(
            turn_axes[1], partial[1]) @ turn_axes[0]
        gap = np.degrees(np.arccos(np.clip(abs(carried @ turn_axes[2]), 0.0, 1.0)))
        step = "start" if turn == 0 else f"turn {turn}: about {names[turn - 1]}"
        with style():
            _frame_axes3d(ax, f"{step}\n{state}\nangle between the axes of turns 1 and 3: {gap:.0f}°")
            ax.view_init(elev=22, azim=35)
            for i, name in enumerate("xyz"):
                e = np.eye(3)[i]
                _arrow3d(ax, e, COLORS["guide"], 1.0, length=1.3)
                ax.text(*(1.45 * e), name, color=COLORS["guide"], fontsize=11, ha="center", va="center")
            ax.plot(*np.array([-1.3 * carried, 1.3 * carried]).T, color=COLORS["guide"], lw=1.4, ls="--")
            if turn:
                axis = turn_axes[turn - 1]
                ax.plot(*np.array([-1.25 * axis, 1.6 * axis]).T, color="black", lw=3.0)
            for i, name in enumerate("xyz"):
                _arrow3d(ax, B[:, i], AXIS_COLORS[i], 2.6)
                ax.text(*(1.15 * B[:, i]), f"${name}_c$", color=AXIS_COLORS[i], fontsize=13, ha="center",
                        va="center", fontweight="bold")
        make_accessible(fig)  # the texts are new in every frame: give them the book's contrast
        return []

    return new_animation(fig, update, 3 * steps + 1, interval=160)


def slerp_animation(e0=INTERPOLATION_ENDS[0], e1=INTERPOLATION_ENDS[1], n=49):
    """Slerp against Euler-angle interpolation in motion: two frames travel between the same orientations.

    Left: the frame along quaternion slerp; right: along straight-line interpolation of the Euler angles
    (:func:`interpolation_paths`). Each panel draws the moving frame (x red, y green, z blue), the path
    its optical axis r3 (z) has traced so far on the unit sphere, and the start (square) and end (star).
    The titles read the angle turned in the last step: constant for slerp, uneven for the Euler angles.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        `n` frames (t from 0 to 1).
    """

    d = interpolation_paths(e0, e1, n)
    keys = (("R_slerp", "slerp", d["speed_slerp"]), ("R_euler", "Euler angles", d["speed_euler"]))
    dt = d["t"][1] - d["t"][0]
    with style():
        fig, axes2d = new_figure(1, 2, width=7.6, height=3.7)
        axes = [_replace_with_3d(fig, a) for a in axes2d]

    def update(k):
        for ax, (key, name, speed) in zip(axes, keys):
            Rs = d[key]
            ax.cla()
            step = 0.0 if k == 0 else np.degrees(speed[k - 1] * dt)
            with style():
                _frame_axes3d(ax, f"{name}, t = {d['t'][k]:.2f}\nlast step turned {step:.1f}°")
                ax.view_init(elev=24, azim=20)
                _sphere_wireframe(ax, color="#DDDDDD")
                z = Rs[:, 2, :]
                ax.plot(*z[: k + 1].T, color="black", lw=2.2)
                ax.plot(*z[: k + 1].T, "o", color="black", ms=3)
                ax.plot(*z[0], "s", color="black", ms=7)
                ax.plot(*z[-1], "*", color="black", ms=12)
                for i in range(3):
                    _arrow3d(ax, Rs[k, i], AXIS_COLORS[i], 2.4)
                ax.text(*(1.18 * Rs[k, 2]), "$r_3$", color=AXIS_COLORS[2], fontsize=12, ha="center")
        make_accessible(fig)  # the texts are new in every frame: give them the book's contrast
        return []

    return new_animation(fig, update, len(d["t"]), interval=150)


# ----------------------------------------------------------------------------
# Rodrigues derived from the view along the axis; the quaternion's half angle

__all__ += ["rodrigues_derivation_figure", "half_angle_figure"]


def _arrow(ax, start, end, colour, ls="-", lw=2.2, label=None, zorder=3):
    """An arrow from start to end, and an invisible line carrying its legend entry (arrows have none)."""
    ax.annotate("", xy=end, xytext=start, zorder=zorder,
                arrowprops=dict(arrowstyle="-|>", color=colour, lw=lw, ls=ls, shrinkA=0, shrinkB=0,
                                mutation_scale=16))
    if label is not None:
        ax.plot([], [], color=colour, ls=ls, lw=lw, label=label)


def rodrigues_derivation_figure(axis=(0.3, 0.2, 1.0), theta=np.radians(120.0), v=(1.0, 0.0, 0.5)):
    """Rodrigues' formula read off two views: across the axis, and along it.

    Left, the plane of the axis w and v: v splits into ``v_par`` along the
    axis, which the rotation keeps, and ``v_perp`` across it. Right, looking
    down the axis: ``v_perp`` and ``w x v`` are perpendicular and equally long,
    so the turned part is ``cos(theta) v_perp + sin(theta) w x v`` (its two
    components dotted), on the circle of radius ``|v_perp|``. The numbers
    come from :func:`camtheory.rotations.rodrigues_parts` and
    :func:`camtheory.rotations.rodrigues_rotate`.

    Parameters
    ----------
    axis : array_like, shape (3,)
        Rotation axis (normalised).
    theta : float
        Angle, radians.
    v : array_like, shape (3,)
        The vector turned; must not lie along the axis (the view along the
        axis would show a point).

    Returns
    -------
    matplotlib.figure.Figure
        Two axes (side view, view along the axis), in units of v.
    """
    theta = as_scalar(theta, "theta")
    v = as_array(v, "v", (3,), allow_batch=False)
    v_par, v_perp, wxv = rot.rodrigues_parts(axis, v)
    Rv = rot.rodrigues_rotate(axis, theta, v)
    w = v_par / np.linalg.norm(v_par) if np.any(v_par) else np.asarray(axis, float) / np.linalg.norm(axis)
    r = float(np.linalg.norm(v_perp))
    if r <= 1e-9 * float(np.linalg.norm(v)):
        raise ValueError(f"v must not lie along the axis (its part across the axis is zero), got v = {v.tolist()}")
    e1, e2 = v_perp / r, wxv / r  # the dial seen along the axis: v_perp to the right, w x v up
    h = float(v_par @ w)
    turned = Rv - v_par
    c, s = float(turned @ e1), float(turned @ e2)
    with style():
        fig, (side, top) = new_figure(1, 2, width=8.0, height=4.3, width_ratios=[1.0, 1.35])
        # Side view: coordinates (along v_perp, along w).
        side.plot([0, 0], [-0.15, 1.35 * max(h, 0.5)], color="black", lw=1.2, ls=(0, (1, 2)))
        _arrow(side, (0, 0), (0, h), COLORS["object"], ls="--", label=r"$v_\parallel = (\omega \cdot v)\,\omega$")
        _arrow(side, (0, h), (r, h), COLORS["weak"], ls="-.", label=r"$v_\perp = v - v_\parallel$")
        _arrow(side, (0, 0), (r, h), COLORS["camera"], label="$v$")
        side.annotate(r"axis $\omega$", (0, 1.35 * max(h, 0.5)), xytext=(5, -12), textcoords="offset points")
        side.set_xlim(-0.25 * r, 1.3 * r)
        side.set_ylim(-0.2, 1.45 * max(h, 0.5))
        side.set_aspect("equal")
        side.legend(loc="lower right")
        label(side, None, None, "Across the axis: split v")
        side.set_xticks([]), side.set_yticks([])
        # View along the axis.
        t = np.linspace(0, 2 * np.pi, 200)
        top.plot(r * np.cos(t), r * np.sin(t), color=COLORS["guide"], lw=1.0, ls=(0, (4, 3)))
        _arrow(top, (0, 0), (r, 0), COLORS["weak"], ls="-.", label=r"$v_\perp$")
        _arrow(top, (0, 0), (0, r), COLORS["pixel"], ls=":", lw=2.4, label=r"$\omega \times v$ (a quarter turn)")
        _arrow(top, (0, 0), (c, s), COLORS["image"], lw=2.6,
               label=r"$\cos\theta\, v_\perp + \sin\theta\, \omega \times v$")
        top.plot([c, c], [0, s], color=COLORS["guide"], lw=1.0, ls=":")
        top.plot([0, c], [s, s], color=COLORS["guide"], lw=1.0, ls=":")
        a = np.linspace(0, theta, 60)
        top.plot(0.3 * r * np.cos(a), 0.3 * r * np.sin(a), color="black", lw=1.2)
        top.annotate(r"$\theta$", (0.3 * r * np.cos(theta / 2), 0.3 * r * np.sin(theta / 2)), xytext=(4, 4),
                     textcoords="offset points", fontsize=12)
        top.annotate(r"$\cos\theta\,|v_\perp|$", (c, 0), xytext=(0, -14), textcoords="offset points",
                     ha="center")
        top.annotate(r"$\sin\theta\,|v_\perp|$", (c, s / 2), xytext=(-6, 0), textcoords="offset points",
                     ha="right", va="center")
        top.plot(0, 0, "o", color="black", ms=5)
        top.set_xlim(-1.55 * r, 1.3 * r)
        top.set_ylim(-2.05 * r, 1.25 * r)  # room under the circle for the legend
        top.set_aspect("equal")
        top.set_xticks([]), top.set_yticks([])
        top.legend(loc="lower left")
        label(top, None, None, r"Along the axis: turn $v_\perp$ by $\theta$")
    return fig


def half_angle_figure(n=9):
    """Why the half angle: q(theta) comes back after 720 degrees, its rotation after 360.

    Left, the quaternions ``q = (cos(theta/2), 0, 0, sin(theta/2))`` of the
    turns about z in their (q0, q3) plane: a turn by theta moves q by
    theta / 2 round the unit circle, so theta and theta + 360 degrees land on
    opposite points, q and -q, which are the same rotation. Right, along
    theta: q0 = cos(theta/2) has period 720 degrees, the matrix entry
    R11 = cos(theta) of :func:`camtheory.rotations.quaternion_to_matrix`
    has period 360.

    Parameters
    ----------
    n : int
        Number of angles marked on the circle, 0 to 720 degrees (at least 3).

    Returns
    -------
    matplotlib.figure.Figure
        Two axes.
    """
    if not isinstance(n, (int, np.integer)) or isinstance(n, bool) or n < 3:
        raise ValueError(f"n must be an int >= 3, got {n!r}")
    z = np.array([0.0, 0.0, 1.0])
    marks = np.radians(np.linspace(0.0, 720.0, n))
    q_marks = rot.axis_angle_to_quaternion(np.broadcast_to(z, (n, 3)), marks)
    theta = np.radians(np.linspace(0.0, 720.0, 361))
    q = rot.axis_angle_to_quaternion(np.broadcast_to(z, (len(theta), 3)), theta)
    R11 = rot.quaternion_to_matrix(q)[:, 0, 0]
    deg = np.degrees(theta)
    with style():
        fig, (circle, curves) = new_figure(1, 2, width=8.0, height=4.6, width_ratios=[1.0, 1.3])
        t = np.linspace(0, 2 * np.pi, 200)
        circle.plot(np.cos(t), np.sin(t), color=COLORS["guide"], lw=1.0)
        first = q_marks[np.degrees(marks) < 360 - 1e-9]
        second = q_marks[np.degrees(marks) >= 360 - 1e-9]
        circle.plot(first[:, 0], first[:, 3], "o", color=COLORS["camera"], ms=8, ls="none",
                    label=r"$\theta$ in [0, 360)")
        circle.plot(second[:, 0], second[:, 3], "s", color=COLORS["weak"], ms=8, mec="black", ls="none",
                    label=r"$\theta$ in [360, 720]: $-q$")
        for angle, qm in zip(np.degrees(marks), q_marks):
            # First turn outside the circle, second turn inside: 0 and 720 share a point.
            at = (1.24 if angle < 360 - 1e-9 else 0.7) * qm[[0, 3]]
            circle.annotate(f"{angle:.0f}", at, ha="center", va="center")
        k = 1  # one pair q, -q joined through the centre
        circle.plot([q_marks[k, 0], -q_marks[k, 0]], [q_marks[k, 3], -q_marks[k, 3]], color="black", lw=1.0,
                    ls=(0, (2, 2)), label="$q$ and $-q$: one rotation")
        circle.set_xlim(-1.45, 1.45)
        circle.set_ylim(-1.45, 1.45)
        circle.set_aspect("equal")
        label(circle, "$q_0$", "$q_3$", "Turns about z, in the $(q_0, q_3)$ plane")
        curves.plot(deg, q[:, 0], color=COLORS["camera"], lw=2.2, label=r"$q_0 = \cos(\theta/2)$")
        curves.plot(deg, R11, color=COLORS["weak"], lw=2.2, ls="--", label=r"$R_{11} = \cos\theta$")
        curves.axvline(360, color=COLORS["guide"], lw=1.0, ls=":")
        curves.annotate("R back to I,\nq at -q", (360, -1.0), xytext=(6, 4), textcoords="offset points")
        curves.set_xticks([0, 180, 360, 540, 720])
        curves.set_ylim(-1.15, 1.15)
        handles = [h for ax in (circle, curves) for h in ax.get_legend_handles_labels()[0]]
        labels = [t for ax in (circle, curves) for t in ax.get_legend_handles_labels()[1]]
        fig.legend(handles, labels, loc="outside lower center", ncol=3)
        label(curves, r"$\theta$ (degrees)", None, "Periods: 720 for q, 360 for R")
    return fig
