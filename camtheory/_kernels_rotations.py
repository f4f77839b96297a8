"""Fast kernels behind the conversions of :mod:`camtheory.rotations`.

The formulas are in :mod:`camtheory.rotations` (the ``*_reference`` functions),
written as the book writes them; the functions here compute the same numbers
faster and are held to those references by tests/test_kernels.py on random
and edge inputs (angles near 0 and pi, gimbal lock, huge and tiny axes).

Two kinds of kernel:

* batches: component by component on 1-D rows of :data:`BLOCK` elements, so
  that every temporary is reused from the allocator and stays in cache;
* one rotation: plain Python floats (``math``), since a dozen numpy calls on
  arrays of three or four numbers cost more than the arithmetic.

Inputs are validated by the public functions; the kernels check nothing
except what decides their own path (the size of an axis).
"""

import math

import numpy as np

from camtheory._numeric import norm

#: Batch elements per block: each temporary row (64 KiB) is reused from the allocator and
#: stays in cache, where whole-batch rows would each be fresh memory.
BLOCK = 8192


# ------------------------------------------------------------------------------ shared helpers


def unit(v, name, length):
    """`v` (..., length), finite, scaled to unit length; ValueError naming `name` for a zero vector."""
    # Scale by the largest component first, so 1e-300 or 1e300 vectors normalise fine.
    big = np.max(np.abs(v), axis=-1, keepdims=True)
    zero = big[..., 0] == 0
    if np.any(zero):
        where = "" if v.ndim == 1 else f" ({int(np.count_nonzero(zero))} of {zero.size} in the batch)"
        raise ValueError(f"{name} must be a nonzero vector of length {length}, got the zero vector{where}")
    u = v / big
    return u / norm(u)[..., None]


def canonical(q):
    """Flip each quaternion so that its first nonzero component is positive (q0 >= 0)."""
    first = np.argmax(q != 0, axis=-1)
    lead = np.take_along_axis(q, first[..., None], axis=-1)
    # "+ 0.0" turns -0.0 into +0.0 so the output is deterministic.
    return np.where(lead < 0, -q, q) + 0.0


def floats(x, n):
    """The `n` entries of a simple input (list, tuple or float64 array of shape (n,)) as finite floats, else None.

    None sends the caller to its general path, which validates and raises.
    """
    if type(x) is np.ndarray:
        if x.shape != (n,) or x.dtype != np.float64:
            return None
        x = x.tolist()
    elif type(x) is list or type(x) is tuple:
        if len(x) != n or not all(type(v) is float or type(v) is int for v in x):
            return None
        x = [float(v) for v in x]
    else:
        return None
    return x if all(math.isfinite(v) for v in x) else None


def scalar(x):
    """A finite Python float from a float or int (not bool), else None."""
    if type(x) is float or (type(x) is int and -(2**53) <= x <= 2**53):
        x = float(x)
        return x if math.isfinite(x) else None
    return None


def unit_floats(v):
    """A nonzero vector of floats scaled to unit length, or None when it is zero or its norm would under/overflow."""
    n2 = sum(x * x for x in v)
    if not 1e-280 < n2 < 1e280:
        return None
    n = math.sqrt(n2)
    return [x / n for x in v]


# ---------------------------------------------------------------------------- axis / angle


