"""The experiments of chapter 8: pictures formed by a known camera, and what can be read back from them.

Each experiment returns the data that the book prints and that
``camtheory.figures.images`` draws, so a page shows the same numbers as its
figure:

* :func:`model_images` -- a tilted checkerboard (``skimage.data.checkerboard``)
  rendered through perspective, weak perspective, para-perspective and
  orthographic projection, at a small or a large depth spread.
* :func:`calibration_experiment` -- the three-face rig rendered by a known
  camera, corners detected, P by the normalised DLT, decomposed into W, R, T;
  :func:`calibration_summary` compares the result with the truth.
* :func:`single_plane_experiment` -- one face of the rig: its homography,
  what it determines, and the face rectified.
* :func:`dolly_experiment` -- the rig under a dolly zoom: the residual of a
  least-squares affine camera against the relative depth spread.
* :func:`ellipse_experiment` -- a circle on a plane, its detected image
  ellipse and Chasles' cross ratio measured from the edge pixels.
* :func:`ground_experiment` -- four points on a line of a ground plane in two
  views: their cross ratio and their spacing.
"""

from typing import NamedTuple

import numpy as np

from camtheory import conics, homographies, invariants
from camtheory._validate import as_scalar
from camtheory.affine import AffineCamera
from camtheory.approximations import relative_depth_spread
from camtheory.camera import Camera, project_homogeneous
from camtheory.frames import look_at
from camtheory.images.calibration import (
    calibrate,
    detect_corners,
    dlt_homography,
    homography_intrinsics,
    homography_pose,
    match_corners,
)
from camtheory.images.ellipses import detect_ellipse, ellipse_from_conic
from camtheory.images.render import (
    IMAGE_SHAPE,
    Face,
    checkerboard,
    degrade,
    disk_texture,
    model_matrix,
    plane_homography,
    rectify,
    render_faces,
)
from camtheory.images.rig import calibration_rig, rig_camera
from camtheory.rotations import axis_angle_to_matrix, rotation_difference, rotation_y

__all__ = [
    "BLUR",
    "NOISE",
    "GALLERY_MODELS",
    "ModelImages",
    "gallery_camera",
    "model_images",
    "CalibrationExperiment",
    "rough_guess",
    "calibration_experiment",
    "calibration_summary",
    "SinglePlane",
    "single_plane_experiment",
    "DollyExperiment",
    "dolly_experiment",
    "EllipseExperiment",
    "ellipse_experiment",
    "GroundView",
    "GROUND_LINE",
    "GROUND_VIEWS",
    "ground_experiment",
]

#: Sensor noise of the experiments: Gaussian blur (px) and additive noise (grey levels, image range 0..1).
BLUR, NOISE = 0.7, 0.02

#: Panel order and display names of :func:`model_images`.
GALLERY_MODELS = (
    ("perspective", "perspective"),
    ("weak_perspective", "weak perspective"),
    ("paraperspective", "para-perspective"),
    ("orthographic", "orthographic"),
)


# ----------------------------------------------------------------- image formation


class ModelImages(NamedTuple):
    """Result of :func:`model_images`.

    Attributes
    ----------
    camera : camtheory.camera.Camera
    face : camtheory.images.Face
    spread : float
        Relative depth spread of the plane's corners.
    images : dict of str to ndarray
        Rendered image per model.
    windows : dict of str to tuple
        Pixel-frame window ``(c_min, r_min, c_max, r_max)`` shown per model.
    outlines : dict of str to ndarray, shape (4, 2)
        Image of the plane's outline per model.
    """

    camera: object
    face: object
    spread: float
    images: dict
    windows: dict
    outlines: dict


