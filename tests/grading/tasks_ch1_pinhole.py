"""Hidden tests of exercise 1: the pinhole camera and the thin lens."""

import numpy as np

from camtheory import pinhole
from camtheory.grading.spec import Case, Group, Task, close

EXERCISE = "ch1_pinhole"
TITLE = "The pinhole camera and the thin lens"


def _camera_points(rng, n):
    return np.column_stack([rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), rng.uniform(0.5, 10, n)])


def projection_cases(rng):
    for n in (1, 5, 40):
        yield Case(args=(_camera_points(rng, n), float(rng.uniform(0.01, 0.1))))
    yield Case(args=(_camera_points(rng, 1)[0], 0.035), note="a single point of shape (3,)")
    behind = _camera_points(rng, 6)
    behind[::2, 2] *= -1
    yield Case(args=(behind, 0.05), note="some points behind the camera (zc < 0)")
    on_plane = _camera_points(rng, 4)
    on_plane[2, 2] = 0.0
    yield Case(args=(on_plane, 0.05), note="a point with zc = 0")
    yield Case(args=(_camera_points(rng, 3), 0.0), note="f = 0")
    yield Case(args=(_camera_points(rng, 3), -0.05), note="f < 0")


def image_distance_cases(rng):
    f = float(rng.uniform(10, 100))
    yield Case(args=(f, float(rng.uniform(1.5 * f, 100 * f))), note="a single distance")
    yield Case(args=(f, rng.uniform(1.1 * f, 1e4 * f, size=7)))
    yield Case(args=(f, rng.uniform(1.1 * f, 50 * f, size=(2, 3))), note="a 2-D array of distances")
    yield Case(args=(f, float(rng.uniform(0.1 * f, 0.9 * f))), note="object inside the focal length")
    yield Case(args=(f, np.array([2 * f, f, 3 * f])), note="an object at zo = f")
    yield Case(args=(f, np.array([2 * f, -f])), note="a negative object distance")
    yield Case(args=(f, 0.0), note="zo = 0")
    yield Case(args=(0.0, 100.0), note="f = 0")


def object_distance_cases(rng):
    f = float(rng.uniform(10, 100))
    yield Case(args=(f, float(rng.uniform(1.01 * f, 3 * f))), note="a real image")
    yield Case(args=(f, rng.uniform(1.001 * f, 5 * f, size=6)))
    yield Case(args=(f, -float(rng.uniform(0.5 * f, 5 * f))), note="a virtual image (zi < 0)")
    yield Case(args=(f, f), note="zi = f")
    yield Case(args=(f, 0.5 * f), note="0 <= zi < f")
    yield Case(args=(f, np.array([2 * f, 0.0])), note="zi = 0")
    yield Case(args=(-f, 2 * f), note="f < 0")


def excess_cases(rng):
    yield from image_distance_cases(rng)
    f = float(rng.uniform(10, 100))
    far = f * np.array([1e6, 1e9, 1e12, 1e14])
    yield Case(args=(f, far), note="far objects: avoid cancellation")
    yield Case(args=(f, float(f * 3e13)), note="a very far object")


TASKS = [
    Task("physical_projection", lambda Xc, f: pinhole.image_plane_point(Xc, f, model="physical"),
         [Group("all checks", 2, projection_cases)]),
    Task("virtual_projection", lambda Xc, f: pinhole.image_plane_point(Xc, f, model="virtual"),
         [Group("all checks", 1, projection_cases)]),
    Task("thin_lens_image_distance", pinhole.thin_lens_image_distance,
         [Group("all checks", 2, image_distance_cases)]),
    Task("thin_lens_object_distance", pinhole.thin_lens_object_distance,
         [Group("all checks", 2, object_distance_cases)]),
    Task("image_distance_excess", pinhole.image_distance_excess,
         [Group("all checks", 2, excess_cases)], compare=close(rtol=1e-9, atol=0.0)),
]