def axis_angle_to_matrix(v, theta, shape):
    """Rodrigues' matrix (..., 3, 3) of validated finite axes v (..., 3) and angles theta broadcast to `shape`.

    One trigonometric call, ``u = tan(theta / 4)`` (numpy's vectorised tan is
    several times cheaper than sin and cos): ``(1 - u^2, 2 u w)`` is the
    quaternion ``(cos(theta/2), w sin(theta/2))`` times ``1 + u^2``, and the
    matrix is built from it and its own rounded squared norm ``N``, as
    ``I + (2 / N) (p0 [p]_x + [p]_x^2)``, which is orthogonal to rounding. Its
    entries are products of ``u`` and w, so tiny angles keep their relative
    accuracy (unlike ``1 - cos(theta)``); at ``theta = 2 pi`` ``u`` sits at
    tan's pole (about 1e16) and ``N`` (about 1e64) is still representable.
    """
    a = np.broadcast_to(v, shape + (3,)).reshape(-1, 3)  # a view unless the axis is broadcast
    t = np.broadcast_to(theta, shape).reshape(-1)
    m = t.size
    out = np.empty((m, 9))
    for lo in range(0, m, BLOCK):
        hi = min(lo + BLOCK, m)
        x, y, z = a[lo:hi, 0], a[lo:hi, 1], a[lo:hi, 2]
        with np.errstate(over="ignore", under="ignore"):  # caught by the range test below
            n2 = x * x + y * y + z * z
        # Where |a|^2 could overflow or underflow (or an axis is zero), normalise the whole
        # batch with the scaled, checked path.
        if not (1e-280 < float(n2.min()) and float(n2.max()) < 1e280):
            a = np.broadcast_to(unit(v, "axis", 3), shape + (3,)).reshape(-1, 3)
            x, y, z = a[lo:hi, 0], a[lo:hi, 1], a[lo:hi, 2]
            n2 = x * x + y * y + z * z
        u = np.tan(t[lo:hi] / 4)
        # With w = a / |a|, the factor 2 u / |a| is one 1-D pass instead of scaling a first.
        f = np.sqrt(n2)
        np.divide(u, f, out=f)
        f *= 2.0
        p0 = 1.0 - u * u
        px, py, pz = x * f, y * f, z * f
        xx, yy, zz = px * px, py * py, pz * pz
        k = 2.0 / (p0 * p0 + xx + yy + zz)
        qx, qy, qz = px * k, py * k, pz * k
        xyC, xzC, yzC = px * qy, px * qz, py * qz
        r0 = p0 * k
        xs, ys, zs = r0 * px, r0 * py, r0 * pz
        x, y, z = yy + zz, xx + zz, xx + yy
        x *= k
        y *= k
        z *= k
        # Straight into the (m, 9) output: strided writes into a block that is in cache.
        o = out[lo:hi].T
        np.subtract(1.0, x, out=o[0])
        np.subtract(xyC, zs, out=o[1])
        np.add(xzC, ys, out=o[2])
        np.add(xyC, zs, out=o[3])
        np.subtract(1.0, y, out=o[4])
        np.subtract(yzC, xs, out=o[5])
        np.subtract(xzC, ys, out=o[6])
        np.add(yzC, xs, out=o[7])
        np.subtract(1.0, z, out=o[8])
    return out.reshape(shape + (3, 3))


def axis_angle_to_matrix_one(w, theta):
    """Rodrigues' matrix (3, 3) of one unit axis w (3 floats) and angle theta, in plain floats.

    The same construction as :func:`axis_angle_to_matrix` (tan(theta / 4) and
    the matrix of the unnormalised quaternion), so a single rotation and a
    batch element agree to rounding.
    """
    u = math.tan(theta / 4)
    f = 2.0 * u
    p0 = 1.0 - u * u
    px, py, pz = w[0] * f, w[1] * f, w[2] * f
    xx, yy, zz = px * px, py * py, pz * pz
    k = 2.0 / (p0 * p0 + xx + yy + zz)
    xy, xz, yz = px * py * k, px * pz * k, py * pz * k
    r0 = p0 * k
    xs, ys, zs = r0 * px, r0 * py, r0 * pz
    return np.array([[1.0 - (yy + zz) * k, xy - zs, xz + ys],
                     [xy + zs, 1.0 - (xx + zz) * k, yz - xs],
                     [xz - ys, yz + xs, 1.0 - (xx + yy) * k]])


