"""Derivation 9: real cameras (the symbolic side of :mod:`camtheory.distortion` and :mod:`camtheory.finite`).

Three results of chapter 9, derived rather than asserted:

* the **Jacobian of Brown-Conrady distortion**: symmetric, its determinant
  for a radial lens the product of the radial factor and ``d r_d / d r``,
  and the fold of ``r (1 + k1 r^2)`` at ``r^2 = -1 / (3 k1)``
  (:func:`distortion_jacobian`);
* the **back-projected plane and cone**: ``(P^T l) . X = l . (P X)`` and
  ``X^T (P^T C P) X = (P X)^T C (P X)``, with the camera's centre the vertex
  of the cone (:func:`back_projection`);
* the **sign of the depth**: for ``P = k W [R T]`` with any nonzero k,
  ``w = k zc``, ``det M = k^3 f^2 sx sy`` and ``|m3| = |k|``, so
  ``sign(det M) w / |m3| = zc`` (:func:`depth_sign`).
"""

from functools import lru_cache

import sympy as sp

from ._core import assert_equal, assert_true, assert_zero, c0, eq, f, r0, sx, sy

__all__ = [
    "distortion_model",
    "distortion_jacobian",
    "check_distortion_jacobian",
    "back_projection",
    "check_back_projection",
    "cayley_rotation",
    "depth_sign",
    "check_depth_sign",
]

xn, yn = sp.symbols("x_n y_n", real=True)
k1, k2, k3, p1, p2 = sp.symbols("k_1 k_2 k_3 p_1 p_2", real=True)
rho = sp.Symbol("r", nonnegative=True)


def distortion_model():
    """The Brown-Conrady map ``(xn, yn) -> (xd, yd)`` with OpenCV's coefficients, as a 2x1 matrix."""
    r2 = xn**2 + yn**2
    radial = 1 + k1 * r2 + k2 * r2**2 + k3 * r2**3
    return sp.Matrix([xn * radial + 2 * p1 * xn * yn + p2 * (r2 + 2 * xn**2),
                      yn * radial + p1 * (r2 + 2 * yn**2) + 2 * p2 * xn * yn])


def distortion_jacobian():
    """The Jacobian of the distortion, its symmetry, its determinant for a radial lens, and the fold.

    Returns
    -------
    dict of str to sympy objects
        ``"D"``: the map; ``"J"``: ``d (xd, yd) / d (xn, yn)``; ``"asymmetry"``:
        ``J12 - J21``, which is 0; ``"radial_det"``: Eq(det J, radial (radial + 2 r^2 radial'))
        for ``p1 = p2 = 0``, written with ``r``; ``"radial_slope"``: ``d r_d / d r`` of
        ``r_d = r radial(r^2)``; ``"fold"``: the ``r^2`` where it vanishes for k1 alone.
    """
    D = distortion_model()
    J = sp.simplify(D.jacobian([xn, yn]))
    radial = 1 + k1 * rho**2 + k2 * rho**4 + k3 * rho**6
    r_d = rho * radial
    slope = sp.expand(sp.diff(r_d, rho))
    J0 = J.subs({p1: 0, p2: 0})
    det_polar = sp.factor(sp.expand(J0.det()).subs(yn, 0).subs(xn, rho))
    s = sp.Symbol("s", positive=True)  # r^2
    return {
        "D": eq(sp.Symbol(r"\mathbf{x}_d"), D),
        "J": eq(sp.Symbol(r"\partial \mathbf{x}_d / \partial \mathbf{x}_n"), J),
        "asymmetry": eq(sp.Symbol("J_{12} - J_{21}"), sp.simplify(J[0, 1] - J[1, 0])),
        "radial_slope": eq(sp.Symbol(r"d r_d / d r"), slope),
        "radial_det": eq(sp.Symbol(r"\det J\ (p_1 = p_2 = 0,\ \mathbf{x}_n = (r, 0))"), det_polar),
        "fold": eq(sp.Symbol("r^2_{fold}"), sp.solve(sp.Eq((1 + 3 * k1 * s), 0), s)[0]),
    }


