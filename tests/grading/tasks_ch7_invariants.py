"""Hidden tests of exercise 7: cross ratios, pencils, homographies, Chasles' theorem."""

import numpy as np

from camtheory import invariants
from .cases import circle_point, collinear_points, random_homography
from .proof_texts import TEXTS
from camtheory.grading.spec import Case, Group, Misconception, Section, SympyInput, Task, close, symbolic

EXERCISE = "ch7_invariants"
PACKAGES = ("numpy", "sympy")
TITLE = "Perspective invariants"

CROSS = Section("07_invariants", "sec-cross-ratio", "The cross ratio")
LINES = Section("07_invariants", "sec-lines", "Lines stay lines")
CONICS = Section("07_invariants", "sec-conics", "Conics stay conics")
PENCILS = Section("07_invariants", "sec-pencils", "Pencils of lines")
CHASLES = Section("07_invariants", "sec-chasles", "Conics and Chasles' theorem")

#: The numeric tasks of this sympy exercise are written with numpy alone.
NO_SYMPY = ("sympy",)


# ---------------------------------------------------------------------------------------------
# Task 1: cross ratio of four numbers
# ---------------------------------------------------------------------------------------------


def cross_ratio_1d_cases(rng):
    for _ in range(4):
        yield Case(args=tuple(float(x) for x in rng.permutation(np.cumsum(rng.uniform(0.5, 3, 4)) - 4)))


def cross_ratio_1d_simple():
    yield Case(args=(0.0, 1.0, 2.0, 3.0), note="points at 0, 1, 2, 3")
    yield Case(args=(0.0, 1.0, 3.0, 2.0), note="points at 0, 1, 3, 2")


def cross_ratio_1d_negative_cases(rng):
    yield Case(args=(0.0, 3.0, 1.0, -3.0), note="a harmonic range")
    s = np.cumsum(rng.uniform(0.5, 3, 4)) - 4
    yield Case(args=(float(s[0]), float(s[2]), float(s[1]), float(s[3])), note="A, B separate C, D")


def cross_ratio_1d_negative_simple():
    yield Case(args=(0.0, 2.0, 1.0, 3.0), note="A, B = 0, 2 separate C, D = 1, 3")


def cross_ratio_1d_bad_cases(rng):
    yield Case(args=(1.0, 2.0, 1.0, 5.0), note="A = C")
    yield Case(args=(0.0, 0.0, 1.0, 2.0), note="A = B")


def cross_ratio_1d_bad_simple():
    yield Case(args=(0.0, 1.0, 0.0, 2.0), note="A = C = 0")


def cross_ratio_1d_examples():
    yield Case(args=(0.0, 1.0, 2.0, 3.0), note="points at 0, 1, 2, 3")
    yield Case(args=(0.0, 3.0, 1.0, -3.0), note="a harmonic range: A, B separate C, D")
    yield Case(args=(1.0, 2.0, 1.0, 5.0), note="A = C raises ValueError")


def cr1d_reciprocal(f):
    def cross_ratio_1d(a, b, c, d):
        return 1.0 / f(a, b, c, d)
    return cross_ratio_1d


def cr1d_unsigned(f):
    def cross_ratio_1d(a, b, c, d):
        return abs(f(a, b, c, d))
    return cross_ratio_1d


def cr1d_no_check(f):
    def cross_ratio_1d(a, b, c, d):
        try:
            return f(a, b, c, d)
        except ValueError:
            a, b, c, d = (np.float64(x) for x in (a, b, c, d))
            with np.errstate(all="ignore"):
                return float((c - a) * (d - b) / ((c - b) * (d - a)))
    return cross_ratio_1d


# ---------------------------------------------------------------------------------------------
# Task 2: cross ratio of four collinear points
# ---------------------------------------------------------------------------------------------


def cross_ratio_cases(rng):
    for dim in (2, 2, 3, 3):
        yield Case(args=tuple(collinear_points(rng, dim)), note=f"{dim}-D points")
    pts = collinear_points(rng, 2)
    yield Case(args=tuple(invariants.apply_homography(random_homography(rng), pts)), note="after a homography")


def cross_ratio_simple():
    yield Case(args=tuple(np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]])), note="0, 1, 2, 3 on the x axis")
    yield Case(args=tuple(np.array([[1.0, 1.0], [2.0, 2.0], [3.0, 3.0], [4.0, 4.0]])), note="on the line y = x")


def cross_ratio_negative_cases(rng):
    base, direction = rng.uniform(-5, 5, 2), rng.normal(size=2)
    yield Case(args=tuple(base + t * direction for t in (0.0, 2.0, 1.0, 3.0)),
               note="A, B separate C, D: a negative cross ratio")
    base, direction = rng.uniform(-5, 5, 3), rng.normal(size=3)
    yield Case(args=tuple(base + t * direction for t in (-1.0, 2.5, 0.5, 4.0)), note="3-D, A, B separate C, D")


def cross_ratio_negative_simple():
    yield Case(args=tuple(np.array([[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [3.0, 0.0]])), note="0, 2, 1, 3 on the x axis")


def cross_ratio_bad_cases(rng):
    pts = collinear_points(rng, 2)
    yield Case(args=(pts[0], pts[1], pts[0], pts[3]), note="A = C")
    pts = collinear_points(rng, 3)
    pts[3] += np.array([0.0, 0.0, 1.0])
    yield Case(args=tuple(pts), note="not collinear")


def cross_ratio_bad_simple():
    yield Case(args=tuple(np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 1.0]])), note="D off the x axis")


