"""Derivation 2: homogeneous coordinates, eqs. 5-10, P = W M (the symbolic side of :mod:`camtheory.camera`).

The perspective division of eq. 3 and the pixel map of eq. 4 become matrix
products once a 1 is appended to the image and object coordinates; the
scale lambda of the homogeneous equations is the depth z_c. The matrices are
multiplied out symbolically and compared with the block forms the notes print.
"""

from functools import lru_cache

import sympy as sp

from ._core import (
    R, T, X, assert_equal, assert_true, assert_zero, c, c0, eq, exact_rank, f, hstack, homogeneous, lam, r, r0,
    r1, r2, r3, sx, sy, tx, ty, tz, u, v, vstack, xc, yc, zc,
)
from .collinearity import collinearity_expressions

__all__ = [
    "homogeneous_form",
    "check_homogeneous",
    "intrinsic_matrix",
    "exterior_matrix",
    "projection_matrix",
    "eq10_matrices",
]


def intrinsic_matrix():
    """W of eq. 7, the product of the quantisation matrix (eq. 6) and diag(f, f, 1) (eq. 5)."""
    return _matrices()["W"]


def exterior_matrix():
    """M = [R | T] of eq. 8, 3x4, with R the generic symbolic matrix."""
    return _matrices()["M"]


def projection_matrix():
    """P = W M of eq. 9, 3x4."""
    return _matrices()["P"]


@lru_cache(maxsize=None)
def _matrices():
    K = sp.ImmutableMatrix(sp.diag(f, f, 1))  # eq. 5: perspective projection
    S = sp.ImmutableMatrix([[sx, 0, c0], [0, sy, r0], [0, 0, 1]])  # eq. 6: quantisation
    W = sp.ImmutableMatrix(S * K)  # eq. 7
    M = hstack(R, T)  # eq. 8
    P = sp.ImmutableMatrix(W * M)  # eq. 9
    return {"K": K, "S": S, "W": W, "M": M, "P": P}


@lru_cache(maxsize=None)
def eq10_matrices():
    """The two rewritings of eq. 9 in eq. 10, both 3x4 and both depending on X.

    Returns
    -------
    (A1, A2) : tuple of ImmutableMatrix
        ``A1`` moves the c_0 r_3 and r_0 r_3 terms into the last column as
        ``c_0 r_3 X``; ``A2`` writes them with ``z_c = r_3 X + t_z``. Unlike
        P they are not constant: each reproduces P (X, 1) only at its own X.
    """
    zc_expr = (r3 * X)[0] + tz
    zero = sp.zeros(1, 3)
    A1 = vstack(
        hstack(sx * f * r1, sp.Matrix([[c0 * (r3 * X)[0] + sx * f * tx + c0 * tz]])),
        hstack(sy * f * r2, sp.Matrix([[r0 * (r3 * X)[0] + sy * f * ty + r0 * tz]])),
        hstack(zero, sp.Matrix([[zc_expr]])),
    )
    A2 = vstack(
        hstack(sx * f * r1, sp.Matrix([[sx * f * tx + c0 * zc_expr]])),
        hstack(sy * f * r2, sp.Matrix([[sy * f * ty + r0 * zc_expr]])),
        hstack(zero, sp.Matrix([[zc_expr]])),
    )
    return A1, A2


