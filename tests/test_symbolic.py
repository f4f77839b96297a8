"""Tests of camtheory.symbolic: the checks pass, can fail, and agree with the numeric core.

The numeric comparisons lambdify the derived sympy expressions and evaluate
them on random inputs next to the numeric camtheory functions, so that the
symbols and the numbers cannot drift apart. Random rotations come from scipy
(an independent oracle), not from the code under test.
"""

import re
import subprocess
import sys
import textwrap

import numpy as np
import pytest
import sympy as sp
from scipy.spatial.transform import Rotation

import camtheory.symbolic as S
from camtheory import affine as num_affine
from camtheory import approximations as num_approx
from camtheory import camera as num_camera
from camtheory import frames as num_frames
from camtheory import invariants as num_inv
from camtheory import pinhole as num_pinhole
from camtheory import rotations as num_rot
from camtheory.symbolic import _core as C
from camtheory.symbolic import affine, approximations, collinearity, errata, homogeneous, invariants, pinhole, rotations

def random_pose(rng):
    """A random rotation (scipy) and a translation that puts the origin well in front of the camera."""
    R = Rotation.random(random_state=int(rng.integers(2**31))).as_matrix()
    T = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(8, 12)])
    return R, T


def random_intrinsics(rng):
    return dict(f=rng.uniform(0.5, 2.0), sx=rng.uniform(300, 900), sy=rng.uniform(300, 900),
                c0=rng.uniform(200, 400), r0=rng.uniform(150, 300))


def values_for(R, T, f, sx, sy, c0, r0):
    """Substitution values for the shared symbols of camtheory.symbolic._core."""
    vals = dict(zip(list(C.R), R.ravel()))
    vals.update(dict(zip(list(C.T), T)))
    vals.update({C.f: f, C.sx: sx, C.sy: sy, C.c0: c0, C.r0: r0})
    return vals


def evaluate(expr, values):
    """Evaluate a sympy scalar or matrix with lambdify; array values broadcast (vectorised over points)."""
    expr = sp.sympify(expr)
    syms = sorted(expr.free_symbols, key=str)
    missing = [s for s in syms if s not in values]
    assert not missing, f"no value for {missing}"
    fn = sp.lambdify(syms, expr, modules="numpy")
    out = fn(*[values[s] for s in syms])
    if isinstance(expr, sp.MatrixBase):
        # Constant entries come back as scalars: broadcast them against the rest.
        rows = [[np.asarray(e, dtype=float) for e in row] for row in out]
        shape = np.broadcast_shapes(*[e.shape for row in rows for e in row])
        return np.array([[np.broadcast_to(e, shape) for e in row] for row in rows])
    return np.asarray(out, dtype=float)


def points(rng, n=25, scale=1.0):
    return rng.uniform(-scale, scale, size=(n, 3))


def point_values(X):
    return {C.x: X[:, 0], C.y: X[:, 1], C.z: X[:, 2]}


# --------------------------------------------------------------------- isolation


