"""Hidden tests of exercise 9: lens distortion, poses in SE(3), the depth and a line's plane (chapters 9 and 10)."""

import numpy as np

from camtheory import distortion, finite, poses
from .cases import compare_up_to_scale, intrinsic, points_in_front, random_intrinsics, random_pose
from camtheory.grading.spec import Case, Group, Misconception, Section, Task, close

EXERCISE = "ch9_real_cameras"
TITLE = "Real cameras: distortion, poses, depth"

FINITE = Section("09_finite_camera", "sec-finite-camera", "The finite camera")
DEPTH = Section("09_finite_camera", "sec-depth", "Depth, with the sign of det M")
BACK = Section("09_finite_camera", "sec-back-projection", "Lines and conics, read backwards")
POSES = Section("09_finite_camera_poses", "sec-poses", "Poses as 4x4 matrices")
C2W = Section("09_finite_camera_poses", "sec-camera-to-world", "Camera-to-world and world-to-camera")
LENS = Section("10_lenses", "sec-distortion", "Radial and tangential distortion")
SIGN = Section("10_lenses", "sec-distortion-sign", "Barrel and pincushion: the sign of k1")
NORMALISED = Section("10_lenses", "sec-distortion-pixels", "Distortion acts on normalised coordinates")
INVERSE = Section("10_lenses", "sec-undistortion", "Undoing distortion: Newton's method")
FOLD = Section("10_lenses", "sec-fold", "Where the inverse fails: the fold")

#: The notebook's example lens (OpenCV's order) and camera.
K_EXAMPLE = np.array([-0.25, 0.08, 0.001, -0.0005, -0.01])
W_EXAMPLE = np.array([[800.0, 0.0, 320.0], [0.0, 780.0, 240.0], [0.0, 0.0, 1.0]])


def random_lens(rng, strength=0.3):
    """Brown-Conrady coefficients (k1, k2, p1, p2, k3) of a plausible lens, barrel or pincushion."""
    return np.array([rng.uniform(-strength, strength), rng.uniform(-0.05, 0.05), rng.uniform(-2e-3, 2e-3),
                     rng.uniform(-2e-3, 2e-3), rng.uniform(-0.01, 0.01)])


def random_normalised(rng, n, reach=0.45):
    return rng.uniform(-reach, reach, (n, 2))


def _G(R, T):
    G = np.eye(4)
    G[:3, :3], G[:3, 3] = R, T
    return G


# ---------------------------------------------------------------------------------------------
# Task 1: distort
# ---------------------------------------------------------------------------------------------


def distort_cases(rng):
    for n in (1, 12):
        yield Case(args=(random_normalised(rng, n), random_lens(rng)))
    yield Case(args=(random_normalised(rng, 1)[0], random_lens(rng)), note="one point of shape (2,)")


def distort_simple():
    yield Case(args=(np.array([[0.5, 0.0]]), np.array([-0.2, 0.0, 0.0, 0.0, 0.0])), note="k1 = -0.2 alone, xn = (0.5, 0)")
    yield Case(args=(np.array([[0.5, 0.0]]), np.array([0.0, 0.1, 0.0, 0.0, 0.0])), note="k2 = 0.1 alone")
    yield Case(args=(np.array([[0.5, 0.5]]), np.array([0.0, 0.0, 0.01, 0.0, 0.0])), note="p1 = 0.01 alone")
    yield Case(args=(np.array([[0.5, 0.5]]), np.array([0.0, 0.0, 0.0, 0.01, 0.0])), note="p2 = 0.01 alone")
    yield Case(args=(np.array([[0.5, 0.0]]), np.array([0.0, 0.0, 0.0, 0.0, 0.1])), note="k3 = 0.1 alone")


def distort_bad_cases(rng):
    yield Case(args=(random_normalised(rng, 3), random_lens(rng)[:4]), note="four coefficients")


def distort_bad_simple():
    yield Case(args=(np.array([[0.5, 0.0]]), np.array([-0.2, 0.0, 0.0])), note="three coefficients")


def distort_examples():
    yield Case(args=(np.array([[0.3, 0.4], [0.0, 0.0]]), np.array([-0.2, 0.0, 0.0, 0.0, 0.0])),
               note="barrel distortion, k1 = -0.2")
    yield Case(args=(np.array([[0.3, 0.4]]), K_EXAMPLE), note="the example lens")


def distort_k1_sign(correct):
    def distort(xn, k):
        k = np.array(k, dtype=float)
        if len(k) == 5:
            k[0] = -k[0]
        return correct(xn, k)
    return distort


