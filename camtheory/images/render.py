"""Forming images: textured planes seen through a 3x4 camera matrix, and a sensor's imperfections.

A textured plane ``X = origin + a e1 + b e2`` (a :class:`Face`) is seen
through any 3x4 matrix P as the plane-to-image map ``H = P G`` with
``G = [[e1, e2, origin], [0, 0, 1]]`` (4x3, :func:`face_matrix`): a
homography for the perspective camera, an affine map for the linear models
(their last row is ``(0, 0, 0, p34)``). :func:`render_faces` inverse-warps
each texture with ``skimage.transform.warp``, so the image of a plane is exact
up to sampling; several planes are composited with a depth buffer.
:func:`degrade` adds blur and noise, :func:`rectify` resamples an image of a
plane in the plane's own coordinates.
"""

from typing import NamedTuple

import numpy as np
from skimage.filters import gaussian
from skimage.transform import ProjectiveTransform, warp

from camtheory._validate import as_array, as_float_array, as_points, as_positive_int, as_scalar, check_finite

__all__ = [
    "IMAGE_SHAPE",
    "Face",
    "model_matrix",
    "face_matrix",
    "plane_homography",
    "checkerboard",
    "disk_texture",
    "render_faces",
    "degrade",
    "rectify",
]

#: Default image shape ``(rows, cols)`` of the rendered pictures.
IMAGE_SHAPE = (420, 560)


def _as_grey(image, name="image"):
    """A finite, non-empty 2-D float image (constant images allowed)."""
    img = check_finite(as_float_array(image, name), name)
    if img.ndim != 2 or img.size == 0:
        raise ValueError(f"{name} must be a non-empty 2-D grey-level array (rows, cols), got shape {img.shape}")
    return img


def _as_shape(shape, name="output_shape"):
    try:
        rows, cols = (int(v) for v in shape)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a pair (rows, cols) of positive integers, got {shape!r}") from None
    if rows <= 0 or cols <= 0:
        raise ValueError(f"{name} must be a pair (rows, cols) of positive integers, got {shape!r}")
    return rows, cols


class Face(NamedTuple):
    """A textured planar rectangle ``X = origin + a e1 + b e2``, ``0 <= a <= width``, ``0 <= b <= height``.

    The texture's columns run along e1 and its rows along e2; texel
    ``(tc, tr)`` covers the plane cell around ``((tc + 0.5) width / tw, (tr + 0.5) height / th)``.

    Attributes
    ----------
    texture : ndarray, shape (th, tw)
        Grey levels in [0, 1].
    origin, e1, e2 : ndarray, shape (3,)
        Corner and edge directions in the object frame (e1, e2 independent;
        the plane coordinates a, b are in units of their lengths).
    extent : ndarray, shape (2,)
        ``(width, height)``, the range of a and b.
    """

    texture: np.ndarray
    origin: np.ndarray
    e1: np.ndarray
    e2: np.ndarray
    extent: np.ndarray

    @classmethod
    def make(cls, texture, origin, e1, e2, extent):
        """Validated constructor: float arrays, a non-empty 2-D texture, independent e1, e2, positive extent."""
        tex = check_finite(as_float_array(texture, "texture"), "texture")
        if tex.ndim != 2 or tex.size == 0:
            raise ValueError(f"texture must be a non-empty 2-D grey-level array, got shape {tex.shape}")
        origin = as_array(origin, "origin", (3,), allow_batch=False)
        e1 = as_array(e1, "e1", (3,), allow_batch=False)
        e2 = as_array(e2, "e2", (3,), allow_batch=False)
        if np.linalg.norm(np.cross(e1, e2)) <= 1e-12 * np.linalg.norm(e1) * np.linalg.norm(e2):
            raise ValueError(f"e1 and e2 must be independent directions, got e1 = {e1.tolist()}, e2 = {e2.tolist()}")
        extent = as_array(extent, "extent", (2,), allow_batch=False)
        if np.any(extent <= 0):
            raise ValueError(f"extent must be a positive (width, height), got {extent.tolist()}")
        return cls(tex, origin, e1, e2, extent)

    def point(self, ab):
        """Object-frame points of plane coordinates ``ab``, shape (N, 2) -> (N, 3)."""
        ab = as_points(ab, "ab", dim=2, allow_empty=True)
        return self.origin + ab[:, :1] * self.e1 + ab[:, 1:] * self.e2


