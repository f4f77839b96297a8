"""Tests for camtheory.invariants: cross ratios, pencils, conics (Chasles) and homographies.

The invariance tests build their projective maps and their pinhole camera here,
with numpy (scipy only for random rotations), and also check that lengths DO
change under those maps -- otherwise an "invariant" test could pass for a map
that preserves everything.
"""

import warnings
import itertools

import cv2
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from camtheory.invariants import (
    apply_homography,
    conic_cross_ratio,
    conic_from_ellipse,
    conic_length_scale,
    conic_residual,
    cross_ratio,
    cross_ratio_1d,
    ellipse_points,
    fit_conic,
    inscribed_cross_ratio,
    is_on_conic,
    line_intersection,
    pencil_cross_ratio,
    pencil_cross_ratio_angles,
    transform_conic,
)

from camtheory import invariants
from reference import ELLIPSE, FAN, H0, ON_ELLIPSE

FAST = settings(max_examples=50, deadline=None)


def unit(theta):
    return np.array([np.cos(theta), np.sin(theta)])


def pairwise_lengths(pts):
    pts = np.asarray(pts, dtype=float)
    return np.array([np.linalg.norm(pts[i] - pts[j]) for i, j in itertools.combinations(range(len(pts)), 2)])


def shape_changed(before, after):
    """Largest change of the normalised pairwise lengths: 0 iff the map is a similarity on the points."""
    lb, la = pairwise_lengths(before), pairwise_lengths(after)
    return np.max(np.abs(lb / lb.sum() - la / la.sum()))


def unsigned_cross_ratio(A, B, C, D):
    """The notes' formula with plain (unsigned) distances."""
    dist = lambda P, Q: np.linalg.norm(np.asarray(P, float) - np.asarray(Q, float))  # noqa: E731
    return (dist(A, C) / dist(B, C)) / (dist(A, D) / dist(B, D))


@st.composite
def line_params(draw):
    """Four distinct parameters on a line, in random order (gaps >= 0.2)."""
    start = draw(st.floats(-5, 5))
    gaps = draw(st.lists(st.floats(0.2, 4), min_size=3, max_size=3))
    t = start + np.concatenate([[0.0], np.cumsum(gaps)])
    order = draw(st.permutations(range(4)))
    return t[list(order)]


@st.composite
def homographies(draw):
    """A genuinely projective 2-D map (nonzero last row), reasonably conditioned."""
    a, b, d, e = (draw(st.floats(-0.5, 0.5)) for _ in range(4))
    c, f = draw(st.floats(-5, 5)), draw(st.floats(-5, 5))
    g, h = draw(st.floats(-0.3, 0.3)), draw(st.floats(-0.3, 0.3))
    assume(abs(g) + abs(h) > 0.02)
    H = np.array([[1 + a, b, c], [d, 1 + e, f], [g, h, 1.0]])
    assume(np.linalg.cond(H) < 1e4)
    return H


# ----------------------------------------------------------------- cross ratio: values and identities


def test_hand_values():
    # 0, 1, 2, 3: (2 * 2) / (1 * 3).
    assert cross_ratio_1d(0, 1, 2, 3) == pytest.approx(4 / 3)
    # Harmonic range: C = 1/2 and D = 2 are harmonic conjugates w.r.t. A = -1, B = 1.
    assert cross_ratio_1d(-1, 1, 0.5, 2) == pytest.approx(-1.0)
    # Same numbers as 2-D and 3-D points on slanted lines.
    d2, d3 = np.array([3.0, -4.0]), np.array([1.0, 2.0, 2.0])
    P2 = [np.array([1.0, 1.0]) + t * d2 for t in (0, 1, 2, 3)]
    P3 = [np.array([0.0, 5.0, -1.0]) + t * d3 for t in (-1, 1, 0.5, 2)]
    assert cross_ratio(*P2) == pytest.approx(4 / 3)
    assert cross_ratio(*P3) == pytest.approx(-1.0)


def test_sign_is_negative_exactly_when_the_pairs_separate():
    # C between A and B, D outside: AB separates CD.
    assert cross_ratio_1d(0, 2, 1, 3) < 0
    assert cross_ratio_1d(0, 3, 1, 2) > 0


@FAST
@given(t=line_params(), base=st.lists(st.floats(-5, 5), min_size=3, max_size=3),
       direction=st.lists(st.floats(-2, 2), min_size=3, max_size=3))
def test_absolute_value_is_the_unsigned_formula_and_matches_1d(t, base, direction):
    d = np.array(direction)
    assume(np.linalg.norm(d) > 0.3)
    P = [np.array(base) + ti * d for ti in t]
    value = cross_ratio(*P)
    assert abs(value) == pytest.approx(unsigned_cross_ratio(*P), rel=1e-9)
    # Independent of where the line starts and how it is parametrised.
    assert value == pytest.approx(cross_ratio_1d(*t), rel=1e-9)


@FAST
@given(t=line_params())
def test_classical_permutation_identities(t):
    a, b, c, d = t
    k = cross_ratio_1d(a, b, c, d)
    # Textbook identities of the cross ratio (A, B; C, D).
    assert cross_ratio_1d(b, a, d, c) == pytest.approx(k, rel=1e-9)
    assert cross_ratio_1d(c, d, a, b) == pytest.approx(k, rel=1e-9)
    assert cross_ratio_1d(a, b, d, c) == pytest.approx(1 / k, rel=1e-9)
    assert cross_ratio_1d(a, c, b, d) == pytest.approx(1 - k, rel=1e-9, abs=1e-12)