def distort_p1_p2_swapped(correct):
    def distort(xn, k):
        k = np.array(k, dtype=float)
        if len(k) == 5:
            k[[2, 3]] = k[[3, 2]]
        return correct(xn, k)
    return distort


def distort_r_not_squared(correct):
    def distort(xn, k):
        correct(xn, k)  # the same check
        xn = np.asarray(xn, dtype=float).reshape(-1, 2)
        k1, k2, p1, p2, k3 = np.asarray(k, dtype=float)
        x, y = xn[:, 0], xn[:, 1]
        r = np.hypot(x, y)
        radial = 1 + k1 * r + k2 * r**2 + k3 * r**3
        r2 = r * r
        return np.column_stack([x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
                                y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y])
    return distort


def distort_order_misread(correct):
    def distort(xn, k):
        k = np.array(k, dtype=float)
        if len(k) == 5:
            k = k[[0, 1, 3, 4, 2]]  # read as (k1, k2, k3, p1, p2)
        return correct(xn, k)
    return distort


# ---------------------------------------------------------------------------------------------
# Task 2: project through a distorting lens
# ---------------------------------------------------------------------------------------------


def _camera(rng, skew=0.0):
    W = intrinsic(*random_intrinsics(rng))
    W[0, 1] = skew
    R, T = random_pose(rng)
    return W, R, T


def project_cases(rng):
    for n in (1, 10):
        W, R, T = _camera(rng)
        yield Case(args=(points_in_front(rng, R, T, n, spread=0.3 * T[2]), W, R, T, random_lens(rng)))


def project_simple():
    W = intrinsic(1.0, 100.0, 100.0, 0.0, 0.0)
    T = np.array([0.0, 0.0, 1.0])
    yield Case(args=(np.array([[0.5, 0.0, 0.0]]), W, np.eye(3), T, np.array([-0.2, 0.0, 0.0, 0.0, 0.0])),
               note="f sx = f sy = 100, R = I, the point (0.5, 0, 0) at depth 1, k1 = -0.2")
    W = intrinsic(1.0, 100.0, 100.0, 50.0, 40.0)
    yield Case(args=(np.array([[0.5, 0.0, 0.0]]), W, np.eye(3), T, np.array([-0.2, 0.0, 0.0, 0.0, 0.0])),
               note="principal point (50, 40)")
    yield Case(args=(np.array([[1.0, 0.0, 1.0]]), W, np.eye(3), T, np.array([-0.2, 0.0, 0.0, 0.0, 0.0])),
               note="the point (1, 0, 1) at depth 2")


def project_skew_cases(rng):
    W, R, T = _camera(rng, skew=rng.uniform(2.0, 20.0))
    yield Case(args=(points_in_front(rng, R, T, 6, spread=0.3 * T[2]), W, R, T, random_lens(rng)), note="a skew")


def project_skew_simple():
    W = intrinsic(1.0, 100.0, 100.0, 0.0, 0.0)
    W[0, 1] = 10.0
    yield Case(args=(np.array([[0.0, 0.5, 0.0]]), W, np.eye(3), np.array([0.0, 0.0, 1.0]), np.zeros(5)),
               note="skew 10, no distortion, the point (0, 0.5, 0) at depth 1")


def project_examples():
    T = np.array([0.0, 0.0, 1000.0])
    yield Case(args=(np.array([[300.0, 200.0, 0.0], [0.0, 0.0, 0.0]]), W_EXAMPLE, np.eye(3), T, K_EXAMPLE),
               note="the example camera and lens")


def project_distorted_pixels(correct):
    def project_distorted(X, W, R, T, k):
        p = correct(X, W, R, T, np.zeros(5))  # the ideal pixels, then distorted as if they were xn
        return correct(np.column_stack([p, np.ones(len(p))]), np.eye(3), np.eye(3), np.zeros(3), k)
    return project_distorted


def project_distorted_before_division(correct):
    def project_distorted(X, W, R, T, k):
        X = np.asarray(X, dtype=float).reshape(-1, 3)
        Xc = X @ np.asarray(R, dtype=float).T + np.asarray(T, dtype=float)
        # D applied to (xc, yc) in camera units, then divided by zc.
        xd = correct(np.column_stack([Xc[:, :2], np.ones(len(X))]), np.eye(3), np.eye(3), np.zeros(3), k)
        xd = xd / Xc[:, 2:]
        W = np.asarray(W, dtype=float)
        return np.column_stack([xd, np.ones(len(X))]) @ W[:2].T
    return project_distorted


