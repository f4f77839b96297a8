"""Proofs of the errata that are not already a derivation check of another submodule.

Each ``check_*`` function proves the correction of one erratum of the notes with
sympy (or exact numbers) and returns True, or raises AssertionError with the
identity that failed. :mod:`camtheory.symbolic.errata` ties each to its record.
"""

import sympy as sp

from .. import affine, approximations, homogeneous, invariants, pinhole, rotations
from .._core import R as R_generic
from .._core import Xbar, assert_equal, assert_true, assert_zero, exact_rank, f, homogeneous as hom, r3, sx, sy, tz
from .._core import c0, r0, xbar_c, xc, ybar_c, yc, zbar_c, zc

__all__ = [
    "check_focal_length",
    "check_weak_rule",
    "check_telephoto",
    "check_orthographic_f_over_zc",
    "check_paraperspective_direction",
    "check_two_lambdas",
    "check_det_wr",
    "check_eq13_zbar",
    "check_eq17_zero_row",
    "check_affine_is_not_taylor",
    "check_interior_parameters",
    "check_camera_position",
    "check_lines_through_centre",
    "check_signed_cross_ratio",
    "check_pan_tilt_swing",
    "check_orthonormal_needs_det",
    "check_quaternion_sign",
    "check_conic_type_changes",
    "check_ground_plane_needs_five_points",
    "check_eq10_depends_on_point",
]


def _exact_rotation():
    """The notes' R = R_x R_y R_z at the Pythagorean angles: a rotation with rational entries."""
    Rx, Ry, Rz = rotations.pythagorean_factors()
    return sp.Matrix(Rx * Ry * Rz)


def check_focal_length():
    """Prove z_i = f_L z_o / (z_o - f_L) exceeds the focal length for every finite object distance."""
    pinhole.check_thin_lens()
    zi, fl = pinhole.image_distance(), pinhole.f_lens
    # z_i equals the focal length only for an object at infinity: z_i - f_L = f_L^2/(z_o - f_L) > 0.
    assert_equal(zi - fl, fl**2 / (pinhole.zo - fl), "z_i - f_L = f_L^2 / (z_o - f_L)")
    assert_true(sp.solve(sp.Eq(zi, fl), pinhole.zo) == [], "z_i = f_L has no finite solution z_o")
    return True


def check_weak_rule():
    """Prove the weak-perspective error -(c - c0) eps and its pixel values for typical cameras."""
    approximations.check_approximation_error()
    # A concrete camera: f sx = 800 px, zbar_c = 1000, eps = 1/20, true offset 320 px (edge of a 640-px image).
    fs, zb, e = 800, 1000, sp.Rational(1, 20)
    z_pt = zb * (1 + e)
    x_pt = sp.Rational(320) * z_pt / fs  # so that f sx x_c / z_c = 320
    c_true = fs * x_pt / z_pt
    c_weak = fs * x_pt / zb
    assert_equal(c_true - c_weak, -16, "640-px camera, eps = 1/20: 16 px error at the image edge")
    assert_equal(approximations.weak_perspective_pixel_error(960, e), -48, "1920-px camera: 48 px at the edge")
    # Sub-pixel accuracy at a 320 px offset needs eps < 1/320.
    assert_equal(approximations.weak_perspective_pixel_error(320, sp.Rational(1, 320)), -1,
                 "eps = 1/320 gives 1 px at 320 px offset")
    return True


def check_telephoto():
    """Prove the receding-camera limit is scaled orthographic and that f alone does not change the distortion."""
    # Camera backed off by d while f grows as m (zbar + d): the image tends to m x_c, scaled orthographic.
    d, m = sp.symbols("d m", positive=True)
    u_d = m * (zbar_c + d) * xc / (zc + d)
    assert_equal(sp.limit(u_d, d, sp.oo), m * xc, "receding camera with f / depth fixed tends to u = m x_c")
    # At a fixed distance, perspective / weak perspective = zbar_c / z_c whatever f: a longer f alone changes nothing.
    ratio = (f * xc / zc) / (f * xc / zbar_c)
    assert_equal(ratio, zbar_c / zc, "perspective / weak perspective = zbar_c / z_c")
    assert_true(f not in sp.cancel(ratio).free_symbols, "the ratio does not depend on f")
    return True


