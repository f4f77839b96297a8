"""Input checks shared by every module.

Each function either returns a clean float array or raises a ValueError that
names the argument, what was expected and what was received. Checking once at
the public boundary keeps the numeric code free of defensive branches.

The first part checks plain values (numbers, arrays, points, flags); the later
parts check what several chapters share: rotations and poses, the intrinsic and
projection matrices, batches of points and values that broadcast together,
conics, and grey-level images. A check that only one module needs stays in that
module.

What counts as numeric: real numbers of any numpy integer or float dtype,
nested lists of them, and object arrays of real numbers (e.g. sympy numbers).
Booleans, complex numbers, strings and None are rejected rather than
converted: ``True`` read as 1.0, ``"2"`` read as 2.0 or ``1 + 1j`` losing its
imaginary part would each be a silent wrong answer.
"""

import math
import numbers

import numpy as np

#: Tolerance used to decide whether a matrix is a rotation (orthonormal, det +1).
ROTATION_ATOL = 1e-6

#: Tolerance for the structural entries of an intrinsic matrix: absolute for the last row
#: (0, 0, 1), relative to max(|f sx|, |f sy|) for W[1, 0]; also the tolerance of the
#: structural zeros in the last row of a non-perspective projection matrix, relative to p34.
INTRINSIC_RTOL = 1e-12

#: Relative size at or below which a matrix counts as rank deficient: a determinant over the
#: product of the row norms of its matrix (1 for orthogonal rows, 0 for dependent ones, about
#: 1e-16 from rounding alone). :func:`as_camera_matrix` applies it to the largest 3x3 minor of P
#: after scaling its rows and last column to unit size; the decomposition of P and its centre, to
#: the left 3x3 block (:func:`camtheory._numeric.relative_determinant`).
RANK_RTOL = 1e-13

#: The smallest normal float64.
_TINY = float(np.finfo(float).tiny)

#: Largest relative asymmetry accepted in a conic matrix (rounding noise is symmetrised away).
SYMMETRY_RTOL = 1e-9


def _describe(a):
    """A short description of a rejected input for error messages (never a whole array's repr)."""
    if a is None:
        return "None"
    if isinstance(a, np.ndarray):
        return f"an array of dtype {a.dtype} and shape {a.shape}"
    text = repr(a)
    return f"{type(a).__name__} {text[:60] + '...' if len(text) > 60 else text}"


def _bad_element(x):
    """True for an element of an object array that must not be read as a real number."""
    if x is None or isinstance(x, (bool, np.bool_, str, bytes)):
        return True
    # Complex numbers (Python's, numpy's) that are not also real.
    return isinstance(x, numbers.Complex) and not isinstance(x, numbers.Real)


def as_float_array(a, name, allow_bool=False):
    """Return `a` as a float64 ndarray, or raise ValueError if it is not real numeric.

    Parameters
    ----------
    a : array_like
        Real numbers: numpy integer or float arrays (any memory layout,
        read-only included), nested lists, scalars, or object arrays of real
        numbers.
    name : str
        Argument name used in error messages.
    allow_bool : bool
        Accept boolean arrays as 0.0 and 1.0 (for images, where a binary
        mask is a legitimate grey-level image). Off by default.

    Returns
    -------
    ndarray of float64
        `a` itself when it already is one (no copy).

    Raises
    ------
    ValueError
        For None, strings, complex values, booleans (unless `allow_bool`),
        ragged nested lists and anything else that is not real numbers.
    """
    if type(a) is np.ndarray and a.dtype == np.float64:  # already one: nothing to convert or refuse
        return a
    if type(a) is float:  # one angle, one scale: the common scalar
        return np.array(a)
    expected = f"{name} must be numeric (real numbers)"
    if a is None:
        raise ValueError(f"{expected}, got None")
    try:
        raw = np.asarray(a)
    except (TypeError, ValueError) as exc:  # e.g. ragged nested lists
        raise ValueError(f"{expected}, got {_describe(a)}") from exc
    kind = raw.dtype.kind
    if kind == "b" and not allow_bool:
        raise ValueError(f"{expected}, got booleans (dtype bool); convert explicitly if 0 and 1 are meant")
    if kind == "c":
        raise ValueError(f"{expected}, got complex values (dtype {raw.dtype})")
    if kind in "USa":
        raise ValueError(f"{expected}, got text (dtype {raw.dtype}); convert numbers explicitly")
    if kind not in "biufO":
        raise ValueError(f"{expected}, got dtype {raw.dtype}")
    if kind == "O":
        bad = [x for x in raw.flat if _bad_element(x)]
        if bad:
            raise ValueError(f"{expected}, got an element {_describe(bad[0])}")
    try:
        return np.asarray(raw, dtype=float)
    except (TypeError, ValueError, OverflowError) as exc:  # objects float() cannot read
        raise ValueError(f"{expected}, got {_describe(a)}") from exc