def cross_ratio_examples():
    yield Case(args=tuple(np.array([[1.0, 1.0], [2.0, 2.0], [3.0, 3.0], [4.0, 4.0]])), note="on the line y = x")
    yield Case(args=tuple(np.array([[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [3.0, 0.0]])),
               note="A, B separate C, D: a negative cross ratio")
    yield Case(args=tuple(np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 1.0]])), note="not collinear raises")


def cr_unsigned(f):
    def cross_ratio(A, B, C, D):
        return abs(f(A, B, C, D))
    return cross_ratio


def cr_reciprocal(f):
    def cross_ratio(A, B, C, D):
        return 1.0 / f(A, B, C, D)
    return cross_ratio


def cr_no_collinearity_check(f):
    def cross_ratio(A, B, C, D):
        try:
            return f(A, B, C, D)
        except ValueError:
            pts = np.array([A, B, C, D], dtype=float)
            gaps = np.linalg.norm(pts[:, None] - pts[None, :], axis=-1)
            if np.any(gaps[np.triu_indices(4, 1)] <= 1e-8 * gaps.max()):
                raise
            centred = pts - pts.mean(axis=0)
            a, b, c, d = centred @ np.linalg.svd(centred)[2][0]
            return float((c - a) * (d - b) / ((c - b) * (d - a)))
    return cross_ratio


# ---------------------------------------------------------------------------------------------
# Task 3: intersecting two lines
# ---------------------------------------------------------------------------------------------


def line_cases(rng):
    for _ in range(3):
        yield Case(args=tuple(rng.uniform(-5, 5, 2) for _ in range(4)))


def line_simple():
    yield Case(args=(np.array([0.0, 0.0]), np.array([1.0, 0.0]), np.array([2.0, -1.0]), np.array([0.0, 1.0])),
               note="the x axis and the line x = 2")
    yield Case(args=(np.array([1.0, 1.0]), np.array([1.0, 1.0]), np.array([3.0, 0.0]), np.array([0.0, 2.0])),
               note="the line y = x and the line x = 3")


def line_bad_cases(rng):
    d = rng.normal(size=2)
    yield Case(args=(rng.uniform(-5, 5, 2), d, rng.uniform(-5, 5, 2), -3.0 * d), note="parallel lines")
    yield Case(args=(rng.uniform(-5, 5, 2), np.zeros(2), rng.uniform(-5, 5, 2), d), note="zero direction")


def line_bad_simple():
    yield Case(args=(np.array([0.0, 0.0]), np.array([1.0, 0.0]), np.array([0.0, 1.0]), np.array([2.0, 0.0])),
               note="two horizontal lines")


def line_examples():
    yield Case(args=(np.array([0.0, 0.0]), np.array([1.0, 1.0]), np.array([2.0, 0.0]), np.array([0.0, 1.0])),
               note="y = x meets x = 2")
    yield Case(args=(np.array([0.0, 0.0]), np.array([1.0, 0.0]), np.array([2.0, -1.0]), np.array([0.0, 1.0])),
               note="s = 2 on the first line, t = 1 on the second")
    yield Case(args=(np.array([0.0, 0.0]), np.array([1.0, 0.0]), np.array([0.0, 1.0]), np.array([2.0, 0.0])),
               note="parallel lines raise ValueError")


def line_sign_slip(f):
    def line_intersection(P1, d1, P2, d2):
        X = np.asarray(f(P1, d1, P2, d2), dtype=float)
        return 2 * np.asarray(P1, dtype=float) - X
    return line_intersection


def line_t_for_s(f):
    def line_intersection(P1, d1, P2, d2):
        X = np.asarray(f(P1, d1, P2, d2), dtype=float)
        P1, d1, P2, d2 = (np.asarray(v, dtype=float) for v in (P1, d1, P2, d2))
        t = (X - P2) @ d2 / (d2 @ d2)
        return P1 + t * d1
    return line_intersection


def line_no_check(f):
    def line_intersection(P1, d1, P2, d2):
        try:
            return f(P1, d1, P2, d2)
        except ValueError:
            P1, d1, P2, d2 = (np.asarray(v, dtype=float) for v in (P1, d1, P2, d2))
            det = d1[0] * d2[1] - d1[1] * d2[0]
            with np.errstate(all="ignore"):
                s = ((P2 - P1)[0] * d2[1] - (P2 - P1)[1] * d2[0]) / det
                return P1 + s * d1
    return line_intersection


# ---------------------------------------------------------------------------------------------
# Task 4: the cross ratio of a pencil
# ---------------------------------------------------------------------------------------------

