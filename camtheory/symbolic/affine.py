"""Derivations 4 and 5: the affine camera and the non-perspective camera.

The first-order Taylor expansion of the perspective map about the centroid
is computed with sympy's Jacobian, proven equal to the notes' closed form
[I2, -(cbar, rbar)] [[w1; w2] R; r3] / (r3 Xbar + w3 T), and compared with
the weak-perspective matrix of eqs. 16-17 and with para-perspective. The
non-perspective camera (constant p34) is reduced to (c, r) = M X + v, and the
number of independent parameters of M is computed as the rank of the
Jacobian of its parameterisation.
"""

from functools import lru_cache

import sympy as sp

from ._core import (
    R, T, X, Xbar, assert_equal, assert_true, assert_zero, c, c0, eq, exact_rank, f, homogeneous, r, r0, r1,
    r2, r3, sx, sy, tx, ty, tz, xbar, xbar_c, ybar, ybar_c, zbar, zbar_c,
)
from .approximations import eq10_in_zc, paraperspective_pixels, weak_perspective_matrix
from .homogeneous import intrinsic_matrix
from .rotations import PYTHAGOREAN_ANGLES, euler_matrix, kappa, omega, phi

__all__ = [
    "taylor",
    "check_taylor",
    "taylor_expressions",
    "eq17_matrix",
    "check_eq17",
    "non_perspective",
    "check_non_perspective",
    "parameter_count",
    "check_parameter_count",
    "weak_M_jacobian",
]


@lru_cache(maxsize=None)
def taylor_expressions():
    """The pieces of the Taylor expansion about Xbar.

    Returns
    -------
    dict of str to ImmutableMatrix / expression
        ``"F"``: the perspective map (c, r) = f(X), 2x1; ``"pbar"``: f(Xbar);
        ``"dbar"``: r3 Xbar + w3 T; ``"J"``: sympy's Jacobian of f at Xbar,
        2x3; ``"J_notes"``: the notes' closed form; ``"linear"``: the
        expansion pbar + J (X - Xbar).
    """
    W = intrinsic_matrix()
    W12, w3 = W[:2, :], W[2, :]
    F = (W12 * (R * X + T)) / ((r3 * X)[0] + (w3 * T)[0])
    at = dict(zip(X, Xbar))
    pbar = sp.ImmutableMatrix(F.subs(at))
    dbar = (r3 * Xbar)[0] + (w3 * T)[0]
    J = sp.ImmutableMatrix(F.jacobian(list(X)).subs(at))
    J_notes = sp.ImmutableMatrix(
        sp.Matrix.hstack(sp.eye(2), -pbar) * sp.Matrix.vstack(W12 * R, r3) / dbar
    )
    linear = sp.ImmutableMatrix(pbar + J * (X - Xbar))
    return {"F": sp.ImmutableMatrix(F), "pbar": pbar, "dbar": dbar, "J": J, "J_notes": J_notes, "linear": linear}


def eq17_matrix():
    """The notes' P_affine (eq. 17) with (xbar_c, ybar_c, zbar_c) = R Xbar + T, to be applied to X - Xbar."""
    Xbc = R * Xbar + T
    return sp.ImmutableMatrix([
        [sx * f * r1[0], sx * f * r1[1], sx * f * r1[2], sx * f * Xbc[0] + c0 * Xbc[2]],
        [sy * f * r2[0], sy * f * r2[1], sy * f * r2[2], sy * f * Xbc[1] + r0 * Xbc[2]],
        [0, 0, 0, Xbc[2]],
    ])


def _apply(P, V):
    """Pixel coordinates (2x1) of the point V under the 3x4 matrix P."""
    ph = P * homogeneous(V)
    return sp.ImmutableMatrix([ph[0] / ph[2], ph[1] / ph[2]])