@lru_cache(maxsize=None)
def check_distortion_jacobian():
    """Prove :func:`distortion_jacobian` and compare it with ``camtheory.distortion`` at rational points.

    The Jacobian is symmetric; for a radial lens its determinant at radius r
    is ``radial(r^2) * d r_d / d r`` (so it vanishes at the fold); for k1
    alone the fold is at ``r^2 = -1 / (3 k1)``; distortion is linear in the
    coefficients; the numeric Jacobian and the symbolic one agree.
    """
    import numpy as np

    from camtheory import distortion

    out = distortion_jacobian()
    J = out["J"].rhs
    assert_zero(J[0, 1] - J[1, 0], "the Jacobian of Brown-Conrady distortion is symmetric", sp.expand)
    radial = 1 + k1 * rho**2 + k2 * rho**4 + k3 * rho**6
    assert_equal(out["radial_det"].rhs, radial * out["radial_slope"].rhs,
                 "det J = radial * d r_d / d r on the radius (p1 = p2 = 0)", sp.expand)
    slope_k1 = out["radial_slope"].rhs.subs({k2: 0, k3: 0})
    s = out["fold"].rhs
    assert_zero(slope_k1.subs(rho, sp.sqrt(s)), "d r_d / d r = 0 at r^2 = -1 / (3 k1)", sp.expand)
    D = distortion_model()
    for k in (k1, k2, k3, p1, p2):
        assert_zero(sp.diff(D, k, 2), f"distortion is linear in {k}", sp.expand)
    coefficients = {k1: sp.Rational(-1, 4), k2: sp.Rational(1, 10), p1: sp.Rational(1, 500),
                    p2: sp.Rational(-1, 700), k3: sp.Rational(-1, 50)}
    point = {xn: sp.Rational(3, 10), yn: sp.Rational(-1, 5)}
    exact = np.array(J.subs(coefficients).subs(point), dtype=float)
    numeric = distortion.distortion_jacobian([[0.3, -0.2]], [-0.25, 0.1, 0.002, -1 / 700, -0.02])[0]
    assert_true(np.allclose(exact, numeric, rtol=1e-14, atol=1e-15),
                f"camtheory.distortion.distortion_jacobian agrees with sympy: {numeric} vs {exact}")
    exact_D = np.array(D.subs(coefficients).subs(point), dtype=float).ravel()
    numeric_D = distortion.distort([[0.3, -0.2]], [-0.25, 0.1, 0.002, -1 / 700, -0.02])[0]
    assert_true(np.allclose(exact_D, numeric_D, rtol=1e-15), "camtheory.distortion.distort agrees with sympy")
    return True


def _generic_camera():
    """A 3x4 matrix of symbols, a symmetric conic, a line and a homogeneous point."""
    P = sp.Matrix(3, 4, sp.symbols("p_11:15 p_21:25 p_31:35", real=True))
    a, b, c_, d, e, g = sp.symbols("a b c d e g", real=True)
    C = sp.Matrix([[a, b / 2, d / 2], [b / 2, c_, e / 2], [d / 2, e / 2, g]])
    l = sp.Matrix(sp.symbols("l_1:4", real=True))
    X = sp.Matrix(sp.symbols("X_1:5", real=True))
    return P, C, l, X


def back_projection():
    """The plane ``P^T l`` of an image line and the cone ``P^T C P`` of an image conic.

    Returns
    -------
    dict of str to sympy objects
        ``"plane"``: Eq(pi, P^T l) with its entries; ``"on_plane"``:
        Eq(pi . X, l . (P X)); ``"cone"``: Eq(Q_co, P^T C P) as matrix
        symbols; ``"on_cone"``: Eq(X^T Q_co X, (P X)^T C (P X));
        ``"vertex"``: Eq(Q_co C_h, 0) for the centre ``P C_h = 0``.
    """
    P, C, l, X = _generic_camera()
    Ps, Cs, Xs = sp.MatrixSymbol("P", 3, 4), sp.MatrixSymbol("C", 3, 3), sp.MatrixSymbol("X", 4, 1)
    ls, Ch = sp.MatrixSymbol("l", 3, 1), sp.MatrixSymbol("C_h", 4, 1)
    Q = sp.Symbol("Q_{co}")
    return {
        "plane": eq(sp.Symbol(r"\pi"), sp.MatMul(Ps.T, ls, evaluate=False)),
        "plane_entries": eq(sp.Symbol(r"\pi"), P.T * l),
        "on_plane": eq(sp.MatMul(sp.MatMul(Ps.T, ls).T, Xs, evaluate=False), sp.MatMul(ls.T, Ps, Xs, evaluate=False)),
        "cone": eq(Q, sp.MatMul(Ps.T, Cs, Ps, evaluate=False)),
        "on_cone": eq(sp.MatMul(Xs.T, sp.MatMul(Ps.T, Cs, Ps), Xs, evaluate=False),
                      sp.MatMul(sp.MatMul(Ps, Xs).T, Cs, sp.MatMul(Ps, Xs), evaluate=False)),
        "vertex": eq(sp.MatMul(Q, Ch, evaluate=False), sp.ZeroMatrix(4, 1)),
    }


