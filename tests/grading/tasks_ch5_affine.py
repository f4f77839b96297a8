"""Hidden tests of exercise 5: affine and non-perspective cameras, and a sympy Jacobian."""

import numpy as np

from camtheory import affine, approximations
from .cases import (
    QUARTER_X,
    QUARTER_XZ,
    QUARTER_Z,
    intrinsic,
    points_in_front,
    random_intrinsics,
    random_pose,
    random_rotation,
    simple_intrinsic,
)
from camtheory.grading.spec import Case, Group, Misconception, Section, Task, close, symbolic

EXERCISE = "ch5_affine"
PACKAGES = ("numpy", "sympy")
TITLE = "Affine and non-perspective cameras"

AFFINE = Section("05_affine", "sec-affine-camera", "The affine camera: weak perspective about the centroid")
TAYLOR = Section("05_affine", "sec-affine-taylor", "The first-order Taylor expansion is para-perspective")
NONPERSP = Section("05_affine", "sec-nonperspective", "The general non-perspective camera")
FIT = Section("05_affine", "sec-affine-fit", "Fitting an affine camera to correspondences")
FRAMES = Section("02_frames", "sec-frames-rotation", "From the object frame to the camera frame")
DIGITISE = Section("02_frames", "sec-frames-pixels", "From the image plane to pixels")

#: The numeric tasks of this sympy exercise are written with numpy alone.
NO_SYMPY = ("sympy",)

#: A pixel grid of the ladder: f sx = 2, f sy = 3, principal point (5, 7).
W_SIMPLE = simple_intrinsic(1.0, 2.0, 3.0, 5.0, 7.0)
T_SIMPLE = np.array([1.0, 2.0, 4.0])
W_EXAMPLE = np.array([[1000.0, 0, 320], [0, 1000, 240], [0, 0, 1]])


def _W(rng):
    return intrinsic(*random_intrinsics(rng))


# ---------------------------------------------------------------------------------------------
# Task 1: the affine camera matrix (eq. 17)
# ---------------------------------------------------------------------------------------------


def affine_matrix_cases(rng):
    for _ in range(3):
        R, T = random_pose(rng)
        yield Case(args=(_W(rng), R, T, points_in_front(rng, R, T, 30).mean(axis=0)), note="off-axis centroid")


def affine_matrix_simple():
    yield Case(args=(simple_intrinsic(), np.eye(3), T_SIMPLE, np.array([1.0, 1.0, 0.0])),
               note="f = 1, R = I, the centroid beside the object origin")
    yield Case(args=(simple_intrinsic(), np.eye(3), T_SIMPLE, np.array([0.0, 0.0, 1.0])),
               note="f = 1, R = I, the centroid behind the object origin")
    yield Case(args=(W_SIMPLE, QUARTER_Z, T_SIMPLE, np.array([1.0, 2.0, 0.0])), note="a quarter turn about z")
    yield Case(args=(W_SIMPLE, QUARTER_XZ, T_SIMPLE, np.array([1.0, 1.0, 1.0])), note="quarter turns about z and x")


def affine_matrix_bad_cases(rng):
    R, T = random_pose(rng)
    yield Case(args=(_W(rng), R, T, R.T @ (np.array([0, 0, -100.0]) - T)), note="the centroid is behind the camera")


def affine_matrix_bad_simple():
    yield Case(args=(simple_intrinsic(), np.eye(3), T_SIMPLE, np.array([0.0, 0.0, -5.0])),
               note="R = I, the centroid at depth -1")


def affine_matrix_examples():
    yield Case(args=(W_EXAMPLE, np.eye(3), np.array([0.0, 0.0, 1000.0]), np.array([10.0, 0.0, 0.0])),
               note="the centroid beside the object origin: R Xbar + T, not T")
    yield Case(args=(W_EXAMPLE, QUARTER_X, np.array([0.0, 0.0, 1000.0]), np.array([0.0, 20.0, 0.0])),
               note="a quarter turn about x: the centroid's depth is r3 Xbar + tz")
    yield Case(args=(W_EXAMPLE, np.eye(3), np.array([0.0, 0.0, 1000.0]), np.array([0.0, 0.0, -2000.0])),
               note="the centroid behind the camera raises ValueError")