def test_batched_and_broadcast():
    rng = np.random.default_rng(0)
    t = rng.uniform(-5, 5, size=(6, 4)) + np.arange(4) * 11  # distinct
    P0, d = rng.normal(size=(6, 3)), rng.normal(size=(6, 3))
    pts = [P0 + t[:, [k]] * d for k in range(4)]
    batched = cross_ratio(*pts)
    assert batched.shape == (6,)
    np.testing.assert_allclose(batched, [cross_ratio_1d(*row) for row in t], rtol=1e-9)
    # One fixed A, B, C against many D.
    D = np.linspace(4, 9, 5)
    np.testing.assert_allclose(cross_ratio_1d(0.0, 1.0, 2.0, D), [cross_ratio_1d(0, 1, 2, x) for x in D])


# ----------------------------------------------------------------- invariance under projective maps


@FAST
@given(t=line_params(), alpha=st.floats(-10, 10), beta=st.floats(0.5, 50), flip=st.booleans(),
       margin=st.floats(0.5, 20), pole_left=st.booleans())
def test_invariant_under_1d_projective_maps(t, alpha, beta, flip, margin, pole_left):
    # Every non-affine 1-D projective map is t -> alpha + beta / (t - p); keep the pole p off the points.
    p = t.min() - margin if pole_left else t.max() + margin
    beta = -beta if flip else beta
    t2 = alpha + beta / (t - p)
    assert cross_ratio_1d(*t2) == pytest.approx(cross_ratio_1d(*t), rel=1e-8)
    assert shape_changed(t[:, None], t2[:, None]) > 1e-4, "lengths should not be preserved"


@FAST
@given(t=line_params(), H=homographies(), P0=st.lists(st.floats(-5, 5), min_size=2, max_size=2),
       theta=st.floats(0, np.pi))
def test_invariant_under_2d_homographies(t, H, P0, theta):
    d = unit(theta)
    P = np.array(P0) + t[:, None] * d
    w = np.c_[P, np.ones(4)] @ H[2]
    assume(np.all(w > 0.2))  # the segment stays on one side of the vanishing line
    assume(abs(H[2, :2] @ d) > 0.02)  # not parallel to the vanishing line, where H acts affinely
    Q = apply_homography(H, P)
    assert cross_ratio(*Q) == pytest.approx(cross_ratio(*P), rel=1e-7)
    assert shape_changed(P, Q) > 1e-6, "lengths should not be preserved"


@FAST
@given(t=line_params(), seed=st.integers(0, 2**32 - 1),
       X0=st.lists(st.floats(-2, 2), min_size=3, max_size=3),
       direction=st.lists(st.floats(-1, 1), min_size=3, max_size=3),
       txy=st.lists(st.floats(-3, 3), min_size=2, max_size=2), tz=st.floats(15, 40), f=st.floats(0.5, 50))
def test_invariant_under_perspective_projection_of_a_3d_line(t, seed, X0, direction, txy, tz, f):
    d = np.array(direction)
    assume(np.linalg.norm(d) > 0.3)
    X = np.array(X0) + t[:, None] * d  # world points on a line
    R = Rotation.random(random_state=seed).as_matrix()
    T = np.array([*txy, tz])
    Xc = X @ R.T + T  # eq. 1: Xc = R X + T
    assume(np.all(Xc[:, 2] > 0.5))
    dc = R @ d
    assume(abs(dc[2]) > 0.2 * np.linalg.norm(dc))  # depth varies: a truly perspective view of the line
    # The line must miss the centre of projection, or its image is a single point.
    assume(np.linalg.norm(np.cross(Xc[0], dc)) / np.linalg.norm(dc) > 0.5)
    U = f * Xc[:, :2] / Xc[:, 2:3]  # u = f xc / zc, v = f yc / zc
    assert cross_ratio(*U) == pytest.approx(cross_ratio(*X), rel=1e-7)
    assert shape_changed(X, U) > 1e-6, "length ratios should change under perspective"


# ----------------------------------------------------------------- cross ratio: bad input


@pytest.mark.parametrize(
    "pair, effect",
    [
        ((0, 1), "1 whatever"),
        ((2, 3), "1 whatever"),
        ((0, 2), "0"),
        ((1, 3), "0"),
        ((1, 2), "infinite"),
        ((0, 3), "infinite"),
    ],
)
def test_coinciding_points_are_named(pair, effect):
    names = "ABCD"
    t = [0.0, 1.0, 3.0, 7.0]
    t[pair[1]] = t[pair[0]]
    pts = [np.array([ti, 2 * ti]) for ti in t]
    msg = f"points {names[pair[0]]} and {names[pair[1]]} must be distinct, got .*cross ratio {effect}"
    with pytest.raises(ValueError, match=msg):
        cross_ratio(*pts)
    with pytest.raises(ValueError, match=f"values {names[pair[0]].lower()} and {names[pair[1]].lower()} must be distinct"):
        cross_ratio_1d(*t)


def test_cross_ratio_1d_talks_about_values_not_points():
    # _check_four_distinct took `what` but did not pass it on: four coordinates were called "points".
    with pytest.raises(ValueError) as info:
        cross_ratio_1d(0, 0, 2, 3)
    message = str(info.value)
    assert message.startswith("values a and b must be distinct, got a == b")
    assert "four distinct values are needed" in message and "points" not in message


