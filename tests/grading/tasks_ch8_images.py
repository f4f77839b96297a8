"""Hidden tests of exercise 8: a plane's homography, the normalised DLT, and what one plane fixes.

The references are written here with numpy and camtheory's numeric core (the grader does not need
scikit-image, which ``camtheory.images`` imports); ``tests/test_pose_calibration.py`` holds them to
``camtheory.images.dlt_homography``, ``homography_intrinsics`` and ``homography_pose``.
"""

import numpy as np

from camtheory.projective import hartley_normalization, homogeneous
from camtheory.rotations import axis_angle_to_matrix
from .cases import QUARTER_X, compare_up_to_scale, intrinsic, random_intrinsics, random_pose
from camtheory.grading.spec import Case, Group, Misconception, Section, Task, close

EXERCISE = "ch8_images"
TITLE = "Images: homographies and what one plane fixes"

HOMOGRAPHY = Section("08_images", "sec-plane-homography", "A plane seen through a camera is a homography")
DLT = Section("08_images", "sec-normalised-dlt", "The normalised DLT")
ONE_PLANE = Section("08_images", "sec-one-plane", "One plane: what a homography does determine")
NOT_ENOUGH = Section("08_images", "sec-one-plane-not-enough", "Why one plane is not enough")

#: The notebook's example camera: f sx = f sy = 1000, principal point (320, 240), 1000 mm in front of the plane.
W_EXAMPLE = intrinsic(10.0, 100.0, 100.0, 320.0, 240.0)
P_EXAMPLE = np.array([[1000.0, 0, 320, 320000], [0, 1000, 240, 240000], [0, 0, 1, 1000]])


def _pose_camera(rng):
    """W, R, T of a random camera in front of the object origin."""
    R, T = random_pose(rng)
    return intrinsic(*random_intrinsics(rng)), R, T


def _plane_H(W, R, T, scale=1.0):
    """The homography of the plane z = 0 of the object frame: W (r1 r2 T), times `scale`."""
    return scale * W @ np.column_stack([R[:, 0], R[:, 1], T])


# ---------------------------------------------------------------------------------------------
# Task 1: the homography of a plane
# ---------------------------------------------------------------------------------------------


def _plane_homography(P, origin, e1, e2):
    e1, e2 = np.asarray(e1, dtype=float), np.asarray(e2, dtype=float)
    if np.linalg.norm(np.cross(e1, e2)) <= 1e-12 * np.linalg.norm(e1) * np.linalg.norm(e2):
        raise ValueError("e1 and e2 must be independent directions")
    G = np.zeros((4, 3))
    G[:3, 0], G[:3, 1], G[:3, 2], G[3, 2] = e1, e2, origin, 1.0
    return np.asarray(P, dtype=float) @ G


def plane_cases(rng):
    for _ in range(3):
        W, R, T = _pose_camera(rng)
        yield Case(args=(W @ np.column_stack([R, T]), rng.uniform(-200, 200, 3), rng.normal(size=3),
                         rng.normal(size=3)))


def plane_simple():
    P0 = np.hstack([np.eye(3), np.zeros((3, 1))])
    yield Case(args=(P0, np.array([0.0, 0.0, 1.0]), np.array([1.0, 0, 0]), np.array([0.0, 1, 0])),
               note="P = [I | 0], the plane z = 1")
    yield Case(args=(P_EXAMPLE, np.zeros(3), np.array([1.0, 0, 0]), np.array([0.0, 1, 0])),
               note="the example camera, the plane z = 0")
    yield Case(args=(P_EXAMPLE, np.array([0.0, 0, 100]), np.array([0.0, 1, 0]), np.array([0.0, 0, 1])),
               note="the example camera, the plane x = 0 from (0, 0, 100)")


def plane_bad_cases(rng):
    P = _pose_camera(rng)
    d = rng.normal(size=3)
    yield Case(args=(P[0] @ np.column_stack(P[1:]), np.zeros(3), d, -2.5 * d), note="e2 = -2.5 e1")


def plane_bad_simple():
    yield Case(args=(P_EXAMPLE, np.zeros(3), np.array([1.0, 0, 0]), np.array([2.0, 0, 0])), note="e2 = 2 e1")


def plane_examples():
    yield Case(args=(P_EXAMPLE, np.array([0.0, 0, 100]), np.array([0.0, 1, 0]), np.array([0.0, 0, 1])),
               note="the plane x = 0 through (0, 0, 100)")
    yield Case(args=(P_EXAMPLE, np.zeros(3), np.array([1.0, 0, 0]), np.array([2.0, 0, 0])),
               note="parallel directions raise ValueError")


