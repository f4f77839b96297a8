"""Calibration with distortion: Zhang's method from views of a plane, then a refinement of everything at once.

A checkerboard seen in several views fixes the camera without a 3-D rig:

1. each view's homography ``H = W [r1 r2 T]`` (the board's plane z = 0,
   :func:`camtheory.images.dlt_homography`);
2. **Zhang's constraints**: the columns of ``W^-1 H`` are the rotation's
   first two columns, orthonormal, so with ``omega = W^-T W^-1`` (the image
   of the absolute conic, :func:`camtheory.finite.image_of_absolute_conic`)
   each view gives two linear equations ``h1^T omega h2 = 0`` and
   ``h1^T omega h1 - h2^T omega h2 = 0`` in the six entries of omega; three
   views (or more) fix omega, and a Cholesky factorisation gives W
   (:func:`zhang_intrinsics`); each view's pose follows from its H
   (:func:`camtheory.images.homography_pose`);
3. **refinement**: the interior ``(f sx, f sy, c0, r0)``, the distortion
   ``(k1, k2, p1, p2, k3)`` (from zero) and every view's pose are moved
   together by Levenberg-Marquardt to minimise the squared reprojection
   error over all views (:func:`calibrate_lens`): the model and the cost of
   ``cv2.calibrateCamera`` with its default flags (no skew), hence the same
   minimum.

:func:`board_views` places a board in front of a camera in several poses,
:func:`render_board_views` photographs it through a distorting lens
(:func:`camtheory.images.render_faces` with ``undistort``) and
:func:`detect_board` finds and labels the corners in each image.
"""

from functools import partial
from typing import NamedTuple

import numpy as np

from camtheory._validate import as_intrinsic, as_points, as_positive_int, as_scalar
from camtheory.distortion import EXAMPLE_LENS, EXAMPLE_W, project_distorted, undistort_pixels
from camtheory.finite import intrinsics_from_absolute_conic
from camtheory.frames import look_at
from camtheory.images import _refine
from camtheory.images.calibration import detect_corners, dlt_homography, homography_pose, match_pixels
from camtheory.images.render import IMAGE_SHAPE, Face, checkerboard, degrade, render_faces

__all__ = [
    "LensCalibration",
    "zhang_constraints",
    "zhang_intrinsics",
    "calibrate_lens",
    "BoardViews",
    "board_views",
    "render_board_views",
    "detect_board",
    "LensExperiment",
    "lens_experiment",
]


class LensCalibration(NamedTuple):
    """Result of :func:`calibrate_lens`.

    Attributes
    ----------
    W : ndarray, shape (3, 3)
        ``[[f sx, 0, c0], [0, f sy, r0], [0, 0, 1]]``.
    coefficients : ndarray, shape (5,)
        ``(k1, k2, p1, p2, k3)``.
    R : ndarray, shape (V, 3, 3)
    T : ndarray, shape (V, 3)
        Each view's pose (eq. 1, the board's frame to the camera's).
    rms : float
        Root-mean-square reprojection error over every point of every view, pixels.
    steps : int
        Levenberg-Marquardt steps tried.
    """

    W: np.ndarray
    coefficients: np.ndarray
    R: np.ndarray
    T: np.ndarray
    rms: float
    steps: int


def _views(X_views, p_views, minimum):
    """Checked views: lists of board points (z = 0) and their pixels."""
    if isinstance(X_views, np.ndarray) or isinstance(p_views, np.ndarray):
        X_views, p_views = list(X_views), list(p_views)
    try:
        pairs = list(zip(X_views, p_views, strict=True))
    except (TypeError, ValueError):
        raise ValueError("X_views and p_views must be sequences of the same length (one entry per view), "
                         f"got {type(X_views).__name__} and {type(p_views).__name__}") from None
    if len(pairs) < minimum:
        raise ValueError(f"X_views and p_views must hold at least {minimum} views, got {len(pairs)}")
    out = []
    for i, (X, p) in enumerate(pairs):
        X = as_points(X, f"X_views[{i}]")
        p = as_points(p, f"p_views[{i}]", dim=2)
        if len(X) != len(p) or len(X) < 4:
            raise ValueError(f"X_views[{i}] and p_views[{i}] must hold the same number of points, at least 4, "
                             f"got {len(X)} and {len(p)}")
        if np.any(X[:, 2] != 0):
            raise ValueError(f"X_views[{i}] must be points of the board's plane z = 0, got z up to "
                             f"{float(np.abs(X[:, 2]).max()):.3g}")
        out.append((X, p))
    return out


