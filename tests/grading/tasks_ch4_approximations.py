"""Hidden tests of exercise 4: weak perspective and the other linear approximations."""

import numpy as np

from camtheory import approximations, frames
from .cases import (
    QUARTER_X,
    QUARTER_XZ,
    QUARTER_Z,
    intrinsic,
    points_in_front,
    random_intrinsics,
    random_pose,
    simple_intrinsic,
)
from camtheory.grading.spec import Case, Group, Misconception, Section, Task, close

EXERCISE = "ch4_approximations"
TITLE = "Weak perspective, orthographic, scaled orthographic, para-perspective"

WEAK = Section("04_approximations", "sec-weak-perspective", "Weak perspective")
ORTHO = Section("04_approximations", "sec-orthographic", "Orthographic and scaled orthographic projection")
PARA = Section("04_approximations", "sec-paraperspective", "Para-perspective")
FRAMES = Section("02_frames", "sec-frames-rotation", "From the object frame to the camera frame")
DIGITISE = Section("02_frames", "sec-frames-pixels", "From the image plane to pixels")


def _W(rng):
    return intrinsic(*random_intrinsics(rng))


#: A pixel grid of the ladder: f sx = 2, f sy = 3, principal point (5, 7).
W_SIMPLE = simple_intrinsic(1.0, 2.0, 3.0, 5.0, 7.0)
T_SIMPLE = np.array([1.0, 2.0, 4.0])


# ---------------------------------------------------------------------------------------------
# Task 1: weak perspective
# ---------------------------------------------------------------------------------------------


def weak_cases(rng):
    for _ in range(3):
        R, T = random_pose(rng)
        yield Case(args=(_W(rng), R, T, float(T[2] + rng.uniform(-100, 100))))


def weak_simple():
    yield Case(args=(simple_intrinsic(), np.eye(3), np.array([0.0, 0.0, 1.0]), 1.0), note="f = 1, R = I")
    yield Case(args=(simple_intrinsic(), np.eye(3), T_SIMPLE, 4.0), note="R = I")
    yield Case(args=(W_SIMPLE, np.eye(3), T_SIMPLE, 4.0), note="R = I, principal point (5, 7)")
    yield Case(args=(W_SIMPLE, QUARTER_Z, T_SIMPLE, 5.0), note="a quarter turn about z")
    yield Case(args=(W_SIMPLE, QUARTER_XZ, T_SIMPLE, 5.0), note="quarter turns about z and x")


def weak_bad_cases(rng):
    R, T = random_pose(rng)
    yield Case(args=(_W(rng), R, T, 0.0), note="zbar = 0")
    yield Case(args=(_W(rng), R, T, -float(T[2])), note="zbar < 0")


def weak_bad_simple():
    yield Case(args=(simple_intrinsic(), np.eye(3), T_SIMPLE, 0.0), note="zbar = 0")
    yield Case(args=(simple_intrinsic(), np.eye(3), T_SIMPLE, -4.0), note="zbar = -4")


def weak_examples():
    W = np.array([[1000.0, 0, 320], [0, 1000, 240], [0, 0, 1]])
    yield Case(args=(W, np.eye(3), np.array([0.0, 0.0, 1000.0]), 1000.0))
    yield Case(args=(W, QUARTER_Z, np.array([10.0, 20.0, 1000.0]), 900.0), note="a quarter turn about z")
    yield Case(args=(W, np.eye(3), np.array([0.0, 0.0, 1000.0]), 0.0), note="zbar = 0 raises ValueError")


def _weak_formula(W, R, T, zbar):
    W, R, T = (np.asarray(a, dtype=float) for a in (W, R, T))
    P = np.zeros((3, 4))
    P[0, :3], P[1, :3] = W[0, 0] * R[0], W[1, 1] * R[1]
    P[0, 3] = W[0, 0] * T[0] + W[0, 2] * zbar
    P[1, 3] = W[1, 1] * T[1] + W[1, 2] * zbar
    P[2, 3] = zbar
    return P


def weak_R_transposed(f):
    def weak_perspective_matrix(W, R, T, zbar):
        return f(W, np.transpose(R), T, zbar)
    return weak_perspective_matrix


def weak_principal_point_unscaled(f):
    def weak_perspective_matrix(W, R, T, zbar):
        P = np.array(f(W, R, T, zbar), dtype=float)
        W = np.asarray(W, dtype=float)
        P[0, 3] -= W[0, 2] * (zbar - 1)
        P[1, 3] -= W[1, 2] * (zbar - 1)
        return P
    return weak_perspective_matrix