def taylor():
    """First-order Taylor expansion of the perspective map about the centroid Xbar.

    The perspective map sends X to ([w1; w2] (R X + T)) / (r3 X + w3 T),
    with w_i the rows of W. Differentiating the quotient at Xbar gives the
    Jacobian ([w1; w2] R - pbar r3) / (r3 Xbar + w3 T), where pbar =
    (cbar, rbar) is the image of the centroid and r3 is the third row of R
    (a row vector, not its transpose). This is exactly the notes' closed form
    [I2, -pbar] [[w1; w2] R; r3] / (r3 Xbar + w3 T). The linearised map is
    para-perspective; it coincides with eq. 17 (weak perspective) only when
    the centroid projects onto the principal point, because the two
    Jacobians differ by -(pbar - (c0, r0)) r3 / zbar_c.

    Returns
    -------
    dict of str to sympy objects
        ``"f"``: Eq(f(X), perspective map); ``"J"``: Eq(df/dX at Xbar, sympy's
        Jacobian); ``"J_notes"``: the notes' closed form; ``"expansion"``:
        Eq((c, r), pbar + J (X - Xbar)); ``"J_minus_weak"``: the difference
        between the Taylor Jacobian and the linear part of eq. 17.
    """
    e = taylor_expressions()
    fX = sp.Function("f")(sp.Symbol("X"))
    Jsym = sp.MatrixSymbol(r"\frac{\partial f}{\partial X}(\bar{X})", 2, 3)
    cbar, rbar = sp.symbols("cbar rbar", real=True)
    r3sym = sp.MatrixSymbol(r"\mathbf{r}_3", 1, 3)
    diff = -sp.MatMul(sp.ImmutableMatrix([cbar - c0, rbar - r0]), r3sym) / zbar_c
    return {
        "f": eq(fX, e["F"]),
        "J": eq(Jsym, e["J"]),
        "J_notes": eq(Jsym, e["J_notes"]),
        "expansion": eq(sp.ImmutableMatrix([c, r]), sp.MatAdd(e["pbar"], sp.MatMul(Jsym, X - Xbar))),
        "J_minus_weak": eq(sp.Symbol(r"J - J_{\mathrm{weak}}"), diff),
    }


@lru_cache(maxsize=None)  # a proof is deterministic: run it once per process
def check_taylor():
    """Prove the Taylor Jacobian equals the notes' closed form (with r3, not r3^T), equals para-perspective, and differs from eq. 17 by -(pbar - p0) r3 / zbar_c.

    Returns True; raises AssertionError naming the failed identity.
    """
    e = taylor_expressions()
    assert_equal(e["J"], e["J_notes"], "Jacobian of the perspective map = notes' closed form")
    # The notes' intermediate line, with the outer product (2x1)(1x3): the r3 row is required.
    W12 = intrinsic_matrix()[:2, :]
    mid = W12 * R / e["dbar"] - (W12 * R * Xbar + W12 * T) * r3 / e["dbar"] ** 2
    assert_equal(e["J"], mid, "notes' second line of the expansion (with r3 as a row)")
    try:
        (W12 * R * Xbar) * r3.T
    except sp.ShapeError:
        pass
    else:
        raise AssertionError("(2x1) times r3^T (3x1) should be undefined")
    # Linearisation = para-perspective (derived geometrically in approximations).
    assert_equal(e["linear"], paraperspective_pixels(), "first-order Taylor expansion = para-perspective")
    # Exact at the centroid and with the right first derivative.
    assert_equal(e["linear"].subs(dict(zip(X, Xbar))), e["pbar"], "expansion is exact at Xbar")
    # Taylor Jacobian minus the linear part of eq. 17.
    J_weak = sp.Matrix.vstack(sx * f * r1, sy * f * r2) / e["dbar"]
    p0 = sp.Matrix([c0, r0])
    assert_equal(e["J"] - J_weak, -(e["pbar"] - p0) * r3 / e["dbar"], "J - J_weak = -(pbar - p0) r3 / zbar_c")
    return True