PENCIL_SIMPLE = tuple(np.array(p) for p in ([0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [2.0, 1.0], [3.0, 1.0]))
PENCIL_NEGATIVE = tuple(np.array(p) for p in ([0.0, 0.0], [0.0, 1.0], [2.0, 1.0], [1.0, 1.0], [3.0, 1.0]))


def pencil_cases(rng):
    for _ in range(4):
        O = rng.uniform(-5, 5, 2)
        angles = rng.permutation(np.cumsum(rng.uniform(0.3, 0.7, 4)))
        yield Case(args=(O, *[O + rng.uniform(0.5, 5) * np.array([np.cos(a), np.sin(a)]) for a in angles]))
    O = rng.uniform(-5, 5, 2)
    angles = np.cumsum(rng.uniform(0.3, 0.7, 4))[[0, 2, 1, 3]]
    yield Case(args=(O, *[O + rng.uniform(0.5, 5) * np.array([np.cos(a), np.sin(a)]) for a in angles]),
               note="lines OA, OB separate OC, OD: a negative cross ratio")
    O = rng.uniform(-5, 5, 2)
    angles = np.cumsum(rng.uniform(0.3, 0.7, 4))
    signs = (-1.0, 1.0, -1.0, 1.0)
    yield Case(args=(O, *[O + s * rng.uniform(0.5, 5) * np.array([np.cos(a), np.sin(a)])
                          for s, a in zip(signs, angles)]), note="A and C on the far side of O")


def pencil_simple():
    yield Case(args=PENCIL_SIMPLE, note="lines from the origin through x = 0, 1, 2, 3 on y = 1")
    yield Case(args=PENCIL_NEGATIVE, note="lines from the origin through x = 0, 2, 1, 3 on y = 1")
    yield Case(args=(PENCIL_SIMPLE[0], -PENCIL_SIMPLE[1], *PENCIL_SIMPLE[2:]), note="A on the far side of O")


def pencil_bad_cases(rng):
    O = np.array([1.0, 2.0])
    A, B, C = np.array([3.0, 2.0]), np.array([1.0, 5.0]), np.array([-1.0, -1.0])
    yield Case(args=(O, A, B, C, O - 2.0 * (A - O)), note="D on the line OA, on the other side of O")
    yield Case(args=(O, A, B, C, O.copy()), note="D = O")
    yield Case(args=(O, A, B, O + 3.0 * (B - O), C), note="C on the line OB")


def pencil_bad_simple():
    yield Case(args=(*PENCIL_SIMPLE[:4], np.array([0.0, 2.0])), note="D on the line OA")


def pencil_examples():
    yield Case(args=PENCIL_SIMPLE, note="lines through x = 0, 1, 2, 3 on y = 1")
    yield Case(args=PENCIL_NEGATIVE, note="lines OA, OB separate OC, OD: a negative cross ratio")
    yield Case(args=(*PENCIL_SIMPLE[:4], np.array([0.0, 0.0])), note="D = O raises ValueError")


def pencil_angles(f):
    def pencil_cross_ratio(O, A, B, C, D):
        f(O, A, B, C, D)
        O = np.asarray(O, dtype=float)
        a, b, c, d = (np.asarray(P, dtype=float) - O for P in (A, B, C, D))

        def angle(u, w):
            return np.arctan2(u[0] * w[1] - u[1] * w[0], u @ w)

        return float(angle(a, c) * angle(b, d) / (angle(b, c) * angle(a, d)))
    return pencil_cross_ratio


def pencil_unsigned(f):
    def pencil_cross_ratio(O, A, B, C, D):
        return abs(f(O, A, B, C, D))
    return pencil_cross_ratio


def pencil_no_check(f):
    def pencil_cross_ratio(O, A, B, C, D):
        try:
            return f(O, A, B, C, D)
        except ValueError:
            O = np.asarray(O, dtype=float)
            a, b, c, d = (np.asarray(P, dtype=float) - O for P in (A, B, C, D))

            def cross(u, w):
                return u[0] * w[1] - u[1] * w[0]

            with np.errstate(all="ignore"):
                return float(cross(a, c) * cross(b, d) / (cross(b, c) * cross(a, d)))
    return pencil_cross_ratio


# ---------------------------------------------------------------------------------------------
# Task 5: a projective map of the plane
# ---------------------------------------------------------------------------------------------

H_SCALE = np.diag([1.0, 1.0, 2.0])
H_TILT = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 1.0]])
H_INFINITY = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, -5.0]])  # the line y = 5 goes to infinity


def homography_cases(rng):
    for n in (1, 10):
        yield Case(args=(random_homography(rng), rng.uniform(-3, 3, (n, 2))))


def homography_simple():
    yield Case(args=(np.eye(3), np.array([[1.0, 2.0]])), note="the identity")
    yield Case(args=(H_SCALE, np.array([[2.0, 4.0]])), note="w = 2")
    yield Case(args=(H_TILT, np.array([[1.0, 2.0]])), note="w = x + 1")


def homography_bad_cases(rng):
    yield Case(args=(H_INFINITY, np.array([[0.0, 1.0], [2.0, 5.0]])), note="a point sent to infinity")


def homography_bad_simple():
    yield Case(args=(H_INFINITY, np.array([[0.0, 5.0]])), note="the point (0, 5), on the line sent to infinity")


def homography_examples():
    yield Case(args=(H_SCALE, np.array([[2.0, 4.0]])), note="w = 2: divide by it")
    yield Case(args=(H_TILT, np.array([[1.0, 2.0]])), note="w = x + 1")
    yield Case(args=(H_INFINITY, np.array([[2.0, 5.0]])), note="a point sent to infinity raises ValueError")


def homography_no_division(f):
    def apply_homography(H, pts):
        f(H, pts)
        H = np.asarray(H, dtype=float)
        pts = np.asarray(pts, dtype=float).reshape(-1, 2)
        return (np.hstack([pts, np.ones((len(pts), 1))]) @ H.T)[:, :2]
    return apply_homography


def homography_transposed(f):
    def apply_homography(H, pts):
        return f(np.transpose(H), pts)
    return apply_homography