def weak_zbar_is_tz(f):
    def weak_perspective_matrix(W, R, T, zbar):
        return f(W, R, T, float(np.asarray(T, dtype=float)[2])) if zbar > 0 else f(W, R, T, zbar)
    return weak_perspective_matrix


def weak_sx_sy_swapped(f):
    def weak_perspective_matrix(W, R, T, zbar):
        W = np.array(W, dtype=float)
        W[0, 0], W[1, 1] = W[1, 1], W[0, 0]
        return f(W, R, T, zbar)
    return weak_perspective_matrix


def weak_no_zbar_check(f):
    def weak_perspective_matrix(W, R, T, zbar):
        if zbar > 0:
            return f(W, R, T, zbar)
        W, R, T = (np.asarray(a, dtype=float) for a in (W, R, T))
        P = np.zeros((3, 4))
        P[0, :3], P[1, :3] = W[0, 0] * R[0], W[1, 1] * R[1]
        P[0, 3], P[1, 3], P[2, 3] = W[0, 0] * T[0] + W[0, 2] * zbar, W[1, 1] * T[1] + W[1, 2] * zbar, zbar
        return P
    return weak_perspective_matrix


# ---------------------------------------------------------------------------------------------
# Tasks 2 and 3: orthographic and scaled orthographic
# ---------------------------------------------------------------------------------------------


def _pixels(rng):
    return (float(rng.uniform(50, 200)), float(rng.uniform(50, 200)), float(rng.uniform(300, 700)),
            float(rng.uniform(200, 500)))


def orthographic_cases(rng):
    for _ in range(3):
        yield Case(args=(*_pixels(rng), *random_pose(rng)))


def orthographic_simple():
    yield Case(args=(1.0, 1.0, 0.0, 0.0, np.eye(3), T_SIMPLE), note="unit pixels, R = I")
    yield Case(args=(2.0, 3.0, 5.0, 7.0, np.eye(3), T_SIMPLE), note="R = I")
    yield Case(args=(2.0, 3.0, 5.0, 7.0, QUARTER_XZ, T_SIMPLE), note="quarter turns about z and x")


def orthographic_examples():
    yield Case(args=(2.0, 2.0, 320.0, 240.0, np.eye(3), np.array([0.0, 0.0, 1000.0])))
    yield Case(args=(2.0, 3.0, 320.0, 240.0, QUARTER_Z, np.array([10.0, 20.0, 1000.0])),
               note="sx != sy and a quarter turn")


def ortho_R_transposed(f):
    def orthographic_matrix(sx, sy, c0, r0, R, T):
        return f(sx, sy, c0, r0, np.transpose(R), T)
    return orthographic_matrix


def ortho_sx_sy_swapped(f):
    def orthographic_matrix(sx, sy, c0, r0, R, T):
        return f(sy, sx, c0, r0, R, T)
    return orthographic_matrix


def ortho_no_translation(f):
    def orthographic_matrix(sx, sy, c0, r0, R, T):
        return f(sx, sy, c0, r0, R, np.zeros(3))
    return orthographic_matrix


def scaled_cases(rng):
    for _ in range(3):
        yield Case(args=(*_pixels(rng), *random_pose(rng), float(rng.uniform(1e-3, 1e-2))))
    yield Case(args=(*_pixels(rng), *random_pose(rng), -0.004), note="negative s")


def scaled_simple():
    yield Case(args=(1.0, 1.0, 0.0, 0.0, np.eye(3), T_SIMPLE, 2.0), note="unit pixels, R = I, s = 2")
    yield Case(args=(2.0, 3.0, 5.0, 7.0, np.eye(3), T_SIMPLE, 2.0), note="R = I, s = 2")
    yield Case(args=(2.0, 3.0, 5.0, 7.0, QUARTER_XZ, T_SIMPLE, 2.0), note="quarter turns, s = 2")


def scaled_bad_cases(rng):
    yield Case(args=(*_pixels(rng), *random_pose(rng), 0.0), note="s = 0")


def scaled_bad_simple():
    yield Case(args=(1.0, 1.0, 0.0, 0.0, np.eye(3), T_SIMPLE, 0.0), note="s = 0")


