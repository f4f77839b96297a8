"""Derivation 7: rotation matrices, Euler angles, Rodrigues' formula, quaternions.

Two conventions meet in the notes. The Euler factors R_x, R_y, R_z turn the
*frame* (passive): they give the coordinates of a fixed point in a frame
turned by the angle. Rodrigues' formula and the quaternion matrix turn the
*point* (active). Each Euler factor is therefore Rodrigues' matrix about its
axis by the negative angle. Orthonormality identities that hold only on a
constraint surface (a unit axis, a unit quaternion, cos^2 + sin^2 = 1) are proved by
reduction modulo the constraint, not by simplify().
"""


import sympy as sp

from camtheory.rotations import half_angle_from_tangent  # the numeric code's own function, proved here

from ._core import assert_equal, assert_true, assert_zero, assert_zero_on_circle, eq, exact_rank, reduce_modulo

__all__ = [
    "omega", "phi", "kappa", "theta", "wx", "wy", "wz", "q0", "q1", "q2", "q3",
    "frame_rotation_x", "frame_rotation_y", "frame_rotation_z", "euler_matrix",
    "rodrigues_notes", "rodrigues_standard", "check_half_angle_tangent", "quaternion_matrix", "axis_angle_quaternion",
    "rotations", "check_rotations", "check_euler_orthonormal", "check_rodrigues", "check_quaternion",
    "check_quaternion_equals_rodrigues", "check_euler_factors_are_frame_rotations",
    "successive_frame_rotations", "check_euler_order", "euler_jacobian_rank", "PYTHAGOREAN_ANGLES",
    "pythagorean_factors",
]

omega, phi, kappa, theta = sp.symbols("omega phi kappa theta", real=True)
wx, wy, wz = sp.symbols("omega_x omega_y omega_z", real=True)
q0, q1, q2, q3 = sp.symbols("q_0 q_1 q_2 q_3", real=True)
_h = sp.Symbol("h", real=True)  # half angle theta / 2

#: (cos, sin) pairs with rational values (Pythagorean triples): evaluating a
#: trigonometric expression at them keeps the arithmetic exact.
PYTHAGOREAN_ANGLES = (
    (sp.Rational(4, 5), sp.Rational(3, 5)),
    (sp.Rational(12, 13), sp.Rational(5, 13)),
    (sp.Rational(15, 17), sp.Rational(8, 17)),
)


def _rx(cw, sw):
    """The notes' R_x from (cos, sin) of its angle, so exact values can be substituted."""
    return sp.ImmutableMatrix([[1, 0, 0], [0, cw, sw], [0, -sw, cw]])


def _ry(cp, sp_):
    """The notes' R_y from (cos, sin) of its angle, so exact values can be substituted."""
    return sp.ImmutableMatrix([[cp, 0, -sp_], [0, 1, 0], [sp_, 0, cp]])


def _rz(ck, sk):
    """The notes' R_z from (cos, sin) of its angle, so exact values can be substituted."""
    return sp.ImmutableMatrix([[ck, sk, 0], [-sk, ck, 0], [0, 0, 1]])


def pythagorean_factors():
    """The notes' R_x, R_y, R_z at :data:`PYTHAGOREAN_ANGLES`: exact rational matrices for omega, phi, kappa."""
    (cw, sw), (cp, sp_), (ck, sk) = PYTHAGOREAN_ANGLES
    return _rx(cw, sw), _ry(cp, sp_), _rz(ck, sk)


def frame_rotation_x(angle=omega):
    """The notes' R_x(omega): coordinates in a frame turned by omega about x (passive)."""
    return _rx(sp.cos(angle), sp.sin(angle))


def frame_rotation_y(angle=phi):
    """The notes' R_y(phi): coordinates in a frame turned by phi about y (passive)."""
    return _ry(sp.cos(angle), sp.sin(angle))


def frame_rotation_z(angle=kappa):
    """The notes' R_z(kappa): coordinates in a frame turned by kappa about z (passive)."""
    return _rz(sp.cos(angle), sp.sin(angle))


def euler_matrix(w=omega, p=phi, k=kappa):
    """The notes' R(omega, phi, kappa) = R_x(omega) R_y(phi) R_z(kappa)."""
    return sp.ImmutableMatrix(frame_rotation_x(w) * frame_rotation_y(p) * frame_rotation_z(k))


