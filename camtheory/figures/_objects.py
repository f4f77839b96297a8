"""Test objects and the default camera shared by the figures of chapters 2-5.

Keeping them in one place means every chapter photographs the same box with
the same camera, so a reader can compare the pictures across chapters.
"""

import numpy as np

from camtheory._validate import as_points, as_scalar

#: Image shape ``(rows, cols)`` of the default camera, in pixels: a 640 x 480 sensor (rows first,
#: as :data:`camtheory.images.IMAGE_SHAPE` and numpy's ``image.shape``).
IMAGE_SHAPE = (480, 640)


def box(width=1.0, height=1.0, depth=1.0, center=(0.0, 0.0, 0.0)):
    """Corners and edges of an axis-aligned box in the object frame.

    Parameters
    ----------
    width, height, depth : float
        Side lengths along x, y and z (positive).
    center : sequence of 3 floats
        Centre of the box.

    Returns
    -------
    X : ndarray, shape (8, 3)
        Corners; corner ``i`` has coordinates ``(+-w/2, +-h/2, +-d/2)`` with
        the signs given by the bits of ``i`` (bit 0: x, bit 1: y, bit 2: z).
    edges : ndarray, shape (12, 2)
        Index pairs of the corners joined by an edge.
    """
    half = np.array([as_scalar(width, "width", positive=True), as_scalar(height, "height", positive=True),
                     as_scalar(depth, "depth", positive=True)]) / 2
    signs = np.array([[1 if i & (1 << k) else -1 for k in range(3)] for i in range(8)], dtype=float)
    X = signs * half + np.asarray(center, dtype=float)
    edges = np.array([(i, i | (1 << k)) for i in range(8) for k in range(3) if not i & (1 << k)])
    return X, edges


def lattice(width=1.0, height=1.0, depth=1.0, n=5, center=(0.0, 0.0, 0.0)):
    """A regular n x n x n grid of points filling a box (a volume to measure errors over).

    Returns
    -------
    ndarray, shape (n**3, 3)
    """
    n = int(n)
    if n < 2:
        raise ValueError(f"n must be at least 2, got {n}")
    axes = [np.linspace(-s / 2, s / 2, n) for s in (width, height, depth)]
    g = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    return g + np.asarray(center, dtype=float)


def default_camera(T=(0.4, 0.25, 5.0), omega=0.35, phi=-0.5, kappa=0.15, f=1.0):
    """The book's camera: f = 1, a 640 x 480 sensor 1.0 x 0.75 units wide, principal point at the centre.

    Parameters
    ----------
    T : sequence of 3 floats
        Position of the object-frame origin in the camera frame (eq. 1).
    omega, phi, kappa : float
        Euler angles of R = Rx(omega) Ry(phi) Rz(kappa), radians (omega tilts about x_c; kappa turns about the object's z).
    f : float
        Image distance.

    Returns
    -------
    camtheory.camera.Camera
    """
    from camtheory.camera import Camera

    rows, cols = IMAGE_SHAPE
    sx = sy = cols / 1.0  # 640 pixels per unit: the sensor is 1.0 x 0.75 units
    return Camera.from_euler(f, sx, sy, cols / 2, rows / 2, omega, phi, kappa, T)


def draw_wireframe(ax, p, edges, color, lw=1.8, ls="-", label=None, alpha=1.0, zorder=2):
    """Draw the edges of a projected wireframe on a matplotlib axes.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    p : array_like, shape (N, 2)
        Projected corners (c, r).
    edges : array_like, shape (E, 2)
        Index pairs.

    Returns
    -------
    list of matplotlib.lines.Line2D
        One line per edge (the first carries `label`).
    """
    p = as_points(p, "p", dim=2, allow_empty=True)
    lines = []
    for k, (a, b) in enumerate(np.asarray(edges, dtype=int)):
        lines += ax.plot(p[[a, b], 0], p[[a, b], 1], color=color, lw=lw, ls=ls, alpha=alpha, zorder=zorder,
                         label=label if k == 0 else None, solid_capstyle="round")
    return lines
