"""Chapter 9: the finite camera ``P = W R [I | -C]``, and what P does to lines, conics and quadrics.

The camera of chapter 3 has ``P = W [R T]``. Writing the translation through
the centre C of the camera (``T = -R C``, since ``R C + T = 0``) gives the
form of Hartley and Zisserman, ``P = K R [I | -C]``, whose calibration
matrix K is our W. A general W has a fifth interior parameter, the **skew**
``W[0, 1]`` (pixel axes that are not perpendicular); any 3x4 matrix whose
left block ``M = P[:, :3]`` is invertible is such a camera
(:func:`camtheory.camera.decompose_projection_matrix` recovers it).

Reading the geometry off P, with rows ``p1, p2, p3`` and ``m3 = P[2, :3]``:

* the **principal plane** ``p3 . (X, 1) = 0``: the points of zero depth,
  the plane through C parallel to the image (:func:`principal_plane`);
* the **principal axis** ``det(M) m3``: the optical axis, pointing to the
  front of the camera whatever the sign of P (:func:`principal_axis`), and
  its image, the **principal point** ``M m3`` (:func:`principal_point`);
* the **depth** of a point, ``depth(X; P) = sign(det M) w / |m3|`` for
  ``P (X, 1) = w (c, r, 1)`` (:func:`depth`): the distance in front of the
  principal plane, the same for P and any multiple ``k P``.

P maps points to points; read backwards (``P^T``), it maps image lines and
conics to what projects onto them: a line ``l`` to the plane ``P^T l``
through the centre (:func:`back_project_line`), a conic C to the cone
``P^T C P`` with its vertex at the centre (:func:`back_project_conic`); and
the outline of a quadric Q is the conic whose dual is ``P Q* P^T``
(:func:`quadric_outline`). The **image of the absolute conic**
``omega = W^-T W^-1`` (:func:`image_of_absolute_conic`) depends on W alone:
it measures the angle between the rays of two pixels (:func:`ray_angle`),
and chapter 8's Zhang constraints are linear equations in it
(:func:`intrinsics_from_absolute_conic` recovers W).
"""

import numpy as np

from camtheory._numeric import relative_determinant
from camtheory._validate import (
    RANK_RTOL,
    SYMMETRY_RTOL,
    as_array,
    as_camera_matrix,
    as_conic,
    as_intrinsic,
    as_points,
    as_rotation,
    as_scalar,
    as_translation,
    as_value_arrays,
    check_result,
)

__all__ = [
    "calibration_matrix",
    "finite_camera",
    "principal_plane",
    "principal_axis",
    "principal_point",
    "depth",
    "field_of_view",
    "focal_length_for_field_of_view",
    "back_project_line",
    "back_project_conic",
    "sphere_quadric",
    "quadric_outline",
    "image_of_absolute_conic",
    "intrinsics_from_absolute_conic",
    "ray_angle",
]


def calibration_matrix(fsx, fsy, c0, r0, skew=0.0):
    """The intrinsic matrix of a finite camera, with a skew: ``[[f sx, skew, c0], [0, f sy, r0], [0, 0, 1]]``.

    Parameters
    ----------
    fsx, fsy : float
        ``f sx`` and ``f sy``: the focal length in column and row pixels, nonzero.
    c0, r0 : float
        The principal point, pixels.
    skew : float
        ``W[0, 1]``; zero for pixel axes at right angles (every camera of the
        earlier chapters).

    Returns
    -------
    W : ndarray, shape (3, 3)
    """
    fsx, fsy = as_scalar(fsx, "fsx", nonzero=True), as_scalar(fsy, "fsy", nonzero=True)
    c0, r0, skew = as_scalar(c0, "c0"), as_scalar(r0, "r0"), as_scalar(skew, "skew")
    return np.array([[fsx, skew, c0], [0.0, fsy, r0], [0.0, 0.0, 1.0]])


def finite_camera(W, R, C):
    """The projection matrix ``P = W R [I | -C]`` of a camera with centre C.

    Parameters
    ----------
    W : array_like, shape (3, 3)
        Intrinsic matrix (a skew allowed).
    R : array_like, shape (3, 3)
        Rotation of the object frame relative to the camera frame (eq. 1).
    C : array_like, shape (3,)
        Centre of the camera in the object frame.

    Returns
    -------
    P : ndarray, shape (3, 4)
        ``W [R T]`` with ``T = -R C``: the object origin seen from the camera.
    """
    W = as_intrinsic(W)
    R = as_rotation(R, "R", allow_batch=False)
    C = as_translation(C, "C")
    return check_result(W @ R @ np.column_stack([np.eye(3), -C]), "C", "P = W R [I | -C]")