def zhang_constraints(H):
    """The two rows of Zhang's constraints that one homography puts on ``b = (w11, w12, w22, w13, w23, w33)``.

    With ``v_ij = (h1i h1j, h1i h2j + h2i h1j, h2i h2j, h3i h1j + h1i h3j,
    h3i h2j + h2i h3j, h3i h3j)`` (h_i the columns of H),
    ``h_i^T omega h_j = v_ij . b``: the rows are ``v_12`` and ``v_11 - v_22``.

    Parameters
    ----------
    H : array_like, shape (3, 3)
        A plane's homography, any scale.

    Returns
    -------
    ndarray, shape (2, 6)
    """
    H = as_points(H, "H", dim=3)
    if H.shape != (3, 3):
        raise ValueError(f"H must have shape (3, 3), got shape {H.shape}")
    H = H / np.linalg.norm(H)

    def v(i, j):
        a, b = H[:, i], H[:, j]
        return np.array([a[0] * b[0], a[0] * b[1] + a[1] * b[0], a[1] * b[1],
                         a[2] * b[0] + a[0] * b[2], a[2] * b[1] + a[1] * b[2], a[2] * b[2]])

    return np.stack([v(0, 1), v(0, 0) - v(1, 1)])


def zhang_intrinsics(homographies):
    """W from three or more views of a plane: omega from Zhang's constraints, then its Cholesky factor.

    Parameters
    ----------
    homographies : sequence of array_like, shape (3, 3)
        One homography per view (the plane z = 0 to pixels), at least 3,
        the plane in different orientations.

    Returns
    -------
    W : ndarray, shape (3, 3)
        Upper triangular, ``W[2, 2] = 1``, a skew allowed.

    Raises
    ------
    ValueError
        For fewer than three views, or views that do not fix omega
        (e.g. planes all parallel to one another).
    """
    homographies = list(homographies)
    if len(homographies) < 3:
        raise ValueError(f"homographies must hold at least 3 views (each gives 2 equations for omega's 5 "
                         f"degrees of freedom), got {len(homographies)}")
    V = np.vstack([zhang_constraints(H) for H in homographies])
    # Each unknown is an entry of omega, of very different sizes in pixels: equilibrate the columns.
    size = np.linalg.norm(V, axis=0)
    size[size == 0] = 1.0
    _, s, vh = np.linalg.svd(V / size)
    if s[-2] <= 1e-9 * s[0]:
        raise ValueError("homographies must fix omega: the views give fewer than 5 independent constraints "
                         "(planes parallel to one another, or to the image)")
    b = vh[-1] / size
    omega = np.array([[b[0], b[1], b[3]], [b[1], b[2], b[4]], [b[3], b[4], b[5]]])
    return intrinsics_from_absolute_conic(omega)


def _unpack(params):
    """``(W, k, R, T)`` of a state of the refinement (W without skew, OpenCV's model)."""
    fsx, fsy, c0, r0 = params["interior"]
    W = np.array([[fsx, 0.0, c0], [0.0, fsy, r0], [0.0, 0.0, 1.0]])
    return W, params["k"], params["R"], params["T"]