def homography_no_check(f):
    def apply_homography(H, pts):
        try:
            return f(H, pts)
        except ValueError:
            H = np.asarray(H, dtype=float)
            pts = np.asarray(pts, dtype=float).reshape(-1, 2)
            xh = np.hstack([pts, np.ones((len(pts), 1))]) @ H.T
            with np.errstate(all="ignore"):
                return xh[:, :2] / xh[:, 2:]
    return apply_homography


# ---------------------------------------------------------------------------------------------
# Task 6: Chasles' theorem, numerically
# ---------------------------------------------------------------------------------------------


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


CIRCLE_SIX = tuple(np.array([np.cos(t), np.sin(t)]) for t in (0.1, 1.0, 2.0, 3.0, 4.0, 5.5))


def chasles_simple():
    yield Case(args=CIRCLE_SIX, note="six points of the unit circle")
    yield Case(args=tuple(np.array([u, u * u]) for u in (0.0, 1.0, -1.0, 2.0, 3.0, -2.0)),
               note="six points of the parabola y = x^2")


def chasles_off_cases(rng):
    pts = _ellipse(rng, [0.3, 1.2, 2.0, 3.1, 4.0, 5.2])
    pts[5] = 1.1 * pts[5] - 0.1 * pts[0]
    yield Case(args=tuple(pts), note="P2 is not on the ellipse")
    pts = _ellipse(rng, [0.3, 1.2, 2.0, 3.1, 4.0, 5.2])
    pts[4] = pts[4] + np.array([0.05, -0.02])
    yield Case(args=tuple(pts), note="P1 is not on the ellipse")


def chasles_off_simple():
    yield Case(args=(*CIRCLE_SIX[:5], 1.2 * CIRCLE_SIX[5]), note="P2 off the unit circle")


#: Points of the unit circle (A..D, P1) and a P2 moved off it so that k2 - k1 is 3e-9 with k1 = 10
#: (within 1e-9 max(1, |k1|)), 5e-10 with k1 = -0.026 (within), and 3e-9 with k1 = -0.026 (not within).
NEAR_LARGE = ([1.0, 0.0], [0.0, 1.0], [-0.6, 0.8], [0.8823529411764706, -0.47058823529411764], [0.6, 0.8],
              [-0.8000000000416, 0.6000000000312])
NEAR_SMALL = ([1.0, 0.0], [0.0, 1.0], [0.9950124688279303, 0.09975062344139651], [-0.6, 0.8], [0.6, 0.8],
              [-0.8000000027593847, 0.6000000020695384])
BEYOND_SMALL = ([1.0, 0.0], [0.0, 1.0], [0.9950124688279303, 0.09975062344139651], [-0.6, 0.8], [0.6, 0.8],
                [-0.8000000165563077, 0.6000000124172308])


def chasles_near_cases(rng):
    yield Case(args=tuple(np.array(p) for p in NEAR_LARGE), note="k1 = 10, k2 - k1 = 3e-9: the same")
    yield Case(args=tuple(np.array(p) for p in NEAR_SMALL), note="k1 = -0.026, k2 - k1 = 5e-10: the same")
    yield Case(args=tuple(np.array(p) for p in BEYOND_SMALL), note="k1 = -0.026, k2 - k1 = 3e-9: not the same")


def chasles_examples():
    yield Case(args=CIRCLE_SIX, note="six points of the unit circle")
    yield Case(args=(*CIRCLE_SIX[:5], 1.2 * CIRCLE_SIX[5]), note="P2 off the circle")
    yield Case(args=tuple(np.array(p) for p in NEAR_LARGE), note="k1 = 10, k2 - k1 = 3e-9: within 1e-9 |k1|")


def _chasles(A, B, C, D, P1, P2):
    k1 = invariants.pencil_cross_ratio(P1, A, B, C, D)
    k2 = invariants.pencil_cross_ratio(P2, A, B, C, D)
    return bool(abs(k1 - k2) <= 1e-9 * max(1.0, abs(k1)))


def chasles_exact(f):
    def chasles_check(A, B, C, D, P1, P2):
        def pencil(O):
            a, b, c, d = (np.asarray(X, dtype=float) - np.asarray(O, dtype=float) for X in (A, B, C, D))
            cross = lambda u, w: u[0] * w[1] - u[1] * w[0]  # noqa: E731
            return cross(a, c) * cross(b, d) / (cross(b, c) * cross(a, d))

        return bool(pencil(P1) == pencil(P2))
    return chasles_check


def chasles_absolute(f):
    def chasles_check(A, B, C, D, P1, P2):
        def pencil(O):
            a, b, c, d = (np.asarray(X, dtype=float) - np.asarray(O, dtype=float) for X in (A, B, C, D))
            cross = lambda u, w: u[0] * w[1] - u[1] * w[0]  # noqa: E731
            return cross(a, c) * cross(b, d) / (cross(b, c) * cross(a, d))

        return bool(abs(pencil(P1) - pencil(P2)) <= 1e-9)
    return chasles_check


def chasles_relative(f):
    def chasles_check(A, B, C, D, P1, P2):
        def pencil(O):
            a, b, c, d = (np.asarray(X, dtype=float) - np.asarray(O, dtype=float) for X in (A, B, C, D))
            cross = lambda u, w: u[0] * w[1] - u[1] * w[0]  # noqa: E731
            return cross(a, c) * cross(b, d) / (cross(b, c) * cross(a, d))

        k1, k2 = pencil(P1), pencil(P2)
        return bool(abs(k1 - k2) <= 1e-9 * abs(k1))
    return chasles_check