def gallery_camera(distance, tilt_deg=50.0, azimuth_deg=-30.0, offset_px=(-90.0, -50.0), image_fraction=0.55):
    """Camera looking at the unit plane from `distance`, its image size fixed by a dolly zoom.

    The camera looks at the plane's centre along a direction `tilt_deg` from
    its normal, then turns so that the centre is imaged `offset_px` from the
    principal point: the plane sits off the optical axis, where weak and
    para-perspective differ, by an angle that shrinks with the distance (as
    the field of view does). The image distance is
    ``image_fraction * distance``, so the plane's image keeps its size.
    """
    distance = as_scalar(distance, "distance", positive=True)
    t, a = np.radians(tilt_deg), np.radians(azimuth_deg)
    eye = distance * np.array([np.sin(t) * np.cos(a), np.sin(t) * np.sin(a), np.cos(t)])
    R0, _ = look_at(eye, np.zeros(3), up=(0.0, 1.0, 0.0))
    f, s = image_fraction * distance, 600.0
    # Turn the camera so that the centre's direction, (0, 0, 1) in R0's frame, becomes the ray of pixel
    # principal point + offset_px, W^-1 (c0 + dc, r0 + dr, 1) = (dc / (f s), dr / (f s), 1).
    d = np.array([offset_px[0] / (f * s), offset_px[1] / (f * s), 1.0])
    d /= np.linalg.norm(d)
    axis = np.cross([0.0, 0.0, 1.0], d)
    turn = axis_angle_to_matrix(axis, np.arcsin(np.linalg.norm(axis))) if np.linalg.norm(axis) > 0 else np.eye(3)
    R = turn @ R0
    rows, cols = IMAGE_SHAPE
    return Camera(f, s, s, cols / 2, rows / 2, R, -R @ eye)