def test_sympy_only_with_symbolic_and_all_checks_under_15_cpu_seconds():
    # One fresh process for both: numeric camtheory must not load sympy, and
    # the whole check suite, import included, must run in under 15 s of CPU
    # time (CPU, so that other jobs on the machine do not count).
    code = textwrap.dedent(
        """
        import sys, time
        import camtheory, camtheory.frames, camtheory.camera, camtheory.approximations
        import camtheory.affine, camtheory.rotations, camtheory.invariants, camtheory.pinhole
        assert "sympy" not in sys.modules, "numeric camtheory imported sympy"
        t0 = time.process_time()
        import camtheory.symbolic as S
        assert "sympy" in sys.modules, "camtheory.symbolic did not import sympy"
        S.check_all()
        print(time.process_time() - t0)
        """
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    seconds = float(res.stdout.strip().splitlines()[-1])
    assert seconds < 15.0, f"all checks took {seconds:.1f} s of CPU"


# --------------------------------------------------------------------- registry and checks


@pytest.mark.parametrize("name", list(S.checks()))
def test_check_returns_true(name):
    assert S.checks()[name]() is True


@pytest.mark.parametrize("name", list(S.derivations()))
def test_derivation_returns_renderable_sympy_objects(name):
    fn = S.derivations()[name]
    assert fn.__doc__ and len(fn.__doc__.split()) > 20, "each derivation explains itself in its docstring"
    out = fn()
    assert isinstance(out, dict) and out
    for key, obj in out.items():
        assert isinstance(obj, (sp.Basic, sp.MatrixBase)), f"{name}[{key!r}] is {type(obj)}"
        assert sp.latex(obj), f"{name}[{key!r}] has no LaTeX"


def test_derivation_results_are_fresh_dicts():
    a = S.derivations()["collinearity"]()
    a["c"] = None
    assert S.derivations()["collinearity"]()["c"] is not None


def test_registry_names_match_checks():
    assert set(S.derivations()) <= set(S.checks())


# --------------------------------------------------------------------- the checks can fail


def test_assert_equal_fails_on_a_false_identity():
    with pytest.raises(AssertionError, match="x = y"):
        C.assert_equal(C.x, C.y, "x = y")
    with pytest.raises(AssertionError, match="shapes differ"):
        C.assert_equal(sp.Matrix([1, 2]), sp.Matrix([[1, 2]]), "shape")


def test_reduce_modulo_is_zero_only_on_the_constraint_surface():
    w = [rotations.wx, rotations.wy, rotations.wz]
    cons = [w[0] ** 2 + w[1] ** 2 + w[2] ** 2 - 1]
    assert C.reduce_modulo(w[0] ** 4 + w[0] ** 2 * (w[1] ** 2 + w[2] ** 2) - w[0] ** 2, cons, w) == 0
    assert C.reduce_modulo(w[0] ** 2 - 1, cons, w) != 0
    with pytest.raises(AssertionError, match="cos\\^2"):
        C.assert_zero_on_circle(sp.cos(rotations.omega) ** 2, [rotations.omega], "not an identity")


def test_trig_to_polynomial_rejects_bare_angles():
    with pytest.raises(ValueError, match="only inside cos and sin"):
        C.trig_to_polynomial(rotations.omega * sp.cos(rotations.omega), [rotations.omega])


def test_exact_rank_rejects_symbols():
    with pytest.raises(ValueError, match="numeric entries"):
        C.exact_rank(sp.Matrix([[C.x]]))


def test_collinearity_check_catches_a_wrong_formula(monkeypatch):
    c_expr, r_expr = collinearity.collinearity_expressions()
    monkeypatch.setattr(collinearity, "collinearity_expressions", lambda: (c_expr + 1, r_expr))
    with pytest.raises(AssertionError, match="collinearity equation for c"):
        collinearity.check_collinearity()


def test_euler_convention_check_catches_active_factors(monkeypatch):
    monkeypatch.setattr(rotations, "frame_rotation_x", lambda angle=rotations.omega: rotations.rodrigues_notes((1, 0, 0), angle))
    with pytest.raises(AssertionError, match="R_x"):
        rotations.check_euler_factors_are_frame_rotations()


def test_euler_order_check_catches_the_wrong_order(monkeypatch):
    # If frames were turned about fixed axes in the "moving" branch, the check must fail.
    real = rotations.successive_frame_rotations
    monkeypatch.setattr(rotations, "successive_frame_rotations", lambda cs, axes_moving=True: real(cs, False))
    with pytest.raises(AssertionError, match="R_z R_y R_x"):
        rotations.check_euler_order()


def test_check_errata_reports_the_failing_erratum(monkeypatch):
    def failing():
        raise AssertionError("boom")

    bad = errata.Erratum("bad-one", "t", "s", "", "n", "c", "e", failing)
    monkeypatch.setattr(errata, "ERRATA", (errata.ERRATA[0], bad) + errata.ERRATA[1:])
    with pytest.raises(AssertionError, match="bad-one.*boom"):
        errata.check_errata()


def test_check_errata_rejects_a_check_that_does_not_return_true(monkeypatch):
    bad = errata.Erratum("lazy", "t", "s", "", "n", "c", "e", lambda: None)
    monkeypatch.setattr(errata, "ERRATA", (bad,))
    with pytest.raises(AssertionError, match="lazy.*None"):
        errata.check_errata()


# --------------------------------------------------------------------- errata data


def test_erratum_validates_kind_and_check():
    with pytest.raises(ValueError, match="kind must be one of"):
        errata.Erratum("i", "t", "s", "", "n", "c", "e", lambda: True, kind="typo?")
    with pytest.raises(ValueError, match="check must be callable"):
        errata.Erratum("i", "t", "s", "", "n", "c", "e", True)


def test_errata_records_are_complete_and_unique():
    ids = [e.id for e in errata.errata()]
    assert len(ids) == len(set(ids))
    assert len(ids) >= 15
    for e in errata.errata():
        for field in ("id", "title", "section", "notes", "correct", "explanation"):
            assert getattr(e, field).strip(), f"{e.id}: empty {field}"
        assert e.kind in errata.KINDS


@pytest.mark.parametrize("record", errata.ERRATA, ids=lambda e: e.id)
def test_each_erratum_is_proved(record):
    assert record.check() is True


@pytest.mark.parametrize("record", errata.ERRATA, ids=lambda e: e.id)
def test_erratum_math_delimiters_balance(record):
    for field in ("title", "notes", "correct", "explanation", "equation"):
        text = getattr(record, field).replace(r"\$", "")
        assert text.count("$") % 2 == 0, f"{record.id}.{field} has unbalanced $"
        assert "$$" not in text, f"{record.id}.{field}: use inline math"


def test_errata_markdown_renders_every_record():
    md = errata.errata_markdown()
    for i, e in enumerate(errata.ERRATA, start=1):
        assert f"(erratum-{e.id})=" in md
        assert f"## E{i}. {e.title}" in md
        assert e.correct in md
    assert "(erratum-" not in errata.errata_markdown(labels=False)
    level3 = errata.errata_markdown(heading_level=3)
    assert len(re.findall(r"^### E\d+\. ", level3, flags=re.M)) == len(errata.ERRATA)
    assert not re.findall(r"^## ", level3, flags=re.M)
    with pytest.raises(ValueError, match="heading_level"):
        errata.errata_markdown(heading_level=0)


def test_candidate_errata_are_all_present():
    ids = {e.id for e in errata.ERRATA}
    expected = {
        "euler-frame-vs-point", "M-parameter-count", "taylor-r3-transpose", "eq17-coordinates",
        "affine-is-not-taylor", "two-lambdas", "orthographic-telephoto", "pan-tilt-swing",
        "paraperspective-direction", "det-wr", "weak-perspective-rule", "focal-length", "cross-ratio-signed",
        "chasles-distinct", "euler-order", "orthographic-f-over-zc", "eq13-zbar",
    }
    assert expected <= ids


# --------------------------------------------------------------------- agreement with the numeric core


def test_collinearity_agrees_with_frames_and_camera(rng):
    for _ in range(3):
        R, T = random_pose(rng)
        k = random_intrinsics(rng)
        X = points(rng)
        vals = values_for(R, T, **k) | point_values(X)
        c_expr, r_expr = collinearity.collinearity_expressions()
        p_sym = np.stack([evaluate(c_expr, vals), evaluate(r_expr, vals)], axis=1)
        p_num = num_frames.collinearity(X, k["f"], k["sx"], k["sy"], k["c0"], k["r0"], R, T)
        np.testing.assert_allclose(p_sym, p_num, rtol=1e-12, atol=1e-9)
        cam = num_camera.Camera(k["f"], k["sx"], k["sy"], k["c0"], k["r0"], R, T)
        np.testing.assert_allclose(p_sym, cam.project(X), rtol=1e-12, atol=1e-9)


def test_homogeneous_matrices_agree_with_camera(rng):
    R, T = random_pose(rng)
    k = random_intrinsics(rng)
    vals = values_for(R, T, **k)
    W_num = num_camera.intrinsic_matrix(k["f"], k["sx"], k["sy"], k["c0"], k["r0"])
    np.testing.assert_allclose(evaluate(homogeneous.intrinsic_matrix(), vals), W_num, rtol=1e-14)
    np.testing.assert_allclose(evaluate(homogeneous.exterior_matrix(), vals), num_camera.exterior_matrix(R, T))
    cam = num_camera.Camera(k["f"], k["sx"], k["sy"], k["c0"], k["r0"], R, T)
    np.testing.assert_allclose(evaluate(homogeneous.projection_matrix(), vals), cam.P, rtol=1e-13)
    # eq. 10's X-dependent matrix reproduces P (X, 1) numerically at its own point.
    X = points(rng, 1)[0]
    A2 = evaluate(homogeneous.eq10_matrices()[1], vals | {C.x: X[0], C.y: X[1], C.z: X[2]})
    Xh = np.append(X, 1.0)
    np.testing.assert_allclose(A2 @ Xh, cam.P @ Xh, rtol=1e-12)


def test_weak_orthographic_scaled_agree_with_approximations(rng):
    R, T = random_pose(rng)
    k = random_intrinsics(rng)
    zb = rng.uniform(8, 12)
    s = rng.uniform(0.1, 2.0)
    vals = values_for(R, T, **k) | {C.zbar_c: zb, approximations.s: s}
    W = num_camera.intrinsic_matrix(k["f"], k["sx"], k["sy"], k["c0"], k["r0"])
    Pw = evaluate(approximations.weak_perspective()["P_weak"].rhs, vals)
    np.testing.assert_allclose(Pw, num_approx.weak_perspective_matrix(W, R, T, zb), rtol=1e-12)
    Po = evaluate(approximations.orthographic()["P_orth"].rhs, vals)
    np.testing.assert_allclose(Po, num_approx.orthographic_matrix(k["sx"], k["sy"], k["c0"], k["r0"], R, T), rtol=1e-12)
    Ps = evaluate(approximations.scaled_orthographic()["P_so"].rhs, vals)
    np.testing.assert_allclose(
        Ps, num_approx.scaled_orthographic_matrix(k["sx"], k["sy"], k["c0"], k["r0"], R, T, s), rtol=1e-12
    )
    # And the weak-perspective pixel formula against Camera.project.
    X = points(rng)
    cam = num_camera.Camera(k["f"], k["sx"], k["sy"], k["c0"], k["r0"], R, T)
    d = approximations.weak_perspective()
    p_sym = np.stack([evaluate(d["c"].rhs, vals | point_values(X)), evaluate(d["r"].rhs, vals | point_values(X))], 1)
    np.testing.assert_allclose(p_sym, cam.project(X, "weak_perspective", zbar=zb), rtol=1e-12)


def test_paraperspective_and_taylor_agree_with_numeric_paraperspective(rng):
    for _ in range(3):
        R, T = random_pose(rng)
        k = random_intrinsics(rng)
        X = points(rng)
        Xbar = rng.uniform(-1, 1, size=3)
        vals = values_for(R, T, **k) | point_values(X) | dict(zip(list(C.Xbar), Xbar))
        cam = num_camera.Camera(k["f"], k["sx"], k["sy"], k["c0"], k["r0"], R, T)
        p_num = cam.project(X, "paraperspective", Xbar=Xbar)
        p_sym = evaluate(approximations.paraperspective_pixels(), vals)[:, 0].T
        np.testing.assert_allclose(p_sym, p_num, rtol=1e-12)
        p_taylor = evaluate(affine.taylor_expressions()["linear"], vals)[:, 0].T
        np.testing.assert_allclose(p_taylor, p_num, rtol=1e-12)
        J = evaluate(affine.taylor_expressions()["J"], vals)
        P_para = num_approx.paraperspective_matrix(cam.W, R, T, Xbar)
        np.testing.assert_allclose(J, P_para[:2, :3], rtol=1e-12, atol=1e-9)


def test_eq17_agrees_with_affine_matrix_and_camera(rng):
    R, T = random_pose(rng)
    k = random_intrinsics(rng)
    X = points(rng)
    Xbar = X.mean(axis=0)
    vals = values_for(R, T, **k) | dict(zip(list(C.Xbar), Xbar))
    cam = num_camera.Camera(k["f"], k["sx"], k["sy"], k["c0"], k["r0"], R, T)
    P17 = evaluate(affine.eq17_matrix(), vals)
    np.testing.assert_allclose(P17, num_affine.affine_matrix(cam.W, R, T, Xbar), rtol=1e-12)
    # On X - Xbar it is weak perspective about the centroid depth: Camera's "affine" model.
    Xh = np.hstack([X - Xbar, np.ones((len(X), 1))]) @ P17.T
    np.testing.assert_allclose(Xh[:, :2] / Xh[:, 2:], cam.project(X, "affine"), rtol=1e-12)
    np.testing.assert_allclose(Xh[:, :2] / Xh[:, 2:], cam.project(X, "weak_perspective"), rtol=1e-12)


def test_weak_perspective_error_formula_agrees_with_camera(rng):
    R, T = np.eye(3), np.zeros(3)
    cam = num_camera.Camera(1.0, 800.0, 800.0, 320.0, 240.0, R, T)
    zb = 10.0
    eps = rng.uniform(-0.1, 0.1, size=50)
    xc = rng.uniform(-4, 4, size=50)
    X = np.stack([xc, np.zeros(50), zb * (1 + eps)], axis=1)
    err_num = cam.project(X)[:, 0] - cam.project(X, "weak_perspective", zbar=zb)[:, 0]
    exact = approximations.approximation_error()["weak_exact"].rhs
    vals = {C.sx: 800.0, C.f: 1.0, C.xc: xc, C.zbar_c: zb, approximations.eps: eps}
    np.testing.assert_allclose(evaluate(exact, vals), err_num, rtol=1e-10, atol=1e-9)
    # The image-offset form: c - c_weak = -(c - c0) eps, exactly.
    np.testing.assert_allclose(err_num, -(cam.project(X)[:, 0] - 320.0) * eps, rtol=1e-10, atol=1e-9)
    # The erratum's numbers: 16 px at 320 px offset, eps = 1/20.
    X1 = np.array([[320.0 * zb * 1.05 / 800.0, 0.0, zb * 1.05]])
    e1 = cam.project(X1)[0, 0] - cam.project(X1, "weak_perspective", zbar=zb)[0, 0]
    assert e1 == pytest.approx(-16.0, rel=1e-12)


def test_paraperspective_error_is_second_order_numerically():
    cam = num_camera.Camera(1.0, 800.0, 800.0, 0.0, 0.0, np.eye(3), np.zeros(3))
    Xbar = np.array([2.0, 0.0, 10.0])
    offset = np.array([0.7, 0.0, 1.3])
    series = approximations.approximation_error()["para_t"].rhs.removeO()
    vals = {C.sx: 800.0, C.f: 1.0, C.xbar_c: 2.0, C.zbar_c: 10.0, approximations.dxc: 0.7, approximations.dzc: 1.3}
    for t in (1e-1, 1e-2, 1e-3):
        X = (Xbar + t * offset)[None]
        err = cam.project(X)[0, 0] - cam.project(X, "paraperspective", Xbar=Xbar)[0, 0]
        predicted = float(evaluate(series, vals | {approximations.t: t}))
        assert err == pytest.approx(predicted, rel=3 * t), f"t = {t}"
        weak = cam.project(X)[0, 0] - cam.project(X, "weak_perspective", Xbar=Xbar)[0, 0]
        assert abs(weak) > 10 * abs(err), "weak perspective is first order, para-perspective second"


def test_parameter_count_agrees_with_numeric_jacobian(rng):
    # Finite-difference Jacobian of the numeric weak-perspective M in (f, zbar, sx, sy, omega, phi, kappa).
    def M_of(p):
        f, zb, sx, sy, w, ph, ka = p
        R = num_rot.euler_to_matrix(w, ph, ka)
        W = num_camera.intrinsic_matrix(f, sx, sy, 0.0, 0.0)
        P = num_approx.weak_perspective_matrix(W, R, np.array([0.0, 0.0, zb]), zb)
        return (P[:2, :3] / P[2, 3]).ravel()

    p0 = np.array([1.3, 9.0, 2.0, 3.0, 0.3, -0.4, 0.8])
    h = 1e-6
    J = np.stack([(M_of(p0 + h * e) - M_of(p0 - h * e)) / (2 * h) for e in np.eye(7)], axis=1)
    sv = np.linalg.svd(J, compute_uv=False)
    assert (sv > 1e-6 * sv[0]).sum() == affine.parameter_count()["rank"].rhs == 5
    # sx = sy: drop the sy column and tie it to sx.
    Je = np.column_stack([J[:, 0], J[:, 1], J[:, 2] + J[:, 3] * (3.0 / 2.0), J[:, 4:]])
    p0e = p0.copy()
    p0e[3] = p0e[2]
    Je = np.stack([(M_of(p0e + h * e) - M_of(p0e - h * e)) / (2 * h) for e in np.eye(7)], axis=1)
    Je = np.column_stack([Je[:, :2], Je[:, 2] + Je[:, 3], Je[:, 4:]])
    sv = np.linalg.svd(Je, compute_uv=False)
    assert (sv > 1e-6 * sv[0]).sum() == affine.parameter_count()["rank_equal"].rhs == 4


def test_rotations_agree_with_numeric_rotations(rng):
    for _ in range(5):
        w, ph, ka, th = rng.uniform(-np.pi, np.pi, size=4)
        th = abs(th)  # (0, pi): q0 = cos(theta/2) > 0, the numeric canonical sign
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        vals = {rotations.omega: w, rotations.phi: ph, rotations.kappa: ka, rotations.theta: th,
                rotations.wx: axis[0], rotations.wy: axis[1], rotations.wz: axis[2]}
        np.testing.assert_allclose(evaluate(rotations.euler_matrix(), vals), num_rot.euler_to_matrix(w, ph, ka), atol=1e-14)
        np.testing.assert_allclose(evaluate(rotations.frame_rotation_x(), vals), num_rot.rotation_x(w), atol=1e-15)
        np.testing.assert_allclose(evaluate(rotations.frame_rotation_y(), vals), num_rot.rotation_y(ph), atol=1e-15)
        np.testing.assert_allclose(evaluate(rotations.frame_rotation_z(), vals), num_rot.rotation_z(ka), atol=1e-15)
        Rr = evaluate(rotations.rodrigues_notes(), vals)
        np.testing.assert_allclose(Rr, num_rot.axis_angle_to_matrix(axis, th), atol=1e-14)
        np.testing.assert_allclose(Rr, Rotation.from_rotvec(th * axis).as_matrix(), atol=1e-14)  # oracle: active
        q = evaluate(rotations.axis_angle_quaternion(), vals)[:, 0]
        np.testing.assert_allclose(q, num_rot.axis_angle_to_quaternion(axis, th), atol=1e-14)
        qv = dict(zip([rotations.q0, rotations.q1, rotations.q2, rotations.q3], q))
        np.testing.assert_allclose(evaluate(rotations.quaternion_matrix(), qv), num_rot.quaternion_to_matrix(q), atol=1e-14)
    # The notes' Euler product is scipy's extrinsic 'xyz' inverted (fixed axes), cf. erratum euler-order.
    w, ph, ka = 0.3, -0.5, 1.1
    Re = evaluate(rotations.euler_matrix(), {rotations.omega: w, rotations.phi: ph, rotations.kappa: ka})
    np.testing.assert_allclose(Re, Rotation.from_euler("xyz", [w, ph, ka]).as_matrix().T, atol=1e-14)
    np.testing.assert_allclose(Re, Rotation.from_euler("ZYX", [ka, ph, w]).as_matrix().T, atol=1e-14)


def test_cross_ratios_agree_with_numeric_invariants(rng):
    base, direction = rng.normal(size=3), rng.normal(size=3)
    ts = np.sort(rng.uniform(-3, 3, size=4))
    A, B, Cc, D = (base + t * direction for t in ts)
    sym = float(invariants.cross_ratio(*map(sp.Float, ts)))
    assert num_inv.cross_ratio(A, B, Cc, D) == pytest.approx(sym, rel=1e-9)
    # Pencil: sine formula against the numeric pencil functions.
    th = rng.uniform(0, np.pi, size=4)
    formula = evaluate(invariants.pencil_cross_ratio_sines(), dict(zip([invariants.th1, invariants.th2, invariants.th3, invariants.th4], th)))
    assert num_inv.pencil_cross_ratio_angles(*th) == pytest.approx(float(formula), rel=1e-9)
    O = rng.normal(size=2)
    dirs = [O + np.array([np.cos(t), np.sin(t)]) * rng.uniform(0.5, 2) for t in th]
    assert num_inv.pencil_cross_ratio(O, *dirs) == pytest.approx(float(formula), rel=1e-9)


def test_chasles_agrees_with_numeric_conic_cross_ratio(rng):
    a, b, h, k = 3.0, 1.5, 0.4, -0.2
    ts = np.array([-2.0, -0.3, 0.5, 1.7])  # rational parameters t = tan(angle / 2)
    angles = 2 * np.arctan(ts)
    A, B, Cc, D = num_inv.ellipse_points([h, k], [a, b], 0.0, angles)
    # The symbolic parameterisation gives the same points.
    for t, pnum in zip(ts, (A, B, Cc, D)):
        psym = invariants.ellipse_point(sp.Float(t), a, b, h, k)
        np.testing.assert_allclose(np.array(psym, dtype=float).ravel(), pnum, atol=1e-12)
    expected = float(invariants.cross_ratio(*map(sp.Float, ts)))
    conic = num_inv.conic_from_ellipse([h, k], [a, b], 0.0)
    for tP in rng.uniform(-np.pi + 0.1, np.pi - 0.1, size=5):
        P = num_inv.ellipse_points([h, k], [a, b], 0.0, tP)
        assert num_inv.conic_cross_ratio(P, A, B, Cc, D, conic=conic) == pytest.approx(expected, rel=1e-8)


def test_thin_lens_and_pinhole_agree_with_numeric_pinhole(rng):
    F = rng.uniform(10, 100)
    zo = rng.uniform(2 * F, 100 * F, size=10)
    zi = evaluate(pinhole.image_distance(), {pinhole.f_lens: F, pinhole.zo: zo})
    np.testing.assert_allclose(zi, num_pinhole.thin_lens_image_distance(F, zo), rtol=1e-13)
    Xc = np.column_stack([rng.normal(size=10), rng.normal(size=10), rng.uniform(1, 5, size=10)])
    vals = {C.f: F, C.xc: Xc[:, 0], C.yc: Xc[:, 1], C.zc: Xc[:, 2]}
    for model in ("physical", "virtual"):
        uv = evaluate(pinhole.pinhole()[model].rhs, vals)[:, 0].T
        np.testing.assert_allclose(uv, num_pinhole.image_plane_point(Xc, F, model=model), rtol=1e-13)


def test_non_perspective_camera_agrees_with_affine_camera(rng):
    R, T = random_pose(rng)
    k = random_intrinsics(rng)
    cam = num_camera.Camera(k["f"], k["sx"], k["sy"], k["c0"], k["r0"], R, T)
    X = points(rng)
    P = cam.projection_matrix("weak_perspective", X)
    d = affine.non_perspective()
    pvals = dict(zip(affine._p, [*P[0], *P[1]])) | {affine.p34: P[2, 3]}
    M = evaluate(d["M"].rhs, pvals)
    v = evaluate(d["v"].rhs, pvals)[:, 0]
    ac = num_affine.AffineCamera.from_P(P)
    np.testing.assert_allclose(M, ac.M, rtol=1e-12)
    np.testing.assert_allclose(v, ac.v, rtol=1e-12)
    np.testing.assert_allclose(X @ M.T + v, cam.project(X, "weak_perspective"), rtol=1e-12)
    # Centroid preserved by the affine map, not by perspective.
    np.testing.assert_allclose((X @ M.T + v).mean(axis=0), X.mean(axis=0) @ M.T + v, rtol=1e-12)
    assert not np.allclose(cam.project(X).mean(axis=0), cam.project(X.mean(axis=0)), rtol=1e-9)


def test_camera_centre_erratum_agrees_with_camera(rng):
    R, T = random_pose(rng)
    cam = num_camera.Camera(1.0, 500.0, 500.0, 320.0, 240.0, R, T)
    np.testing.assert_allclose(cam.center, -R.T @ T, atol=1e-12)
    np.testing.assert_allclose(cam.P @ np.append(cam.center, 1.0), 0.0, atol=1e-9)


# --------------------------------------------------------------------- points at infinity, hierarchy, q v q*


def test_quaternion_rotation_check_catches_a_commutative_product(monkeypatch):
    real = rotations.hamilton_product

    def wrong(p, q):  # the cross product with the wrong sign: q p instead of p q (the inverse rotation)
        return real(q, p)

    monkeypatch.setattr(rotations, "hamilton_product", wrong)
    with pytest.raises(AssertionError, match="vector part of q \\(0, v\\) q\\* = R\\(q\\) v"):
        rotations.check_quaternion_rotation()


def test_quaternion_rotation_check_catches_a_transposed_matrix(monkeypatch):
    real = rotations.quaternion_matrix
    monkeypatch.setattr(rotations, "quaternion_matrix", lambda q=(rotations.q0, rotations.q1, rotations.q2,
                                                                    rotations.q3): real(q).T)
    with pytest.raises(AssertionError, match="vector part of q \\(0, v\\) q\\* = R\\(q\\) v"):
        rotations.check_quaternion_rotation()


def test_rodrigues_derivation_check_catches_a_sign_slip(monkeypatch):
    real = rotations._cross_matrix
    monkeypatch.setattr(rotations, "_cross_matrix", lambda w: real(w).T)
    with pytest.raises(AssertionError, match=r"v_par \+ cos v_perp \+ sin w x v = \(cos I \+ sin \[w\]x"):
        rotations.check_rodrigues_derivation()


def test_quaternion_sandwich_agrees_with_numeric_quaternion_rotate(rng):
    q = rng.normal(size=4)
    v = rng.normal(size=3)
    S4 = rotations.quaternion_sandwich(tuple(sp.Float(a) for a in q), tuple(sp.Float(a) for a in v))
    got = np.array([float(e) for e in S4])
    assert abs(got[0]) < 1e-12
    # The sandwich is |q|^2 times the rotation; the numeric function normalises q.
    np.testing.assert_allclose(got[1:] / (q @ q), num_rot.quaternion_rotate(q, v), atol=1e-12)


def test_projective_geometry_agrees_with_the_numeric_camera(rng):
    R, T = random_pose(rng)
    intr = random_intrinsics(rng)
    cam = num_camera.Camera(intr["f"], intr["sx"], intr["sy"], intr["c0"], intr["r0"], R, T)
    d = rng.normal(size=3)
    W = evaluate(homogeneous.intrinsic_matrix(), values_for(R, T, **intr))
    x = W @ R @ d
    np.testing.assert_allclose(num_camera.vanishing_point(cam.P, d)[0], x[:2] / x[2], rtol=1e-10)
    np.testing.assert_allclose(num_camera.camera_center(cam.P), -R.T @ T, atol=1e-10)


def _numeric_dof(make, params, rng):
    """Degrees of freedom of P(params) up to scale, from a central-difference Jacobian and its singular values."""
    p0 = np.array(params, dtype=float)
    h = 1e-6
    cols = []
    for i in range(len(p0)):
        e = np.zeros_like(p0)
        e[i] = h
        cols.append((make(p0 + e) - make(p0 - e)).ravel() / (2 * h))
    P = make(p0).ravel()
    J = np.column_stack(cols + [P])
    J = J / np.linalg.norm(J, axis=0)  # column units differ (pixels, radians)
    s = np.linalg.svd(J, compute_uv=False)
    rank = int(np.sum(s > 1e-6 * s[0]))
    assert rank == len(s) or s[rank - 1] > 1e3 * s[rank], f"no clear rank gap: {s}"
    return rank - 1


def test_camera_hierarchy_agrees_with_numeric_jacobians_of_the_camera_models(rng):
    h = homogeneous.camera_hierarchy()
    intr = [1.3, 600.0, 580.0, 320.0, 240.0]
    angles, T = [0.3, -0.4, 0.7], [0.2, -0.1, 6.0]

    def perspective(p):
        return num_camera.Camera.from_euler(*p[:8], p[8:11]).P

    def weak(p):
        cam = num_camera.Camera.from_euler(*p[:8], [p[8], p[9], 6.0])
        return cam.projection_matrix("weak_perspective", zbar=p[10])

    def scaled(p):
        cam = num_camera.Camera.from_euler(1.0, *p[:3], p[3], *p[4:7], [p[7], p[8], 6.0])
        return cam.projection_matrix("scaled_orthographic", s=p[9])

    def ortho(p):
        cam = num_camera.Camera.from_euler(1.0, *p[:3], p[3], *p[4:7], [p[7], p[8], 6.0])
        return cam.projection_matrix("orthographic")

    cases = {
        "perspective": (perspective, intr + angles + T, 5),
        "weak_perspective": (weak, intr + angles + T[:2] + [5.5], 5),
        "scaled_orthographic": (scaled, intr[1:] + angles + T[:2] + [0.25], 4),
        "orthographic": (ortho, intr[1:] + angles + T[:2], 4),
    }
    for model, (make, params, n_interior) in cases.items():
        assert _numeric_dof(make, params, rng) == h[model]["dof"], model
        calibrated = params[:n_interior]

        def fixed(p, make=make, calibrated=calibrated):
            return make(np.concatenate([calibrated, p]))

        assert _numeric_dof(fixed, params[n_interior:], rng) == h[model]["dof_calibrated"], model


def test_camera_hierarchy_check_catches_a_wrong_count(monkeypatch):
    real = homogeneous.camera_hierarchy()
    wrong = {k: dict(v) for k, v in real.items()}
    wrong["perspective"]["dof"] = 11  # the count with f, sx, sy independent
    monkeypatch.setattr(homogeneous, "camera_hierarchy", lambda: wrong)
    with pytest.raises(AssertionError, match="perspective: 11 degrees of freedom, expected 10"):
        homogeneous.check_camera_hierarchy.__wrapped__()


def test_projective_geometry_check_catches_a_matrix_that_is_not_a_rotation(monkeypatch):
    real = homogeneous._exact_camera
    W, R, T = real()
    # A rotation transposed is still a rotation: the centre statement holds ...
    monkeypatch.setattr(homogeneous, "_exact_camera", lambda: (W, R.T, T))
    assert homogeneous.check_projective_geometry.__wrapped__() is True
    # ... a matrix that is not orthonormal breaks P (-R^T T, 1) = 0.
    monkeypatch.setattr(homogeneous, "_exact_camera", lambda: (W, 2 * R, T))
    with pytest.raises(AssertionError, match="the centre is the null vector of P"):
        homogeneous.check_projective_geometry.__wrapped__()


def test_a_long_display_puts_its_label_above_the_formula():
    short = S.labelled_tex("rank", "5")
    assert short == r"\text{rank:}\quad 5"
    long_tex = sp.latex(sp.Matrix(3, 3, sp.symbols("a_1:10")) * sp.sin(sp.Symbol("omega")) ** 2)
    assert S.labelled_tex("a label of some length, with words", long_tex).startswith(
        r"\begin{gathered}\text{a label of some length, with words:}\\ ")


def test_show_labels_and_refuses_an_empty_label(monkeypatch):
    shown = []
    monkeypatch.setattr("IPython.display.display", lambda obj: shown.append(obj))
    S.show("weak perspective, rank of J", affine.parameter_count()["rank"])
    assert shown[0].data.startswith(r"\text{weak perspective, rank of J:}") and shown[0].data.endswith("= 5")
    with pytest.raises(ValueError, match="label must be a non-empty str"):
        S.show("  ", sp.Integer(1))


def test_parameter_count_labels_its_two_ranks_apart():
    pc = affine.parameter_count()
    assert sp.latex(pc["rank"].lhs) != sp.latex(pc["rank_equal"].lhs)


def _entries_of_R():
    """The symbols r_ij of the shown Jacobians -> the entries of the book's R = R_x R_y R_z."""
    R = rotations.euler_matrix()
    return {sp.Symbol(f"r_{i + 1}{j + 1}"): R[i, j] for i in range(3) for j in range(3)}


@pytest.mark.parametrize("model", ["perspective", "weak_perspective", "scaled_orthographic", "orthographic"])
def test_the_jacobian_the_book_shows_is_the_columns_of_the_full_one(model):
    shown, kept = homogeneous.hierarchy_jacobian_shown(model)
    full, _, params = homogeneous.hierarchy_jacobian(model)
    back = _entries_of_R()
    columns = [params.index(p) for p in kept]
    assert len(kept) == len(params) - 3
    assert sp.simplify(shown.xreplace(back) - full[:, columns]).is_zero_matrix


def test_the_shown_jacobians_carry_the_named_null_directions():
    J, kept = homogeneous.hierarchy_jacobian_shown("perspective")
    f, sx, sy = kept[:3]  # the module's own symbols (with their assumptions)
    d = sp.Matrix([f, -sx, -sy, 0, 0, 0, 0, 0])  # f up, sx and sy down: W unchanged
    assert [str(p) for p in kept] == ["f", "s_x", "s_y", "c_0", "r_0", "t_x", "t_y", "t_z"]
    assert sp.simplify(J * d).is_zero_matrix
    J, kept = homogeneous.hierarchy_jacobian_shown("weak_perspective")
    zbar = kept[-1]
    assert sp.simplify(J * sp.Matrix([0, 0, 0, f * sx, 0, -zbar, 0, 0])).is_zero_matrix  # c0 against tx
    assert sp.simplify(J * sp.Matrix([0, 0, 0, 0, f * sy, 0, -zbar, 0])).is_zero_matrix  # r0 against ty
    P, _ = homogeneous._hierarchy_matrices()["weak_perspective"]
    scale = J * sp.Matrix([f, 0, 0, 0, 0, 0, 0, zbar])  # f and zbar together rescale P
    back = _entries_of_R()
    assert sp.simplify(scale.xreplace(back) - sp.Matrix(P).reshape(12, 1)).is_zero_matrix


def test_the_shown_jacobian_refuses_a_model_not_written_in_the_entries_of_R():
    with pytest.raises(ValueError, match="paraperspective"):
        homogeneous.hierarchy_jacobian_shown("paraperspective")


def test_half_angle_tangent_is_proved_on_the_numeric_function():
    assert rotations.half_angle_from_tangent is num_rot.half_angle_from_tangent
    assert rotations.check_half_angle_tangent() is True


def test_half_angle_tangent_check_catches_a_wrong_cosine(monkeypatch):
    monkeypatch.setattr(rotations, "half_angle_from_tangent", lambda t, check: (2 * t / (1 + t * t), (1 - t) / (1 + t * t)))
    with pytest.raises(AssertionError, match=r"cos\(theta / 2\) = \(1 - t\)\(1 \+ t\)"):
        rotations.check_half_angle_tangent()