def _rodrigues_cs(axis, ct, st):
    """The notes' Rodrigues matrix, entry by entry, with cos theta = ct and sin theta = st."""
    ax, ay, az = axis
    k = 1 - ct
    return sp.ImmutableMatrix([
        [ct + ax**2 * k, ax * ay * k - az * st, ay * st + ax * az * k],
        [az * st + ax * ay * k, ct + ay**2 * k, -ax * st + ay * az * k],
        [-ay * st + ax * az * k, ax * st + ay * az * k, ct + az**2 * k],
    ])


def rodrigues_notes(axis=(wx, wy, wz), angle=theta):
    """Rodrigues' rotation matrix as printed in the notes (active: turns points by `angle` about the unit `axis`)."""
    return _rodrigues_cs(axis, sp.cos(angle), sp.sin(angle))


def rodrigues_standard(axis=(wx, wy, wz), angle=theta):
    """Rodrigues' formula in vector form: cos(theta) I + sin(theta) [w]_x + (1 - cos(theta)) w w^T."""
    w = sp.Matrix(axis)
    K = sp.Matrix([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    return sp.ImmutableMatrix(sp.cos(angle) * sp.eye(3) + sp.sin(angle) * K + (1 - sp.cos(angle)) * w * w.T)


def quaternion_matrix(q=(q0, q1, q2, q3)):
    """The notes' rotation matrix of the quaternion q = (q0, q1, q2, q3), scalar first."""
    a, b, c, d = q
    return sp.ImmutableMatrix([
        [a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)],
        [2 * (c * b + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)],
        [2 * (d * b - a * c), 2 * (d * c + a * b), a * a - b * b - c * c + d * d],
    ])


def axis_angle_quaternion(axis=(wx, wy, wz), angle=theta):
    """q = (cos(theta/2), w sin(theta/2)), the notes' link between axis/angle and quaternion."""
    h = angle / 2
    return sp.ImmutableMatrix([sp.cos(h)] + [a * sp.sin(h) for a in axis])


_UNIT_AXIS = [wx**2 + wy**2 + wz**2 - 1]
_UNIT_Q = [q0**2 + q1**2 + q2**2 + q3**2 - 1]


def rotations():
    """The three representations of a rotation and how they relate.

    The Euler matrix is the product of the notes' three factor matrices, each
    of which turns the frame about one axis. Rodrigues' formula gives the
    matrix turning points by theta about a unit axis, and the quaternion
    matrix does the same for q = (cos(theta/2), w sin(theta/2)). All three
    are orthonormal with determinant 1 (the last two only for a unit axis or
    a unit quaternion), so R^T = R^-1. Each Euler factor equals Rodrigues'
    matrix about its own axis by the negative angle.

    Returns
    -------
    dict of str to sympy objects
        ``"R_x"``, ``"R_y"``, ``"R_z"``, ``"R_euler"``: Eq(symbol, matrix);
        ``"rodrigues"``: Eq(R(w, theta), notes' matrix); ``"rodrigues_vector"``:
        Eq(R(w, theta), cos I + sin [w]_x + (1 - cos) w w^T);
        ``"quaternion"``: Eq(R(q), notes' matrix); ``"q_of_axis_angle"``;
        ``"RtR_quaternion"``: Eq(R_q^T R_q, ``|q|^4`` I) without assuming a unit q;
        ``"R_x_is_rodrigues"`` (and y, z): Eq(R_x(omega), R(e_x, -omega)), the
        statement proved by :func:`check_euler_factors_are_frame_rotations`.
    """
    Rs = {n: sp.MatrixSymbol(n, 3, 3) for n in ("R_x", "R_y", "R_z", "R", "R_q")}
    n2 = q0**2 + q1**2 + q2**2 + q3**2
    w = sp.Symbol(r"\boldsymbol{\omega}")
    rod = sp.Function("R")
    e = {a: sp.Symbol(rf"\mathbf{{e}}_{a}") for a in "xyz"}
    return {
        "R_x": eq(Rs["R_x"], frame_rotation_x()),
        "R_y": eq(Rs["R_y"], frame_rotation_y()),
        "R_z": eq(Rs["R_z"], frame_rotation_z()),
        "R_euler": eq(Rs["R"], euler_matrix()),
        "rodrigues": eq(rod(w, theta), rodrigues_notes()),
        "rodrigues_vector": eq(rod(w, theta), rodrigues_standard()),
        "quaternion": eq(sp.Function("R")(sp.Symbol("q")), quaternion_matrix()),
        "q_of_axis_angle": eq(sp.Symbol("q"), axis_angle_quaternion()),
        "RtR_quaternion": eq(Rs["R_q"].T * Rs["R_q"], n2**2 * sp.ImmutableMatrix(sp.eye(3))),
        "R_x_is_rodrigues": eq(sp.Function("R_x")(omega), rod(e["x"], -omega)),
        "R_y_is_rodrigues": eq(sp.Function("R_y")(phi), rod(e["y"], -phi)),
        "R_z_is_rodrigues": eq(sp.Function("R_z")(kappa), rod(e["z"], -kappa)),
    }


def check_euler_orthonormal():
    """Prove R^T R = R R^T = I and det R = 1 for the Euler product, so R^T = R^-1."""
    Re = sp.Matrix(euler_matrix())
    I3 = sp.eye(3)
    angles = [omega, phi, kappa]
    assert_zero_on_circle(Re.T * Re - I3, angles, "Euler R^T R = I")
    assert_zero_on_circle(Re * Re.T - I3, angles, "Euler R R^T = I (so R^T is the two-sided inverse)")
    assert_zero_on_circle(Re.det(method="berkowitz") - 1, angles, "Euler det R = 1")
    return True


def check_rodrigues():
    """Prove the notes' Rodrigues matrix is the vector formula, orthonormal with det 1 and fixing its axis when ``|w| = 1``.

    Also shows the unit axis is needed: for w = (1, 1, 0) the matrix is not orthonormal.
    """
    Rn = sp.Matrix(rodrigues_notes())
    assert_equal(Rn, rodrigues_standard(), "notes' Rodrigues matrix = cos I + sin [w]x + (1 - cos) w w^T", sp.expand)
    ct, st = sp.symbols("c_theta s_theta", real=True)
    Rp = sp.Matrix(_rodrigues_cs((wx, wy, wz), ct, st))
    cons = _UNIT_AXIS + [st**2 + ct**2 - 1]
    gens = [wx, wy, wz, st, ct]
    for i, e in enumerate(Rp.T * Rp - sp.eye(3)):
        assert_zero(reduce_modulo(e, cons, gens), f"Rodrigues R^T R = I under |w| = 1 (entry {i})", sp.expand)
    assert_zero(reduce_modulo(Rp.det(method="berkowitz") - 1, cons, gens), "Rodrigues det R = 1 under |w| = 1", sp.expand)
    w = sp.Matrix([wx, wy, wz])
    for i, e in enumerate(Rp * w - w):
        assert_zero(reduce_modulo(e, cons, gens), f"Rodrigues fixes its axis (entry {i})", sp.expand)
    bad = Rp.subs({wx: 1, wy: 1, wz: 0, ct: 0, st: 1})
    assert_true(bad.T * bad != sp.eye(3), "Rodrigues with a non-unit axis should not be orthonormal")
    return True


def check_half_angle_tangent():
    """Prove the half-angle formulas by which ``axis_angle_to_matrix`` gets its sines and cosines from one tangent.

    The formulas are the numeric package's own :func:`camtheory.rotations.half_angle_from_tangent`, called here
    on sympy symbols: what is proved is the code that runs.

    With ``t = tan(theta / 4)``: ``sin(theta / 2) = 2 t / (1 + t^2)``, ``cos(theta / 2) = (1 - t)(1 + t) / (1 + t^2)``,
    and from these two ``2 sin^2(theta / 2) = 1 - cos(theta)`` and ``2 sin(theta / 2) cos(theta / 2) = sin(theta)``,
    the ``k`` and ``s`` of Rodrigues' formula. Proved with ``a = theta / 4``, ``sin a`` and ``cos a`` as symbols and
    ``cos^2 a + sin^2 a = 1``, wherever ``cos a != 0`` (where the tangent exists).
    """
    a = sp.Symbol("a", real=True)  # theta / 4
    sa, ca = sp.symbols("s_a c_a", real=True)

    def in_sa_ca(e):  # sines and cosines of multiples of a, written with sin a and cos a
        return sp.expand_trig(e).subs({sp.sin(a): sa, sp.cos(a): ca})

    s2, c2 = half_angle_from_tangent(sa / ca, check=False)
    identities = {
        "sin(theta / 2) = 2 t / (1 + t^2)": s2 - in_sa_ca(sp.sin(2 * a)),
        "cos(theta / 2) = (1 - t)(1 + t) / (1 + t^2)": c2 - in_sa_ca(sp.cos(2 * a)),
        "2 sin^2(theta / 2) = 1 - cos(theta)": 2 * s2 * s2 - (1 - in_sa_ca(sp.cos(4 * a))),
        "2 sin(theta / 2) cos(theta / 2) = sin(theta)": 2 * s2 * c2 - in_sa_ca(sp.sin(4 * a)),
    }
    for what, residual in identities.items():
        numerator = sp.numer(sp.together(residual))
        remainder = reduce_modulo(sp.expand(numerator), [ca**2 + sa**2 - 1], [ca, sa])
        assert_zero(remainder, f"with t = tan(theta / 4), {what}")
    return True


def check_quaternion():
    """Prove R(q)^T R(q) = ``|q|^4`` I and det R(q) = ``|q|^6`` identically, hence a rotation exactly when ``|q| = 1``."""
    Rq = sp.Matrix(quaternion_matrix())
    n2 = q0**2 + q1**2 + q2**2 + q3**2
    assert_equal(Rq.T * Rq, n2**2 * sp.eye(3), "quaternion R^T R = |q|^4 I", sp.expand)
    assert_equal(Rq.det(method="berkowitz"), n2**3, "quaternion det R = |q|^6", sp.expand)
    for i, e in enumerate(Rq.T * Rq - sp.eye(3)):
        assert_zero(reduce_modulo(e, _UNIT_Q, [q0, q1, q2, q3]), f"quaternion R^T R = I under |q| = 1 (entry {i})", sp.expand)
    return True


def check_quaternion_equals_rodrigues():
    """Prove R(q) = Rodrigues(w, theta) for q = (cos(theta/2), w sin(theta/2)) and ``|w| = 1``."""
    ch, sh = sp.symbols("c_h s_h", real=True)
    # theta = 2h: cos(theta) = ch^2 - sh^2, sin(theta) = 2 sh ch (double-angle formulas).
    Rr = _rodrigues_cs((wx, wy, wz), ch**2 - sh**2, 2 * sh * ch)
    Rq = quaternion_matrix((ch, wx * sh, wy * sh, wz * sh))
    cons = _UNIT_AXIS + [sh**2 + ch**2 - 1]
    gens = [wx, wy, wz, sh, ch]
    for i, e in enumerate(sp.Matrix(Rq - Rr)):
        assert_zero(reduce_modulo(e, cons, gens), f"quaternion matrix = Rodrigues (entry {i})", sp.expand)
    # The symbolic half-angle form agrees with the double-angle substitution used above.
    q = axis_angle_quaternion(angle=2 * _h)
    assert_equal(sp.Matrix(q), sp.Matrix([sp.cos(_h), wx * sp.sin(_h), wy * sp.sin(_h), wz * sp.sin(_h)]),
                 "q(axis, 2h) = (cos h, w sin h)")
    return True


def check_euler_factors_are_frame_rotations():
    """Prove R_x(w) = Rodrigues(e_x, -w) (same for y, z) and that Rodrigues turns points counterclockwise (active)."""
    for name, Rf, axis, a in (
        ("x", frame_rotation_x(), (1, 0, 0), omega),
        ("y", frame_rotation_y(), (0, 1, 0), phi),
        ("z", frame_rotation_z(), (0, 0, 1), kappa),
    ):
        assert_equal(Rf, rodrigues_notes(axis, -a), f"R_{name}(angle) = Rodrigues(e_{name}, -angle)")
        diff = sp.Matrix(Rf - rodrigues_notes(axis, a))
        assert_true(any(sp.expand(e) != 0 for e in diff), f"R_{name}(angle) must differ from Rodrigues(e_{name}, +angle)")
    # Active: about z by theta, e_x goes to (cos theta, sin theta, 0).
    ex = rodrigues_notes((0, 0, 1), theta) * sp.Matrix([1, 0, 0])
    assert_equal(ex, sp.Matrix([sp.cos(theta), sp.sin(theta), 0]), "Rodrigues about z turns e_x counterclockwise")
    return True


def successive_frame_rotations(cs_list, axes_moving=True):
    """Exact camera-frame basis after three frame rotations about x, y, z, each given by (cos, sin).

    Parameters
    ----------
    cs_list : sequence of three (cos, sin) pairs
        Angles omega, phi, kappa as exact (cos, sin) values.
    axes_moving : bool
        True: about x, then the once-rotated y, then the twice-rotated z
        (the notes' description). False: about the fixed x, y, z axes.

    Returns
    -------
    ImmutableMatrix, shape (3, 3)
        The matrix R with X_c = R X: the rotated basis vectors as rows.
    """
    B = sp.eye(3)  # columns: the frame's axes in object coordinates
    for i, (ca, sa) in enumerate(cs_list):
        axis = list(B[:, i]) if axes_moving else [int(i == j) for j in range(3)]
        B = _rodrigues_cs(axis, ca, sa) * B  # turn the frame (active on its axes)
    return sp.ImmutableMatrix(B.T)


def check_euler_order():
    """Prove which sequence of frame rotations R_x R_y R_z describes.

    Turning the camera frame about x, then its once-rotated y, then its
    twice-rotated z gives R_z(kappa) R_y(phi) R_x(omega), whereas the notes'
    R_x(omega) R_y(phi) R_z(kappa) is the sequence about the fixed axes x, y, z.
    Exact rational arithmetic (Pythagorean angles).
    """
    Rx, Ry, Rz = pythagorean_factors()
    notes = Rx * Ry * Rz
    reverse = Rz * Ry * Rx
    moving = successive_frame_rotations(PYTHAGOREAN_ANGLES, axes_moving=True)
    fixed = successive_frame_rotations(PYTHAGOREAN_ANGLES, axes_moving=False)
    assert_equal(moving, reverse, "frame turned about x, y', z'' gives R_z R_y R_x")
    assert_equal(fixed, notes, "frame turned about the fixed x, y, z gives R_x R_y R_z")
    assert_true(notes != reverse, "the two orders must differ for these angles")
    return True


def euler_jacobian_rank(cos_phi, sin_phi):
    """Exact rank of d(entries of R)/d(omega, phi, kappa) at Pythagorean omega, kappa and the given phi."""
    J = sp.Matrix(euler_matrix()).reshape(9, 1).jacobian([omega, phi, kappa])
    (cw, sw), _, (ck, sk) = PYTHAGOREAN_ANGLES
    point = {sp.cos(omega): cw, sp.sin(omega): sw, sp.cos(phi): cos_phi, sp.sin(phi): sin_phi,
             sp.cos(kappa): ck, sp.sin(kappa): sk}
    return exact_rank(J.xreplace(point))


def check_rotations():
    """Run every rotation check: orthonormality, Rodrigues, quaternion, their equality, the conventions, DOF.

    Returns True; raises AssertionError naming the failed identity.
    """
    check_euler_orthonormal()
    check_rodrigues()
    check_half_angle_tangent()
    check_quaternion()
    check_quaternion_equals_rodrigues()
    check_euler_factors_are_frame_rotations()
    check_euler_order()
    # 3 degrees of freedom: the Euler map has rank 3, except at gimbal lock (phi = pi/2) where it drops to 2.
    cp, sp_ = PYTHAGOREAN_ANGLES[1]
    assert_true(euler_jacobian_rank(cp, sp_) == 3, "Euler parameterisation has rank 3 at a generic point")
    assert_true(euler_jacobian_rank(0, 1) == 2, "Euler parameterisation has rank 2 at gimbal lock phi = pi/2")
    return True


# --- Rodrigues derived from the view along the axis; quaternions as q v q* ------------

__all__ += [
    "v_x", "v_y", "v_z", "rodrigues_derivation", "check_rodrigues_derivation",
    "hamilton_product", "conjugate", "pure_quaternion", "quaternion_sandwich", "quaternion_rotation",
    "check_quaternion_rotation",
]

v_x, v_y, v_z = sp.symbols("v_x v_y v_z", real=True)
_V = sp.Matrix([v_x, v_y, v_z])
_W = sp.Matrix([wx, wy, wz])


def _cross_matrix(w):
    """[w]_x, the matrix with [w]_x v = w x v."""
    return sp.Matrix([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def rodrigues_derivation():
    """Derive Rodrigues' formula from the view along the axis, one step at a time.

    Split v into its part along the unit axis w, v_par = (w . v) w, which the
    rotation leaves alone, and its part across the axis, v_perp = v - v_par.
    Seen along the axis, v_perp and w x v are two perpendicular arrows of the
    same length (w x v is v_perp turned by a quarter turn), so turning v_perp
    by theta gives cos(theta) v_perp + sin(theta) w x v, like the hand of a
    clock written in the two axes of its dial. Adding back v_par and writing
    each part as a matrix times v (v_par = w w^T v, v_perp = (I - w w^T) v,
    w x v = [w]_x v) gives R = cos(theta) I + sin(theta) [w]_x
    + (1 - cos(theta)) w w^T, Rodrigues' formula.

    Returns
    -------
    dict of str to sympy objects
        ``"v_par"``, ``"v_perp"``, ``"w_cross_v"``: Eq(name, components);
        ``"perp_to_axis"``: Eq(w . v_perp, 0); ``"quarter_turn"``: Eq((w x v) . v_perp, 0);
        ``"same_length"``: ``Eq(|w x v|^2, |v_perp|^2)``; ``"turned"``: Eq(R v, v_par + cos v_perp + sin w x v);
        ``"matrix"``: Eq(R, cos I + sin [w]_x + (1 - cos) w w^T).
    """
    w, v = _W, _V
    v_par = (w.T * v)[0] * w
    v_perp = v - v_par
    wxv = w.cross(v)
    name = {k: sp.Symbol(s) for k, s in (("par", r"v_{\parallel}"), ("perp", r"v_{\perp}"),
                                         ("wxv", r"\boldsymbol{\omega} \times v"), ("w", r"\boldsymbol{\omega}"),
                                         ("Rv", r"R v"), ("R", "R"))}
    return {
        "v_par": eq(name["par"], sp.MatMul(sp.UnevaluatedExpr((w.T * v)[0]), sp.ImmutableMatrix(w), evaluate=False)),
        "v_perp": eq(name["perp"], sp.ImmutableMatrix(v_perp)),
        "w_cross_v": eq(name["wxv"], sp.ImmutableMatrix(wxv)),
        "perp_to_axis": eq(sp.Symbol(r"\boldsymbol{\omega} \cdot v_{\perp}"), 0),
        "quarter_turn": eq(sp.Symbol(r"(\boldsymbol{\omega} \times v) \cdot v_{\perp}"), 0),
        "same_length": eq(sp.Symbol(r"|\boldsymbol{\omega} \times v|^2"), sp.Symbol(r"|v_{\perp}|^2")),
        # Sums and products built unevaluated, so that they print in the order of the text (sympy.latex(order="none")).
        "turned": eq(name["Rv"], sp.Add(name["par"], sp.Mul(sp.cos(theta), name["perp"], evaluate=False),
                                        sp.Mul(sp.sin(theta), sp.Symbol(r"(\boldsymbol{\omega} \times v)"), evaluate=False),
                                        evaluate=False)),
        "matrix": eq(name["R"], sp.Add(sp.Mul(sp.cos(theta), sp.Symbol("I"), evaluate=False),
                                       sp.Mul(sp.sin(theta), sp.Symbol(r"[\boldsymbol{\omega}]_\times"), evaluate=False),
                                       sp.Mul(1 - sp.cos(theta), sp.Symbol(r"\boldsymbol{\omega} \boldsymbol{\omega}^T"),
                                              evaluate=False), evaluate=False)),
    }


def check_rodrigues_derivation():
    """Prove each step of :func:`rodrigues_derivation` for a symbolic v and a unit axis w.

    Steps: v_par + v_perp = v; v_perp is perpendicular to w; w x v = w x v_perp;
    w x v is perpendicular to v_perp and as long; turning v_perp by theta in
    their plane keeps its length; and v_par + cos v_perp + sin w x v is
    Rodrigues' matrix times v (identically, without ``|w| = 1``), which is the
    notes' matrix. Returns True; raises AssertionError naming the failed step.
    """
    w, v = _W, _V
    ct, st = sp.symbols("c_theta s_theta", real=True)
    cons, gens = _UNIT_AXIS + [st**2 + ct**2 - 1], [wx, wy, wz, st, ct]

    def on_unit_axis(e, what):
        return assert_zero(reduce_modulo(sp.expand(e), cons, gens), what, sp.expand)

    v_par = (w.T * v)[0] * w
    v_perp = v - v_par
    wxv = w.cross(v)
    assert_equal(v_par + v_perp, v, "v = v_par + v_perp")
    on_unit_axis((w.T * v_perp)[0], "v_perp is perpendicular to the axis (|w| = 1)")
    on_unit_axis((w.T * v_par)[0] ** 2 - (v_par.T * v_par)[0], "v_par lies along the axis: (w . v_par)^2 = |v_par|^2")
    assert_equal(w.cross(v_perp), wxv, "w x v_perp = w x v (w x v_par = 0)", sp.expand)
    assert_zero(sp.expand((wxv.T * v_perp)[0]), "w x v is perpendicular to v_perp")
    on_unit_axis((wxv.T * wxv)[0] - (v_perp.T * v_perp)[0], "|w x v| = |v_perp| (|w| = 1)")
    turned_perp = ct * v_perp + st * wxv
    on_unit_axis((turned_perp.T * turned_perp)[0] - (v_perp.T * v_perp)[0], "the turned v_perp keeps its length")
    on_unit_axis((turned_perp.T * v_perp)[0] - ct * (v_perp.T * v_perp)[0], "v_perp turns by theta: cos = c_theta")
    turned = v_par + ct * v_perp + st * wxv
    R_vector = ct * sp.eye(3) + st * _cross_matrix(w) + (1 - ct) * w * w.T
    assert_equal(turned, R_vector * v, "v_par + cos v_perp + sin w x v = (cos I + sin [w]x + (1 - cos) w w^T) v",
                 sp.expand)
    assert_equal(R_vector, _rodrigues_cs((wx, wy, wz), ct, st), "the vector form is the notes' matrix", sp.expand)
    return True


def hamilton_product(p, q):
    """Hamilton product of two quaternions (scalar first): ``(p0 q0 - p.q, p0 q + q0 p + p x q)``.

    It is the product of ``p0 + p1 i + p2 j + p3 k`` and ``q0 + q1 i + q2 j + q3 k`` with
    ``i^2 = j^2 = k^2 = ijk = -1``; it is not commutative (the cross product changes sign).
    """
    p, q = sp.Matrix(p), sp.Matrix(q)
    pv, qv = p[1:, :], q[1:, :]
    scalar = p[0] * q[0] - (pv.T * qv)[0]
    vector = p[0] * qv + q[0] * pv + pv.cross(qv)
    return sp.ImmutableMatrix([scalar] + list(vector))


def conjugate(q):
    """The conjugate ``q* = (q0, -q1, -q2, -q3)``; ``q q* = |q|^2``."""
    q = sp.Matrix(q)
    return sp.ImmutableMatrix([q[0], -q[1], -q[2], -q[3]])


def pure_quaternion(v):
    """The vector v as the pure quaternion ``(0, v)``."""
    return sp.ImmutableMatrix([0] + list(v))


def quaternion_sandwich(q=(q0, q1, q2, q3), v=(v_x, v_y, v_z)):
    """``q (0, v) q*``, expanded (a 4-vector whose first entry vanishes identically)."""
    return sp.ImmutableMatrix(sp.expand(hamilton_product(hamilton_product(q, pure_quaternion(v)), conjugate(q))))


def quaternion_rotation():
    """Rotate a vector with a quaternion: the sandwich q (0, v) q*, and why the half angle.

    A vector v is the pure quaternion (0, v). For any quaternion q the
    sandwich q (0, v) q* is again pure, and its vector part is the notes'
    quadratic matrix R(q) times v, identically (for a non-unit q it is
    ``|q|^2`` times a rotation). With q = (cos(theta/2), w sin(theta/2)) it is
    Rodrigues' rotation by theta: q appears twice, once on each side, and
    each copy contributes half the angle. Replacing q by -q changes the sign
    of both copies, so q and -q are the same rotation.

    Returns
    -------
    dict of str to sympy objects
        ``"hamilton"``: Eq(p q, product); ``"conjugate"``: Eq(q*, ...);
        ``"norm"``: ``Eq(q q*, |q|^2)``; ``"sandwich"``: Eq(q (0, v) q*, expanded);
        ``"sandwich_scalar"``, ``"sandwich_first"``: its first two entries (0, and the
        first row of R(q) times v, collected by v_x, v_y, v_z);
        ``"sandwich_is_R"``: Eq(q (0, v) q*, (0, R(q) v)); ``"minus_q"``:
        Eq((-q) v (-q)*, q v q*); ``"half_angle"``: Eq(q v q*, R(w, theta) v).
    """
    p = sp.symbols("p_0 p_1 p_2 p_3", real=True)
    q = (q0, q1, q2, q3)
    qs = sp.Symbol("q^{*}")
    n2 = q0**2 + q1**2 + q2**2 + q3**2
    Rv = sp.MatMul(sp.Symbol("R(q)"), sp.Symbol("v"), evaluate=False)
    return {
        "hamilton": eq(sp.Symbol("p q"), hamilton_product(p, q)),
        "conjugate": eq(qs, conjugate(q)),
        "norm": eq(sp.Symbol("q q^{*}"), sp.ImmutableMatrix([n2, 0, 0, 0])),
        "sandwich": eq(sp.Symbol(r"q (0, v) q^{*}"), quaternion_sandwich()),
        "sandwich_scalar": eq(sp.Symbol(r"{[q (0, v) q^{*}]_0}"), quaternion_sandwich()[0]),
        "sandwich_first": eq(sp.Symbol(r"{[q (0, v) q^{*}]_1}"), sp.collect(quaternion_sandwich()[1], [v_x, v_y, v_z])),
        "sandwich_is_R": eq(sp.Symbol(r"q (0, v) q^{*}"), sp.ImmutableMatrix([0, Rv])),
        "minus_q": eq(sp.Symbol(r"(-q) (0, v) (-q)^{*}"), sp.Symbol(r"q (0, v) q^{*}")),
        "half_angle": eq(sp.Symbol(r"q(\boldsymbol{\omega}, \theta)\,(0, v)\,q(\boldsymbol{\omega}, \theta)^{*}"),
                         sp.Symbol(r"(0,\ R(\boldsymbol{\omega}, \theta)\, v)")),
    }


def check_quaternion_rotation():
    """Prove q (0, v) q* = (0, R(q) v) identically, ``q q* = |q|^2``, -q gives the same, R(pq) = R(p) R(q), and q v q* = Rodrigues.

    The last identity is proved for q = (cos h, w sin h) and theta = 2h with
    the double-angle formulas, modulo ``|w| = 1`` and ``cos^2 h + sin^2 h = 1``:
    the vector part of q (0, v) q* is Rodrigues' R(w, theta) v. Returns True;
    raises AssertionError naming the failed identity.
    """
    q = (q0, q1, q2, q3)
    n2 = q0**2 + q1**2 + q2**2 + q3**2
    assert_equal(hamilton_product(q, conjugate(q)), sp.Matrix([n2, 0, 0, 0]), "q q* = |q|^2", sp.expand)
    S = quaternion_sandwich()
    assert_zero(S[0], "q (0, v) q* is a pure quaternion", sp.expand)
    assert_equal(S[1:, :], sp.Matrix(quaternion_matrix()) * _V, "vector part of q (0, v) q* = R(q) v", sp.expand)
    minus = quaternion_sandwich(tuple(-a for a in q))
    assert_equal(minus, S, "-q turns v as q does", sp.expand)
    p = sp.symbols("p_0 p_1 p_2 p_3", real=True)
    assert_equal(quaternion_matrix(tuple(hamilton_product(p, q))), quaternion_matrix(p) * quaternion_matrix(q),
                 "R(p q) = R(p) R(q): the Hamilton product composes rotations", sp.expand)
    pq = hamilton_product(p, q)
    assert_true(any(sp.expand(a - b) != 0 for a, b in zip(pq, hamilton_product(q, p))),
                "the Hamilton product must not be commutative")
    # q v q* with the half angle is Rodrigues' formula by the full angle.
    ch, sh = sp.symbols("c_h s_h", real=True)
    Sh = quaternion_sandwich((ch, wx * sh, wy * sh, wz * sh))
    Rv = _rodrigues_cs((wx, wy, wz), ch**2 - sh**2, 2 * sh * ch) * _V
    cons, gens = _UNIT_AXIS + [sh**2 + ch**2 - 1], [wx, wy, wz, sh, ch]
    for i in range(3):
        assert_zero(reduce_modulo(Sh[i + 1] - Rv[i], cons, gens), f"q v q* = Rodrigues(w, 2h) v (entry {i})", sp.expand)
    # With the full angle in q instead, the sandwich turns by 2 theta, not theta.
    Sfull = quaternion_sandwich((ch**2 - sh**2, wx * 2 * sh * ch, wy * 2 * sh * ch, wz * 2 * sh * ch))
    wrong = [reduce_modulo(Sfull[i + 1] - Rv[i], cons, gens) for i in range(3)]
    assert_true(any(e != 0 for e in wrong), "q built with the full angle must not give Rodrigues by that angle")
    return True