def axis_angle_to_quaternion(v, theta, shape):
    """``(cos(theta/2), w sin(theta/2))`` (..., 4) for validated finite axes v (..., 3) and angles theta.

    On blocks, from one tangent: with ``u = tan(theta / 4)``,
    ``cos(theta/2) = (1 - u^2) / (1 + u^2)`` and ``sin(theta/2) = 2 u / (1 + u^2)``
    (numpy's tan costs about as much as one of sin and cos), and
    ``w sin(theta/2) = v (2 u / ((1 + u^2) |v|))``: one pass over the angles
    scales the axis.
    """
    a = np.broadcast_to(v, shape + (3,)).reshape(-1, 3)
    t = np.broadcast_to(theta, shape).reshape(-1)
    m = t.size
    q = np.empty((m, 4))
    for lo in range(0, m, BLOCK):
        hi = min(lo + BLOCK, m)
        ab = a[lo:hi]
        with np.errstate(over="ignore", under="ignore"):  # caught by the range test below
            n2 = np.einsum("ij,ij->i", ab, ab)
        if not (1e-280 < float(n2.min()) and float(n2.max()) < 1e280):
            # An axis whose |a|^2 under- or overflows (or a zero axis): the whole batch takes the
            # scaled, checked path (so that an error counts the zero axes of the whole batch).
            a = np.broadcast_to(unit(v, "axis", 3), shape + (3,)).reshape(-1, 3)
            ab = a[lo:hi]
            n2 = np.einsum("ij,ij->i", ab, ab)
        u = np.tan(t[lo:hi] * 0.25)
        u2 = u * u
        k = 1.0 + u2
        np.divide(1.0 - u2, k, out=q[lo:hi, 0])
        k *= np.sqrt(n2)
        np.divide(u, k, out=k)
        k *= 2.0
        np.multiply(ab, k[:, None], out=q[lo:hi, 1:])
    return q.reshape(shape + (4,))


# ------------------------------------------------------------------------------- quaternions


def matrix_to_quaternion(R):
    """Shepperd's method on blocks of validated rotations R (..., 3, 3); unit q (..., 4) with q0 >= 0.

    Of ``4 q0^2 = 1 + tr R`` and ``4 qi^2 = 1 + 2 Rii - tr R`` the largest is
    picked per matrix (it is at least 1, so nothing divides by a small
    number) with ``np.choose``, and the other components come from sums and
    differences of off-diagonal entries; the picked row has an entry of at
    least 1 and none above 4 in size, so it is normalised with a plain
    square root.
    """
    shape = R.shape[:-2]
    e = R.reshape(-1, 9)  # a view for the usual C-contiguous input
    m = e.shape[0]
    out = np.empty((m, 4))
    for lo in range(0, m, BLOCK):
        hi = min(lo + BLOCK, m)
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = (e[lo:hi, j] for j in range(9))
        tr = r00 + r11 + r22
        # Row k of S = 4 q q^T is 4 q_k q.
        d1, d2, d3 = 1.0 + 2.0 * r00 - tr, 1.0 + 2.0 * r11 - tr, 1.0 + 2.0 * r22 - tr
        s01, s02, s03 = r21 - r12, r02 - r20, r10 - r01
        s12, s13, s23 = r01 + r10, r02 + r20, r12 + r21
        # The row with the largest diagonal entry (ties go to the first, as argmax does).
        k = np.argmax(np.stack([tr, r00, r11, r22]), axis=0)
        v0 = np.choose(k, (1.0 + tr, s01, s02, s03))
        v1 = np.choose(k, (s01, d1, s12, s13))
        v2 = np.choose(k, (s02, s12, d2, s23))
        v3 = np.choose(k, (s03, s13, s23, d3))
        n = np.sqrt(v0 * v0 + v1 * v1 + v2 * v2 + v3 * v3)
        np.negative(n, out=n, where=v0 < 0)  # q0 >= 0
        o = out[lo:hi].T
        np.divide(v0, n, out=o[0])
        np.divide(v1, n, out=o[1])
        np.divide(v2, n, out=o[2])
        np.divide(v3, n, out=o[3])
        if not v0.all():
            # Half turns (q0 == 0): the first nonzero component decides the sign.
            out[lo:hi] = canonical(out[lo:hi])
        else:
            out[lo:hi] += 0.0  # -0.0 -> +0.0, as canonical does
    return out.reshape(shape + (4,))