def H_translation_forgotten(correct):
    def plane_homography(P, origin, e1, e2):
        correct(P, origin, e1, e2)  # the same check
        P = np.asarray(P, dtype=float)
        return P[:, :3] @ np.column_stack([e1, e2, origin])
    return plane_homography


def H_origin_first(correct):
    def plane_homography(P, origin, e1, e2):
        return np.asarray(correct(P, origin, e1, e2))[:, [2, 0, 1]]
    return plane_homography


def H_no_check(correct):
    def plane_homography(P, origin, e1, e2):
        G = np.zeros((4, 3))
        G[:3, 0], G[:3, 1], G[:3, 2], G[3, 2] = e1, e2, origin, 1.0
        return np.asarray(P, dtype=float) @ G
    return plane_homography


# ---------------------------------------------------------------------------------------------
# Task 2: the normalised DLT for H
# ---------------------------------------------------------------------------------------------


def _dlt(xy, p):
    """The unit null vector of the DLT system of ``lambda (c, r, 1) = H (a, b, 1)``, as a 3x3 matrix."""
    A = np.zeros((2 * len(xy), 9))
    A[0::2, 0:3] = xy
    A[0::2, 6:] = -xy * p[:, :1]
    A[1::2, 3:6] = xy
    A[1::2, 6:] = -xy * p[:, 1:2]
    return np.linalg.svd(A)[2][-1].reshape(3, 3)


def _dlt_homography(xy, p):
    xy, p = np.asarray(xy, dtype=float), np.asarray(p, dtype=float)
    if len(xy) < 4 or len(xy) != len(p):
        raise ValueError("xy and p must hold the same number of points, at least 4")
    Ts, Tp = hartley_normalization(xy), hartley_normalization(p)
    Hn = _dlt(homogeneous(xy) @ Ts.T, homogeneous(p) @ Tp.T)
    H = np.linalg.solve(Tp, Hn @ Ts)
    return H / np.linalg.norm(H)


def _correspondences(rng, n, noise=0.0):
    W, R, T = _pose_camera(rng)
    H = _plane_H(W, R, T)
    ab = rng.uniform(-300, 300, (n, 2))
    q = homogeneous(ab) @ H.T
    return ab, q[:, :2] / q[:, 2:] + rng.normal(0, noise, (n, 2)) if noise else q[:, :2] / q[:, 2:]


def dlt_exact_cases(rng):
    for n in (4, 9):
        yield Case(args=_correspondences(rng, n), note=f"{n} exact correspondences")


def dlt_exact_simple():
    square = np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]])
    yield Case(args=(square, square + [5.0, 7.0]), note="a unit square shifted by (5, 7)")
    yield Case(args=(square, 2.0 * square), note="a unit square scaled by 2")
    yield Case(args=(square, np.array([[0.0, 0], [2, 0], [1.5, 1], [0.5, 1]])), note="a square to a trapezoid")


def dlt_noisy_cases(rng):
    for n in (8, 12):
        yield Case(args=_correspondences(rng, n, noise=0.5), note=f"{n} correspondences with 0.5 px noise")


def dlt_noisy_simple():
    ab = np.array([[0.0, 0], [100, 0], [100, 100], [0, 100], [50, 50], [20, 80]])
    p = ab * 2.0 + [300.0, 200.0] + np.array([[0.3, -0.2], [0, 0.4], [-0.5, 0], [0.1, 0.1], [0, -0.3], [0.2, 0]])
    yield Case(args=(ab, p), note="six points of a 100 x 100 square, scaled by 2, with noise")


def dlt_bad_cases(rng):
    ab, p = _correspondences(rng, 3)
    yield Case(args=(ab, p), note="three correspondences")


def dlt_bad_simple():
    yield Case(args=(np.array([[0.0, 0], [1, 0], [0, 1]]), np.array([[5.0, 7], [6, 7], [5, 8]])),
               note="three correspondences")


#: The notebook's noisy example: eight points of a 200 mm square seen by the example camera, with noise.
_AB8 = np.array([[0.0, 0], [200, 0], [200, 200], [0, 200], [100, 40], [40, 160], [160, 120], [60, 60]])
_NOISE8 = np.array([[0.4, -0.3], [-0.2, 0.5], [0.3, 0.1], [-0.5, -0.1], [0.2, 0.2], [0.0, -0.4], [-0.3, 0.3],
                    [0.1, 0.0]])


