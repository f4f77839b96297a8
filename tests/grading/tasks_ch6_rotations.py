"""Hidden tests of exercise 6: Euler angles, axis/angle, quaternions.

Three representations are ambiguous somewhere, and the comparators say how:
Euler angles are compared modulo 2 pi and through the matrix they rebuild
(at gimbal lock only kappa = 0 is required); an axis at theta = pi and a
quaternion with q0 = 0 are accepted with either sign, because which sign the
tiny rounding residue of such a matrix points to is not a convention.

The comparators judge a student against whatever answer they are given: the
reference's, or a misconception's (whose Euler angles need not rebuild the
case's R, whose axis need not have unit length, whose q0 may be negative), so
that the feedback can recognise the misconception. Against the reference
they are exactly the checks above.
"""

import numpy as np

from camtheory import rotations
from .cases import (
    QUARTER_X,
    QUARTER_XZ,
    QUARTER_Y,
    QUARTER_Z,
    random_angles,
    random_rotation,
    random_unit,
)
from camtheory.grading.spec import Case, Group, Misconception, Section, Task, compare_values

EXERCISE = "ch6_rotations"
TITLE = "Rotations"

MATRIX = Section("06_rotations", "sec-rotation-matrix", "What makes a matrix a rotation")
ACTIVE = Section("06_rotations", "sec-active-passive", "Active and passive: two readings of one matrix")
EULER = Section("06_rotations", "sec-euler", "Euler angles")
ORDER = Section("06_rotations", "sec-euler-order", "In which order, about which axes?")
GIMBAL = Section("06_rotations", "sec-gimbal-lock", "Gimbal lock")
RODRIGUES = Section("06_rotations_axis_angle", "sec-rodrigues", "Axis and angle: Rodrigues' formula")
QUATERNIONS = Section("06_rotations_axis_angle", "sec-quaternions", "Quaternions")

#: The notes' (passive) quarter turns about x, y and z: Rx(pi/2), Ry(pi/2), Rz(pi/2), exactly.
RX90, RY90, RZ90 = QUARTER_X.T, QUARTER_Y.T, QUARTER_Z.T
#: A turn of about -127 degrees about x with rational entries: Shepperd's pivot is q1, and q0 < 0 before
#: the sign is fixed.
RX_OBTUSE = np.array([[1.0, 0.0, 0.0], [0.0, -0.6, 0.8], [0.0, -0.8, -0.6]])
#: A half turn whose trace rounds to just below -1, and the identity with a trace just above 3.
HALF_TURN_ROUNDED = np.array([[-0.7350334367900684, 0.6289316225642337, 0.25331968131059435],
                              [0.628931622564234, 0.4928486865260935, 0.6012862765174541],
                              [0.253319681310594, 0.6012862765174544, -0.7578152497360255]])
IDENTITY_ROUNDED = np.diag([1.0000000000000002, 1.0000000000000002, 1.0000000000000002])


def _not_rotations(rng):
    R = random_rotation(rng)
    yield Case(args=(R @ np.diag([1.0, 1.0, -1.0]),), note="a reflection (det -1)")
    yield Case(args=(1.01 * R,), note="not orthonormal")


def _not_rotations_simple():
    yield Case(args=(np.diag([1.0, 1.0, -1.0]),), note="the reflection diag(1, 1, -1)")
    yield Case(args=(2.0 * np.eye(3),), note="2 I")


# ---------------------------------------------------------------------------------------------
# Task 1: rotation about x
# ---------------------------------------------------------------------------------------------


def angle_cases(rng):
    for _ in range(4):
        yield Case(args=(float(rng.uniform(-np.pi, np.pi)),))


def angle_simple():
    yield Case(args=(np.pi / 2,), note="a quarter turn")
    yield Case(args=(-np.pi / 2,), note="a quarter turn back")


def angle_special_cases(rng):
    yield Case(args=(0.0,), note="zero angle")
    yield Case(args=(np.pi,), note="half turn")


def angle_examples():
    yield Case(args=(np.pi / 2,), note="a quarter turn")
    yield Case(args=(np.pi,), note="a half turn")


def rotx_active(f):
    def rotation_x(omega):
        return f(-omega)
    return rotation_x


def rotx_degrees(f):
    def rotation_x(omega):
        return f(np.deg2rad(omega))
    return rotation_x


def rotx_about_z(f):
    def rotation_x(omega):
        R = np.asarray(f(omega), dtype=float)
        order = [1, 2, 0]
        return R[order][:, order]
    return rotation_x


# ---------------------------------------------------------------------------------------------
# Task 2: Euler angles to a matrix
# ---------------------------------------------------------------------------------------------


def euler_one_axis_cases(rng):
    for k in range(3):
        angles = [0.0, 0.0, 0.0]
        angles[k] = float(rng.uniform(-np.pi, np.pi)) if k != 1 else float(rng.uniform(-1.5, 1.5))
        yield Case(args=tuple(angles), note="one angle")