def check_finite(arr, name):
    """Raise ValueError if `arr` holds NaN or infinity."""
    # A NaN or an infinity makes the sum non-finite: one reduction and no boolean temporary in
    # the common case. (A non-finite sum of finite entries, an overflow, goes to the exact test.)
    if type(arr) is np.ndarray and arr.dtype == np.float64 and math.isfinite(arr if arr.ndim == 0 else arr.sum()):
        return arr
    if not np.all(np.isfinite(arr)):
        bad = int(np.size(arr) - np.count_nonzero(np.isfinite(arr)))
        raise ValueError(f"{name} must be finite, got {bad} NaN or infinite value(s)")
    return arr


def check_result(arr, name, what):
    """Raise ValueError if a result computed from finite input overflowed to inf or NaN.

    Parameters
    ----------
    arr : ndarray
        The result.
    name : str
        The argument whose magnitude is to blame, for the message.
    what : str
        What was computed, e.g. ``"the projection"``.
    """
    if type(arr) is np.ndarray and arr.dtype == np.float64 and arr.size > 4096:
        with np.errstate(over="ignore", invalid="ignore"):  # (inf - inf in the sum: the exact test below)
            if math.isfinite(arr.sum()):  # a NaN or an infinity makes the sum non-finite: one pass, no temporary
                return arr
    if not np.isfinite(arr).all():
        raise ValueError(
            f"{name} must be small enough for {what} to fit in float64, got a result that "
            f"overflows (inf or NaN) in {int(np.size(arr) - np.count_nonzero(np.isfinite(arr)))} entries"
        )
    return arr


def as_array(a, name, tail, allow_batch=True):
    """Return `a` as a finite float array whose trailing shape is `tail`.

    Parameters
    ----------
    a : array_like
        The input.
    name : str
        Argument name used in error messages.
    tail : tuple of int
        Required trailing shape, e.g. ``(3,)`` for points or ``(3, 3)`` for matrices.
    allow_batch : bool
        If False, the shape must be exactly `tail`. If True, any leading
        (batch) shape is accepted, empty ones included.
    """
    arr = as_float_array(a, name)
    tail = tuple(tail)
    ok = arr.shape[arr.ndim - len(tail):] == tail if arr.ndim >= len(tail) else False
    if not allow_batch:
        ok = arr.shape == tail
    if not ok:
        want = f"{tail}" if not allow_batch else f"(..., {', '.join(map(str, tail))})"
        raise ValueError(f"{name} must have shape {want}, got shape {arr.shape}")
    return check_finite(arr, name)


