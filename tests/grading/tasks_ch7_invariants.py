"""Hidden tests of exercise 7: cross ratios, pencils, homographies, Chasles' theorem."""

import numpy as np

from camtheory import invariants
from camtheory.grading.cases import circle_point, collinear_points, random_homography
from camtheory.grading.spec import Case, Group, Task, close, symbolic

EXERCISE = "ch7_invariants"
PACKAGES = ("numpy", "sympy")
TITLE = "Perspective invariants"


def cross_ratio_1d_cases(rng):
    for _ in range(4):
        yield Case(args=tuple(float(x) for x in rng.permutation(np.cumsum(rng.uniform(0.5, 3, 4)) - 4)))
    yield Case(args=(0.0, 3.0, 1.0, -3.0), note="a harmonic range")
    yield Case(args=(1.0, 2.0, 1.0, 5.0), note="A = C")


def cross_ratio_cases(rng):
    for dim in (2, 2, 3, 3):
        yield Case(args=tuple(collinear_points(rng, dim)), note=f"{dim}-D points")
    pts = collinear_points(rng, 2)
    yield Case(args=tuple(invariants.apply_homography(random_homography(rng), pts)), note="after a homography")
    base, direction = rng.uniform(-5, 5, 2), rng.normal(size=2)
    yield Case(args=tuple(base + t * direction for t in (0.0, 2.0, 1.0, 3.0)),
               note="A, B separate C, D: a negative cross ratio")
    pts = collinear_points(rng, 2)
    yield Case(args=(pts[0], pts[1], pts[0], pts[3]), note="A = C")
    pts = collinear_points(rng, 3)
    pts[3] += np.array([0.0, 0.0, 1.0])
    yield Case(args=tuple(pts), note="not collinear")


def line_cases(rng):
    for _ in range(3):
        yield Case(args=tuple(rng.uniform(-5, 5, 2) for _ in range(4)))
    d = rng.normal(size=2)
    yield Case(args=(rng.uniform(-5, 5, 2), d, rng.uniform(-5, 5, 2), -3.0 * d), note="parallel lines")
    yield Case(args=(rng.uniform(-5, 5, 2), np.zeros(2), rng.uniform(-5, 5, 2), d), note="zero direction")


def pencil_cases(rng):
    for _ in range(4):
        O = rng.uniform(-5, 5, 2)
        angles = rng.permutation(np.cumsum(rng.uniform(0.3, 0.7, 4)))
        yield Case(args=(O, *[O + rng.uniform(0.5, 5) * np.array([np.cos(a), np.sin(a)]) for a in angles]))
    O = np.array([1.0, 2.0])
    A, B, C = np.array([3.0, 2.0]), np.array([1.0, 5.0]), np.array([-1.0, -1.0])
    yield Case(args=(O, A, B, C, O - 2.0 * (A - O)), note="D on the line OA, on the other side of O")
    yield Case(args=(O, A, B, C, O.copy()), note="D = O")
    yield Case(args=(O, A, B, O + 3.0 * (B - O), C), note="C on the line OB")


def homography_cases(rng):
    for n in (1, 10):
        yield Case(args=(random_homography(rng), rng.uniform(-3, 3, (n, 2))))
    H = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, -5.0]])  # the line y = 5 goes to infinity
    yield Case(args=(H, np.array([[0.0, 1.0], [2.0, 5.0]])), note="a point sent to infinity")


def _ellipse(rng, t):
    centre, (ax, by), phi = rng.uniform(-3, 3, 2), rng.uniform(0.5, 4, 2), float(rng.uniform(0, np.pi))
    c, s = np.cos(phi), np.sin(phi)
    return [centre + np.array([[c, -s], [s, c]]) @ np.array([ax * np.cos(u), by * np.sin(u)]) for u in t]


def chasles_cases(rng):
    for _ in range(3):
        yield Case(args=tuple(_ellipse(rng, rng.permutation(np.linspace(0, 2 * np.pi, 6, endpoint=False)
                                                             + rng.uniform(0, 1)))), note="six points of an ellipse")
    hyperbola = [np.array([u, 1.0 / u]) for u in (-3.0, -0.5, 0.4, 1.0, 2.5, -1.7)]
    yield Case(args=tuple(hyperbola), note="six points of the hyperbola xy = 1")
    pts = _ellipse(rng, [0.3, 1.2, 2.0, 3.1, 4.0, 5.2])
    pts[5] = 1.1 * pts[5] - 0.1 * pts[0]
    yield Case(args=tuple(pts), note="P2 is not on the ellipse")
    pts = _ellipse(rng, [0.3, 1.2, 2.0, 3.1, 4.0, 5.2])
    pts[4] = pts[4] + np.array([0.05, -0.02])
    yield Case(args=tuple(pts), note="P1 is not on the ellipse")


def _chasles(A, B, C, D, P1, P2):
    k1 = invariants.pencil_cross_ratio(P1, A, B, C, D)
    k2 = invariants.pencil_cross_ratio(P2, A, B, C, D)
    return bool(abs(k1 - k2) <= 1e-9 * max(1.0, abs(k1)))


def proof_cases(rng):
    for _ in range(4):
        t, a, b, c, d = (float(x) for x in rng.permutation(np.cumsum(rng.uniform(0.3, 1.5, 5)) - 3))
        yield Case(evaluate={"t": t, "a": a, "b": b, "c": c, "d": d}, ref_args=(t, a, b, c, d))


def _proof_reference(t, a, b, c, d):
    return invariants.conic_cross_ratio(*[circle_point(s) for s in (t, a, b, c, d)])


TASKS = [
    Task("cross_ratio_1d", invariants.cross_ratio_1d,
         [Group("all checks", 1, cross_ratio_1d_cases)]),
    Task("cross_ratio", invariants.cross_ratio,
         [Group("all checks", 2, cross_ratio_cases)], compare=close(rtol=1e-8, atol=1e-10)),
    Task("line_intersection", invariants.line_intersection,
         [Group("all checks", 1, line_cases)]),
    Task("pencil_cross_ratio", invariants.pencil_cross_ratio,
         [Group("all checks", 2, pencil_cases)], compare=close(rtol=1e-8, atol=1e-10)),
    Task("apply_homography", invariants.apply_homography,
         [Group("all checks", 1, homography_cases)]),
    Task("chasles_check", _chasles,
         [Group("all checks", 2, chasles_cases)]),
    Task("chasles_proof", _proof_reference,
         [Group("all checks", 3, proof_cases)], compare=symbolic(rtol=1e-8, atol=1e-10,
                                                                              must_not_contain=("t",)), symbolic=True),
]
