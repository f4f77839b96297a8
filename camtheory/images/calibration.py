"""Reading a camera back from an image: corners, their labels, the normalised DLT, and what one plane fixes.

:func:`detect_corners` (Harris, peaks, sub-pixel refinement),
:func:`match_corners` (labels detections with the known 3-D corners),
:func:`dlt_projection_matrix` (the normalised DLT for P) and :func:`calibrate`,
which chains them with :func:`camtheory.camera.decompose_projection_matrix`
into W, R and T. One plane gives only a homography (:func:`dlt_homography`);
what it does fix is :func:`homography_intrinsics` and :func:`homography_pose`.
"""

from typing import NamedTuple

import numpy as np
from skimage.feature import corner_harris, corner_peaks, corner_subpix

from camtheory._validate import as_array, as_image, as_points, as_positive_int, as_scalar
from camtheory.camera import decompose_projection_matrix, project_homogeneous
from camtheory.projective import hartley_normalization, homogeneous
from camtheory.images.rig import Rig

__all__ = [
    "SUBSPACE_RTOL",
    "DLT_RTOL",
    "INTRINSICS_RTOL",
    "detect_corners",
    "Matches",
    "match_corners",
    "match_pixels",
    "hartley_normalization",
    "dlt_projection_matrix",
    "dlt_homography",
    "reprojection_errors",
    "Calibration",
    "calibrate",
    "homography_intrinsics",
    "homography_pose",
]


#: Centred points whose smallest singular value is at most this fraction of
#: the largest count as lying in a lower-dimensional subspace (coplanar 3-D
#: points, collinear 2-D points).
SUBSPACE_RTOL = 1e-9

#: A DLT system whose second-smallest singular value is at most this fraction
#: of the largest has a solution space of dimension > 1: the correspondences
#: do not determine the matrix.
DLT_RTOL = 1e-10

#: Relative condition (smallest / largest singular value) below which the two
#: equations of :func:`homography_intrinsics` count as dependent.
INTRINSICS_RTOL = 1e-6


def _rank_check(pts, name, want, what):
    """Raise if the centred points span fewer than `want` dimensions."""
    sv = np.linalg.svd(pts - pts.mean(axis=0), compute_uv=False)
    if sv[0] == 0 or sv[want - 1] <= SUBSPACE_RTOL * sv[0]:
        rank = int(np.count_nonzero(sv > SUBSPACE_RTOL * sv[0])) if sv[0] > 0 else 0
        raise ValueError(
            f"{name} must not be {what}: the centred points have rank {rank} < {want} "
            f"(singular values {np.array2string(sv, precision=3)})"
        )


def _pairs(A, Aname, B, Bname, dimA, dimB, minimum, why):
    A = as_points(A, Aname, dim=dimA, allow_empty=True)  # the count is checked below, with the reason
    B = as_points(B, Bname, dim=dimB, allow_empty=True)
    if len(A) != len(B):
        raise ValueError(f"{Aname} and {Bname} must hold the same number of points, got {len(A)} and {len(B)}")
    if len(A) < minimum:
        raise ValueError(f"{Aname} and {Bname} must hold at least {minimum} correspondences ({why}), got {len(A)}")
    return A, B


def detect_corners(image, *, sigma=1.5, min_distance=5, threshold_rel=0.05, window_size=11):
    """Sub-pixel corners of an image: Harris response, local maxima, then ``corner_subpix``.

    ``skimage.feature.corner_harris`` finds where the intensity changes
    in two directions, ``skimage.feature.corner_peaks`` keeps its local
    maxima, and ``skimage.feature.corner_subpix`` refines each one by a
    least-squares fit of the corner in a window around it (the Harris peak
    itself sits a pixel or two off an X-junction). Peaks the refinement
    cannot classify as corners are dropped.

    Parameters
    ----------
    image : array_like, shape (rows, cols)
        Grey levels.
    sigma : float
        Gaussian scale of the Harris structure tensor, pixels.
    min_distance : int
        Smallest separation of two peaks, pixels.
    threshold_rel : float
        Peaks below this fraction of the strongest response are ignored.
    window_size : int
        Side of the refinement window, pixels (odd).

    Returns
    -------
    corners : ndarray, shape (N, 2)
        ``(c, r)`` of each corner; N may be 0.

    Raises
    ------
    ValueError
        If the image is not 2-D, empty, non-finite, or blank (constant).
    """
    img = as_image(image)
    response = corner_harris(img, sigma=as_scalar(sigma, "sigma", positive=True))
    peaks = corner_peaks(response, min_distance=as_positive_int(min_distance, "min_distance"),
                         threshold_rel=as_scalar(threshold_rel, "threshold_rel", positive=True))
    if len(peaks) == 0:
        return np.zeros((0, 2))
    refined = corner_subpix(img, peaks, window_size=as_positive_int(window_size, "window_size"))
    refined = refined[~np.isnan(refined).any(axis=1)]
    return refined[:, ::-1].astype(float)  # (row, col) -> (c, r)