def check_orthographic_f_over_zc():
    """Prove eq. 14 is P_weak / zbar_c at f = zbar_c, and that f / z_c = 1 would mean z_c = f."""
    approximations.check_orthographic()
    assert_true(sp.solve(sp.Eq(f / zc, 1), zc) == [f], "f / z_c = 1 means z_c = f")
    return True


def check_paraperspective_direction():
    """Prove the para-perspective projection direction is the centroid ray (null vector of its linear part)."""
    approximations.check_paraperspective()
    (up, vp), _ = approximations.paraperspective_image()
    J = sp.Matrix([up, vp]).jacobian([xc, yc, zc])
    null = J.nullspace()
    assert_true(len(null) == 1, f"para-perspective has one projection direction, got {len(null)}")
    n = null[0]
    assert_equal(sp.Matrix([n[0] / n[2], n[1] / n[2]]), sp.Matrix([xbar_c / zbar_c, ybar_c / zbar_c]),
                 "para-perspective projection direction is the centroid ray")
    return True


def check_two_lambdas():
    """Prove eq. 3 holds with lambda = z_c / f and eq. 5 with lambda = z_c."""
    homogeneous.check_homogeneous()
    lam3, lam5 = zc / f, zc
    Xc = sp.Matrix([xc, yc, zc])
    uvf = sp.Matrix([f * Xc[0] / zc, f * Xc[1] / zc, f])
    assert_equal(Xc, lam3 * uvf, "eq. 3 holds with lambda = z_c / f")
    assert_equal(sp.diag(f, f, 1) * Xc, lam5 * sp.Matrix([uvf[0], uvf[1], 1]), "eq. 5 holds with lambda = z_c")
    assert_true(sp.cancel(lam5 / lam3) == f, "the two scales differ by the factor f")
    return True


def check_det_wr():
    """Prove det(W R) = f^2 sx sy det(R), and that P_weak has a singular left block yet rank 3."""
    homogeneous.check_homogeneous()
    # The weak-perspective matrix has det(left block) = 0 but rank 3: a projection matrix nonetheless.
    Pw = approximations.weak_perspective_matrix()
    assert_equal(Pw[:, :3].det(), 0, "det of the left 3x3 block of P_weak is 0")
    Rn = _exact_rotation()
    values = dict(zip(list(R_generic), list(Rn)))
    values.update({f: 2, sx: 3, sy: 5, c0: 7, r0: 11, zbar_c: 13, sp.Symbol("t_x", real=True): 1,
                   sp.Symbol("t_y", real=True): 2})
    assert_true(exact_rank(Pw.xreplace(values)) == 3, "P_weak has rank 3")
    return True


def check_eq13_zbar():
    """Prove P_weak with the point depth is perspective, and mean depth = r3 Xbar + tz."""
    approximations.check_weak_perspective()
    # Mean depth of three points = depth of their centroid.
    pts = [sp.Matrix(sp.symbols(f"x_{i} y_{i} z_{i}", real=True)) for i in range(3)]
    depth = lambda q: (r3 * q)[0] + tz  # noqa: E731
    centroid = sum(pts, sp.zeros(3, 1)) / 3
    assert_equal(sum(depth(q) for q in pts) / 3, depth(centroid), "mean depth = r3 Xbar + tz")
    return True


def check_eq17_zero_row():
    """Prove eq. 17 on X - Xbar is weak perspective, on X only if Xbar = 0, and its third row is (0, 0, 0, zbar_c)."""
    affine.check_eq17()
    P17 = affine.eq17_matrix()
    assert_true(P17.shape == (3, 4), "P_affine is 3x4")
    assert_equal(P17[2, :3], sp.zeros(1, 3), "third row of P_affine starts with the 1x3 zero row")
    return True


def check_affine_is_not_taylor():
    """Prove the Taylor Jacobian differs from eq. 17 by -(pbar - p0) r3 / zbar_c, zero only on the axis."""
    affine.check_taylor()
    e = affine.taylor_expressions()
    p0 = sp.Matrix([c0, r0])
    # pbar - p0 = (sx f xbar_c, sy f ybar_c) / zbar_c: zero only for a centroid on the optical axis.
    Xbc = R_generic * Xbar + sp.Matrix(sp.symbols("t_x t_y t_z", real=True))
    expected = sp.Matrix([sx * f * Xbc[0], sy * f * Xbc[1]]) / Xbc[2]
    assert_equal(e["pbar"] - p0, expected, "pbar - p0 = (sx f xbar_c, sy f ybar_c) / zbar_c")
    return True