def project_skew_ignored(correct):
    def project_distorted(X, W, R, T, k):
        W = np.array(W, dtype=float)
        W[0, 1] = 0.0
        return correct(X, W, R, T, k)
    return project_distorted


# ---------------------------------------------------------------------------------------------
# Task 3: undistort
# ---------------------------------------------------------------------------------------------


def _undistort(xd, k):
    return distortion.undistort(xd, k)


def undistort_cases(rng):
    for n in (1, 10):
        k = random_lens(rng, strength=0.15)
        yield Case(args=(distortion.distort(random_normalised(rng, n, reach=0.35), k), k))


def undistort_simple():
    yield Case(args=(np.array([[0.4, 0.0]]), np.array([-0.1, 0.0, 0.0, 0.0, 0.0])), note="k1 = -0.1 alone, xd = (0.4, 0)")
    yield Case(args=(np.array([[0.4, 0.3]]), np.array([0.1, 0.0, 0.0, 0.0, 0.0])), note="k1 = 0.1 alone, xd = (0.4, 0.3)")


def undistort_strong_cases(rng):
    k = np.array([-0.4, 0.15, 2e-3, -1e-3, -0.02])
    corners = np.array([[0.55, 0.45], [-0.5, 0.5], [0.6, -0.4], [-0.55, -0.45]]) * rng.uniform(0.95, 1.0, (4, 1))
    yield Case(args=(distortion.distort(corners, k), k), note="a strong barrel lens, towards the corners")


def undistort_strong_simple():
    yield Case(args=(np.array([[0.55, 0.0]]), np.array([-0.4, 0.0, 0.0, 0.0, 0.0])), note="k1 = -0.4, xd = (0.55, 0)")


def undistort_fold_cases(rng):
    k1 = rng.uniform(-0.35, -0.25)
    r_max = 2 / 3 * np.sqrt(-1 / (3 * k1))  # the largest distorted radius of r (1 + k1 r^2)
    yield Case(args=(np.array([[0.0, 0.1], [1.3 * r_max, 0.0]]), np.array([k1, 0.0, 0.0, 0.0, 0.0])),
               note="a point beyond the image of the fold")


def undistort_fold_simple():
    yield Case(args=(np.array([[0.9, 0.0]]), np.array([-0.3, 0.0, 0.0, 0.0, 0.0])), note="k1 = -0.3, xd = (0.9, 0)")


def undistort_examples():
    yield Case(args=(np.array([[0.55, 0.45]]), K_EXAMPLE), note="the example lens, near a corner")
    yield Case(args=(np.array([[0.9, 0.0]]), np.array([-0.3, 0.0, 0.0, 0.0, 0.0])),
               note="beyond the fold raises ValueError")


def undistort_five_fixed_point_steps(correct):
    def undistort(xd, k):
        correct(xd, k)  # the same check of the fold
        xd = np.asarray(xd, dtype=float).reshape(-1, 2)
        k1, k2, p1, p2, k3 = np.asarray(k, dtype=float)
        x, y = xd[:, 0].copy(), xd[:, 1].copy()
        for _ in range(5):  # cv2.undistortPoints at its default criteria
            r2 = x * x + y * y
            radial = 1 + k1 * r2 + k2 * r2**2 + k3 * r2**3
            dx, dy = 2 * p1 * x * y + p2 * (r2 + 2 * x * x), p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
            x, y = (xd[:, 0] - dx) / radial, (xd[:, 1] - dy) / radial
        return np.column_stack([x, y])
    return undistort


def undistort_one_step(correct):
    def undistort(xd, k):
        correct(xd, k)
        xd = np.asarray(xd, dtype=float).reshape(-1, 2)
        k1, k2, p1, p2, k3 = np.asarray(k, dtype=float)
        r2 = np.sum(xd * xd, axis=1, keepdims=True)
        return xd / (1 + k1 * r2 + k2 * r2**2 + k3 * r2**3)
    return undistort


def undistort_no_fold_check(correct):
    def undistort(xd, k):
        xd = np.asarray(xd, dtype=float).reshape(-1, 2)
        try:
            return correct(xd, k)
        except ValueError:
            return xd
    return undistort


# ---------------------------------------------------------------------------------------------
# Tasks 4 and 5: invert and compose poses
# ---------------------------------------------------------------------------------------------


