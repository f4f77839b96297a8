"""Random inputs for the hidden tests: rotations, cameras, point clouds (and one comparison they share).

Written with numpy alone and independently of the reference modules, so a
bug in a reference cannot also shape the inputs it is tested on. Units
follow the exercises: f in mm, sx and sy in pixels per mm, c0 and r0 in
pixels, object coordinates in mm.
"""

import numpy as np


def random_rotation(rng):
    """A rotation matrix drawn uniformly (normalised Gaussian quaternion, scalar first)."""
    q = rng.normal(size=4)
    q0, q1, q2, q3 = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
            [2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1 * q1 + q3 * q3), 2 * (q2 * q3 - q0 * q1)],
            [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2)],
        ]
    )


def rotation_about_z(angle):
    """Rotation about the optical axis only: its third row is exactly (0, 0, 1)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def random_unit(rng, n=None):
    """Unit vector(s) in 3-D, shape (3,) or (n, 3)."""
    v = rng.normal(size=(3,) if n is None else (n, 3))
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def random_intrinsics(rng):
    """``(f, sx, sy, c0, r0)`` of a plausible camera."""
    return (
        float(rng.uniform(4.0, 50.0)),
        float(rng.uniform(50.0, 200.0)),
        float(rng.uniform(50.0, 200.0)),
        float(rng.uniform(300.0, 700.0)),
        float(rng.uniform(200.0, 500.0)),
    )


def intrinsic(f, sx, sy, c0, r0):
    """The intrinsic matrix W built directly (eq. 7)."""
    return np.array([[f * sx, 0.0, c0], [0.0, f * sy, r0], [0.0, 0.0, 1.0]])


def random_pose(rng, depth=(2000.0, 8000.0)):
    """``(R, T)`` with the object origin in front of the camera at a depth in `depth` (mm)."""
    R = random_rotation(rng)
    T = np.array([rng.uniform(-300, 300), rng.uniform(-300, 300), rng.uniform(*depth)])
    return R, T


def points_at_depths(rng, R, T, zc, spread=200.0):
    """Object points whose camera-frame depths are exactly `zc` (shape (N,)), scattered laterally."""
    zc = np.asarray(zc, dtype=float)
    Xc = np.column_stack([rng.uniform(-spread, spread, zc.size), rng.uniform(-spread, spread, zc.size), zc])
    # X = R^T (Xc - T), the inverse of eq. 1.
    return (Xc - T) @ R


def points_in_front(rng, R, T, n, spread=200.0):
    """`n` object points around the object origin, all in front of the camera."""
    zc = T[2] + rng.uniform(-spread, spread, n)
    return points_at_depths(rng, R, T, zc, spread)


def random_angles(rng):
    """Euler angles (omega, phi, kappa) away from gimbal lock: |phi| < pi/2 - 0.05."""
    return (
        float(rng.uniform(-np.pi, np.pi)),
        float(rng.uniform(-np.pi / 2 + 0.05, np.pi / 2 - 0.05)),
        float(rng.uniform(-np.pi, np.pi)),
    )


def collinear_points(rng, dim=2, n=4, spread=10.0):
    """`n` distinct collinear points, shape (n, dim), in random order along a random line."""
    base = rng.uniform(-spread, spread, dim)
    direction = rng.normal(size=dim)
    direction /= np.linalg.norm(direction)
    # Distinct parameters: sorted gaps of at least 0.5, then shuffled.
    t = np.cumsum(rng.uniform(0.5, 3.0, n)) - rng.uniform(0, 5)
    rng.shuffle(t)
    return base + t[:, None] * direction


def random_homography(rng):
    """A well-conditioned 2-D projective map (3x3)."""
    H = np.eye(3) + 0.3 * rng.normal(size=(3, 3))
    H[2, :2] *= 0.05
    return H


def circle_point(s):
    """Rational parametrisation of the unit circle: ``((1 - s^2) / (1 + s^2), 2 s / (1 + s^2))``."""
    return np.array([(1 - s * s) / (1 + s * s), 2 * s / (1 + s * s)])


# ---------------------------------------------------------------------------------------------
# The ladder: simple inputs a student can redo by hand (never random)
# ---------------------------------------------------------------------------------------------

#: Axis-aligned quarter turns (point-rotating, right-handed) about x, y and z, exactly.
QUARTER_X = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
QUARTER_Y = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
QUARTER_Z = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
#: A quarter turn about z then about x: not symmetric, and not its own transpose.
QUARTER_XZ = QUARTER_X @ QUARTER_Z


def simple_rotations():
    """The identity, then quarter turns: the rotations of the ladder, simplest first."""
    return [np.eye(3), QUARTER_Z, QUARTER_X, QUARTER_XZ]


def simple_intrinsic(f=1.0, sx=1.0, sy=1.0, c0=0.0, r0=0.0):
    """W with small integer entries (f = 1 and unit pixels by default)."""
    return intrinsic(f, sx, sy, c0, r0)


# ---------------------------------------------------------------------------------------------
# Comparisons shared by the hidden tests
# ---------------------------------------------------------------------------------------------


def compare_up_to_scale(rtol, atol):
    """Comparator of the hidden tests for a matrix or vector defined up to a nonzero scale (sign included)."""
    from camtheory.grading.spec import compare_values

    def compare(expected, got, case):
        try:
            g = np.asarray(got, dtype=float)
        except (TypeError, ValueError):
            return "the result should be numbers"
        e = np.asarray(expected, dtype=float)
        if g.shape != e.shape:
            return f"the result has shape {g.shape}, expected shape {e.shape}"
        if not np.all(np.isfinite(g)) or not np.any(g):
            return "the result should be finite and not all zero"
        e, g = e / np.linalg.norm(e), g / np.linalg.norm(g)
        g = g if np.sum(e * g) >= 0 else -g
        reason = compare_values(e, g, rtol, atol, where="the result scaled to unit size")
        return None if reason is None else reason + " (both compared at unit size and the same sign)"

    return compare
