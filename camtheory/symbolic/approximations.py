"""Derivations 3 and 6: the linear approximations of perspective and their errors.

Weak perspective (eqs. 11-13) and orthographic projection (eqs. 14-15) are
obtained, as in the notes, by substitutions into the last form of eq. 10;
scaled orthographic projection generalises both; para-perspective is derived
geometrically (parallel projection along the ray to the centroid onto the
plane z_c = zbar_c, then a weak-perspective scaling). The pixel errors of
weak perspective and of para-perspective are expanded in series.
"""

from functools import lru_cache

import sympy as sp

from ._core import (
    R, T, X, Xbar, assert_equal, assert_true, assert_zero, c, c0, eq, f, hstack, homogeneous, r0, r1, r2, r3,
    r, sx, sy, tx, ty, tz, u, v, vstack, xbar_c, xc, ybar_c, yc, zbar_c, zc,
)
from .collinearity import collinearity_expressions
from .homogeneous import eq10_matrices

__all__ = [
    "eq10_in_zc",
    "weak_perspective_matrix",
    "weak_perspective",
    "check_weak_perspective",
    "orthographic",
    "check_orthographic",
    "scaled_orthographic",
    "check_scaled_orthographic",
    "paraperspective",
    "check_paraperspective",
    "paraperspective_image",
    "paraperspective_pixels",
    "approximation_error",
    "check_approximation_error",
    "weak_perspective_pixel_error",
    "s",
    "eps",
]

#: Scale of scaled orthographic projection.
s = sp.Symbol("s", positive=True)
#: Relative depth of a point, eps = delta z_c / zbar_c.
eps = sp.Symbol("epsilon", real=True)
#: Offset of a point from the centroid in the camera frame (Delta x_c, Delta y_c, Delta z_c).
dxc, dyc, dzc = sp.symbols(r"\Delta{x_c} \Delta{y_c} \Delta{z_c}", real=True)
#: Bookkeeping parameter of the series in the size of the offset: X_c = Xbar_c + t Delta X_c.
t = sp.Symbol("t", real=True)


def eq10_in_zc(depth=zc):
    """Last form of eq. 10 with the depth kept as a symbol: [[f sx r1, f sx tx + c0 z], [f sy r2, f sy ty + r0 z], [0, z]]."""
    zero = sp.zeros(1, 3)
    return vstack(
        hstack(sx * f * r1, sp.Matrix([[sx * f * tx + c0 * depth]])),
        hstack(sy * f * r2, sp.Matrix([[sy * f * ty + r0 * depth]])),
        hstack(zero, sp.Matrix([[depth]])),
    )


def _dehomogenise(P, V):
    """Pixel coordinates (2x1) of the point V under the 3x4 matrix P."""
    ph = P * homogeneous(V)
    return sp.ImmutableMatrix([ph[0] / ph[2], ph[1] / ph[2]])


@lru_cache(maxsize=None)
def weak_perspective_matrix():
    """The weak-perspective matrix P_weak: eq. 10 with every depth z_c replaced by zbar_c.

    The symbolic counterpart of :func:`camtheory.approximations.weak_perspective_matrix`.
    """
    return sp.ImmutableMatrix(eq10_in_zc(zc).subs(zc, zbar_c))


def weak_perspective():
    """Weak perspective: replace every depth z_c in eq. 10 by one constant zbar_c.

    In the last form of eq. 10 the depth z_c appears only in the last column.
    Replacing it by a constant (the depth of the centroid) makes the matrix
    independent of the point, i.e. a true 3x4 projection matrix whose last
    row is (0, 0, 0, zbar_c): every point is divided by the same number, and
    the pixel coordinates become linear in X. The approximation is exact for
    the points whose depth is zbar_c.

    Returns
    -------
    dict of str to sympy objects
        ``"eq10"``: the last form of eq. 10 with z_c as a symbol;
        ``"P_weak"``: Eq(P_weak, matrix of eqs. 12-13); ``"c"``, ``"r"``:
        Eq(c, ...), Eq(r, ...), the weak-perspective pixel coordinates.
    """
    P = weak_perspective_matrix()
    cw, rw = _dehomogenise(P, X)
    return {
        "eq10": eq(sp.MatrixSymbol("A", 3, 4), eq10_in_zc(zc)),
        "P_weak": eq(sp.MatrixSymbol("P_weak", 3, 4), P),
        "c": eq(c, sp.expand(cw)),
        "r": eq(r, sp.expand(rw)),
    }