def check_interior_parameters():
    """Prove W depends on 4 independent combinations of (f, sx, sy, c0, r0)."""
    W = homogeneous.intrinsic_matrix()
    params = [f, sx, sy, c0, r0]
    J = sp.Matrix(W).reshape(9, 1).jacobian(params)
    assert_zero(J * sp.Matrix([f, -sx, -sy, 0, 0]), "W is unchanged when f grows and sx, sy shrink by the same factor",
                sp.expand)
    assert_true(exact_rank(J.xreplace({f: 2, sx: 3, sy: 5, c0: 7, r0: 11})) == 4, "W depends on 4 independent parameters")
    return True


def check_camera_position():
    """Prove the camera centre is -R^T T (P (C, 1) = 0), not T, in exact arithmetic."""
    Rn = _exact_rotation()
    Tn = sp.Matrix([1, -2, 10])
    C = -Rn.T * Tn
    assert_equal(Rn * C + Tn, sp.zeros(3, 1), "the camera centre -R^T T has camera coordinates 0")
    W = homogeneous.intrinsic_matrix()
    P = W * Rn.row_join(Tn)
    assert_equal(P * hom(C), sp.zeros(3, 1), "P (C, 1) = 0: C is the centre of projection")
    assert_true(C != Tn and C != -Tn, "the camera position is not T (nor -T)")
    return True


def check_lines_through_centre():
    """Prove a line through the centre of projection has a constant image."""
    t = sp.Symbol("t", real=True)
    dx, dy, dz = sp.symbols("d_x d_y d_z", real=True)
    u_t = f * (t * dx) / (t * dz)
    assert_equal(sp.diff(u_t, t), 0, "a line through the centre projects to one point")
    # A line missing the centre projects to a non-constant image.
    u_off = f * (1 + t * dx) / (5 + t * dz)
    assert_true(sp.cancel(sp.diff(u_off, t)) != 0, "a line missing the centre has a non-constant image")
    return True


def check_signed_cross_ratio():
    """Prove the unsigned cross ratio cannot tell (0, 1, 2, 3) from (0, 1, 2, 3/5), the signed one can."""
    invariants.check_projective_invariance()
    cr = invariants.cross_ratio
    t1, t2 = cr(0, 1, 2, 3), cr(0, 1, 2, sp.Rational(3, 5))
    assert_equal(t1, sp.Rational(4, 3), "tau(0, 1, 2, 3) = 4/3")
    assert_equal(t2, -sp.Rational(4, 3), "tau(0, 1, 2, 3/5) = -4/3")
    # Unsigned lengths give 4/3 for both, yet the signed values differ, so no projective map links them.
    unsigned = lambda a, b, c, d: (abs(c - a) / abs(c - b)) / (abs(d - a) / abs(d - b))  # noqa: E731
    assert_equal(unsigned(0, 1, 2, 3), unsigned(0, 1, 2, sp.Rational(3, 5)), "unsigned values coincide")
    # tau < 0 exactly when {A, B} separates {C, D}: here D = 3/5 lies between A = 0 and B = 1.
    assert_true(t2 < 0 < t1, "the sign records separation")
    return True