def euler_one_axis_simple():
    yield Case(args=(np.pi / 2, 0.0, 0.0), note="a quarter turn about x")
    yield Case(args=(0.0, np.pi / 2, 0.0), note="a quarter turn about y")
    yield Case(args=(0.0, 0.0, np.pi / 2), note="a quarter turn about z")


def euler_cases(rng):
    for _ in range(4):
        yield Case(args=random_angles(rng))
    yield Case(args=(0.4, np.pi / 2, -1.0), note="gimbal lock (phi = pi/2)")


def euler_simple():
    yield Case(args=(np.pi / 2, 0.0, np.pi / 2), note="quarter turns about x and z")
    yield Case(args=(np.pi / 2, np.pi / 2, 0.0), note="quarter turns about x and y")
    yield Case(args=(np.pi / 2, np.pi / 2, np.pi / 2), note="three quarter turns")


def euler_examples():
    yield Case(args=(0.0, 0.0, np.pi / 2), note="a quarter turn about z")
    yield Case(args=(np.pi / 2, 0.0, np.pi / 2), note="quarter turns about x and z: the order matters")


def euler_reversed(f):
    def euler_to_matrix(omega, phi, kappa):
        # Rz(kappa) Ry(phi) Rx(omega) = (Rx(-omega) Ry(-phi) Rz(-kappa))^T
        return np.transpose(f(-omega, -phi, -kappa))
    return euler_to_matrix


def euler_active(f):
    def euler_to_matrix(omega, phi, kappa):
        return f(-omega, -phi, -kappa)
    return euler_to_matrix


def euler_active_x(f):
    def euler_to_matrix(omega, phi, kappa):
        return f(-omega, phi, kappa)
    return euler_to_matrix


def euler_active_y(f):
    def euler_to_matrix(omega, phi, kappa):
        return f(omega, -phi, kappa)
    return euler_to_matrix


def euler_active_z(f):
    def euler_to_matrix(omega, phi, kappa):
        return f(omega, phi, -kappa)
    return euler_to_matrix


def euler_transposed(f):
    def euler_to_matrix(omega, phi, kappa):
        return np.transpose(f(omega, phi, kappa))
    return euler_to_matrix


def euler_degrees(f):
    def euler_to_matrix(omega, phi, kappa):
        return f(np.deg2rad(omega), np.deg2rad(phi), np.deg2rad(kappa))
    return euler_to_matrix


# ---------------------------------------------------------------------------------------------
# Task 3: a matrix back to Euler angles
# ---------------------------------------------------------------------------------------------


def matrix_to_euler_cases(rng):
    for _ in range(5):
        yield Case(args=(rotations.euler_to_matrix(*random_angles(rng)),))
    yield Case(args=(rotations.euler_to_matrix(0.2, 0.3, np.pi),), note="kappa = pi")
    yield Case(args=(rotations.euler_to_matrix(0.7, np.pi / 2 - 1e-6, -0.4),), note="just next to gimbal lock")
    yield Case(args=(np.eye(3),), note="the identity")


def matrix_to_euler_simple():
    yield Case(args=(RZ90,), note="a quarter turn about z")
    yield Case(args=(RX90,), note="a quarter turn about x")
    yield Case(args=(RX90 @ RZ90,), note="quarter turns about x and z: Rx(pi/2) Rz(pi/2)")


def matrix_to_euler_lock_cases(rng):
    yield Case(args=(rotations.euler_to_matrix(1.0, np.pi / 2, 0.3),), note="gimbal lock (phi = pi/2)")
    yield Case(args=(rotations.euler_to_matrix(-2.0, -np.pi / 2, 0.5),), note="gimbal lock (phi = -pi/2)")


def matrix_to_euler_lock_simple():
    yield Case(args=(RY90,), note="a quarter turn about y: phi = pi/2")
    yield Case(args=(RX90 @ RY90,), note="quarter turns about x and y")


def matrix_to_euler_examples():
    yield Case(args=(rotations.euler_to_matrix(0.3, -0.2, 1.1),), note="three angles: the factors do not commute")
    yield Case(args=(RX90 @ RZ90,), note="Rx(pi/2) Rz(pi/2)")
    yield Case(args=(rotations.euler_to_matrix(0.5, np.pi / 2, 0.2),), note="gimbal lock: kappa = 0")
    yield Case(args=(np.diag([1.0, 1.0, -1.0]),), note="a reflection raises ValueError")


