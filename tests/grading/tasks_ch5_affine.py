"""Hidden tests of exercise 5: affine and non-perspective cameras, and a sympy Jacobian."""

import numpy as np

from camtheory import affine, approximations
from camtheory.grading.cases import intrinsic, points_in_front, random_intrinsics, random_pose, random_rotation
from camtheory.grading.spec import Case, Group, Task, close, symbolic

EXERCISE = "ch5_affine"
PACKAGES = ("numpy", "sympy")
TITLE = "Affine and non-perspective cameras"


def affine_matrix_cases(rng):
    for _ in range(3):
        R, T = random_pose(rng)
        yield Case(args=(intrinsic(*random_intrinsics(rng)), R, T, points_in_front(rng, R, T, 30).mean(axis=0)))
    R, T = random_pose(rng)
    yield Case(args=(intrinsic(*random_intrinsics(rng)), R, T, R.T @ (np.array([0, 0, -100.0]) - T)),
               note="the centroid is behind the camera")


def relative_cases(rng):
    for n in (1, 6, 30):
        yield Case(args=(rng.uniform(-100, 100, (n, 3)), rng.uniform(0, 1000, (n, 2))))
    yield Case(args=(rng.uniform(-100, 100, (5, 3)), rng.uniform(0, 1000, (4, 2))), note="5 points, 4 images")


def _correspondences(rng, n, noise):
    M = rng.normal(size=(2, 3)) * 2.0
    v = rng.uniform(0, 500, 2)
    X = rng.uniform(-100, 100, (n, 3))
    return X, X @ M.T + v + noise * rng.normal(size=(n, 2))


def fit_cases(rng):
    yield Case(args=_correspondences(rng, 4, 0.0), note="4 points, exact images")
    yield Case(args=_correspondences(rng, 30, 0.5), note="30 points, noisy images")
    yield Case(args=_correspondences(rng, 200, 2.0), note="200 points, noisy images")
    X, p = _correspondences(rng, 3, 0.0)
    yield Case(args=(X, p), note="only 3 points")
    X, p = _correspondences(rng, 10, 0.1)
    X[:, 2] = 7.0  # all on the plane z = 7
    yield Case(args=(X, p), note="coplanar points")
    X, p = _correspondences(rng, 10, 0.1)
    yield Case(args=(X, p[:9]), note="10 points, 9 images")


def _fit(X, p):
    cam = affine.AffineCamera.fit(X, p)
    return cam.M, cam.v


def from_projection_cases(rng):
    for _ in range(3):
        R, T = random_pose(rng)
        yield Case(args=(approximations.weak_perspective_matrix(intrinsic(*random_intrinsics(rng)), R, T,
                                                                float(T[2])),))
    yield Case(args=(np.array([[2.0, 0, 1, 320], [0, 2, 0, 240], [0, 0, 0, -4]]),), note="negative p34")
    yield Case(args=(np.array([[2.0, 0, 0, 320], [0, 2, 0, 240], [0, 1, 0, 4]]),), note="last row not (0, 0, 0, p34)")
    yield Case(args=(np.array([[2.0, 0, 0, 320], [0, 2, 0, 240], [0, 0, 0, 0]]),), note="p34 = 0")


def _from_projection(P):
    cam = affine.AffineCamera.from_P(P)
    return cam.M, cam.v


def weak_M_cases(rng):
    for _ in range(3):
        f, sx, sy, _c0, _r0 = random_intrinsics(rng)
        yield Case(args=(f, sx, sy, float(rng.uniform(1000, 9000)), random_rotation(rng)))
    yield Case(args=(10.0, 100.0, 100.0, 0.0, random_rotation(rng)), note="zbar = 0")


def _weak_M(f, sx, sy, zbar, R):
    P = approximations.weak_perspective_matrix(intrinsic(f, sx, sy, 0.0, 0.0), R, np.zeros(3), zbar)
    return P[:2, :3] / zbar


def jacobian_cases(rng):
    for _ in range(4):
        f, sx, sy, c0, r0 = random_intrinsics(rng)
        R, T = random_pose(rng)
        X = points_in_front(rng, R, T, 1)[0]
        values = {"f": f, "sx": sx, "sy": sy, "c0": c0, "r0": r0, "tx": T[0], "ty": T[1], "tz": T[2],
                  "x": X[0], "y": X[1], "z": X[2]}
        values.update({f"r{i + 1}{j + 1}": R[i, j] for i in range(3) for j in range(3)})
        yield Case(evaluate={k: float(v) for k, v in values.items()},
                   ref_args=(intrinsic(f, sx, sy, c0, r0), R, T, X))


def _jacobian(W, R, T, X):
    # Para-perspective about X is the first-order expansion at X: its 2x3 block is the Jacobian there.
    return approximations.paraperspective_matrix(W, R, T, X)[:2, :3]


TASKS = [
    Task("affine_matrix", affine.affine_matrix,
         [Group("all checks", 2, affine_matrix_cases)]),
    Task("relative_coordinates", affine.AffineCamera.relative,
         [Group("all checks", 1, relative_cases)]),
    Task("fit_affine_camera", _fit,
         [Group("all checks", 3, fit_cases)], compare=close(rtol=1e-7, atol=1e-7)),
    Task("affine_from_projection", _from_projection,
         [Group("all checks", 1, from_projection_cases)]),
    Task("weak_perspective_M", _weak_M,
         [Group("all checks", 1, weak_M_cases)]),
    Task("perspective_jacobian", _jacobian,
         [Group("all checks", 3, jacobian_cases)], compare=symbolic(rtol=1e-8, atol=1e-10), symbolic=True),
]