def scaled_examples():
    yield Case(args=(100.0, 100.0, 320.0, 240.0, np.eye(3), np.array([0.0, 0.0, 1000.0]), 0.01))
    yield Case(args=(100.0, 100.0, 320.0, 240.0, np.eye(3), np.array([50.0, -20.0, 1000.0]), 0.01),
               note="a translated object: the translation is scaled too")
    yield Case(args=(100.0, 100.0, 320.0, 240.0, np.eye(3), np.array([0.0, 0.0, 1000.0]), 0.0),
               note="s = 0 raises ValueError")


def scaled_translation_unscaled(f):
    def scaled_orthographic_matrix(sx, sy, c0, r0, R, T, s):
        P = np.array(f(sx, sy, c0, r0, R, T, s), dtype=float)
        T = np.asarray(T, dtype=float)
        P[0, 3] += (1 - s) * sx * T[0]
        P[1, 3] += (1 - s) * sy * T[1]
        return P
    return scaled_orthographic_matrix


def scaled_principal_point_scaled(f):
    def scaled_orthographic_matrix(sx, sy, c0, r0, R, T, s):
        P = np.array(f(sx, sy, c0, r0, R, T, s), dtype=float)
        P[0, 3] += (s - 1) * c0
        P[1, 3] += (s - 1) * r0
        return P
    return scaled_orthographic_matrix


def scaled_no_zero_check(f):
    def scaled_orthographic_matrix(sx, sy, c0, r0, R, T, s):
        if s != 0:
            return f(sx, sy, c0, r0, R, T, s)
        P = np.zeros((3, 4))
        P[0, 3], P[1, 3], P[2, 3] = c0, r0, 1.0
        return P
    return scaled_orthographic_matrix


# ---------------------------------------------------------------------------------------------
# Task 4: para-perspective
# ---------------------------------------------------------------------------------------------


def para_axis_cases(rng):
    for _ in range(2):
        R, T = random_pose(rng)
        # A reference point on the optical axis: camera coordinates (0, 0, d).
        Xbar = R.T @ (np.array([0.0, 0.0, float(rng.uniform(1000, 6000))]) - T)
        yield Case(args=(_W(rng), R, T, Xbar), note="reference point on the optical axis")


def para_axis_simple():
    yield Case(args=(simple_intrinsic(), np.eye(3), T_SIMPLE, np.array([-1.0, -2.0, 0.0])),
               note="f = 1, R = I, Xbar on the axis")
    yield Case(args=(W_SIMPLE, np.eye(3), T_SIMPLE, np.array([-1.0, -2.0, 0.0])), note="R = I, Xbar on the axis")


def para_off_cases(rng):
    for _ in range(3):
        R, T = random_pose(rng)
        yield Case(args=(_W(rng), R, T, points_in_front(rng, R, T, 20).mean(axis=0)), note="off-axis centroid")


def para_off_simple():
    yield Case(args=(simple_intrinsic(), np.eye(3), T_SIMPLE, np.zeros(3)), note="f = 1, R = I, Xbar = 0")
    yield Case(args=(W_SIMPLE, np.eye(3), T_SIMPLE, np.array([1.0, 1.0, 0.0])), note="R = I")
    yield Case(args=(W_SIMPLE, QUARTER_X, T_SIMPLE, np.array([1.0, 1.0, 0.0])), note="a quarter turn about x")


def para_bad_cases(rng):
    R, T = random_pose(rng)
    Xbar = R.T @ (np.array([0.0, 0.0, -500.0]) - T)  # camera-frame depth -500
    yield Case(args=(_W(rng), R, T, Xbar), note="Xbar behind the camera")


def para_bad_simple():
    yield Case(args=(simple_intrinsic(), np.eye(3), T_SIMPLE, np.array([0.0, 0.0, -5.0])),
               note="Xbar at depth -1")


def para_examples():
    W = np.array([[1000.0, 0, 320], [0, 1000, 240], [0, 0, 1]])
    T = np.array([0.0, 0.0, 1000.0])
    yield Case(args=(W, np.eye(3), T, np.zeros(3)), note="Xbar on the optical axis")
    yield Case(args=(W, np.eye(3), T, np.array([200.0, -100.0, 0.0])), note="an off-axis Xbar")
    yield Case(args=(W, np.eye(3), T, np.array([0.0, 0.0, -2000.0])), note="Xbar behind the camera raises")


def para_is_weak(f):
    def paraperspective_matrix(W, R, T, Xbar):
        W, R, T, Xbar = (np.asarray(a, dtype=float) for a in (W, R, T, Xbar))
        d = R[2] @ Xbar + T[2]
        if not d > 0:
            raise ValueError("the reference point must lie in front of the camera")
        P = np.zeros((3, 4))
        P[0, :3], P[1, :3] = W[0, 0] * R[0] / d, W[1, 1] * R[1] / d
        P[0, 3] = (W[0, 0] * T[0] + W[0, 2] * d) / d
        P[1, 3] = (W[1, 1] * T[1] + W[1, 2] * d) / d
        P[2, 3] = 1.0
        return P
    return paraperspective_matrix


