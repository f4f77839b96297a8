"""Hidden tests of exercise 6: Euler angles, axis/angle, quaternions.

Three representations are ambiguous somewhere, and the comparators say how:
Euler angles are compared modulo 2 pi and through the matrix they rebuild
(at gimbal lock only kappa = 0 is required); an axis at theta = pi and a
quaternion with q0 = 0 are accepted with either sign, because which sign the
tiny rounding residue of such a matrix points to is not a convention.
"""

import numpy as np

from camtheory import rotations
from camtheory.grading.cases import random_angles, random_rotation, random_unit
from camtheory.grading.spec import Case, Group, Task, compare_values

EXERCISE = "ch6_rotations"
TITLE = "Rotations"


def angle_cases(rng):
    for _ in range(4):
        yield Case(args=(float(rng.uniform(-np.pi, np.pi)),))
    yield Case(args=(0.0,), note="zero angle")
    yield Case(args=(np.pi,), note="half turn")


def euler_cases(rng):
    for _ in range(4):
        yield Case(args=random_angles(rng))
    yield Case(args=(0.4, np.pi / 2, -1.0), note="gimbal lock (phi = pi/2)")


def _not_rotations(rng):
    R = random_rotation(rng)
    yield Case(args=(R @ np.diag([1.0, 1.0, -1.0]),), note="a reflection (det -1)")
    yield Case(args=(1.01 * R,), note="not orthonormal")


def matrix_to_euler_cases(rng):
    for _ in range(5):
        yield Case(args=(rotations.euler_to_matrix(*random_angles(rng)),))
    yield Case(args=(rotations.euler_to_matrix(0.2, 0.3, np.pi),), note="kappa = pi")
    yield Case(args=(rotations.euler_to_matrix(1.0, np.pi / 2, 0.3),), note="gimbal lock (phi = pi/2)")
    yield Case(args=(rotations.euler_to_matrix(-2.0, -np.pi / 2, 0.5),), note="gimbal lock (phi = -pi/2)")
    yield Case(args=(rotations.euler_to_matrix(0.7, np.pi / 2 - 1e-6, -0.4),), note="just next to gimbal lock")
    yield Case(args=(np.eye(3),), note="the identity")
    yield from _not_rotations(rng)


def _wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def compare_euler(expected, got, case):
    """The angles must rebuild R, lie in range, and match the reference modulo 2 pi (kappa = 0 at lock)."""
    try:
        angles = np.asarray(got, dtype=float)
    except (TypeError, ValueError):
        return "the result should be three numbers (omega, phi, kappa)"
    if angles.shape != (3,):
        return f"the result should be three numbers (omega, phi, kappa), got shape {angles.shape}"
    omega, phi, kappa = angles
    if not -np.pi / 2 - 1e-12 <= phi <= np.pi / 2 + 1e-12:
        return f"phi = {phi:.6g} is outside [-pi/2, pi/2]"
    rebuilt = rotations.euler_to_matrix(omega, phi, kappa)
    reason = compare_values(case.args[0], rebuilt, rtol=0, atol=1e-9, where="euler_to_matrix(your angles)")
    if reason:
        return reason + " instead of R"
    exp = np.asarray(expected, dtype=float)
    locked = np.hypot(case.args[0][0, 0], case.args[0][0, 1]) < 1e-12
    if locked:
        return None if abs(kappa) <= 1e-9 else f"at gimbal lock kappa must be 0, got {kappa:.6g}"
    diff = np.abs(_wrap(angles - exp))
    return None if np.all(diff <= 1e-7) else f"the angles differ from the expected ones by up to {diff.max():.3g}"


def axis_angle_cases(rng):
    for _ in range(4):
        yield Case(args=(random_unit(rng) * float(rng.uniform(0.5, 3)), float(rng.uniform(-np.pi, np.pi))),
                   note="axis of any length")
    yield Case(args=(random_unit(rng), np.pi), note="theta = pi")
    yield Case(args=(random_unit(rng), 0.0), note="theta = 0")
    yield Case(args=(random_unit(rng), 1e-9), note="a tiny angle")
    yield Case(args=(random_unit(rng), 5.0), note="theta > pi")
    yield Case(args=(np.zeros(3), 1.0), note="zero axis")


def matrix_to_axis_angle_cases(rng):
    for _ in range(4):
        yield Case(args=(random_rotation(rng),))
    yield Case(args=(rotations.axis_angle_to_matrix(random_unit(rng), np.pi),), note="theta = pi")
    yield Case(args=(np.diag([-1.0, 1.0, -1.0]),), note="a half turn about y")
    yield Case(args=(rotations.axis_angle_to_matrix(random_unit(rng), np.pi - 1e-3),), note="theta close to pi")
    yield Case(args=(rotations.axis_angle_to_matrix(random_unit(rng), 1e-5),), note="a tiny angle")
    yield Case(args=(np.eye(3),), note="the identity")
    yield from _not_rotations(rng)