def chasles_same_point(f):
    def chasles_check(A, B, C, D, P1, P2):
        return f(A, B, C, D, P1, P1)
    return chasles_check


# ---------------------------------------------------------------------------------------------
# Task 7: proving Chasles' theorem (sympy)
# ---------------------------------------------------------------------------------------------
#
# chasles_proof(P, A, B, C, D, t) gets five points as sympy 2x1 matrices: P moves on a conic
# with the parameter t; A..D are points of the conic in parameters whose names the grader
# chooses (or plain numbers), or, in the second group, D is off the conic. The answer is
# evaluated at the case's values (t included); `evaluate` always gives a, b, c and d a value
# too (the points' own parameters when they are so named, else unrelated numbers), so that
# a closed form written in a, b, c, d can be evaluated, and recognised.
#
# The reference gets the numeric points (ref_args): P at the evaluated t, A..D, and `extra`:
# "P_ref", P at a t where it is distinct from A..D (the value where the cross ratio is taken),
# "P0", P at t = 0, and "abcd", the values of a, b, c, d. A misconception's answer is a value,
# or a pair (value, whether t is left in the expression); the reference's t is decided by the
# group (tags).


# A point of a proof case is a descriptor: ("circle", s), ("ellipse", s) or ("parabola", s), the point of that
# conic at the parameter s (a symbol's name or an integer); ("point", (x, y)), a fixed point; ("times", (name, k, l)),
# the point (k name, l name). Its sympy text (what the child builds the student's argument from) is read from
# proof_texts.TEXTS, generated once with sympy (scripts/generate_proof_texts.py; tests/test_grading_units.py
# fails when a text is not the srepr of its point): the grading process never imports sympy. The same
# parameterisation (`_point`) gives its value at the case's numbers, in floats.


def _point(point, symbol, number):
    """The coordinates [x, y] of a point descriptor.

    `symbol(name)` is a parameter's value (a float, or a sympy symbol), `number(a, b=1)` the number a / b (a float,
    or a sympy Rational): the same formulas give the point in floats and, for its text, in sympy.
    """
    kind, arg = point
    if kind == "point":
        return [number(v) for v in arg]
    if kind == "times":
        name, k, m = arg
        return [k * symbol(name), m * symbol(name)]
    s = symbol(arg) if isinstance(arg, str) else number(arg)
    if kind == "parabola":
        return [s, s * s]
    x, y = (1 - s * s) / (1 + s * s), 2 * s / (1 + s * s)  # the unit circle, rationally
    if kind == "circle":
        return [x, y]
    # The ellipse: centre (1, -2), semi-axes 3 and 2, turned by the rotation (3/5, 4/5).
    return [1 + number(9, 5) * x - number(8, 5) * y, -2 + number(12, 5) * x + number(6, 5) * y]


def _value(point, values):
    """The point (2,) at the parameter values `values` (a symbol's name to a float)."""
    return np.array(_point(point, values.__getitem__, lambda a, b=1: a / b), dtype=float)


def sympy_point(point):
    """The sympy matrix of a point descriptor (for the generator of its text and for the test; never while grading)."""
    import sympy as sp

    return sp.Matrix(_point(point, lambda name: sp.Symbol(name, real=True), sp.Rational))


def _proof_case(conic, pts, t, values, t_value, keeps_t, note, decoys, t_ref=None):
    """A case of chasles_proof: P moves on `conic` with the parameter named `t`; `pts` are A..D (descriptors)."""
    names = set(values)
    evaluate = {k: float(v) for k, v in decoys.items() if k not in names}
    evaluate.update({k: float(v) for k, v in values.items()})
    evaluate[t] = float(t_value)
    P = (conic, t)
    nums = [_value(X, values) for X in pts]
    P_eval = _value(P, {**values, t: t_value})
    P_ref = P_eval if t_ref is None else _value(P, {**values, t: t_ref})
    extra = {"P_ref": P_ref, "P0": _value(P, {**values, t: 0.0}), "abcd": tuple(evaluate[k] for k in "abcd")}
    args = tuple(SympyInput(TEXTS[X]) for X in (P, *pts)) + (SympyInput(TEXTS["symbol", t]),)
    return Case(args=args, evaluate=evaluate, ref_args=(P_eval, *nums, extra),
                tags=("t stays" if keeps_t else "t cancels", t), note=note)


def _spread(rng, n, low=-2.5, high=2.5):
    """`n` parameter values at least 0.3 apart, in random order."""
    x = low + np.cumsum(rng.uniform(0.3, (high - low) / n, n))
    return [float(v) for v in rng.permutation(x)]


def _decoys(rng):
    return dict(zip("abcd", (float(v) for v in rng.uniform(-3, 3, 4))))


DECOYS = {"a": 0.5, "b": 2.0, "c": -1.5, "d": 3.0}


def _on(kind, *params):
    return [(kind, s) for s in params]


def _fixed(*xy):
    return [("point", p) for p in xy]