def homogeneous_form():
    """Write eqs. 3-4 and the pose as matrix products: P = W M.

    Appending a 1 turns the perspective division into a matrix product up to
    a scale: diag(f, f, 1) X_c = z_c (u, v, 1), so the scale of eq. 5 is the
    depth z_c (not the z_c / f of eq. 3). The pixel map of eq. 4 is exactly
    linear in homogeneous form (eq. 6), the two multiply into the intrinsic
    matrix W (eq. 7), the pose is the 3x4 exterior matrix M = [R | T]
    (eq. 8), and P = W M (eq. 9). Because det(R) = 1 for a rotation,
    det(W R) = det(W) = f^2 s_x s_y, so the left 3x3 block of P is invertible
    exactly when f, s_x and s_y are nonzero. Eq. 10 rewrites P (X, 1) with a
    matrix whose last column contains z_c, and hence X itself.

    Returns
    -------
    dict of str to sympy objects
        ``"eq5"``: Eq(lambda (u, v, 1), diag(f, f, 1) X_c); ``"lambda"``:
        Eq(lambda, z_c); ``"eq6"``: the quantisation in homogeneous form;
        ``"W"``, ``"M"``, ``"P"``: Eq(symbol, matrix); ``"P_blocks"``: Eq(P,
        block form of eq. 9 with the rows r_i of R); ``"det_WR"``:
        Eq(det(W R), f^2 s_x s_y det(R)); ``"eq10"``: Eq(P (X, 1), A2 (X, 1)).
    """
    m = _matrices()
    A1, A2 = eq10_matrices()
    Wsym, Rsym = sp.MatrixSymbol("W", 3, 3), sp.MatrixSymbol("R", 3, 3)
    Msym, Psym = sp.MatrixSymbol("M", 3, 4), sp.MatrixSymbol("P", 3, 4)
    Xc = sp.ImmutableMatrix([xc, yc, zc])
    Xh = homogeneous(X)
    r1s, r2s, r3s = sp.symbols(r"\mathbf{r}_1 \mathbf{r}_2 \mathbf{r}_3", commutative=False)
    blocks = sp.Matrix(
        [[sx * f * r1s + c0 * r3s, sx * f * tx + c0 * tz],
         [sy * f * r2s + r0 * r3s, sy * f * ty + r0 * tz],
         [r3s, tz]]
    )
    return {
        "eq5": eq(lam * sp.ImmutableMatrix([u, v, 1]), sp.MatMul(m["K"], Xc, evaluate=False)),
        "lambda": eq(lam, zc),
        "eq6": eq(sp.ImmutableMatrix([c, r, 1]), sp.MatMul(m["S"], sp.ImmutableMatrix([u, v, 1]), evaluate=False)),
        "W": eq(Wsym, m["W"]),
        "M": eq(Msym, m["M"]),
        "P": eq(Psym, m["P"]),
        "P_blocks": eq(Psym, sp.ImmutableMatrix(blocks)),
        "det_WR": eq(sp.Determinant(Wsym * Rsym), f**2 * sx * sy * sp.Determinant(Rsym)),
        "eq10": eq(sp.MatMul(Psym, Xh, evaluate=False), sp.MatMul(A2, Xh, evaluate=False)),
    }


