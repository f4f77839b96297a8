"""Derivation 2: homogeneous coordinates, eqs. 5-10, P = W M (the symbolic side of :mod:`camtheory.camera`).

The perspective division of eq. 3 and the pixel map of eq. 4 become matrix
products once a 1 is appended to the image and object coordinates; the
scale lambda of the homogeneous equations is the depth z_c. The matrices are
multiplied out symbolically and compared with the block forms the notes print.
"""

from functools import lru_cache

import sympy as sp

from ._core import (
    R, T, X, assert_equal, assert_true, c, c0, eq, f, hstack, homogeneous, lam, r, r0, r1, r2, r3, sx, sy,
    tx, ty, tz, u, v, vstack, xc, yc, zc,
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