def _wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def compare_euler(expected, got, case):
    """The angles must rebuild R, lie in range, and match the expected ones modulo 2 pi (kappa = 0 at lock).

    R is the case's matrix when the expected angles rebuild it (the reference's do, to rounding);
    a misconception's angles rebuild another matrix, and then that one is R.
    """
    try:
        angles = np.asarray(got, dtype=float)
    except (TypeError, ValueError):
        return "the result should be three numbers (omega, phi, kappa)"
    if angles.shape != (3,):
        return f"the result should be three numbers (omega, phi, kappa), got shape {angles.shape}"
    omega, phi, kappa = angles
    if not -np.pi / 2 - 1e-12 <= phi <= np.pi / 2 + 1e-12:
        return f"phi = {phi:.6g} is outside [-pi/2, pi/2]"
    exp = np.asarray(expected, dtype=float)
    R = np.asarray(case.args[0], dtype=float)
    from_expected = rotations.euler_to_matrix(*exp)
    if np.abs(from_expected - R).max() > 1e-12:
        R = from_expected
    rebuilt = rotations.euler_to_matrix(omega, phi, kappa)
    reason = compare_values(R, rebuilt, rtol=0, atol=1e-9, where="euler_to_matrix(your angles)")
    if reason:
        return reason + " instead of R"
    locked = np.hypot(R[0, 0], R[0, 1]) < 1e-12
    if locked and abs(exp[2]) <= 1e-12:
        return None if abs(kappa) <= 1e-9 else f"at gimbal lock kappa must be 0, got {kappa:.6g}"
    diff = np.abs(_wrap(angles - exp))
    return None if np.all(diff <= 1e-7) else f"the angles differ from the expected ones by up to {diff.max():.3g}"


def to_euler_reversed(f):
    def matrix_to_euler(R):
        # R = Rz(kappa) Ry(phi) Rx(omega) means R^T = Rx(-omega) Ry(-phi) Rz(-kappa).
        omega, phi, kappa = f(np.transpose(R))
        return -omega, -phi, -kappa
    return matrix_to_euler


def to_euler_no_lock(f):
    def matrix_to_euler(R):
        R = np.asarray(R, dtype=float)
        cos_phi = np.hypot(R[0, 0], R[0, 1])
        if cos_phi >= 1e-12:
            return f(R)
        if np.abs(R.T @ R - np.eye(3)).max() > 1e-6 or np.linalg.det(R) <= 0:
            raise ValueError("R must be a rotation matrix")
        # the general formulas, with no special case and no warning
        return (float(np.arctan2(R[1, 2], R[2, 2])), float(np.arctan2(-R[0, 2], cos_phi)),
                float(np.arctan2(R[0, 1], R[0, 0])))
    return matrix_to_euler


def to_euler_no_check(f):
    def matrix_to_euler(R):
        try:
            return f(R)
        except ValueError:
            R = np.asarray(R, dtype=float)
            cos_phi = np.hypot(R[0, 0], R[0, 1])
            return (float(np.arctan2(R[1, 2], R[2, 2])), float(np.arctan2(-R[0, 2], cos_phi)),
                    float(np.arctan2(R[0, 1], R[0, 0])))
    return matrix_to_euler


# ---------------------------------------------------------------------------------------------
# Task 4: Rodrigues' formula
# ---------------------------------------------------------------------------------------------


def axis_angle_unit_cases(rng):
    for _ in range(2):
        yield Case(args=(random_unit(rng), float(rng.uniform(-np.pi, np.pi))), note="a unit axis")
    yield Case(args=(random_unit(rng), np.pi), note="theta = pi")
    yield Case(args=(random_unit(rng), 0.0), note="theta = 0")
    yield Case(args=(random_unit(rng), 1e-9), note="a tiny angle")
    yield Case(args=(random_unit(rng), 5.0), note="theta > pi")


def axis_angle_unit_simple():
    yield Case(args=(np.array([0.0, 0.0, 1.0]), np.pi / 2), note="a quarter turn about z")
    yield Case(args=(np.array([1.0, 0.0, 0.0]), np.pi / 2), note="a quarter turn about x")
    yield Case(args=(np.array([0.0, 1.0, 0.0]), np.pi), note="a half turn about y")


def axis_angle_cases(rng):
    for _ in range(4):
        yield Case(args=(random_unit(rng) * float(rng.uniform(0.5, 3)), float(rng.uniform(-np.pi, np.pi))),
                   note="axis of any length")


def axis_angle_simple():
    yield Case(args=(np.array([0.0, 0.0, 2.0]), np.pi / 2), note="a quarter turn about 2 e_z")
    yield Case(args=(np.array([3.0, 0.0, 0.0]), np.pi / 2), note="a quarter turn about 3 e_x")


def axis_angle_bad_cases(rng):
    yield Case(args=(np.zeros(3), 1.0), note="zero axis")


def axis_angle_examples():
    yield Case(args=(np.array([0.0, 0.0, 2.0]), np.pi / 2), note="an axis of length 2")
    yield Case(args=(np.zeros(3), 1.0), note="a zero axis raises ValueError")


def rodrigues_not_normalised(f):
    def axis_angle_to_matrix(axis, theta):
        f(axis, theta)
        w = np.asarray(axis, dtype=float)
        K = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
        return np.cos(theta) * np.eye(3) + (1 - np.cos(theta)) * np.outer(w, w) + np.sin(theta) * K
    return axis_angle_to_matrix


def rodrigues_transposed(f):
    def axis_angle_to_matrix(axis, theta):
        return f(axis, -theta)
    return axis_angle_to_matrix