def test_nearly_coinciding_points_use_a_relative_tolerance():
    # Far from the origin and at a large scale: the same relative gap.
    with pytest.raises(ValueError, match="b and c must be distinct"):
        cross_ratio_1d(1e6, 1e6 + 1e3, 1e6 + 1e3 * (1 + 1e-12), 1e6 + 5e3)
    assert np.isfinite(cross_ratio_1d(1e6, 1e6 + 1e3, 1e6 + 2e3, 1e6 + 5e3))


def test_bad_inputs_raise():
    A, B, C, D = ([0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [4.0, 0.0])
    with pytest.raises(ValueError, match="must be collinear.*deviation"):
        cross_ratio(A, B, [2.0, 0.1], D)
    with pytest.raises(ValueError, match="same dimension"):
        cross_ratio(A, B, C, [4.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="broadcastable"):
        cross_ratio(np.zeros((3, 2)), B, C, np.ones((2, 2)))
    with pytest.raises(ValueError, match=r"D must have shape \(\.\.\., 2\) or \(\.\.\., 3\)"):
        cross_ratio(A, B, C, [1.0, 2.0, 3.0, 4.0])
    with pytest.raises(ValueError, match="C must be finite"):
        cross_ratio(A, B, [np.nan, 0.0], D)
    with pytest.raises(ValueError, match="d must be finite"):
        cross_ratio_1d(0, 1, 2, np.inf)
    with pytest.raises(ValueError, match="must not all coincide"):
        cross_ratio(A, A, A, A)
    with pytest.raises(ValueError, match="rtol must be positive"):
        cross_ratio(A, B, C, D, rtol=-1)
    # The batch index of the offending set is reported.
    Cb = np.array([[2.0, 0.0], [1.0, 0.0]])
    with pytest.raises(ValueError, match=r"B and C must be distinct, got B == C .*1 of 2 sets; first at batch index \(1,\)"):
        cross_ratio(A, B, Cb, D)


# ----------------------------------------------------------------- pencils


@st.composite
def pencil_angles(draw):
    """Four line angles, pairwise at least 0.1 rad apart modulo pi, in random order."""
    start = draw(st.floats(0, np.pi))
    gaps = draw(st.lists(st.floats(0.1, 0.9), min_size=3, max_size=3))
    t = start + np.concatenate([[0.0], np.cumsum(gaps)])  # spans <= 2.7 < pi - 0.1
    return [float(t[k]) for k in draw(st.permutations(range(4)))]


@FAST
@given(O=st.lists(st.floats(-5, 5), min_size=2, max_size=2),
       angles=pencil_angles(),
       radii=st.lists(st.floats(0.2, 5) | st.floats(-5, -0.2), min_size=4, max_size=4),
       Q=st.lists(st.floats(-10, 10), min_size=2, max_size=2), phi=st.floats(0, np.pi),
       Q2=st.lists(st.floats(-10, 10), min_size=2, max_size=2), phi2=st.floats(0, np.pi))
def test_pencil_equals_cross_ratio_on_any_transversal(O, angles, radii, Q, phi, Q2, phi2):
    O = np.array(O)
    dirs = [unit(a) for a in angles]
    sin = lambda u, v: abs(u[0] * v[1] - u[1] * v[0])  # noqa: E731
    # Points on either side of O: they only pick the lines.
    pts = [O + r * u for r, u in zip(radii, dirs)]
    value = pencil_cross_ratio(O, *pts)
    assert value == pytest.approx(pencil_cross_ratio_angles(*angles), rel=1e-9)
    for Qk, phik in ((Q, phi), (Q2, phi2)):
        e = unit(phik)
        assume(all(sin(e, u) > 0.05 for u in dirs))
        Qk = np.array(Qk)
        assume(abs(e[0] * (O - Qk)[1] - e[1] * (O - Qk)[0]) > 0.5)  # the transversal misses O
        hits = [line_intersection(O, u, Qk, e) for u in dirs]
        assert cross_ratio(*hits) == pytest.approx(value, rel=1e-7)


def test_pencil_hand_value_from_a_transversal():
    # Lines from O = (0, 1) through 0, 1, 2, 3 on the x-axis.
    O = [0.0, 1.0]
    pts = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]]
    assert pencil_cross_ratio(O, *pts) == pytest.approx(4 / 3)
    # Same lines, points taken beyond O or nearer to it.
    far = [[0.0, 3.0], [-2.0, 3.0], [1.0, 0.5], [6.0, -1.0]]
    assert pencil_cross_ratio(O, *far) == pytest.approx(4 / 3)


def test_pencil_angles_only_matter_modulo_pi():
    t = np.array([0.1, 0.5, 1.2, 2.0])
    k = pencil_cross_ratio_angles(*t)
    assert pencil_cross_ratio_angles(t[0] + np.pi, t[1], t[2] - 3 * np.pi, t[3]) == pytest.approx(k, rel=1e-12)
    assert pencil_cross_ratio_angles(*(t + 0.7)) == pytest.approx(k, rel=1e-12)  # rotating the pencil


