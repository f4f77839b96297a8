"""Derivation 8: perspective invariants, the cross ratio.

For four collinear points with signed coordinates a, b, c, d along their
line, the notes' cross ratio is tau = ((c - a) / (c - b)) / ((d - a) / (d - b)),
i.e. (AC / BC) / (AD / BD) with signed lengths. It is unchanged by every 1-D
projective map, hence by the perspective projection of a 3-D line; the cross
ratio of a pencil of lines depends only on the angles between them; and on a
conic the pencil from a fifth point P has a cross ratio independent of P
(Chasles).
"""

from functools import lru_cache

import sympy as sp

from ._core import assert_equal, assert_true, eq, f

__all__ = [
    "cross_ratio",
    "cross_ratio_2d",
    "pencil_cross_ratio_sines",
    "invariants",
    "check_projective_invariance",
    "check_perspective_line",
    "check_pencil",
    "check_chasles",
    "cross_ratio_hz",
    "cross_ratio_permutations",
    "check_cross_ratio_permutations",
    "check_invariants",
    "ellipse_point",
]

ta, tb, tc, td = sp.symbols("a b c d", real=True)
th1, th2, th3, th4 = sp.symbols("theta_1 theta_2 theta_3 theta_4", real=True)
tp = sp.Symbol("t_P", real=True)
#: Semi-axes and centre of the ellipse used for Chasles' theorem.
ae, be = sp.symbols("a_e b_e", positive=True)
he, ke = sp.symbols("h k", real=True)


def cross_ratio(a, b, c, d):
    """Signed cross ratio ((c - a) / (c - b)) / ((d - a) / (d - b)) of four coordinates along a line."""
    return ((c - a) / (c - b)) / ((d - a) / (d - b))


def _cross2(p, q):
    """z component of the 2-D cross product p x q."""
    return p[0] * q[1] - p[1] * q[0]


def cross_ratio_2d(dA, dB, dC, dD):
    """Cross ratio of the pencil of lines with direction vectors dA..dD.

    ``(dA x dC)(dB x dD) / ((dB x dC)(dA x dD))``: the sine formula with
    ``sin(theta_j - theta_i) = d_i x d_j / (|d_i| |d_j|)``; the lengths cancel and
    so does the sign of each direction, so any direction vectors will do.
    """
    return (_cross2(dA, dC) * _cross2(dB, dD)) / (_cross2(dB, dC) * _cross2(dA, dD))


def pencil_cross_ratio_sines(t1=th1, t2=th2, t3=th3, t4=th4):
    """sin(theta_3 - theta_1) sin(theta_4 - theta_2) / (sin(theta_3 - theta_2) sin(theta_4 - theta_1))."""
    return sp.sin(t3 - t1) * sp.sin(t4 - t2) / (sp.sin(t3 - t2) * sp.sin(t4 - t1))


def ellipse_point(t, a=None, b=None, h=None, k=None):
    """Rational parameterisation of the ellipse ((x - h)/a)^2 + ((y - k)/b)^2 = 1 (t = tan of half the angle).

    Parameters left as None are the module's symbols a_e, b_e, h, k.
    """
    a, b, h, k = (s if v is None else v for s, v in ((ae, a), (be, b), (he, h), (ke, k)))
    return sp.Matrix([h + a * (1 - t**2) / (1 + t**2), k + b * 2 * t / (1 + t**2)])