def rodrigues_degrees(f):
    def axis_angle_to_matrix(axis, theta):
        return f(axis, np.deg2rad(theta))
    return axis_angle_to_matrix


# ---------------------------------------------------------------------------------------------
# Task 5: a matrix back to axis and angle
# ---------------------------------------------------------------------------------------------


def matrix_to_axis_angle_cases(rng):
    for _ in range(4):
        yield Case(args=(random_rotation(rng),))
    yield Case(args=(rotations.axis_angle_to_matrix(random_unit(rng), 1e-5),), note="a tiny angle")
    yield Case(args=(np.eye(3),), note="the identity")
    yield Case(args=(IDENTITY_ROUNDED,), note="the identity with a trace rounded above 3")


def matrix_to_axis_angle_simple():
    yield Case(args=(QUARTER_Z,), note="a quarter turn about z")
    yield Case(args=(QUARTER_X,), note="a quarter turn about x")
    yield Case(args=(RX_OBTUSE,), note="a turn of -127 degrees about x")


def matrix_to_axis_angle_half_cases(rng):
    yield Case(args=(rotations.axis_angle_to_matrix(random_unit(rng), np.pi),), note="theta = pi")
    yield Case(args=(np.diag([-1.0, 1.0, -1.0]),), note="a half turn about y")
    yield Case(args=(rotations.axis_angle_to_matrix(random_unit(rng), np.pi - 1e-3),), note="theta close to pi")
    yield Case(args=(HALF_TURN_ROUNDED,), note="a half turn with a trace rounded below -1")


def matrix_to_axis_angle_half_simple():
    yield Case(args=(np.diag([1.0, -1.0, -1.0]),), note="a half turn about x")
    yield Case(args=(np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]),),
               note="a half turn about (1, 1, 0)")


def matrix_to_axis_angle_examples():
    yield Case(args=(np.diag([1.0, -1.0, -1.0]),), note="a half turn about x")
    yield Case(args=(RX_OBTUSE,), note="a turn of -127 degrees about x: the axis is -e_x")
    yield Case(args=(np.diag([1.0, 1.0, -1.0]),), note="a reflection raises ValueError")


def compare_axis_angle(expected, got, case):
    """theta must match; the axis must match too, up to sign at a half turn.

    The axis must have unit length whenever the expected one has (the reference's always has).
    """
    exp_axis, exp_theta = expected
    exp_axis = np.asarray(exp_axis, dtype=float)
    if not isinstance(got, (tuple, list)) or len(got) != 2:
        return "the result should be the pair (axis, theta)"
    reason = compare_values(exp_theta, got[1], rtol=0, atol=1e-9, where="theta")
    if reason:
        return reason
    axis = np.asarray(got[0], dtype=float) if isinstance(got[0], (np.ndarray, list, tuple)) else None
    if axis is None or axis.shape != (3,):
        return "axis should be an array of shape (3,)"
    if abs(np.linalg.norm(axis) - 1) > 1e-9 and not abs(np.linalg.norm(exp_axis) - 1) > 1e-9:
        return f"axis should have unit length, got length {np.linalg.norm(axis):.6g}"
    half_turn = abs(exp_theta - np.pi) < 1e-6
    candidates = [exp_axis, -exp_axis] if half_turn else [exp_axis]
    if any(compare_values(c, axis, rtol=0, atol=1e-8) is None for c in candidates):
        return None
    return "axis differs from the expected one" + (" (either sign is accepted at theta = pi)" if half_turn else "")


def axis_half_turn_antisymmetric(f):
    def matrix_to_axis_angle(R):
        axis, theta = f(R)
        if theta == 0:
            return axis, theta
        R = np.asarray(R, dtype=float)
        v = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
        with np.errstate(all="ignore"):
            return v / np.linalg.norm(v), theta
    return matrix_to_axis_angle


def axis_of_transpose(f):
    def matrix_to_axis_angle(R):
        return f(np.transpose(R))
    return matrix_to_axis_angle


def axis_arccos_unclipped(f):
    def matrix_to_axis_angle(R):
        axis, theta = f(R)
        with np.errstate(all="ignore"):
            raw = np.arccos((np.trace(np.asarray(R, dtype=float)) - 1) / 2)
        return axis, float(raw) if np.isnan(raw) else theta
    return matrix_to_axis_angle


def axis_no_check(f):
    def matrix_to_axis_angle(R):
        try:
            return f(R)
        except ValueError:
            R = np.asarray(R, dtype=float)
            theta = np.arccos(np.clip((np.trace(R) - 1) / 2, -1.0, 1.0))
            v = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
            n = np.linalg.norm(v)
            return (v / n if n > 0 else np.array([1.0, 0.0, 0.0])), float(theta)
    return matrix_to_axis_angle


# ---------------------------------------------------------------------------------------------
# Task 6: quaternion to matrix
# ---------------------------------------------------------------------------------------------