def test_pencil_bad_inputs():
    O = [0.0, 0.0]
    with pytest.raises(ValueError, match="C must differ from the centre O"):
        pencil_cross_ratio(O, [1, 0], [0, 1], O, [1, 1])
    with pytest.raises(ValueError, match="lines OA and OC must be distinct"):
        pencil_cross_ratio(O, [1, 0], [0, 1], [-3, 0], [1, 1])
    with pytest.raises(ValueError, match=r"O must have shape \(\.\.\., 2\)"):
        pencil_cross_ratio([0.0, 0.0, 0.0], [1, 0], [0, 1], [1, 2], [1, 1])
    with pytest.raises(ValueError, match="lines t2 and t4 must be distinct"):
        pencil_cross_ratio_angles(0.0, 0.4, 1.0, 0.4 + np.pi)
    with pytest.raises(ValueError, match="t3 must be finite"):
        pencil_cross_ratio_angles(0.0, 0.4, np.nan, 2.0)


def test_line_intersection():
    rng = np.random.default_rng(1)
    P1, d1, P2, d2 = rng.normal(size=(4, 10, 2))
    X = line_intersection(P1, d1, P2, d2)
    # Independent solve of P1 + s d1 = P2 + t d2.
    for k in range(10):
        s, _ = np.linalg.solve(np.c_[d1[k], -d2[k]], P2[k] - P1[k])
        np.testing.assert_allclose(X[k], P1[k] + s * d1[k], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(line_intersection([0, 1], [1, 0], [2, 0], [0, 5]), [2.0, 1.0])
    with pytest.raises(ValueError, match="must not be parallel"):
        line_intersection([0, 0], [1, 1], [1, 0], [-2, -2])
    with pytest.raises(ValueError, match="d2 must be a nonzero direction"):
        line_intersection([0, 0], [1, 1], [1, 0], [0, 0])


# ----------------------------------------------------------------- conics


@st.composite
def ellipses(draw):
    center = [draw(st.floats(-5, 5)), draw(st.floats(-5, 5))]
    axes = [draw(st.floats(0.5, 5)), draw(st.floats(0.5, 5))]
    return center, axes, draw(st.floats(0, np.pi))


def test_ellipse_conic_sign_and_scale():
    C = conic_from_ellipse([1.0, -2.0], [3.0, 1.0], 0.3)
    x = lambda p: np.array([*p, 1.0])  # noqa: E731
    assert x([1.0, -2.0]) @ C @ x([1.0, -2.0]) == pytest.approx(-1.0)  # centre
    on = ellipse_points([1.0, -2.0], [3.0, 1.0], 0.3, np.linspace(0, 6, 9))
    np.testing.assert_allclose([x(p) @ C @ x(p) for p in on], 0.0, atol=1e-12)
    # End of the major axis lies along the angle.
    np.testing.assert_allclose(ellipse_points([1.0, -2.0], [3.0, 1.0], 0.3, 0.0), [1 + 3 * np.cos(0.3), -2 + 3 * np.sin(0.3)])
    assert ellipse_points([0, 0], [1, 1], 0, np.zeros((4, 5))).shape == (4, 5, 2)


def test_length_scale_hand_values():
    r = 2.5
    assert conic_length_scale(conic_from_ellipse([7.0, -1.0], [r, r], 0.0)) == pytest.approx(r / 3)
    p = 0.75  # parabola y = x^2 / (4p): radius of curvature 2p at the vertex
    assert conic_length_scale([[1, 0, 0], [0, 0, -2 * p], [0, -2 * p, 0]]) == pytest.approx(2 * p)
    line_pair = np.array([[0, 0.5, 0], [0.5, 0, 0], [0, 0, 0]])  # xy = 0
    assert conic_length_scale(line_pair) == 0.0
    # Unchanged by the scale of C.
    C = conic_from_ellipse([1, 2], [4, 1], 1.0)
    assert conic_length_scale(-7 * C) == pytest.approx(conic_length_scale(C))


def test_residual_is_the_distance_to_first_order():
    C = conic_from_ellipse([3.0, 4.0], [2.0, 2.0], 0.0)  # circle, radius 2
    for delta in (1e-3, -1e-4, 1e-6):
        p = np.array([3.0, 4.0]) + (2.0 + delta) * unit(0.8)
        assert conic_residual(C, p) == pytest.approx(abs(delta), rel=abs(delta))
    assert np.isinf(conic_residual(C, [3.0, 4.0]))  # centre: no gradient
    assert not is_on_conic(C, [3.0, 4.0])


def test_thin_conic_far_from_the_origin_is_judged_up_to_rounding():
    # A thin ellipse (axes 1 and 0.01) centred far away: x^T C x cancels terms of
    # size 1e8, so exact points leave a rounding residual above rtol * L.
    e = ([300.0, -400.0], [1.0, 0.01], 0.3)
    C = conic_from_ellipse(*e)
    pts = ellipse_points(*e, np.linspace(0, 6, 25))
    assert np.all(is_on_conic(C, pts))
    # An outward step of 1e-3 of each semi-axis is far above the rounding level (about 1e-7 here).
    off = pts + 1e-3 * (pts - np.array(e[0]))
    assert not np.any(is_on_conic(C, off))


@FAST
@given(e=ellipses(), t=st.lists(st.floats(0, 2 * np.pi), min_size=1, max_size=8), k=st.floats(-10, 10))
def test_is_on_conic_for_ellipse_points(e, t, k):
    assume(abs(k) > 0.1)
    C = conic_from_ellipse(*e)
    pts = ellipse_points(*e, np.array(t))
    assert np.all(is_on_conic(k * C, pts))
    # Moved off the curve by a small fraction of the conic's size: no longer on it.
    normal = pts - np.array(e[0])
    off = pts + 1e-5 * conic_length_scale(C) * normal / np.linalg.norm(normal, axis=1, keepdims=True)
    assert not np.any(is_on_conic(C, off))


def test_is_on_conic_degenerate_needs_atol():
    xy0 = np.array([[0, 0.5, 0], [0.5, 0, 0], [0, 0, 0]])
    pts = np.array([[0.0, 3.0], [2.0, 0.0]])
    assert np.all(is_on_conic(xy0, pts))  # exactly on: residual 0
    assert not np.any(is_on_conic(xy0, pts + 1e-9))
    assert np.all(is_on_conic(xy0, pts + 1e-9, atol=1e-6))


@FAST
@given(e=ellipses(), t0=st.floats(0, 2 * np.pi), k=st.integers(5, 12))
def test_fit_conic_recovers_ellipses(e, t0, k):
    C = conic_from_ellipse(*e)
    pts = ellipse_points(*e, t0 + np.linspace(0, 2 * np.pi, k, endpoint=False))
    F = fit_conic(pts)
    expected = C / np.linalg.norm(C)  # ellipse: positive trace of Q, so the sign agrees
    np.testing.assert_allclose(F, expected, atol=1e-8)


def test_fit_conic_exact_with_five_points_and_other_conic_types():
    # Hyperbola xy = 1.
    x = np.array([0.5, 1.0, 2.0, -1.0, -3.0])
    F = fit_conic(np.c_[x, 1 / x])
    H = np.array([[0, 0.5, 0], [0.5, 0, 0], [0, 0, -1.0]])
    assert np.allclose(F, H / np.linalg.norm(H), atol=1e-10) or np.allclose(F, -H / np.linalg.norm(H), atol=1e-10)
    # Parabola y = x^2.
    x = np.array([-2.0, -1.0, 0.0, 1.5, 3.0, 4.0])
    F = fit_conic(np.c_[x, x**2])
    Pm = np.array([[1, 0, 0], [0, 0, -0.5], [0, -0.5, 0.0]])
    np.testing.assert_allclose(F, Pm / np.linalg.norm(Pm), atol=1e-10)


def test_fit_conic_with_noise_against_opencv():
    rng = np.random.default_rng(2)
    center, axes, angle = [320.0, 240.0], [120.0, 45.0], 0.6
    pts = ellipse_points(center, axes, angle, rng.uniform(0, 2 * np.pi, 200))
    pts += rng.normal(scale=0.05, size=pts.shape)
    F = fit_conic(pts)
    # OpenCV's ellipse fit as an independent oracle: full axes in pixels, angle in degrees.
    (cx, cy), (w, h), deg = cv2.fitEllipse(pts.astype(np.float32))
    Ccv = conic_from_ellipse([cx, cy], [w / 2, h / 2], np.deg2rad(deg))
    np.testing.assert_allclose(F, Ccv / np.linalg.norm(Ccv), atol=1e-4)
    C = conic_from_ellipse(center, axes, angle)
    np.testing.assert_allclose(F, C / np.linalg.norm(C), atol=1e-4)


@pytest.mark.parametrize(
    "pts, match",
    [
        ([[0, 0], [1, 0], [0, 1], [1, 1]], "at least 5 points.*got 4"),
        ([[0, 0], [1, 1], [2, 2], [3, 3], [4, 4]], "must determine a unique conic"),  # five collinear
        ([[0, 0], [1, 0], [2, 0], [3, 0], [0, 1]], "must determine a unique conic"),  # four collinear and one more
        ([[0, 0], [1, 0], [2, 0], [0, 1], [1, 2]], "must not lie on a degenerate conic"),  # three collinear: a line pair
        ([[0, 0], [1, 0], [0, 1], [1, 2], [1, 2]], "must determine a unique conic"),  # a repeated point
        ([[1, 1]] * 6, "must not all coincide"),
        ([[0, 0], [1, 0], [0, 1], [1, 2], [np.nan, 2]], "points must be finite"),
        (np.zeros((6, 3)), r"points must have shape \(N, 2\)"),
    ],
)
def test_fit_conic_bad_input(pts, match):
    with pytest.raises(ValueError, match=match):
        fit_conic(pts)


def test_conic_input_checks():
    with pytest.raises(ValueError, match="C must be symmetric"):
        conic_length_scale([[1, 2, 0], [0, 1, 0], [0, 0, -1]])
    with pytest.raises(ValueError, match="nonzero"):
        conic_residual(np.zeros((3, 3)), [0, 0])
    with pytest.raises(ValueError, match=r"C must have shape \(3, 3\)"):
        is_on_conic(np.eye(2), [0, 0])
    with pytest.raises(ValueError, match="axes must be positive"):
        conic_from_ellipse([0, 0], [1, 0], 0.0)
    with pytest.raises(ValueError, match="t must be finite"):
        ellipse_points([0, 0], [1, 1], 0.0, [0.0, np.inf])


# ----------------------------------------------------------------- Chasles' theorem


@st.composite
def chasles_setups(draw):
    """An ellipse, four points A..D on it and several further points P on it."""
    e = draw(ellipses())
    t0 = draw(st.floats(0, 2 * np.pi))
    gaps = draw(st.lists(st.floats(0.3, 1.2), min_size=3, max_size=3))
    tA = t0 + np.concatenate([[0.0], np.cumsum(gaps)])
    # P anywhere on the rest of the ellipse, and one between A and B.
    rest = draw(st.lists(st.floats(0.05, 0.95), min_size=2, max_size=4))
    arc = 2 * np.pi - (tA[3] - tA[0])
    tP = np.array([tA[3] + s * arc for s in rest] + [tA[0] + draw(st.floats(0.2, 0.8)) * gaps[0]])
    return e, tA, tP


@FAST
@given(setup=chasles_setups())
def test_chasles_value_does_not_depend_on_P(setup):
    e, tA, tP = setup
    A, B, C, D = ellipse_points(*e, tA)
    P = ellipse_points(*e, tP)
    values = conic_cross_ratio(P, A, B, C, D, conic=conic_from_ellipse(*e))
    assert values.shape == (len(tP),)
    np.testing.assert_allclose(values, values[0], rtol=1e-7)
    # It is the pencil cross ratio seen from P, i.e. the cross ratio on a transversal.
    hits = [line_intersection(P[0], X - P[0], [0.0, 100.0], [1.0, 0.01]) for X in (A, B, C, D)]
    assert cross_ratio(*hits) == pytest.approx(values[0], rel=1e-6)


@FAST
@given(setup=chasles_setups(), H=homographies())
def test_chasles_survives_a_homography(setup, H):
    e, tA, tP = setup
    pts = ellipse_points(*e, np.concatenate([tP, tA]))
    w = np.c_[pts, np.ones(len(pts))] @ H[2]
    assume(np.all(np.abs(w) > 0.1))
    C = conic_from_ellipse(*e)
    before = conic_cross_ratio(pts[:-4], *pts[-4:], conic=C)
    pts2 = apply_homography(H, pts)
    C2 = transform_conic(H, C)
    assert np.all(is_on_conic(C2, pts2))  # conics map to conics
    after = conic_cross_ratio(pts2[:-4], *pts2[-4:], conic=C2)
    np.testing.assert_allclose(after, before, rtol=1e-6)
    assert shape_changed(pts, pts2) > 1e-6


def test_off_the_conic_the_value_depends_on_P():
    # Control for the theorem: for P not on the conic, the pencil cross ratio moves with P.
    A, B, C, D = ellipse_points([0, 0], [1, 1], 0, [0.0, 1.0, 2.0, 4.0])
    values = [conic_cross_ratio(P, A, B, C, D) for P in ([0.0, 0.0], [0.3, -0.2], [3.0, 1.0])]
    assert abs(values[0] - values[1]) > 1e-2 and abs(values[1] - values[2]) > 1e-2
    on = conic_cross_ratio(ellipse_points([0, 0], [1, 1], 0, [5.0, 5.5]), A, B, C, D)
    np.testing.assert_allclose(on, on[0])


def test_conic_cross_ratio_bad_inputs():
    e = ([0.0, 0.0], [2.0, 1.0], 0.2)
    Cm = conic_from_ellipse(*e)
    A, B, C, D, P = ellipse_points(*e, [0.0, 1.0, 2.0, 3.5, 5.0])
    with pytest.raises(ValueError, match="P and B must be distinct"):
        conic_cross_ratio(B, A, B, C, D)
    with pytest.raises(ValueError, match="A and C must be distinct"):
        conic_cross_ratio(P, A, B, A, D, conic=Cm)
    with pytest.raises(ValueError, match="P must lie on conic"):
        conic_cross_ratio(P * 1.01, A, B, C, D, conic=Cm)
    with pytest.raises(ValueError, match="D must lie on conic"):
        conic_cross_ratio(P, A, B, C, D * 0.99, conic=Cm)
    pair = np.array([[0, 0.5, 0], [0.5, 0, 0], [0, 0, 0]])  # xy = 0
    with pytest.raises(ValueError, match="conic must be non-degenerate"):
        conic_cross_ratio([0, 1], [0, 2], [0, -1], [1, 0], [3, 0], conic=pair)
    with pytest.raises(ValueError, match="conic must be symmetric"):
        conic_cross_ratio(P, A, B, C, D, conic=Cm + np.triu(np.ones((3, 3)), 1))
    # Without a conic it still refuses collinear P, A, B (the lines PA and PB coincide).
    with pytest.raises(ValueError, match="lines PA and PB must be distinct"):
        conic_cross_ratio([0, 0], [1, 0], [2, 0], [0, 1], [1, 1])


# ----------------------------------------------------------------- homographies


def test_apply_homography_against_opencv_and_algebra():
    rng = np.random.default_rng(3)
    H = np.array([[1.1, 0.2, 3.0], [-0.1, 0.9, -2.0], [0.01, -0.02, 1.0]])
    pts = rng.uniform(-10, 10, size=(20, 2))
    ours = apply_homography(H, pts)
    theirs = cv2.perspectiveTransform(pts[None].astype(np.float64), H)[0]
    np.testing.assert_allclose(ours, theirs, rtol=1e-10)
    np.testing.assert_allclose(apply_homography(-4.0 * H, pts), ours, rtol=1e-12)  # any scale
    H2 = np.array([[0.5, 0.0, 1.0], [0.3, 1.2, 0.0], [0.0, 0.05, 1.0]])
    np.testing.assert_allclose(apply_homography(H2, ours), apply_homography(H2 @ H, pts), rtol=1e-9)
    assert apply_homography(H, pts.reshape(4, 5, 2)).shape == (4, 5, 2)


def test_apply_homography_bad_inputs():
    with pytest.raises(ValueError, match="H must be non-singular"):
        apply_homography([[1, 0, 0], [2, 0, 0], [0, 0, 1]], [[0, 0]])
    H = np.array([[1, 0, 0], [0, 1, 0], [1.0, 0, 1]])  # sends the line x = -1 to infinity
    with pytest.raises(ValueError, match="map to infinity.*2 such point"):
        apply_homography(H, [[-1.0, 0.0], [2.0, 0.0], [-1.0, 5.0]])
    with pytest.raises(ValueError, match=r"pts must have shape \(\.\.\., 2\)"):
        apply_homography(np.eye(3), [[1.0, 2.0, 3.0]])


def test_circle_is_not_a_circle_after_a_projective_map():
    C = conic_from_ellipse([0.0, 0.0], [1.0, 1.0], 0.0)
    H = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.3, 0.1, 2.0]])
    C2 = transform_conic(H, C)
    Q = C2[:2, :2]
    assert np.linalg.det(Q) > 0  # still an ellipse (the circle misses the vanishing line) ...
    assert abs(Q[0, 1]) > 1e-6 or abs(Q[0, 0] - Q[1, 1]) > 1e-6  # ... but no longer a circle
    pts = apply_homography(H, ellipse_points([0, 0], [1, 1], 0, np.linspace(0, 6, 12)))
    assert np.all(is_on_conic(C2, pts))
    with pytest.raises(ValueError, match="H must be non-singular"):
        transform_conic(np.zeros((3, 3)), C)