class Matches(NamedTuple):
    """Detected corners labelled with the known 3-D corners they image.

    Attributes
    ----------
    X : ndarray, shape (K, 3)
        The matched object points.
    p : ndarray, shape (K, 2)
        Their detected pixels ``(c, r)``.
    index : ndarray of int, shape (K,)
        Row of each match in the X given to :func:`match_corners`.
    """

    X: np.ndarray
    p: np.ndarray
    index: np.ndarray


def match_corners(detected, X, P_guess, max_distance):
    """Label detected corners with the 3-D points they image, using an approximate camera.

    Each known point is projected with `P_guess`; it is matched to the
    nearest detection if that detection is closer than `max_distance` and
    has the projected point as its own nearest (mutual nearest neighbours, so
    each detection is used at most once). Only the labels come from the
    guess: the matched pixels are the detected ones, so the camera estimated
    from them does not inherit the guess's errors (as long as they stay below
    about half the spacing of the corners).

    Parameters
    ----------
    detected : array_like, shape (M, 2)
        Detected corners ``(c, r)``.
    X : array_like, shape (N, 3)
        Known object points.
    P_guess : array_like, shape (3, 4)
        Approximate projection matrix, points in front with ``lambda > 0``.
    max_distance : float
        Largest accepted distance, pixels, between a projected and a detected point.

    Returns
    -------
    Matches
    """
    detected = as_points(detected, "detected", dim=2, allow_empty=True)  # no corners found: no matches
    X = as_points(X, "X", allow_empty=True)
    max_distance = as_scalar(max_distance, "max_distance", positive=True)
    if len(detected) == 0 or len(X) == 0:
        return Matches(np.zeros((0, 3)), np.zeros((0, 2)), np.zeros(0, dtype=int))
    index, p = _mutual_nearest(detected, project_homogeneous(P_guess, X), max_distance)
    return Matches(X[index], p, index)


def match_pixels(detected, predicted, max_distance):
    """Label detected corners with the predicted pixels they are nearest to (mutual nearest neighbours).

    Parameters
    ----------
    detected : array_like, shape (M, 2)
        Detected corners ``(c, r)``.
    predicted : array_like, shape (N, 2)
        Where the N known points are expected, e.g. projected through a lens
        with distortion (:func:`camtheory.distortion.project_distorted`).
    max_distance : float
        Largest accepted distance, pixels.

    Returns
    -------
    index : ndarray of int, shape (K,)
        The rows of `predicted` that were matched.
    p : ndarray, shape (K, 2)
        Their detected pixels.
    """
    detected = as_points(detected, "detected", dim=2, allow_empty=True)
    predicted = as_points(predicted, "predicted", dim=2, allow_empty=True)
    max_distance = as_scalar(max_distance, "max_distance", positive=True)
    if len(detected) == 0 or len(predicted) == 0:
        return np.zeros(0, dtype=int), np.zeros((0, 2))
    return _mutual_nearest(detected, predicted, max_distance)


def _mutual_nearest(detected, predicted, max_distance):
    """Rows of `predicted` whose nearest detection is within `max_distance` and has them as its nearest."""
    d = np.linalg.norm(predicted[:, None, :] - detected[None, :, :], axis=2)  # (N, M)
    nearest_detection = d.argmin(axis=1)
    nearest_point = d.argmin(axis=0)
    idx = np.arange(len(predicted))
    ok = (d[idx, nearest_detection] <= max_distance) & (nearest_point[nearest_detection] == idx)
    return idx[ok], detected[nearest_detection[ok]]