def invert_cases(rng):
    for _ in range(3):
        yield Case(args=(_G(*random_pose(rng)),))


def invert_simple():
    yield Case(args=(_G(np.eye(3), np.array([1.0, 2.0, 3.0])),), note="R = I, T = (1, 2, 3)")
    Rz = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    yield Case(args=(_G(Rz, np.zeros(3)),), note="a quarter turn about z, T = 0")
    yield Case(args=(_G(Rz, np.array([1.0, 2.0, 3.0])),), note="a quarter turn about z, T = (1, 2, 3)")


def invert_examples():
    Rz = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    yield Case(args=(_G(Rz, np.array([1.0, 2.0, 3.0])),), note="a quarter turn about z, T = (1, 2, 3)")


def invert_rotation_only(correct):
    def invert_pose(G):
        G = np.asarray(G, dtype=float)
        out = np.array(correct(G))
        out[:3, 3] = G[:3, 3]
        return out
    return invert_pose


def invert_translation_not_rotated(correct):
    def invert_pose(G):
        G = np.asarray(G, dtype=float)
        out = np.array(correct(G))
        out[:3, 3] = -G[:3, 3]
        return out
    return invert_pose


def invert_transposed(correct):
    def invert_pose(G):
        correct(G)
        return np.asarray(G, dtype=float).T
    return invert_pose


def compose_cases(rng):
    for _ in range(3):
        yield Case(args=(_G(*random_pose(rng)), _G(*random_pose(rng))))


def compose_simple():
    Rz = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    yield Case(args=(_G(np.eye(3), np.array([1.0, 0, 0])), _G(np.eye(3), np.array([0.0, 2, 0]))), note="two shifts")
    yield Case(args=(_G(Rz, np.zeros(3)), _G(np.eye(3), np.array([1.0, 0, 0]))),
               note="a quarter turn about z after the shift (1, 0, 0)")


def compose_examples():
    Rz = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    yield Case(args=(_G(Rz, np.array([0.0, 0, 1])), _G(np.eye(3), np.array([1.0, 0, 0]))),
               note="G_ab: a quarter turn about z and up 1; G_bc: 1 along b's x")


def compose_reversed(correct):
    def compose_poses(G_ab, G_bc):
        return correct(G_bc, G_ab)
    return compose_poses


def compose_translations_added(correct):
    def compose_poses(G_ab, G_bc):
        out = np.array(correct(G_ab, G_bc))
        out[:3, 3] = np.asarray(G_ab, dtype=float)[:3, 3] + np.asarray(G_bc, dtype=float)[:3, 3]
        return out
    return compose_poses


# ---------------------------------------------------------------------------------------------
# Task 6: the depth of a point
# ---------------------------------------------------------------------------------------------


def depth_cases(rng):
    W, R, T = _camera(rng)
    yield Case(args=(W @ np.column_stack([R, T]), points_in_front(rng, R, T, 8)), note="P = W [R T]")


def depth_simple():
    yield Case(args=(np.hstack([np.eye(3), np.zeros((3, 1))]), np.array([[1.0, 2.0, 5.0]])), note="P = [I | 0]")
    yield Case(args=(W_EXAMPLE @ np.hstack([np.eye(3), [[0.0], [0.0], [10.0]]]), np.array([[1.0, 2.0, 5.0]])),
               note="the example W, T = (0, 0, 10)")


def depth_scaled_cases(rng):
    for scale in (-1.0, 3e-3, -250.0):
        W, R, T = _camera(rng)
        X = points_in_front(rng, R, T, 5)
        X[0] = 2 * (-R.T @ T) - X[0]  # one point behind the camera (reflected through the centre)
        yield Case(args=(scale * W @ np.column_stack([R, T]), X), note=f"P times {scale:g}, one point behind")


def depth_scaled_simple():
    P0 = np.hstack([np.eye(3), np.zeros((3, 1))])
    yield Case(args=(-P0, np.array([[1.0, 2.0, 5.0]])), note="P = -[I | 0]")
    yield Case(args=(2 * P0, np.array([[1.0, 2.0, 5.0]])), note="P = 2 [I | 0]")
    yield Case(args=(-2 * P0, np.array([[1.0, 2.0, -5.0]])), note="P = -2 [I | 0], a point behind")


def depth_examples():
    P = W_EXAMPLE @ np.hstack([np.eye(3), [[0.0], [0.0], [10.0]]])
    yield Case(args=(-0.5 * P, np.array([[1.0, 2.0, 5.0], [0.0, 0.0, -20.0]])),
               note="P = -0.5 W [I | (0, 0, 10)]: depths 15 and -10")