def affine_for_X(f):
    def affine_matrix(W, R, T, Xbar):
        P = np.array(f(W, R, T, Xbar), dtype=float)
        W, R, Xbar = (np.asarray(a, dtype=float) for a in (W, R, Xbar))
        P[0, 3] -= W[0, 0] * (R[0] @ Xbar)
        P[1, 3] -= W[1, 1] * (R[1] @ Xbar)
        return P
    return affine_matrix


def affine_depth_is_tz(f):
    def affine_matrix(W, R, T, Xbar):
        P = np.array(f(W, R, T, Xbar), dtype=float)
        W, T = np.asarray(W, dtype=float), np.asarray(T, dtype=float)
        zc, tz = P[2, 3], T[2]
        P[0, 3] += W[0, 2] * (tz - zc)
        P[1, 3] += W[1, 2] * (tz - zc)
        P[2, 3] = tz
        return P
    return affine_matrix


def affine_R_transposed(f):
    def affine_matrix(W, R, T, Xbar):
        P = np.array(f(W, R, T, Xbar), dtype=float)
        W, R = np.asarray(W, dtype=float), np.asarray(R, dtype=float)
        P[0, :3] = W[0, 0] * R[:, 0]
        P[1, :3] = W[1, 1] * R[:, 1]
        return P
    return affine_matrix


def affine_no_depth_check(f):
    def affine_matrix(W, R, T, Xbar):
        W, R, T, Xbar = (np.asarray(a, dtype=float) for a in (W, R, T, Xbar))
        xc, yc, zc = R @ Xbar + T
        P = np.zeros((3, 4))
        P[0, :3], P[1, :3] = W[0, 0] * R[0], W[1, 1] * R[1]
        P[0, 3], P[1, 3], P[2, 3] = W[0, 0] * xc + W[0, 2] * zc, W[1, 1] * yc + W[1, 2] * zc, zc
        return P
    return affine_matrix


# ---------------------------------------------------------------------------------------------
# Task 2: relative coordinates
# ---------------------------------------------------------------------------------------------


def relative_cases(rng):
    for n in (1, 6, 30):
        yield Case(args=(rng.uniform(-100, 100, (n, 3)), rng.uniform(0, 1000, (n, 2))))


def relative_simple():
    yield Case(args=(np.array([[0.0, 0, 0], [2, 0, 0]]), np.array([[10.0, 10], [30, 10]])), note="two points")
    yield Case(args=(np.array([[1.0, 2, 3], [3, 2, 1], [2, 5, 2]]), np.array([[4.0, 0], [0, 4], [2, 2]])),
               note="three points")


def relative_bad_cases(rng):
    yield Case(args=(rng.uniform(-100, 100, (5, 3)), rng.uniform(0, 1000, (4, 2))), note="5 points, 4 images")
    yield Case(args=(np.zeros((0, 3)), np.zeros((0, 2))), note="no points")


def relative_bad_simple():
    yield Case(args=(np.array([[0.0, 0, 0], [2, 0, 0]]), np.array([[10.0, 10]])), note="2 points, 1 image")


def relative_examples():
    yield Case(args=(np.array([[0.0, 0, 0], [2, 0, 0]]), np.array([[10.0, 10], [30, 10]])),
               note="each coordinate has its own mean")
    yield Case(args=(np.array([[0.0, 0, 0], [2, 0, 0]]), np.array([[10.0, 10]])), note="2 points, 1 image raises")


def relative_mean_of_all(f):
    def relative_coordinates(X, p):
        f(X, p)
        X, p = np.asarray(X, dtype=float).reshape(-1, 3), np.asarray(p, dtype=float).reshape(-1, 2)
        return X - X.mean(), p - p.mean()
    return relative_coordinates