def test_inscribed_cross_ratio_equals_the_pencil_on_a_circle():
    theta = np.array([0.2, 1.1, 2.9, 4.0])
    A = np.column_stack([np.cos(theta), np.sin(theta)])
    for t in (5.0, 5.8):
        P = np.array([np.cos(t), np.sin(t)])
        assert inscribed_cross_ratio(theta) == pytest.approx(conic_cross_ratio(P, *A), rel=1e-12)

# -- hostile input: the adversarial QA's regression tests for this module (the cross-module input
# -- matrix is test_adversarial.py; the scene is reference.py's matrix scene) ------------------------


SCALES = [1e-300, 1e-200, 1e200, 1e300]
LINE = [np.array([t, 2.0 * t]) + [0.5, -0.25] for t in (0.0, 1.0, 2.0, 3.0)]  # cross ratio 4/3 (0, 1, 2, 3)


@pytest.mark.parametrize("scale", SCALES)
def test_cross_ratios_do_not_depend_on_the_scale(scale):
    # Squared distances underflowed ("A, B, C and D all coincide" at 1e-200) or overflowed (NaN at 1e200).
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert invariants.cross_ratio(*(p * scale for p in LINE)) == pytest.approx(4 / 3, rel=1e-12)
        assert invariants.cross_ratio_1d(*(t * scale for t in (0.0, 1.0, 2.0, 3.0))) == pytest.approx(4 / 3, rel=1e-14)
        assert invariants.pencil_cross_ratio(*(p * scale for p in FAN)) == pytest.approx(2.0, rel=1e-14)
        np.testing.assert_allclose(invariants.line_intersection([0.0, 0], [scale, 0], [0.0, 1], [scale, scale]),
                                   [-1.0, 0.0], atol=1e-15)