@lru_cache(maxsize=None)  # a proof is deterministic: run it once per process
def check_homogeneous():
    """Prove eqs. 5-10: the scale lambda = z_c, W, P = W M in the notes' block form, the collinearity equations, det(W R), eq. 10.

    Returns True; raises AssertionError naming the failed identity.
    """
    m = _matrices()
    Xc = R * X + T
    # eq. 5: diag(f, f, 1) X_c = z_c (u, v, 1) with (u, v) from eq. 3, so lambda = z_c.
    uv1 = sp.Matrix([f * Xc[0] / Xc[2], f * Xc[1] / Xc[2], 1])
    assert_equal(m["K"] * Xc, Xc[2] * uv1, "eq. 5 with lambda = z_c")
    # Eq. 3's scale is z_c / f: the two lambdas differ by the factor f.
    lam3 = Xc[2] / f
    assert_equal(Xc, lam3 * sp.Matrix([uv1[0], uv1[1], f]), "eq. 3 with lambda = z_c / f")
    # eq. 7: W as printed in the notes.
    W_notes = sp.Matrix([[sx * f, 0, c0], [0, sy * f, r0], [0, 0, 1]])
    assert_equal(m["W"], W_notes, "eq. 7, W = S diag(f, f, 1)")
    # eq. 9: P = W M equals the block matrix printed by the notes, row by row.
    P_notes = vstack(
        hstack(sx * f * r1 + c0 * r3, sp.Matrix([[sx * f * tx + c0 * tz]])),
        hstack(sy * f * r2 + r0 * r3, sp.Matrix([[sy * f * ty + r0 * tz]])),
        hstack(r3, sp.Matrix([[tz]])),
    )
    assert_equal(m["P"], P_notes, "eq. 9, P = W M in block form")
    # P (X, 1) divided by its third entry is the collinearity equations.
    ph = m["P"] * homogeneous(X)
    c_expr, r_expr = collinearity_expressions()
    assert_equal(ph[2], Xc[2], "third row of P (X, 1) is the depth z_c")
    assert_equal(ph[0] / ph[2], c_expr, "P (X, 1) dehomogenised, c")
    assert_equal(ph[1] / ph[2], r_expr, "P (X, 1) dehomogenised, r")
    # det(W R) = det(W) det(R) for any 3x3 R, and det(W) = f^2 sx sy.
    # f, sx, sy are declared positive elsewhere; use unrestricted twins so the
    # equivalence det(W R) != 0 <=> f sx sy != 0 is not assumed away.
    F, SX, SY = sp.symbols("F S_X S_Y")
    Wg = m["W"].subs({f: F, sx: SX, sy: SY})
    assert_equal((Wg * R).det(method="berkowitz"), Wg.det() * R.det(), "det(W R) = det(W) det(R)", sp.expand)
    assert_equal(Wg.det(), F**2 * SX * SY, "det(W) = f^2 sx sy", sp.expand)
    # eq. 10: both rewritings reproduce P (X, 1) at the point X they are built for.
    A1, A2 = eq10_matrices()
    assert_equal(A1 * homogeneous(X), ph, "eq. 10, first rewriting", sp.expand)
    assert_equal(A2 * homogeneous(X), ph, "eq. 10, second rewriting", sp.expand)
    # ... but they are not constant matrices: they depend on X, unlike P.
    assert_true(A2.free_symbols >= set(X), "eq. 10's matrix contains X through z_c")
    return True


# --- points at infinity, lines, the centre, rays and the hierarchy of cameras ---------

__all__ += ["projective_geometry", "check_projective_geometry", "camera_hierarchy", "check_camera_hierarchy",
            "hierarchy_jacobian", "hierarchy_jacobian_shown", "null_directions",
            "HIERARCHY"]


def _exact_camera():
    """An exact rational camera: the Pythagorean rotation, rational W and T (for checks that need R R^T = I)."""
    from .rotations import pythagorean_factors

    Rx, Ry, Rz = pythagorean_factors()
    Rn = sp.Matrix(Rx * Ry * Rz)
    Wn = _matrices()["W"].subs({f: sp.Rational(3, 2), sx: 500, sy: 480, c0: 320, r0: 240})
    Tn = sp.Matrix([sp.Rational(1, 3), -sp.Rational(1, 2), 5])
    return sp.Matrix(Wn), Rn, Tn