def _dlt_solve(A, what, dof):
    """Unit null vector of the DLT system A, or ValueError if it is not unique."""
    if A.shape[0] < A.shape[1]:
        # A minimal set (4 points for H): pad with zero rows so the SVD returns the null vector too.
        A = np.vstack([A, np.zeros((A.shape[1] - A.shape[0], A.shape[1]))])
    _, s, vh = np.linalg.svd(A, full_matrices=False)
    if s[-2] <= DLT_RTOL * s[0]:
        raise ValueError(
            f"the correspondences do not determine {what}: the DLT system has rank below {dof} "
            f"(a degenerate configuration, e.g. repeated points)"
        )
    return vh[-1]


def _in_front(M, pts_h):
    """Scale a matrix whose third row gives lambda so that lambda > 0 for most points."""
    lam = pts_h @ M[2]
    return -M if np.median(lam) < 0 else M


def _normalized_dlt(src, p, what, dof):
    """The 3 x (k+1) matrix M with ``lambda (c, r, 1) = M (src, 1)``, by the DLT in Hartley-normalised coordinates.

    `src` has shape (N, k), `p` shape (N, 2). Each pair gives the rows
    ``m1 s - c m3 s = 0`` and ``m2 s - r m3 s = 0`` in the normalised
    coordinates ``s``, ``(c, r)``; the unit null vector is mapped back,
    ``M = T2^-1 Mn Ts``. M's scale and sign are left to the caller.
    """
    Ts = hartley_normalization(src)
    T2 = hartley_normalization(p)
    sn = homogeneous(src) @ Ts.T
    pn = homogeneous(p) @ T2.T
    n = sn.shape[1]  # columns of M
    A = np.zeros((2 * len(src), 3 * n))
    A[0::2, 0:n] = sn
    A[0::2, 2 * n:] = -pn[:, :1] * sn
    A[1::2, n:2 * n] = sn
    A[1::2, 2 * n:] = -pn[:, 1:2] * sn
    Mn = _dlt_solve(A, what, dof).reshape(3, n)
    return np.linalg.solve(T2, Mn @ Ts)


def dlt_projection_matrix(X, p):
    """Projection matrix from 3-D to 2-D correspondences by the normalised DLT.

    Each correspondence ``lambda (c, r, 1) = P (X, 1)`` gives two equations
    linear in the 12 entries of P once lambda is eliminated
    (``p1 X - c p3 X = 0``, ``p2 X - r p3 X = 0``). In Hartley-normalised
    coordinates (:func:`hartley_normalization`) the stacked system is solved
    for its unit null vector by SVD (least squares with ``|P| = 1``), and
    the result is mapped back, ``P = T2^-1 Pn T3``.

    Parameters
    ----------
    X : array_like, shape (N, 3)
        Object points, N >= 6, not all in one plane.
    p : array_like, shape (N, 2)
        Their pixels ``(c, r)``.

    Returns
    -------
    P : ndarray, shape (3, 4)
        Scaled so that ``|P[2, :3]| = 1`` and ``lambda > 0`` for the points:
        for exact data from ``P = W M`` this is that matrix itself, with
        lambda the depth zc.

    Raises
    ------
    ValueError
        For fewer than 6 points (P has 11 degrees of freedom and each point
        gives 2 equations), mismatched lengths, coplanar points (their
        centred coordinates have rank < 3; a plane determines only a
        homography), or a degenerate system.
    """
    X, p = _pairs(X, "X", p, "p", 3, 2, 6, "P has 11 degrees of freedom, each point gives 2 equations")
    _rank_check(X, "X", 3, "coplanar (a plane determines only a homography, see dlt_homography)")
    P = _normalized_dlt(X, p, "P", 11)
    scale = np.linalg.norm(P[2, :3])
    # An affine camera has P[2, :3] = 0; then only the overall size can be fixed.
    P = P / scale if scale > 1e-12 * np.linalg.norm(P) else P / np.linalg.norm(P)
    return _in_front(P, homogeneous(X))


