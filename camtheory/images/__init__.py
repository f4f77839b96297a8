"""Images: form synthetic pictures through each camera model, and read cameras and conics back.

This optional layer uses scikit-image (``import camtheory`` does not load it).
It closes the loop between the equations of chapters 3-7 and pixels, one
submodule per job; every public name is importable from here:

* ``camtheory.images.render``: forming images -- :class:`Face`,
  :func:`render_faces` (inverse warping with ``skimage.transform.warp``),
  :func:`degrade`, :func:`rectify`;
* ``camtheory.images.rig``: the calibration object -- :func:`calibration_rig`,
  :func:`rig_camera`;
* ``camtheory.images.calibration``: reading cameras back --
  :func:`detect_corners`, :func:`match_corners`, the normalised DLT
  (:func:`dlt_projection_matrix`, :func:`dlt_homography`), :func:`calibrate`,
  and what one plane fixes (:func:`homography_intrinsics`,
  :func:`homography_pose`);
* ``camtheory.images.ellipses``: conics -- :func:`detect_ellipse` (Canny edges
  and ``skimage.measure.EllipseModel``) and :func:`ellipse_from_conic`;
* ``camtheory.images.pose``: the pose of a known object (PnP) --
  :func:`pnp_linear`, :func:`refine_pose`, :func:`solve_pnp` (chapter 9);
* ``camtheory.images.lens_calibration``: calibration with distortion from
  views of a plane -- :func:`zhang_intrinsics`, :func:`calibrate_lens`, and
  the synthetic views of chapter 9 (:func:`board_views`,
  :func:`render_board_views`, :func:`detect_board`);
* :mod:`camtheory.images.experiments`: the experiments of chapter 8, chaining
  the above; ``camtheory.figures.images`` draws their results.

Notes
-----
* Pixels are ``(c, r)``: column, row, as everywhere in camtheory; an image
  array is indexed ``image[r, c]`` and the integer coordinates are pixel
  centres (scikit-image's convention, whose ``(x, y)`` is our ``(c, r)``).
* Image shapes are ``(rows, cols)``; images are float arrays in [0, 1].
* A projection matrix used for rendering must give ``lambda > 0`` for points
  in front of the camera (``P = W M`` does, and so does the output of
  :func:`dlt_projection_matrix`).
* ``look_at``, ``relative_depth_spread`` and ``rotation_difference`` live in
  their chapters (:mod:`camtheory.frames`, :mod:`camtheory.approximations`,
  :mod:`camtheory.rotations`) and are importable from here too.
"""

from camtheory.approximations import relative_depth_spread
from camtheory.frames import look_at
from camtheory.images import calibration, ellipses, lens_calibration, pose, render, rig
from camtheory.images.calibration import (
    DLT_RTOL,
    INTRINSICS_RTOL,
    SUBSPACE_RTOL,
    Calibration,
    Matches,
    calibrate,
    detect_corners,
    dlt_homography,
    dlt_projection_matrix,
    hartley_normalization,
    homography_intrinsics,
    homography_pose,
    match_corners,
    match_pixels,
    reprojection_errors,
)
from camtheory.images.ellipses import EllipseDetection, detect_ellipse, ellipse_from_conic
from camtheory.images.render import (
    IMAGE_SHAPE,
    Face,
    checkerboard,
    degrade,
    disk_texture,
    face_matrix,
    model_matrix,
    plane_homography,
    rectify,
    render_faces,
)
from camtheory.images.lens_calibration import (
    BoardViews,
    LensCalibration,
    LensExperiment,
    board_views,
    calibrate_lens,
    detect_board,
    lens_experiment,
    render_board_views,
    zhang_constraints,
    zhang_intrinsics,
)
from camtheory.images.pose import PoseEstimate, pnp_linear, refine_pose, solve_pnp
from camtheory.images.rig import Rig, calibration_rig, rig_camera
from camtheory.rotations import rotation_difference

#: Every public name of the submodules, and the three that live in their chapters.
__all__ = [
    *render.__all__, *rig.__all__, *calibration.__all__, *ellipses.__all__, *pose.__all__, *lens_calibration.__all__,
    "look_at", "relative_depth_spread", "rotation_difference",
]