def projective_geometry():
    """Points at infinity, vanishing points, lines as 3-vectors, the camera centre and back-projected rays.

    A direction d is the point at infinity (d, 0): all lines along d meet
    there, and its image P (d, 0) = W R d, the vanishing point, does not
    depend on T. The first three columns of P are therefore the vanishing
    points of the object axes, and the fourth, P (0, 0, 0, 1) = W T, is the
    image of the origin. An image line is a 3-vector l, the points x on it
    satisfy l . x = 0, the line through two points is their cross product
    and two lines meet in the cross product of their vectors; parallel
    lines meet at a point with last coordinate 0. The centre C = (-R^T T, 1)
    spans the null space of P, and the pseudo-inverse P^+ = P^T (P P^T)^-1
    gives one point P^+ x of the ray of the pixel x; the whole ray is
    P^+ x + mu C.

    Returns
    -------
    dict of str to sympy objects
        ``"vanishing"``: Eq(P (d, 0), W R d); ``"columns"``: Eq(P e_4, W T);
        ``"centre"``: Eq(P (C, 1), 0) with C = -R^T T; ``"join"``: Eq(l, x1 x x2)
        with components; ``"incidence"``: Eq(l . x1, 0); ``"parallel"``:
        the meet of two parallel lines; ``"pseudo_inverse"``: Eq(P^+, P^T (P P^T)^-1);
        ``"ray"``: Eq(P (P^+ x + mu C), x).
    """
    x1 = sp.Matrix(sp.symbols("x_1 y_1 w_1", real=True))
    x2 = sp.Matrix(sp.symbols("x_2 y_2 w_2", real=True))
    a, b, k1, k2 = sp.symbols("a b k_1 k_2", real=True)
    Ps, Ws, Rs = sp.MatrixSymbol("P", 3, 4), sp.MatrixSymbol("W", 3, 3), sp.MatrixSymbol("R", 3, 3)
    Ts, ds, Cs = sp.MatrixSymbol("T", 3, 1), sp.MatrixSymbol("d", 3, 1), sp.MatrixSymbol("C", 3, 1)
    xs, mu = sp.MatrixSymbol("x", 3, 1), sp.Symbol("mu")
    Pp = sp.Symbol("P^{+}")
    l = sp.ImmutableMatrix(x1.cross(x2))
    return {
        "vanishing": eq(sp.MatMul(Ps, sp.Symbol(r"(d, 0)"), evaluate=False), sp.MatMul(Ws, Rs, ds, evaluate=False)),
        "columns": eq(sp.MatMul(Ps, sp.ImmutableMatrix([0, 0, 0, 1]), evaluate=False), sp.MatMul(Ws, Ts, evaluate=False)),
        "centre": eq(sp.MatMul(Ps, sp.Symbol(r"(C, 1)"), evaluate=False), sp.ImmutableMatrix([0, 0, 0])),
        "centre_value": eq(Cs, -sp.MatMul(Rs.T, Ts, evaluate=False)),
        "join": eq(sp.Symbol(r"{\mathbf{l} = \mathbf{x}_1 \times \mathbf{x}_2}"), l),
        "incidence": eq(sp.Symbol(r"{\mathbf{l} \cdot \mathbf{x}_1}"), sp.expand((l.T * x1)[0])),
        "parallel": eq(sp.Symbol(r"{(a, b, k_1) \times (a, b, k_2)}"),
                       sp.factor(sp.ImmutableMatrix(sp.Matrix([a, b, k1]).cross(sp.Matrix([a, b, k2]))))),
        "pseudo_inverse": eq(Pp, sp.MatMul(Ps.T, sp.Inverse(sp.MatMul(Ps, Ps.T)), evaluate=False)),
        "ray": eq(sp.MatMul(Ps, sp.Symbol(r"(P^{+} x + \mu\, C)"), evaluate=False), xs),
    }