def depth_no_sign(correct):
    def depth(P, X):
        return np.asarray(correct(P, X)) * np.sign(np.linalg.det(np.asarray(P, dtype=float)[:, :3]))
    return depth


def depth_not_normalised(correct):
    def depth(P, X):
        return np.asarray(correct(P, X)) * np.linalg.norm(np.asarray(P, dtype=float)[2, :3])
    return depth


def depth_object_z(correct):
    def depth(P, X):
        correct(P, X)
        return np.asarray(X, dtype=float).reshape(-1, 3)[:, 2]
    return depth


# ---------------------------------------------------------------------------------------------
# Task 7: the plane of a line
# ---------------------------------------------------------------------------------------------


def _back_project_line(P, l):
    return finite.back_project_line(P, l)[0]


def line_cases(rng):
    for _ in range(3):
        W, R, T = _camera(rng)
        yield Case(args=(W @ np.column_stack([R, T]), np.append(rng.normal(size=2), rng.uniform(-500, 500))))


def line_simple():
    P0 = np.hstack([np.eye(3), np.zeros((3, 1))])
    yield Case(args=(P0, np.array([1.0, 0.0, 0.0])), note="P = [I | 0], the line c = 0")
    yield Case(args=(P0 + np.array([[0, 0, 0, 1.0], [0, 0, 0, 0], [0, 0, 0, 0]]), np.array([1.0, 0.0, -1.0])),
               note="the camera shifted by one along x, the line c = 1")


def line_examples():
    P = W_EXAMPLE @ np.hstack([np.eye(3), [[0.0], [0.0], [10.0]]])
    yield Case(args=(P, np.array([1.0, 0.0, -320.0])), note="the column c = 320 of the example camera")


def line_left_block_only(correct):
    def back_project_line(P, l):
        return np.asarray(P, dtype=float)[:, :3].T @ np.asarray(l, dtype=float)
    return back_project_line


def line_pseudo_inverse(correct):
    def back_project_line(P, l):
        return np.linalg.pinv(np.asarray(P, dtype=float)) @ np.asarray(l, dtype=float)
    return back_project_line