def relative_first_point(f):
    def relative_coordinates(X, p):
        f(X, p)
        X, p = np.asarray(X, dtype=float).reshape(-1, 3), np.asarray(p, dtype=float).reshape(-1, 2)
        return X - X[0], p - p[0]
    return relative_coordinates


def relative_p_not_centred(f):
    def relative_coordinates(X, p):
        Xr, pr = f(X, p)
        return Xr, np.asarray(p, dtype=float).reshape(-1, 2)
    return relative_coordinates


def relative_no_check(f):
    def relative_coordinates(X, p):
        X, p = np.asarray(X, dtype=float).reshape(-1, 3), np.asarray(p, dtype=float).reshape(-1, 2)
        if len(X) == len(p) and len(X) > 0:
            return f(X, p)
        Xbar = X.mean(axis=0) if len(X) else np.zeros(3)
        pbar = p.mean(axis=0) if len(p) else np.zeros(2)
        return X - Xbar, p - pbar
    return relative_coordinates


# ---------------------------------------------------------------------------------------------
# Task 3: fitting an affine camera
# ---------------------------------------------------------------------------------------------


def _correspondences(rng, n, noise):
    M = rng.normal(size=(2, 3)) * 2.0
    v = rng.uniform(0, 500, 2)
    X = rng.uniform(-100, 100, (n, 3))
    return X, X @ M.T + v + noise * rng.normal(size=(n, 2))


TETRAHEDRON = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])


def fit_cases(rng):
    yield Case(args=_correspondences(rng, 4, 0.0), note="4 points, exact images")
    yield Case(args=_correspondences(rng, 30, 0.5), note="30 points, noisy images")
    yield Case(args=_correspondences(rng, 200, 2.0), note="200 points, noisy images")


def fit_simple():
    X = TETRAHEDRON
    yield Case(args=(X, np.column_stack([2 * X[:, 0], 3 * X[:, 1] - X[:, 2]])),
               note="a tetrahedron, (c, r) = (2x, 3y - z)")
    yield Case(args=(X, np.column_stack([2 * X[:, 0] + 100, 3 * X[:, 1] - X[:, 2] + 50])),
               note="a tetrahedron, (c, r) = (2x + 100, 3y - z + 50)")
    cube = np.array([[x, y, z] for x in (0.0, 1.0) for y in (0.0, 1.0) for z in (0.0, 1.0)])
    yield Case(args=(cube, np.column_stack([cube[:, 0] + cube[:, 2] + 5, cube[:, 1] + 7])),
               note="the corners of a unit cube, (c, r) = (x + z + 5, y + 7)")


def fit_coplanar_cases(rng):
    X, p = _correspondences(rng, 10, 0.1)
    X[:, 2] = 7.0  # all on the plane z = 7
    yield Case(args=(X, p), note="coplanar points")


def fit_coplanar_simple():
    X = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])
    yield Case(args=(X, X[:, :2] + 1.0), note="four points on the plane z = 0")


def fit_count_cases(rng):
    X, p = _correspondences(rng, 3, 0.0)
    yield Case(args=(X, p), note="only 3 points")
    X, p = _correspondences(rng, 10, 0.1)
    yield Case(args=(X, p[:9]), note="10 points, 9 images")


def fit_count_simple():
    yield Case(args=(TETRAHEDRON[:3], TETRAHEDRON[:3, :2]), note="3 points")


def fit_examples():
    X = TETRAHEDRON
    yield Case(args=(X, np.column_stack([2 * X[:, 0] + 100, 3 * X[:, 1] - X[:, 2] + 50])),
               note="exact images with a translation v = (100, 50)")
    yield Case(args=(np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]), np.zeros((4, 2))),
               note="coplanar points raise ValueError")


def _fit(X, p):
    cam = affine.AffineCamera.fit(X, p)
    return cam.M, cam.v