def calibrate_lens(X_views, p_views, W=None):
    """Calibrate a camera with distortion from views of a plane: Zhang's method, then Levenberg-Marquardt.

    Parameters
    ----------
    X_views : sequence of array_like, shape (N_i, 3)
        Each view's board points in the board's frame (z = 0).
    p_views : sequence of array_like, shape (N_i, 2)
        Their observed pixels.
    W : array_like, shape (3, 3), optional
        A starting intrinsic matrix; by default Zhang's (:func:`zhang_intrinsics`,
        its skew dropped).

    Returns
    -------
    LensCalibration

    Raises
    ------
    ValueError
        For fewer than three views, or views that do not fix the camera.
    """
    views = _views(X_views, p_views, 3)
    H = [dlt_homography(X[:, :2], p) for X, p in views]
    W0 = zhang_intrinsics(H) if W is None else as_intrinsic(W).copy()
    W0[0, 1] = 0.0  # OpenCV's model: pixel axes at right angles
    poses = [homography_pose(h, W0) for h in H]
    state = {"interior": np.array([W0[0, 0], W0[1, 1], W0[0, 2], W0[1, 2]]), "k": np.zeros(5),
             "R": np.array([R for R, _ in poses]), "T": np.array([T for _, T in poses])}
    n_views = len(views)
    offsets = np.cumsum([0] + [2 * len(X) for X, _ in views])

    def evaluate(state):
        W, k, Rs, Ts = _unpack(state)
        r = np.empty(offsets[-1])
        J = np.zeros((offsets[-1], 9 + 6 * n_views))
        for i, (X, p) in enumerate(views):
            proj = _refine.reproject(X, W, Rs[i], Ts[i], k)
            rows = slice(offsets[i], offsets[i + 1])
            r[rows] = (proj.p - p).ravel()
            J[rows, :4] = proj.intrinsics.reshape(-1, 4)
            J[rows, 4:9] = proj.distortion.reshape(-1, 5)
            J[rows, 9 + 6 * i:15 + 6 * i] = proj.pose.reshape(-1, 6)
        return r, J

    def update(state, step):
        moved = [_refine.moved(R, T, step[9 + 6 * i:15 + 6 * i]) for i, (R, T) in enumerate(zip(state["R"], state["T"]))]
        return {"interior": state["interior"] + step[:4], "k": state["k"] + step[4:9],
                "R": np.array([R for R, _ in moved]), "T": np.array([T for _, T in moved])}

    scale = np.concatenate([state["interior"], np.ones(5), np.tile(np.ones(6), n_views)])
    state, cost, steps = _refine.levenberg_marquardt(evaluate, update, state, scale)
    W, k, Rs, Ts = _unpack(state)
    return LensCalibration(W, k.copy(), Rs, Ts, float(np.sqrt(cost / (offsets[-1] / 2))), steps)


# ----------------------------------------------------------------------------------------- synthetic views


class BoardViews(NamedTuple):
    """A checkerboard in several poses before one camera (:func:`board_views`).

    Attributes
    ----------
    board : Face
        The board: ``n_a x n_b`` squares of side `square` on the plane z = 0.
    X : ndarray, shape (K, 3)
        Its inner corners (z = 0).
    W : ndarray, shape (3, 3)
    coefficients : ndarray, shape (5,)
        The lens's distortion.
    R : ndarray, shape (V, 3, 3)
    T : ndarray, shape (V, 3)
        Each view's pose.
    """

    board: Face
    X: np.ndarray
    W: np.ndarray
    coefficients: np.ndarray
    R: np.ndarray
    T: np.ndarray

    def pixels(self, i):
        """The exact pixels of the corners in view i, through the lens: shape (K, 2)."""
        return project_distorted(self.X, self.W, self.R[i], self.T[i], self.coefficients)


def board_views(n_views=10, *, n_a=9, n_b=7, square=1.0, W=None, coefficients=EXAMPLE_LENS, distance=12.0, reach=0.4,
                seed=0):
    """A board seen by one camera from `n_views` directions (tilted up to about 40 degrees), filling much of the image.

    Parameters
    ----------
    n_views : int
        Number of views, at least 3.
    n_a, n_b : int
        Squares along the board's two sides (its inner corners: ``(n_a - 1) x (n_b - 1)``).
    square : float
        Side of a square.
    W : array_like, shape (3, 3), optional
        Intrinsic matrix; by default :data:`camtheory.distortion.EXAMPLE_W`.
    coefficients : array_like, shape (5,)
        The lens's Brown-Conrady coefficients (:data:`camtheory.distortion.EXAMPLE_LENS`).
    distance : float
        Distance of the camera from the board's centre.
    reach : float
        How far from the board's centre the camera aims, as a fraction of
        the board's half sides: the views put the board in turn near each
        corner of the image, where distortion is largest.
    seed : int
        Draws the viewing directions and rolls.

    Returns
    -------
    BoardViews
    """
    n_views = as_positive_int(n_views, "n_views")
    n_a, n_b = as_positive_int(n_a, "n_a"), as_positive_int(n_b, "n_b")
    square = as_scalar(square, "square", positive=True)
    distance = as_scalar(distance, "distance", positive=True)
    reach = as_scalar(reach, "reach")
    W = as_intrinsic(EXAMPLE_W if W is None else W)
    k = np.asarray(coefficients, dtype=float)
    board = Face.make(checkerboard(n_a, n_b, 16), np.zeros(3), [1.0, 0, 0], [0, 1.0, 0], (n_a * square, n_b * square))
    g = np.stack(np.meshgrid(np.arange(1, n_a) * square, np.arange(1, n_b) * square), axis=-1).reshape(-1, 2)
    X = np.column_stack([g, np.zeros(len(g))])
    centre = np.array([n_a * square / 2, n_b * square / 2, 0.0])
    rng = np.random.default_rng(seed)
    Rs, Ts = [], []
    for i in range(n_views):
        tilt = np.radians(rng.uniform(15.0, 40.0))
        azimuth = 2 * np.pi * i / n_views + rng.uniform(-0.3, 0.3)
        direction = np.array([np.sin(tilt) * np.cos(azimuth), np.sin(tilt) * np.sin(azimuth), -np.cos(tilt)])
        # Aim off the board's centre, towards a different corner each time, so the corners reach the image's.
        quadrant = np.array([np.cos(azimuth + np.pi / 4), np.sin(azimuth + np.pi / 4), 0.0])
        target = centre + reach * quadrant * [n_a * square / 2, n_b * square / 2, 0.0]
        R, T = look_at(target + distance * direction, target, up=(0.0, -1.0, 0.0), roll=rng.uniform(-0.3, 0.3))
        Rs.append(R)
        Ts.append(T)
    return BoardViews(board, X, W, k, np.array(Rs), np.array(Ts))