def model_matrix(camera, model="perspective", X=None, Xbar=None):
    """The 3x4 matrix of a camera model, acting on object coordinates ``(x, y, z, 1)``.

    ``"perspective"`` gives ``camera.P = W M``; every other model gives
    ``[[M, v], [0, 0, 0, 1]]`` of
    :meth:`camtheory.camera.Camera.affine_camera` (for ``"affine"`` the
    centroid shift of eq. 17 is folded in, so the matrix acts on X itself).

    Parameters
    ----------
    camera : camtheory.camera.Camera
    model : str
        One of :data:`camtheory.camera.MODELS`.
    X : array_like, shape (N, 3), optional
        Points whose centroid is the reference point of the linear models.
    Xbar : array_like, shape (3,), optional
        Reference point instead of the centroid of X.

    Returns
    -------
    P : ndarray, shape (3, 4)
    """
    if model == "perspective":
        return np.array(camera.P)
    if model == "orthographic":
        return camera.affine_camera(model).P
    return camera.affine_camera(model, X, Xbar=Xbar).P


def face_matrix(origin, e1, e2):
    """The 4x3 matrix ``G`` with ``(X, 1) = G (a, b, 1)`` for ``X = origin + a e1 + b e2``."""
    origin = as_array(origin, "origin", (3,), allow_batch=False)
    e1 = as_array(e1, "e1", (3,), allow_batch=False)
    e2 = as_array(e2, "e2", (3,), allow_batch=False)
    G = np.zeros((4, 3))
    G[:3, 0], G[:3, 1], G[:3, 2] = e1, e2, origin
    G[3, 2] = 1.0
    return G


def plane_homography(P, origin, e1, e2):
    """Plane-to-image map ``lambda (c, r, 1) = H (a, b, 1)`` of the plane ``origin + a e1 + b e2``.

    ``H = P G`` (:func:`face_matrix`): a homography for a perspective P, an
    affine map (last row ``(0, 0, p34)``) for the linear models.

    Parameters
    ----------
    P : array_like, shape (3, 4)
    origin, e1, e2 : array_like, shape (3,)

    Returns
    -------
    H : ndarray, shape (3, 3)
    """
    P = as_array(P, "P", (3, 4), allow_batch=False)
    return P @ face_matrix(origin, e1, e2)


def checkerboard(n_a, n_b, texels=16, dark=0.08, light=0.92):
    """A checkerboard texture of ``n_a x n_b`` squares (columns x rows), square at (0, 0) dark.

    Parameters
    ----------
    n_a, n_b : int
        Number of squares along e1 (texture columns) and e2 (rows).
    texels : int
        Texels per square side.
    dark, light : float
        Grey levels of the two colours.

    Returns
    -------
    ndarray, shape (n_b * texels, n_a * texels)
    """
    n_a = as_positive_int(n_a, "n_a")
    n_b = as_positive_int(n_b, "n_b")
    texels = as_positive_int(texels, "texels")
    parity = np.add.outer(np.arange(n_b), np.arange(n_a)) % 2
    board = np.where(parity == 0, as_scalar(dark, "dark"), as_scalar(light, "light"))
    return np.kron(board, np.ones((texels, texels)))


def disk_texture(radius, size, texels=400, ink=0.15, paper=0.95):
    """A dark disk of `radius` centred on a light square of side `size` (plane units).

    The disk's edge is a one-texel linear ramp, so its 50 % level lies on the
    circle to a fraction of a texel (no staircase).

    Parameters
    ----------
    radius, size : float
        Disk radius and square side, ``0 < radius < size / 2``.
    texels : int
        Texture side in texels.
    ink, paper : float
        Grey levels inside and outside the disk.

    Returns
    -------
    ndarray, shape (texels, texels)
        Use with ``extent = (size, size)``; the centre is at ``a = b = size / 2``.
    """
    radius = as_scalar(radius, "radius", positive=True)
    size = as_scalar(size, "size", positive=True)
    texels = as_positive_int(texels, "texels")
    if not radius < size / 2:
        raise ValueError(f"radius must be below size / 2 = {size / 2:g} (the disk must fit), got {radius:g}")
    pitch = size / texels
    t = (np.arange(texels) + 0.5) * pitch - size / 2
    dist = np.hypot(t[None, :], t[:, None])
    inside = np.clip(0.5 + (radius - dist) / pitch, 0.0, 1.0)
    return paper + (as_scalar(ink, "ink") - paper) * inside


