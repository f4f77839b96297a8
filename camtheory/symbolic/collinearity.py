"""Derivation 1: the collinearity equations from eqs. 1-4 (the symbolic side of :mod:`camtheory.frames`).

The chain object frame -> camera frame -> image plane -> pixels is composed
symbolically, with a generic 3x3 matrix standing for R (no entry of it is
assumed), and the result is compared with the two collinearity equations as
the notes print them.
"""

from functools import lru_cache

import sympy as sp

from ._core import R, T, X, assert_equal, c, c0, eq, f, lam, r, r0, sx, sy, tx, ty, tz, u, v, x, xc, y, yc, z, zc
from ._core import r11, r12, r13, r21, r22, r23, r31, r32, r33

__all__ = ["collinearity", "check_collinearity", "collinearity_expressions"]


@lru_cache(maxsize=None)
def collinearity_expressions():
    """The pixel coordinates (c, r) of the object point (x, y, z) as sympy expressions.

    Returns
    -------
    (c_expr, r_expr) : tuple of sympy expressions
        Functions of x, y, z, the entries r_ij of R, t_x, t_y, t_z, f, s_x,
        s_y, c_0, r_0 (the symbols of ``camtheory.symbolic._core``).
    """
    Xc = R * X + T  # eqs. 1-2
    u_expr = f * Xc[0] / Xc[2]  # eq. 3 (perspective projection)
    v_expr = f * Xc[1] / Xc[2]
    return sx * u_expr + c0, sy * v_expr + r0  # eq. 4


def collinearity():
    """Compose eqs. 1-4 into the collinearity equations.

    A point X of the object frame is moved to the camera frame by the pose
    (R, T), projected onto the image plane by dividing by its depth and
    multiplying by f, and finally scaled to pixels and shifted by the
    principal point. Eliminating the intermediate coordinates leaves the
    pixel coordinates (c, r) as ratios of two linear functions of (x, y, z)
    sharing the same denominator, the depth z_c.

    Returns
    -------
    dict of str to sympy objects, in the order of the derivation
        ``"eq1"``: Eq(X_c, R X + T);
        ``"eq3"``: Eq((u, v), (f x_c / z_c, f y_c / z_c)) and
        ``"lambda"``: Eq(lambda, z_c / f), the scale of eq. 3;
        ``"eq4"``: Eq((c, r), (s_x u + c_0, s_y v + r_0));
        ``"c"``, ``"r"``: the collinearity equations, Eq(c, ...), Eq(r, ...).
    """
    c_expr, r_expr = collinearity_expressions()
    Xc = sp.ImmutableMatrix([xc, yc, zc])
    return {
        "eq1": eq(Xc, sp.MatMul(R, X, evaluate=False) + T),
        "eq3": eq(sp.ImmutableMatrix([u, v]), sp.ImmutableMatrix([f * xc / zc, f * yc / zc])),
        "lambda": eq(lam, zc / f),
        "eq4": eq(sp.ImmutableMatrix([c, r]), sp.ImmutableMatrix([sx * u + c0, sy * v + r0])),
        "c": eq(c, c_expr),
        "r": eq(r, r_expr),
    }


def check_collinearity():
    """Prove that eqs. 1-4 compose to the notes' collinearity equations, and that eq. 3 holds with lambda = z_c / f.

    Returns True; raises AssertionError naming the failed identity.
    """
    c_expr, r_expr = collinearity_expressions()
    # The notes' printed equations, typed in entry by entry.
    den = r31 * x + r32 * y + r33 * z + tz
    c_notes = sx * f * (r11 * x + r12 * y + r13 * z + tx) / den + c0
    r_notes = sy * f * (r21 * x + r22 * y + r23 * z + ty) / den + r0
    assert_equal(c_expr, c_notes, "collinearity equation for c")
    assert_equal(r_expr, r_notes, "collinearity equation for r")
    # eq. 3: X_c = lambda (u, v, f) with lambda = z_c / f.
    Xc = R * X + T
    u_expr, v_expr = f * Xc[0] / Xc[2], f * Xc[1] / Xc[2]
    assert_equal(Xc, (Xc[2] / f) * sp.Matrix([u_expr, v_expr, f]), "eq. 3, X_c = (z_c/f) (u, v, f)")
    return True