@lru_cache(maxsize=None)
def check_projective_geometry():
    """Prove the statements of :func:`projective_geometry`.

    Identically: P (d, 0) = W R d; the columns of P are the images of the
    axes' points at infinity and of the origin; l = x1 x x2 passes through
    both points; parallel lines meet at infinity; the images of two points of
    a 3-D line and the vanishing point of its direction are collinear. On an
    exact rational camera (where R R^T = I holds exactly): P (-R^T T, 1) = 0,
    P P^+ = I, and P (P^+ x + mu C) = x for every pixel x and every mu.
    Returns True; raises AssertionError naming the failed identity.
    """
    P = sp.Matrix(_matrices()["P"])
    W = sp.Matrix(_matrices()["W"])
    d = sp.Matrix(sp.symbols("d_x d_y d_z", real=True))
    assert_equal(P * sp.Matrix(list(d) + [0]), W * R * d, "P (d, 0) = W R d: vanishing points ignore T", sp.expand)
    for i in range(4):
        e = sp.Matrix([int(i == j) for j in range(4)])
        assert_equal(P * e, P[:, i], f"column {i + 1} of P is the image of e_{i + 1}")
    assert_equal(P[:, 3], W * T, "column 4 of P is W T, the image of the origin", sp.expand)
    x1 = sp.Matrix(sp.symbols("x_1 y_1 w_1", real=True))
    x2 = sp.Matrix(sp.symbols("x_2 y_2 w_2", real=True))
    l = x1.cross(x2)
    assert_zero(sp.expand((l.T * x1)[0]), "l = x1 x x2 passes through x1")
    assert_zero(sp.expand((l.T * x2)[0]), "l = x1 x x2 passes through x2")
    x3 = sp.Matrix(sp.symbols("x_3 y_3 w_3", real=True))
    met = l.cross(x1.cross(x3))  # the meet of two lines through x1 is x1, up to scale
    assert_zero(sp.expand(met.cross(x1)), "the meet of two lines through x1 is x1 (up to scale)")
    a, b, k1, k2 = sp.symbols("a b k_1 k_2", real=True)
    meet = sp.Matrix([a, b, k1]).cross(sp.Matrix([a, b, k2]))
    assert_equal(meet, (k2 - k1) * sp.Matrix([b, -a, 0]), "parallel lines meet at infinity, along (b, -a)", sp.expand)
    # A 3-D line X0 + t d: images of X0 and X0 + d and the vanishing point of d lie on one image line.
    Pg = sp.Matrix(3, 4, sp.symbols("p_1:13", real=True))
    X0 = sp.Matrix(sp.symbols("X_1:4", real=True))
    img0, img1 = Pg * sp.Matrix(list(X0) + [1]), Pg * sp.Matrix(list(X0 + d) + [1])
    vp = Pg * sp.Matrix(list(d) + [0])
    assert_zero(sp.expand((img0.cross(img1).T * vp)[0]), "the image of a line passes through its vanishing point")
    # Centre and rays on an exact camera.
    Wn, Rn, Tn = _exact_camera()
    Pn = Wn * Rn.row_join(Tn)
    Cn = sp.Matrix(list(-Rn.T * Tn) + [1])
    assert_zero(Pn * Cn, "P (-R^T T, 1) = 0: the centre is the null vector of P")
    assert_true(Pn.rank() == 3, "the exact camera has rank 3")
    Pplus = Pn.T * (Pn * Pn.T).inv()
    assert_equal(Pn * Pplus, sp.eye(3), "P P^+ = I")
    c_, r_, mu = sp.symbols("c r mu", real=True)
    x = sp.Matrix([c_, r_, 1])
    assert_equal(Pn * (Pplus * x + mu * Cn), x, "every point P^+ x + mu C of the ray projects to x", sp.expand)
    return True


#: The cameras of the hierarchy, from the most general to the most special, with their parameters.
HIERARCHY = (
    "projective", "perspective", "affine", "paraperspective", "weak_perspective", "scaled_orthographic",
    "orthographic",
)

_INTERIOR = (f, sx, sy, c0, r0)


def _hierarchy_matrices():
    """Each model's P as a function of its parameters (angles omega, phi, kappa for R).

    The affine camera is the general one, a 2 x 3 block and a translation over the last row (0, 0, 0, 1).
    Weak perspective is eq. 13 (eq. 17 is the same camera written about the centroid). Para-perspective is the
    first-order Taylor expansion of perspective about the object frame's origin (the reference point, whose
    camera coordinates are T): ``[[J, pbar], [0, 0, 0, 1]]`` with ``J = (A - pbar r3) / tz``.
    """
    from .rotations import euler_matrix, kappa, omega, phi

    Re = sp.Matrix(euler_matrix())
    r1e, r2e, r3e = Re[0, :], Re[1, :], Re[2, :]
    angles = (omega, phi, kappa)
    zb, s = sp.symbols("zbar s", positive=True)
    W = sp.Matrix(_matrices()["W"])
    p = sp.symbols("p_1:13", real=True)
    m = sp.symbols("m_11 m_12 m_13 m_21 m_22 m_23 v_1 v_2", real=True)
    last = sp.Matrix([[0, 0, 0, 1]])
    affine = sp.Matrix([[m[0], m[1], m[2], m[6]], [m[3], m[4], m[5], m[7]]]).col_join(last)

    def scaled(scale):
        return vstack(hstack(scale * sx * r1e, sp.Matrix([[scale * sx * tx + c0]])),
                      hstack(scale * sy * r2e, sp.Matrix([[scale * sy * ty + r0]])), last)

    weak = vstack(hstack(f * sx * r1e, sp.Matrix([[f * sx * tx + c0 * zb]])),
                  hstack(f * sy * r2e, sp.Matrix([[f * sy * ty + r0 * zb]])),
                  sp.Matrix([[0, 0, 0, zb]]))
    A = (W * Re)[:2, :]
    pbar = (W * T)[:2, :] / tz
    para = hstack((A - pbar * r3e) / tz, pbar).col_join(last)
    return {
        "projective": (sp.Matrix(3, 4, p), p),
        "perspective": (W * Re.row_join(T), _INTERIOR + angles + (tx, ty, tz)),
        "affine": (affine, m),
        "paraperspective": (para, _INTERIOR + angles + (tx, ty, tz)),
        "weak_perspective": (weak, _INTERIOR + angles + (tx, ty, zb)),
        "scaled_orthographic": (scaled(s), (sx, sy, c0, r0) + angles + (tx, ty, s)),
        "orthographic": (scaled(1), (sx, sy, c0, r0) + angles + (tx, ty)),
    }