def render_faces(P, faces, output_shape=IMAGE_SHAPE, *, background=0.5, supersample=2, window=None, undistort=None):
    """Render textured planar faces through the projection matrix P.

    Each output pixel is traced back to each face through the inverse of the
    face's plane-to-image map ``H = P G`` (:func:`plane_homography`); the
    texture is sampled there by ``skimage.transform.warp`` (bilinear).
    Where faces overlap the nearest wins (smallest lambda, the depth for
    ``P = W M``); for a linear model lambda is the same everywhere and the
    first face in `faces` wins. Rays that meet a plane behind the camera
    (``lambda < 0``) show the background. Each pixel averages
    ``supersample**2`` samples, i.e. integrates over the pixel's area.

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix with ``lambda > 0`` in front of the camera.
    faces : sequence of Face
    output_shape : (int, int)
        ``(rows, cols)`` of the result.
    background : float
        Grey level where no face is seen.
    supersample : int
        Samples per pixel along each axis.
    window : (float, float, float, float), optional
        ``(c_min, r_min, c_max, r_max)``: the rectangle of the camera's pixel
        frame shown, edge to edge. Default ``(-0.5, -0.5, cols - 0.5, rows - 0.5)``,
        so that output pixel ``[r, c]`` is camera pixel ``(c, r)``. A larger
        window shows the picture zoomed out (used for images that overflow
        the sensor).
    undistort : callable, optional
        A lens with distortion: ``undistort(p)`` maps observed pixels (M, 2)
        to the pixels of the ideal camera P, and ``(ideal, valid)`` with a
        valid mask (M,), as ``functools.partial(camtheory.distortion.undistort_pixels,
        W=W, coefficients=k, return_mask=True)`` does. Each sample then sees the
        plane point of its ideal pixel; samples with no ideal pixel (beyond
        the lens's fold) show the background.

    Returns
    -------
    image : ndarray, shape output_shape
        Grey levels.
    """
    P = as_array(P, "P", (3, 4), allow_batch=False)
    rows, cols = _as_shape(output_shape)
    k = as_positive_int(supersample, "supersample")
    background = as_scalar(background, "background")
    faces = list(faces)
    for i, face in enumerate(faces):
        if not isinstance(face, Face):
            raise ValueError(f"faces[{i}] must be a Face (use Face.make), got {type(face).__name__}")
    if window is None:
        window = (-0.5, -0.5, cols - 0.5, rows - 0.5)
    c_min, r_min, c_max, r_max = as_array(window, "window", (4,), allow_batch=False)
    if not (c_max > c_min and r_max > r_min):
        raise ValueError(
            f"window must be (c_min, r_min, c_max, r_max) with c_max > c_min and r_max > r_min, got {window!r}"
        )

    R, C = k * rows, k * cols
    dc, dr = (c_max - c_min) / C, (r_max - r_min) / R
    # Supersampled array index (x, y) -> camera pixel (c, r), at the centres of the sub-pixels.
    D = np.array([[dc, 0.0, c_min + 0.5 * dc], [0.0, dr, r_min + 0.5 * dr], [0.0, 0.0, 1.0]])
    x = np.arange(C, dtype=float)[None, :]
    y = np.arange(R, dtype=float)[:, None]
    seen = np.ones((R, C), dtype=bool)
    if undistort is not None:
        # Trace each sample through the lens first: its ideal pixel is then seen through P as before.
        x, y = (np.broadcast_to(a, (R, C)).ravel() for a in (x, y))
        ideal, seen = undistort(np.column_stack([D[0, 0] * x + D[0, 2], D[1, 1] * y + D[1, 2]]))
        x, y, seen = ideal[:, 0].reshape(R, C), ideal[:, 1].reshape(R, C), seen.reshape(R, C)
        x, y = np.where(seen, x, 0.0), np.where(seen, y, 0.0)
        D = np.eye(3)  # x, y are camera pixels already
    out = np.full((R, C), background)
    depth = np.full((R, C), np.inf)
    for face in faces:
        H = P @ face_matrix(face.origin, face.e1, face.e2)
        sv = np.linalg.svd(H, compute_uv=False)
        if sv[-1] <= 1e-12 * sv[0]:
            continue  # the plane passes through the centre: it is seen edge-on, as a line
        to_plane = np.linalg.solve(H, D)  # array index -> homogeneous plane coordinates (a, b, 1) / lambda
        qa, qb, qw = (m[0] * x + m[1] * y + m[2] for m in to_plane)  # each (R, C) by broadcasting
        with np.errstate(divide="ignore", invalid="ignore"):
            a, b, lam = qa / qw, qb / qw, 1.0 / qw
        width, height = face.extent
        visible = seen & (qw > 0) & (a >= 0) & (a <= width) & (b >= 0) & (b <= height) & (lam < depth)
        if not visible.any():
            continue
        th, tw = face.texture.shape
        # Plane (a, b) -> texel (tc, tr), whose integer values are texel centres.
        to_texel = np.array([[tw / width, 0.0, -0.5], [0.0, th / height, -0.5], [0.0, 0.0, 1.0]])
        if undistort is None:
            sample = warp(face.texture, ProjectiveTransform(to_texel @ to_plane), output_shape=(R, C),
                          order=1, mode="edge", preserve_range=True)
        else:  # no homography from samples to texels: their texel coordinates (row, col), one by one
            texel = np.stack([th / height * b - 0.5, tw / width * a - 0.5])
            sample = warp(face.texture, np.where(visible, texel, 0.0), order=1, mode="edge", preserve_range=True)
        out[visible] = sample[visible]
        depth[visible] = lam[visible]
    return out.reshape(rows, k, cols, k).mean(axis=(1, 3))