def quaternion_unit_cases(rng):
    for _ in range(2):
        q = rng.normal(size=4)
        yield Case(args=(q / np.linalg.norm(q),), note="a unit quaternion")
    yield Case(args=(np.array([0.0, 1.0, 0.0, 0.0]),), note="half turn about x")
    yield Case(args=(np.array([-1.0, 0.0, 0.0, 0.0]),), note="q = -1, the identity")


def quaternion_unit_simple():
    yield Case(args=(np.array([0.0, 0.0, 0.0, 1.0]),), note="a half turn about z")
    yield Case(args=(np.array([np.sqrt(0.5), 0.0, 0.0, np.sqrt(0.5)]),), note="a quarter turn about z")
    yield Case(args=(np.array([0.5, 0.5, 0.5, 0.5]),), note="a third of a turn about (1, 1, 1)")


def quaternion_cases(rng):
    for _ in range(4):
        yield Case(args=(rng.normal(size=4) * float(rng.uniform(0.2, 5)),), note="q of any length")


def quaternion_simple():
    yield Case(args=(np.array([2.0, 0.0, 0.0, 0.0]),), note="q = 2, the identity")
    yield Case(args=(np.array([1.0, 0.0, 0.0, 1.0]),), note="(1, 0, 0, 1): a quarter turn about z")


def quaternion_bad_cases(rng):
    yield Case(args=(np.zeros(4),), note="zero quaternion")


def quaternion_examples():
    yield Case(args=(np.array([3.0, 0.0, 0.0, 3.0]),), note="a quarter turn about z, |q| = 3 sqrt 2")
    yield Case(args=(np.zeros(4),), note="a zero quaternion raises ValueError")