def fit_no_constant(f):
    def fit_affine_camera(X, p):
        f(X, p)
        X, p = np.asarray(X, dtype=float).reshape(-1, 3), np.asarray(p, dtype=float).reshape(-1, 2)
        Mt, *_ = np.linalg.lstsq(X, p, rcond=None)
        M = Mt.T
        return M, p.mean(axis=0) - M @ X.mean(axis=0)
    return fit_affine_camera


def fit_M_transposed(f):
    def fit_affine_camera(X, p):
        M, v = f(X, p)
        return np.transpose(M), v
    return fit_affine_camera


def fit_no_coplanar_check(f):
    def fit_affine_camera(X, p):
        X, p = np.asarray(X, dtype=float).reshape(-1, 3), np.asarray(p, dtype=float).reshape(-1, 2)
        if len(X) != len(p) or len(X) < 4:
            raise ValueError("need at least 4 correspondences, as many points as images")
        Xbar, pbar = X.mean(axis=0), p.mean(axis=0)
        Mt, *_ = np.linalg.lstsq(X - Xbar, p - pbar, rcond=None)
        M = Mt.T
        return M, pbar - M @ Xbar
    return fit_affine_camera


# ---------------------------------------------------------------------------------------------
# Task 4: from a non-perspective matrix to (M, v)
# ---------------------------------------------------------------------------------------------


def _weak_P(rng):
    R, T = random_pose(rng)
    return approximations.weak_perspective_matrix(_W(rng), R, T, float(T[2]))


def from_projection_cases(rng):
    for _ in range(3):
        yield Case(args=(_weak_P(rng),))


def from_projection_simple():
    yield Case(args=(np.array([[1.0, 0, 0, 5], [0, 1, 0, 7], [0, 0, 0, 1]]),), note="p34 = 1")
    yield Case(args=(np.array([[2.0, 0, 0, 10], [0, 2, 4, 14], [0, 0, 0, 2]]),), note="p34 = 2")


def from_projection_negative_cases(rng):
    yield Case(args=(np.array([[2.0, 0, 1, 320], [0, 2, 0, 240], [0, 0, 0, -4]]),), note="negative p34")
    yield Case(args=(-_weak_P(rng),), note="a weak-perspective matrix times -1")


def from_projection_negative_simple():
    yield Case(args=(np.array([[2.0, 0, 0, 10], [0, 2, 4, 14], [0, 0, 0, -2]]),), note="p34 = -2")


def from_projection_bad_cases(rng):
    yield Case(args=(np.array([[2.0, 0, 0, 320], [0, 2, 0, 240], [0, 1, 0, 4]]),), note="last row not (0, 0, 0, p34)")
    yield Case(args=(np.array([[2.0, 0, 0, 320], [0, 2, 0, 240], [0, 0, 0, 0]]),), note="p34 = 0")


def from_projection_bad_simple():
    yield Case(args=(np.array([[1.0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 1]]),), note="a perspective P")


def from_projection_examples():
    yield Case(args=(np.array([[1000.0, 0, 0, 330000], [0, 1000, 0, 240000], [0, 0, 0, 1000]]),),
               note="every entry is divided by p34 = 1000")
    yield Case(args=(np.array([[2.0, 0, 0, 10], [0, 2, 4, 14], [0, 0, 0, -2]]),), note="p34 = -2")
    yield Case(args=(np.array([[1.0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 1]]),), note="a perspective P raises")


def _from_projection(P):
    cam = affine.AffineCamera.from_P(P)
    return cam.M, cam.v


def from_P_no_division(f):
    def affine_from_projection(P):
        f(P)
        P = np.asarray(P, dtype=float)
        return P[:2, :3].copy(), P[:2, 3].copy()
    return affine_from_projection


def from_P_sign_ignored(f):
    def affine_from_projection(P):
        M, v = f(P)
        if np.asarray(P, dtype=float)[2, 3] < 0:
            return -np.asarray(M), -np.asarray(v)
        return M, v
    return affine_from_projection