def proof_cases(rng):
    va, vb, vc, vd, vt = _spread(rng, 5)
    yield _proof_case("circle", _on("circle", "a", "b", "c", "d"), "t", {"a": va, "b": vb, "c": vc, "d": vd}, vt,
                      False, "the unit circle, A..D = P(a), P(b), P(c), P(d)", _decoys(rng))
    v1, v2, v3, vt = _spread(rng, 4)
    yield _proof_case("ellipse", _on("ellipse", "alpha", 4, "beta", "gamma"), "t",
                      {"alpha": v1, "beta": v2, "gamma": v3}, vt, False, "an ellipse; B a fixed point of it",
                      _decoys(rng))
    v1, v2, vt = _spread(rng, 3, 2.5, 6.0)
    yield _proof_case("parabola", [("parabola", "m"), ("point", (2, 4)), ("parabola", "n"), ("point", (-1, 1))], "u",
                      {"m": v1, "n": v2}, vt, False, "the parabola (s, s^2), with the parameter u; C, D fixed",
                      _decoys(rng))
    vc, vd = _spread(rng, 2, 1.5, 4.0)
    yield _proof_case("circle", _fixed((1, 0), (0, 1)) + _on("circle", "d", "c"), "t",
                      {"c": vc, "d": vd}, 0.0, False, "the unit circle, A = P(0) = (1, 0): evaluated at t = 0",
                      _decoys(rng), t_ref=-0.7)


def proof_simple():
    yield _proof_case("circle", _fixed((1, 0), (0, 1), (-1, 0), (0, -1)), "t", {}, 2.0, False,
                      "the unit circle, A..D = (1, 0), (0, 1), (-1, 0), (0, -1)", DECOYS)
    yield _proof_case("parabola", _fixed((0, 0), (1, 1), (2, 4), (-1, 1)), "t", {}, 3.0, False,
                      "the parabola, A..D = (0, 0), (1, 1), (2, 4), (-1, 1)", DECOYS)


def proof_off_cases(rng):
    va, vb, vc, vt = _spread(rng, 4)
    yield _proof_case("circle", _on("circle", "a", "b", "c") + _fixed((2, 1)), "t",
                      {"a": va, "b": vb, "c": vc}, vt, True, "the unit circle, D = (2, 1) off it", _decoys(rng))
    v1, v2, v3, vd = _spread(rng, 4, 0.5, 4.0)
    vt = float(rng.uniform(-3.0, -0.5))
    yield _proof_case("parabola", _on("parabola", "x1", "x2", "x3") + [("times", ("d", 1, 2))], "u",
                      {"x1": v1, "x2": v2, "x3": v3, "d": vd}, vt, True, "the parabola, D = (d, 2 d) off it",
                      _decoys(rng))
    v1, v2, vt = _spread(rng, 3)
    yield _proof_case("ellipse", _on("ellipse", "g1", -3, "g2") + _fixed((3, 3)), "t", {"g1": v1, "g2": v2}, vt,
                      True, "an ellipse, D = (3, 3) off it", _decoys(rng))


def proof_off_simple():
    yield _proof_case("circle", _fixed((1, 0), (0, 1), (-1, 0), (1, 1)), "t", {}, 2.0, True,
                      "the unit circle, D = (1, 1) off it", DECOYS)
    yield _proof_case("parabola", _fixed((0, 0), (1, 1), (2, 4), (1, 2)), "t", {}, 3.0, True,
                      "the parabola, D = (1, 2) off it", DECOYS)


def proof_examples():
    values = {"a": 0.5, "b": 2.0, "c": -1.5, "d": 3.0}
    yield _proof_case("circle", _on("circle", "a", "b", "c", "d"), "t", values, 0.25, False,
                      "the unit circle, A..D = P(a), P(b), P(c), P(d)", DECOYS)
    yield _proof_case("circle", _fixed((1, 0), (0, 1)) + _on("circle", "c", "d"), "t",
                      {"c": -1.5, "d": 3.0}, 0.0, False, "A = (1, 0) = P(0), evaluated at t = 0: t must be gone",
                      DECOYS, t_ref=0.25)
    yield _proof_case("circle", _on("circle", "a", "b", "c") + _fixed((2, 1)), "t",
                      {"a": 0.5, "b": 2.0, "c": -1.5}, 0.25, True, "D = (2, 1) is off the circle: t stays", DECOYS)


def _proof_reference(P, A, B, C, D, extra):
    return invariants.pencil_cross_ratio(extra["P_ref"], A, B, C, D)


#: Parts (numbers, symbols, operations) a proof's answer may have: the cross ratio of four points of a conic, t
#: cancelled, is a quotient of four differences of their parameters (about 25 parts; 33 expanded). A number put in
#: for t leaves the whole determinant quotient, ten times that (and its 0/0 where P(t) meets A..D).
SIMPLIFIED_PARTS = 100


def compare_proof(expected, got, case):
    """The value must match; t must be gone ("t cancels") or still there ("t stays").

    Gone means cancelled: the answer must also be simplified (``SIMPLIFIED_PARTS``), which an expression
    with a number substituted for t is not, whatever the number. A misconception's answer may say
    otherwise about t: (value, t left in it); it is compared on the value and t alone.
    """
    kind, name = case.tags
    mutant = isinstance(expected, tuple)
    value, keeps_t = expected if mutant else (expected, kind == "t stays")
    check = symbolic(rtol=1e-8, atol=1e-10, must_contain=(name,) if keeps_t else (),
                     must_not_contain=() if keeps_t else (name,),
                     max_parts=None if keeps_t or mutant else SIMPLIFIED_PARTS)
    reason = check(value, got, case)
    if reason and "not simplified" in reason:
        reason += f"; putting a number in for {name} proves nothing: cancel the {name}-dependent factors"
    return reason


