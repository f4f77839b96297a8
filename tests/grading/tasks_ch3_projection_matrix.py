"""Hidden tests of exercise 3: homogeneous coordinates, W, M, P = W M, and back."""

import numpy as np

from camtheory import camera
from .cases import (
    QUARTER_X,
    QUARTER_XZ,
    QUARTER_Z,
    intrinsic,
    points_at_depths,
    points_in_front,
    random_intrinsics,
    random_pose,
    simple_intrinsic,
)
from camtheory.grading.spec import Case, Group, Misconception, Section, Task, close

EXERCISE = "ch3_projection_matrix"
TITLE = "Homogeneous coordinates and P = W M"

HOMOGENEOUS = Section("03_projection_matrix", "sec-homogeneous", "Points as rays")
MATRICES = Section("03_projection_matrix", "sec-projection-quantisation", "Projection and quantisation as matrices")
PMATRIX = Section("03_projection_matrix", "sec-projection-matrix", "The projection matrix P = W M")
DECOMPOSITION = Section("03_projection_matrix", "sec-decomposition",
                        "Numbers: P from the parameters, and the parameters from P")
CENTRE = Section("03_projection_matrix", "sec-interior-exterior", "Interior and exterior parameters")
ROTATION = Section("06_rotations", "sec-rotation-matrix", "What makes a matrix a rotation")
IMAGE_PLANE = Section("02_frames", "sec-frames-image-plane", "From the camera frame to the image plane")
PIXELS = Section("02_frames", "sec-frames-pixels", "From the image plane to pixels")