def check_pan_tilt_swing():
    """Prove what each angle of the composed R = R_x(omega) R_y(phi) R_z(kappa) turns about.

    A change of one angle changes R by dR = S R (a turn about an axis fixed in the camera frame, S skew) or by
    dR = R S (a turn about an axis fixed in the object frame). For the composed R, for all angles:
    omega turns about the camera's own x_c axis (dR/domega R^T = -[e_x]_x), so the optical axis (the third row
    r3 of R) stays in the camera's (y_c, z_c) plane: tilt; kappa turns about the object's fixed z axis
    (R^T dR/dkappa = -[e_z]_x), so it spins the image about the optical axis only where r3 = (0, 0, 1),
    i.e. omega = phi = 0 (at (0.4, 0.6, 1.0) rad, d r3/dkappa = (-0.227, 0.609, 0)); for the moving-axes
    product R_z R_y R_x it is exact: there d r3/dkappa = 0 everywhere.
    """
    w, p, k = rotations.omega, rotations.phi, rotations.kappa
    Rwpk = rotations.euler_matrix()
    ex, ez = sp.Matrix([1, 0, 0]), sp.Matrix([0, 0, 1])

    def cross(a):
        return sp.Matrix([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])

    assert_zero(Rwpk.diff(w) * Rwpk.T + cross(ex), "omega turns about the camera's x_c axis",
                lambda e: sp.simplify(sp.expand_trig(e)))
    assert_zero(Rwpk.T * Rwpk.diff(k) + cross(ez), "kappa turns about the object's z axis",
                lambda e: sp.simplify(sp.expand_trig(e)))
    # The optical axis r3 under omega: r3 . e_x-component of the turn is 0 (it moves in the y_c-z_c plane).
    dr3_k = Rwpk[2, :].diff(k)
    at0 = dr3_k.subs({w: 0, p: 0})
    assert_equal(at0, sp.zeros(1, 3), "at omega = phi = 0 kappa leaves the optical axis fixed: a swing")
    num = [float(x) for x in dr3_k.subs({w: sp.Rational(2, 5), p: sp.Rational(3, 5), k: 1}).evalf()]
    assert_true(abs(num[0] + 0.2272) < 1e-3 and abs(num[1] - 0.6090) < 1e-3 and abs(num[2]) < 1e-12,
                f"d r3/dkappa at (0.4, 0.6, 1.0) = {num}: kappa moves the optical axis")
    moving = rotations.frame_rotation_z() * rotations.frame_rotation_y() * rotations.frame_rotation_x()
    assert_equal(moving[2, :].diff(k), sp.zeros(1, 3), "in Rz Ry Rx, kappa never moves the optical axis")
    # Single factors (the notes' claim read literally, at the other two angles zero): x tilts, y pans.
    ax = rotations.frame_rotation_x()[2, :]
    ay = rotations.frame_rotation_y()[2, :]
    assert_equal(ax[0], 0, "about x the optical axis stays in the vertical (y, z) plane: tilt")
    assert_equal(ay[1], 0, "about y the optical axis stays in the horizontal (x, z) plane: pan")
    return True


def check_orthonormal_needs_det():
    """Prove an orthonormal matrix may be a reflection, while every quaternion matrix has det (q.q)^3 > 0."""
    D = sp.diag(1, 1, -1)
    assert_equal(D.T * D, sp.eye(3), "diag(1, 1, -1) is orthonormal")
    assert_true(D.det() == -1, "yet its determinant is -1: a reflection, not a rotation")
    q = sp.symbols("q_0:4", real=True)
    Rq = rotations.quaternion_matrix(q)
    norm2 = sum(qi**2 for qi in q)
    assert_zero(Rq.det() - norm2**3, "det of the quaternion matrix is (q.q)^3", sp.expand)
    return True


def check_quaternion_sign():
    """Prove q and -q give the same matrix, so the axis/angle formula has two quaternions per rotation."""
    q = sp.symbols("q_0:4", real=True)
    Rq = rotations.quaternion_matrix(q)
    Rm = rotations.quaternion_matrix(tuple(-qi for qi in q))
    assert_equal(Rq, Rm, "R(-q) = R(q)")
    # (theta, w) and (2 pi - theta, -w) give -q.
    th = sp.Symbol("theta", real=True)
    w = sp.symbols("w_x w_y w_z", real=True)
    qa = sp.Matrix([sp.cos(th / 2)] + [wi * sp.sin(th / 2) for wi in w])
    qb = sp.Matrix([sp.cos((2 * sp.pi - th) / 2)] + [-wi * sp.sin((2 * sp.pi - th) / 2) for wi in w])
    assert_zero(qa + qb, "(2 pi - theta, -w) gives -q", lambda e: sp.expand(sp.expand_trig(e)))
    return True