@lru_cache(maxsize=None)  # a proof is deterministic: run it once per process
def check_eq17():
    """Prove eq. 16 -> eq. 17, that eq. 17 applied to X - Xbar is weak perspective (about the centroid depth), and applied to X only when Xbar = 0.

    Returns True; raises AssertionError naming the failed identity.
    """
    # eq. 16: eq. 10 with (tx, ty, tz) = (xbar_c, ybar_c, zbar_c) and z_c -> zbar_c is eq. 17 as printed.
    P16 = eq10_in_zc(zbar_c).subs({tx: xbar_c, ty: ybar_c}, simultaneous=True)
    P17_notes = sp.Matrix([
        [sx * f * r1[0], sx * f * r1[1], sx * f * r1[2], sx * f * xbar_c + c0 * zbar_c],
        [sy * f * r2[0], sy * f * r2[1], sy * f * r2[2], sy * f * ybar_c + r0 * zbar_c],
        [0, 0, 0, zbar_c],
    ])
    assert_equal(P16, P17_notes, "eq. 16 (eq. 10 with T = Xbar_c, z_c = zbar_c) = eq. 17")
    P17 = eq17_matrix()
    assert_equal(P17, P17_notes.subs(dict(zip((xbar_c, ybar_c, zbar_c), R * Xbar + T)), simultaneous=True),
                 "eq17_matrix is eq. 17 with (xbar_c, ybar_c, zbar_c) = R Xbar + T")
    zbar_expr = (r3 * Xbar)[0] + tz
    P_weak = weak_perspective_matrix().subs(zbar_c, zbar_expr)
    weak = _apply(P_weak, X)
    assert_equal(_apply(P17, X - Xbar), weak, "eq. 17 on X - Xbar = weak perspective with zbar_c = r3 Xbar + tz")
    # On X itself the image is shifted by (sx f r1 Xbar, sy f r2 Xbar) / zbar_c ...
    shift = _apply(P17, X) - weak
    expected = sp.Matrix([sx * f * (r1 * Xbar)[0], sy * f * (r2 * Xbar)[0]]) / zbar_expr
    assert_equal(shift, expected, "eq. 17 on X is weak perspective shifted by [sx f r1; sy f r2] Xbar / zbar_c")
    # ... which vanishes when the object frame sits at the centroid.
    assert_zero(shift.subs({xbar: 0, ybar: 0, zbar: 0}), "eq. 17 on X = weak perspective when Xbar = 0")
    return True


# --- derivation 5: non-perspective camera ------------------------------------------

_p = sp.symbols("p_11 p_12 p_13 p_14 p_21 p_22 p_23 p_24", real=True)
p34 = sp.Symbol("p_34", nonzero=True)


@lru_cache(maxsize=None)
def _non_perspective():
    P = sp.ImmutableMatrix([list(_p[:4]), list(_p[4:]), [0, 0, 0, p34]])
    M = sp.ImmutableMatrix(P[:2, :3] / p34)
    vvec = sp.ImmutableMatrix(P[:2, 3] / p34)
    return P, M, vvec


def non_perspective():
    """The non-perspective camera: a 3x4 matrix whose last row is (0, 0, 0, p34).

    The homogeneous scale is then lambda = p34 for every point, so dividing
    by it leaves an affine map (c, r) = M X + v with m_ij = p_ij / p34 and
    v = (p14, p24) / p34. Subtracting the image of a reference point removes
    v: relative image coordinates are M times relative object coordinates.
    Because the map is affine it sends the centroid of any set of points to
    the centroid of their images (full perspective does not). For weak
    perspective M = (f / zbar_c) diag(s_x, s_y) [r1; r2].

    Returns
    -------
    dict of str to sympy objects
        ``"P"``: Eq(P, general non-perspective matrix); ``"lambda"``;
        ``"affine"``: Eq((c, r), M X + v); ``"M"``, ``"v"``;
        ``"relative"``: Eq((c', r'), M (x', y', z')); ``"M_weak"``:
        Eq(M, (f/zbar_c) diag(s_x, s_y) [r1; r2]).
    """
    P, M, vvec = _non_perspective()
    Msym, vsym = sp.MatrixSymbol("M", 2, 3), sp.MatrixSymbol("v", 2, 1)
    rel = sp.ImmutableMatrix(sp.symbols("c' r'"))
    Xrel = sp.ImmutableMatrix(sp.symbols("x' y' z'"))
    _, M_weak = _weak_M()
    return {
        "P": eq(sp.MatrixSymbol("P", 3, 4), P),
        "lambda": eq(sp.Symbol("lambda"), p34),
        "affine": eq(sp.ImmutableMatrix([c, r]), sp.MatAdd(sp.MatMul(Msym, X), vsym)),
        "M": eq(Msym, M),
        "v": eq(vsym, vvec),
        "relative": eq(rel, sp.MatMul(Msym, Xrel)),
        "M_weak": eq(Msym, sp.MatMul(f / zbar_c, sp.ImmutableMatrix(sp.diag(sx, sy)),
                                     sp.ImmutableMatrix(sp.Matrix.vstack(r1, r2)), evaluate=False)),
    }