def as_points(X, name="X", dim=3, allow_empty=False, finite=True):
    """Return points as a finite (N, dim) float array.

    A single point of shape ``(dim,)`` is accepted and returned as ``(1, dim)``.

    Parameters
    ----------
    X : array_like, shape (N, dim) or (dim,)
        The points.
    name : str
        Argument name used in error messages.
    dim : int
        Number of coordinates per point.
    allow_empty : bool
        If False (the default), N = 0 raises ValueError: projecting no points
        is almost always a caller's mistake upstream. True for the few
        callers to which an empty set is a legitimate answer (no corners
        detected in an image).
    finite : bool
        If False, NaN and infinity are let through, for a caller that finds
        them on its way (a projection's bound ``max |X|`` is NaN or infinite
        exactly then) and calls :func:`check_finite` for the same error.
    """
    if type(X) is np.ndarray and X.dtype == np.float64 and X.ndim == 2 and X.shape[1] == dim and len(X):
        # The common case, a float64 array of points: nothing to convert.
        return check_finite(X, name) if finite else X
    arr = as_float_array(X, name)
    if arr.ndim == 1 and arr.shape == (dim,):
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != dim:
        raise ValueError(f"{name} must have shape (N, {dim}) or ({dim},), got shape {arr.shape}")
    if not allow_empty and len(arr) == 0:
        raise ValueError(f"{name} must hold at least one point, shape (N, {dim}) with N >= 1, got shape {arr.shape}")
    return check_finite(arr, name) if finite else arr


def as_scalar(x, name, nonzero=False, positive=False):
    """Return `x` as a finite Python float, optionally required to be nonzero or positive."""
    if type(x) is float or (type(x) is int and -(2**53) <= x <= 2**53):
        # Plain Python numbers (bool is a subclass of int, not int itself): no array needed.
        val = float(x)
        if not math.isfinite(val):
            raise ValueError(f"{name} must be finite, got 1 NaN or infinite value(s)")
        if positive and not val > 0:
            raise ValueError(f"{name} must be positive, got {val}")
        if nonzero and val == 0:
            raise ValueError(f"{name} must be nonzero, got {val}")
        return val
    arr = as_float_array(x, name)
    if arr.shape != ():
        raise ValueError(f"{name} must be a scalar, got shape {arr.shape}")
    check_finite(arr, name)
    val = float(arr)
    if positive and not val > 0:
        raise ValueError(f"{name} must be positive, got {val}")
    if nonzero and val == 0:
        raise ValueError(f"{name} must be nonzero, got {val}")
    return val


def as_flag(x, name):
    """Return `x` as a Python bool; only True, False and numpy booleans are accepted.

    A string such as ``"no"`` is truthy, so accepting any object would turn
    ``return_mask="no"`` into a request for the mask.
    """
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    raise ValueError(f"{name} must be True or False, got {_describe(x)}")


def rotation_error(R):
    """Return (orthonormality error, determinant) of a batch of 3x3 matrices."""
    R = np.asarray(R, dtype=float)
    # e[i, j] is entry (i, j) of every matrix: a number for one matrix, a contiguous row over the
    # batch otherwise (one transposing copy). The Gram entries and the determinant are then a few
    # dozen streaming operations, instead of a stacked matmul and one LAPACK LU per matrix.
    e = R if R.ndim == 2 else np.ascontiguousarray(np.moveaxis(R, (-2, -1), (0, 1)))
    gram_minus_identity = [e[0, j] * e[0, k] + e[1, j] * e[1, k] + e[2, j] * e[2, k] - (j == k)
                           for j in range(3) for k in range(j, 3)]
    err = np.abs(gram_minus_identity).max(axis=0)
    det = (e[0, 0] * (e[1, 1] * e[2, 2] - e[1, 2] * e[2, 1])
           - e[0, 1] * (e[1, 0] * e[2, 2] - e[1, 2] * e[2, 0])
           + e[0, 2] * (e[1, 0] * e[2, 1] - e[1, 1] * e[2, 0]))
    return err, det