def check_conic_type_changes():
    """Prove a circle's image type is decided by the curve meeting the focal plane, not by the circle's plane.

    The circle of radius 1 centred at (0, 1, d) in the plane y = 1 (a plane that meets the focal plane z_c = 0
    for every d) is seen by u = x_c/z_c, v = y_c/z_c. In plane coordinates (p, q) = (x_c, z_c) it is
    p^2 + (q - d)^2 = 1, and the plane-to-image homography maps (p, q, 1) to (p, 1, q). The image conic's 2x2
    block has determinant d^2 - 1: an ellipse for d > 1 (the curve in front of the focal plane), a parabola
    at d = 1 (the curve touches it) and a hyperbola for 0 < d < 1 (the curve crosses it).
    """
    d = sp.Symbol("d", positive=True)
    C = sp.Matrix([[1, 0, 0], [0, 1, -d], [0, -d, d**2 - 1]])
    H = sp.Matrix([[1, 0, 0], [0, 0, 1], [0, 1, 0]])
    Hi = H.inv()
    C2 = Hi.T * C * Hi
    block = sp.factor(C2[:2, :2].det())
    assert_equal(block, d**2 - 1, "det of the image conic's 2x2 block")
    t = sp.Symbol("t", real=True)
    nearest = sp.minimum(d + sp.sin(t), t, sp.Interval(0, 2 * sp.pi))
    assert_equal(nearest, d - 1, "nearest depth of the circle's points")
    for value, kind, sign in ((2, "ellipse", 1), (1, "parabola", 0), (sp.Rational(1, 2), "hyperbola", -1)):
        assert_true(sp.sign(block.subs(d, value)) == sign, f"d = {value}: the image is a {kind}")
        assert_true(sp.sign(nearest.subs(d, value)) == sign, f"d = {value}: the curve's nearest depth has sign {sign}")
        assert_true(C2.subs(d, value).det() != 0, f"d = {value}: the image is a non-degenerate conic")
    return True


def check_ground_plane_needs_five_points():
    """Show numerically: four collinear points keep their cross ratio on or off the ground; five points tell a plane, if the camera translates."""
    import numpy as np

    from camtheory import Camera, invariants
    from camtheory.rotations import euler_to_matrix

    views = [Camera(800, 1, 1, 320, 240, euler_to_matrix(w, p, k), np.array(T))
             for w, p, k, T in [(0.3, 0.1, 0.05, (0.1, -0.2, 6.0)), (-0.2, 0.35, -0.1, (-0.4, 0.1, 7.0))]]

    def five_point_invariants(q):
        return np.array([invariants.pencil_cross_ratio(q[0], q[1], q[2], q[3], q[4]),
                         invariants.pencil_cross_ratio(q[1], q[0], q[2], q[3], q[4])])

    floor = np.array([[0, 0, 0], [1, 0.2, 0], [0.3, 1, 0], [1.2, 1.1, 0], [0.6, -0.7, 0.0]])
    raised = floor.copy()
    raised[4, 2] = 0.4
    on, off = ([five_point_invariants(c.project(X)) for c in views] for X in (floor, raised))
    assert_true(np.allclose(on[0], on[1], rtol=1e-9), "five floor points: both invariants equal in two views")
    assert_true(np.abs(off[0] - off[1]).max() > 0.05, "one point off the floor: the invariants change")
    # ... but only because the camera translated: turned about its own centre (X_c' = Q X_c), the camera maps
    # every point, on the floor or not, by the one homography W Q W^-1, so the invariants stay fixed for any five.
    Q = euler_to_matrix(0.15, -0.25, 0.1)
    turned = Camera(800, 1, 1, 320, 240, Q @ views[0].R, Q @ views[0].T)
    assert_true(np.allclose(turned.center, views[0].center), "the turned camera has the same centre")
    still = five_point_invariants(turned.project(raised))
    assert_true(np.allclose(still, off[0], rtol=1e-9), "pure rotation: the off-floor set keeps its invariants too")
    # Four collinear points off the floor keep their cross ratio too, so four points cannot test the plane.
    t = np.array([0.0, 1.0, 1.7, 3.2])[:, None]
    line = np.array([0.0, 0.0, 0.2]) + t * np.array([0.3, 0.2, 0.5])
    taus = [invariants.cross_ratio(*c.project(line)) for c in views]
    assert_true(abs(taus[0] - taus[1]) < 1e-9, "four collinear points in space: same cross ratio in both views")
    return True


def check_eq10_depends_on_point():
    """Prove eq. 10's matrix reproduces P (X, 1) at its own X but is not constant: it changes with X."""
    from .._core import X as X_point

    _, A2 = homogeneous.eq10_matrices()
    P = homogeneous.projection_matrix()
    assert_equal(A2 * hom(X_point), P * hom(X_point), "eq. 10 times (X, 1) equals P (X, 1)")
    assert_true(set(X_point).issubset(A2.free_symbols), "the entries of eq. 10 contain x, y and z")
    # Used as a fixed matrix (frozen at a point X0), it projects another point wrongly.
    X0 = sp.Matrix([0, 0, 0])
    A_frozen = A2.xreplace(dict(zip(X_point, X0)))
    diff = (A_frozen - P) * hom(X_point)
    assert_true(any(sp.expand(d) != 0 for d in diff), "eq. 10 frozen at one point misprojects the others")
    return True