#: The pixel grid of the ladder: f = 1, sx = 2, sy = 3, principal point (5, 7).
GRID = (1.0, 2.0, 3.0, 5.0, 7.0)
T_SIMPLE = np.array([1.0, 2.0, 4.0])
MIRROR = np.diag([1.0, 1.0, -1.0])
SHEAR = np.array([[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
#: The notebook's example camera: f sx = f sy = 1000, principal point (320, 240), R = I, T = (0, 0, 1000).
P_EXAMPLE = np.array([[1000.0, 0, 320, 320000], [0, 1000, 240, 240000], [0, 0, 1, 1000]])


def _P(rng, scale=1.0):
    R, T = random_pose(rng)
    return scale * intrinsic(*random_intrinsics(rng)) @ np.hstack([R, T[:, None]]), R, T


def _simple_P(R, T=T_SIMPLE, scale=1.0, W=None):
    W = simple_intrinsic(*GRID) if W is None else W
    return scale * W @ np.hstack([R, np.asarray(T, dtype=float)[:, None]])


# ---------------------------------------------------------------------------------------------
# Task 1: W
# ---------------------------------------------------------------------------------------------


def intrinsic_cases(rng):
    for _ in range(3):
        yield Case(args=random_intrinsics(rng))
    f, sx, sy, c0, r0 = random_intrinsics(rng)
    yield Case(args=(-f, sx, sy, c0, r0), note="negative f")


def intrinsic_simple():
    yield Case(args=(1.0, 1.0, 1.0, 0.0, 0.0), note="f = 1, unit pixels, principal point (0, 0)")
    yield Case(args=(1.0, 2.0, 3.0, 0.0, 0.0), note="f = 1, sx = 2, sy = 3")
    yield Case(args=GRID, note="f = 1, sx = 2, sy = 3, principal point (5, 7)")
    yield Case(args=(2.0, 2.0, 3.0, 5.0, 7.0), note="f = 2")
    yield Case(args=(-1.0, 2.0, 3.0, 5.0, 7.0), note="f = -1")


def intrinsic_bad_cases(rng):
    f, sx, sy, c0, r0 = random_intrinsics(rng)
    yield Case(args=(0.0, sx, sy, c0, r0), note="f = 0")
    yield Case(args=(f, 0.0, sy, c0, r0), note="sx = 0")
    yield Case(args=(f, sx, 0.0, c0, r0), note="sy = 0")


def intrinsic_bad_simple():
    yield Case(args=(0.0, 2.0, 3.0, 5.0, 7.0), note="f = 0")
    yield Case(args=(1.0, 0.0, 3.0, 5.0, 7.0), note="sx = 0")
    yield Case(args=(1.0, 2.0, 0.0, 5.0, 7.0), note="sy = 0")


def intrinsic_examples():
    yield Case(args=(10.0, 100.0, 120.0, 320.0, 240.0), note="sx != sy")
    yield Case(args=(0.0, 100.0, 120.0, 320.0, 240.0), note="f = 0 raises ValueError")


def W_sx_sy_swapped(correct):
    def intrinsic_matrix(f, sx, sy, c0, r0):
        return correct(f, sy, sx, c0, r0)
    return intrinsic_matrix


def W_transposed(correct):
    def intrinsic_matrix(f, sx, sy, c0, r0):
        return np.asarray(correct(f, sx, sy, c0, r0)).T
    return intrinsic_matrix


def W_c0_r0_swapped(correct):
    def intrinsic_matrix(f, sx, sy, c0, r0):
        return correct(f, sx, sy, r0, c0)
    return intrinsic_matrix


def W_without_f(correct):
    def intrinsic_matrix(f, sx, sy, c0, r0):
        correct(f, sx, sy, c0, r0)  # the same checks
        return correct(1.0, sx, sy, c0, r0)
    return intrinsic_matrix


def W_negative_f_refused(correct):
    def intrinsic_matrix(f, sx, sy, c0, r0):
        if f < 0:
            raise ValueError("f must be positive")
        return correct(f, sx, sy, c0, r0)
    return intrinsic_matrix


def W_no_check(correct):
    def intrinsic_matrix(f, sx, sy, c0, r0):
        return np.array([[f * sx, 0.0, c0], [0.0, f * sy, r0], [0.0, 0.0, 1.0]])
    return intrinsic_matrix


# ---------------------------------------------------------------------------------------------
# Task 2: M
# ---------------------------------------------------------------------------------------------


def exterior_cases(rng):
    for _ in range(3):
        yield Case(args=random_pose(rng))


def exterior_simple():
    yield Case(args=(np.eye(3), T_SIMPLE), note="R = I")
    yield Case(args=(QUARTER_Z, np.zeros(3)), note="a quarter turn about z, T = 0")
    yield Case(args=(QUARTER_Z, T_SIMPLE), note="a quarter turn about z")
    yield Case(args=(QUARTER_XZ, T_SIMPLE), note="quarter turns about z and x")


def exterior_bad_cases(rng):
    R, T = random_pose(rng)
    yield Case(args=(R @ np.diag([1.0, -1.0, 1.0]), T), note="R is a reflection")
    yield Case(args=(R + 0.01, T), note="R is not orthonormal")


def exterior_bad_simple():
    yield Case(args=(MIRROR, T_SIMPLE), note="a mirror: R = diag(1, 1, -1)")
    yield Case(args=(SHEAR, T_SIMPLE), note="a shear with det R = 1")


def exterior_examples():
    yield Case(args=(np.eye(3), np.array([0.0, 0.0, 1000.0])))
    yield Case(args=(QUARTER_Z, np.array([10.0, 20.0, 1000.0])), note="a quarter turn about z")
    yield Case(args=(MIRROR, np.array([0.0, 0.0, 1000.0])), note="a reflection raises ValueError")


def M_R_transposed(correct):
    def exterior_matrix(R, T):
        return correct(np.transpose(R), T)
    return exterior_matrix


def M_minus_T(correct):
    def exterior_matrix(R, T):
        return correct(R, -np.asarray(T, dtype=float))
    return exterior_matrix


def M_inverse_pose(correct):
    def exterior_matrix(R, T):
        correct(R, T)  # the same check of R
        R = np.asarray(R, dtype=float)
        return correct(R.T, -R.T @ np.asarray(T, dtype=float).reshape(3))
    return exterior_matrix


def M_reflection_accepted(correct):
    def exterior_matrix(R, T):
        Rm = np.asarray(R, dtype=float)
        if np.abs(Rm.T @ Rm - np.eye(3)).max() <= 1e-6 and np.linalg.det(Rm) < 0:
            return np.hstack([Rm, np.asarray(T, dtype=float).reshape(3, 1)])
        return correct(R, T)
    return exterior_matrix


def M_no_check(correct):
    def exterior_matrix(R, T):
        return np.hstack([np.asarray(R, dtype=float), np.asarray(T, dtype=float).reshape(3, 1)])
    return exterior_matrix


# ---------------------------------------------------------------------------------------------
# Task 3: P = W M
# ---------------------------------------------------------------------------------------------


def projection_cases(rng):
    for _ in range(4):
        yield Case(args=(*random_intrinsics(rng), *random_pose(rng)))


def projection_simple():
    yield Case(args=(1.0, 1.0, 1.0, 0.0, 0.0, np.eye(3), T_SIMPLE), note="f = 1, unit pixels, R = I")
    yield Case(args=(*GRID, np.eye(3), T_SIMPLE), note="sx = 2, sy = 3, principal point (5, 7), R = I")
    yield Case(args=(*GRID, QUARTER_Z, T_SIMPLE), note="a quarter turn about z")
    yield Case(args=(*GRID, QUARTER_XZ, T_SIMPLE), note="quarter turns about z and x")


def _reference_P(f, sx, sy, c0, r0, R, T):
    return camera.intrinsic_matrix(f, sx, sy, c0, r0) @ camera.exterior_matrix(R, T)


def projection_examples():
    yield Case(args=(10.0, 100.0, 100.0, 320.0, 240.0, np.eye(3), np.array([0.0, 0.0, 1000.0])))
    yield Case(args=(10.0, 100.0, 120.0, 320.0, 240.0, QUARTER_Z, np.array([10.0, 20.0, 1000.0])),
               note="sx != sy and a quarter turn")


def P_T_not_multiplied(correct):
    def projection_matrix(f, sx, sy, c0, r0, R, T):
        P = np.array(correct(f, sx, sy, c0, r0, R, T), dtype=float)
        P[:, 3] = np.asarray(T, dtype=float).reshape(3)
        return P
    return projection_matrix


def P_is_M_W(correct):
    def projection_matrix(f, sx, sy, c0, r0, R, T):
        correct(f, sx, sy, c0, r0, R, T)  # the same checks
        W = np.array([[f * sx, 0.0, c0], [0.0, f * sy, r0], [0.0, 0.0, 1.0]])
        return np.hstack([np.asarray(R, dtype=float) @ W, np.asarray(T, dtype=float).reshape(3, 1)])
    return projection_matrix


def P_R_transposed(correct):
    def projection_matrix(f, sx, sy, c0, r0, R, T):
        return correct(f, sx, sy, c0, r0, np.transpose(R), T)
    return projection_matrix


def P_sx_sy_swapped(correct):
    def projection_matrix(f, sx, sy, c0, r0, R, T):
        return correct(f, sy, sx, c0, r0, R, T)
    return projection_matrix


# ---------------------------------------------------------------------------------------------
# Task 4: projecting with P
# ---------------------------------------------------------------------------------------------

#: P = [I | 0]: lambda is the point's own z.
P_UNIT = np.hstack([np.eye(3), np.zeros((3, 1))])


def project_front_cases(rng):
    for n in (1, 15):
        P, R, T = _P(rng)
        yield Case(args=(P, points_in_front(rng, R, T, n)))
    P, R, T = _P(rng)
    yield Case(args=(P, points_in_front(rng, R, T, 1)[0]), note="a single point of shape (3,)")


def project_front_simple():
    yield Case(args=(P_UNIT, np.array([[1.0, 2.0, 1.0]])), note="P = [I | 0], lambda = 1")
    yield Case(args=(P_UNIT, np.array([[2.0, 4.0, 2.0]])), note="P = [I | 0], lambda = 2")
    yield Case(args=(_simple_P(np.eye(3)), np.array([[1.0, 2.0, 1.0]])),
               note="sx = 2, sy = 3, principal point (5, 7), R = I, T = (1, 2, 4)")
    yield Case(args=(_simple_P(QUARTER_Z), np.array([[1.0, 2.0, 1.0], [0.0, 0.0, 4.0]])),
               note="a quarter turn about z, two points")


def project_behind_cases(rng):
    P, R, T = _P(rng, scale=-0.01)
    yield Case(args=(P, points_in_front(rng, R, T, 4)), note="P times a negative number: every lambda < 0")
    P, R, T = _P(rng)
    yield Case(args=(P, points_at_depths(rng, R, T, [4000.0, -3000.0, 200.0])), note="a point behind the camera")


def project_behind_simple():
    yield Case(args=(P_UNIT, np.array([[1.0, 2.0, -1.0]])), note="P = [I | 0], lambda = -1")
    yield Case(args=(0.0 - P_UNIT, np.array([[2.0, 4.0, 2.0]])), note="P = -[I | 0], lambda = -2")


def project_plane_cases(rng):
    # Last row (0, 0, 1, -500): the point with z = 500 has lambda exactly 0.
    P0 = np.array([[800.0, 0.0, 320.0, 100.0], [0.0, 800.0, 240.0, 50.0], [0.0, 0.0, 1.0, -500.0]])
    X0 = np.array([[10.0, 20.0, 900.0], [30.0, 40.0, 500.0]])
    yield Case(args=(P0, X0), note="a point with lambda = 0")


def project_plane_simple():
    yield Case(args=(P_UNIT, np.array([[1.0, 2.0, 0.0]])), note="P = [I | 0], lambda = 0")


def project_examples():
    yield Case(args=(P_EXAMPLE, np.array([100.0, 50.0, 0.0])))
    yield Case(args=(P_EXAMPLE, np.array([100.0, 50.0, -1000.0])), note="lambda = 0 raises ValueError")


def project_no_division(correct):
    def project_homogeneous(P, X):
        correct(P, X)  # the same checks and warnings
        X = np.asarray(X, dtype=float).reshape(-1, 3)
        return (np.hstack([X, np.ones((len(X), 1))]) @ np.asarray(P, dtype=float).T)[:, :2]
    return project_homogeneous


def project_rc_swapped(correct):
    def project_homogeneous(P, X):
        return np.asarray(correct(P, X))[:, ::-1]
    return project_homogeneous


def project_no_warning(correct):
    def project_homogeneous(P, X):
        X = np.asarray(X, dtype=float).reshape(-1, 3)
        H = np.hstack([X, np.ones((len(X), 1))]) @ np.asarray(P, dtype=float).T
        if np.all(H[:, 2] != 0) and np.any(H[:, 2] < 0):
            return H[:, :2] / H[:, 2:]
        return correct(P, X)
    return project_homogeneous


def project_behind_refused(correct):
    def project_homogeneous(P, X):
        X = np.asarray(X, dtype=float).reshape(-1, 3)
        H = np.hstack([X, np.ones((len(X), 1))]) @ np.asarray(P, dtype=float).T
        if np.any(H[:, 2] < 0):
            raise ValueError("some points lie behind the camera (lambda < 0)")
        return correct(P, X)
    return project_homogeneous


def project_divided_by_z(correct):
    def project_homogeneous(P, X):
        correct(P, X)  # the same checks and warnings
        X = np.asarray(X, dtype=float).reshape(-1, 3)
        H = np.hstack([X, np.ones((len(X), 1))]) @ np.asarray(P, dtype=float).T
        with np.errstate(divide="ignore", invalid="ignore"):
            return H[:, :2] / X[:, 2:]
    return project_homogeneous


def project_no_zero_check(correct):
    def project_homogeneous(P, X):
        X = np.asarray(X, dtype=float).reshape(-1, 3)
        H = np.hstack([X, np.ones((len(X), 1))]) @ np.asarray(P, dtype=float).T
        if np.all(H[:, 2] != 0):
            return correct(P, X)
        with np.errstate(divide="ignore", invalid="ignore"):
            return H[:, :2] / H[:, 2:]
    return project_homogeneous


# ---------------------------------------------------------------------------------------------
# Tasks 5 and 6: W, R, T and the centre from P
# ---------------------------------------------------------------------------------------------


def positive_scale_cases(rng):
    for scale in (1.0, 3.7e-4, 250.0):
        yield Case(args=(_P(rng, scale)[0],), note=f"P = s W [R T] with s = {scale:g}")


def positive_scale_simple():
    yield Case(args=(_simple_P(np.eye(3)),), note="sx = 2, sy = 3, principal point (5, 7), R = I, s = 1")
    yield Case(args=(_simple_P(np.eye(3), scale=2.0),), note="R = I, s = 2")
    yield Case(args=(_simple_P(QUARTER_Z, scale=2.0),), note="a quarter turn about z, s = 2")
    yield Case(args=(_simple_P(QUARTER_XZ, scale=2.0),), note="quarter turns about z and x, s = 2")


def negative_scale_cases(rng):
    for scale in (-1.0, -0.02):
        yield Case(args=(_P(rng, scale)[0],), note=f"P = s W [R T] with s = {scale:g}")


def negative_scale_simple():
    yield Case(args=(_simple_P(np.eye(3), scale=-1.0),), note="R = I, s = -1")
    yield Case(args=(_simple_P(np.eye(3), scale=-2.0),), note="R = I, s = -2")
    yield Case(args=(_simple_P(QUARTER_Z, scale=-2.0),), note="a quarter turn about z, s = -2")


def singular_cases(rng):
    P = _P(rng)[0]
    P[2, :3] = 0.5 * P[0, :3] - 2.0 * P[1, :3]
    yield Case(args=(P,), note="the left 3x3 block is singular")


def singular_simple():
    yield Case(args=(np.array([[1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 2.0], [1.0, 1.0, 0.0, 4.0]]),),
               note="third row = first + second")


def any_scale_cases(rng):
    yield from positive_scale_cases(rng)
    yield from negative_scale_cases(rng)


def any_scale_simple():
    yield Case(args=(_simple_P(np.eye(3)),), note="R = I, s = 1")
    yield Case(args=(_simple_P(QUARTER_X),), note="a quarter turn about x, s = 1")
    yield Case(args=(_simple_P(QUARTER_X, scale=-2.0),), note="a quarter turn about x, s = -2")


def decompose_examples():
    yield Case(args=(-0.5 * P_EXAMPLE,), note="s = -0.5")
    yield Case(args=(np.array([[1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 2.0], [1.0, 1.0, 0.0, 4.0]]),),
               note="a singular left block raises ValueError")


#: The example camera turned a quarter about x (R = QUARTER_X, T = (0, 0, 1000)): centre (0, -1000, 0).
P_QUARTER_X = np.array([[1000.0, 320, 0, 320000], [0, 240, -1000, 240000], [0, 1, 0, 1000]])


def center_examples():
    yield Case(args=(P_EXAMPLE,), note="R = I")
    yield Case(args=(P_QUARTER_X,), note="a quarter turn about x")


def _decompose(P):
    return tuple(camera.decompose_projection_matrix(P))


def _center(P):
    d = camera.decompose_projection_matrix(P)
    return -d.R.T @ d.T


def decompose_sign_not_fixed(correct):
    def decompose_projection_matrix(P):
        W, R, T = correct(P)
        if np.linalg.det(np.asarray(P, dtype=float)[:, :3]) < 0:
            return W, -np.asarray(R), -np.asarray(T)
        return W, R, T
    return decompose_projection_matrix


def decompose_T_not_divided(correct):
    def decompose_projection_matrix(P):
        W, R, T = correct(P)
        return W, R, np.asarray(T) * np.linalg.norm(np.asarray(P, dtype=float)[2, :3])
    return decompose_projection_matrix


def decompose_principal_point_kept(correct):
    def decompose_projection_matrix(P):
        correct(P)  # the same check of the left block
        P = np.asarray(P, dtype=float)
        if np.linalg.det(P[:, :3]) < 0:
            P = -P
        A = P[:, :3]
        s = np.linalg.norm(A[2])
        a1, a2, r3 = A[0] / s, A[1] / s, A[2] / s
        c0, r0 = a1 @ r3, a2 @ r3
        fsx, fsy = np.linalg.norm(a1), np.linalg.norm(a2)  # c0 r3 and r0 r3 not taken out of the rows
        R = np.vstack([a1 / fsx, a2 / fsy, r3])
        W = np.array([[fsx, 0.0, c0], [0.0, fsy, r0], [0.0, 0.0, 1.0]])
        return W, R, np.linalg.solve(W, P[:, 3] / s)
    return decompose_projection_matrix


def decompose_R_transposed(correct):
    def decompose_projection_matrix(P):
        W, R, T = correct(P)
        return W, np.asarray(R).T, T
    return decompose_projection_matrix


def decompose_rq_signs_not_fixed(correct):
    def decompose_projection_matrix(P):
        correct(P)  # the same check of the left block
        P = np.asarray(P, dtype=float)
        Q0, R0 = np.linalg.qr(P[::-1, :3].T)  # RQ of the left block: K upper triangular, Q orthogonal
        K, Q = R0.T[::-1, ::-1], Q0.T[::-1]
        W = K / K[2, 2]
        return W, Q, np.linalg.solve(W, P[:, 3] / K[2, 2])
    return decompose_projection_matrix


def decompose_T_sign(correct):
    def decompose_projection_matrix(P):
        W, R, T = correct(P)
        if np.linalg.det(np.asarray(P, dtype=float)[:, :3]) < 0:
            return W, R, -np.asarray(T)
        return W, R, T
    return decompose_projection_matrix


def decompose_no_check(correct):
    def decompose_projection_matrix(P):
        P = np.asarray(P, dtype=float)
        if np.linalg.det(P[:, :3]) < 0:
            P = -P
        A = P[:, :3]
        s = np.linalg.norm(A[2])
        a1, a2, r3 = A[0] / s, A[1] / s, A[2] / s
        c0, r0 = a1 @ r3, a2 @ r3
        b1, b2 = a1 - c0 * r3, a2 - r0 * r3
        fsx, fsy = np.linalg.norm(b1), np.linalg.norm(b2)
        W = np.array([[fsx, 0.0, c0], [0.0, fsy, r0], [0.0, 0.0, 1.0]])
        return W, np.vstack([b1 / fsx, b2 / fsy, r3]), np.linalg.solve(W, P[:, 3] / s)
    return decompose_projection_matrix


def center_is_T(correct):
    def camera_center(P):
        correct(P)  # the same check of the left block
        P = np.asarray(P, dtype=float)
        if np.linalg.det(P[:, :3]) < 0:
            P = -P
        A = P[:, :3] / np.linalg.norm(P[2, :3])
        c0, r0 = A[0] @ A[2], A[1] @ A[2]
        fsx, fsy = np.linalg.norm(A[0] - c0 * A[2]), np.linalg.norm(A[1] - r0 * A[2])
        W = np.array([[fsx, 0.0, c0], [0.0, fsy, r0], [0.0, 0.0, 1.0]])
        return np.linalg.solve(W, P[:, 3] / np.linalg.norm(P[2, :3]))
    return camera_center


def center_R_not_transposed(correct):
    def camera_center(P):
        C = correct(P)
        P = np.asarray(P, dtype=float)
        if np.linalg.det(P[:, :3]) < 0:
            P = -P
        A = P[:, :3] / np.linalg.norm(P[2, :3])
        c0, r0 = A[0] @ A[2], A[1] @ A[2]
        b1, b2 = A[0] - c0 * A[2], A[1] - r0 * A[2]
        R = np.vstack([b1 / np.linalg.norm(b1), b2 / np.linalg.norm(b2), A[2]])
        T = -R @ np.asarray(C, dtype=float)
        return -R @ T
    return camera_center


def center_sign(correct):
    def camera_center(P):
        return -np.asarray(correct(P))
    return camera_center


def center_no_check(correct):
    def camera_center(P):
        P = np.asarray(P, dtype=float)
        if np.linalg.det(P[:, :3]) < 0:
            P = -P
        A = P[:, :3] / np.linalg.norm(P[2, :3])
        c0, r0 = A[0] @ A[2], A[1] @ A[2]
        b1, b2 = A[0] - c0 * A[2], A[1] - r0 * A[2]
        R = np.vstack([b1 / np.linalg.norm(b1), b2 / np.linalg.norm(b2), A[2]])
        W = np.array([[np.linalg.norm(b1), 0.0, c0], [0.0, np.linalg.norm(b2), r0], [0.0, 0.0, 1.0]])
        return -R.T @ np.linalg.solve(W, P[:, 3] / np.linalg.norm(P[2, :3]))
    return camera_center


# ---------------------------------------------------------------------------------------------
# Task 7: vanishing points
# ---------------------------------------------------------------------------------------------

INFINITY = Section("03_projection_matrix_geometry", "sec-points-at-infinity", "Points at infinity and vanishing points")


def _vanishing(P, d):
    return camera.vanishing_point(P, d)[0]


def vanishing_cases(rng):
    for scale in (1.0, -0.5, 3.0):
        P, R, _ = _P(rng, scale)
        d = rng.normal(size=3)
        d = d if abs(R[2] @ d) > 0.2 * np.linalg.norm(d) else d + R[2]
        yield Case(args=(P, d), note=f"P times {scale:g}")
    P, R, _ = _P(rng)
    yield Case(args=(P, R[2]), note="the optical axis: the principal point")


def vanishing_simple():
    P = _simple_P(np.eye(3))
    yield Case(args=(P, np.array([0.0, 0.0, 1.0])), note="R = I, d = the optical axis")
    yield Case(args=(P, np.array([1.0, 0.0, 1.0])), note="R = I, d = (1, 0, 1)")
    yield Case(args=(P, np.array([2.0, 0.0, 2.0])), note="R = I, d = (2, 0, 2): the same point")
    yield Case(args=(_simple_P(QUARTER_X), np.array([1.0, 1.0, 1.0])), note="a quarter turn about x, d = (1, 1, 1)")


def vanishing_parallel_cases(rng):
    P, R, _ = _P(rng)
    yield Case(args=(P, R[0]), note="d = r1, parallel to the image plane")
    yield Case(args=(P, R[0] - 2.0 * R[1]), note="d in the plane of r1 and r2")


def vanishing_parallel_simple():
    yield Case(args=(_simple_P(np.eye(3)), np.array([1.0, 0.0, 0.0])), note="R = I, d = (1, 0, 0)")


def vanishing_examples():
    yield Case(args=(P_EXAMPLE, np.array([0.0, 0.0, 1.0])), note="the optical axis")
    yield Case(args=(P_EXAMPLE, np.array([1.0, 0.0, 2.0])), note="d = (1, 0, 2)")
    yield Case(args=(P_EXAMPLE, np.array([1.0, 0.0, 0.0])), note="parallel to the image plane raises ValueError")


def vanishing_as_a_point(correct):
    def vanishing_point(P, d):
        correct(P, d)  # the same check of parallel directions
        P = np.asarray(P, dtype=float)
        x = P @ np.append(np.asarray(d, dtype=float), 1.0)
        return x[:2] / x[2]
    return vanishing_point


def vanishing_not_divided(correct):
    def vanishing_point(P, d):
        correct(P, d)
        x = np.asarray(P, dtype=float)[:, :3] @ np.asarray(d, dtype=float)
        return x[:2]
    return vanishing_point


def vanishing_no_check(correct):
    def vanishing_point(P, d):
        x = np.asarray(P, dtype=float)[:, :3] @ np.asarray(d, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            return x[:2] / x[2]
    return vanishing_point


TASKS = [
    Task("intrinsic_matrix", camera.intrinsic_matrix, [
        Group("random parameters", 0.75, intrinsic_cases, intrinsic_simple),
        Group("f, sx or sy = 0 raises ValueError", 0.25, intrinsic_bad_cases, intrinsic_bad_simple),
    ], examples=intrinsic_examples, misconceptions=[
        Misconception("f sx and f sy swapped", "Your W has f sy in the first row and f sx in the second: the "
                      "first row makes the column c, which goes with sx.", MATRICES, W_sx_sy_swapped),
        Misconception("principal point in the bottom row", "Your W is transposed: c0 and r0 belong in the last "
                      "column, so that they are multiplied by zc, and the bottom row is (0, 0, 1).", MATRICES,
                      W_transposed),
        Misconception("c0 and r0 swapped", "Your W has r0 in the first row and c0 in the second: the column "
                      "offset c0 goes with the first row, which makes c.", MATRICES, W_c0_r0_swapped),
        Misconception("f left out", "Your diagonal is (sx, sy): projection multiplies by f too, so the "
                      "diagonal of W is (f sx, f sy, 1).", MATRICES, W_without_f),
        Misconception("negative f refused", "Here only f = 0 makes W singular: a negative f is a valid "
                      "(inverted) camera, so build its W instead of raising.", MATRICES, W_negative_f_refused),
        Misconception("no check of f, sx, sy = 0", "With f, sx or sy zero, det W = f^2 sx sy = 0 and W "
                      "cannot be part of a camera: raise ValueError.", MATRICES, W_no_check),
    ]),
    Task("exterior_matrix", camera.exterior_matrix, [
        Group("random poses", 0.75, exterior_cases, exterior_simple),
        Group("R not a rotation raises ValueError", 0.25, exterior_bad_cases, exterior_bad_simple),
    ], examples=exterior_examples, misconceptions=[
        Misconception("M = [R^T | T]", "Your left block is R^T: the camera-frame point is R X + T, so M = "
                      "[R | T] with R itself.", MATRICES, M_R_transposed),
        Misconception("M = [R | -T]", "Your last column is -T: X_c = R X + T adds the translation, so M = "
                      "[R | T].", MATRICES, M_minus_T),
        Misconception("the inverse pose", "Your M is [R^T | -R^T T], which maps camera coordinates back to the "
                      "object frame; M maps object to camera: [R | T].", MATRICES, M_inverse_pose),
        Misconception("a reflection accepted", "A matrix with R^T R = I and det R = -1 is a reflection, not a "
                      "rotation: check det R > 0 as well and raise ValueError.", ROTATION, M_reflection_accepted),
        Misconception("no check that R is a rotation", "Your function accepts any 3x3 matrix: raise ValueError "
                      "unless R^T R = I (to within 1e-6) and det R > 0.", ROTATION, M_no_check),
    ]),
    Task("projection_matrix", _reference_P, [
        Group("random cameras", 2, projection_cases, projection_simple),
    ], examples=projection_examples, misconceptions=[
        Misconception("T not multiplied by W", "Your last column is T itself; P = W [R | T] = [W R | W T], so "
                      "W multiplies the translation too.", PMATRIX, P_T_not_multiplied),
        Misconception("P = M W instead of W M", "Your left block is R W, the product in the reverse order: the "
                      "pose acts first and W after it, P = W M = [W R | W T].", PMATRIX, P_is_M_W),
        Misconception("R transposed", "Your P is what R^T gives in place of R: M = [R | T] holds R itself, "
                      "whose rows r1, r2, r3 appear in P.", PMATRIX, P_R_transposed),
        Misconception("f sx and f sy swapped", "Your first row is scaled by f sy and the second by f sx: the "
                      "first row of W, which makes the column c, has f sx.", PMATRIX, P_sx_sy_swapped),
    ]),
    Task("project_homogeneous", camera.project_homogeneous, [
        Group("points in front of the camera", 1, project_front_cases, project_front_simple),
        Group("lambda < 0: projected, with a warning", 0.5, project_behind_cases, project_behind_simple),
        Group("lambda = 0 raises ValueError", 0.5, project_plane_cases, project_plane_simple),
    ], compare=close(rtol=1e-9, atol=1e-6), warns=True, examples=project_examples, misconceptions=[
        Misconception("no division by lambda", "Your pixels are the first two entries of P (x, y, z, 1), not "
                      "divided by the third, lambda: (c, r) = (a / lambda, b / lambda).", HOMOGENEOUS,
                      project_no_division),
        Misconception("(r, c) for (c, r)", "Your pixels come out as (row, column); the book's pixel is "
                      "p = (c, r), column first.", PIXELS, project_rc_swapped),
        Misconception("no warning for lambda < 0", "Your values are right, but a point with lambda < 0 must "
                      "also be announced with warnings.warn(...).", IMAGE_PLANE, project_no_warning),
        Misconception("lambda < 0 refused", "A negative lambda still gives a pixel (and for P times a negative "
                      "number every lambda is negative): project it and warn, do not raise.", HOMOGENEOUS,
                      project_behind_refused),
        Misconception("divided by the object's z", "Your pixels are divided by the point's z in the object "
                      "frame; lambda is the third entry of P (x, y, z, 1), the camera-frame depth.", HOMOGENEOUS,
                      project_divided_by_z),
        Misconception("no check of lambda = 0", "A point with lambda = 0 lies on the camera plane and has no "
                      "pixel: raise ValueError instead of returning inf or nan.", HOMOGENEOUS,
                      project_no_zero_check),
    ]),
    Task("decompose_projection_matrix", _decompose, [
        Group("P = s W [R T] with s > 0", 1.5, positive_scale_cases, positive_scale_simple),
        Group("P = s W [R T] with s < 0", 1, negative_scale_cases, negative_scale_simple),
        Group("a singular left block raises ValueError", 0.5, singular_cases, singular_simple),
    ], compare=close(rtol=1e-7, atol=1e-7), examples=decompose_examples, misconceptions=[
        Misconception("the sign of s not fixed", "For s < 0 your R has det -1 and your T the wrong sign: "
                      "multiply P by the sign of det of its left block first, so that s > 0.", DECOMPOSITION,
                      decompose_sign_not_fixed),
        Misconception("T not divided by s", "Your T is |s| times the right one: the last column of P is "
                      "s W T, so divide it by s before solving with W.", DECOMPOSITION, decompose_T_not_divided),
        Misconception("the principal point left in the rows", "Your f sx, f sy and R come from the rows "
                      "f sx r1 + c0 r3 and f sy r2 + r0 r3 as they are: subtract c0 r3 and r0 r3 first.",
                      DECOMPOSITION, decompose_principal_point_kept),
        Misconception("R transposed", "Your R is the transpose of the rotation: the unit vectors r1, r2, r3 "
                      "you found are the rows of R, not its columns.", DECOMPOSITION, decompose_R_transposed),
        Misconception("RQ signs not fixed", "Your W has a negative diagonal entry or your R has det -1: an RQ "
                      "decomposition is unique only up to signs; flip pairs of signs so that f sx, f sy > 0 and "
                      "det R = +1.", DECOMPOSITION, decompose_rq_signs_not_fixed),
        Misconception("T divided by |s|", "For s < 0 your W and R are right but T has the wrong sign: the last "
                      "column of P is s W T, so divide it by s with its sign, not by |s|.", DECOMPOSITION,
                      decompose_T_sign),
        Misconception("no check of a singular block", "A P whose left 3x3 block is singular is not a camera "
                      "(det W R = 0): raise ValueError instead of returning a decomposition.", PMATRIX,
                      decompose_no_check),
    ]),
    Task("camera_center", _center, [
        Group("P = s W [R T] with s > 0 or s < 0", 0.75, any_scale_cases, any_scale_simple),
        Group("a singular left block raises ValueError", 0.25, singular_cases, singular_simple),
    ], compare=close(rtol=1e-7, atol=1e-6), examples=center_examples, misconceptions=[
        Misconception("camera centre as T", "Your centre is T, the object's origin in camera coordinates; the "
                      "camera's centre in object coordinates solves R C + T = 0: C = -R^T T.", CENTRE,
                      center_is_T),
        Misconception("R for R^T", "Your centre is -R T; undoing X_c = R X + T needs the inverse rotation, "
                      "R^T: C = -R^T T.", CENTRE, center_R_not_transposed),
        Misconception("the sign of the centre", "Your centre is R^T T; the centre is the point with "
                      "R C + T = 0, so C = -R^T T.", CENTRE, center_sign),
        Misconception("no check of a singular block", "A P whose left 3x3 block is singular is not a camera "
                      "and has no single centre: raise ValueError.", PMATRIX, center_no_check),
    ]),
    Task("vanishing_point", _vanishing, [
        Group("random cameras and directions", 0.75, vanishing_cases, vanishing_simple),
        Group("a direction parallel to the image plane raises ValueError", 0.25, vanishing_parallel_cases,
              vanishing_parallel_simple),
    ], compare=close(rtol=1e-7, atol=1e-6), examples=vanishing_examples, misconceptions=[
        Misconception("the direction projected as a point", "Your vanishing point is the image of the point "
                      "(d, 1); a direction is the point at infinity (d, 0), so the last column of P, which "
                      "carries the translation, does not enter: use P[:, :3] d.", INFINITY, vanishing_as_a_point),
        Misconception("no division by the third entry", "Your vanishing point is the first two entries of "
                      "P (d, 0) as they are: like any homogeneous image point, divide them by the third entry.",
                      INFINITY, vanishing_not_divided),
        Misconception("no check of parallel directions", "A direction parallel to the image plane has its "
                      "vanishing point at infinity (third entry 0): raise ValueError instead of returning inf "
                      "or huge numbers.", INFINITY, vanishing_no_check),
    ]),
]