def matrix_to_quaternion_one(r):
    """Shepperd's method for one rotation given as nested lists; the canonical unit q as 4 floats."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = r
    tr = r00 + r11 + r22
    rows = (
        (1.0 + tr, r21 - r12, r02 - r20, r10 - r01),
        (r21 - r12, 1.0 + 2.0 * r00 - tr, r01 + r10, r02 + r20),
        (r02 - r20, r01 + r10, 1.0 + 2.0 * r11 - tr, r12 + r21),
        (r10 - r01, r02 + r20, r12 + r21, 1.0 + 2.0 * r22 - tr),
    )
    diag = (tr, r00, r11, r22)
    k = diag.index(max(diag))
    v = rows[k]
    n = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3])
    q = [x / n for x in v]
    lead = next((x for x in q if x != 0), 1.0)
    return [(-x if lead < 0 else x) + 0.0 for x in q]


def quaternion_to_axis_angle_one(q):
    """Axis (3 floats) and angle in [0, pi] of one unit quaternion (4 floats)."""
    lead = next((x for x in q if x != 0), 1.0)
    if lead < 0:
        q = [-x for x in q]
    q0, v = q[0], q[1:]
    big = max(abs(x) for x in v)
    if big == 0:
        return [1.0, 0.0, 0.0], 2.0 * math.atan2(0.0, q0)
    u = [x / big for x in v]
    un = math.hypot(*u)
    return [x / un + 0.0 for x in u], 2.0 * math.atan2(math.hypot(*v), q0)


# -------------------------------------------------------------------------------- Euler angles


def euler_to_matrix_one(omega, phi, kappa):
    """``Rx(omega) Ry(phi) Rz(kappa)`` (3, 3) written out, in plain floats."""
    cw, sw = math.cos(omega), math.sin(omega)
    cp, sp = math.cos(phi), math.sin(phi)
    ck, sk = math.cos(kappa), math.sin(kappa)
    return np.array([[cp * ck, cp * sk, -sp],
                     [-cw * sk + sw * sp * ck, cw * ck + sw * sp * sk, sw * cp],
                     [sw * sk + cw * sp * ck, -sw * ck + cw * sp * sk, cw * cp]])


def matrix_to_euler_one(r, gimbal_tol):
    """(omega, phi, kappa, locked) of one rotation given as nested lists; see rotations.matrix_to_euler."""
    cos_phi = math.hypot(r[0][0], r[0][1])
    locked = cos_phi < gimbal_tol
    kappa = 0.0 if locked else math.atan2(r[0][1], r[0][0])
    phi = math.atan2(-r[0][2], cos_phi)
    # M = R Rz(kappa)^T = Rx(omega) Ry(phi); its column 1 is (0, cw, -sw).
    ck, sk = math.cos(kappa), math.sin(kappa)
    omega = math.atan2(-(r[2][1] * ck - r[2][0] * sk), r[1][1] * ck - r[1][0] * sk)
    return _wrap_pi(omega), phi + 0.0, _wrap_pi(kappa), locked


def _wrap_pi(a):
    """atan2 output from [-pi, pi] into (-pi, pi]; -0.0 into 0.0."""
    return math.pi if a <= -math.pi else a + 0.0


def slerp_one(a, b, t, nlerp_angle):
    """Slerp of two unit quaternions a, b (4 floats each) at t, as rotations.slerp computes it (plain floats)."""
    if sum(x * y for x, y in zip(a, b)) < 0:
        b = [-x for x in b]
    angle = 2.0 * math.atan2(math.hypot(*(x - y for x, y in zip(a, b))), math.hypot(*(x + y for x, y in zip(a, b))))
    if angle < nlerp_angle:
        wa, wb = 1.0 - t, t
    else:
        s = math.sin(angle)
        wa, wb = math.sin((1.0 - t) * angle) / s, math.sin(t * angle) / s
    out = [wa * x + wb * y for x, y in zip(a, b)]
    n = math.hypot(*out)
    return np.array([x / n for x in out])