def _example_pixels():
    q = homogeneous(_AB8) @ P_EXAMPLE[:, [0, 1, 3]].T  # the plane z = 0: H = (p1 p2 p4)
    return q[:, :2] / q[:, 2:] + _NOISE8


def dlt_examples():
    yield Case(args=(_AB8, _example_pixels()), note="eight noisy points of the example camera's plane z = 0")
    yield Case(args=(_AB8[:3], _example_pixels()[:3]), note="three points raise ValueError")


def dlt_not_normalised(correct):
    def dlt_homography(xy, p):
        correct(xy, p)  # the same check of the count
        xy, p = np.asarray(xy, dtype=float), np.asarray(p, dtype=float)
        A = np.zeros((2 * len(xy), 9))
        xyh = np.hstack([xy, np.ones((len(xy), 1))])
        A[0::2, 0:3], A[0::2, 6:] = xyh, -xyh * p[:, :1]
        A[1::2, 3:6], A[1::2, 6:] = xyh, -xyh * p[:, 1:2]
        return np.linalg.svd(A)[2][-1].reshape(3, 3)
    return dlt_homography


def dlt_inverse_map(correct):
    def dlt_homography(xy, p):
        return correct(p, xy)
    return dlt_homography


def dlt_no_check(correct):
    def dlt_homography(xy, p):
        xy, p = np.asarray(xy, dtype=float), np.asarray(p, dtype=float)
        if len(xy) >= 4:
            return correct(xy, p)
        return np.eye(3)
    return dlt_homography


# ---------------------------------------------------------------------------------------------
# Task 3: f sx and f sy from one plane
# ---------------------------------------------------------------------------------------------


def _homography_intrinsics(H, c0, r0):
    G = np.array([[1.0, 0.0, -c0], [0.0, 1.0, -r0], [0.0, 0.0, 1.0]]) @ np.asarray(H, dtype=float)
    G /= np.linalg.norm(G[:, :2])
    g1, g2 = G[:, 0], G[:, 1]
    A = np.array([[g1[0] * g2[0], g1[1] * g2[1]], [g1[0] ** 2 - g2[0] ** 2, g1[1] ** 2 - g2[1] ** 2]])
    rhs = -np.array([g1[2] * g2[2], g1[2] ** 2 - g2[2] ** 2])
    sv = np.linalg.svd(A, compute_uv=False)
    if sv[-1] <= 1e-6 * sv[0] or np.hypot(g1[2], g2[2]) <= 1e-6:
        raise ValueError("H does not determine f sx and f sy: the plane is parallel to the image or tilted "
                         "about an image axis only")
    w = np.linalg.solve(A, rhs)
    if np.any(w <= 0):
        raise ValueError("the data give a non-positive 1/(f s)^2")
    return float(1 / np.sqrt(w[0])), float(1 / np.sqrt(w[1]))


def intrinsics_cases(rng):
    for scale in (1.0, -0.003):
        W, R, T = _pose_camera(rng)
        yield Case(args=(_plane_H(W, R, T, scale), W[0, 2], W[1, 2]), note=f"H = s W (r1 r2 T) with s = {scale:g}")


def _tilted():
    """The notebook's tilted plane: turned 0.7 rad about the oblique axis (1, 2, 0.5), so both of Zhang's
    equations are independent."""
    return axis_angle_to_matrix([1.0, 2.0, 0.5], 0.7)


def intrinsics_simple():
    R = _tilted()
    for W in (intrinsic(1.0, 100.0, 100.0, 0.0, 0.0), intrinsic(1.0, 100.0, 80.0, 0.0, 0.0),
              intrinsic(1.0, 100.0, 80.0, 50.0, 40.0)):
        yield Case(args=(_plane_H(W, R, np.array([0.0, 0.0, 10.0])), W[0, 2], W[1, 2]),
                   note=f"f sx = {W[0, 0]:g}, f sy = {W[1, 1]:g}, principal point ({W[0, 2]:g}, {W[1, 2]:g})")


def intrinsics_bad_cases(rng):
    W = intrinsic(*random_intrinsics(rng))
    yield Case(args=(_plane_H(W, np.eye(3), np.array([10.0, -20.0, 3000.0])), W[0, 2], W[1, 2]),
               note="the plane parallel to the image")


