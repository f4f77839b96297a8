"""Rotation conversions on a batch, camtheory against scipy.spatial.transform.Rotation.

Each direction is compared like with like, each side given its native input
and asked for the same output:

=====================  ==============================================  ============================================
direction              camtheory.rotations                             scipy (``Rotation`` as ``Rot``)
=====================  ==============================================  ============================================
quaternion -> matrix   ``quaternion_to_matrix(q)``                     ``Rot.from_quat(q, scalar_first=True).as_matrix()``
matrix -> quaternion   ``matrix_to_quaternion(R)`` (q0 >= 0)           ``Rot.from_matrix(R).as_quat(canonical=True, scalar_first=True)``
axis-angle -> matrix   ``axis_angle_to_matrix(axis, theta)``           ``Rot.from_rotvec(theta * axis).as_matrix()``
matrix -> axis-angle   ``matrix_to_axis_angle(R)``                     ``Rot.from_matrix(R).as_rotvec()``
Euler -> matrix        ``euler_to_matrix(omega, phi, kappa)``          ``Rot.from_euler('xyz', [w, p, k]).inv().as_matrix()``
matrix -> Euler        ``matrix_to_euler(R)``                          ``Rot.from_matrix(R).inv().as_euler('xyz')``
axis-angle -> quat     ``axis_angle_to_quaternion(axis, theta)``       ``Rot.from_rotvec(theta * axis).as_quat(scalar_first=True)``
quat -> axis-angle     ``quaternion_to_axis_angle(q)``                 ``Rot.from_quat(q, scalar_first=True).as_rotvec()``
slerp                  ``slerp(q0, q1, t)``                            ``r0 * Rot.from_rotvec(t * (r0.inv() * r1).as_rotvec())``
=====================  ==============================================  ============================================

Sizes: a batch of n, or, for n = 1, one rotation given without a batch axis
(``q`` of shape (4,), ``R`` of shape (3, 3), ``theta`` a float), the way a
user converts a single pose; one call then takes microseconds, and the
figure is the best single call of ``SINGLE_CALLS * repeat`` (interleaved).

The notes' Euler matrix ``Rx(omega) Ry(phi) Rz(kappa)`` is built from
passive (frame) rotations, hence the ``inv()`` on the scipy side.
Outputs are compared before timing (to 1e-10), so a direction cannot be fast
by being wrong.
"""

import numpy as np

from benchmarks import report
from benchmarks._timing import best_of, best_single_call

#: Largest accepted difference between camtheory and scipy (entries of size O(1)).
ATOL = 1e-10