def from_P_no_check(f):
    def affine_from_projection(P):
        P = np.asarray(P, dtype=float)
        with np.errstate(all="ignore"):
            return P[:2, :3] / P[2, 3], P[:2, 3] / P[2, 3]
    return affine_from_projection


# ---------------------------------------------------------------------------------------------
# Task 5: M of weak perspective
# ---------------------------------------------------------------------------------------------


def weak_M_cases(rng):
    for _ in range(3):
        f, sx, sy, _c0, _r0 = random_intrinsics(rng)
        yield Case(args=(f, sx, sy, float(rng.uniform(1000, 9000)), random_rotation(rng)))


def weak_M_simple():
    yield Case(args=(1.0, 1.0, 1.0, 2.0, np.eye(3)), note="f = 1, unit pixels, R = I, zbar = 2")
    yield Case(args=(1.0, 2.0, 3.0, 1.0, np.eye(3)), note="sx = 2, sy = 3, R = I, zbar = 1")
    yield Case(args=(1.0, 2.0, 3.0, 1.0, QUARTER_XZ), note="quarter turns about z and x, zbar = 1")


def weak_M_bad_cases(rng):
    yield Case(args=(10.0, 100.0, 100.0, 0.0, random_rotation(rng)), note="zbar = 0")
    yield Case(args=(10.0, 100.0, 120.0, -500.0, random_rotation(rng)), note="zbar < 0")


def weak_M_bad_simple():
    yield Case(args=(1.0, 1.0, 1.0, -1.0, np.eye(3)), note="zbar = -1")


def weak_M_examples():
    yield Case(args=(10.0, 100.0, 100.0, 1000.0, np.eye(3)))
    yield Case(args=(10.0, 100.0, 200.0, 1000.0, QUARTER_Z), note="sx != sy and a quarter turn about z")
    yield Case(args=(10.0, 100.0, 100.0, 0.0, np.eye(3)), note="zbar = 0 raises ValueError")


def _weak_M(f, sx, sy, zbar, R):
    P = approximations.weak_perspective_matrix(intrinsic(f, sx, sy, 0.0, 0.0), R, np.zeros(3), zbar)
    return P[:2, :3] / zbar


def weak_M_no_depth(g):
    def weak_perspective_M(f, sx, sy, zbar, R):
        return np.asarray(g(f, sx, sy, zbar, R)) * zbar
    return weak_perspective_M


def weak_M_sx_sy_swapped(g):
    def weak_perspective_M(f, sx, sy, zbar, R):
        return g(f, sy, sx, zbar, R)
    return weak_perspective_M


def weak_M_R_columns(g):
    def weak_perspective_M(f, sx, sy, zbar, R):
        return g(f, sx, sy, zbar, np.transpose(R))
    return weak_perspective_M


def weak_M_no_check(g):
    def weak_perspective_M(f, sx, sy, zbar, R):
        if zbar > 0:
            return g(f, sx, sy, zbar, R)
        R = np.asarray(R, dtype=float)
        with np.errstate(all="ignore"):
            return (f / np.float64(zbar)) * np.diag([sx, sy]) @ R[:2]
    return weak_perspective_M


# ---------------------------------------------------------------------------------------------
# Task 6: the Jacobian of the perspective map (sympy)
# ---------------------------------------------------------------------------------------------


def _values(f, sx, sy, c0, r0, R, T, X):
    values = {"f": f, "sx": sx, "sy": sy, "c0": c0, "r0": r0, "tx": T[0], "ty": T[1], "tz": T[2],
              "x": X[0], "y": X[1], "z": X[2]}
    values.update({f"r{i + 1}{j + 1}": R[i, j] for i in range(3) for j in range(3)})
    return {k: float(v) for k, v in values.items()}