def degrade(image, blur=0.0, noise=0.0, rng=None):
    """Add a sensor's imperfections: Gaussian optical blur, then additive Gaussian noise, clipped to [0, 1].

    Parameters
    ----------
    image : array_like, shape (rows, cols)
    blur : float
        Standard deviation of the blur, pixels (0: none).
    noise : float
        Standard deviation of the noise, grey levels (0: none).
    rng : numpy.random.Generator or int, optional
        Source of the noise (a seed gives a reproducible image).

    Returns
    -------
    ndarray, shape (rows, cols)
    """
    img = _as_grey(image)
    blur = as_scalar(blur, "blur")
    noise = as_scalar(noise, "noise")
    if blur < 0 or noise < 0:
        raise ValueError(f"blur and noise must be >= 0, got blur = {blur}, noise = {noise}")
    if blur > 0:
        img = gaussian(img, sigma=blur, preserve_range=True)
    if noise > 0:
        img = img + np.random.default_rng(rng).normal(0.0, noise, img.shape)
    return np.clip(img, 0.0, 1.0)


def rectify(image, H, extent, output_shape):
    """Resample an image of a plane in the plane's own coordinates: the plane seen head-on.

    Output pixel ``[i, j]`` shows the plane point
    ``(a, b) = ((j + 0.5) width / cols, (i + 0.5) height / rows)``, read from
    the image at ``H (a, b, 1)`` by ``skimage.transform.warp``
    (bilinear). With an estimated H this undoes the perspective of the plane
    without knowing the camera.

    Parameters
    ----------
    image : array_like, shape (rows, cols)
    H : array_like, shape (3, 3)
        Plane-to-image homography (e.g. from :func:`dlt_homography`).
    extent : (float, float)
        ``(width, height)`` of the plane rectangle shown, starting at ``a = b = 0``.
    output_shape : (int, int)
        ``(rows, cols)`` of the result.

    Returns
    -------
    ndarray, shape output_shape
        Zero where the plane point falls outside the image.
    """
    img = _as_grey(image)
    H = as_array(H, "H", (3, 3), allow_batch=False)
    width, height = as_array(extent, "extent", (2,), allow_batch=False)
    if width <= 0 or height <= 0:
        raise ValueError(f"extent must be a positive (width, height), got {(width, height)}")
    rows, cols = _as_shape(output_shape)
    S = np.array([[width / cols, 0.0, 0.5 * width / cols], [0.0, height / rows, 0.5 * height / rows], [0.0, 0.0, 1.0]])
    return warp(img, ProjectiveTransform(H @ S), output_shape=(rows, cols), order=1, mode="constant", cval=0.0,
                preserve_range=True)
