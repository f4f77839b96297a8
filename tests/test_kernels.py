"""The two layers of the numeric core: every fast kernel held to the reference formula the book shows.

camtheory/rotations.py and camtheory/camera.py carry, next to each public function, a ``*_reference``
function that reads like its equation (a few lines of numpy, one rotation or one point set, no checks);
the public functions run the kernels of camtheory/_kernels_rotations.py and _kernels_projection.py. Here
both are run on random inputs and on the edges (angles at and near 0, pi and 2 pi, gimbal lock, half
turns, huge and tiny axes and scenes), through the batch and the single-rotation paths. The last section
breaks a kernel on purpose and checks that these comparisons catch it.
"""

import warnings

import numpy as np
import pytest
from reference import LINEAR_MODELS

from camtheory import _kernels_projection, _kernels_rotations
from camtheory import rotations as rot
from camtheory.camera import (
    MODELS,
    Camera,
    project_homogeneous,
    project_homogeneous_reference,
    project_reference,
)

#: Entries of rotation matrices and unit quaternions are O(1): rounding is a few 1e-16.
ATOL = 1e-14

ANGLES = np.array([0.0, 1e-300, 1e-12, 1e-8, 0.5, np.pi - 1e-12, np.pi, np.pi + 1e-12, -np.pi, 2 * np.pi - 1e-12,
                   2 * np.pi, -3.0, 100.0])


def unit(v):
    """Unit vectors computed robustly (largest component first), the test's own normalisation."""
    v = np.asarray(v, dtype=float)
    u = v / np.abs(v).max(axis=-1, keepdims=True)
    return u / np.linalg.norm(u, axis=-1, keepdims=True)


def random_rotations(rng, n):
    q = unit(rng.normal(size=(n, 4)))
    return np.array([rot.quaternion_to_matrix_reference(x) for x in q])


def axis_angle_inputs(rng, n=200):
    """Axes of every size (1e-300 to 1e300) and angles including the edges, n random ones first."""
    axis = rng.normal(size=(n + len(ANGLES) + 4, 3))
    theta = np.concatenate([rng.uniform(-7, 7, n), ANGLES, [0.3, 0.3, 2.0, 2.0]])
    axis[-4:] *= np.array([1e-300, 1e300, 1e-160, 1e160])[:, None]
    return axis, theta


def quaternion_inputs(rng, n=200):
    """Non-unit quaternions, half turns (q0 = 0), the identity, tiny and huge scales."""
    q = rng.normal(size=(n, 4))
    edges = np.array([[1, 0, 0, 0], [-1, 0, 0, 0], [0, 0, -1, 0], [0, 0.6, -0.8, 0], [0, 0, 0, -2],
                      [1, 1e-12, 0, 0], [1e-12, 1, 0, 0], [3e-300, 1e-300, 0, 2e-300], [1e300, 2e300, 0, -1e300]])
    return np.vstack([q, edges])


def matrix_inputs(rng, n=200):
    """Random rotations, the identity, turns near and at pi (half turns) and tiny turns."""
    Rs = list(random_rotations(rng, n))
    for theta in (0.0, 1e-12, 1e-6, np.pi - 1e-9, np.pi - 1e-12, np.pi):
        for w in unit(rng.normal(size=(3, 3))):
            Rs.append(rot.axis_angle_to_matrix_reference(w, theta))
    Rs.append(2 * np.outer([0.6, -0.8, 0], [0.6, -0.8, 0]) - np.eye(3))  # an exact half turn
    return np.array(Rs)


