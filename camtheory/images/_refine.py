"""What pose estimation and calibration share: the reprojection of points through a distorting lens, its
derivatives, and the Levenberg-Marquardt loop that minimises the squared reprojection error.

A pose is changed by a small rotation on the left, ``R <- exp([delta]x) R``
(:func:`camtheory.poses.so3_exp`), and ``T <- T + dT``: near ``delta = 0``,
``d(R X) / d delta = -[R X]x``. The minimum found is that of the same cost
over the same set of poses as with any other parametrisation (OpenCV's
rotation vector, for one); only the path to it differs.
"""

from typing import NamedTuple

import numpy as np

from camtheory.distortion import coefficient_jacobian, distort, distortion_jacobian, to_pixels
from camtheory.poses import skew_matrix, so3_exp

#: Levenberg-Marquardt stops when no parameter moves by more than this fraction of its size (plus this).
STEP_RTOL = 1e-12

#: ... or after this many accepted or rejected steps.
MAX_STEPS = 200

#: ... or when this many steps in a row failed to lower the cost (each one ten times more damped).
_REJECTIONS = 10


class Reprojection(NamedTuple):
    """Pixels of points through a camera with a distorting lens, and their derivatives.

    Attributes
    ----------
    p : ndarray, shape (N, 2)
        ``W (D(xn), 1)``, ``xn = (xc / zc, yc / zc)``, ``Xc = R X + T``.
    pose : ndarray, shape (N, 2, 6)
        ``d p / d (delta, T)`` for ``R <- exp([delta]x) R``.
    intrinsics : ndarray, shape (N, 2, 4)
        ``d p / d (f sx, f sy, c0, r0)``.
    distortion : ndarray, shape (N, 2, 5)
        ``d p / d (k1, k2, p1, p2, k3)``.
    """

    p: np.ndarray
    pose: np.ndarray
    intrinsics: np.ndarray
    distortion: np.ndarray


def reproject(X, W, R, T, k):
    """The :class:`Reprojection` of checked points X (N, 3) in front of the camera."""
    RX = X @ R.T
    Xc = RX + T
    z = Xc[:, 2]
    xn = Xc[:, :2] / z[:, None]
    xd = distort(xn, k)
    A = W[:2, :2]  # d p / d xd
    dxn = np.zeros((len(X), 2, 3))  # d xn / d Xc
    dxn[:, 0, 0] = dxn[:, 1, 1] = 1.0 / z
    dxn[:, :, 2] = -xn / z[:, None]
    dXc = A @ distortion_jacobian(xn, k) @ dxn  # d p / d Xc, (N, 2, 3)
    pose = np.concatenate([dXc @ -skew_matrix(RX), dXc], axis=2)
    intrinsics = np.zeros((len(X), 2, 4))
    intrinsics[:, 0, 0], intrinsics[:, 1, 1] = xd[:, 0], xd[:, 1]
    intrinsics[:, 0, 2] = intrinsics[:, 1, 3] = 1.0
    return Reprojection(to_pixels(xd, W), pose, intrinsics, A @ coefficient_jacobian(xn))


def moved(R, T, step):
    """The pose after a step ``(delta, dT)``: ``(exp([delta]x) R, T + dT)``."""
    return so3_exp(step[:3]) @ R, T + step[3:]


def levenberg_marquardt(evaluate, update, state, scale):
    """Minimise ``|r|^2`` over the parameters of `state`.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(state) -> (r, J)``: residuals (M,) and their Jacobian (M, K).
    update : callable
        ``update(state, step) -> state``, the state moved by a step (K,).
    state : object
        The starting point.
    scale : ndarray, shape (K,)
        The size of each parameter, for the stopping rule.

    Returns
    -------
    state, cost, steps
        The minimiser, ``|r|^2`` there, and the number of steps tried.
    """
    r, J = evaluate(state)
    cost = float(r @ r)
    A, g = J.T @ J, J.T @ r
    lam = 1e-3 * float(np.diag(A).max())
    rejected = 0
    for steps in range(1, MAX_STEPS + 1):
        damped = A + lam * np.diag(np.maximum(np.diag(A), 1e-300))
        step = -np.linalg.solve(damped, g)
        candidate = update(state, step)
        r_new, J_new = evaluate(candidate)
        cost_new = float(r_new @ r_new)
        small = bool(np.all(np.abs(step) <= STEP_RTOL * (np.abs(scale) + 1.0)))
        if cost_new <= cost:
            state, r, J, cost = candidate, r_new, J_new, cost_new
            A, g = J.T @ J, J.T @ r
            lam, rejected = max(lam / 10.0, 1e-300), 0
            if small:
                break
        else:
            # Near the minimum a step below rounding may fail to lower the cost: after ten in a row, stop.
            lam, rejected = lam * 10.0, rejected + 1
            if rejected >= _REJECTIONS:
                break
    return state, cost, steps