def test_cross_ratio_1d_of_coordinates_near_the_float64_limit():
    # c - b = -2e308 overflowed to -inf before: the result was 0 or NaN instead of -1/2.
    assert invariants.cross_ratio_1d(0.0, 1e308, -1e308, 5e307) == pytest.approx(-0.5, rel=1e-14)


@pytest.mark.parametrize("scale", SCALES)
def test_conic_tests_do_not_depend_on_the_scale_of_C(scale):
    # C is defined up to scale, but conic_length_scale(C * 1e-200) was 0 (so is_on_conic fell back to
    # its rounding allowance), conic_residual came back inf, and C * 1e200 overflowed.
    C = ELLIPSE * scale
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert invariants.conic_length_scale(C) == pytest.approx(invariants.conic_length_scale(ELLIPSE), rel=1e-14)
        np.testing.assert_allclose(invariants.conic_residual(C, [[3.0, 2.0], [0.1, 0.3]]),
                                   invariants.conic_residual(ELLIPSE, [[3.0, 2.0], [0.1, 0.3]]), rtol=1e-13)
        assert invariants.is_on_conic(C, ON_ELLIPSE).all()
        assert not invariants.is_on_conic(C, ON_ELLIPSE + [0.0, 1e-3]).any()
        value = invariants.conic_cross_ratio(*ON_ELLIPSE, conic=C)
    assert value == pytest.approx(invariants.conic_cross_ratio(*ON_ELLIPSE), rel=1e-14)


