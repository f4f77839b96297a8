"""Hidden tests of exercise 2: frames and the collinearity equations."""

import numpy as np

from camtheory import frames
from camtheory.grading.cases import (
    points_at_depths,
    points_in_front,
    random_intrinsics,
    random_pose,
    rotation_about_z,
)
from camtheory.grading.spec import Case, Group, Task, close

EXERCISE = "ch2_frames"
TITLE = "Frames and the collinearity equations"


def object_to_camera_cases(rng):
    for n in (1, 10):
        R, T = random_pose(rng)
        yield Case(args=(rng.uniform(-500, 500, (n, 3)), R, T))
    R, T = random_pose(rng)
    yield Case(args=(rng.uniform(-500, 500, 3), R, T), note="a single point of shape (3,)")
    yield Case(args=(rng.uniform(-500, 500, (3, 3)), np.diag([1.0, 1.0, -1.0]) @ R, T),
               note="R is a reflection (det -1)")
    yield Case(args=(rng.uniform(-500, 500, (3, 3)), 2.0 * R, T), note="R is not orthonormal")


def _camera_points(rng, n, zc=None):
    zc = rng.uniform(100, 5000, n) if zc is None else np.asarray(zc, dtype=float)
    return np.column_stack([rng.uniform(-300, 300, zc.size), rng.uniform(-300, 300, zc.size), zc])


def camera_to_image_cases(rng):
    yield Case(args=(_camera_points(rng, 8), float(rng.uniform(4, 50))))
    yield Case(args=(_camera_points(rng, 1)[0], 8.0), note="a single point of shape (3,)")
    yield Case(args=(_camera_points(rng, 4), -8.0), note="negative f (inverted image)")
    yield Case(args=(_camera_points(rng, 5, zc=[500.0, -400.0, 900.0, -50.0, 20.0]), 12.0),
               note="points behind the camera")
    yield Case(args=(_camera_points(rng, 3, zc=[500.0, 0.0, 900.0]), 12.0), note="a point with zc = 0")
    yield Case(args=(_camera_points(rng, 3), 0.0), note="f = 0")


def _pixel_parameters(rng):
    return (float(rng.uniform(50, 200)), float(rng.uniform(50, 200)), float(rng.uniform(300, 700)),
            float(rng.uniform(200, 500)))


def image_to_pixel_cases(rng):
    yield Case(args=(rng.uniform(-3, 3, (9, 2)), *_pixel_parameters(rng)))
    yield Case(args=(rng.uniform(-3, 3, 2), *_pixel_parameters(rng)), note="a single point of shape (2,)")
    sx, sy, c0, r0 = _pixel_parameters(rng)
    yield Case(args=(rng.uniform(-3, 3, (3, 2)), -sx, sy, c0, r0), note="negative sx (mirrored columns)")
    yield Case(args=(rng.uniform(-3, 3, (3, 2)), 0.0, sy, c0, r0), note="sx = 0")
    yield Case(args=(rng.uniform(-3, 3, (3, 2)), sx, 0.0, c0, r0), note="sy = 0")


def pixel_to_image_cases(rng):
    yield Case(args=(rng.uniform(0, 1000, (9, 2)), *_pixel_parameters(rng)))
    yield Case(args=(rng.uniform(0, 1000, 2), *_pixel_parameters(rng)), note="a single pixel of shape (2,)")
    sx, sy, c0, r0 = _pixel_parameters(rng)
    yield Case(args=(rng.uniform(0, 1000, (3, 2)), sx, 0.0, c0, r0), note="sy = 0")


def collinearity_cases(rng):
    for n in (1, 12):
        R, T = random_pose(rng)
        yield Case(args=(points_in_front(rng, R, T, n), *random_intrinsics(rng), R, T))
    R, T = random_pose(rng)
    yield Case(args=(points_in_front(rng, R, T, 1)[0], *random_intrinsics(rng), R, T),
               note="a single point of shape (3,)")
    X = points_at_depths(rng, R, T, [3000.0, -2000.0, 1500.0, -10.0])
    yield Case(args=(X, *random_intrinsics(rng), R, T), note="points behind the camera")
    # A rotation about z keeps r3 = (0, 0, 1) exactly, so the depth z + tz is exactly zero.
    Rz = rotation_about_z(float(rng.uniform(-np.pi, np.pi)))
    T = np.array([10.0, -20.0, 1000.0])
    X = np.array([[1.0, 2.0, 500.0], [3.0, 4.0, -1000.0], [5.0, 6.0, 200.0]])
    yield Case(args=(X, *random_intrinsics(rng), Rz, T), note="a point on the camera plane (zero depth)")


TASKS = [
    Task("object_to_camera", frames.object_to_camera,
         [Group("all checks", 2, object_to_camera_cases)]),
    Task("camera_to_image", frames.camera_to_image,
         [Group("all checks", 1, camera_to_image_cases)], warns=True),
    Task("image_to_pixel", frames.image_to_pixel,
         [Group("all checks", 1, image_to_pixel_cases)]),
    Task("pixel_to_image", frames.pixel_to_image,
         [Group("all checks", 1, pixel_to_image_cases)]),
    Task("collinearity", frames.collinearity,
         [Group("all checks", 3, collinearity_cases)], compare=close(rtol=1e-9, atol=1e-6), warns=True),
]