def _generic_point(symbols):
    """An exact generic point: Pythagorean (cos, sin) for the angles, distinct rationals for the rest."""
    from .rotations import PYTHAGOREAN_ANGLES, kappa, omega, phi

    point = {}
    for a, (ca, sa) in zip((omega, phi, kappa), PYTHAGOREAN_ANGLES):
        point[sp.cos(a)], point[sp.sin(a)] = ca, sa
    others = sorted(set(symbols) - {omega, phi, kappa}, key=str)
    for i, sym in enumerate(others):
        point[sym] = sp.Rational(7 + 3 * i, 5 + 2 * i)
    return point


def _at(expr, point):
    return sp.Matrix(expr).xreplace(point).xreplace(point)


def hierarchy_jacobian(model):
    """The Jacobian of the twelve entries of a model's P (row by row) with respect to its parameters.

    Returns
    -------
    J : sympy.Matrix, shape (12, n)
        Symbolic; column j is the derivative of vec(P) along parameter j.
    vecP : sympy.Matrix, shape (12, 1)
        The entries of P, which is the direction in which k P moves when its scale k changes.
    params : tuple of sympy.Symbol
    """
    P, params = _hierarchy_matrices()[model]
    vecP = sp.Matrix(P).reshape(12, 1)
    return vecP.jacobian(list(params)), vecP, tuple(params)


def hierarchy_jacobian_shown(model):
    """The Jacobian a reader can read: vec(P) against the interior parameters and the translation.

    The entries of R are written as symbols ``r_ij`` (R does not depend on these
    parameters, so the derivatives are exact), and the three angle columns are
    left out: they carry the rotation's own three degrees of freedom and none
    of the named null directions.

    Returns
    -------
    J : sympy.Matrix, shape (12, m)
        Column j is the derivative of vec(P), row by row, along ``params[j]``.
    params : tuple of sympy.Symbol
        The model's parameters other than omega, phi, kappa, in its order.
    """
    from .rotations import euler_matrix, kappa, omega, phi

    P, params = _hierarchy_matrices()[model]
    R = euler_matrix()
    P = sp.Matrix(P)
    for i in range(3):
        for j in range(3):
            P = P.subs(R[i, j], sp.Symbol(f"r_{i + 1}{j + 1}"))
    if P.free_symbols & {omega, phi, kappa}:
        raise ValueError(f"model {model!r}: its P is not a function of the entries of R alone; "
                         f"expected a model whose P is W [R T]-like, got angles left in {sorted(map(str, P.free_symbols))}")
    kept = tuple(p for p in params if p not in (omega, phi, kappa))
    return P.reshape(12, 1).jacobian(list(kept)), kept