@pytest.mark.parametrize("scale", [1e-200, 1e-100, 1e100, 1e200])
def test_chasles_points_at_any_scale_are_told_apart(scale):
    # The distinctness check used unscaled norms: five points 1e-200 apart "coincided".
    value = invariants.conic_cross_ratio(*(ON_ELLIPSE * scale))
    assert value == pytest.approx(invariants.conic_cross_ratio(*ON_ELLIPSE), rel=1e-13)


@pytest.mark.parametrize("scale", SCALES)
def test_apply_homography_does_not_depend_on_the_scale_of_H(scale):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        np.testing.assert_allclose(invariants.apply_homography(H0 * scale, ON_ELLIPSE),
                                   invariants.apply_homography(H0, ON_ELLIPSE), rtol=1e-14)


def test_apply_homography_of_far_points():
    # H (x, y, 1) overflowed for points near 1e308 although the image is well inside float64, and
    # the vanishing-line test was relative to |H x|: under H = I a point at x = 1e13 "mapped to infinity".
    np.testing.assert_array_equal(invariants.apply_homography(np.eye(3), [[1e13, -1e14]]), [[1e13, -1e14]])
    H = np.array([[1.0, 0, 0], [0, 1, 0], [1e-300, 0, 1]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        np.testing.assert_allclose(invariants.apply_homography(H, [[1e300, 1e299]]), [[1e300 / 2, 1e299 / 2]],
                                   rtol=1e-14)


@pytest.mark.parametrize("h, c", [(1e-100, 1e-100), (1e100, 1e100), (1e-100, 1.0), (2.0**-200, 2.0**300)])
def test_transform_conic_keeps_its_documented_scale_without_overflow(h, c):
    # C' = H^-T C H^-1 scales exactly as c / h^2: the unit-size computation must restore that scale.
    expected = invariants.transform_conic(H0, ELLIPSE) * (c / h**2)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        np.testing.assert_allclose(invariants.transform_conic(H0 * h, ELLIPSE * c), expected, rtol=1e-13)


def test_transform_conic_beyond_float64_raises():
    # It used to return inf (with a RuntimeWarning) or the zero matrix, which is no conic at all.
    with pytest.raises(ValueError, match="H and C must be small enough for the transformed conic to fit"):
        invariants.transform_conic(H0 * 1e-200, ELLIPSE)
    with pytest.raises(ValueError, match="H and C must be large enough .* underflows to the zero matrix"):
        invariants.transform_conic(H0 * 1e200, ELLIPSE)


def test_conics_that_float64_cannot_hold_are_refused():
    # a = 1e200 made 1/a^2 underflow to 0: an "ellipse" that was really a pair of lines. fit_conic of
    # points 1e-200 apart overflowed T^T Cn T to inf/NaN, and of points 1e200 apart underflowed it.
    for axes in ([1e200, 1.0], [1e-200, 1.0]):
        with pytest.raises(ValueError, match="axes must be between about 1e-154 and 1e154"):
            invariants.conic_from_ellipse([0.0, 0.0], axes, 0.3)
    for scale in (1e-200, 1e200):
        with pytest.raises(ValueError, match="points must have a size and an offset .* fit in float64"):
            invariants.fit_conic(ON_ELLIPSE * scale)


@pytest.mark.parametrize("scale", [1e-100, 1e100])
def test_fit_conic_at_representable_extreme_scales(scale):
    # Within float64's reach the fit is scale-covariant: C(s x) is diag(1/s, 1/s, 1) C diag(1/s, 1/s, 1).
    C = invariants.fit_conic(ON_ELLIPSE * scale)
    D = np.diag([scale, scale, 1.0])
    back = D @ C @ D
    ref = invariants.fit_conic(ON_ELLIPSE)
    np.testing.assert_allclose(back / np.abs(back).max(), ref / np.abs(ref).max(), atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(e=st.integers(-1000, 1000), offset=st.floats(-1e3, 1e3),
       t=st.lists(st.floats(-10, 10), min_size=4, max_size=4, unique=True))
def test_cross_ratio_is_the_same_at_every_scale(e, offset, t):
    t = np.array(t)
    sep = np.abs(t[:, None] - t[None, :])[np.triu_indices(4, 1)]
    if sep.min() < 1e-3 * sep.max():
        return  # nearly coinciding points: the ratio is ill-conditioned, not the scale
    k = 2.0**e
    expected = invariants.cross_ratio_1d(*t)
    direction = np.array([0.6, -0.8])
    pts = [(offset + ti) * k * direction + [k, 2 * k] for ti in t]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert invariants.cross_ratio_1d(*((t + offset) * k)) == pytest.approx(expected, rel=1e-9)
        assert invariants.cross_ratio(*pts) == pytest.approx(expected, rel=1e-9)


def test_far_points_are_not_on_a_unit_conic():
    # x^T C x and its gradient overflowed to inf for points near 1e200, and inf <= inf declared them on
    # the ellipse; conic_residual returned NaN.
    far = [[1e200, 1e200], [1e160, 0.0], [-1e300, 2.0]]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert not invariants.is_on_conic(ELLIPSE, far).any()
        d = invariants.conic_residual(ELLIPSE, far)
    assert np.all(np.isfinite(d)) and np.all(d > 1e150)
    # The scaling changes nothing for ordinary points: |F| / |grad F| written out.
    x = np.array([3.0, 2.0, 1.0])
    direct = abs(x @ ELLIPSE @ x) / (2 * np.linalg.norm((ELLIPSE @ x)[:2]))
    np.testing.assert_allclose(invariants.conic_residual(ELLIPSE, [x[:2]]), [direct], rtol=1e-14)


def test_is_on_conic_checks_the_conic_once(calls_of):
    from camtheory import conics

    C = conic_from_ellipse([7.0, -1.0], [3.0, 2.0], 0.4)
    on = [7.0 + 3.0 * np.cos(0.4), -1.0 + 3.0 * np.sin(0.4)]
    calls = calls_of(conics, "as_conic")
    assert is_on_conic(C, [on, [0.0, 0.0]]).tolist() == [True, False]
    assert len(calls) == 1
    assert conic_length_scale(C, check=False) == conic_length_scale(C)