compare_proof.tolerance = (1e-8, 1e-10)


def proof_not_simplified(f):
    def chasles_proof(P, A, B, C, D, extra):
        a, b, c, d = (np.asarray(X, dtype=float) - np.asarray(P, dtype=float) for X in (A, B, C, D))
        cross = lambda u, w: u[0] * w[1] - u[1] * w[0]  # noqa: E731
        with np.errstate(all="ignore"):
            return float(cross(a, c) * cross(b, d) / (cross(b, c) * cross(a, d))), True
    return chasles_proof


def proof_t_substituted(f):
    def chasles_proof(P, A, B, C, D, extra):
        a, b, c, d = (np.asarray(X, dtype=float) - np.asarray(extra["P0"], dtype=float) for X in (A, B, C, D))
        cross = lambda u, w: u[0] * w[1] - u[1] * w[0]  # noqa: E731
        with np.errstate(all="ignore"):
            return float(cross(a, c) * cross(b, d) / (cross(b, c) * cross(a, d))), False
    return chasles_proof


def proof_closed_form(f):
    def chasles_proof(P, A, B, C, D, extra):
        a, b, c, d = extra["abcd"]
        with np.errstate(all="ignore"):
            return float(np.float64(a - c) * (b - d) / ((b - c) * (a - d))), False
    return chasles_proof


def proof_points_reordered(f):
    def chasles_proof(P, A, B, C, D, extra):
        return 1.0 / f(P, A, B, C, D, extra)
    return chasles_proof


_PROOF_DET = '''
def chasles_proof(P, A, B, C, D, t):
    def det(u, w):
        return u[0] * w[1] - u[1] * w[0]

    va, vb, vc, vd = (X - P for X in (A, B, C, D))
'''

PLANT_NOT_SIMPLIFIED = _PROOF_DET + '''
    return det(va, vc) * det(vb, vd) / (det(vb, vc) * det(va, vd))
'''

PLANT_T_SUBSTITUTED = _PROOF_DET + '''
    return (det(va, vc) * det(vb, vd) / (det(vb, vc) * det(va, vd))).subs(t, 0)
'''

PLANT_CLOSED_FORM = '''
def chasles_proof(P, A, B, C, D, t):
    a, b, c, d = sp.symbols("a b c d", real=True)
    return (a - c) * (b - d) / ((b - c) * (a - d))
'''

PLANT_REORDERED = '''
def chasles_proof(P, A, B, C, D, t):
    def det(u, w):
        return sp.factor(u[0] * w[1] - u[1] * w[0])

    va, vb, vc, vd = (X - P for X in (A, B, C, D))
    return sp.factor(sp.cancel(det(va, vd) * det(vb, vc) / (det(vb, vd) * det(va, vc))))
'''