def _jacobian_case(f, sx, sy, c0, r0, R, T, X, note=""):
    R, T, X = (np.asarray(a, dtype=float) for a in (R, T, X))
    return Case(evaluate=_values(f, sx, sy, c0, r0, R, T, X), ref_args=(intrinsic(f, sx, sy, c0, r0), R, T, X),
                note=note)


def jacobian_axis_cases(rng):
    for _ in range(2):
        R, T = random_pose(rng)
        X = R.T @ (np.array([0.0, 0.0, float(rng.uniform(1000, 6000))]) - T)  # camera coordinates (0, 0, d)
        yield _jacobian_case(*random_intrinsics(rng), R, T, X, note="a point on the optical axis")


def jacobian_axis_simple():
    yield _jacobian_case(1, 1, 1, 0, 0, np.eye(3), [0, 0, 1], [0, 0, 0], note="f = 1, R = I, X on the axis")
    yield _jacobian_case(1, 2, 3, 5, 7, np.eye(3), [1, 2, 4], [-1, -2, 0], note="R = I, X on the axis")
    yield _jacobian_case(1, 2, 3, 5, 7, QUARTER_XZ, [0, 0, 4], [0, 0, 0], note="quarter turns, X on the axis")


def jacobian_off_cases(rng):
    for _ in range(4):
        intrinsics = random_intrinsics(rng)
        R, T = random_pose(rng)
        yield _jacobian_case(*intrinsics, R, T, points_in_front(rng, R, T, 1)[0], note="a point off the axis")


def jacobian_off_simple():
    yield _jacobian_case(1, 1, 1, 0, 0, np.eye(3), [0, 0, 1], [1, 2, 0], note="f = 1, R = I, X off the axis")
    yield _jacobian_case(1, 2, 3, 5, 7, QUARTER_X, [0, 0, 4], [1, 1, 0], note="a quarter turn about x")


def jacobian_examples():
    yield _jacobian_case(10, 100, 100, 320, 240, np.eye(3), [0, 0, 1000], [0, 0, 0],
                         note="a point on the optical axis")
    yield _jacobian_case(10, 100, 100, 320, 240, np.eye(3), [0, 0, 1000], [200, -100, 0],
                         note="a point off the axis: the quotient rule's second term")


def _jacobian(W, R, T, X):
    # Para-perspective about X is the first-order expansion at X: its 2x3 block is the Jacobian there.
    return approximations.paraperspective_matrix(W, R, T, X)[:2, :3]


def jacobian_no_quotient_term(f):
    def perspective_jacobian(W, R, T, X):
        W, R, T, X = (np.asarray(a, dtype=float) for a in (W, R, T, X))
        d = R[2] @ X + T[2]
        return np.diag([W[0, 0], W[1, 1]]) @ R[:2] / d
    return perspective_jacobian


def jacobian_R_transposed(f):
    def perspective_jacobian(W, R, T, X):
        return f(W, np.transpose(R), T, X)
    return perspective_jacobian


def jacobian_sx_sy_swapped(f):
    def perspective_jacobian(W, R, T, X):
        W = np.array(W, dtype=float)
        W[0, 0], W[1, 1] = W[1, 1], W[0, 0]
        return f(W, R, T, X)
    return perspective_jacobian


_JACOBIAN_SYMBOLS = '''
    f, sx, sy, c0, r0 = sp.symbols("f sx sy c0 r0")
    r = sp.Matrix(3, 3, sp.symbols("r11 r12 r13 r21 r22 r23 r31 r32 r33"))
    tx, ty, tz = sp.symbols("tx ty tz")
    x, y, z = sp.symbols("x y z")
    X = sp.Matrix([x, y, z])
'''

PLANT_NO_QUOTIENT = '''
def perspective_jacobian():
''' + _JACOBIAN_SYMBOLS + '''
    depth = (r[2, :] * X)[0] + tz
    # the depth treated as a constant: only the numerators are differentiated
    return sp.Matrix([[sx * f * r[0, j] / depth for j in range(3)],
                      [sy * f * r[1, j] / depth for j in range(3)]])
'''