def invariants():
    """The cross ratio and its invariance under projective maps, perspective projection, for pencils and on conics.

    A 1-D projective map t -> (p t + q) / (r t + s) leaves the signed cross
    ratio of four points unchanged (the factor p s - q r cancels). Points at
    parameters t_i on a 3-D line project to image points whose coordinate u
    is such a map of t_i, so their cross ratio survives the projection. A
    transversal cuts a pencil of four lines through O at points whose cross
    ratio is the sine formula in the angles between the lines, whatever the
    transversal. On an ellipse, the pencil from any fifth point P to A, B, C,
    D has the cross ratio of the parameters of A, B, C, D, so it does not
    depend on P (Chasles).

    Returns
    -------
    dict of str to sympy objects
        ``"tau"``: Eq(tau(A, B, C, D), ...); ``"mobius"``: Eq(tau(images),
        tau); ``"perspective_u"``: the image coordinate of the point at
        parameter t of a 3-D line; ``"pencil"``: Eq(tau, sine formula);
        ``"chasles"``: Eq(tau(PA, PB, PC, PD), tau(t_A, t_B, t_C, t_D)).
    """
    tau = sp.Function("tau")
    t = sp.Symbol("t", real=True)
    x0, z0, dx, dz = sp.symbols("x_0 z_0 d_x d_z", real=True)
    A, B, C, D = sp.symbols("A B C D")
    ts = sp.symbols("t_A t_B t_C t_D", real=True)
    return {
        "tau": eq(tau(A, B, C, D), cross_ratio(ta, tb, tc, td)),
        "mobius": eq(tau(*[sp.Symbol(f"{n}'") for n in "ABCD"]), tau(A, B, C, D)),
        "perspective_u": eq(sp.Function("u")(t), f * (x0 + t * dx) / (z0 + t * dz)),
        "pencil": eq(tau(A, B, C, D), pencil_cross_ratio_sines()),
        "chasles": eq(sp.Function("tau_P")(A, B, C, D), cross_ratio(*ts)),
    }


def _cross_ratio_of_differences(diff, i_a, i_b, i_c, i_d):
    """Cross ratio written with a difference function: diff(i, j) = x_i - x_j."""
    return (diff(i_c, i_a) / diff(i_c, i_b)) / (diff(i_d, i_a) / diff(i_d, i_b))


def _mobius_difference_lemma(h, p, q, rr, s, names):
    """Prove h(x) - h(y) = (p s - q r)(x - y) / ((r x + s)(r y + s)) for h(t) = (p t + q)/(r t + s), and return the formula.

    With the differences in this factored form the common factors of a cross
    ratio cancel structurally, which keeps every check fast.
    """
    x_, y_ = sp.symbols("x_ y_", real=True)
    assert_equal(h(x_), (p * x_ + q) / (rr * x_ + s), f"{names} is the projective map (p t + q)/(r t + s)")
    formula = lambda a, b: (p * s - q * rr) * (a - b) / ((rr * a + s) * (rr * b + s))  # noqa: E731
    assert_equal(h(x_) - h(y_), formula(x_, y_), f"difference lemma for {names}")
    return formula


@lru_cache(maxsize=None)
def check_projective_invariance():
    """Prove tau(h(a), h(b), h(c), h(d)) = tau(a, b, c, d) for h(t) = (p t + q) / (r t + s)."""
    p, q, rr, s = sp.symbols("p q r s", real=True)
    h = lambda t: (p * t + q) / (rr * t + s)  # noqa: E731 - the map under test
    diff = _mobius_difference_lemma(h, p, q, rr, s, "h")
    tau_h = _cross_ratio_of_differences(lambda i, j: diff(i, j), ta, tb, tc, td)
    assert_equal(tau_h, cross_ratio(ta, tb, tc, td), "cross ratio invariant under a 1-D projective map")
    # Spot check on numbers, without the lemma: h(t) = (2t + 1)/(t + 3) at 0, 1, 2, 5.
    hn = lambda t: sp.Rational(2 * t + 1, t + 3)  # noqa: E731
    assert_equal(cross_ratio(*map(hn, (0, 1, 2, 5))), cross_ratio(0, 1, 2, 5), "numeric projective invariance")
    return True


@lru_cache(maxsize=None)
def check_perspective_line():
    """Prove the cross ratio of four points of a 3-D line equals that of their images (u, v and pixels).

    The points X0 + t_i d of the line are projected with u = f x_c / z_c,
    v = f y_c / z_c; each is a projective map of t, and so is the pixel
    column c = s_x u + c_0. Along the image line signed distances are
    proportional to differences of u (or of v).
    """
    x0, y0, z0, dx, dy, dz = sp.symbols("x_0 y_0 z_0 d_x d_y d_z", real=True)
    sxs, c0s = sp.symbols("s_x c_0", real=True)
    maps = {
        "u": ((lambda t: f * (x0 + t * dx) / (z0 + t * dz)), f * dx, f * x0, dz, z0),
        "v": ((lambda t: f * (y0 + t * dy) / (z0 + t * dz)), f * dy, f * y0, dz, z0),
        "c": ((lambda t: sxs * f * (x0 + t * dx) / (z0 + t * dz) + c0s),
              sxs * f * dx + c0s * dz, sxs * f * x0 + c0s * z0, dz, z0),
    }
    ref = cross_ratio(ta, tb, tc, td)
    for name, (g, p, q, rr, s) in maps.items():
        diff = _mobius_difference_lemma(g, p, q, rr, s, f"image coordinate {name}(t)")
        tau = _cross_ratio_of_differences(diff, ta, tb, tc, td)
        assert_equal(tau, ref, f"cross ratio of {name} equals that of the 3-D line parameters")
    return True