def compare_axis_angle(expected, got, case):
    """theta must match; the axis must match too, up to sign at a half turn."""
    exp_axis, exp_theta = expected
    if not isinstance(got, (tuple, list)) or len(got) != 2:
        return "the result should be the pair (axis, theta)"
    reason = compare_values(exp_theta, got[1], rtol=0, atol=1e-9, where="theta")
    if reason:
        return reason
    axis = np.asarray(got[0], dtype=float) if isinstance(got[0], (np.ndarray, list, tuple)) else None
    if axis is None or axis.shape != (3,):
        return "axis should be an array of shape (3,)"
    if abs(np.linalg.norm(axis) - 1) > 1e-9:
        return f"axis should have unit length, got length {np.linalg.norm(axis):.6g}"
    half_turn = abs(exp_theta - np.pi) < 1e-6
    candidates = [exp_axis, -exp_axis] if half_turn else [exp_axis]
    if any(compare_values(c, axis, rtol=0, atol=1e-8) is None for c in candidates):
        return None
    return "axis differs from the expected one" + (" (either sign is accepted at theta = pi)" if half_turn else "")


def quaternion_cases(rng):
    for _ in range(4):
        yield Case(args=(rng.normal(size=4) * float(rng.uniform(0.2, 5)),), note="q of any length")
    yield Case(args=(np.array([0.0, 1.0, 0.0, 0.0]),), note="half turn about x")
    yield Case(args=(np.array([-1.0, 0.0, 0.0, 0.0]),), note="q = -1, the identity")
    yield Case(args=(np.zeros(4),), note="zero quaternion")


def matrix_to_quaternion_cases(rng):
    for _ in range(4):
        yield Case(args=(random_rotation(rng),))
    yield Case(args=(rotations.axis_angle_to_matrix(random_unit(rng), np.pi),), note="a half turn")
    yield Case(args=(np.diag([1.0, -1.0, -1.0]),), note="a half turn about x")
    yield Case(args=(np.diag([-1.0, -1.0, 1.0]),), note="a half turn about z")
    yield Case(args=(rotations.axis_angle_to_matrix(random_unit(rng), np.pi - 1e-4),), note="close to a half turn")
    yield Case(args=(np.eye(3),), note="the identity")
    yield from _not_rotations(rng)


def compare_quaternion(expected, got, case):
    """Unit quaternion with q0 >= 0 equal to the reference; either sign when q0 = 0."""
    arr = np.asarray(got, dtype=float) if isinstance(got, (np.ndarray, list, tuple)) else None
    if arr is None or arr.shape != (4,):
        return "the result should be an array of shape (4,)"
    if arr[0] < -1e-12:
        return f"q0 must be >= 0, got {arr[0]:.6g}"
    candidates = [expected, -expected] if abs(expected[0]) < 1e-9 else [expected]
    if any(compare_values(c, arr, rtol=0, atol=1e-9) is None for c in candidates):
        return None
    return compare_values(expected, arr, rtol=0, atol=1e-9)


def axis_angle_quaternion_cases(rng):
    for _ in range(3):
        yield Case(args=(random_unit(rng) * float(rng.uniform(0.5, 3)), float(rng.uniform(-np.pi, np.pi))))
    yield Case(args=(random_unit(rng), 5.0), note="theta > pi (q0 < 0)")
    yield Case(args=(np.zeros(3), 1.0), note="zero axis")


TASKS = [
    Task("rotation_x", rotations.rotation_x,
         [Group("all checks", 1, angle_cases)]),
    Task("euler_to_matrix", rotations.euler_to_matrix,
         [Group("all checks", 2, euler_cases)]),
    Task("matrix_to_euler", rotations.matrix_to_euler,
         [Group("all checks", 3, matrix_to_euler_cases)], compare=compare_euler, warns=True),
    Task("axis_angle_to_matrix", rotations.axis_angle_to_matrix,
         [Group("all checks", 2, axis_angle_cases)]),
    Task("matrix_to_axis_angle", rotations.matrix_to_axis_angle,
         [Group("all checks", 3, matrix_to_axis_angle_cases)], compare=compare_axis_angle),
    Task("quaternion_to_matrix", rotations.quaternion_to_matrix,
         [Group("all checks", 2, quaternion_cases)]),
    Task("matrix_to_quaternion", rotations.matrix_to_quaternion,
         [Group("all checks", 3, matrix_to_quaternion_cases)], compare=compare_quaternion),
    Task("axis_angle_to_quaternion", rotations.axis_angle_to_quaternion,
         [Group("all checks", 1, axis_angle_quaternion_cases)]),
]