def intrinsics_bad_simple():
    yield Case(args=(_plane_H(W_EXAMPLE, np.eye(3), np.array([0.0, 0.0, 1000.0])), 320.0, 240.0),
               note="the plane parallel to the image")


def intrinsics_examples():
    W = intrinsic(10.0, 100.0, 80.0, 320.0, 240.0)
    yield Case(args=(_plane_H(W, _tilted(), np.array([50.0, -30.0, 1000.0]), -3.0), 320.0, 240.0),
               note="f sx = 1000, f sy = 800, a tilted plane, s = -3")
    yield Case(args=(_plane_H(W, np.eye(3), np.array([0.0, 0.0, 1000.0])), 320.0, 240.0),
               note="a plane parallel to the image raises ValueError")


def intrinsics_principal_point_kept(correct):
    def homography_intrinsics(H, c0, r0):
        return correct(H, 0.0, 0.0)
    return homography_intrinsics


def intrinsics_squares_returned(correct):
    def homography_intrinsics(H, c0, r0):
        fsx, fsy = correct(H, c0, r0)
        return 1.0 / fsx**2, 1.0 / fsy**2
    return homography_intrinsics


def intrinsics_swapped(correct):
    def homography_intrinsics(H, c0, r0):
        fsx, fsy = correct(H, c0, r0)
        return fsy, fsx
    return homography_intrinsics


# ---------------------------------------------------------------------------------------------
# Task 4: the pose of the plane
# ---------------------------------------------------------------------------------------------


def _homography_pose(H, W):
    B = np.linalg.solve(np.asarray(W, dtype=float), np.asarray(H, dtype=float))
    s = 2.0 / (np.linalg.norm(B[:, 0]) + np.linalg.norm(B[:, 1]))
    s = -s if B[2, 2] < 0 else s
    r1, r2, t = s * B[:, 0], s * B[:, 1], s * B[:, 2]
    U, _, Vt = np.linalg.svd(np.column_stack([r1, r2, np.cross(r1, r2)]))
    return U @ np.diag([1.0, 1.0, np.linalg.det(U @ Vt)]) @ Vt, t


def pose_cases(rng):
    for scale in (1.0, 2.5e-4):
        W, R, T = _pose_camera(rng)
        yield Case(args=(_plane_H(W, R, T, scale), W), note=f"H = s W (r1 r2 T) with s = {scale:g}")


def pose_simple():
    W = intrinsic(1.0, 100.0, 80.0, 50.0, 40.0)
    yield Case(args=(_plane_H(W, np.eye(3), np.array([1.0, 2.0, 10.0])), W), note="R = I, T = (1, 2, 10)")
    yield Case(args=(_plane_H(W, QUARTER_X, np.array([1.0, 2.0, 10.0])), W), note="a quarter turn about x")


def pose_negative_cases(rng):
    W, R, T = _pose_camera(rng)
    yield Case(args=(_plane_H(W, R, T, -0.01), W), note="H = s W (r1 r2 T) with s = -0.01")


def pose_negative_simple():
    W = intrinsic(1.0, 100.0, 80.0, 50.0, 40.0)
    yield Case(args=(_plane_H(W, np.eye(3), np.array([1.0, 2.0, 10.0]), -1.0), W), note="R = I, s = -1")


def pose_examples():
    yield Case(args=(_plane_H(W_EXAMPLE, _tilted(), np.array([50.0, -30.0, 1000.0]), -2.0), W_EXAMPLE),
               note="a tilted plane, H given with s = -2")


def pose_sign_not_fixed(correct):
    def homography_pose(H, W):
        R, T = correct(H, W)
        B = np.linalg.solve(np.asarray(W, dtype=float), np.asarray(H, dtype=float))
        if B[2, 2] < 0:  # the scale's sign left as it came: both axes and T flip
            R = np.asarray(R) @ np.diag([-1.0, -1.0, 1.0])
            T = -np.asarray(T)
        return R, T
    return homography_pose


def pose_left_handed(correct):
    def homography_pose(H, W):
        R, T = correct(H, W)
        R = np.array(R, dtype=float)
        R[:, 2] = np.cross(R[:, 1], R[:, 0])  # r3 = r2 x r1: a reflection
        return R, T
    return homography_pose


def pose_W_not_removed(correct):
    def homography_pose(H, W):
        return correct(H, np.eye(3))
    return homography_pose