def para_outer_sign(f):
    def paraperspective_matrix(W, R, T, Xbar):
        W, R, T, Xbar = (np.asarray(a, dtype=float) for a in (W, R, T, Xbar))
        A, a = (W @ R)[:2], (W @ T)[:2]
        d = R[2] @ Xbar + T[2]
        if not d > 0:
            raise ValueError("the reference point must lie in front of the camera")
        pbar = (A @ Xbar + a) / d
        J = (A + np.outer(pbar, R[2])) / d
        P = np.zeros((3, 4))
        P[:2, :3], P[:2, 3], P[2, 3] = J, pbar - J @ Xbar, 1.0
        return P
    return paraperspective_matrix


def para_J_not_divided(f):
    def paraperspective_matrix(W, R, T, Xbar):
        W, R, T, Xbar = (np.asarray(a, dtype=float) for a in (W, R, T, Xbar))
        A, a = (W @ R)[:2], (W @ T)[:2]
        d = R[2] @ Xbar + T[2]
        if not d > 0:
            raise ValueError("the reference point must lie in front of the camera")
        pbar = (A @ Xbar + a) / d
        J = A - np.outer(pbar, R[2])
        P = np.zeros((3, 4))
        P[:2, :3], P[:2, 3], P[2, 3] = J, pbar - J @ Xbar, 1.0
        return P
    return paraperspective_matrix


def para_no_depth_check(f):
    def paraperspective_matrix(W, R, T, Xbar):
        W, R, T, Xbar = (np.asarray(a, dtype=float) for a in (W, R, T, Xbar))
        A, a = (W @ R)[:2], (W @ T)[:2]
        d = R[2] @ Xbar + T[2]
        pbar = (A @ Xbar + a) / d
        J = (A - np.outer(pbar, R[2])) / d
        P = np.zeros((3, 4))
        P[:2, :3], P[:2, 3], P[2, 3] = J, pbar - J @ Xbar, 1.0
        return P
    return paraperspective_matrix


# ---------------------------------------------------------------------------------------------
# Task 5: projecting with a non-perspective matrix
# ---------------------------------------------------------------------------------------------


def project_cases(rng):
    for _ in range(3):
        R, T = random_pose(rng)
        P = approximations.weak_perspective_matrix(_W(rng), R, T, float(T[2]))
        yield Case(args=(P, points_in_front(rng, R, T, 10)))
    yield Case(args=(P, points_in_front(rng, R, T, 1)[0]), note="a single point of shape (3,)")


P_SIMPLE = np.array([[2.0, 0.0, 0.0, 10.0], [0.0, 3.0, 0.0, 20.0], [0.0, 0.0, 0.0, 2.0]])


def project_simple():
    yield Case(args=(np.array([[1.0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 1]]), np.array([[1.0, 2.0, 3.0]])),
               note="the orthographic P of R = I")
    yield Case(args=(P_SIMPLE, np.array([[1.0, 2.0, 3.0]])), note="p34 = 2")
    yield Case(args=(P_SIMPLE, np.array([[1.0, 2.0, 3.0], [0.0, 0.0, 0.0]])), note="two points")


def project_bad_cases(rng):
    R, T = random_pose(rng)
    P = np.array([[2.0, 0, 0, 320], [0, 2, 0, 240], [0, 0, 1, 5]])
    yield Case(args=(P, points_in_front(rng, R, T, 3)), note="last row not (0, 0, 0, p34)")
    P = np.array([[2.0, 0, 0, 320], [0, 2, 0, 240], [0, 0, 0, 0]])
    yield Case(args=(P, points_in_front(rng, R, T, 3)), note="p34 = 0")


def project_bad_simple():
    yield Case(args=(np.array([[1.0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 1]]), np.array([[1.0, 2.0, 3.0]])),
               note="a perspective P")


def project_examples():
    P_weak = np.array([[1000.0, 0, 0, 320000], [0, 1000, 0, 240000], [0, 0, 0, 1000]])
    yield Case(args=(P_weak, np.array([100.0, 50.0, 0.0])))
    yield Case(args=(P_SIMPLE, np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])), note="p34 = 2")
    yield Case(args=(np.array([[1.0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 1]]), np.array([[1.0, 2.0, 3.0]])),
               note="a perspective P raises ValueError")