@lru_cache(maxsize=None)
def check_pencil():
    """Prove a transversal cuts a pencil in the cross ratio of the sine formula, whatever the transversal."""
    alpha = sp.Symbol("alpha", real=True)
    p, q = sp.symbols("p q", real=True)  # a point of the transversal
    e = sp.Matrix([sp.cos(alpha), sp.sin(alpha)])
    P0 = sp.Matrix([p, q])
    ds = [sp.Matrix([sp.cos(th), sp.sin(th)]) for th in (th1, th2, th3, th4)]
    # O + lam d = P0 + s e; crossing with d gives s = (d x P0) / (e x d).
    params = [_cross2(d, P0) / _cross2(e, d) for d in ds]
    assert_equal(_cross2(ds[0], P0 + params[0] * e), 0, "the intersection lies on the pencil line")
    # Lemma: s_j - s_i = (P0 x e)(d_i x d_j) / ((e x d_i)(e x d_j)).
    K = _cross2(P0, e)
    diff = lambda j, i: K * _cross2(ds[i], ds[j]) / (_cross2(e, ds[i]) * _cross2(e, ds[j]))  # noqa: E731
    for i in range(4):
        for j in range(i + 1, 4):
            assert_equal(params[j] - params[i], diff(j, i), f"pencil difference lemma ({i}, {j})")
    tau = _cross_ratio_of_differences(diff, 0, 1, 2, 3)
    assert_equal(tau, sp.expand_trig(pencil_cross_ratio_sines()), "pencil cross ratio = sine formula, for any transversal")
    assert_true(not (tau.free_symbols & {alpha, p, q}), "the pencil cross ratio does not depend on the transversal")
    return True


@lru_cache(maxsize=None)
def check_chasles():
    """Prove Chasles' theorem on an ellipse: the pencil from P has the cross ratio of the parameters of A..D.

    Also proves what happens at P = A: the direction PA vanishes (the pencil
    is undefined), and replacing PA by the tangent at A restores the same value.
    """
    ts = sp.symbols("t_A t_B t_C t_D", real=True)
    a, b = ae, be
    P = ellipse_point(tp)
    dirs = [ellipse_point(t) - P for t in ts]
    # The chord from P to the point at t is parallel to n(t) = (a (t + t_P), -b (1 - t t_P)).
    # Proving this first keeps the final cancellation small (a direct cancel of the
    # cross ratio of the chords takes minutes).
    normals = [sp.Matrix([a * (t + tp), -b * (1 - t * tp)]) for t in ts]
    for t, d, n in zip(ts, dirs, normals):
        assert_equal(_cross2(d, n), 0, f"chord from P to the point at {t} is parallel to n({t})")
    # Lemma: n(t_i) x n(t_j) = a b (1 + t_P^2)(t_j - t_i), so the pencil is the cross ratio of the t's.
    for i in range(4):
        for j in range(i + 1, 4):
            assert_equal(_cross2(normals[i], normals[j]), a * b * (1 + tp**2) * (ts[j] - ts[i]),
                         f"cross product lemma ({i}, {j})", sp.expand)
    diff = lambda j, i: a * b * (1 + tp**2) * (ts[j] - ts[i])  # noqa: E731
    tau = _cross_ratio_of_differences(diff, 0, 1, 2, 3)
    ref = cross_ratio(*ts)
    assert_equal(tau, ref, "Chasles: pencil cross ratio from P = cross ratio of the parameters")
    assert_equal(sp.diff(tau, tp), 0, "Chasles: independent of P")
    # P = A: PA is the zero vector, so the pencil is undefined there ...
    assert_equal(dirs[0].subs(tp, ts[0]), sp.zeros(2, 1), "at P = A the direction PA vanishes")
    # ... n(t_A) at t_P = t_A is the tangent direction at A, and it gives the same value.
    tangent = sp.diff(ellipse_point(ts[0]), ts[0])
    assert_equal(_cross2(tangent, normals[0].subs(tp, ts[0])), 0, "n(t_A) at P = A is the tangent at A")
    at_A = [tangent] + [n.subs(tp, ts[0]) for n in normals[1:]]
    assert_equal(cross_ratio_2d(*at_A), ref, "at P = A, the tangent at A gives the same cross ratio")
    return True