def make_batch(n, seed=0):
    """Random inputs for every direction, `n` of each.

    Returns
    -------
    dict
        ``q`` (n, 4) unit quaternions, scalar first, q0 >= 0; ``R`` (n, 3, 3)
        their matrices; ``axis`` (n, 3) unit axes and ``theta`` (n,) angles in
        (0, pi) with ``rotvec = theta * axis`` (n, 3); Euler angles
        ``omega, phi, kappa`` (n,) each and stacked ``angles`` (n, 3), with phi
        away from gimbal lock, and ``R_euler`` (n, 3, 3) their matrices.
    """
    from camtheory.rotations import euler_to_matrix, quaternion_to_matrix

    if not (isinstance(n, int) and n >= 1):
        raise ValueError(f"n must be an integer >= 1, got {n!r}")
    rng = np.random.default_rng(seed)
    # Normal samples, normalised: rotations uniform over SO(3).
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q[q[:, 0] < 0] *= -1
    axis = rng.normal(size=(n, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    theta = rng.uniform(0.0, np.pi, size=n)
    omega = rng.uniform(-np.pi, np.pi, size=n)
    # |phi| < pi/2 - 0.01: gimbal lock (where both sides pick different, equally valid angles) is not timed.
    phi = rng.uniform(-np.pi / 2 + 0.01, np.pi / 2 - 0.01, size=n)
    kappa = rng.uniform(-np.pi, np.pi, size=n)
    q1 = rng.normal(size=(n, 4))
    q1 /= np.linalg.norm(q1, axis=1, keepdims=True)
    return {
        "q1": q1,
        "t": rng.uniform(0.0, 1.0, size=n),
        "q": q,
        "R": quaternion_to_matrix(q),
        "axis": axis,
        "theta": theta,
        "rotvec": axis * theta[:, None],
        "omega": omega,
        "phi": phi,
        "kappa": kappa,
        "angles": np.stack([omega, phi, kappa], axis=1),
        "R_euler": euler_to_matrix(omega, phi, kappa),
    }


#: The directions, in table order.
DIRECTIONS = (
    "quaternion -> matrix",
    "matrix -> quaternion",
    "axis-angle -> matrix",
    "matrix -> axis-angle",
    "Euler -> matrix",
    "matrix -> Euler",
    "axis-angle -> quaternion",
    "quaternion -> axis-angle",
    "slerp",
)

#: Calls per round when one rotation is converted (n = 1).
SINGLE_CALLS = 200


def single(batch):
    """The first rotation of a batch, without the batch axis (q (4,), R (3, 3), theta a float, ...)."""
    return {k: (float(v[0]) if v.ndim == 1 else v[0]) for k, v in batch.items()}


def candidates(batch, direction):
    """The camtheory and scipy callables of one direction.

    Returns
    -------
    (str, callable, str, callable)
        camtheory name and function, scipy name and function. Both functions
        return arrays of the same layout: a matrix batch (n, 3, 3), a
        quaternion batch (n, 4), a rotation vector batch (n, 3) or Euler
        angles (n, 3).
    """
    from scipy.spatial.transform import Rotation as Rot

    from camtheory import rotations as rot

    b = batch
    if direction == "quaternion -> matrix":
        return (
            "quaternion_to_matrix", lambda: rot.quaternion_to_matrix(b["q"]),
            "from_quat.as_matrix", lambda: Rot.from_quat(b["q"], scalar_first=True).as_matrix(),
        )
    if direction == "matrix -> quaternion":
        return (
            "matrix_to_quaternion", lambda: rot.matrix_to_quaternion(b["R"]),
            "from_matrix.as_quat", lambda: Rot.from_matrix(b["R"]).as_quat(canonical=True, scalar_first=True),
        )
    if direction == "axis-angle -> matrix":
        return (
            "axis_angle_to_matrix", lambda: rot.axis_angle_to_matrix(b["axis"], b["theta"]),
            "from_rotvec.as_matrix", lambda: Rot.from_rotvec(b["rotvec"]).as_matrix(),
        )
    if direction == "matrix -> axis-angle":

        def ours():
            axis, theta = rot.matrix_to_axis_angle(b["R"])
            return axis * np.asarray(theta)[..., None]

        return ("matrix_to_axis_angle", ours, "from_matrix.as_rotvec", lambda: Rot.from_matrix(b["R"]).as_rotvec())
    if direction == "Euler -> matrix":
        return (
            "euler_to_matrix", lambda: rot.euler_to_matrix(b["omega"], b["phi"], b["kappa"]),
            "from_euler.inv.as_matrix", lambda: Rot.from_euler("xyz", b["angles"]).inv().as_matrix(),
        )
    if direction == "matrix -> Euler":

        def ours():
            return np.stack(rot.matrix_to_euler(b["R_euler"]), axis=-1)

        return (
            "matrix_to_euler", ours,
            "from_matrix.inv.as_euler", lambda: Rot.from_matrix(b["R_euler"]).inv().as_euler("xyz"),
        )
    if direction == "axis-angle -> quaternion":
        return (
            "axis_angle_to_quaternion", lambda: rot.axis_angle_to_quaternion(b["axis"], b["theta"]),
            "from_rotvec.as_quat", lambda: Rot.from_rotvec(b["rotvec"]).as_quat(scalar_first=True),
        )
    if direction == "quaternion -> axis-angle":

        def ours():
            axis, theta = rot.quaternion_to_axis_angle(b["q"])
            return axis * np.asarray(theta)[..., None]

        return ("quaternion_to_axis_angle", ours, "from_quat.as_rotvec",
                lambda: Rot.from_quat(b["q"], scalar_first=True).as_rotvec())
    if direction == "slerp":

        def theirs():
            r0, r1 = Rot.from_quat(b["q"], scalar_first=True), Rot.from_quat(b["q1"], scalar_first=True)
            t = np.asarray(b["t"])[..., None]
            return (r0 * Rot.from_rotvec(t * (r0.inv() * r1).as_rotvec())).as_quat(canonical=True, scalar_first=True)

        # slerp returns q0's side of the sphere; the comparison takes the canonical sign of both.
        return "slerp", lambda: rot.slerp(b["q"], b["q1"], b["t"]), "Rotation slerp (rotvec)", theirs
    raise ValueError(f"direction must be one of {', '.join(DIRECTIONS)}; got {direction!r}")


def verify(ours, theirs, direction):
    """Raise RuntimeError unless both callables return the same array (to :data:`ATOL`)."""
    a, b = np.asarray(ours()), np.asarray(theirs())
    if direction == "slerp":  # q and -q are one rotation: compare canonical signs
        a = np.where(a[..., :1] < 0, -a, a)
    if a.shape != b.shape:
        raise RuntimeError(f"{direction}: camtheory returned shape {a.shape}, scipy {b.shape}")
    diff = float(np.max(np.abs(a - b))) if a.size else 0.0
    if not diff <= ATOL:
        raise RuntimeError(f"{direction}: camtheory and scipy differ by {diff:.3g} (> {ATOL:g})")
    return diff


#: The targets: at most 2x scipy's time on a batch (report.VS_SCIPY), 3x for one rotation.
VS_SCIPY_ONE = report.Target(1 / 3, "<= 3x scipy's time")


def run(n=100_000, repeat=7, seed=0):
    """Time every direction on a batch of `n` (n = 1: one rotation); return (rows, raw), raw[direction] = {name: s}."""
    batch = make_batch(n, seed)
    calls = 1
    if n == 1:
        batch, calls = single(batch), SINGLE_CALLS
    label = "one rotation" if n == 1 else f"batch of {n:,}"
    rows, raw = [], {}
    for direction in DIRECTIONS:
        our_name, ours, their_name, theirs = candidates(batch, direction)
        verify(ours, theirs, direction)
        fns = {our_name: ours, their_name: theirs}
        times = best_single_call(fns, calls * repeat) if calls > 1 else best_of(fns, repeat)
        raw[direction] = times
        rows.append(
            report.Row(
                f"rotations, {label}: {direction}",
                our_name,
                times[our_name],
                f"scipy {their_name}",
                times[their_name],
                VS_SCIPY_ONE if n == 1 else report.VS_SCIPY,
                extra={"fn": ours},  # for --profile
            )
        )
    return rows, raw