def project_no_lambda(f):
    def project_affine(P, X):
        P = np.asarray(P, dtype=float)
        X = np.asarray(X, dtype=float).reshape(-1, 3)
        if np.any(P[2, :3] != 0) or P[2, 3] == 0:
            raise ValueError("P must have last row (0, 0, 0, p34) with p34 != 0")
        return X @ P[:2, :3].T + P[:2, 3]
    return project_affine


def project_rc_swapped(f):
    def project_affine(P, X):
        return np.asarray(f(P, X))[..., ::-1]
    return project_affine


def project_no_check(f):
    def project_affine(P, X):
        P = np.asarray(P, dtype=float)
        X = np.asarray(X, dtype=float).reshape(-1, 3)
        with np.errstate(all="ignore"):
            return (X @ P[:2, :3].T + P[:2, 3]) / P[2, 3]
    return project_affine


# ---------------------------------------------------------------------------------------------
# Task 6: the reference depth
# ---------------------------------------------------------------------------------------------


def centroid_depth_cases(rng):
    for n in (1, 7, 50):
        R, T = random_pose(rng)
        yield Case(args=(R, T, points_in_front(rng, R, T, n)))


def centroid_depth_simple():
    yield Case(args=(np.eye(3), T_SIMPLE, np.array([[0.0, 0.0, 2.0]])), note="R = I, one point")
    yield Case(args=(QUARTER_X, T_SIMPLE, np.array([[0.0, 3.0, 2.0], [0.0, 1.0, 0.0]])),
               note="a quarter turn about x")


def centroid_bad_cases(rng):
    R, T = random_pose(rng)
    yield Case(args=(R, T, np.zeros((0, 3))), note="no points")


def centroid_examples():
    yield Case(args=(np.eye(3), np.array([0.0, 0.0, 1000.0]), np.array([[0.0, 0.0, 10.0], [0.0, 0.0, -30.0]])))
    yield Case(args=(QUARTER_X, np.array([0.0, 0.0, 1000.0]), np.array([[0.0, 20.0, 0.0], [0.0, 40.0, 0.0]])),
               note="a rotated camera: the depth is r3 Xbar + tz")


def _centroid_depth(R, T, X):
    X = np.asarray(X, dtype=float)
    if X.shape[0] == 0:
        raise ValueError("X holds no points")
    return float(frames.object_to_camera(X.mean(axis=0), R, T)[0, 2])


def depth_is_tz(f):
    def centroid_depth(R, T, X):
        if len(np.asarray(X).reshape(-1, 3)) == 0:
            raise ValueError("X must hold at least one point")
        return float(np.asarray(T, dtype=float)[2])
    return centroid_depth


def depth_ignores_R(f):
    def centroid_depth(R, T, X):
        return f(np.eye(3), T, X)
    return centroid_depth


def depth_uses_column(f):
    def centroid_depth(R, T, X):
        return f(np.transpose(R), T, X)
    return centroid_depth