def cross_ratio_hz(a, b, c, d):
    """Hartley and Zisserman's ordering of the cross ratio: (b - a)(d - c) / ((c - a)(d - b)).

    It is ``1 - 1 / tau`` of :func:`cross_ratio`'s tau for the same four points (``1/4`` at 0, 1, 2, 3, where
    tau is 4/3): one of the six values that tau takes under the permutations of the points.
    """
    return ((b - a) * (d - c)) / ((c - a) * (d - b))


def cross_ratio_permutations():
    """The cross ratio of the 24 orderings of four points, grouped by value.

    Returns
    -------
    dict
        ``"tau"``: the book's tau(a, b, c, d); ``"values"``: the six expressions
        (tau, 1/tau, 1 - tau, 1/(1 - tau), (tau - 1)/tau, tau/(tau - 1)) in terms of tau;
        ``"orderings"``: for each value, the 4 orderings (tuples of "a", "b", "c", "d") that give it;
        ``"hz"``: Hartley and Zisserman's cross ratio of (a, b, c, d) written in terms of tau.
    """
    from itertools import permutations

    t = sp.Symbol("tau")
    tau = cross_ratio(ta, tb, tc, td)
    forms = (t, 1 / t, 1 - t, 1 / (1 - t), (t - 1) / t, t / (t - 1))
    groups = {form: [] for form in forms}
    names = dict(zip((ta, tb, tc, td), "abcd"))
    for order in permutations((ta, tb, tc, td)):
        value = sp.cancel(cross_ratio(*order))
        for form in forms:
            if sp.cancel(value - form.subs(t, tau)) == 0:
                groups[form].append(tuple(names[x] for x in order))
                break
        else:  # pragma: no cover - the check below would fail
            raise AssertionError(f"ordering {order} gives none of the six values")
    hz = [form for form in forms if sp.cancel(cross_ratio_hz(ta, tb, tc, td) - form.subs(t, tau)) == 0]
    return {"tau": tau, "values": forms, "orderings": groups, "hz": hz[0] if hz else None}


@lru_cache(maxsize=None)
def check_cross_ratio_permutations():
    """Prove that the 24 orderings of four points give six cross ratios, four orderings each, and HZ's is 1 - 1/tau.

    Also the numbers of the book: at 0, 1, 2, 3 the six values are 4/3, 3/4, -1/3, -3, 1/4 and 4, and
    Hartley and Zisserman's ordering gives 1/4. Returns True; raises AssertionError naming the failed identity.
    """
    perm = cross_ratio_permutations()
    t = sp.Symbol("tau")
    assert_true(all(len(v) == 4 for v in perm["orderings"].values()), "every value comes from four orderings")
    assert_true(sum(len(v) for v in perm["orderings"].values()) == 24, "all 24 orderings are accounted for")
    assert_equal(perm["hz"], (t - 1) / t, "Hartley and Zisserman's cross ratio is (tau - 1) / tau")
    values = [form.subs(t, sp.Rational(4, 3)) for form in perm["values"]]
    assert_true(values == [sp.Rational(4, 3), sp.Rational(3, 4), -sp.Rational(1, 3), -3, sp.Rational(1, 4), 4],
                f"the six values at 0, 1, 2, 3: {values}")
    assert_equal(cross_ratio_hz(0, 1, 2, 3), sp.Rational(1, 4), "HZ's cross ratio of 0, 1, 2, 3 is 1/4")
    return True


def check_invariants():
    """Run the four invariant checks. Returns True; raises AssertionError naming the failed identity."""
    return all((check_projective_invariance(), check_perspective_line(), check_pencil(), check_chasles()))