@lru_cache(maxsize=None)  # a proof is deterministic: run it once per process
def check_weak_perspective():
    """Prove eqs. 12-13 from eq. 10, linearity in X, and exactness at the reference depth.

    Returns True; raises AssertionError naming the failed identity.
    """
    # eq. 10's last form with z_c = r3 X + tz is the matrix of camtheory.symbolic.homogeneous.
    zc_expr = (r3 * X)[0] + tz
    assert_equal(eq10_in_zc(zc_expr), eq10_matrices()[1], "eq. 10 with z_c = r3 X + tz")
    # eq. 13 typed in from the notes.
    P_notes = sp.Matrix(
        [[f * sx * r1[0], f * sx * r1[1], f * sx * r1[2], f * sx * tx + c0 * zbar_c],
         [f * sy * r2[0], f * sy * r2[1], f * sy * r2[2], f * sy * ty + r0 * zbar_c],
         [0, 0, 0, zbar_c]]
    )
    P = weak_perspective_matrix()
    assert_equal(P, P_notes, "eq. 13 from eq. 10 with z_c -> zbar_c")
    cw, rw = _dehomogenise(P, X)
    for name, e in (("c", cw), ("r", rw)):
        hess = sp.hessian(e, list(X))
        assert_zero(hess, f"weak perspective {name} is linear in X (Hessian)")
    # Exact for points at the reference depth: zbar_c = r3 X + tz gives back the collinearity equations.
    c_exact, r_exact = collinearity_expressions()
    assert_equal(cw.subs(zbar_c, zc_expr), c_exact, "weak perspective is exact at z_c = zbar_c (c)")
    assert_equal(rw.subs(zbar_c, zc_expr), r_exact, "weak perspective is exact at z_c = zbar_c (r)")
    return True


@lru_cache(maxsize=None)
def _orth():
    A = eq10_in_zc(zc) / zc  # divide eq. 10 by lambda = z_c
    return sp.ImmutableMatrix(sp.expand(A.subs(f, zc)))  # f / z_c = 1


def orthographic():
    """Orthographic projection (eqs. 14-15): weak perspective over zbar_c, its constant f / zbar_c taken as 1.

    (The notes divide eq. 10 by z_c and put f / z_c = 1, which for every point
    would mean z_c = f; only the one constant factor of weak perspective can be
    given a value.) With that factor equal to 1 the image coordinates are the camera
    coordinates themselves, u = x_c and v = y_c: the rays are parallel to the
    optical axis and the image has the size of the object (before the pixel
    scaling s_x, s_y). The result equals the weak-perspective matrix divided
    by zbar_c with f = zbar_c, i.e. unit magnification.

    Returns
    -------
    dict of str to sympy objects
        ``"P_orth"``: Eq(P_orth, matrix of eqs. 14-15); ``"c"``: Eq(c, ...);
        ``"u"``: Eq(u, x_c).
    """
    P = _orth()
    co, _ = _dehomogenise(P, X)
    return {
        "P_orth": eq(sp.MatrixSymbol("P_orth", 3, 4), P),
        "c": eq(c, sp.expand(co)),
        "u": eq(u, xc),
    }


@lru_cache(maxsize=None)  # a proof is deterministic: run it once per process
def check_orthographic():
    """Prove eqs. 14-15, u = x_c, and that P_orth is P_weak / zbar_c at f = zbar_c.

    Returns True; raises AssertionError naming the failed identity.
    """
    P = _orth()
    P_notes = sp.Matrix(
        [[sx * r1[0], sx * r1[1], sx * r1[2], c0 + sx * tx],
         [sy * r2[0], sy * r2[1], sy * r2[2], r0 + sy * ty],
         [0, 0, 0, 1]]
    )
    assert_equal(P, P_notes, "eq. 15 from eq. 10 with f / z_c = 1")
    co, ro = _dehomogenise(P, X)
    Xc = R * X + T
    assert_equal((co - c0) / sx, Xc[0], "orthographic u = x_c")
    assert_equal((ro - r0) / sy, Xc[1], "orthographic v = y_c")
    assert_equal(P, (weak_perspective_matrix() / zbar_c).subs(f, zbar_c), "P_orth = P_weak / zbar_c with f = zbar_c")
    return True