PLANT_R_TRANSPOSED = '''
def perspective_jacobian():
''' + _JACOBIAN_SYMBOLS + '''
    r = r.T  # r_ij read as column i, row j
    depth = (r[2, :] * X)[0] + tz
    c = sx * f * ((r[0, :] * X)[0] + tx) / depth + c0
    rr = sy * f * ((r[1, :] * X)[0] + ty) / depth + r0
    return sp.Matrix([c, rr]).jacobian(X)
'''

PLANT_SX_SY = '''
def perspective_jacobian():
''' + _JACOBIAN_SYMBOLS + '''
    depth = (r[2, :] * X)[0] + tz
    c = sy * f * ((r[0, :] * X)[0] + tx) / depth + c0
    rr = sx * f * ((r[1, :] * X)[0] + ty) / depth + r0
    return sp.Matrix([c, rr]).jacobian(X)
'''


TASKS = [
    Task("affine_matrix", affine.affine_matrix, [
        Group("random poses and centroids", 1.5, affine_matrix_cases, affine_matrix_simple),
        Group("centroid behind the camera raises ValueError", 0.5, affine_matrix_bad_cases, affine_matrix_bad_simple),
    ], examples=affine_matrix_examples, forbid=NO_SYMPY, misconceptions=[
        Misconception("eq. 17 written for X, not X - Xbar", "Your last column holds the translation T where the "
                      "centroid's camera coordinates R Xbar + T belong: that is weak perspective for X, while eq. 17 "
                      "multiplies the relative coordinates (X - Xbar, 1).", AFFINE, affine_for_X),
        Misconception("the centroid's depth taken as tz", "Your matrix uses tz, the depth of the object's origin, "
                      "where the centroid's depth zbar_c = r3 Xbar + tz belongs.", AFFINE, affine_depth_is_tz),
        Misconception("R transposed", "Your first block holds the columns of R where its rows r1 and r2 belong "
                      "(times f sx and f sy).", FRAMES, affine_R_transposed),
        Misconception("no check of the centroid's depth", "A centroid with zbar_c <= 0 lies behind the camera: "
                      "raise ValueError instead of returning a matrix.", AFFINE, affine_no_depth_check),
    ]),
    Task("relative_coordinates", affine.AffineCamera.relative, [
        Group("random point sets", 0.75, relative_cases, relative_simple),
        Group("mismatched or empty input raises ValueError", 0.25, relative_bad_cases, relative_bad_simple),
    ], examples=relative_examples, forbid=NO_SYMPY, misconceptions=[
        Misconception("mean of all the entries", "You subtract one number, the mean of all the entries, where each "
                      "coordinate needs its own mean: X.mean(axis=0) is the centroid.", NONPERSP,
                      relative_mean_of_all),
        Misconception("the first point as the reference", "You measure from the first point; relative coordinates "
                      "here are taken from the centroids, Xbar and pbar, which always correspond.", NONPERSP,
                      relative_first_point),
        Misconception("image points not centred", "Your image points are returned as they are: subtract their "
                      "centroid pbar too, so that p - pbar = M (X - Xbar).", NONPERSP, relative_p_not_centred),
        Misconception("no check of the point counts", "X and p must hold the same, nonzero, number of points: "
                      "raise ValueError otherwise.", NONPERSP, relative_no_check),
    ]),
    Task("fit_affine_camera", _fit, [
        Group("exact and noisy correspondences", 2, fit_cases, fit_simple),
        Group("coplanar points raise ValueError", 0.5, fit_coplanar_cases, fit_coplanar_simple),
        Group("fewer than 4 points or mismatched lengths raise ValueError", 0.5, fit_count_cases, fit_count_simple),
    ], compare=close(rtol=1e-7, atol=1e-7), examples=fit_examples, forbid=NO_SYMPY, misconceptions=[
        Misconception("no constant column (the points not centred)", "Your M was fitted to X and p as they are, "
                      "with no translation in the model: centre both on their centroids first (or add a column of "
                      "ones), then v = pbar - M Xbar.", FIT, fit_no_constant),
        Misconception("lstsq's solution not transposed", "Your M has shape (3, 2): lstsq solves X' M^T = p', so "
                      "its solution is M^T.", FIT, fit_M_transposed),
        Misconception("no check for coplanar points", "Coplanar points leave the part of M normal to their plane "
                      "undetermined: raise ValueError when the smallest singular value is tiny.", FIT,
                      fit_no_coplanar_check),
    ]),
    Task("affine_from_projection", _from_projection, [
        Group("matrices with p34 > 0", 0.5, from_projection_cases, from_projection_simple),
        Group("negative p34", 0.25, from_projection_negative_cases, from_projection_negative_simple),
        Group("a P that is not affine raises ValueError", 0.25, from_projection_bad_cases, from_projection_bad_simple),
    ], examples=from_projection_examples, forbid=NO_SYMPY, misconceptions=[
        Misconception("no division by p34", "Your M and v are the entries of P as they are: every point shares "
                      "lambda = p34, so both must be divided by it.", NONPERSP, from_P_no_division),
        Misconception("the sign of p34 ignored", "You divide by |p34|; divide by p34 itself, sign included: a "
                      "negative p34 flips M and v.", NONPERSP, from_P_sign_ignored),
        Misconception("no check of P's last row", "A P whose last row is not (0, 0, 0, p34) with p34 != 0 is not "
                      "a non-perspective camera: raise ValueError.", NONPERSP, from_P_no_check),
    ]),
    Task("weak_perspective_M", _weak_M, [
        Group("random cameras", 0.75, weak_M_cases, weak_M_simple),
        Group("zbar <= 0 raises ValueError", 0.25, weak_M_bad_cases, weak_M_bad_simple),
    ], examples=weak_M_examples, forbid=NO_SYMPY, misconceptions=[
        Misconception("no division by zbar", "Your M lacks the factor 1/zbar: M = (f / zbar) diag(sx, sy) "
                      "[r1; r2].", NONPERSP, weak_M_no_depth),
        Misconception("sx and sy swapped", "Your first row is scaled by sy and the second by sx: columns (c) go "
                      "with sx, rows (r) with sy.", DIGITISE, weak_M_sx_sy_swapped),
        Misconception("R's columns for its rows", "Your M is built from the first two columns of R; the rows r1 "
                      "and r2 of R belong there.", FRAMES, weak_M_R_columns),
        Misconception("no check of zbar", "A reference depth zbar <= 0 puts the object behind the camera: raise "
                      "ValueError.", NONPERSP, weak_M_no_check),
    ]),
    Task("perspective_jacobian", _jacobian, [
        Group("points on the optical axis", 1, jacobian_axis_cases, jacobian_axis_simple),
        Group("points off the optical axis", 2, jacobian_off_cases, jacobian_off_simple),
    ], compare=symbolic(rtol=1e-8, atol=1e-10), symbolic=True, examples=jacobian_examples, misconceptions=[
        Misconception("the depth treated as a constant", "Your Jacobian is the weak-perspective M, s f r_i / depth: "
                      "it lacks the quotient rule's second term, -p r3 / depth, which only vanishes on the optical "
                      "axis.", TAYLOR, jacobian_no_quotient_term, plant=PLANT_NO_QUOTIENT),
        Misconception("R transposed", "Your matrix uses r_ji where r_ij belongs: row i of R multiplies X in the "
                      "collinearity equations.", FRAMES, jacobian_R_transposed, plant=PLANT_R_TRANSPOSED),
        Misconception("sx and sy swapped", "Your c is scaled by sy and your r by sx: the column c goes with sx, "
                      "the row r with sy.", DIGITISE, jacobian_sx_sy_swapped, plant=PLANT_SX_SY),
    ]),
]