def model_images(distance, output_width=300):
    """Render the tilted unit checkerboard through each model of :data:`GALLERY_MODELS`.

    The texture is ``skimage.data.checkerboard()`` (bundled with
    scikit-image). Perspective, weak and para-perspective are shown in one
    window around their images; the orthographic image, at the object's metric
    size and position (``u = x_c``), gets a window of its own.

    Parameters
    ----------
    distance : float
        Camera distance from the plane's centre (the plane has side 1).
    output_width : int
        Width of each rendered panel, pixels.

    Returns
    -------
    ModelImages
    """
    from skimage import data

    face = Face.make(data.checkerboard() / 255.0, (-0.5, -0.5, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (1.0, 1.0))
    cam = gallery_camera(distance)
    corners = face.point([[0, 0], [1, 0], [1, 1], [0, 1]])
    centre = corners.mean(axis=0)
    outlines, matrices = {}, {}
    for model, _ in GALLERY_MODELS:
        P = model_matrix(cam, model, Xbar=None if model in ("perspective", "orthographic") else centre)
        matrices[model] = P
        outlines[model] = project_homogeneous(P, corners)
    # One tight window for the three images near the sensor, so their differences show; one for orthographic.
    near = np.vstack([outlines[m] for m in ("perspective", "weak_perspective", "paraperspective")])
    windows = {m: _window(near) for m in ("perspective", "weak_perspective", "paraperspective")}
    windows["orthographic"] = _window(outlines["orthographic"])
    images = {}
    for model, _ in GALLERY_MODELS:
        w = windows[model]
        shape = (max(1, int(round(output_width * (w[3] - w[1]) / (w[2] - w[0])))), int(output_width))
        images[model] = render_faces(matrices[model], [face], shape, background=0.55, window=w)
    return ModelImages(cam, face, relative_depth_spread(cam, corners), images, windows, outlines)


def _window(p, margin=0.08, aspect=1.0):
    """Bounding box of points with a margin, widened to the rows/cols ratio `aspect`."""
    lo, hi = p.min(axis=0), p.max(axis=0)
    size = (hi - lo) * (1 + 2 * margin)
    centre = (lo + hi) / 2
    w = max(size[0], size[1] / aspect)
    h = w * aspect
    return (centre[0] - w / 2, centre[1] - h / 2, centre[0] + w / 2, centre[1] + h / 2)


# ----------------------------------------------------------------- calibration


class CalibrationExperiment(NamedTuple):
    """Result of :func:`calibration_experiment`.

    Attributes
    ----------
    rig : camtheory.images.Rig
    camera : camtheory.camera.Camera
        The true camera.
    guess : camtheory.camera.Camera
        The rough camera used only to label the detected corners.
    image : ndarray
        The rendered, blurred and noisy image.
    calibration : camtheory.images.Calibration
    """

    rig: object
    camera: object
    guess: object
    image: np.ndarray
    calibration: object


def rough_guess(camera):
    """A camera a few pixels off the true one (a 0.2 degree turn, 1.5 % zoom, shifted pose and principal point)."""
    return Camera(camera.f, camera.sx * 1.015, camera.sy * 1.015, camera.c0 + 3.5, camera.r0 - 3.0,
                  rotation_y(np.radians(0.2)) @ camera.R, camera.T + np.array([0.05, -0.03, 0.1]))


def calibration_experiment(dolly=1.0, blur=BLUR, noise=NOISE, seed=0):
    """Render the rig by :func:`camtheory.images.rig_camera`, add sensor noise, and calibrate.

    Returns
    -------
    CalibrationExperiment
    """
    rig = calibration_rig()
    cam = rig_camera(dolly)
    img = degrade(render_faces(cam.P, rig.faces), blur=blur, noise=noise, rng=seed)
    guess = rough_guess(cam)
    return CalibrationExperiment(rig, cam, guess, img, calibrate(img, rig, guess.P))


def calibration_summary(exp):
    """Rows ``(quantity, true, estimated, error)`` comparing the calibration with the truth.

    The error is relative (%) for f sx and f sy, in pixels for c0, r0 and
    the skew, in degrees for the rotation (the "true" and "estimated"
    entries of that row are empty strings) and relative (%) for T.
    """
    cal, cam = exp.calibration, exp.camera
    W, Wt = cal.W, cam.W
    angle = np.degrees(rotation_difference(cal.R, cam.R))
    return [
        ("f sx (px)", Wt[0, 0], W[0, 0], f"{100 * (W[0, 0] / Wt[0, 0] - 1):+.2f} %"),
        ("f sy (px)", Wt[1, 1], W[1, 1], f"{100 * (W[1, 1] / Wt[1, 1] - 1):+.2f} %"),
        ("c0 (px)", Wt[0, 2], W[0, 2], f"{W[0, 2] - Wt[0, 2]:+.2f} px"),
        ("r0 (px)", Wt[1, 2], W[1, 2], f"{W[1, 2] - Wt[1, 2]:+.2f} px"),
        ("skew (px)", 0.0, W[0, 1], f"{W[0, 1]:+.2f} px"),
        ("rotation", "", "", f"{angle:.3f} deg (angle of R_est R_true^T)"),
        ("|T|", np.linalg.norm(cam.T), np.linalg.norm(cal.T),
         f"{100 * np.linalg.norm(cal.T - cam.T) / np.linalg.norm(cam.T):.2f} % (|T - T_true| / |T_true|)"),
    ]


# ----------------------------------------------------------------- one plane


class SinglePlane(NamedTuple):
    """Result of :func:`single_plane_experiment`.

    Attributes
    ----------
    face_index : int
    H : ndarray, shape (3, 3)
        Homography estimated from the face's detected corners.
    H_true : ndarray, shape (3, 3)
        ``P G`` of the true camera, same normalisation as H.
    fsx_fsy : (float, float)
        From :func:`camtheory.images.homography_intrinsics` with the true principal point.
    R, T : ndarray
        Face pose from :func:`camtheory.images.homography_pose` with the true W.
    R_true, T_true : ndarray
        The true face pose ``[R e1, R e2, R e1 x R e2]`` and ``R origin + T``.
    rectified : ndarray
        The image resampled on the face's plane coordinates.
    """

    face_index: int
    H: np.ndarray
    H_true: np.ndarray
    fsx_fsy: tuple
    R: np.ndarray
    T: np.ndarray
    R_true: np.ndarray
    T_true: np.ndarray
    rectified: np.ndarray


def single_plane_experiment(exp=None, face_index=1, output_side=300):
    """What one face of the rig determines: its homography, two interior parameters, its pose.

    Returns
    -------
    SinglePlane
    """
    exp = calibration_experiment() if exp is None else exp
    cal, rig, cam = exp.calibration, exp.rig, exp.camera
    sel = rig.face[cal.index] == face_index
    H = dlt_homography(rig.ab[cal.index][sel], cal.p[sel])
    face = rig.faces[face_index]
    Ht = plane_homography(cam.P, face.origin, face.e1, face.e2)
    Ht = Ht / np.linalg.norm(Ht)
    fs = homography_intrinsics(H, cam.c0, cam.r0)
    R, T = homography_pose(H, cam.W)
    r1, r2 = cam.R @ face.e1, cam.R @ face.e2
    R_true = np.column_stack([r1, r2, np.cross(r1, r2)])
    rect = rectify(exp.image, H, face.extent, (output_side, output_side))
    return SinglePlane(face_index, H, Ht, fs, R, T, R_true, cam.R @ face.origin + cam.T, rect)


# ----------------------------------------------------------------- affine fit against depth spread


class DollyExperiment(NamedTuple):
    """Result of :func:`dolly_experiment`; every array has one entry per dolly factor.

    Attributes
    ----------
    dolly, spread : ndarray
        Dolly factors and the rig's relative depth spreads ``max |zc - zbar| / zbar``.
    affine_rms : ndarray
        Residual (px) of ``AffineCamera.fit`` to the detected corners.
    affine_rms_exact : ndarray
        The same fit to exact projections: the model error alone.
    dlt_rms : ndarray
        Residual (px) of the perspective DLT to the detected corners: the detection noise.
    """

    dolly: np.ndarray
    spread: np.ndarray
    affine_rms: np.ndarray
    affine_rms_exact: np.ndarray
    dlt_rms: np.ndarray


def dolly_experiment(dollies=(1.0, 1.6, 2.5, 4.0, 7.0, 14.0, 30.0, 70.0), blur=BLUR, noise=NOISE, seed=0):
    """Calibrate the rig under a dolly zoom and fit an affine camera to the same correspondences.

    Returns
    -------
    DollyExperiment
    """
    rig = calibration_rig()
    out = []
    for k, dolly in enumerate(dollies):
        cam = rig_camera(dolly)
        img = degrade(render_faces(cam.P, rig.faces), blur=blur, noise=noise, rng=seed + k)
        cal = calibrate(img, rig, cam.P)
        fit = AffineCamera.fit(cal.X, cal.p)
        exact = AffineCamera.fit(rig.X, cam.project(rig.X))
        out.append((dolly, relative_depth_spread(cam, rig.X), fit.rms, exact.rms, cal.rms))
    return DollyExperiment(*(np.array(col) for col in zip(*out)))


# ----------------------------------------------------------------- ellipse and Chasles


class EllipseExperiment(NamedTuple):
    """Result of :func:`ellipse_experiment`.

    Attributes
    ----------
    camera : camtheory.camera.Camera
    H : ndarray, shape (3, 3)
        The plane-to-image homography.
    image : ndarray
    detection : camtheory.images.EllipseDetection
    true_ellipse : (ndarray, ndarray, float)
        Centre, semi-axes and angle of the exact image of the circle.
    centre_image : ndarray, shape (2,)
        Image of the circle's centre (not the ellipse's centre).
    ABCD : ndarray, shape (4, 2)
        Four points of the detected ellipse.
    t_abcd : ndarray, shape (4,)
        Their parameters on the detected ellipse.
    P_edges : ndarray, shape (M, 2)
        Edge pixels used as the fifth point (those away from A..D).
    t_edges : ndarray, shape (M,)
        Their parameters on the detected ellipse.
    cr_edges : ndarray, shape (M,)
        Chasles cross ratio from each edge pixel.
    t_fit, cr_fit : ndarray
        The same along the fitted ellipse.
    cr_true : float
        Cross ratio of the preimages of A..D on the circle (inscribed angles).
    """

    camera: object
    H: np.ndarray
    image: np.ndarray
    detection: object
    true_ellipse: tuple
    centre_image: np.ndarray
    ABCD: np.ndarray
    t_abcd: np.ndarray
    P_edges: np.ndarray
    t_edges: np.ndarray
    cr_edges: np.ndarray
    t_fit: np.ndarray
    cr_fit: np.ndarray
    cr_true: float


def _ellipse_parameter(points, center, axes, angle):
    """Eccentric anomaly of points with respect to an ellipse, in [0, 2 pi)."""
    c, s = np.cos(angle), np.sin(angle)
    d = points - center
    x = (c * d[:, 0] + s * d[:, 1]) / axes[0]
    y = (-s * d[:, 0] + c * d[:, 1]) / axes[1]
    return np.mod(np.arctan2(y, x), 2 * np.pi)


def ellipse_experiment(blur=BLUR, noise=NOISE, seed=0, t_abcd=(0.3, 1.6, 3.0, 4.4), exclusion_px=20.0):
    """A unit circle on the plane z = 0, seen obliquely; its ellipse detected; Chasles measured.

    Returns
    -------
    EllipseExperiment
    """
    R, T = look_at((1.0, -3.2, 3.0), (0.1, 0.1, 0.0), roll=np.radians(10.0))
    rows, cols = IMAGE_SHAPE
    cam = Camera(1.0, 600.0, 600.0, cols / 2, rows / 2, R, T)
    face = Face.make(disk_texture(1.0, 4.0, texels=400), (-2.0, -2.0, 0.0), (1, 0, 0), (0, 1, 0), (4.0, 4.0))
    img = degrade(render_faces(cam.P, [face], background=0.95), blur=blur, noise=noise, rng=seed)
    det = detect_ellipse(img)
    H = plane_homography(cam.P, face.origin, face.e1, face.e2)
    true_ellipse = ellipse_from_conic(homographies.transform_conic(H, conics.conic_from_ellipse((2.0, 2.0), (1.0, 1.0), 0.0)))
    t_abcd = np.asarray(t_abcd, dtype=float)
    ABCD = conics.ellipse_points(det.center, det.axes, det.angle, t_abcd)
    far = np.linalg.norm(det.edges[:, None] - ABCD[None], axis=2).min(axis=1) > exclusion_px
    P = det.edges[far]
    cr_edges = invariants.conic_cross_ratio(P, *ABCD)
    t_edges = _ellipse_parameter(P, det.center, det.axes, det.angle)
    t_fit = np.linspace(0, 2 * np.pi, 721)
    t_fit = t_fit[np.min(np.abs(np.angle(np.exp(1j * (t_fit[:, None] - t_abcd[None])))), axis=1) > 0.02]
    cr_fit = invariants.conic_cross_ratio(conics.ellipse_points(det.center, det.axes, det.angle, t_fit), *ABCD)
    pre = homographies.apply_homography(np.linalg.inv(H), ABCD) - 2.0  # plane coordinates about the circle's centre
    cr_true = invariants.inscribed_cross_ratio(np.arctan2(pre[:, 1], pre[:, 0]))
    order = np.argsort(t_edges)
    return EllipseExperiment(cam, H, img, det, true_ellipse, homographies.apply_homography(H, [2.0, 2.0]), ABCD, t_abcd,
                             P[order], t_edges[order], cr_edges[order], t_fit, cr_fit, cr_true)


# ----------------------------------------------------------------- ground plane


class GroundView(NamedTuple):
    """One view of :func:`ground_experiment`.

    Attributes
    ----------
    camera : camtheory.camera.Camera
    image : ndarray
    points : ndarray, shape (4, 2)
        Detected pixels of A, B, C, D.
    cross_ratio : float
    spacing : float
        ``|AB| / |BC|`` in the image.
    """

    camera: object
    image: np.ndarray
    points: np.ndarray
    cross_ratio: float
    spacing: float


#: Positions of A, B, C, D along the ground line b = 4 (plane units).
GROUND_LINE = (1.0, 2.0, 4.0, 7.0)
#: The two views: eye, target, roll (radians).
GROUND_VIEWS = (((-2.5, 4.6, 2.2), (4.5, 4.0, 0.0), 0.0), ((11.5, 1.0, 4.0), (3.5, 4.5, 0.0), np.radians(-12.0)))


def ground_experiment(views=GROUND_VIEWS, blur=BLUR, noise=NOISE, seed=0, n=8):
    """Four corners on one line of a checkerboard floor, detected in two views.

    Returns
    -------
    list of GroundView
        One per view.
    float
        The cross ratio on the ground, from the positions :data:`GROUND_LINE`.
    float
        The spacing ratio ``|AB| / |BC|`` on the ground.
    """
    floor = Face.make(checkerboard(n, n, 64), (0.0, 0.0, 0.0), (1, 0, 0), (0, 1, 0), (n, n))
    a = np.asarray(GROUND_LINE)
    XL = floor.point(np.column_stack([a, np.full(4, 4.0)]))
    rows, cols = IMAGE_SHAPE
    out = []
    for k, (eye, target, roll) in enumerate(views):
        R, T = look_at(eye, target, roll=roll)
        cam = Camera(1.0, 520.0, 520.0, cols / 2, rows / 2, R, T)
        img = degrade(render_faces(cam.P, [floor]), blur=blur, noise=noise, rng=seed + k)
        m = match_corners(detect_corners(img), XL, cam.P, 6.0)
        if len(m.index) != 4:
            raise ValueError(f"view {k}: found {len(m.index)} of the 4 points A, B, C, D")
        A, B, C, D = m.p
        out.append(GroundView(cam, img, m.p, float(invariants.cross_ratio(A, B, C, D, rtol=1e-2)),
                              float(np.linalg.norm(B - A) / np.linalg.norm(C - B))))
    truth = float(invariants.cross_ratio_1d(*a))
    return out, truth, float((a[1] - a[0]) / (a[2] - a[1]))