TASKS = [
    Task("distort", distortion.distort, [
        Group("random points and lenses", 1.5, distort_cases, distort_simple),
        Group("coefficients of the wrong length raise ValueError", 0.5, distort_bad_cases, distort_bad_simple),
    ], compare=close(rtol=1e-10, atol=1e-13), examples=distort_examples, misconceptions=[
        Misconception("the sign of k1", "Your points move the wrong way: with the factor 1 + k1 r^2, k1 < 0 "
                      "pulls points towards the centre (barrel) and k1 > 0 pushes them out (pincushion).", SIGN,
                      distort_k1_sign),
        Misconception("p1 and p2 swapped", "Your tangential terms use p2 where p1 belongs: xd gets 2 p1 x y + "
                      "p2 (r^2 + 2 x^2), yd gets p1 (r^2 + 2 y^2) + 2 p2 x y.", LENS, distort_p1_p2_swapped),
        Misconception("r for r squared", "Your radial factor is a polynomial in r: it is 1 + k1 r^2 + k2 r^4 + "
                      "k3 r^6, in even powers of the radius.", LENS, distort_r_not_squared),
        Misconception("OpenCV's order misread", "You read the coefficients as (k1, k2, k3, p1, p2): OpenCV's "
                      "order, used here, is (k1, k2, p1, p2, k3).", LENS, distort_order_misread),
    ]),
    Task("project_distorted", distortion.project_distorted, [
        Group("random cameras and lenses", 1.5, project_cases, project_simple),
        Group("a skewed W", 0.5, project_skew_cases, project_skew_simple),
    ], compare=close(rtol=1e-9, atol=1e-6), examples=project_examples, misconceptions=[
        Misconception("distortion applied to pixels", "Your distortion acts on pixel coordinates: it acts on "
                      "the normalised coordinates (xc / zc, yc / zc), before W turns them into pixels.",
                      NORMALISED, project_distorted_pixels),
        Misconception("distorted before the division by zc", "You distort (xc, yc) and then divide by zc: "
                      "divide first, xn = (xc / zc, yc / zc), then distort xn.", NORMALISED,
                      project_distorted_before_division),
        Misconception("the skew ignored", "Your pixels drop W[0, 1]: c = f sx xd + skew yd + c0 (OpenCV's "
                      "projectPoints ignores the skew; the task does not).", FINITE, project_skew_ignored),
    ]),
    Task("undistort", _undistort, [
        Group("moderate lenses", 1, undistort_cases, undistort_simple),
        Group("a strong lens, near the corners", 0.5, undistort_strong_cases, undistort_strong_simple),
        Group("beyond the fold raises ValueError", 0.5, undistort_fold_cases, undistort_fold_simple),
    ], compare=close(rtol=0, atol=1e-10), examples=undistort_examples, misconceptions=[
        Misconception("five fixed-point steps", "Your inverse stops early: five steps of xn <- (xd - tangential) "
                      "/ radial (what cv2.undistortPoints does by default) leave errors of 1e-5 near the corners "
                      "of a strong lens. Iterate Newton's method to |D(xn) - xd| <= 1e-12.", INVERSE,
                      undistort_five_fixed_point_steps),
        Misconception("one step", "You divide xd by the radial factor at xd itself: that is only the first "
                      "step of an iteration; the radial factor belongs to xn, which is not known yet.", INVERSE,
                      undistort_one_step),
        Misconception("no check of the fold", "A point beyond the image of the fold has no preimage that the "
                      "lens images: raise ValueError when Newton's iterate reaches det J <= 0.", FOLD,
                      undistort_no_fold_check),
    ]),
    Task("invert_pose", poses.invert_pose, [
        Group("random poses", 1.5, invert_cases, invert_simple),
    ], compare=close(rtol=1e-9, atol=1e-9), examples=invert_examples, misconceptions=[
        Misconception("the rotation inverted but not the translation", "Your inverse is [[R^T, T], [0, 1]]: "
                      "from Xc = R X + T, X = R^T Xc - R^T T, so the translation becomes -R^T T.", POSES,
                      invert_rotation_only),
        Misconception("-T not rotated", "Your translation is -T: undoing the rotation too, it is -R^T T.", C2W,
                      invert_translation_not_rotated),
        Misconception("the whole matrix transposed", "Your inverse is G^T: only the rotation block is "
                      "orthogonal, and G^T has T in its last row.", POSES, invert_transposed),
    ]),
    Task("compose_poses", poses.compose_poses, [
        Group("random chains of poses", 1, compose_cases, compose_simple),
    ], compare=close(rtol=1e-9, atol=1e-9), examples=compose_examples, misconceptions=[
        Misconception("the order reversed", "Your product is G_bc G_ab: a point of frame c is first expressed "
                      "in b (by G_bc) and then in a (by G_ab), so G_ac = G_ab G_bc.", POSES, compose_reversed),
        Misconception("translations added", "Your translation is T_ab + T_bc: T_bc is a vector of frame b and "
                      "must be turned into frame a first, R_ab T_bc + T_ab.", POSES, compose_translations_added),
    ]),
    Task("depth", finite.depth, [
        Group("P = W [R T]", 0.5, depth_cases, depth_simple),
        Group("P times any nonzero number, negative included", 1, depth_scaled_cases, depth_scaled_simple),
    ], compare=close(rtol=1e-9, atol=1e-6), examples=depth_examples, misconceptions=[
        Misconception("the sign of det M left out", "Your depth is w / |m3|: w changes sign with P, so for -P "
                      "every point would be behind; multiply by the sign of det M.", DEPTH, depth_no_sign),
        Misconception("not divided by |m3|", "Your depth grows with the scale of P: divide w by the length of "
                      "m3, the left part of P's last row.", DEPTH, depth_not_normalised),
        Misconception("the object's z", "Your depth is the point's own z: the depth is measured from the "
                      "camera, along its optical axis, not in the object frame.", DEPTH, depth_object_z),
    ]),
    Task("back_project_line", _back_project_line, [
        Group("random cameras and lines", 1, line_cases, line_simple),
    ], compare=compare_up_to_scale(rtol=1e-7, atol=1e-9), examples=line_examples, misconceptions=[
        Misconception("the left block only", "Your plane has three entries, the normal P[:, :3]^T l: the plane "
                      "of 3-D space is P^T l, four entries (n, d) with n . X + d = 0.", BACK, line_left_block_only),
        Misconception("the pseudo-inverse", "You applied P^+ to the line: P^+ maps an image point to a point of "
                      "its ray; a line goes back through P^T, pi = P^T l.", BACK, line_pseudo_inverse),
    ]),
]