@lru_cache(maxsize=None)
def _weak_M():
    P = weak_perspective_matrix()
    return P, sp.ImmutableMatrix(P[:2, :3] / P[2, 3])


@lru_cache(maxsize=None)  # a proof is deterministic: run it once per process
def check_non_perspective():
    """Prove (c, r) = M X + v, the relative-coordinate form, preservation of the centroid, and M of weak perspective.

    Returns True; raises AssertionError naming the failed identity.
    """
    P, M, vvec = _non_perspective()
    ph = P * homogeneous(X)
    assert_equal(ph[2], p34, "lambda = p34 for every point")
    img = sp.Matrix([ph[0] / ph[2], ph[1] / ph[2]])
    assert_equal(img, M * X + vvec, "(c, r) = M X + v")
    Xr = sp.Matrix(sp.symbols("x_r y_r z_r", real=True))
    img_r = M * Xr + vvec
    assert_equal(img - img_r, M * (X - Xr), "relative coordinates: (c', r') = M (x', y', z')")
    # Centroid of three symbolic points maps to the centroid of their images.
    pts = [sp.Matrix(sp.symbols(f"x_{i} y_{i} z_{i}", real=True)) for i in range(3)]
    mean_img = sum((M * q + vvec for q in pts), sp.zeros(2, 1)) / 3
    img_mean = M * (sum(pts, sp.zeros(3, 1)) / 3) + vvec
    assert_equal(mean_img, img_mean, "the centroid is preserved by the affine map", sp.expand)
    # Full perspective does not preserve it: R = I, T = (0, 0, 5), points (+-1, 0, +-1), u = f x / z.
    u_of = lambda q: f * q[0] / (q[2] + 5)  # noqa: E731 - one-line projection
    a, b = (-1, 0, -1), (1, 0, 1)
    assert_true(sp.cancel((u_of(a) + u_of(b)) / 2 - u_of((0, 0, 0))) != 0,
                "perspective should not map the centroid to the centroid of the images")
    # Weak perspective: M = (f / zbar_c) diag(sx, sy) [r1; r2].
    _, M_weak = _weak_M()
    assert_equal(M_weak, f / zbar_c * sp.diag(sx, sy) * sp.Matrix.vstack(r1, r2), "M of weak perspective")
    return True


_s = sp.Symbol("s", positive=True)


def weak_M_jacobian(equal_scales=False):
    """Jacobian of the six entries of the weak-perspective M with respect to its physical parameters.

    Parameters
    ----------
    equal_scales : bool
        False: parameters (f, zbar_c, s_x, s_y, omega, phi, kappa).
        True: s_x = s_y = s, parameters (f, zbar_c, s, omega, phi, kappa).

    Returns
    -------
    (J, params) : (Matrix of shape (6, n), list of Symbol)
    """
    Re = euler_matrix()
    if equal_scales:
        params = [f, zbar_c, _s, omega, phi, kappa]
        M = f / zbar_c * _s * Re[:2, :]
    else:
        params = [f, zbar_c, sx, sy, omega, phi, kappa]
        M = f / zbar_c * sp.diag(sx, sy) * Re[:2, :]
    return sp.Matrix(M).reshape(6, 1).jacobian(params), params