def _dof(P, params):
    """Degrees of freedom of P(params) up to scale: rank [dP/dparams | P] - 1 at an exact generic point.

    The matrices k P(params), k != 0, form a cone; its dimension is the rank of
    the Jacobian with the scale direction P itself added as one more column,
    and one less once the scale is divided out.
    """
    vecP = sp.Matrix(P).reshape(12, 1)
    J = vecP.jacobian(list(params)).row_join(vecP)
    # A generic point: the rank is maximal on an open dense set.
    return exact_rank(_at(J, _generic_point(J.free_symbols))) - 1


def null_directions():
    """The named directions in parameter space along which a model's P does not change, or only scales.

    A direction ``d`` (a change of the parameters, in the order of the model's parameter tuple) with
    ``J d = 0`` leaves P unchanged to first order: the parameters cannot be told apart along it. One with
    ``J d = vec(P)`` only rescales P, which is invisible too, since P is defined up to scale. Only the
    perspective models list their directions here, the general matrices having none to name.

    Returns
    -------
    dict of str to list of (str, sympy.Matrix, str)
        For each model: (name, direction as a column vector, ``"unchanged"`` or ``"scales P"``).
    """
    zb, s = sp.symbols("zbar s", positive=True)
    mats = _hierarchy_matrices()

    def vec(model, **changes):
        names = [str(q) for q in mats[model][1]]
        d = [0] * len(names)
        for name, value in changes.items():
            d[names.index(name)] = value
        return sp.Matrix(d)

    fs = dict(f=f, s_x=-sx, s_y=-sy)
    out = {
        "perspective": [("f up, s_x and s_y down", vec("perspective", **fs), "unchanged")],
        "weak_perspective": [
            ("f up, s_x and s_y down", vec("weak_perspective", **fs), "unchanged"),
            ("c_0 against t_x", vec("weak_perspective", c_0=f * sx, t_x=-zb), "unchanged"),
            ("r_0 against t_y", vec("weak_perspective", r_0=f * sy, t_y=-zb), "unchanged"),
            ("f and zbar together", vec("weak_perspective", f=f, zbar=zb), "scales P"),
        ],
        "scaled_orthographic": [
            ("s up, s_x and s_y down", vec("scaled_orthographic", s=s, s_x=-sx, s_y=-sy), "unchanged"),
            ("c_0 against t_x", vec("scaled_orthographic", c_0=s * sx, t_x=-1), "unchanged"),
            ("r_0 against t_y", vec("scaled_orthographic", r_0=s * sy, t_y=-1), "unchanged"),
        ],
        "orthographic": [
            ("c_0 against t_x", vec("orthographic", c_0=sx, t_x=-1), "unchanged"),
            ("r_0 against t_y", vec("orthographic", r_0=sy, t_y=-1), "unchanged"),
        ],
        "paraperspective": [
            ("f up, s_x and s_y down", vec("paraperspective", **fs), "unchanged"),
            # a dolly zoom: f and T grow together (f/t_z and the centroid's direction T/t_z stay), and the
            # principal point moves to keep the centroid's image where it was
            ("f and T together, c_0 and r_0 against them",
             vec("paraperspective", f=f, t_x=tx, t_y=ty, t_z=tz, c_0=-f * sx * tx / tz, r_0=-f * sy * ty / tz),
             "unchanged"),
        ],
    }
    return out