TASKS = [
    Task("cross_ratio_1d", invariants.cross_ratio_1d, [
        Group("random distinct numbers", 0.5, cross_ratio_1d_cases, cross_ratio_1d_simple),
        Group("A, B separate C, D: a negative cross ratio", 0.25, cross_ratio_1d_negative_cases,
              cross_ratio_1d_negative_simple),
        Group("coincident points raise ValueError", 0.25, cross_ratio_1d_bad_cases, cross_ratio_1d_bad_simple),
    ], examples=cross_ratio_1d_examples, forbid=NO_SYMPY, misconceptions=[
        Misconception("the points in another order", "Your value is 1/tau, (AD/BD) / (AC/BC): the cross ratio "
                      "is (AC/BC) / (AD/BD) = (c - a)(d - b) / ((c - b)(d - a)).", CROSS, cr1d_reciprocal),
        Misconception("unsigned lengths", "Your value is |tau|: with lengths instead of signed coordinates the "
                      "sign is lost, and it is negative exactly when A, B separate C, D.", CROSS, cr1d_unsigned),
        Misconception("no check of coincident points", "Two coinciding points make the cross ratio 0, 1 or "
                      "infinite whatever the others do: raise ValueError.", CROSS, cr1d_no_check),
    ]),
    Task("cross_ratio", invariants.cross_ratio, [
        Group("collinear points in 2-D and 3-D", 1, cross_ratio_cases, cross_ratio_simple),
        Group("A, B separate C, D: a negative cross ratio", 0.5, cross_ratio_negative_cases,
              cross_ratio_negative_simple),
        Group("coincident or non-collinear points raise ValueError", 0.5, cross_ratio_bad_cases,
              cross_ratio_bad_simple),
    ], compare=close(rtol=1e-8, atol=1e-10), examples=cross_ratio_examples, forbid=NO_SYMPY, misconceptions=[
        Misconception("unsigned lengths (distances)", "Your value is |tau|: distances |AC| lose the sign; use "
                      "signed coordinates along the line, and tau < 0 when A, B separate C, D.", CROSS, cr_unsigned),
        Misconception("the points in another order", "Your value is 1/tau, (AD/BD) / (AC/BC): the cross ratio is "
                      "(AC/BC) / (AD/BD).", CROSS, cr_reciprocal),
        Misconception("no check of collinearity", "Four points off a common line have no cross ratio: raise "
                      "ValueError when the second singular value is not tiny.", CROSS, cr_no_collinearity_check),
    ]),
    Task("line_intersection", invariants.line_intersection, [
        Group("random lines", 0.75, line_cases, line_simple),
        Group("parallel lines or a zero direction raise ValueError", 0.25, line_bad_cases, line_bad_simple),
    ], examples=line_examples, forbid=NO_SYMPY, misconceptions=[
        Misconception("a sign slip in Cramer's rule", "Your point is P1 - s d1, the intersection reflected "
                      "through P1: s = ((P2 - P1) x d2) / (d1 x d2), and the point is P1 + s d1.", LINES,
                      line_sign_slip),
        Misconception("t's formula used for s", "Your point is P1 + t d1 with t, the parameter on the second "
                      "line: s = ((P2 - P1) x d2) / (d1 x d2) belongs to the first.", LINES, line_t_for_s),
        Misconception("no check for parallel lines", "Parallel lines (or a zero direction) have no single "
                      "intersection: raise ValueError when d1 x d2 is tiny.", LINES, line_no_check),
    ]),
    Task("pencil_cross_ratio", invariants.pencil_cross_ratio, [
        Group("random pencils", 1.5, pencil_cases, pencil_simple),
        Group("a point at O or two coinciding lines raise ValueError", 0.5, pencil_bad_cases, pencil_bad_simple),
    ], compare=close(rtol=1e-8, atol=1e-10), examples=pencil_examples, forbid=NO_SYMPY, misconceptions=[
        Misconception("angles instead of sines", "Your cross ratio uses the angles themselves; the pencil's is "
                      "sin AOC sin BOD / (sin BOC sin AOD), with the sines as cross products.", PENCILS,
                      pencil_angles),
        Misconception("unsigned sines", "Your value is |tau|: the sines (cross products) are signed, and tau < 0 "
                      "when the lines OA, OB separate OC, OD.", PENCILS, pencil_unsigned),
        Misconception("no check of degenerate pencils", "A point at O, or two lines that coincide, leave the "
                      "pencil undefined: raise ValueError.", PENCILS, pencil_no_check),
    ]),
    Task("apply_homography", invariants.apply_homography, [
        Group("random homographies", 0.75, homography_cases, homography_simple),
        Group("a point sent to infinity raises ValueError", 0.25, homography_bad_cases, homography_bad_simple),
    ], examples=homography_examples, forbid=NO_SYMPY, misconceptions=[
        Misconception("no division by w", "Your points are x' and y' without the division by w: a homography "
                      "maps (x, y) to (x'/w, y'/w).", CONICS, homography_no_division),
        Misconception("H transposed", "Your points are those of H^T: with one point per row, the product is "
                      "pts_h @ H.T, not pts_h @ H.", CONICS, homography_transposed),
        Misconception("no check of w = 0", "A point with w = 0 goes to infinity: raise ValueError instead of "
                      "dividing by zero.", CONICS, homography_no_check),
    ]),
    Task("chasles_check", _chasles, [
        Group("points on one conic", 1, chasles_cases, chasles_simple),
        Group("a point off the conic", 0.5, chasles_off_cases, chasles_off_simple),
        Group("differences near the tolerance", 0.5, chasles_near_cases),
    ], examples=chasles_examples, forbid=NO_SYMPY, misconceptions=[
        Misconception("exact equality", "Your check compares k1 == k2 exactly: rounding makes two pencils of "
                      "one conic differ in their last digits, so compare with the tolerance "
                      "1e-9 max(1, |k1|).", CHASLES, chasles_exact),
        Misconception("an absolute tolerance", "Your tolerance is 1e-9 whatever the size of k1; it must grow "
                      "with it: |k1 - k2| <= 1e-9 max(1, |k1|).", CHASLES, chasles_absolute),
        Misconception("a relative tolerance without the 1", "Your tolerance 1e-9 |k1| shrinks to nothing for a "
                      "small cross ratio: use 1e-9 max(1, |k1|).", CHASLES, chasles_relative),
        Misconception("both pencils from P1", "Your check compares the pencil from P1 with itself: the second "
                      "pencil has its centre at P2.", CHASLES, chasles_same_point),
    ]),
    Task("chasles_proof", _proof_reference, [
        Group("points on a conic: t cancels", 2, proof_cases, proof_simple),
        Group("a point off the conic: t stays", 1, proof_off_cases, proof_off_simple),
    ], compare=compare_proof, symbolic=True, examples=proof_examples, misconceptions=[
        Misconception("not simplified", "Your expression still contains t: the proof is that it cancels, so "
                      "factor each determinant and cancel the quotient (sp.factor, sp.cancel).", CHASLES,
                      proof_not_simplified, plant=PLANT_NOT_SIMPLIFIED),
        Misconception("t substituted instead of cancelled", "Your expression is the cross ratio at t = 0: a "
                      "value put in for t proves nothing (and fails where P(0) is one of A..D); simplify so that "
                      "t cancels.", CHASLES, proof_t_substituted, plant=PLANT_T_SUBSTITUTED),
        Misconception("a closed form written in a, b, c, d", "Your answer is a formula in a, b, c, d, not the "
                      "cross ratio of the points you were given: compute it from P, A, B, C, D themselves.",
                      CHASLES, proof_closed_form, plant=PLANT_CLOSED_FORM),
        Misconception("the points in another order", "Your value is 1/tau, (sin AOD sin BOC) / (sin BOD sin "
                      "AOC): the pencil's cross ratio is sin AOC sin BOD / (sin BOC sin AOD).", PENCILS,
                      proof_points_reordered, plant=PLANT_REORDERED),
    ]),
]