TASKS = [
    Task("weak_perspective_matrix", approximations.weak_perspective_matrix, [
        Group("random poses", 1.5, weak_cases, weak_simple),
        Group("zbar <= 0 raises ValueError", 0.5, weak_bad_cases, weak_bad_simple),
    ], examples=weak_examples, misconceptions=[
        Misconception("R transposed", "Your matrix is what R^T in place of R gives: the rows r1, r2 of R (not its "
                      "columns) multiply f sx and f sy.", FRAMES, weak_R_transposed),
        Misconception("principal point not scaled by zbar", "Your last column has c0 and r0 where c0 zbar and "
                      "r0 zbar belong: the pixel is the first two rows divided by the third, zbar.", WEAK,
                      weak_principal_point_unscaled),
        Misconception("zbar taken as tz", "Your matrix uses the translation's tz as the reference depth; use the "
                      "zbar you are given (usually the centroid's depth, not the origin's).", WEAK, weak_zbar_is_tz),
        Misconception("sx and sy swapped", "Your first row is scaled by f sy and the second by f sx: columns (c) "
                      "go with sx, rows (r) with sy.", DIGITISE, weak_sx_sy_swapped),
        Misconception("no check of zbar", "A reference depth zbar <= 0 puts the object behind the camera: raise "
                      "ValueError instead of returning a matrix.", WEAK, weak_no_zbar_check),
    ]),
    Task("orthographic_matrix", approximations.orthographic_matrix, [
        Group("random poses", 1, orthographic_cases, orthographic_simple),
    ], examples=orthographic_examples, misconceptions=[
        Misconception("R transposed", "Your matrix is what R^T in place of R gives: use the rows r1, r2 of R.",
                      FRAMES, ortho_R_transposed),
        Misconception("sx and sy swapped", "Your first row is scaled by sy and the second by sx: c goes with sx, "
                      "r with sy.", DIGITISE, ortho_sx_sy_swapped),
        Misconception("translation left out", "Your last column holds only c0 and r0: the camera-frame point is "
                      "R X + T, so sx tx and sy ty belong there too.", ORTHO, ortho_no_translation),
    ]),
    Task("scaled_orthographic_matrix", approximations.scaled_orthographic_matrix, [
        Group("random poses", 0.75, scaled_cases, scaled_simple),
        Group("s = 0 raises ValueError", 0.25, scaled_bad_cases, scaled_bad_simple),
    ], examples=scaled_examples, misconceptions=[
        Misconception("translation not scaled", "Your matrix scales R but not T: the scale applies to the whole "
                      "camera-frame point, s (R X + T).", ORTHO, scaled_translation_unscaled),
        Misconception("principal point scaled", "Your matrix multiplies c0 and r0 by s: the principal point is "
                      "added after the scaling.", ORTHO, scaled_principal_point_scaled),
        Misconception("no check of s", "s = 0 collapses every point onto the principal point: raise ValueError.",
                      ORTHO, scaled_no_zero_check),
    ]),
    Task("paraperspective_matrix", approximations.paraperspective_matrix, [
        Group("reference point on the optical axis", 1, para_axis_cases, para_axis_simple),
        Group("off-axis reference point", 1.5, para_off_cases, para_off_simple),
        Group("reference point behind the camera raises ValueError", 0.5, para_bad_cases, para_bad_simple),
    ], compare=close(rtol=1e-8, atol=1e-8), examples=para_examples, misconceptions=[
        Misconception("weak perspective where para-perspective is asked", "Your matrix ignores the reference "
                      "point's offset from the optical axis: it is weak perspective, which para-perspective only "
                      "equals for a reference point on the axis.", PARA, para_is_weak),
        Misconception("wrong sign of the depth term", "Your J adds pbar r3 where the derivative of a quotient "
                      "subtracts it: J = (A - pbar r3) / d.", PARA, para_outer_sign),
        Misconception("J not divided by the depth", "Your J lacks the factor 1/d of the quotient rule.", PARA,
                      para_J_not_divided),
        Misconception("no check of the reference depth", "A reference point behind the camera (d <= 0) has no "
                      "meaningful expansion: raise ValueError.", PARA, para_no_depth_check),
    ]),
    Task("project_affine", approximations.project_affine_matrix, [
        Group("random points", 0.5, project_cases, project_simple),
        Group("a P that is not affine raises ValueError", 0.5, project_bad_cases, project_bad_simple),
    ], compare=close(rtol=1e-9, atol=1e-6), examples=project_examples, misconceptions=[
        Misconception("no division by lambda = p34", "Your pixels are the first two rows of P times (X, 1) "
                      "without dividing by the third row, lambda = p34.", WEAK, project_no_lambda),
        Misconception("(r, c) for (c, r)", "Your pixels come out as (row, column); the book's pixel is p = (c, r), "
                      "column first.", DIGITISE, project_rc_swapped),
        Misconception("no check of P's last row", "A P whose last row is not (0, 0, 0, p34) with p34 != 0 is not "
                      "a non-perspective camera: raise ValueError.", WEAK, project_no_check),
    ]),
    Task("centroid_depth", _centroid_depth, [
        Group("random points", 0.75, centroid_depth_cases, centroid_depth_simple),
        Group("no points raises ValueError", 0.25, centroid_bad_cases),
    ], examples=centroid_examples, misconceptions=[
        Misconception("zbar taken as tz", "Your depth is the translation's tz, the depth of the object's origin, "
                      "not of its centroid: r3 Xbar + tz.", WEAK, depth_is_tz),
        Misconception("rotation ignored", "Your depth is the centroid's z plus tz; the depth is measured along the "
                      "camera's axis: r3 Xbar + tz, with r3 the third row of R.", FRAMES, depth_ignores_R),
        Misconception("third column of R for its third row", "Your depth uses the third column of R; the camera's "
                      "z axis in object coordinates is the third row r3.", FRAMES, depth_uses_column),
    ]),
]