def as_rotation(R, name="R", atol=ROTATION_ATOL, allow_batch=True):
    """Return `R` as a finite float array of rotation matrices, shape (..., 3, 3).

    Raises ValueError if any matrix is not orthonormal to within `atol`
    (largest entry of ``|R^T R - I|``) or has determinant -1 (a reflection).
    The matrix is not silently orthogonalised.
    """
    R = as_array(R, name, (3, 3), allow_batch=allow_batch)
    # Entries of a rotation are at most 1 in size; larger ones are refused before R^T R, which
    # would overflow (to inf, or to NaN, which compares False with any tolerance).
    big = float(np.abs(R).max(initial=0.0))
    if big > 2.0:
        raise ValueError(
            f"{name} must be orthonormal (R^T R = I to within {atol:g}), got an entry of size {big:.3g} (> 1)"
        )
    err, det = rotation_error(R)
    if not np.all(err <= atol):
        raise ValueError(
            f"{name} must be orthonormal (R^T R = I to within {atol:g}), "
            f"got a deviation of {float(np.max(err)):.3g}"
        )
    if np.any(det < 0):
        raise ValueError(f"{name} must have determinant +1 (a rotation), got determinant {float(np.min(det)):.6g} (a reflection)")
    return R


def as_unit_vectors(v, name, length):
    """`v`, shape (..., length), finite and nonzero, scaled to unit length; ValueError naming `name` for a zero vector.

    Each vector is divided by its largest component first, so that axes of
    size 1e-300 or 1e300 normalise without underflow or overflow.
    """
    v = as_array(v, name, (length,))
    if v.ndim == 1:  # one vector: its length as a number, where it has every bit (the batch's range below)
        n = math.hypot(*v.tolist())
        if 1e-140 < n < 1e140:
            return v / n
    n2 = np.einsum("...i,...i->...", v, v)
    if v.size and 1e-280 < n2.min() and n2.max() < 1e280:  # the squares neither underflow nor overflow
        return v / np.sqrt(n2)[..., None]
    big = np.abs(v).max(axis=-1, keepdims=True)
    zero = big[..., 0] == 0
    if np.any(zero):
        where = "" if v.ndim == 1 else f" ({int(np.count_nonzero(zero))} of {zero.size} in the batch)"
        raise ValueError(f"{name} must be a nonzero vector of length {length}, got the zero vector{where}")
    u = v / big
    return u / np.sqrt(np.einsum("...i,...i->...", u, u))[..., None]


def broadcast_shapes(shapes, what="shapes"):
    """Broadcast the named shapes (a dict name -> shape), or raise ValueError naming the arguments.

    `what` says which shapes broadcast, e.g. ``"leading shapes"`` when the
    trailing axes hold matrices or vectors.
    """
    first, *others = shapes.values()
    if all(shape == first for shape in others):  # the common case, one rotation or batches alike
        return tuple(first)
    try:
        return np.broadcast_shapes(*shapes.values())
    except ValueError:
        names = list(shapes)
        joined = names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]
        got = ", ".join(f"{k} {v}" for k, v in shapes.items())
        raise ValueError(f"{joined} must have broadcastable {what}, got {got}") from None


# ----------------------------------------------------------------- poses and camera matrices


def as_translation(T, name="T"):
    """A translation ``(tx, ty, tz)``: a finite array of shape (3,)."""
    return as_array(T, name, (3,), allow_batch=False)


def as_pose(R, T):
    """The pose ``(R, T)`` of eq. 1: one rotation matrix and one translation."""
    return as_rotation(R, "R", allow_batch=False), as_translation(T)


def as_interior(f, sx, sy, c0, r0):
    """The interior parameters of eq. 7, ``(f, sx, sy, c0, r0)`` as floats.

    f, sx and sy must be nonzero (``det W = f^2 sx sy``), and the diagonal
    ``f sx``, ``f sy`` of W finite and nonzero in float64 (``f = sx = 1e200``
    would overflow, ``1e-200`` underflow to a singular W).
    """
    f, sx, sy = (as_scalar(value, name) for value, name in ((f, "f"), (sx, "sx"), (sy, "sy")))
    for name, value in (("f", f), ("sx", sx), ("sy", sy)):
        if value == 0:
            raise ValueError(f"{name} must be nonzero: det W = f^2 sx sy would be 0, got {name} = 0")
    c0, r0 = as_scalar(c0, "c0"), as_scalar(r0, "r0")
    for name, value in (("sx", sx), ("sy", sy)):
        if not math.isfinite(f * value) or f * value == 0:
            raise ValueError(
                f"f and {name} must have a product f {name} (an entry of W) that is finite and nonzero in "
                f"float64, got f = {f:g}, {name} = {value:g}, f {name} = {f * value:g}"
            )
    return f, sx, sy, c0, r0