def camera_hierarchy():
    """The hierarchy of cameras and the degrees of freedom of each, computed from the rank of a Jacobian.

    A camera matrix is defined up to scale, so its degrees of freedom are the
    dimension of the set of matrices k P(parameters): the rank of the
    Jacobian of the twelve entries with respect to the parameters, with the
    scale direction added, minus one. A parameter that only appears in a
    product with another (f and s_x, s_y) or that one scale absorbs (zbar in
    weak perspective) does not count. Each model is counted twice: with every
    parameter free, and with the interior parameters f, s_x, s_y, c_0, r_0
    known (a calibrated camera: only what moves with the camera and the
    model's own references are free).

    Returns
    -------
    dict of str to dict
        For each model of :data:`HIERARCHY`: ``"parameters"`` (names, tuple of
        str), ``"rank"`` (rank of the Jacobian), ``"nullity"`` (parameters less
        the rank), ``"scale_reachable"`` (whether moving the parameters can
        rescale P, so that one more direction is invisible), ``"dof"`` (int)
        and ``"dof_calibrated"`` (int).
    """
    out = {}
    for model, (P, params) in _hierarchy_matrices().items():
        free = tuple(q for q in params if q not in _INTERIOR)
        fixed = {q: sp.Rational(11 + 2 * i, 7 + i) for i, q in enumerate(_INTERIOR)}
        J, vecP, _ = hierarchy_jacobian(model)
        point = _generic_point(J.free_symbols | vecP.free_symbols)
        rank = exact_rank(_at(J, point))
        with_scale = exact_rank(_at(J.row_join(vecP), point))
        out[model] = {
            "parameters": tuple(str(q) for q in params),
            "rank": rank,
            "nullity": len(params) - rank,
            "scale_reachable": with_scale == rank,
            "dof": _dof(P, params),
            "dof_calibrated": _dof(sp.Matrix(P).xreplace(fixed), free),
        }
    return out


#: The degrees of freedom the book states: (every parameter free, calibrated).
EXPECTED_DOF = {"projective": (11, 11), "perspective": (10, 6), "affine": (8, 8), "paraperspective": (8, 6),
                "weak_perspective": (7, 6), "scaled_orthographic": (7, 6), "orthographic": (7, 5)}


@lru_cache(maxsize=None)
def check_camera_hierarchy():
    """Prove the degrees of freedom of the hierarchy (``EXPECTED_DOF``) and name every lost direction.

    The counts are ranks computed by :func:`camera_hierarchy`; this check
    compares them with the values the book states. For every model of
    :func:`null_directions` it then proves, symbolically for all parameter values, that each named direction
    leaves P unchanged (J d = 0) or only rescales it (J d = vec P), and, at the generic point, that the named
    directions are independent and as many as the parameters less the degrees of freedom less one (the scale),
    so no lost direction goes unnamed. Para-perspective names two of its three; the check confirms its null
    space has dimension 3 (the third trades the slant of the centroid ray, t_x/t_z and t_y/t_z, against the two
    pixel scales and a turn of the camera, which keep J J^T and the projection direction). Returns True; raises AssertionError naming the failed count.
    """
    h = camera_hierarchy()
    for model, (dof, calibrated) in EXPECTED_DOF.items():
        assert_true(h[model]["dof"] == dof, f"{model}: {h[model]['dof']} degrees of freedom, expected {dof}")
        assert_true(h[model]["dof_calibrated"] == calibrated,
                    f"{model}, calibrated: {h[model]['dof_calibrated']} degrees of freedom, expected {calibrated}")
    for model, named in null_directions().items():
        J, vecP, params = hierarchy_jacobian(model)
        for name, d, kind in named:
            target = sp.zeros(12, 1) if kind == "unchanged" else vecP
            assert_zero(J * d - target, f"{model}: {name} ({kind})", lambda e: sp.simplify(sp.expand(e)))
        point = _generic_point(J.free_symbols | vecP.free_symbols)
        D = sp.Matrix.hstack(*[_at(d, point) for _, d, _ in named])
        assert_true(exact_rank(D) == len(named), f"{model}: the named directions are independent")
        lost = len(params) - h[model]["dof"]
        if model != "paraperspective":
            assert_true(len(named) == lost, f"{model}: {lost} directions lost, {len(named)} named")
    assert_true(h["perspective"]["nullity"] == 1 and not h["perspective"]["scale_reachable"],
                "perspective: one direction leaves P unchanged, none rescales it")
    assert_true(h["weak_perspective"]["nullity"] == 3 and h["weak_perspective"]["scale_reachable"],
                "weak perspective: three directions leave P unchanged and one rescales it")
    assert_true(h["paraperspective"]["nullity"] == 3, "para-perspective: three directions leave P unchanged")
    P, _ = _hierarchy_matrices()["weak_perspective"]
    assert_true(tz not in sp.Matrix(P).free_symbols, "weak perspective does not depend on tz")
    return True