def dlt_homography(xy, p):
    """Plane-to-image homography from 2-D to 2-D correspondences by the normalised DLT.

    ``lambda (c, r, 1) = H (a, b, 1)``: as :func:`dlt_projection_matrix`
    with 9 unknowns (8 degrees of freedom), so four points in general
    position fix H.

    Parameters
    ----------
    xy : array_like, shape (N, 2)
        Plane coordinates ``(a, b)``, N >= 4, not all on one line.
    p : array_like, shape (N, 2)
        Their pixels ``(c, r)``, not all on one line.

    Returns
    -------
    H : ndarray, shape (3, 3)
        Unit Frobenius norm, sign chosen so that ``lambda > 0`` for the points.

    Raises
    ------
    ValueError
        For fewer than 4 points, mismatched lengths, collinear plane points
        or image points (H would be undetermined or singular), or a
        degenerate system (e.g. three of four points collinear).
    """
    xy, p = _pairs(xy, "xy", p, "p", 2, 2, 4, "H has 8 degrees of freedom, each point gives 2 equations")
    _rank_check(xy, "xy", 2, "collinear")
    _rank_check(p, "p", 2, "collinear (the homography would be singular)")
    H = _normalized_dlt(xy, p, "H", 8)
    H /= np.linalg.norm(H)
    return _in_front(H, homogeneous(xy))


def reprojection_errors(P, X, p):
    """Distances, pixels, between observed pixels and the projections ``P (X, 1)``.

    Parameters
    ----------
    P : array_like, shape (3, 4)
    X : array_like, shape (N, 3)
    p : array_like, shape (N, 2)

    Returns
    -------
    ndarray, shape (N,)
    """
    X, p = _pairs(X, "X", p, "p", 3, 2, 0, "one pixel per point")
    return np.linalg.norm(project_homogeneous(P, X) - p, axis=1)


class Calibration(NamedTuple):
    """Result of :func:`calibrate`.

    Attributes
    ----------
    P : ndarray, shape (3, 4)
        Estimated projection matrix (:func:`dlt_projection_matrix`).
    W, R, T : ndarray
        Its decomposition (:func:`camtheory.camera.decompose_projection_matrix`).
    X, p : ndarray, shapes (K, 3), (K, 2)
        The matched correspondences used.
    index : ndarray of int, shape (K,)
        Rows of the rig's X that were matched.
    detected : ndarray, shape (M, 2)
        Every detected corner, matched or not.
    rms : float
        Root-mean-square reprojection error, pixels.
    """

    P: np.ndarray
    W: np.ndarray
    R: np.ndarray
    T: np.ndarray
    X: np.ndarray
    p: np.ndarray
    index: np.ndarray
    detected: np.ndarray
    rms: float


def calibrate(image, rig, P_guess, max_distance=None, **detect_options):
    """Estimate a camera from one image of a calibration rig.

    Detect the corners (:func:`detect_corners`), label them with the rig's
    3-D corners (:func:`match_corners`), solve the normalised DLT
    (:func:`dlt_projection_matrix`) and decompose P into W, R, T.

    Parameters
    ----------
    image : array_like, shape (rows, cols)
    rig : Rig
    P_guess : array_like, shape (3, 4)
        Approximate camera, used only to label the detections.
    max_distance : float, optional
        Matching radius, pixels; default 0.35 times the smallest distance
        between two of the rig's corners as projected by `P_guess`.
    **detect_options
        Passed to :func:`detect_corners`.

    Returns
    -------
    Calibration

    Raises
    ------
    ValueError
        For a blank or empty image, fewer than 6 matched corners, or matched
        corners that all lie on one plane of the rig.
    """
    if not isinstance(rig, Rig):
        raise ValueError(f"rig must be a Rig (see calibration_rig), got {type(rig).__name__}")
    detected = detect_corners(image, **detect_options)
    if max_distance is None:
        q = project_homogeneous(P_guess, rig.X)
        d = np.linalg.norm(q[:, None] - q[None], axis=2)
        d[np.diag_indices_from(d)] = np.inf
        max_distance = 0.35 * float(d.min())
    m = match_corners(detected, rig.X, P_guess, max_distance)
    if len(m.index) < 6:
        raise ValueError(
            f"too few corners: {len(m.index)} of the {len(rig.X)} rig corners were found "
            f"({len(detected)} corners detected in the image); the DLT needs at least 6"
        )
    P = dlt_projection_matrix(m.X, m.p)
    W, R, T = decompose_projection_matrix(P)
    rms = float(np.sqrt(np.mean(reprojection_errors(P, m.X, m.p) ** 2)))
    return Calibration(P, W, R, T, m.X, m.p, m.index, detected, rms)


