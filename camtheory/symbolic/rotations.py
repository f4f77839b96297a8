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

from ._core import assert_equal, assert_true, assert_zero, assert_zero_on_circle, eq, exact_rank, reduce_modulo

__all__ = [
    "omega", "phi", "kappa", "theta", "wx", "wy", "wz", "q0", "q1", "q2", "q3",
    "frame_rotation_x", "frame_rotation_y", "frame_rotation_z", "euler_matrix",
    "rodrigues_notes", "rodrigues_standard", "quaternion_matrix", "axis_angle_quaternion",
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
    check_quaternion()
    check_quaternion_equals_rodrigues()
    check_euler_factors_are_frame_rotations()
    check_euler_order()
    # 3 degrees of freedom: the Euler map has rank 3, except at gimbal lock (phi = pi/2) where it drops to 2.
    cp, sp_ = PYTHAGOREAN_ANGLES[1]
    assert_true(euler_jacobian_rank(cp, sp_) == 3, "Euler parameterisation has rank 3 at a generic point")
    assert_true(euler_jacobian_rank(0, 1) == 2, "Euler parameterisation has rank 2 at gimbal lock phi = pi/2")
    return True