def quaternion_not_normalised(f):
    def quaternion_to_matrix(q):
        f(q)
        q0, q1, q2, q3 = np.asarray(q, dtype=float)
        return np.array([
            [q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
            [2 * (q2 * q1 + q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2 * (q2 * q3 - q0 * q1)],
            [2 * (q3 * q1 - q0 * q2), 2 * (q3 * q2 + q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3],
        ])
    return quaternion_to_matrix


def quaternion_conjugate(f):
    def quaternion_to_matrix(q):
        return f(np.asarray(q, dtype=float) * np.array([1.0, -1.0, -1.0, -1.0]))
    return quaternion_to_matrix


def quaternion_scalar_last(f):
    def quaternion_to_matrix(q):
        q = np.asarray(q, dtype=float)
        return f(np.array([q[3], q[0], q[1], q[2]]))
    return quaternion_to_matrix


# ---------------------------------------------------------------------------------------------
# Task 7: matrix to quaternion
# ---------------------------------------------------------------------------------------------


def matrix_to_quaternion_cases(rng):
    for _ in range(4):
        yield Case(args=(random_rotation(rng),))
    yield Case(args=(RX_OBTUSE,), note="a turn of -127 degrees about x (q0 < 0 before the sign is fixed)")
    yield Case(args=(rotations.axis_angle_to_matrix(random_unit(rng), float(rng.uniform(2.2, 3.0))),),
               note="a turn of more than 120 degrees")
    yield Case(args=(np.eye(3),), note="the identity")


def matrix_to_quaternion_simple():
    yield Case(args=(QUARTER_Z,), note="a quarter turn about z")
    yield Case(args=(RX_OBTUSE,), note="a turn of -127 degrees about x")
    yield Case(args=(QUARTER_XZ,), note="quarter turns about z and x")


def matrix_to_quaternion_half_cases(rng):
    yield Case(args=(rotations.axis_angle_to_matrix(random_unit(rng), np.pi),), note="a half turn")
    yield Case(args=(np.diag([1.0, -1.0, -1.0]),), note="a half turn about x")
    yield Case(args=(np.diag([-1.0, -1.0, 1.0]),), note="a half turn about z")
    yield Case(args=(rotations.axis_angle_to_matrix(random_unit(rng), np.pi - 1e-4),), note="close to a half turn")


def matrix_to_quaternion_half_simple():
    yield Case(args=(np.diag([1.0, -1.0, -1.0]),), note="a half turn about x")
    yield Case(args=(np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]),),
               note="a half turn about (1, 1, 0)")


def matrix_to_quaternion_examples():
    yield Case(args=(QUARTER_Z,), note="a quarter turn about z")
    yield Case(args=(RX_OBTUSE,), note="a turn of -127 degrees about x: q0 < 0 before the sign is fixed")
    yield Case(args=(np.diag([1.0, -1.0, -1.0]),), note="a half turn about x")
    yield Case(args=(np.diag([1.0, 1.0, -1.0]),), note="a reflection raises ValueError")


def compare_quaternion(expected, got, case):
    """Unit quaternion with q0 >= 0 equal to the expected one; either sign when q0 = 0.

    q0 >= 0 is required whenever the expected q0 is (the reference's always is).
    """
    expected = np.asarray(expected, dtype=float)
    arr = np.asarray(got, dtype=float) if isinstance(got, (np.ndarray, list, tuple)) else None
    if arr is None or arr.shape != (4,):
        return "the result should be an array of shape (4,)"
    if arr[0] < -1e-12 and not expected[0] < -1e-12:
        return f"q0 must be >= 0, got {arr[0]:.6g}"
    candidates = [expected, -expected] if abs(expected[0]) < 1e-9 else [expected]
    if any(compare_values(c, arr, rtol=0, atol=1e-9) is None for c in candidates):
        return None
    return compare_values(expected, arr, rtol=0, atol=1e-9)


def to_quaternion_sign_not_fixed(f):
    def matrix_to_quaternion(R):
        q = np.asarray(f(R), dtype=float)
        R = np.asarray(R, dtype=float)
        # Shepperd's pivot component comes out positive; q0 may then be negative.
        k = int(np.argmax([np.trace(R), R[0, 0], R[1, 1], R[2, 2]]))
        return -q if q[k] < 0 else q
    return matrix_to_quaternion


def to_quaternion_of_transpose(f):
    def matrix_to_quaternion(R):
        return f(np.transpose(R))
    return matrix_to_quaternion


def to_quaternion_divide_by_q0(f):
    def matrix_to_quaternion(R):
        f(R)
        R = np.asarray(R, dtype=float)
        with np.errstate(all="ignore"):
            q0 = np.sqrt(1 + np.trace(R)) / 2
            return np.array([q0, (R[2, 1] - R[1, 2]) / (4 * q0), (R[0, 2] - R[2, 0]) / (4 * q0),
                             (R[1, 0] - R[0, 1]) / (4 * q0)])
    return matrix_to_quaternion


def to_quaternion_no_check(f):
    def matrix_to_quaternion(R):
        try:
            return f(R)
        except ValueError:
            R = np.asarray(R, dtype=float)
            with np.errstate(all="ignore"):
                q0 = np.sqrt(max(1 + np.trace(R), 0.0)) / 2
                q = np.array([q0, (R[2, 1] - R[1, 2]) / (4 * q0), (R[0, 2] - R[2, 0]) / (4 * q0),
                              (R[1, 0] - R[0, 1]) / (4 * q0)])
                return q / np.linalg.norm(q)
    return matrix_to_quaternion


# ---------------------------------------------------------------------------------------------
# Task 8: axis and angle to a quaternion
# ---------------------------------------------------------------------------------------------


def axis_angle_quaternion_cases(rng):
    for _ in range(3):
        yield Case(args=(random_unit(rng) * float(rng.uniform(0.5, 3)), float(rng.uniform(-np.pi, np.pi))))


def axis_angle_quaternion_simple():
    yield Case(args=(np.array([0.0, 0.0, 1.0]), np.pi / 2), note="a quarter turn about z")
    yield Case(args=(np.array([0.0, 0.0, 2.0]), np.pi / 2), note="a quarter turn about 2 e_z")


def axis_angle_quaternion_large_cases(rng):
    yield Case(args=(random_unit(rng), 5.0), note="theta > pi (q0 < 0)")


def axis_angle_quaternion_large_simple():
    yield Case(args=(np.array([0.0, 0.0, 1.0]), 1.5 * np.pi), note="three quarter turns about z")


def axis_angle_quaternion_bad_cases(rng):
    yield Case(args=(np.zeros(3), 1.0), note="zero axis")


def axis_angle_quaternion_examples():
    yield Case(args=(np.array([0.0, 0.0, 5.0]), np.pi / 2), note="a quarter turn about 5 e_z")
    yield Case(args=(np.array([0.0, 0.0, 1.0]), 1.5 * np.pi), note="theta > pi: q0 < 0, kept")
    yield Case(args=(np.zeros(3), 1.0), note="a zero axis raises ValueError")


def quaternion_full_angle(f):
    def axis_angle_to_quaternion(axis, theta):
        return f(axis, 2 * theta)
    return axis_angle_to_quaternion


def quaternion_axis_not_normalised(f):
    def axis_angle_to_quaternion(axis, theta):
        q = np.array(f(axis, theta), dtype=float)
        q[1:] *= np.linalg.norm(np.asarray(axis, dtype=float))
        return q
    return axis_angle_to_quaternion


def quaternion_sign_flipped(f):
    def axis_angle_to_quaternion(axis, theta):
        q = np.asarray(f(axis, theta), dtype=float)
        return -q if q[0] < 0 else q
    return axis_angle_to_quaternion


TASKS = [
    Task("rotation_x", rotations.rotation_x, [
        Group("random angles", 0.75, angle_cases, angle_simple),
        Group("zero angle and half turn", 0.25, angle_special_cases),
    ], examples=angle_examples, misconceptions=[
        Misconception("the sign of sin swapped (the active rotation)", "Your matrix turns points by omega; the "
                      "notes' Rx(omega) turns the frame, so its first row of sines is (0, cos, sin): "
                      "Rx(omega) = Rod(e_x, -omega).", ACTIVE, rotx_active),
        Misconception("degrees for radians", "Your matrix treats omega as degrees: numpy's cos and sin take "
                      "radians, and so does rotation_x.", EULER, rotx_degrees),
        Misconception("the rotation about z", "Your matrix keeps z fixed and turns x and y; a rotation about x "
                      "keeps the x axis: its first row and column are (1, 0, 0).", EULER, rotx_about_z),
    ]),
    Task("euler_to_matrix", rotations.euler_to_matrix, [
        Group("one angle at a time", 0.5, euler_one_axis_cases, euler_one_axis_simple),
        Group("three angles together", 1.5, euler_cases, euler_simple),
    ], examples=euler_examples, misconceptions=[
        Misconception("Euler factors in the reverse order", "Your matrix is Rz(kappa) Ry(phi) Rx(omega); the "
                      "notes' rotation is Rx(omega) Ry(phi) Rz(kappa), and the factors do not commute.", ORDER,
                      euler_reversed),
        Misconception("active factors for the notes' frame rotations", "Your factors turn points (Rod(e_x, "
                      "omega), ...) where the notes' Rx, Ry, Rz turn the frame: each has the sign of its sines "
                      "swapped.", ACTIVE, euler_active),
        Misconception("R transposed", "Your matrix is the transpose of R = Rx(omega) Ry(phi) Rz(kappa): the "
                      "inverse rotation.", ACTIVE, euler_transposed),
        Misconception("degrees for radians", "Your matrix treats the angles as degrees: numpy's cos and sin take "
                      "radians.", EULER, euler_degrees),
        # One factor wrong, the other two right: named as such, not as all three (the mistake above).
        Misconception("Ry(phi) turns points", "Your Ry turns points where the notes' Ry(phi) turns the frame: the "
                      "sign of its sines is swapped (your matrix is Rx(omega) Ry(-phi) Rz(kappa)); Rx and Rz are "
                      "right.", ACTIVE, euler_active_y),
        Misconception("Rx(omega) turns points", "Your Rx turns points where the notes' Rx(omega) turns the frame: "
                      "the sign of its sines is swapped (your matrix is Rx(-omega) Ry(phi) Rz(kappa)); Ry and Rz "
                      "are right.", ACTIVE, euler_active_x),
        Misconception("Rz(kappa) turns points", "Your Rz turns points where the notes' Rz(kappa) turns the frame: "
                      "the sign of its sines is swapped (your matrix is Rx(omega) Ry(phi) Rz(-kappa)); Rx and Ry "
                      "are right.", ACTIVE, euler_active_z),
    ]),
    Task("matrix_to_euler", rotations.matrix_to_euler, [
        Group("rotations away from gimbal lock", 1.5, matrix_to_euler_cases, matrix_to_euler_simple),
        Group("gimbal lock: kappa = 0 and a warning", 1, matrix_to_euler_lock_cases, matrix_to_euler_lock_simple),
        Group("not a rotation raises ValueError", 0.5, _not_rotations, _not_rotations_simple),
    ], compare=compare_euler, warns=True, examples=matrix_to_euler_examples, misconceptions=[
        Misconception("Euler factors in the reverse order", "Your angles decompose R as Rz(kappa) Ry(phi) "
                      "Rx(omega); the notes' R is Rx(omega) Ry(phi) Rz(kappa), read phi from R13 and kappa from "
                      "the rest of the first row.", ORDER, to_euler_reversed),
        Misconception("gimbal lock not handled", "At phi = +-pi/2 your angles come from the general formulas, "
                      "which divide by cos phi = 0 in effect: set kappa = 0, put the whole turn in omega, and "
                      "warn.", GIMBAL, to_euler_no_lock),
        Misconception("no check that R is a rotation", "A reflection or a matrix that is not orthonormal has no "
                      "Euler angles: raise ValueError instead of returning angles.", MATRIX, to_euler_no_check),
    ]),
    Task("axis_angle_to_matrix", rotations.axis_angle_to_matrix, [
        Group("unit axes", 0.75, axis_angle_unit_cases, axis_angle_unit_simple),
        Group("axes of any length", 0.75, axis_angle_cases, axis_angle_simple),
        Group("zero axis raises ValueError", 0.5, axis_angle_bad_cases),
    ], examples=axis_angle_examples, misconceptions=[
        Misconception("axis not normalised", "Your matrix uses the axis as given: Rodrigues' formula needs the "
                      "unit axis w = axis / |axis|.", RODRIGUES, rodrigues_not_normalised),
        Misconception("R transposed (the sign of the sin term)", "Your matrix turns by -theta: the sin term is "
                      "+sin(theta) [w]x, with [w]x v = w x v.", RODRIGUES, rodrigues_transposed),
        Misconception("degrees for radians", "Your matrix treats theta as degrees: numpy's cos and sin take "
                      "radians.", RODRIGUES, rodrigues_degrees),
    ]),
    Task("matrix_to_axis_angle", rotations.matrix_to_axis_angle, [
        Group("random rotations and small angles", 1.25, matrix_to_axis_angle_cases, matrix_to_axis_angle_simple),
        Group("half turns and near half turns", 1.25, matrix_to_axis_angle_half_cases,
              matrix_to_axis_angle_half_simple),
        Group("not a rotation raises ValueError", 0.5, _not_rotations, _not_rotations_simple),
    ], compare=compare_axis_angle, examples=matrix_to_axis_angle_examples, misconceptions=[
        Misconception("half turn: the axis from the antisymmetric part", "At theta = pi the antisymmetric part "
                      "of R vanishes and your axis is rounding noise: use the symmetric part, R + I = 2 w w^T, or "
                      "go through the quaternion.", RODRIGUES, axis_half_turn_antisymmetric),
        Misconception("the axis of R^T", "Your axis points the opposite way: w is (R32 - R23, R13 - R31, R21 - "
                      "R12) / (2 sin theta), not its negative.", RODRIGUES, axis_of_transpose),
        Misconception("arccos without clipping", "Your theta is NaN where rounding puts (tr R - 1) / 2 just "
                      "outside [-1, 1]: clip it first, or use atan2.", RODRIGUES, axis_arccos_unclipped),
        Misconception("no check that R is a rotation", "A reflection or a matrix that is not orthonormal has no "
                      "axis and angle: raise ValueError.", MATRIX, axis_no_check),
    ]),
    Task("quaternion_to_matrix", rotations.quaternion_to_matrix, [
        Group("unit quaternions", 0.75, quaternion_unit_cases, quaternion_unit_simple),
        Group("quaternions of any length", 0.75, quaternion_cases, quaternion_simple),
        Group("zero quaternion raises ValueError", 0.5, quaternion_bad_cases),
    ], examples=quaternion_examples, misconceptions=[
        Misconception("q not normalised", "Your matrix uses q as given: the formula assumes |q| = 1, so divide "
                      "q by its length first.", QUATERNIONS, quaternion_not_normalised),
        Misconception("R transposed (the conjugate's matrix)", "Your matrix is the transpose of R, the matrix of "
                      "the conjugate (q0, -q1, -q2, -q3): check the signs of the off-diagonal q0 terms.",
                      QUATERNIONS, quaternion_conjugate),
        Misconception("scalar last", "You read q as (x, y, z, w); the notes' quaternion has its scalar first, "
                      "q = (q0, q1, q2, q3).", QUATERNIONS, quaternion_scalar_last),
    ]),
    Task("matrix_to_quaternion", rotations.matrix_to_quaternion, [
        Group("random rotations", 1.25, matrix_to_quaternion_cases, matrix_to_quaternion_simple),
        Group("half turns and near half turns", 1.25, matrix_to_quaternion_half_cases,
              matrix_to_quaternion_half_simple),
        Group("not a rotation raises ValueError", 0.5, _not_rotations, _not_rotations_simple),
    ], compare=compare_quaternion, examples=matrix_to_quaternion_examples, misconceptions=[
        Misconception("q and -q treated as different rotations", "Your q0 is negative: q and -q give the same "
                      "R, so return the one with q0 >= 0.", QUATERNIONS, to_quaternion_sign_not_fixed),
        Misconception("the quaternion of R^T", "Your vector part has the wrong sign: 4 q0 q1 = R32 - R23 (and "
                      "likewise for q2, q3), the quaternion of R, not of R^T.", QUATERNIONS,
                      to_quaternion_of_transpose),
        Misconception("division by a small q0", "Your quaternion divides by q0, which is 0 at a half turn and "
                      "tiny near one: pick the largest of q0..q3 first (Shepperd's method).", QUATERNIONS,
                      to_quaternion_divide_by_q0),
        Misconception("no check that R is a rotation", "A reflection or a matrix that is not orthonormal has no "
                      "quaternion: raise ValueError.", MATRIX, to_quaternion_no_check),
    ]),
    Task("axis_angle_to_quaternion", rotations.axis_angle_to_quaternion, [
        Group("random axes and angles", 0.5, axis_angle_quaternion_cases, axis_angle_quaternion_simple),
        Group("theta > pi: q0 < 0 kept", 0.25, axis_angle_quaternion_large_cases, axis_angle_quaternion_large_simple),
        Group("zero axis raises ValueError", 0.25, axis_angle_quaternion_bad_cases),
    ], examples=axis_angle_quaternion_examples, misconceptions=[
        Misconception("the half angle missing", "Your quaternion is (cos theta, w sin theta): a rotation by theta "
                      "has the quaternion (cos(theta/2), w sin(theta/2)).", QUATERNIONS, quaternion_full_angle),
        Misconception("axis not normalised", "Your vector part uses the axis as given: w must be the unit axis, "
                      "axis / |axis|.", QUATERNIONS, quaternion_axis_not_normalised),
        Misconception("sign flipped to make q0 >= 0", "Your quaternion is -q when q0 < 0: the same rotation, but "
                      "this task asks for the formula (cos(theta/2), w sin(theta/2)) exactly.", QUATERNIONS,
                      quaternion_sign_flipped),
    ]),
]