def gimbal_inputs(rng, n=40):
    """Euler angles at and next to gimbal lock (phi = +-pi/2)."""
    phi = np.concatenate([np.full(n // 4, np.pi / 2), np.full(n // 4, -np.pi / 2),
                          np.full(n // 4, np.pi / 2 - 1e-9), np.full(n - 3 * (n // 4), -np.pi / 2 + 1e-11)])
    return rng.uniform(-np.pi, np.pi, n), phi, rng.uniform(-np.pi, np.pi, n)


# -- rotations: the comparisons -------------------------------------------------------------------------


def axis_angle_matrix_error(axis, theta):
    """Largest difference between axis_angle_to_matrix (batch and one at a time) and Rodrigues' formula."""
    batch = rot.axis_angle_to_matrix(axis, theta)
    ref = np.array([rot.axis_angle_to_matrix_reference(w, t) for w, t in zip(unit(axis), theta)])
    one = np.array([rot.axis_angle_to_matrix(a, float(t)) for a, t in zip(axis, theta)])
    return max(np.abs(batch - ref).max(), np.abs(one - ref).max())


def axis_angle_quaternion_error(axis, theta):
    batch = rot.axis_angle_to_quaternion(axis, theta)
    ref = np.array([rot.axis_angle_to_quaternion_reference(w, t) for w, t in zip(unit(axis), theta)])
    one = np.array([rot.axis_angle_to_quaternion(a, float(t)) for a, t in zip(axis, theta)])
    return max(np.abs(batch - ref).max(), np.abs(one - ref).max())


def quaternion_matrix_error(q):
    batch = rot.quaternion_to_matrix(q)
    ref = np.array([rot.quaternion_to_matrix_reference(x) for x in unit(q)])
    one = np.array([rot.quaternion_to_matrix(x) for x in q])
    return max(np.abs(batch - ref).max(), np.abs(one - ref).max())


def quaternion_axis_angle_error(q):
    """Rotation vectors theta w of quaternion_to_axis_angle against the reference."""
    axis, theta = rot.quaternion_to_axis_angle(q)
    ref = [rot.quaternion_to_axis_angle_reference(x) for x in unit(q)]
    ref_axis, ref_theta = np.array([a for a, _ in ref]), np.array([t for _, t in ref])
    one = [rot.quaternion_to_axis_angle(x) for x in q]
    one_axis, one_theta = np.array([a for a, _ in one]), np.array([t for _, t in one])
    return max(np.abs(axis - ref_axis).max(), np.abs(theta - ref_theta).max(),
               np.abs(one_axis - ref_axis).max(), np.abs(one_theta - ref_theta).max())


def matrix_quaternion_error(R):
    batch = rot.matrix_to_quaternion(R)
    ref = np.array([rot.matrix_to_quaternion_reference(x) for x in R])
    one = np.array([rot.matrix_to_quaternion(x) for x in R])
    return max(np.abs(batch - ref).max(), np.abs(one - ref).max())


def matrix_axis_angle_error(R):
    """Angles against the reference, and each returned (axis, theta) put back through Rodrigues' formula.

    Within rounding of pi the axis and its negative describe R equally well (the sign follows a
    q0 of size 1e-16), so the axis is judged by the matrix it gives.
    """
    errors = []
    one = [rot.matrix_to_axis_angle(x) for x in R]
    for axis, theta in (rot.matrix_to_axis_angle(R), (np.array([a for a, _ in one]), np.array([t for _, t in one]))):
        ref_theta = np.array([rot.matrix_to_axis_angle_reference(x)[1] for x in R])
        back = np.array([rot.axis_angle_to_matrix_reference(a, t) for a, t in zip(axis, theta)])
        errors += [np.abs(theta - ref_theta).max(), np.abs(back - R).max()]
    return max(errors)


def euler_matrix_error(omega, phi, kappa):
    batch = rot.euler_to_matrix(omega, phi, kappa)
    ref = np.array([rot.euler_to_matrix_reference(*a) for a in zip(omega, phi, kappa)])
    one = np.array([rot.euler_to_matrix(float(w), float(p), float(k)) for w, p, k in zip(omega, phi, kappa)])
    return max(np.abs(batch - ref).max(), np.abs(one - ref).max())


def matrix_euler_error(R, away_from_lock=True):
    """matrix_to_euler against the reference angles (away from lock) and through the reference matrix."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rot.GimbalLockWarning)
        batch = np.stack(rot.matrix_to_euler(R), axis=-1)
        one = np.array([rot.matrix_to_euler(x) for x in R])
    errors = []
    for angles in (batch, one):
        back = np.array([rot.euler_to_matrix_reference(*a) for a in angles])
        errors.append(np.abs(back - R).max())
        if away_from_lock:
            ref = np.array([rot.matrix_to_euler_reference(x) for x in R])
            errors.append(np.abs(angles - ref).max())
    return max(errors)


def slerp_error(q0, q1, t):
    batch = rot.slerp(q0, q1, t)
    ref = np.array([rot.slerp_reference(a, b, s) for a, b, s in zip(unit(q0), unit(q1), t)])
    one = np.array([rot.slerp(a, b, float(s)) for a, b, s in zip(q0, q1, t)])
    return max(np.abs(batch - ref).max(), np.abs(one - ref).max())


# -- rotations: random and edge inputs ------------------------------------------------------------------


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_axis_angle_kernels_match_rodrigues_and_the_half_angle_quaternion(seed):
    axis, theta = axis_angle_inputs(np.random.default_rng(seed))
    assert axis_angle_matrix_error(axis, theta) <= ATOL
    assert axis_angle_quaternion_error(axis, theta) <= ATOL


def test_axis_angle_kernels_across_blocks():
    rng = np.random.default_rng(5)
    n = 2 * _kernels_rotations.BLOCK + 5
    axis, theta = rng.normal(size=(n, 3)), rng.uniform(-7, 7, n)
    axis[-1] *= 1e-300  # the scaled path, taken by the whole batch from the last block on
    pick = np.r_[0:3, _kernels_rotations.BLOCK - 2 : _kernels_rotations.BLOCK + 2, n - 3 : n]
    R, q = rot.axis_angle_to_matrix(axis, theta)[pick], rot.axis_angle_to_quaternion(axis, theta)[pick]
    w = unit(axis[pick])
    np.testing.assert_allclose(R, [rot.axis_angle_to_matrix_reference(a, t) for a, t in zip(w, theta[pick])], atol=ATOL)
    np.testing.assert_allclose(q, [rot.axis_angle_to_quaternion_reference(a, t) for a, t in zip(w, theta[pick])],
                               atol=ATOL)


@pytest.mark.parametrize("seed", [0, 1])
def test_quaternion_kernels_match_the_notes_matrix_and_the_half_angle(seed):
    q = quaternion_inputs(np.random.default_rng(seed))
    assert quaternion_matrix_error(q) <= ATOL
    assert quaternion_axis_angle_error(q) <= ATOL


@pytest.mark.parametrize("seed", [0, 1])
def test_matrix_kernels_match_shepperd_and_the_axis_angle_reference(seed):
    R = matrix_inputs(np.random.default_rng(seed))
    assert matrix_quaternion_error(R) <= ATOL
    assert matrix_axis_angle_error(R) <= ATOL


def test_matrix_to_quaternion_kernel_across_blocks():
    rng = np.random.default_rng(6)
    n = 2 * _kernels_rotations.BLOCK + 5
    R = random_rotations(rng, n)
    R[_kernels_rotations.BLOCK + 1] = 2 * np.outer([0, 0.6, -0.8], [0, 0.6, -0.8]) - np.eye(3)  # half turn
    pick = np.r_[0:3, _kernels_rotations.BLOCK - 2 : _kernels_rotations.BLOCK + 3, n - 3 : n]
    np.testing.assert_allclose(rot.matrix_to_quaternion(R)[pick],
                               [rot.matrix_to_quaternion_reference(x) for x in R[pick]], atol=ATOL)


@pytest.mark.parametrize("seed", [0, 1])
def test_euler_kernels_match_the_frame_rotation_product(seed):
    rng = np.random.default_rng(seed)
    omega, kappa = rng.uniform(-np.pi, np.pi, (2, 200))
    phi = rng.uniform(-np.pi / 2 + 1e-3, np.pi / 2 - 1e-3, 200)
    assert euler_matrix_error(omega, phi, kappa) <= ATOL
    R = np.array([rot.euler_to_matrix_reference(*a) for a in zip(omega, phi, kappa)])
    assert matrix_euler_error(R) <= 1e-12  # angles from atan2 of O(1) entries


def test_euler_kernels_at_gimbal_lock():
    omega, phi, kappa = gimbal_inputs(np.random.default_rng(3))
    assert euler_matrix_error(omega, phi, kappa) <= ATOL
    R = np.array([rot.euler_to_matrix_reference(*a) for a in zip(omega, phi, kappa)])
    # At lock only omega -+ kappa is defined: the angles are judged by the matrix they give back.
    assert matrix_euler_error(R, away_from_lock=False) <= 1e-13


@pytest.mark.parametrize("seed", [0, 1])
def test_slerp_kernels_match_the_sine_formula(seed):
    rng = np.random.default_rng(seed)
    q0, q1 = rng.normal(size=(2, 200, 4))
    t = rng.uniform(-0.5, 1.5, 200)
    # Edges: the ends, opposite hemispheres, nearly equal and nearly opposite quaternions, huge and tiny scales.
    t[:4] = [0.0, 1.0, 0.5, 0.5]
    q1[2] = -q0[2] + 1e-3
    q1[3] = q0[3] * (1 + 1e-9) + 1e-7
    q0[4], q1[4] = q0[4] * 1e-300, q1[4] * 1e300
    assert slerp_error(q0, q1, t) <= ATOL


# -- projection -----------------------------------------------------------------------------------------


def random_camera(rng, scale=1.0):
    R = random_rotations(rng, 1)[0]
    # The object 5 to 15 units in front, the scene (T and X) scaled by `scale`.
    T = -R @ (rng.uniform(-1, 1, 3) * scale) + np.array([0, 0, rng.uniform(5, 15)]) * scale
    return Camera(rng.uniform(2, 50), rng.uniform(50, 200), rng.uniform(50, 200), rng.uniform(100, 500),
                  rng.uniform(100, 400), R, T)


def projection_error(cam, X, model, **refs):
    """Largest pixel difference between Camera.project (the kernels) and project_reference, over the pixel scale."""
    p, _ = cam.project(X, model, return_mask=True, **refs)
    ref = project_reference(cam, X, model, **refs)
    return float(np.abs(p - ref).max() / max(1.0, np.abs(ref).max()))


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("scale", [1.0, 1e-150, 1e150])
def test_every_model_kernel_matches_its_reference(model, scale):
    rng = np.random.default_rng(7)
    for _ in range(5):
        cam = random_camera(rng, scale)
        X = rng.uniform(-1, 1, (50, 3)) * scale
        assert projection_error(cam, X, model) <= 1e-12
        Xbar = X[0]
        refs = [{"Xbar": Xbar}] if model not in ("perspective", "orthographic") else []
        if model in ("weak_perspective", "scaled_orthographic"):
            refs.append({"zbar": float(cam.R[2] @ Xbar + cam.T[2])})
        if model == "scaled_orthographic":
            refs.append({"s": 0.02})
        for kw in refs:
            assert projection_error(cam, X, model, **kw) <= 1e-12, kw


@pytest.mark.parametrize("model", MODELS)
def test_model_kernels_across_blocks(model):
    rng = np.random.default_rng(8)
    cam = random_camera(rng)
    X = rng.uniform(-1, 1, (2 * _kernels_projection.BLOCK + 7, 3))
    assert projection_error(cam, X, model) <= 1e-12


def test_project_homogeneous_kernel_matches_eq_9():
    rng = np.random.default_rng(9)
    for scale in (1.0, 1e-200, 1e200):
        P = rng.normal(size=(3, 4))
        P[2, 3] = 50.0  # every point of the unit cube in front
        X = rng.uniform(-1, 1, (40, 3))
        ref = project_homogeneous_reference(P, X)
        np.testing.assert_allclose(project_homogeneous(P * scale, X), ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())


def test_a_huge_point_in_a_later_block_matches_the_scaled_down_reference():
    # X = 1e300 overflows the reference's products; the kernel rescales exactly, so its pixels equal
    # the reference's for the same scene scaled down by 2**1000.
    rng = np.random.default_rng(10)
    cam = random_camera(rng)
    X = rng.uniform(-1, 1, (_kernels_projection.BLOCK + 3, 3))
    X[-1] = cam.center + 1e300 * cam.R[2] + 3e299 * cam.R[0]
    p = cam.project(X)
    P = cam.P.copy()
    P[:, 3] = np.ldexp(P[:, 3], -1000)
    ref = project_homogeneous_reference(P, np.ldexp(X, -1000))
    np.testing.assert_allclose(p, ref, rtol=1e-12)


@pytest.mark.parametrize("model", LINEAR_MODELS)
def test_linear_kernel_mask_is_the_true_depth(model):
    rng = np.random.default_rng(11)
    cam = random_camera(rng)
    X = rng.uniform(-1, 1, (30, 3))
    X[:5] = cam.center + rng.uniform(-3, 3, (5, 3))  # some of them behind the camera
    kw = {} if model == "orthographic" else {"Xbar": X[5:].mean(axis=0)}
    _, in_front = cam.project(X, model, return_mask=True, **kw)
    np.testing.assert_array_equal(in_front, X @ cam.R[2] + cam.T[2] > 0)


# -- the comparisons catch a broken kernel --------------------------------------------------------------


def _broken(monkeypatch, module, name, change):
    original = getattr(module, name)
    monkeypatch.setattr(module, name, lambda *a, **k: change(original(*a, **k)))


def test_a_broken_batch_kernel_is_caught(monkeypatch):
    axis, theta = axis_angle_inputs(np.random.default_rng(0), n=20)
    _broken(monkeypatch, _kernels_rotations, "axis_angle_to_matrix", lambda R: np.swapaxes(R, -1, -2))
    assert axis_angle_matrix_error(axis, theta) > 0.1


def test_a_broken_single_rotation_kernel_is_caught(monkeypatch):
    axis, theta = axis_angle_inputs(np.random.default_rng(0), n=20)
    _broken(monkeypatch, _kernels_rotations, "axis_angle_to_matrix_one", lambda R: R.T)
    assert axis_angle_matrix_error(axis, theta) > 0.1


def test_a_slightly_wrong_kernel_is_caught(monkeypatch):
    # An error of 1e-9 (a wrong constant, a dropped term) is far above the tolerance.
    R = matrix_inputs(np.random.default_rng(0), n=20)
    _broken(monkeypatch, _kernels_rotations, "matrix_to_quaternion", lambda q: q + 1e-9)
    assert matrix_quaternion_error(R) > ATOL


def test_a_broken_projection_kernel_is_caught(monkeypatch):
    rng = np.random.default_rng(0)
    cam = random_camera(rng)
    X = rng.uniform(-1, 1, (20, 3))

    def shift(out):
        p, mask = out
        return p + 1e-6, mask

    _broken(monkeypatch, _kernels_projection, "linear", shift)
    assert projection_error(cam, X, "weak_perspective") > 1e-9
    _broken(monkeypatch, _kernels_projection, "perspective", lambda out: (out[0][:, ::-1], out[1]))
    assert projection_error(cam, X, "perspective") > 1e-3