@lru_cache(maxsize=None)
def check_back_projection():
    """Prove :func:`back_projection` for a generic P, conic and line, and the vertex on an exact camera.

    Identically in the 12 entries of P: ``(P^T l) . X = l . (P X)`` and
    ``X^T (P^T C P) X = (P X)^T C (P X)``; the cone is symmetric; on an
    exact rational camera its vertex is the centre ``(-R^T T, 1)`` and it has
    rank 3 for a non-degenerate conic.
    """
    P, C, l, X = _generic_camera()
    assert_zero(((P.T * l).T * X - l.T * (P * X))[0], "(P^T l) . X = l . (P X)", sp.expand)
    Q = P.T * C * P
    assert_zero((X.T * Q * X - (P * X).T * C * (P * X))[0], "X^T (P^T C P) X = (P X)^T C (P X)", sp.expand)
    assert_zero(Q - Q.T, "P^T C P is symmetric", sp.expand)
    R = cayley_rotation(sp.Rational(1, 3), sp.Rational(-1, 4), sp.Rational(1, 5))
    Tn = sp.Matrix([sp.Rational(1, 2), -1, 7])
    Wn = sp.Matrix([[800, 0, 320], [0, 780, 240], [0, 0, 1]])
    Pn = Wn * R.row_join(Tn)
    Cn = sp.Matrix([[1, 0, -300], [0, 2, -400], [-300, -400, 160000]])  # the ellipse (x - 300)^2 + 2 (y - 200)^2 = 100^2
    Qn = Pn.T * Cn * Pn
    centre = sp.Matrix(list(-R.T * Tn) + [1])
    assert_zero(Qn * centre, "the cone's vertex is the centre of the camera")
    assert_true(Qn.rank() == 3, "the back-projected cone of a non-degenerate conic has rank 3")
    return True


def cayley_rotation(a, b, c):
    """An exact rotation with rational entries: Cayley's ``(I - S)^-1 (I + S)``, ``S = [(a, b, c)]x``.

    ``R^T R = I`` and ``det R = 1`` hold exactly for rational a, b, c (and
    identically after ``cancel`` for symbols), which an Euler-angle matrix
    gives only through trigonometric identities.
    """
    S = sp.Matrix([[0, -c, b], [c, 0, -a], [-b, a, 0]])
    return sp.simplify((sp.eye(3) - S).inv() * (sp.eye(3) + S))


#: The scale of P in :func:`depth_sign`: any nonzero real number, negative ones included.
_K = sp.Symbol("k", real=True, nonzero=True)


def depth_sign():
    """Why ``depth = sign(det M) w / |m3|`` is the depth zc for ``P = k W [R T]`` with any nonzero k.

    Returns
    -------
    dict of str to sympy objects
        ``"w"``: ``Eq(w, k zc)``; ``"zc"``: the depth ``r3 X + tz``;
        ``"det_M"``: ``Eq(det M, k^3 f^2 sx sy)``; ``"m3"``: ``Eq(|m3|^2, k^2)``;
        ``"depth"``: ``Eq(sign(det M) w / |m3|, zc)`` (``det R = 1`` and
        ``|r3| = 1`` hold exactly for Cayley's rotation).
    """
    k = _K
    a, b, c_ = sp.symbols("a b c", real=True)
    R = cayley_rotation(a, b, c_)
    T = sp.Matrix(sp.symbols("t_x t_y t_z", real=True))
    W = sp.Matrix([[f * sx, 0, c0], [0, f * sy, r0], [0, 0, 1]])
    P = k * W * R.row_join(T)
    X = sp.Matrix(sp.symbols("x y z", real=True))
    zc = (R * X + T)[2]
    w = (P * X.col_join(sp.Matrix([1])))[2]
    M = P[:, :3]
    det_M = sp.factor(sp.cancel(M.det()))
    m3_sq = sp.cancel(sum(M[2, j] ** 2 for j in range(3)))
    depth = sp.sign(det_M) * w / sp.sqrt(m3_sq)
    return {
        "w": eq(sp.Symbol("w"), sp.factor(sp.cancel(w))),
        "zc": eq(sp.Symbol("z_c"), sp.cancel(zc)),
        "det_M": eq(sp.Symbol(r"\det M"), det_M),
        "m3": eq(sp.Symbol(r"|\mathbf{m}_3|^2"), m3_sq),
        "depth": eq(sp.Symbol(r"\operatorname{sign}(\det M)\, w / |\mathbf{m}_3|"), sp.simplify(depth)),
    }


@lru_cache(maxsize=None)
def check_depth_sign():
    """Prove :func:`depth_sign`: ``w = k zc``, ``det M = k^3 f^2 sx sy``, ``|m3|^2 = k^2``, and the depth is zc for every k."""
    out = depth_sign()
    k, zc = _K, out["zc"].rhs
    assert_equal(out["w"].rhs, k * zc, "w = k zc: the last entry of P (X, 1) is the depth times the scale")
    assert_equal(out["det_M"].rhs, k**3 * f**2 * sx * sy, "det M = k^3 f^2 sx sy (det R = 1)")
    assert_equal(out["m3"].rhs, k**2, "|m3|^2 = k^2 (|r3| = 1)")
    # sign(k^3 f^2 sx sy) k / |k| = sign(k) k / |k| = 1 for k of either sign.
    for value in (sp.Rational(3, 2), sp.Rational(-7, 3)):
        d = out["depth"].rhs.subs(k, value)
        assert_equal(d, zc, f"the depth is zc for k = {value}", sp.cancel)
    return True