def render_board_views(views, output_shape=IMAGE_SHAPE, blur=0.7, noise=0.01, seed=0):
    """Photograph each view of :func:`board_views` through its distorting lens.

    Parameters
    ----------
    views : BoardViews
    output_shape : (int, int)
    blur, noise : float
        As for :func:`camtheory.images.degrade`.
    seed : int
        The noise.

    Returns
    -------
    list of ndarray, shape output_shape
    """
    if not isinstance(views, BoardViews):
        raise ValueError(f"views must be a BoardViews (see board_views), got {type(views).__name__}")
    lens = partial(undistort_pixels, W=views.W, coefficients=views.coefficients, return_mask=True)
    rng = np.random.default_rng(seed)
    images = []
    for R, T in zip(views.R, views.T):
        P = views.W @ np.column_stack([R, T])
        image = render_faces(P, [views.board], output_shape, undistort=lens)
        images.append(degrade(image, blur, noise, rng))
    return images


def detect_board(image, predicted, max_distance=None):
    """The board's corners in one image, labelled by a prediction of where they are.

    Parameters
    ----------
    image : array_like, shape (rows, cols)
    predicted : array_like, shape (K, 2)
        Approximate pixels of the K corners (from a rough pose and lens).
    max_distance : float, optional
        Matching radius, pixels; default 0.35 times the smallest distance
        between two predicted corners.

    Returns
    -------
    index : ndarray of int, shape (M,)
        The corners found.
    p : ndarray, shape (M, 2)
        Their detected pixels.
    """
    predicted = as_points(predicted, "predicted", dim=2)
    if max_distance is None:
        d = np.linalg.norm(predicted[:, None] - predicted[None], axis=2)
        d[np.diag_indices_from(d)] = np.inf
        max_distance = 0.35 * float(d.min())
    detected = detect_corners(image)
    index, p = match_pixels(detected, predicted, max_distance)
    return index, p


class LensExperiment(NamedTuple):
    """Result of :func:`lens_experiment`: chapter 10's calibration of a distorting lens from rendered views.

    Attributes
    ----------
    views : BoardViews
        The truth: the board, the camera, its lens and the poses.
    images : list of ndarray
        The rendered views, blurred and noisy.
    X, p : list of ndarray
        Per view, the board corners found and their detected pixels.
    calibration : LensCalibration
        :func:`calibrate_lens` on them.
    """

    views: BoardViews
    images: list
    X: list
    p: list
    calibration: LensCalibration


def lens_experiment(n_views=10, seed=0):
    """Render `n_views` views of the board through the chapter's lens, detect the corners and calibrate.

    Returns
    -------
    LensExperiment
    """
    views = board_views(n_views, seed=seed)
    images = render_board_views(views, seed=seed)
    X, p = [], []
    for i, image in enumerate(images):
        index, found = detect_board(image, views.pixels(i))
        X.append(views.X[index])
        p.append(found)
    return LensExperiment(views, images, X, p, calibrate_lens(X, p))