def as_intrinsic(W, name="W"):
    """Return W as a (3, 3) float array of the form [[a, skew, c0], [0, b, r0], [0, 0, 1]], a and b nonzero."""
    W = as_array(W, name, (3, 3), allow_batch=False)
    # The last row (0, 0, 1) maps a camera point to its depth: it is dimensionless, so its
    # tolerance is absolute; W[1, 0] is compared with the pixel scales f sx, f sy. (A tolerance
    # relative to max|W| used to let W[2, 2] = 1.5 through once f sx was 1e13.)
    row_error = float(np.abs(W[2] - [0.0, 0.0, 1.0]).max())
    lower_error = abs(float(W[1, 0])) / max(abs(float(W[0, 0])), abs(float(W[1, 1])), _TINY)
    if row_error > INTRINSIC_RTOL or lower_error > INTRINSIC_RTOL:
        raise ValueError(
            f"{name} must be an intrinsic matrix [[f sx, skew, c0], [0, f sy, r0], [0, 0, 1]], "
            f"got {W.tolist()}"
        )
    for (i, j), what in (((0, 0), "f sx"), ((1, 1), "f sy")):
        if W[i, j] == 0:
            raise ValueError(f"{name} is singular: {name}[{i}, {j}] = {what} must be nonzero, got 0")
    return W


def positive_depth(value, name, quantity=None):
    """Check that a reference depth is positive; `quantity` is how it follows from argument `name`."""
    if not value > 0:
        if quantity is None:
            raise ValueError(f"{name} must be positive (a depth in front of the camera), got {name} = {value:.6g}")
        raise ValueError(f"{name} must lie in front of the camera ({quantity} > 0), got {quantity} = {value:.6g}")
    return value


def as_projection_matrix(P, name="P"):
    """A 3x4 projection matrix: a finite array of shape (3, 4)."""
    return as_array(P, name, (3, 4), allow_batch=False)


#: The columns of the four 3x3 minors of a 3x4 matrix.
_MINOR_COLUMNS = np.array([(1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2)])


def as_camera_matrix(P, name="P"):
    """A projection matrix that is a camera: finite, shape (3, 4), a nonzero last row and rank 3.

    A rank-2 P sends all of space onto one image line, a rank-1 P onto one
    pixel; a zero last row gives every point the depth 0. P has rank 3
    exactly when one of its four 3x3 minors is nonzero.
    """
    P = as_projection_matrix(P, name)
    if not P[2].any():
        raise ValueError(f"{name} must have a nonzero last row (it gives the depth lambda of every point), "
                         f"got {P[2].tolist()}")
    rows = np.abs(P).max(axis=1)
    if not rows.all():
        raise ValueError(f"{name} must have rank 3 (a camera), got a zero row {int(np.argmin(rows))}")
    # The rank does not change when rows (pixel units) or the last column (the unit of X) are
    # scaled: equilibrate both, so that a large translation does not pass for a small minor.
    B = P / rows[:, None]
    left, last = float(np.abs(B[:, :3]).max()), float(np.abs(B[:, 3]).max())
    if left == 0:
        raise ValueError(f"{name} must have rank 3 (a camera), got a zero left 3x3 block (rank 1)")
    if last > 0:
        B[:, 3] *= left / last
    B /= np.abs(B).max(axis=1, keepdims=True)
    minors = np.linalg.det(np.moveaxis(B[:, _MINOR_COLUMNS], 1, 0))  # the four 3x3 minors
    # Hadamard: no minor exceeds the product of the row norms; rounding alone leaves about 1e-16 of it.
    relative = float(np.abs(minors).max()) / float(np.prod(np.sqrt(np.einsum("ij,ij->i", B, B))))
    if relative <= RANK_RTOL:
        raise ValueError(
            f"{name} must have rank 3 (a camera), got a matrix whose 3x3 minors all vanish "
            f"(largest {relative:.3g} of the Hadamard bound, after scaling its rows and last column)"
        )
    return P