def _scaled_orth(scale=s):
    """Scaled orthographic 3x4 matrix for the given scale."""
    return sp.ImmutableMatrix(
        [[scale * sx * r1[0], scale * sx * r1[1], scale * sx * r1[2], scale * sx * tx + c0],
         [scale * sy * r2[0], scale * sy * r2[1], scale * sy * r2[2], scale * sy * ty + r0],
         [0, 0, 0, 1]]
    )


def scaled_orthographic():
    """Scaled orthographic projection: u = s x_c, v = s y_c with one constant scale s.

    Orthographic projection followed by a uniform scaling of the image. With
    s = f / zbar_c it is weak perspective (eq. 13 divided by zbar_c), with
    s = 1 it is orthographic projection (eq. 15).

    Returns
    -------
    dict of str to sympy objects
        ``"u"``: Eq(u, s x_c); ``"P_so"``: Eq(P_so, 3x4 matrix).
    """
    return {"u": eq(u, s * xc), "P_so": eq(sp.MatrixSymbol("P_so", 3, 4), _scaled_orth())}


@lru_cache(maxsize=None)  # a proof is deterministic: run it once per process
def check_scaled_orthographic():
    """Prove P_so(s) from u = s x_c, P_so(f / zbar_c) = P_weak / zbar_c and P_so(1) = P_orth.

    Returns True; raises AssertionError naming the failed identity.
    """
    Xc = R * X + T
    cs, rs = _dehomogenise(_scaled_orth(), X)
    assert_equal(cs, sx * s * Xc[0] + c0, "scaled orthographic c = sx s x_c + c0")
    assert_equal(rs, sy * s * Xc[1] + r0, "scaled orthographic r = sy s y_c + r0")
    assert_equal(_scaled_orth(f / zbar_c), weak_perspective_matrix() / zbar_c, "P_so(f/zbar_c) = P_weak / zbar_c")
    assert_equal(_scaled_orth(1), _orth(), "P_so(1) = P_orth")
    return True


@lru_cache(maxsize=None)
def paraperspective_image():
    """Para-perspective image (u, v) of the camera-frame point (x_c, y_c, z_c) for centroid (xbar_c, ybar_c, zbar_c)."""
    Xc = sp.Matrix([xc, yc, zc])
    Xbc = sp.Matrix([xbar_c, ybar_c, zbar_c])
    # Slide the point along the centroid's ray direction onto the plane z = zbar_c ...
    Xp = Xc + (zbar_c - zc) / zbar_c * Xbc
    # ... then project that plane perspectively: one common depth zbar_c.
    return sp.ImmutableMatrix([f * Xp[0] / zbar_c, f * Xp[1] / zbar_c]), Xp


def paraperspective_pixels():
    """Para-perspective pixel coordinates (c, r) of the object point X, centroid Xbar, pose (R, T).

    Returns
    -------
    ImmutableMatrix, shape (2, 1)
        Functions of X, Xbar, the entries of R, T and the intrinsics.
    """
    return _para_pixels()


@lru_cache(maxsize=None)
def _para_pixels():
    (up, vp), _ = paraperspective_image()
    Xc = R * X + T
    Xbc = R * Xbar + T
    sub = {xc: Xc[0], yc: Xc[1], zc: Xc[2], xbar_c: Xbc[0], ybar_c: Xbc[1], zbar_c: Xbc[2]}
    # xreplace, not subs: zbar_c is positive and must be replaced as a plain symbol.
    return sp.ImmutableMatrix([sx * up.xreplace(sub) + c0, sy * vp.xreplace(sub) + r0])