def _finite(P):
    """A checked P whose left block M is invertible, scaled to unit size (P and k P are one camera)."""
    P = as_camera_matrix(P)
    P = P / np.abs(P).max()
    if not relative_determinant(P[:, :3]) > RANK_RTOL:
        raise ValueError(
            "P must be a finite camera, with an invertible left 3x3 block M (an affine camera has its centre at "
            f"infinity and no principal plane of its own), got |det M| = {relative_determinant(P[:, :3]):.3g} of "
            "the product of its row norms"
        )
    return P


def _front(P):
    """``sign(det M) / |m3|``: the factor that turns the last row of P into the depth."""
    return np.sign(np.linalg.det(P[:, :3])) / np.linalg.norm(P[2, :3])


def principal_plane(P):
    """The principal plane of P, scaled so that ``plane . (X, 1)`` is the depth of X.

    The last row ``p3`` of P gives ``w`` of ``P (X, 1) = w (c, r, 1)``; the
    points with ``w = 0`` have no image: they form the plane through the
    centre parallel to the image plane.

    Parameters
    ----------
    P : array_like, shape (3, 4)
        A finite camera (left block invertible).

    Returns
    -------
    ndarray, shape (4,)
        ``sign(det M) p3 / |m3|``; its first three entries are the unit
        principal axis.
    """
    P = _finite(P)
    return P[2] * _front(P)


def principal_axis(P):
    """The direction of the optical axis, towards the front of the camera: ``det(M) m3`` made unit.

    ``m3`` alone points forward for ``P = W [R T]`` (it is r3) but backward
    for ``-P``, the same camera; ``det(-M) = -det M`` turns it round again.

    Parameters
    ----------
    P : array_like, shape (3, 4)
        A finite camera.

    Returns
    -------
    ndarray, shape (3,)
        Unit vector in the object frame.
    """
    return principal_plane(P)[:3]


def principal_point(P):
    """The image of the principal axis: ``x0 = M m3``, in pixels.

    For ``P = W [R T]``, ``M m3 = W R r3^T = W e3 = (c0, r0, 1)``.

    Parameters
    ----------
    P : array_like, shape (3, 4)
        A finite camera.

    Returns
    -------
    ndarray, shape (2,)
        ``(c0, r0)``.
    """
    P = _finite(P)
    x0 = P[:, :3] @ P[2, :3]
    return x0[:2] / x0[2]


def depth(P, X):
    """The depth of points in front of the camera: ``depth(X; P) = sign(det M) w / |m3|``, ``P (X, 1) = w (c, r, 1)``.

    It is the signed distance of X from the principal plane, positive in
    front: for ``P = W [R T]`` it is ``zc`` (eq. 11), and it does not change
    when P is multiplied by any nonzero number, negative ones included (w
    alone changes sign with P).

    Parameters
    ----------
    P : array_like, shape (3, 4)
        A finite camera.
    X : array_like, shape (N, 3) or (3,)
        Object points.

    Returns
    -------
    ndarray, shape (N,)
    """
    X = as_points(X, "X")
    plane = principal_plane(P)
    return check_result(X @ plane[:3] + plane[3], "X", "the depth")


def field_of_view(focal, size):
    """The angle a sensor sees: ``2 atan(size / (2 focal))``, for the principal point at the sensor's centre.

    Parameters
    ----------
    focal : float or array_like
        The focal length in pixels (``f sx`` for the width, ``f sy`` for the
        height), or f in the units of `size`; positive.
    size : float or array_like
        The sensor's width or height, pixels (or the units of `focal`),
        positive; broadcast against `focal`.

    Returns
    -------
    float or ndarray
        Radians, in (0, pi).
    """
    focal, size = as_value_arrays([focal, size], ["focal", "size"])
    for name, value in (("focal", focal), ("size", size)):
        if not np.all(value > 0):
            raise ValueError(f"{name} must be positive, got {float(value.min()):g}")
    angle = 2.0 * np.arctan2(size, 2.0 * focal)
    return float(angle) if angle.ndim == 0 else angle


def focal_length_for_field_of_view(fov, size):
    """The focal length that gives a field of view: ``size / (2 tan(fov / 2))``, the inverse of :func:`field_of_view`.

    Parameters
    ----------
    fov : float or array_like
        Radians, in (0, pi).
    size : float or array_like
        Sensor width or height, positive; broadcast against `fov`.

    Returns
    -------
    float or ndarray
        In the units of `size` (pixels for a size in pixels).
    """
    fov, size = as_value_arrays([fov, size], ["fov", "size"])
    if not np.all((fov > 0) & (fov < np.pi)):
        raise ValueError(f"fov must lie in (0, pi) radians, got {float(fov.flat[np.argmax(~((fov > 0) & (fov < np.pi)))]):g}")
    if not np.all(size > 0):
        raise ValueError(f"size must be positive, got {float(size.min()):g}")
    focal = size / (2.0 * np.tan(fov / 2.0))
    return float(focal) if focal.ndim == 0 else focal


