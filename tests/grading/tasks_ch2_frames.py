"""Hidden tests of exercise 2: frames and the collinearity equations."""

import numpy as np

from camtheory import frames
from .cases import (
    QUARTER_XZ,
    QUARTER_Z,
    points_at_depths,
    points_in_front,
    random_intrinsics,
    random_pose,
    rotation_about_z,
)
from camtheory.grading.spec import Case, Group, Misconception, Section, Task, close

EXERCISE = "ch2_frames"
TITLE = "Frames and the collinearity equations"

POSE = Section("02_frames", "sec-frames-rotation", "From the object frame to the camera frame")
ROTATION = Section("06_rotations", "sec-rotation-matrix", "What makes a matrix a rotation")
IMAGE_PLANE = Section("02_frames", "sec-frames-image-plane", "From the camera frame to the image plane")
VIRTUAL = Section("01_pinhole", "sec-virtual-pinhole", "The computer-vision model: the image plane in front")
PIXELS = Section("02_frames", "sec-frames-pixels", "From the image plane to pixels")
COLLINEARITY = Section("02_frames", "sec-collinearity", "The collinearity equations")

#: A shear with determinant 1: not a rotation, although det R = 1.
SHEAR = np.array([[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
X_SIMPLE = np.array([[1.0, 2.0, 3.0]])
T_SIMPLE = np.array([10.0, 20.0, 30.0])


# ---------------------------------------------------------------------------------------------
# Task 1: object frame to camera frame
# ---------------------------------------------------------------------------------------------


def pose_cases(rng):
    for n in (1, 10):
        R, T = random_pose(rng)
        yield Case(args=(rng.uniform(-500, 500, (n, 3)), R, T))
    R, T = random_pose(rng)
    yield Case(args=(rng.uniform(-500, 500, 3), R, T), note="a single point of shape (3,)")


def pose_simple():
    yield Case(args=(X_SIMPLE, np.eye(3), np.zeros(3)), note="R = I, T = 0")
    yield Case(args=(X_SIMPLE, np.eye(3), T_SIMPLE), note="R = I")
    yield Case(args=(X_SIMPLE, QUARTER_Z, np.zeros(3)), note="a quarter turn about z, T = 0")
    yield Case(args=(X_SIMPLE, QUARTER_Z, T_SIMPLE), note="a quarter turn about z")
    yield Case(args=(X_SIMPLE, QUARTER_XZ, T_SIMPLE), note="quarter turns about z and x")


def not_rotation_cases(rng):
    R, T = random_pose(rng)
    yield Case(args=(rng.uniform(-500, 500, (3, 3)), np.diag([1.0, 1.0, -1.0]) @ R, T),
               note="R is a reflection (det -1)")
    yield Case(args=(rng.uniform(-500, 500, (3, 3)), 2.0 * R, T), note="R is not orthonormal")
    yield Case(args=(rng.uniform(-500, 500, (3, 3)), R @ SHEAR, T), note="R is not orthonormal, but det R = 1")


def not_rotation_simple():
    yield Case(args=(X_SIMPLE, np.diag([1.0, 1.0, -1.0]), T_SIMPLE), note="a mirror: R = diag(1, 1, -1)")
    yield Case(args=(X_SIMPLE, SHEAR, T_SIMPLE), note="a shear with det R = 1")
    yield Case(args=(X_SIMPLE, 2.0 * np.eye(3), T_SIMPLE), note="R = 2 I")


def pose_examples():
    yield Case(args=(np.array([100.0, 50.0, 0.0]), QUARTER_Z, np.array([0.0, 0.0, 1000.0])),
               note="a quarter turn about z")
    yield Case(args=(np.array([100.0, 50.0, 0.0]), np.diag([1.0, 1.0, -1.0]), np.array([0.0, 0.0, 1000.0])),
               note="a reflection raises ValueError")


def pose_R_transposed(correct):
    def object_to_camera(X, R, T):
        return correct(X, np.transpose(R), T)
    return object_to_camera


def pose_inverse(correct):
    def object_to_camera(X, R, T):
        correct(X, R, T)  # the same check of R
        X = np.asarray(X, dtype=float).reshape(-1, 3)
        return (X - np.asarray(T, dtype=float)) @ np.asarray(R, dtype=float)
    return object_to_camera


def pose_translate_first(correct):
    def object_to_camera(X, R, T):
        correct(X, R, T)  # the same check of R
        X = np.asarray(X, dtype=float).reshape(-1, 3)
        return (X + np.asarray(T, dtype=float)) @ np.asarray(R, dtype=float).T
    return object_to_camera


def pose_reflection_accepted(correct):
    def object_to_camera(X, R, T):
        Rm = np.asarray(R, dtype=float)
        if np.abs(Rm.T @ Rm - np.eye(3)).max() <= 1e-6 and np.linalg.det(Rm) < 0:
            return np.asarray(X, dtype=float).reshape(-1, 3) @ Rm.T + np.asarray(T, dtype=float)
        return correct(X, R, T)
    return object_to_camera


def pose_det_only(correct):
    def object_to_camera(X, R, T):
        Rm = np.asarray(R, dtype=float)
        if abs(np.linalg.det(Rm) - 1) <= 1e-6 and np.abs(Rm.T @ Rm - np.eye(3)).max() > 1e-6:
            return np.asarray(X, dtype=float).reshape(-1, 3) @ Rm.T + np.asarray(T, dtype=float)
        return correct(X, R, T)
    return object_to_camera


def pose_no_check(correct):
    def object_to_camera(X, R, T):
        X = np.asarray(X, dtype=float).reshape(-1, 3)
        return X @ np.asarray(R, dtype=float).T + np.asarray(T, dtype=float)
    return object_to_camera


# ---------------------------------------------------------------------------------------------
# Task 2: camera frame to image plane
# ---------------------------------------------------------------------------------------------


def _camera_points(rng, n, zc=None):
    zc = rng.uniform(100, 5000, n) if zc is None else np.asarray(zc, dtype=float)
    return np.column_stack([rng.uniform(-300, 300, zc.size), rng.uniform(-300, 300, zc.size), zc])


def image_front_cases(rng):
    yield Case(args=(_camera_points(rng, 8), float(rng.uniform(4, 50))))
    yield Case(args=(_camera_points(rng, 1)[0], 8.0), note="a single point of shape (3,)")
    yield Case(args=(_camera_points(rng, 4), -8.0), note="negative f (inverted image)")


def image_front_simple():
    yield Case(args=(np.array([[1.0, 2.0, 1.0]]), 1.0), note="f = 1, zc = 1")
    yield Case(args=(np.array([[2.0, 4.0, 2.0]]), 1.0), note="f = 1, zc = 2")
    yield Case(args=(np.array([[2.0, 4.0, 2.0]]), -1.0), note="f = -1")


def image_behind_cases(rng):
    yield Case(args=(_camera_points(rng, 5, zc=[500.0, -400.0, 900.0, -50.0, 20.0]), 12.0),
               note="points behind the camera")


def image_behind_simple():
    yield Case(args=(np.array([[1.0, 2.0, -1.0]]), 1.0), note="f = 1, zc = -1")


def image_bad_cases(rng):
    yield Case(args=(_camera_points(rng, 3, zc=[500.0, 0.0, 900.0]), 12.0), note="a point with zc = 0")
    yield Case(args=(_camera_points(rng, 3), 0.0), note="f = 0")


def image_bad_simple():
    yield Case(args=(np.array([[1.0, 2.0, 0.0]]), 1.0), note="zc = 0")
    yield Case(args=(np.array([[1.0, 2.0, 1.0]]), 0.0), note="f = 0")


def image_examples():
    yield Case(args=(np.array([[-50.0, 100.0, 1000.0]]), 10.0))
    yield Case(args=(np.array([[-50.0, 100.0, 0.0]]), 10.0), note="zc = 0 raises ValueError")


def image_physical_sign(correct):
    def camera_to_image(Xc, f):
        return -np.asarray(correct(Xc, f))
    return camera_to_image


def image_no_division(correct):
    def camera_to_image(Xc, f):
        U = np.asarray(correct(Xc, f))
        return U * np.asarray(Xc, dtype=float).reshape(-1, 3)[:, 2:]
    return camera_to_image


def image_no_warning(correct):
    def camera_to_image(Xc, f):
        X = np.asarray(Xc, dtype=float).reshape(-1, 3)
        if f != 0 and np.all(X[:, 2] != 0) and np.any(X[:, 2] < 0):
            return f * X[:, :2] / X[:, 2:]
        return correct(Xc, f)
    return camera_to_image


def image_negative_f_refused(correct):
    def camera_to_image(Xc, f):
        if f < 0:
            raise ValueError("f must be positive")
        return correct(Xc, f)
    return camera_to_image


def image_no_zero_check(correct):
    def camera_to_image(Xc, f):
        X = np.asarray(Xc, dtype=float).reshape(-1, 3)
        if f == 0 or np.all(X[:, 2] != 0):
            return correct(Xc, f)
        with np.errstate(divide="ignore", invalid="ignore"):
            return f * X[:, :2] / X[:, 2:]
    return camera_to_image


def image_no_checks(correct):
    def camera_to_image(Xc, f):
        X = np.asarray(Xc, dtype=float).reshape(-1, 3)
        with np.errstate(divide="ignore", invalid="ignore"):
            return f * X[:, :2] / X[:, 2:]
    return camera_to_image


# ---------------------------------------------------------------------------------------------
# Tasks 3 and 4: image plane to pixels and back
# ---------------------------------------------------------------------------------------------


def _pixel_parameters(rng):
    return (float(rng.uniform(50, 200)), float(rng.uniform(50, 200)), float(rng.uniform(300, 700)),
            float(rng.uniform(200, 500)))


def to_pixel_cases(rng):
    yield Case(args=(rng.uniform(-3, 3, (9, 2)), *_pixel_parameters(rng)))
    yield Case(args=(rng.uniform(-3, 3, 2), *_pixel_parameters(rng)), note="a single point of shape (2,)")
    sx, sy, c0, r0 = _pixel_parameters(rng)
    yield Case(args=(rng.uniform(-3, 3, (3, 2)), -sx, sy, c0, r0), note="negative sx (mirrored columns)")


def to_pixel_simple():
    yield Case(args=(np.array([[1.0, 2.0]]), 1.0, 1.0, 0.0, 0.0), note="unit scales, principal point (0, 0)")
    yield Case(args=(np.array([[1.0, 2.0]]), 2.0, 3.0, 0.0, 0.0), note="sx = 2, sy = 3")
    yield Case(args=(np.array([[1.0, 2.0]]), 2.0, 3.0, 5.0, 7.0), note="sx = 2, sy = 3, principal point (5, 7)")


def scale_bad_cases(rng, points):
    sx, sy, c0, r0 = _pixel_parameters(rng)
    yield Case(args=(points, 0.0, sy, c0, r0), note="sx = 0")
    yield Case(args=(points, sx, 0.0, c0, r0), note="sy = 0")


def to_pixel_bad_cases(rng):
    yield from scale_bad_cases(rng, rng.uniform(-3, 3, (3, 2)))


def to_pixel_bad_simple():
    yield Case(args=(np.array([[1.0, 2.0]]), 0.0, 1.0, 0.0, 0.0), note="sx = 0")
    yield Case(args=(np.array([[1.0, 2.0]]), 1.0, 0.0, 0.0, 0.0), note="sy = 0")


def to_pixel_examples():
    yield Case(args=(np.array([-0.5, 1.0]), 100.0, 120.0, 320.0, 240.0), note="sx != sy")
    yield Case(args=(np.array([-0.5, 1.0]), 0.0, 120.0, 320.0, 240.0), note="sx = 0 raises ValueError")


def to_pixel_sx_sy_swapped(correct):
    def image_to_pixel(U, sx, sy, c0, r0):
        return correct(U, sy, sx, c0, r0)
    return image_to_pixel


def to_pixel_rc_swapped(correct):
    def image_to_pixel(U, sx, sy, c0, r0):
        return np.asarray(correct(U, sx, sy, c0, r0))[:, ::-1]
    return image_to_pixel


def to_pixel_principal_point_scaled(correct):
    def image_to_pixel(U, sx, sy, c0, r0):
        p = np.asarray(correct(U, sx, sy, c0, r0))
        return p + np.array([(sx - 1) * c0, (sy - 1) * r0])
    return image_to_pixel


def to_pixel_divided(correct):
    def image_to_pixel(U, sx, sy, c0, r0):
        correct(U, sx, sy, c0, r0)  # the same input checks
        return np.asarray(U, dtype=float).reshape(-1, 2) / np.array([sx, sy]) + np.array([c0, r0])
    return image_to_pixel


def to_pixel_no_check(correct):
    def image_to_pixel(U, sx, sy, c0, r0):
        return np.asarray(U, dtype=float).reshape(-1, 2) * np.array([sx, sy]) + np.array([c0, r0])
    return image_to_pixel


def to_image_cases(rng):
    yield Case(args=(rng.uniform(0, 1000, (9, 2)), *_pixel_parameters(rng)))
    yield Case(args=(rng.uniform(0, 1000, 2), *_pixel_parameters(rng)), note="a single pixel of shape (2,)")


def to_image_simple():
    yield Case(args=(np.array([[1.0, 2.0]]), 1.0, 1.0, 0.0, 0.0), note="unit scales, principal point (0, 0)")
    yield Case(args=(np.array([[6.0, 12.0]]), 2.0, 3.0, 0.0, 0.0), note="sx = 2, sy = 3")
    yield Case(args=(np.array([[7.0, 13.0]]), 2.0, 3.0, 5.0, 7.0), note="sx = 2, sy = 3, principal point (5, 7)")


def to_image_bad_cases(rng):
    yield from scale_bad_cases(rng, rng.uniform(0, 1000, (3, 2)))


def to_image_examples():
    yield Case(args=(np.array([[270.0, 360.0]]), 100.0, 120.0, 320.0, 240.0), note="sx != sy")
    yield Case(args=(np.array([[270.0, 360.0]]), 100.0, 0.0, 320.0, 240.0), note="sy = 0 raises ValueError")


def to_image_sx_sy_swapped(correct):
    def pixel_to_image(p, sx, sy, c0, r0):
        return correct(p, sy, sx, c0, r0)
    return pixel_to_image


def to_image_read_as_rc(correct):
    def pixel_to_image(p, sx, sy, c0, r0):
        return correct(np.asarray(p, dtype=float).reshape(-1, 2)[:, ::-1], sx, sy, c0, r0)
    return pixel_to_image


def to_image_principal_point_after(correct):
    def pixel_to_image(p, sx, sy, c0, r0):
        correct(p, sx, sy, c0, r0)  # the same input checks
        return np.asarray(p, dtype=float).reshape(-1, 2) / np.array([sx, sy]) - np.array([c0, r0])
    return pixel_to_image


def to_image_multiplied(correct):
    def pixel_to_image(p, sx, sy, c0, r0):
        correct(p, sx, sy, c0, r0)  # the same input checks
        return (np.asarray(p, dtype=float).reshape(-1, 2) - np.array([c0, r0])) * np.array([sx, sy])
    return pixel_to_image


def to_image_no_check(correct):
    def pixel_to_image(p, sx, sy, c0, r0):
        with np.errstate(divide="ignore", invalid="ignore"):
            return (np.asarray(p, dtype=float).reshape(-1, 2) - np.array([c0, r0])) / np.array([sx, sy])
    return pixel_to_image


# ---------------------------------------------------------------------------------------------
# Task 5: the collinearity equations
# ---------------------------------------------------------------------------------------------

UNIT = (1.0, 1.0, 1.0, 0.0, 0.0)  # f, sx, sy, c0, r0
PIXEL_GRID = (1.0, 2.0, 3.0, 5.0, 7.0)
T_UNIT = np.array([0.0, 0.0, 1.0])


def collinearity_front_cases(rng):
    for n in (1, 12):
        R, T = random_pose(rng)
        yield Case(args=(points_in_front(rng, R, T, n), *random_intrinsics(rng), R, T))
    R, T = random_pose(rng)
    yield Case(args=(points_in_front(rng, R, T, 1)[0], *random_intrinsics(rng), R, T),
               note="a single point of shape (3,)")


def collinearity_front_simple():
    yield Case(args=(np.array([[1.0, 2.0, 0.0]]), *UNIT, np.eye(3), T_UNIT),
               note="f = 1, unit pixels, R = I, depth 1")
    yield Case(args=(np.array([[2.0, 4.0, 1.0]]), *UNIT, np.eye(3), T_UNIT), note="f = 1, unit pixels, depth 2")
    yield Case(args=(np.array([[1.0, 2.0, 0.0]]), *PIXEL_GRID, np.eye(3), T_UNIT),
               note="sx = 2, sy = 3, principal point (5, 7), R = I")
    yield Case(args=(np.array([[1.0, 2.0, 0.0]]), *PIXEL_GRID, QUARTER_Z, T_UNIT), note="a quarter turn about z")
    yield Case(args=(np.array([[1.0, 2.0, 0.0]]), *PIXEL_GRID, QUARTER_XZ, T_UNIT),
               note="quarter turns about z and x")


def collinearity_behind_cases(rng):
    R, T = random_pose(rng)
    X = points_at_depths(rng, R, T, [3000.0, -2000.0, 1500.0, -10.0])
    yield Case(args=(X, *random_intrinsics(rng), R, T), note="points behind the camera")


def collinearity_behind_simple():
    yield Case(args=(np.array([[1.0, 2.0, -2.0]]), *UNIT, np.eye(3), T_UNIT), note="R = I, depth -1")
    yield Case(args=(np.array([[1.0, 2.0, -2.0]]), *PIXEL_GRID, QUARTER_Z, T_UNIT),
               note="a quarter turn about z, depth -1")


def collinearity_plane_cases(rng):
    # A rotation about z keeps r3 = (0, 0, 1) exactly, so the depth z + tz is exactly zero.
    Rz = rotation_about_z(float(rng.uniform(-np.pi, np.pi)))
    T = np.array([10.0, -20.0, 1000.0])
    X = np.array([[1.0, 2.0, 500.0], [3.0, 4.0, -1000.0], [5.0, 6.0, 200.0]])
    yield Case(args=(X, *random_intrinsics(rng), Rz, T), note="a point on the camera plane (zero depth)")


def collinearity_plane_simple():
    yield Case(args=(np.array([[1.0, 2.0, -1.0]]), *UNIT, np.eye(3), T_UNIT), note="R = I, depth 0")


def collinearity_examples():
    yield Case(args=(np.array([100.0, 50.0, 0.0]), 10.0, 100.0, 120.0, 320.0, 240.0, QUARTER_Z,
                     np.array([0.0, 0.0, 1000.0])), note="a quarter turn about z, sx != sy")
    yield Case(args=(np.array([100.0, 50.0, -1000.0]), 10.0, 100.0, 120.0, 320.0, 240.0, QUARTER_Z,
                     np.array([0.0, 0.0, 1000.0])), note="zero depth raises ValueError")


def collinearity_R_transposed(correct):
    def collinearity(X, f, sx, sy, c0, r0, R, T):
        return correct(X, f, sx, sy, c0, r0, np.transpose(R), T)
    return collinearity


def collinearity_no_division(correct):
    def collinearity(X, f, sx, sy, c0, r0, R, T):
        correct(X, f, sx, sy, c0, r0, R, T)  # the same checks and warnings
        Xc = np.asarray(X, dtype=float).reshape(-1, 3) @ np.asarray(R, dtype=float).T + np.asarray(T, dtype=float)
        return np.column_stack([sx * f * Xc[:, 0] + c0, sy * f * Xc[:, 1] + r0])
    return collinearity


def collinearity_sx_sy_swapped(correct):
    def collinearity(X, f, sx, sy, c0, r0, R, T):
        return correct(X, f, sy, sx, c0, r0, R, T)
    return collinearity


def collinearity_principal_point_scaled(correct):
    def collinearity(X, f, sx, sy, c0, r0, R, T):
        p = np.asarray(correct(X, f, sx, sy, c0, r0, R, T))
        return p + np.array([(sx - 1) * c0, (sy - 1) * r0])
    return collinearity


def collinearity_physical_sign(correct):
    def collinearity(X, f, sx, sy, c0, r0, R, T):
        return correct(X, -f, sx, sy, c0, r0, R, T)
    return collinearity


def collinearity_no_warning(correct):
    def collinearity(X, f, sx, sy, c0, r0, R, T):
        X = np.asarray(X, dtype=float).reshape(-1, 3)
        R, T = np.asarray(R, dtype=float), np.asarray(T, dtype=float)
        Xc = X @ R.T + T
        if np.all(Xc[:, 2] != 0) and np.any(Xc[:, 2] < 0):
            return np.column_stack([sx * f * Xc[:, 0] / Xc[:, 2] + c0, sy * f * Xc[:, 1] / Xc[:, 2] + r0])
        return correct(X, f, sx, sy, c0, r0, R, T)
    return collinearity


def collinearity_no_zero_check(correct):
    def collinearity(X, f, sx, sy, c0, r0, R, T):
        X = np.asarray(X, dtype=float).reshape(-1, 3)
        R, T = np.asarray(R, dtype=float), np.asarray(T, dtype=float)
        Xc = X @ R.T + T
        if np.all(Xc[:, 2] != 0):
            return correct(X, f, sx, sy, c0, r0, R, T)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.column_stack([sx * f * Xc[:, 0] / Xc[:, 2] + c0, sy * f * Xc[:, 1] / Xc[:, 2] + r0])
    return collinearity


TASKS = [
    Task("object_to_camera", frames.object_to_camera, [
        Group("random poses", 1.5, pose_cases, pose_simple),
        Group("R not a rotation raises ValueError", 0.5, not_rotation_cases, not_rotation_simple),
    ], examples=pose_examples, misconceptions=[
        Misconception("R transposed", "Your points are what R^T gives in place of R (X @ R where X @ R.T "
                      "belongs, or the columns of R where its rows belong): x_c = r1 X + t_x uses the first row.",
                      POSE, pose_R_transposed),
        Misconception("the inverse pose", "Your points are R^T (X - T), which takes camera coordinates back to "
                      "the object frame; the pose maps object to camera: X_c = R X + T.", POSE, pose_inverse),
        Misconception("translation before rotation", "Your points are R (X + T): T is added after the "
                      "rotation, X_c = R X + T, since T is the object's origin in camera coordinates.", POSE,
                      pose_translate_first),
        Misconception("a reflection accepted", "A matrix with R^T R = I and det R = -1 is a reflection, not a "
                      "rotation: check det R > 0 as well and raise ValueError.", ROTATION,
                      pose_reflection_accepted),
        Misconception("only the determinant checked", "A matrix with det R = 1 can still shear or stretch: "
                      "check R^T R = I as well (to within 1e-6) and raise ValueError.", ROTATION, pose_det_only),
        Misconception("no check that R is a rotation", "Your function accepts any 3x3 matrix: raise ValueError "
                      "unless R^T R = I (to within 1e-6) and det R > 0.", ROTATION, pose_no_check),
    ]),
    Task("camera_to_image", frames.camera_to_image, [
        Group("points in front of the camera", 0.5, image_front_cases, image_front_simple),
        Group("points behind the camera: projected, with a warning", 0.25, image_behind_cases,
              image_behind_simple),
        Group("f = 0 or zc = 0 raises ValueError", 0.25, image_bad_cases, image_bad_simple),
    ], warns=True, examples=image_examples, misconceptions=[
        Misconception("the physical plane's sign", "Your image is -f (xc, yc) / zc, the inverted image of the "
                      "physical plane behind the centre; this image plane is in front: u = f xc / zc.", VIRTUAL,
                      image_physical_sign),
        Misconception("no division by zc", "Your image is f (xc, yc), the same for every depth: perspective "
                      "divides by the point's own depth, u = f xc / zc.", IMAGE_PLANE, image_no_division),
        Misconception("no warning for points behind the camera", "Your values are right, but a point with "
                      "zc < 0 must also be announced with warnings.warn(...): no real camera sees it.",
                      IMAGE_PLANE, image_no_warning),
        Misconception("negative f refused", "Here f only has to be nonzero: a negative f is an image plane "
                      "behind the centre (an inverted image), so project with it instead of raising.",
                      IMAGE_PLANE, image_negative_f_refused),
        Misconception("no check of zc = 0", "A point with zc = 0 lies on the camera plane and has its image at "
                      "infinity: raise ValueError instead of returning inf or nan.", IMAGE_PLANE,
                      image_no_zero_check),
        Misconception("no input checks or warnings", "Your function returns numbers for f = 0 and zc = 0 "
                      "and stays silent for zc < 0: raise ValueError for the first two and warn for the third.",
                      IMAGE_PLANE, image_no_checks),
    ]),
    Task("image_to_pixel", frames.image_to_pixel, [
        Group("random image points", 0.75, to_pixel_cases, to_pixel_simple),
        Group("sx = 0 or sy = 0 raises ValueError", 0.25, to_pixel_bad_cases, to_pixel_bad_simple),
    ], examples=to_pixel_examples, misconceptions=[
        Misconception("sx and sy swapped", "Your columns are scaled by sy and your rows by sx: the column c "
                      "goes with u and sx, the row r with v and sy.", PIXELS, to_pixel_sx_sy_swapped),
        Misconception("(r, c) for (c, r)", "Your pixels come out as (row, column); the book's pixel is "
                      "p = (c, r), column first.", PIXELS, to_pixel_rc_swapped),
        Misconception("principal point added before scaling", "Your pixels are sx (u + c0): the principal "
                      "point is already in pixels, so it is added after the scaling, c = sx u + c0.", PIXELS,
                      to_pixel_principal_point_scaled),
        Misconception("divided by the scale", "Your pixels are u / sx + c0; sx counts pixels per unit length, "
                      "so lengths are multiplied by it: c = sx u + c0.", PIXELS, to_pixel_divided),
        Misconception("no check of sx, sy = 0", "A zero scale sends every point to one column or row of "
                      "pixels, which no sensor does: raise ValueError.", PIXELS, to_pixel_no_check),
    ]),
    Task("pixel_to_image", frames.pixel_to_image, [
        Group("random pixels", 0.75, to_image_cases, to_image_simple),
        Group("sx = 0 or sy = 0 raises ValueError", 0.25, to_image_bad_cases, to_pixel_bad_simple),
    ], examples=to_image_examples, misconceptions=[
        Misconception("sx and sy swapped", "Your u is divided by sy and your v by sx: u = (c - c0) / sx goes "
                      "with the column, v = (r - r0) / sy with the row.", PIXELS, to_image_sx_sy_swapped),
        Misconception("pixel read as (r, c)", "Your function reads each pixel as (row, column); the book's "
                      "pixel is p = (c, r), column first.", PIXELS, to_image_read_as_rc),
        Misconception("principal point subtracted after dividing", "Your u is c / sx - c0: undo the steps of "
                      "c = sx u + c0 in reverse order, first subtract c0, then divide by sx.", PIXELS,
                      to_image_principal_point_after),
        Misconception("multiplied by the scale", "Your u is (c - c0) sx; going back from pixels to lengths "
                      "divides by the pixels per unit length: u = (c - c0) / sx.", PIXELS, to_image_multiplied),
        Misconception("no check of sx, sy = 0", "With a zero scale the division has no answer: raise "
                      "ValueError instead of returning inf or nan.", PIXELS, to_image_no_check),
    ]),
    Task("collinearity", frames.collinearity, [
        Group("points in front of the camera", 2, collinearity_front_cases, collinearity_front_simple),
        Group("points behind the camera: projected, with a warning", 0.5, collinearity_behind_cases,
              collinearity_behind_simple),
        Group("a point on the camera plane raises ValueError", 0.5, collinearity_plane_cases,
              collinearity_plane_simple),
    ], compare=close(rtol=1e-9, atol=1e-6), warns=True, examples=collinearity_examples, misconceptions=[
        Misconception("R transposed", "Your pixels are what R^T gives in place of R: the numerators and the "
                      "depth use the rows of R, r11 x + r12 y + r13 z, not its columns.", COLLINEARITY,
                      collinearity_R_transposed),
        Misconception("no division by the depth", "Your pixels are sx f (r1 X + tx) + c0 without the division "
                      "by the depth r31 x + r32 y + r33 z + tz that both equations share.", COLLINEARITY,
                      collinearity_no_division),
        Misconception("sx and sy swapped", "Your column is scaled by sy and your row by sx: c goes with sx, "
                      "r with sy.", PIXELS, collinearity_sx_sy_swapped),
        Misconception("principal point added before scaling", "Your pixels are sx (f xc / zc + c0): the "
                      "principal point is added after the scaling, c = sx f xc / zc + c0.", PIXELS,
                      collinearity_principal_point_scaled),
        Misconception("the physical plane's sign", "Your image is inverted about the principal point, as with "
                      "-f: the image plane of these equations is in front of the centre, c = + sx f xc / zc + c0.",
                      VIRTUAL, collinearity_physical_sign),
        Misconception("no warning for points behind the camera", "Your values are right, but points with a "
                      "negative depth must also be announced with warnings.warn(...).", IMAGE_PLANE,
                      collinearity_no_warning),
        Misconception("no check of zero depth", "A point with depth r31 x + r32 y + r33 z + tz = 0 lies on the "
                      "camera plane and has no pixel: raise ValueError instead of returning inf or nan.",
                      COLLINEARITY, collinearity_no_zero_check),
    ]),
]