def paraperspective():
    """Para-perspective: project along the ray to the centroid, then scale as weak perspective.

    Each point is slid parallel to the line joining the centre of projection
    to the centroid until it reaches the plane z_c = zbar_c through the
    centroid; that plane is then imaged perspectively, i.e. with the single
    scale f / zbar_c. All projection lines are parallel to the centroid's ray
    (not to the optical axis, as in weak perspective), the map is affine, it is
    exact at the centroid, and it reduces to weak perspective when the
    centroid lies on the optical axis.

    Returns
    -------
    dict of str to sympy objects
        ``"X_plane"``: the point slid onto the plane z_c = zbar_c;
        ``"u"``, ``"v"``: Eq(u, ...), Eq(v, ...) in camera coordinates;
        ``"c"``: Eq(c, ...) in terms of X, Xbar, R, T.
    """
    (up, vp), Xp = paraperspective_image()
    return {
        "X_plane": eq(sp.MatrixSymbol("X_p", 3, 1), sp.ImmutableMatrix(Xp)),
        "u": eq(u, sp.factor_terms(sp.expand(up))),
        "v": eq(v, sp.factor_terms(sp.expand(vp))),
        "c": eq(c, _para_pixels()[0]),
    }


@lru_cache(maxsize=None)  # a proof is deterministic: run it once per process
def check_paraperspective():
    """Prove the properties of para-perspective: affine, exact at the centroid, parallel to the centroid ray, weak perspective on the axis.

    Returns True; raises AssertionError naming the failed identity.
    """
    (up, vp), Xp = paraperspective_image()
    assert_equal(Xp[2], zbar_c, "the slid point lies on the plane z_c = zbar_c")
    for name, e in (("u", up), ("v", vp)):
        assert_zero(sp.hessian(e, [xc, yc, zc]), f"para-perspective {name} is affine in X_c")
        at_centroid = e.subs({xc: xbar_c, yc: ybar_c, zc: zbar_c})
        exact = f * (xbar_c if name == "u" else ybar_c) / zbar_c
        assert_equal(at_centroid, exact, f"para-perspective {name} is exact at the centroid")
    # Points X_c + k Xbar_c (a line parallel to the centroid's ray) share one image.
    k = sp.Symbol("k", real=True)
    shift = {xc: xc + k * xbar_c, yc: yc + k * ybar_c, zc: zc + k * zbar_c}
    assert_equal(up.subs(shift, simultaneous=True), up, "para-perspective rays are parallel to the centroid ray (u)")
    assert_equal(vp.subs(shift, simultaneous=True), vp, "para-perspective rays are parallel to the centroid ray (v)")
    # Centroid on the optical axis: weak perspective u = f x_c / zbar_c.
    assert_equal(up.subs({xbar_c: 0, ybar_c: 0}), f * xc / zbar_c, "para-perspective = weak perspective on the axis")
    # Off the axis it is not weak perspective: the difference is -(f xbar_c / zbar_c^2) (z_c - zbar_c).
    assert_equal(up - f * xc / zbar_c, -f * xbar_c * (zc - zbar_c) / zbar_c**2, "para-perspective minus weak perspective")
    return True


# --- derivation 6: approximation errors -----------------------------------------------


@lru_cache(maxsize=None)
def _errors():
    # Weak perspective, one point at relative depth eps: z_c = zbar_c (1 + eps).
    c_true = sx * f * xc / (zbar_c * (1 + eps)) + c0
    c_weak = sx * f * xc / zbar_c + c0
    weak_exact = sp.factor(c_true - c_weak)
    weak_series = sp.series(c_true - c_weak, eps, 0, 3).removeO()
    # Offsets from the centroid scaled by t: the order in t is the order in object size / distance.
    xs = xbar_c + t * dxc
    zs = zbar_c + t * dzc
    c_pers = sx * f * xs / zs + c0
    c_w = sx * f * xs / zbar_c + c0
    (up, _), _ = paraperspective_image()
    c_para = sx * up.subs({xc: xs, zc: zs}) + c0
    weak_t = sp.expand(sp.series(c_pers - c_w, t, 0, 3).removeO())
    para_t = sp.expand(sp.series(c_pers - c_para, t, 0, 3).removeO())
    return {
        "c_true": c_true, "c_weak": c_weak, "weak_exact": weak_exact, "weak_series": weak_series,
        "weak_t": weak_t, "para_t": para_t,
    }