TASKS = [
    Task("plane_homography", _plane_homography, [
        Group("random cameras and planes", 1, plane_cases, plane_simple),
        Group("parallel e1 and e2 raise ValueError", 0.5, plane_bad_cases, plane_bad_simple),
    ], compare=close(rtol=1e-9, atol=1e-6), examples=plane_examples, misconceptions=[
        Misconception("the translation forgotten", "Your H is P[:, :3] (e1 e2 origin): the plane's points are "
                      "(X, 1) = G (a, b, 1), so the 1 brings in the last column of P too: H = P G.", HOMOGRAPHY,
                      H_translation_forgotten),
        Misconception("the origin's column first", "Your H has the columns of (origin, e1, e2): the plane "
                      "coordinates (a, b, 1) multiply e1, e2 and then the origin, so G = [[e1, e2, origin], "
                      "[0, 0, 1]].", HOMOGRAPHY, H_origin_first),
        Misconception("no check of parallel directions", "With e2 parallel to e1 the points X = origin + a e1 + "
                      "b e2 fill a line, not a plane: raise ValueError.", HOMOGRAPHY, H_no_check),
    ]),
    Task("dlt_homography", _dlt_homography, [
        Group("exact correspondences", 1, dlt_exact_cases, dlt_exact_simple),
        Group("noisy correspondences", 1, dlt_noisy_cases, dlt_noisy_simple),
        Group("fewer than 4 points raise ValueError", 0.5, dlt_bad_cases, dlt_bad_simple),
    ], compare=compare_up_to_scale(rtol=1e-6, atol=1e-9), examples=dlt_examples, misconceptions=[
        Misconception("no Hartley normalisation", "Your H is right for exact points but not for noisy ones: the "
                      "plain DLT weights its equations by the raw coordinates (pixels of order 100, plane "
                      "coordinates of order 1); normalise both sets first, solve, and map the result back.", DLT,
                      dlt_not_normalised),
        Misconception("the inverse map", "Your H maps pixels to plane points: the homography of the task maps the "
                      "plane (a, b, 1) to the pixels, lambda (c, r, 1) = H (a, b, 1).", HOMOGRAPHY, dlt_inverse_map),
        Misconception("no check of the count", "H has 8 degrees of freedom and each point gives 2 equations: "
                      "with fewer than 4 points raise ValueError.", DLT, dlt_no_check),
    ]),
    Task("homography_intrinsics", _homography_intrinsics, [
        Group("random planes", 1.5, intrinsics_cases, intrinsics_simple),
        Group("a plane parallel to the image raises ValueError", 0.5, intrinsics_bad_cases, intrinsics_bad_simple),
    ], compare=close(rtol=1e-7, atol=1e-9), examples=intrinsics_examples, misconceptions=[
        Misconception("the principal point left in", "Your f sx, f sy come from H itself: first remove the "
                      "principal point, G = K0^-1 H, whose columns are diag(f sx, f sy, 1) times rotation "
                      "columns.", ONE_PLANE, intrinsics_principal_point_kept),
        Misconception("1/(f s)^2 returned", "You return the unknowns of Zhang's equations, 1/(f sx)^2 and "
                      "1/(f sy)^2: the task asks for f sx and f sy themselves.", ONE_PLANE,
                      intrinsics_squares_returned),
        Misconception("f sx and f sy swapped", "Your two values are in the wrong order: the first column scale "
                      "f sx goes with the first rows' entries g1[0], g2[0].", ONE_PLANE, intrinsics_swapped),
    ]),
    Task("homography_pose", _homography_pose, [
        Group("random planes, s > 0", 1.5, pose_cases, pose_simple),
        Group("H given with s < 0", 0.5, pose_negative_cases, pose_negative_simple),
    ], compare=close(rtol=1e-7, atol=1e-6), examples=pose_examples, misconceptions=[
        Misconception("the sign of s not fixed", "For H given with a negative scale your plane lies behind the "
                      "camera (t_z < 0): choose the sign of s so that t_z > 0.", ONE_PLANE, pose_sign_not_fixed),
        Misconception("r3 = r2 x r1", "Your third column is r2 x r1 = -(r1 x r2): R then has determinant -1, a "
                      "reflection. The right-handed frame has r3 = r1 x r2.", ONE_PLANE, pose_left_handed),
        Misconception("W not removed", "Your R and T come from H itself: W^-1 H = s (r1 r2 T), so solve with W "
                      "first.", ONE_PLANE, pose_W_not_removed),
    ]),
]