def _generic_point(params):
    """Exact values (Pythagorean angles, small integers) at which the Jacobian rank is evaluated."""
    (cw, sw), (cp, sp_), (ck, sk) = PYTHAGOREAN_ANGLES
    point = {sp.cos(omega): cw, sp.sin(omega): sw, sp.cos(phi): cp, sp.sin(phi): sp_,
             sp.cos(kappa): ck, sp.sin(kappa): sk}
    values = {f: 2, zbar_c: 7, sx: 3, sy: 5, _s: 3}
    return point, {p: values[p] for p in params if p in values}


@lru_cache(maxsize=None)
def _ranks():
    out = {}
    for equal in (False, True):
        J, params = weak_M_jacobian(equal)
        trig, vals = _generic_point(params)
        out[equal] = (exact_rank(J.xreplace(trig).xreplace(vals)), len(params), J, params)
    return out


def parameter_count():
    """How many independent parameters the weak-perspective M has: the rank of its parameterisation.

    M = (f / zbar_c) diag(s_x, s_y) [r1; r2] depends on f, zbar_c, s_x, s_y
    and three rotation angles, but only through f s_x / zbar_c, f s_y / zbar_c
    and the angles: scaling f and zbar_c together, or f up and both s's down,
    leaves M unchanged. The Jacobian of the six entries of M therefore has
    rank at most 5, and it has rank 5 at a generic point: 5 independent
    parameters (two scales and three angles). With s_x = s_y there are 4:
    three rotation angles and one scale factor. A general 2x3 matrix M has 6,
    and the full non-perspective camera (M, v) has 8.

    Returns
    -------
    dict of str to sympy objects
        ``"J"``: the 6x7 Jacobian; ``"rank"``: Eq(rank, 5);
        ``"J_equal"``: the 6x6 Jacobian for s_x = s_y; ``"rank_equal"``: Eq(rank, 4).
    """
    ranks = _ranks()
    return {
        "J": eq(sp.Symbol("J"), sp.ImmutableMatrix(ranks[False][2])),
        "rank": eq(sp.Symbol(r"\operatorname{rank} J"), ranks[False][0]),
        "J_equal": eq(sp.Symbol("J_{s_x = s_y}"), sp.ImmutableMatrix(ranks[True][2])),
        "rank_equal": eq(sp.Symbol(r"\operatorname{rank} J_{s_x = s_y}"), ranks[True][0]),
    }


@lru_cache(maxsize=None)  # a proof is deterministic: run it once per process
def check_parameter_count():
    """Prove the weak-perspective M has exactly 5 independent parameters (4 if s_x = s_y), not 3.

    Upper bound: two directions in parameter space leave M unchanged
    (J n = 0 identically). Lower bound: the Jacobian has full rank 5 (4) at
    one exact point, hence on an open dense set.

    Returns True; raises AssertionError naming the failed identity.
    """
    for equal, expected in ((False, 5), (True, 4)):
        rank, n, J, params = _ranks()[equal]
        if equal:
            null = [[f, zbar_c, 0, 0, 0, 0], [f, 0, -_s, 0, 0, 0]]
        else:
            null = [[f, zbar_c, 0, 0, 0, 0, 0], [f, 0, -sx, -sy, 0, 0, 0]]
        for vec in null:
            assert_zero(J * sp.Matrix(vec), f"M is unchanged along {vec}", sp.expand)
        # The two null vectors are independent, so rank <= n - 2.
        assert_true(exact_rank(sp.Matrix(null).xreplace({f: 1, zbar_c: 1, sx: 1, sy: 1, _s: 1})) == 2,
                    "the two invariant directions are independent")
        assert_true(n - 2 == expected, f"upper bound n - 2 = {n - 2}, expected {expected}")
        assert_true(rank == expected, f"rank of the weak-perspective parameterisation is {rank}, expected {expected}")
    return True