def homography_intrinsics(H, c0, r0):
    """``f sx`` and ``f sy`` from one plane's homography, given the principal point.

    With ``H ~ W [r1 r2 t]`` for a plane ``(a, b, 0)`` of its own frame, the
    columns ``g1, g2`` of ``G = K0^-1 H`` (K0 shifts the principal point to
    the origin) are ``diag(f sx, f sy, 1)`` times two orthonormal vectors,
    so with ``w = (1/(f sx)^2, 1/(f sy)^2, 1)``::

        sum_i w_i g1_i g2_i = 0          (r1 . r2 = 0)
        sum_i w_i (g1_i^2 - g2_i^2) = 0  (|r1| = |r2|)

    two linear equations in the two unknowns (Zhang's constraints). A
    homography has 8 degrees of freedom and the pose takes 6 of them, so no
    more than two interior parameters can come from one plane.

    Parameters
    ----------
    H : array_like, shape (3, 3)
        Plane-to-image homography, any scale, in pixels.
    c0, r0 : float
        Principal point, pixels.

    Returns
    -------
    fsx, fsy : float

    Raises
    ------
    ValueError
        If the two equations are dependent -- the plane is parallel to the
        image or tilted only about an axis parallel to the image rows or
        columns, so that H fixes only a relation between f sx and f sy -- or
        the solution is not positive (inconsistent data or principal point).
    """
    H = as_array(H, "H", (3, 3), allow_batch=False)
    K0inv = np.array([[1.0, 0.0, -as_scalar(c0, "c0")], [0.0, 1.0, -as_scalar(r0, "r0")], [0.0, 0.0, 1.0]])
    G = K0inv @ H
    G /= np.linalg.norm(G[:, :2])
    g1, g2 = G[:, 0], G[:, 1]
    A = np.array([[g1[0] * g2[0], g1[1] * g2[1]], [g1[0] ** 2 - g2[0] ** 2, g1[1] ** 2 - g2[1] ** 2]])
    rhs = -np.array([g1[2] * g2[2], g1[2] ** 2 - g2[2] ** 2])
    sv = np.linalg.svd(A, compute_uv=False)
    cond = sv[-1] / sv[0] if sv[0] > 0 else 0.0
    tilt = np.hypot(g1[2], g2[2])  # 0 when the plane is parallel to the image
    if cond <= INTRINSICS_RTOL or tilt <= INTRINSICS_RTOL:
        raise ValueError(
            "H does not determine f sx and f sy: the plane is parallel to the image or tilted only about an "
            f"axis parallel to the image rows or columns (condition {cond:.3g}, tilt {tilt:.3g})"
        )
    w = np.linalg.solve(A, rhs)
    if np.any(w <= 0):
        raise ValueError(
            f"H gives non-positive 1/(f sx)^2, 1/(f sy)^2 = {w.tolist()}: the data or the principal point "
            "are inconsistent with a camera without skew"
        )
    return float(1.0 / np.sqrt(w[0])), float(1.0 / np.sqrt(w[1]))


def homography_pose(H, W):
    """Pose of a plane from its homography and the intrinsic matrix.

    ``W^-1 H = s [r1 r2 t]``: the first two columns are the plane's axes in
    the camera frame and the third its origin, up to one scale s fixed by
    ``|r1| = |r2| = 1`` (their mean is used) and the sign by ``t_z > 0``.
    ``r3 = r1 x r2``, and the nearest rotation to ``[r1 r2 r3]`` (by SVD)
    absorbs the noise.

    Parameters
    ----------
    H : array_like, shape (3, 3)
        Plane-to-image homography, any scale.
    W : array_like, shape (3, 3)
        Intrinsic matrix.

    Returns
    -------
    R : ndarray, shape (3, 3)
        Rotation with ``Xc = R (a, b, 0) + T`` for plane points.
    T : ndarray, shape (3,)
        The plane origin in the camera frame.
    """
    H = as_array(H, "H", (3, 3), allow_batch=False)
    W = as_array(W, "W", (3, 3), allow_batch=False)
    if abs(np.linalg.det(W)) <= 1e-12 * np.prod(np.linalg.norm(W, axis=1)):
        raise ValueError(f"W must be invertible, got {W.tolist()}")
    B = np.linalg.solve(W, H)
    s = 2.0 / (np.linalg.norm(B[:, 0]) + np.linalg.norm(B[:, 1]))
    if B[2, 2] < 0:
        s = -s
    r1, r2, t = s * B[:, 0], s * B[:, 1], s * B[:, 2]
    U, _, Vt = np.linalg.svd(np.column_stack([r1, r2, np.cross(r1, r2)]))
    R = U @ np.diag([1.0, 1.0, np.linalg.det(U @ Vt)]) @ Vt
    return R, t
