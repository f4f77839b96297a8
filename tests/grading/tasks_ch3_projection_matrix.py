"""Hidden tests of exercise 3: homogeneous coordinates, W, M, P = W M, and back."""

import numpy as np

from camtheory import camera
from camtheory.grading.cases import intrinsic, points_at_depths, points_in_front, random_intrinsics, random_pose
from camtheory.grading.spec import Case, Group, Task, close

EXERCISE = "ch3_projection_matrix"
TITLE = "Homogeneous coordinates and P = W M"


def intrinsic_cases(rng):
    for _ in range(3):
        yield Case(args=random_intrinsics(rng))
    f, sx, sy, c0, r0 = random_intrinsics(rng)
    yield Case(args=(-f, sx, sy, c0, r0), note="negative f")
    yield Case(args=(0.0, sx, sy, c0, r0), note="f = 0")
    yield Case(args=(f, sx, 0.0, c0, r0), note="sy = 0")


def exterior_cases(rng):
    for _ in range(3):
        yield Case(args=random_pose(rng))
    R, T = random_pose(rng)
    yield Case(args=(R @ np.diag([1.0, -1.0, 1.0]), T), note="R is a reflection")
    yield Case(args=(R + 0.01, T), note="R is not orthonormal")


def projection_cases(rng):
    for _ in range(4):
        yield Case(args=(*random_intrinsics(rng), *random_pose(rng)))


def _P(rng, scale=1.0):
    R, T = random_pose(rng)
    return scale * intrinsic(*random_intrinsics(rng)) @ np.hstack([R, T[:, None]]), R, T


def project_cases(rng):
    for n in (1, 15):
        P, R, T = _P(rng)
        yield Case(args=(P, points_in_front(rng, R, T, n)))
    P, R, T = _P(rng, scale=-0.01)
    yield Case(args=(P, points_in_front(rng, R, T, 4)), note="P times a negative number: every lambda < 0")
    P, R, T = _P(rng)
    yield Case(args=(P, points_in_front(rng, R, T, 1)[0]), note="a single point of shape (3,)")
    yield Case(args=(P, points_at_depths(rng, R, T, [4000.0, -3000.0, 200.0])), note="a point behind the camera")
    # Last row (0, 0, 1, -500): the point with z = 500 has lambda exactly 0.
    P0 = np.array([[800.0, 0.0, 320.0, 100.0], [0.0, 800.0, 240.0, 50.0], [0.0, 0.0, 1.0, -500.0]])
    X0 = np.array([[10.0, 20.0, 900.0], [30.0, 40.0, 500.0]])
    yield Case(args=(P0, X0), note="a point with lambda = 0")


def decompose_cases(rng):
    for scale in (1.0, 3.7e-4, 250.0, -1.0, -0.02):
        yield Case(args=(_P(rng, scale)[0],), note=f"P = s W [R T] with s = {scale:g}")
    P = _P(rng)[0]
    P[2, :3] = 0.5 * P[0, :3] - 2.0 * P[1, :3]
    yield Case(args=(P,), note="the left 3x3 block is singular")


TASKS = [
    Task("intrinsic_matrix", camera.intrinsic_matrix,
         [Group("all checks", 1, intrinsic_cases)]),
    Task("exterior_matrix", camera.exterior_matrix,
         [Group("all checks", 1, exterior_cases)]),
    Task("projection_matrix", lambda f, sx, sy, c0, r0, R, T: camera.intrinsic_matrix(f, sx, sy, c0, r0) @ camera.exterior_matrix(R, T),
         [Group("all checks", 2, projection_cases)]),
    Task("project_homogeneous", camera.project_homogeneous,
         [Group("all checks", 2, project_cases)], compare=close(rtol=1e-9, atol=1e-6), warns=True),
    Task("decompose_projection_matrix", lambda P: tuple(camera.decompose_projection_matrix(P)),
         [Group("all checks", 3, decompose_cases)], compare=close(rtol=1e-7, atol=1e-7)),
    Task("camera_center", lambda P: (lambda d: -d.R.T @ d.T)(camera.decompose_projection_matrix(P)),
         [Group("all checks", 1, decompose_cases)], compare=close(rtol=1e-7, atol=1e-6)),
]