def _unit(v):
    """Rows scaled to unit length (the largest entry divided out first, against overflow)."""
    v = v / np.abs(v).max(axis=-1, keepdims=True)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def back_project_line(P, l):
    """The plane of object points that project onto an image line: ``pi = P^T l``.

    A point X lies on the plane exactly when its image ``x = P (X, 1)`` lies on
    l: ``pi . (X, 1) = l^T P (X, 1) = l . x``. The plane contains the centre
    (``P C = 0``), so it is the fan of the line's rays.

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix of rank 3 (then ``P^T l`` is never zero).
    l : array_like, shape (N, 3) or (3,)
        Homogeneous image lines, nonzero.

    Returns
    -------
    ndarray, shape (N, 4)
        Unit planes ``(n, d)``: ``n . X + d = 0``.
    """
    P = as_camera_matrix(P)
    l = as_points(l, "l", dim=3)
    if not np.all(np.abs(l).max(axis=1) > 0):
        raise ValueError(f"l must hold nonzero lines, got the zero vector at index {int(np.argmin(np.abs(l).max(axis=1)))}")
    return _unit(_unit(l) @ P)


def back_project_conic(P, C):
    """The cone of object points that project onto an image conic: ``Q_co = P^T C P``.

    ``(X, 1)^T P^T C P (X, 1) = x^T C x`` for ``x = P (X, 1)``: X lies on the
    cone exactly when its image lies on the conic. ``Q_co C_h = 0`` for the
    homogeneous centre ``C_h`` of P: the vertex of the cone is the camera's
    centre, and Q_co has rank 3 (at most).

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix of rank 3.
    C : array_like, shape (3, 3)
        Symmetric conic matrix (``x^T C x = 0``), nonzero.

    Returns
    -------
    Q : ndarray, shape (4, 4)
        Symmetric, unit Frobenius norm.
    """
    P = _unit_matrix(as_camera_matrix(P))
    C = as_conic(C, "C")
    Q = P.T @ _unit_matrix(C) @ P
    return _unit_matrix(0.5 * (Q + Q.T))


def _unit_matrix(A):
    """A divided by its Frobenius norm (after the largest entry, against overflow)."""
    A = A / np.abs(A).max()
    return A / np.linalg.norm(A)


def sphere_quadric(center, radius):
    """The quadric matrix of a sphere: ``(X, 1)^T Q (X, 1) = |X - center|^2 - radius^2``.

    Parameters
    ----------
    center : array_like, shape (3,)
    radius : float
        Positive.

    Returns
    -------
    Q : ndarray, shape (4, 4)
        ``[[I, -center], [-center^T, |center|^2 - radius^2]]``.
    """
    center = as_translation(center, "center")
    radius = as_scalar(radius, "radius", positive=True)
    Q = np.eye(4)
    Q[:3, 3] = Q[3, :3] = -center
    Q[3, 3] = center @ center - radius * radius
    return check_result(Q, "center", "the sphere's quadric")


def _as_quadric(Q):
    """A symmetric, invertible 4x4 quadric matrix at unit size."""
    Q = as_array(Q, "Q", (4, 4), allow_batch=False)
    size = float(np.abs(Q).max())
    if size == 0:
        raise ValueError("Q must be a nonzero symmetric 4x4 matrix, got all zeros")
    Q = Q / size
    asym = float(np.abs(Q - Q.T).max())
    if asym > SYMMETRY_RTOL:
        raise ValueError(f"Q must be symmetric, got a relative asymmetry of {asym:.3g}")
    Q = 0.5 * (Q + Q.T)
    rows = np.linalg.norm(Q, axis=1)
    if not abs(np.linalg.det(Q)) > RANK_RTOL * np.prod(rows):
        raise ValueError(
            "Q must be a non-degenerate quadric (invertible; a cone or a pair of planes has no dual quadric "
            f"Q^-1), got |det Q| = {abs(np.linalg.det(Q)):.3g} of the product of its row norms"
        )
    return Q