def as_affine_projection_matrix(P, name="P"):
    """Return P as a (3, 4) array with last row (0, 0, 0, p34), p34 nonzero."""
    P = as_projection_matrix(P, name)
    # Relative to p34, the constant depth, not to max|P|: pixel scales of 1e10 in the first rows
    # used to let a depth row (1e-3, 0, 0, 10) pass, and its x-dependence was silently dropped.
    if P[2, 3] == 0 or np.any(np.abs(P[2, :3]) > INTRINSIC_RTOL * abs(float(P[2, 3]))):
        raise ValueError(
            f"{name} must be a non-perspective projection matrix with last row (0, 0, 0, p34), "
            f"p34 nonzero, got last row {P[2].tolist()}"
        )
    return P


# ----------------------------------------------------------------- batches of points and values (chapter 7)


def broadcast_arrays(arrays, names):
    """Broadcast `arrays` together (their batch axes; the coordinate axes already agree)."""
    shape = broadcast_shapes({n: a.shape for n, a in zip(names, arrays)})
    return [np.broadcast_to(a, shape) for a in arrays]


def as_point_arrays(arrays, names, dims):
    """Return finite float point arrays of one common dimension in `dims`, broadcast together."""
    out = []
    for a, name in zip(arrays, names):
        arr = as_float_array(a, name)
        if arr.ndim < 1 or arr.shape[-1] not in dims:
            want = " or ".join(f"(..., {d})" for d in dims)
            raise ValueError(f"{name} must have shape {want}, got shape {arr.shape}")
        out.append(check_finite(arr, name))
    dim_set = {a.shape[-1] for a in out}
    if len(dim_set) > 1:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in zip(names, out))
        raise ValueError(f"{', '.join(names)} must all be points of the same dimension, got {shapes}")
    return broadcast_arrays(out, names)


def as_value_arrays(arrays, names):
    """Return finite float arrays of any shapes that broadcast together (coordinates, angles)."""
    return broadcast_arrays([check_finite(as_float_array(a, n), n) for a, n in zip(arrays, names)], names)


def as_conic(C, name):
    """A nonzero symmetric 3x3 conic matrix (rounding asymmetry removed)."""
    C = as_array(C, name, (3, 3), allow_batch=False)
    size = np.abs(C).max()
    if size == 0:
        raise ValueError(f"{name} must be a nonzero 3x3 matrix, got all zeros")
    asym = np.abs(C - C.T).max() / size
    if asym > SYMMETRY_RTOL:
        raise ValueError(f"{name} must be symmetric, got a relative asymmetry of {asym:.3g}")
    return 0.5 * (C + C.T)


# ----------------------------------------------------------------- images (camtheory.images)


def as_positive_int(value, name):
    """A positive integer (a count of pixels, texels or squares); booleans are refused."""
    # Text, None, arrays and complex numbers are refused here too, not left to float() to trip over.
    number = isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))
    if not (number and math.isfinite(value) and float(value).is_integer() and value >= 1):
        raise ValueError(f"{name} must be a positive integer, got {_describe(value)}")
    return int(value)


def as_image(image, name="image"):
    """A finite, non-empty, non-constant 2-D float image."""
    img = as_float_array(image, name)
    if img.ndim != 2:
        raise ValueError(f"{name} must be a 2-D grey-level array (rows, cols), got shape {img.shape}")
    if img.size == 0:
        raise ValueError(f"{name} must not be empty, got shape {img.shape}")
    check_finite(img, name)
    if img.max() == img.min():
        raise ValueError(f"{name} is blank (every pixel equals {img.flat[0]:.6g}): there is nothing to detect")
    return img