def weak_perspective_pixel_error(offset, rel_depth):
    """Exact weak-perspective column error c - c_weak of a point, in pixels.

    Parameters
    ----------
    offset : number or sympy expression
        The point's true (perspective) offset from the principal point, c - c_0, in pixels.
    rel_depth : number or sympy expression
        Its relative depth eps = delta z_c / zbar_c.

    Returns
    -------
    sympy expression
        ``-offset * rel_depth``: the weak image lies (1 + eps) times further
        from the principal point than the true one. Exact, not a series.
    """
    return -sp.nsimplify(offset) * sp.nsimplify(rel_depth)


def approximation_error():
    """Pixel errors of weak perspective and of para-perspective, expanded in series.

    Weak perspective divides a point at depth zbar_c (1 + eps) by zbar_c
    instead of its own depth. Its column error c - c_weak is
    -(c_weak - c_0) eps / (1 + eps): to first order the relative depth eps
    times the distance of the image point from the principal point, and
    exactly -(c - c_0) eps in terms of the true image point. So a bound on
    eps such as eps < 1/20 bounds the error relative to that distance, not
    in pixels. Writing the point as the centroid plus t times an offset,
    weak perspective is wrong at first order in t whenever the centroid is
    off the optical axis, while para-perspective (the first-order Taylor
    expansion) is wrong only at second order: its leading error is
    -(s_x f Delta z_c / zbar_c^2)(Delta x_c - xbar_c Delta z_c / zbar_c) t^2.

    Returns
    -------
    dict of str to sympy objects
        ``"weak_exact"``, ``"weak_series"``: Eq(c - c_weak, ...) exact and as a
        series in eps; ``"weak_vs_image"``: Eq(c - c_weak, -(c - c_0) eps), exact;
        ``"c_true"``: Eq(c, the true column of the point at relative depth eps);
        ``"weak_t"``, ``"para_t"``: Eq(error, series in t to second order).
    """
    e = _errors()
    err = sp.Symbol(r"c - c_{\mathrm{weak}}")
    err_p = sp.Symbol(r"c - c_{\mathrm{para}}")
    return {
        "weak_exact": eq(err, e["weak_exact"]),
        "weak_series": eq(err, e["weak_series"] + sp.Order(eps**3)),
        "weak_vs_image": eq(err, sp.Mul(-1, c - c0, eps, evaluate=False)),
        "c_true": eq(c, e["c_true"]),
        "weak_t": eq(err, sp.collect(e["weak_t"], t) + sp.Order(t**3)),
        "para_t": eq(err_p, sp.collect(e["para_t"], t) + sp.Order(t**3)),
    }


@lru_cache(maxsize=None)  # a proof is deterministic: run it once per process
def check_approximation_error():
    """Prove the error formulas: leading term -(c_weak - c_0) eps, exact -(c - c_0) eps, para-perspective second order.

    Returns True; raises AssertionError naming the failed identity.
    """
    e = _errors()
    offset_weak = e["c_weak"] - c0
    assert_equal(e["weak_exact"], -offset_weak * eps / (1 + eps), "weak-perspective error, exact")
    assert_equal(e["weak_series"], -offset_weak * (eps - eps**2), "weak-perspective error, series to eps^2")
    assert_equal(e["c_true"] - e["c_weak"], -(e["c_true"] - c0) * eps, "weak-perspective error = -(c - c0) eps")
    # In t: weak perspective has a first-order term unless the centroid is on the axis ...
    w1 = e["weak_t"].coeff(t, 1)
    assert_equal(w1, -sx * f * xbar_c * dzc / zbar_c**2, "weak-perspective error, first order in t")
    # ... para-perspective has none, and its second-order term is as stated.
    assert_equal(e["para_t"].coeff(t, 0), 0, "para-perspective error, order 0")
    assert_equal(e["para_t"].coeff(t, 1), 0, "para-perspective error, order 1")
    p2 = e["para_t"].coeff(t, 2)
    assert_equal(p2, -(sx * f * dzc / zbar_c**2) * (dxc - xbar_c * dzc / zbar_c), "para-perspective error, order 2")
    assert_true(sp.expand(p2) != 0, "para-perspective error is genuinely second order")
    # The exact error formula, numerically: offset 320 px, eps = 1/20 gives 16 px.
    assert_equal(weak_perspective_pixel_error(320, sp.Rational(1, 20)), -16, "320 px offset at eps = 1/20")
    return True