def quadric_outline(P, Q):
    """The outline of a quadric in the image: the conic C with dual ``C* = P Q* P^T``, ``Q* = Q^-1``.

    The rays from the centre that touch the quadric form a cone; it meets
    the image plane in the outline. In the dual (the tangent planes and
    tangent lines), that is one product: a line l touches the outline exactly
    when its plane ``P^T l`` touches the quadric, ``l^T P Q* P^T l = 0``.

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix of rank 3.
    Q : array_like, shape (4, 4)
        Symmetric, invertible quadric matrix (:func:`sphere_quadric`).

    Returns
    -------
    C : ndarray, shape (3, 3)
        The outline conic, ``(P Q^-1 P^T)^-1``, unit Frobenius norm.

    Raises
    ------
    ValueError
        For bad input; if the dual outline ``P Q^-1 P^T`` is singular (the
        centre lies on the quadric: its outline degenerates to a line).
    """
    P = _unit_matrix(as_camera_matrix(P))
    Q = _as_quadric(Q)
    dual = P @ np.linalg.solve(Q, P.T)
    dual = _unit_matrix(0.5 * (dual + dual.T))
    if not relative_determinant(dual) > RANK_RTOL:
        raise ValueError(
            "Q must not pass through the centre of P (its outline would degenerate to a line), got a singular "
            f"dual outline P Q^-1 P^T (|det| = {relative_determinant(dual):.3g} of the product of its row norms)"
        )
    C = np.linalg.inv(dual)
    return _unit_matrix(0.5 * (C + C.T))


def image_of_absolute_conic(W):
    """The image of the absolute conic, ``omega = W^-T W^-1``: the conic of W alone.

    ``x^T omega x = |W^-1 x|^2`` is the squared length of the ray of the
    pixel x in the camera frame, so omega measures angles between rays
    (:func:`ray_angle`) and does not depend on the pose. No real point lies
    on it (``x^T omega x > 0``). For ``W = diag(f sx, f sy, 1)`` shifted to
    ``(c0, r0)``, and a plane's homography ``H = (h1 h2 h3)``, Zhang's
    constraints read ``h1^T omega h2 = 0`` and ``h1^T omega h1 = h2^T omega h2``.

    Parameters
    ----------
    W : array_like, shape (3, 3)
        Intrinsic matrix (a skew allowed).

    Returns
    -------
    omega : ndarray, shape (3, 3)
        Symmetric and positive definite.
    """
    W = as_intrinsic(W)
    Winv = np.linalg.inv(W)
    omega = Winv.T @ Winv
    return 0.5 * (omega + omega.T)


def intrinsics_from_absolute_conic(omega):
    """W from the image of the absolute conic: ``omega = W^-T W^-1`` factored by Cholesky.

    ``omega = L L^T`` with L lower triangular and a positive diagonal gives
    ``W^-1 = L^T`` up to scale; W is upper triangular, scaled so that
    ``W[2, 2] = 1``, with a positive diagonal.

    Parameters
    ----------
    omega : array_like, shape (3, 3)
        Symmetric, positive definite (or negative definite: omega is defined
        up to scale, and its sign is fixed first), any scale.

    Returns
    -------
    W : ndarray, shape (3, 3)
    """
    omega = as_conic(omega, "omega")
    omega = omega * np.sign(omega[2, 2]) / np.abs(omega).max() if omega[2, 2] != 0 else omega
    try:
        L = np.linalg.cholesky(omega)
    except np.linalg.LinAlgError:
        raise ValueError(
            "omega must be definite (the image of the absolute conic has no real point), got eigenvalues "
            f"{np.linalg.eigvalsh(omega).round(6).tolist()}"
        ) from None
    W = np.linalg.inv(L.T)
    W = W / W[2, 2]
    W[1, 0] = W[2, 0] = W[2, 1] = 0.0
    return W


def ray_angle(W, p1, p2):
    """The angle between the rays of two pixels: ``cos theta = x1^T omega x2 / sqrt(x1^T omega x1 x2^T omega x2)``.

    With ``x = (c, r, 1)`` and ``omega = W^-T W^-1`` (:func:`image_of_absolute_conic`),
    ``x1^T omega x2 = d1 . d2`` for the rays ``d = W^-1 x``. Computed as
    ``atan2(|d1 x d2|, d1 . d2)``, the same angle, which stays accurate for
    rays a fraction of a pixel apart (arccos of a cosine near 1 would not).

    Parameters
    ----------
    W : array_like, shape (3, 3)
        Intrinsic matrix.
    p1, p2 : array_like, shape (N, 2) or (2,)
        Pixels; either may be a single pixel.

    Returns
    -------
    ndarray, shape (N,)
        Radians, in [0, pi).
    """
    W = as_intrinsic(W)
    p1, p2 = as_points(p1, "p1", dim=2), as_points(p2, "p2", dim=2)
    if len(p1) != len(p2) and 1 not in (len(p1), len(p2)):
        raise ValueError(f"p1 and p2 must hold as many pixels (or one), got {len(p1)} and {len(p2)}")
    Winv = np.linalg.inv(W)
    d1 = np.column_stack([p1, np.ones(len(p1))]) @ Winv.T
    d2 = np.column_stack([p2, np.ones(len(p2))]) @ Winv.T
    return np.arctan2(np.linalg.norm(np.cross(d1, d2), axis=1), np.sum(d1 * d2, axis=1))
