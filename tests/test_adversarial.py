"""Adversarial QA of the numeric core, across its modules: what a hostile or careless caller can throw at it.

The first part is a matrix: every public function of the numeric core is called once with good
arguments, and then once per numeric argument with that argument corrupted (None, text, complex,
booleans, NaN, infinity, a wrong shape). Each corrupted call must raise a ValueError whose message
names the argument and says what was expected and what was received. A test checks that the matrix
calls every public function, class and method of the numeric core.

The later parts hold the regression tests that concern several modules at once (one depth rule, one
rotation tolerance, one error format, memory layouts, every projection path to the same pixels).
Regression tests of one module's hostile input live in that module's test file, in a section of
their own.
"""

import inspect
import re
import warnings

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import camtheory
from camtheory import affine, approximations, camera, conics, frames, homographies, invariants, pinhole, rotations
from camtheory import distortion, finite, poses, projective
from camtheory.affine import AffineCamera
from camtheory.images import lens_calibration, pose
from camtheory.camera import Camera
from reference import (
    C0, ELLIPSE, F, FAN, H0, MATRIX_CAMERA, MATRIX_R, MATRIX_T, MATRIX_X, ON_ELLIPSE, P_AFFINE, Q0, ROW0, SX, SY,
)

# The matrix scene (reference.py): one camera, five points, a conic, a quaternion, a homography.
R0, T0, CAM, X0 = MATRIX_R, MATRIX_T, MATRIX_CAMERA, MATRIX_X
# ... and for chapter 9: normalised points and pixels, two lenses, a pose, a sphere in front, six points for PnP,
# and one rendered view of the chapter's board.
XN0, PIX0 = 0.3 * X0[:, :2], CAM.project(X0)
LENS0, FISHEYE0 = np.array([-0.2, 0.05, 0.001, -0.0005, 0.01]), np.array([0.05, -0.01, 0.002, -0.0003])
G0 = poses.pose_matrix(R0, T0)
SPHERE0 = finite.sphere_quadric(CAM.center + 6 * R0[2], 0.5)
X6 = np.vstack([X0, [[0.2, -0.7, 0.1], [0.6, 0.4, 0.8]]])
BOARD = lens_calibration.board_views(1)
BOARD_IMAGE = lens_calibration.render_board_views(BOARD, noise=0.0)[0]


def _call(fn, **kwargs):
    return fn(**kwargs)


# (id, function, good keyword arguments, numeric arguments to corrupt)
CALLS = [
    ("pinhole.image_plane_point", pinhole.image_plane_point, dict(Xc=X0 + [0, 0, 5], f=F), ["Xc", "f"]),
    ("pinhole.thin_lens_image_distance", pinhole.thin_lens_image_distance, dict(f=0.05, zo=[2.0, 3.0]), ["f", "zo"]),
    ("pinhole.thin_lens_object_distance", pinhole.thin_lens_object_distance, dict(f=0.05, zi=[0.06, 0.07]), ["f", "zi"]),
    ("pinhole.image_distance_excess", pinhole.image_distance_excess, dict(f=0.05, zo=[2.0, 3.0]), ["f", "zo"]),
    ("frames.object_to_camera", frames.object_to_camera, dict(X=X0, R=R0, T=T0), ["X", "R", "T"]),
    ("frames.camera_to_image", frames.camera_to_image, dict(Xc=X0 + [0, 0, 5], f=F), ["Xc", "f"]),
    ("frames.image_to_pixel", frames.image_to_pixel, dict(U=X0[:, :2], sx=SX, sy=SY, c0=C0, r0=ROW0),
     ["U", "sx", "sy", "c0", "r0"]),
    ("frames.pixel_to_image", frames.pixel_to_image, dict(p=X0[:, :2], sx=SX, sy=SY, c0=C0, r0=ROW0),
     ["p", "sx", "sy", "c0", "r0"]),
    ("frames.collinearity", frames.collinearity, dict(X=X0, f=F, sx=SX, sy=SY, c0=C0, r0=ROW0, R=R0, T=T0),
     ["X", "f", "sx", "sy", "c0", "r0", "R", "T"]),
    ("frames.look_at", frames.look_at, dict(eye=[3.0, -2.0, 1.5], target=[0.5, 0.4, 0.2], up=[0.0, 0.1, 1.0], roll=0.3),
     ["eye", "target", "up", "roll"]),
    ("camera.intrinsic_matrix", camera.intrinsic_matrix, dict(f=F, sx=SX, sy=SY, c0=C0, r0=ROW0),
     ["f", "sx", "sy", "c0", "r0"]),
    ("camera.exterior_matrix", camera.exterior_matrix, dict(R=R0, T=T0), ["R", "T"]),
    ("camera.project_homogeneous", camera.project_homogeneous, dict(P=CAM.P, X=X0), ["P", "X"]),
    ("camera.decompose_projection_matrix", camera.decompose_projection_matrix, dict(P=CAM.P), ["P"]),
    ("projective.point_at_infinity", projective.point_at_infinity, dict(d=X0), ["d"]),
    ("projective.vanishing_point", projective.vanishing_point, dict(P=CAM.P, d=X0 + [0, 0, 1]), ["P", "d"]),
    ("projective.to_pixels", projective.to_pixels, dict(x=X0 + [0, 0, 1]), ["x"]),
    ("projective.join", projective.join, dict(x1=X0, x2=X0[::-1] + [0.5, 0, 0]), ["x1", "x2"]),
    ("projective.meet", projective.meet, dict(l1=X0, l2=X0[::-1] + [0.5, 0, 0]), ["l1", "l2"]),
    ("projective.is_on_line", projective.is_on_line, dict(x=X0, l=X0[::-1] + [0.5, 0, 0], rtol=1e-9), ["x", "l", "rtol"]),
    ("projective.camera_center", projective.camera_center, dict(P=CAM.P), ["P"]),
    ("projective.back_project", projective.back_project, dict(P=CAM.P, p=X0[:, :2] * 100), ["P", "p"]),
    ("projective.hartley_normalization", projective.hartley_normalization, dict(pts=X0), ["pts"]),
    ("Camera", Camera, dict(f=F, sx=SX, sy=SY, c0=C0, r0=ROW0, R=R0, T=T0), ["f", "sx", "sy", "c0", "r0", "R", "T"]),
    ("Camera.from_P", Camera.from_P, dict(P=CAM.P, f=F, skew_rtol=1e-9), ["P", "f", "skew_rtol"]),
    ("Camera.from_euler", Camera.from_euler, dict(f=F, sx=SX, sy=SY, c0=C0, r0=ROW0, omega=0.1, phi=0.2, kappa=0.3, T=T0),
     ["f", "omega", "phi", "kappa", "T"]),
    ("Camera.project", CAM.project, dict(X=X0), ["X"]),
    ("Camera.project weak zbar", CAM.project, dict(X=X0, model="weak_perspective", zbar=6.0), ["X", "zbar"]),
    ("Camera.project scaled s", CAM.project, dict(X=X0, model="scaled_orthographic", s=1.5), ["X", "s"]),
    ("Camera.project affine Xbar", CAM.project, dict(X=X0, model="affine", Xbar=[0, 0, 0]), ["X", "Xbar"]),
    ("Camera.project para Xbar", CAM.project, dict(X=X0, model="paraperspective", Xbar=[0, 0, 0]), ["X", "Xbar"]),
    ("Camera.projection_matrix", CAM.projection_matrix, dict(model="paraperspective", X=X0), ["X"]),
    ("Camera.affine_camera", CAM.affine_camera, dict(model="affine", X=X0), ["X"]),
    ("Camera.depth", CAM.depth, dict(X=X0), ["X"]),
    ("Camera.to_camera", CAM.to_camera, dict(X=X0), ["X"]),
    ("approximations.weak_perspective_matrix", approximations.weak_perspective_matrix,
     dict(W=CAM.W, R=R0, T=T0, zbar=6.0), ["W", "R", "T", "zbar"]),
    ("approximations.orthographic_matrix", approximations.orthographic_matrix,
     dict(sx=SX, sy=SY, c0=C0, r0=ROW0, R=R0, T=T0), ["sx", "sy", "c0", "r0", "R", "T"]),
    ("approximations.scaled_orthographic_matrix", approximations.scaled_orthographic_matrix,
     dict(sx=SX, sy=SY, c0=C0, r0=ROW0, R=R0, T=T0, s=0.5), ["sx", "s", "R", "T"]),
    ("approximations.paraperspective_matrix", approximations.paraperspective_matrix,
     dict(W=CAM.W, R=R0, T=T0, Xbar=[0.1, 0, 0]), ["W", "R", "T", "Xbar"]),
    ("approximations.project_affine_matrix", approximations.project_affine_matrix, dict(P=P_AFFINE, X=X0), ["P", "X"]),
    ("approximations.relative_depth_spread", approximations.relative_depth_spread, dict(camera=CAM, X=X0), ["X"]),
    ("affine.affine_matrix", affine.affine_matrix, dict(W=CAM.W, R=R0, T=T0, Xbar=[0.1, 0, 0]), ["W", "R", "T", "Xbar"]),
    ("AffineCamera", AffineCamera, dict(M=np.ones((2, 3)), v=[1.0, 2.0]), ["M", "v"]),
    ("AffineCamera.project", AffineCamera(np.ones((2, 3)), [1.0, 2.0]).project, dict(X=X0), ["X"]),
    ("AffineCamera.project_relative", AffineCamera(np.ones((2, 3)), [1.0, 2.0]).project_relative, dict(Xrel=X0), ["Xrel"]),
    ("AffineCamera.relative", AffineCamera.relative, dict(X=X0, p=X0[:, :2], Xr=[0, 0, 0], pr=[0, 0]),
     ["X", "p", "Xr", "pr"]),
    ("AffineCamera.from_P", AffineCamera.from_P, dict(P=P_AFFINE), ["P"]),
    ("AffineCamera.fit", AffineCamera.fit, dict(X=X0, p=CAM.project(X0, "weak_perspective")), ["X", "p"]),
    ("rotations.rotation_x", rotations.rotation_x, dict(omega=0.3), ["omega"]),
    ("rotations.rotation_y", rotations.rotation_y, dict(phi=0.3), ["phi"]),
    ("rotations.rotation_z", rotations.rotation_z, dict(kappa=0.3), ["kappa"]),
    ("rotations.euler_to_matrix", rotations.euler_to_matrix, dict(omega=0.1, phi=0.2, kappa=0.3), ["omega", "phi", "kappa"]),
    ("rotations.matrix_to_euler", rotations.matrix_to_euler, dict(R=R0, gimbal_tol=1e-12), ["R", "gimbal_tol"]),
    ("rotations.axis_angle_to_matrix", rotations.axis_angle_to_matrix, dict(axis=[1.0, 2, 3], theta=0.4), ["axis", "theta"]),
    ("rotations.half_angle_from_tangent", rotations.half_angle_from_tangent, dict(t=0.3), ["t"]),
    ("rotations.matrix_to_axis_angle", rotations.matrix_to_axis_angle, dict(R=R0), ["R"]),
    ("rotations.quaternion_to_matrix", rotations.quaternion_to_matrix, dict(q=Q0), ["q"]),
    ("rotations.matrix_to_quaternion", rotations.matrix_to_quaternion, dict(R=R0), ["R"]),
    ("rotations.axis_angle_to_quaternion", rotations.axis_angle_to_quaternion, dict(axis=[1.0, 2, 3], theta=0.4),
     ["axis", "theta"]),
    ("rotations.quaternion_to_axis_angle", rotations.quaternion_to_axis_angle, dict(q=Q0), ["q"]),
    ("rotations.quaternion_multiply", rotations.quaternion_multiply, dict(p=Q0, q=Q0[::-1]), ["p", "q"]),
    ("rotations.quaternion_conjugate", rotations.quaternion_conjugate, dict(q=Q0), ["q"]),
    ("rotations.rodrigues_parts", rotations.rodrigues_parts, dict(axis=[0.3, 0.2, 1.0], v=X0), ["axis", "v"]),
    ("rotations.rodrigues_rotate", rotations.rodrigues_rotate, dict(axis=[0.3, 0.2, 1.0], theta=0.7, v=X0),
     ["axis", "theta", "v"]),
    ("rotations.quaternion_rotate", rotations.quaternion_rotate, dict(q=Q0, v=X0), ["q", "v"]),
    ("rotations.slerp", rotations.slerp, dict(q0=Q0, q1=Q0[::-1], t=0.3), ["q0", "q1", "t"]),
    ("rotations.euler_interpolate", rotations.euler_interpolate, dict(e0=[0.1, 0.2, 0.3], e1=[0.3, 0.2, 0.1], t=0.3),
     ["e0", "e1", "t"]),
    ("rotations.euler_angular_velocity_jacobian", rotations.euler_angular_velocity_jacobian,
     dict(omega=0.1, phi=0.2, kappa=0.3, h=1e-6), ["omega", "phi", "kappa", "h"]),
    ("rotations.is_rotation", rotations.is_rotation, dict(R=R0, atol=1e-9), ["atol"]),
    ("rotations.rotation_difference", rotations.rotation_difference,
     dict(Ra=R0, Rb=rotations.euler_to_matrix(0.1, 0.2, 0.3)), ["Ra", "Rb"]),
    ("invariants.cross_ratio", invariants.cross_ratio, dict(A=[0.0, 0], B=[1.0, 2], C=[2.0, 4], D=[3.0, 6], rtol=1e-8),
     ["A", "B", "C", "D", "rtol"]),
    ("invariants.cross_ratio_1d", invariants.cross_ratio_1d, dict(a=0.0, b=1.0, c=2.0, d=3.0, rtol=1e-8),
     ["a", "b", "c", "d", "rtol"]),
    ("invariants.pencil_cross_ratio", invariants.pencil_cross_ratio,
     dict(O=[0.0, 0], A=[1.0, 0], B=[1.0, 1], C=[0.0, 1], D=[-1.0, 1]), ["O", "A", "B", "C", "D"]),
    ("invariants.pencil_cross_ratio_angles", invariants.pencil_cross_ratio_angles, dict(t1=0.0, t2=0.5, t3=1.0, t4=2.0),
     ["t1", "t2", "t3", "t4"]),
    ("invariants.line_intersection", invariants.line_intersection,
     dict(P1=[0.0, 0], d1=[1.0, 0], P2=[0.0, 1], d2=[1.0, 1]), ["P1", "d1", "P2", "d2"]),
    ("invariants.conic_cross_ratio", invariants.conic_cross_ratio,
     dict(P=ON_ELLIPSE[0], A=ON_ELLIPSE[1], B=ON_ELLIPSE[2], C=ON_ELLIPSE[3], D=ON_ELLIPSE[4], conic=ELLIPSE),
     ["P", "A", "B", "C", "D", "conic"]),
    ("invariants.inscribed_cross_ratio", invariants.inscribed_cross_ratio, dict(theta=[0.2, 1.1, 2.9, 4.0]), ["theta"]),
    ("conics.fit_conic", conics.fit_conic, dict(points=ON_ELLIPSE), ["points"]),
    ("conics.conic_from_ellipse", conics.conic_from_ellipse, dict(center=[0.0, 1], axes=[2.0, 1], angle=0.3),
     ["center", "axes", "angle"]),
    ("conics.ellipse_points", conics.ellipse_points, dict(center=[0.0, 1], axes=[2.0, 1], angle=0.3, t=[0.0, 1]),
     ["center", "axes", "angle", "t"]),
    ("conics.is_on_conic", conics.is_on_conic, dict(C=ELLIPSE, points=ON_ELLIPSE, rtol=1e-8, atol=0.0),
     ["C", "points", "rtol", "atol"]),
    ("conics.conic_residual", conics.conic_residual, dict(C=ELLIPSE, points=ON_ELLIPSE), ["C", "points"]),
    ("conics.conic_length_scale", conics.conic_length_scale, dict(C=ELLIPSE), ["C"]),
    ("homographies.apply_homography", homographies.apply_homography, dict(H=H0, pts=ON_ELLIPSE), ["H", "pts"]),
    ("homographies.transform_conic", homographies.transform_conic, dict(H=H0, C=ELLIPSE), ["H", "C"]),

] + [
    # Chapter 9: distortion, the finite camera, poses (numeric core) and pose and calibration (camtheory.images).
    ("distortion.distort", distortion.distort, dict(xn=XN0, coefficients=LENS0), ["xn", "coefficients"]),
    ("distortion.distortion_jacobian", distortion.distortion_jacobian, dict(xn=XN0, coefficients=LENS0),
     ["xn", "coefficients"]),
    ("distortion.coefficient_jacobian", distortion.coefficient_jacobian, dict(xn=XN0), ["xn"]),
    ("distortion.undistort", distortion.undistort, dict(xd=XN0, coefficients=LENS0, return_mask=False),
     ["xd", "coefficients"]),
    ("distortion.undistort_fixed_point", distortion.undistort_fixed_point,
     dict(xd=XN0, coefficients=LENS0, iterations=5), ["xd", "coefficients", "iterations"]),
    ("distortion.fold_radius", distortion.fold_radius, dict(coefficients=LENS0), ["coefficients"]),
    ("distortion.fisheye_distort", distortion.fisheye_distort, dict(xn=XN0, coefficients=FISHEYE0), ["xn", "coefficients"]),
    ("distortion.fisheye_undistort", distortion.fisheye_undistort, dict(xd=XN0, coefficients=FISHEYE0),
     ["xd", "coefficients"]),
    ("distortion.normalize_pixels", distortion.normalize_pixels, dict(p=PIX0, W=CAM.W), ["p", "W"]),
    ("distortion.to_pixels", distortion.to_pixels, dict(xn=XN0, W=CAM.W), ["xn", "W"]),
    ("distortion.project_distorted", distortion.project_distorted,
     dict(X=X0, W=CAM.W, R=R0, T=T0, coefficients=LENS0, model="brown"), ["X", "W", "R", "T", "coefficients"]),
    ("distortion.undistort_pixels", distortion.undistort_pixels, dict(p=PIX0, W=CAM.W, coefficients=LENS0),
     ["p", "W", "coefficients"]),
    ("finite.calibration_matrix", finite.calibration_matrix, dict(fsx=800.0, fsy=780.0, c0=C0, r0=ROW0, skew=2.0),
     ["fsx", "fsy", "c0", "r0", "skew"]),
    ("finite.finite_camera", finite.finite_camera, dict(W=CAM.W, R=R0, C=CAM.center), ["W", "R", "C"]),
    ("finite.principal_plane", finite.principal_plane, dict(P=CAM.P), ["P"]),
    ("finite.principal_axis", finite.principal_axis, dict(P=CAM.P), ["P"]),
    ("finite.principal_point", finite.principal_point, dict(P=CAM.P), ["P"]),
    ("finite.depth", finite.depth, dict(P=CAM.P, X=X0), ["P", "X"]),
    ("finite.field_of_view", finite.field_of_view, dict(focal=800.0, size=640.0), ["focal", "size"]),
    ("finite.focal_length_for_field_of_view", finite.focal_length_for_field_of_view, dict(fov=0.8, size=640.0),
     ["fov", "size"]),
    ("finite.back_project_line", finite.back_project_line, dict(P=CAM.P, l=[1.0, 2.0, -900.0]), ["P", "l"]),
    ("finite.back_project_conic", finite.back_project_conic, dict(P=CAM.P, C=ELLIPSE), ["P", "C"]),
    ("finite.sphere_quadric", finite.sphere_quadric, dict(center=[0.1, 0.2, 0.3], radius=0.5), ["center", "radius"]),
    ("finite.quadric_outline", finite.quadric_outline, dict(P=CAM.P, Q=SPHERE0), ["P", "Q"]),
    ("finite.image_of_absolute_conic", finite.image_of_absolute_conic, dict(W=CAM.W), ["W"]),
    ("finite.intrinsics_from_absolute_conic", finite.intrinsics_from_absolute_conic,
     dict(omega=finite.image_of_absolute_conic(CAM.W)), ["omega"]),
    ("finite.ray_angle", finite.ray_angle, dict(W=CAM.W, p1=PIX0, p2=PIX0[::-1]), ["W", "p1", "p2"]),
    ("poses.pose_matrix", poses.pose_matrix, dict(R=R0, T=T0), ["R", "T"]),
    ("poses.pose_parts", poses.pose_parts, dict(G=G0), ["G"]),
    ("poses.compose_poses", poses.compose_poses, dict(G_ab=G0, G_bc=G0), ["G_ab", "G_bc"]),
    ("poses.invert_pose", poses.invert_pose, dict(G=G0), ["G"]),
    ("poses.transform_points", poses.transform_points, dict(G=G0, X=X0), ["G", "X"]),
    ("poses.camera_to_world", poses.camera_to_world, dict(R=R0, T=T0), ["R", "T"]),
    ("poses.world_to_camera", poses.world_to_camera, dict(R_wc=R0.T, C=CAM.center), ["R_wc", "C"]),
    ("poses.rpy_to_matrix", poses.rpy_to_matrix, dict(roll=0.1, pitch=0.2, yaw=0.3), ["roll", "pitch", "yaw"]),
    ("poses.matrix_to_rpy", poses.matrix_to_rpy, dict(R=R0), ["R"]),
    ("poses.zyz_to_matrix", poses.zyz_to_matrix, dict(alpha=0.1, beta=0.2, gamma=0.3), ["alpha", "beta", "gamma"]),
    ("poses.matrix_to_zyz", poses.matrix_to_zyz, dict(R=R0), ["R"]),
    ("poses.skew_matrix", poses.skew_matrix, dict(w=[0.1, 0.2, 0.3]), ["w"]),
    ("poses.small_rotation", poses.small_rotation, dict(w=[0.01, 0.02, 0.03]), ["w"]),
    ("poses.so3_exp", poses.so3_exp, dict(w=[0.1, 0.2, 0.3]), ["w"]),
    ("poses.so3_log", poses.so3_log, dict(R=R0), ["R"]),
    ("poses.se3_exp", poses.se3_exp, dict(xi=[1.0, 2.0, 3.0, 0.1, 0.2, 0.3]), ["xi"]),
    ("poses.se3_log", poses.se3_log, dict(G=G0), ["G"]),
    ("pose.pnp_linear", pose.pnp_linear, dict(X=X6, p=CAM.project(X6), W=CAM.W, coefficients=np.zeros(5)),
     ["X", "p", "W", "coefficients"]),
    ("pose.refine_pose", pose.refine_pose, dict(X=X6, p=CAM.project(X6), W=CAM.W, R=R0, T=T0, coefficients=None),
     ["X", "p", "W", "R", "T"]),
    ("pose.solve_pnp", pose.solve_pnp, dict(X=X6, p=CAM.project(X6), W=CAM.W), ["X", "p", "W"]),
    ("lens_calibration.zhang_constraints", lens_calibration.zhang_constraints, dict(H=H0), ["H"]),
    ("lens_calibration.board_views", lens_calibration.board_views, dict(n_views=3, square=1.0, distance=12.0, reach=0.4),
     ["n_views", "square", "distance", "reach"]),
    ("lens_calibration.detect_board", lens_calibration.detect_board,
     dict(image=BOARD_IMAGE, predicted=BOARD.pixels(0), max_distance=5.0), ["image", "predicted", "max_distance"]),
]

#: The modules of the numeric core, whose public functions the matrix must call.
NUMERIC_CORE = (pinhole, frames, camera, projective, approximations, affine, rotations, invariants, conics, homographies,
                distortion, finite, poses, pose, lens_calibration)

#: Public callables of the numeric core that the matrix does not call, each with the reason.
NOT_IN_THE_MATRIX = {
    "camera.ProjectionDecomposition": "a result type: built by decompose_projection_matrix, which the matrix calls",
    "camera.Model": "a record type: the entries of camera.MODEL_TABLE, which Camera.project calls for every model",
    "frames.BehindCameraWarning": "a warning class",
    "camera.BehindCameraWarning": "a warning class (frames' own, re-exported)",
    "rotations.GimbalLockWarning": "a warning class",
    "pose.PoseEstimate": "a result type: built by refine_pose and solve_pnp, which the matrix calls",
    "lens_calibration.LensCalibration": "a result type: built by calibrate_lens",
    "lens_calibration.BoardViews": "a result type: built by board_views, which the matrix calls",
    "BoardViews.pixels": "a method of board_views' result: project_distorted, which the matrix calls",
    "lens_calibration.zhang_intrinsics": "takes a list of homographies: its bad input is tested in "
                                         "test_pose_calibration.py (too few views, views that do not fix omega)",
    "lens_calibration.calibrate_lens": "takes lists of views: its bad input is tested in test_pose_calibration.py "
                                       "(points off the board's plane, too few views)",
    "lens_calibration.render_board_views": "takes a BoardViews; renders ten images (seconds): the images are "
                                           "checked in test_pose_calibration.py",
    "lens_calibration.LensExperiment": "a result type: built by lens_experiment",
    "lens_calibration.lens_experiment": "takes counts only (n_views, seed); renders and calibrates ten views (seconds): "
                                        "drawn by figures.real_cameras.lens_views_figure, whose test runs it",
}


def public_callables():
    """``(id, object)`` of every public function, class and public method of the numeric core."""
    for module in NUMERIC_CORE:
        short = module.__name__.rpartition(".")[2]
        for name in module.__all__:
            obj = getattr(module, name)
            if inspect.isfunction(obj):
                yield f"{short}.{name}", obj
            elif inspect.isclass(obj):
                yield f"{short}.{name}", obj
                for attr, member in vars(obj).items():
                    if attr.startswith("_") or isinstance(member, property):
                        continue
                    member = getattr(member, "__func__", member)  # classmethod, staticmethod
                    if inspect.isfunction(member):
                        yield f"{name}.{attr}", member


def uncovered(calls):
    """The ids of the public callables that no entry of `calls` calls (and that have no reason not to)."""
    called = {getattr(fn, "__func__", fn) for _, fn, _, _ in calls}
    return sorted({name for name, obj in public_callables() if obj not in called and name not in NOT_IN_THE_MATRIX})

CORRUPTIONS = {
    "None": lambda a: None,
    "text": lambda a: np.asarray(a).astype(str),
    "complex": lambda a: np.asarray(a) + 0j,  # even a zero imaginary part is refused, not dropped
    "bool": lambda a: np.asarray(a) != 0,
    "nan": lambda a: _poison(a, np.nan),
    "inf": lambda a: _poison(a, -np.inf),
    "wrong_shape": lambda a: np.stack([np.asarray(a, dtype=float)] * 2, axis=-1),
}


def _poison(a, value):
    arr = np.array(a, dtype=float)
    arr.flat[arr.size // 2] = value
    return arr


#: Arguments documented to take any shape or to broadcast as batches: a stacked copy is a valid batch.
BATCHED = {
    "pinhole.thin_lens_image_distance": {"zo"},
    "pinhole.thin_lens_object_distance": {"zi"},
    "pinhole.image_distance_excess": {"zo"},
    "rotations.rotation_x": {"omega"},
    "rotations.rotation_y": {"phi"},
    "rotations.rotation_z": {"kappa"},
    "rotations.euler_to_matrix": {"omega", "phi", "kappa"},
    "rotations.axis_angle_to_matrix": {"theta"},
    "rotations.axis_angle_to_quaternion": {"theta"},
    "rotations.half_angle_from_tangent": {"t"},
    "rotations.slerp": {"t"},
    "finite.field_of_view": {"focal", "size"},
    "finite.focal_length_for_field_of_view": {"fov", "size"},
    "poses.rpy_to_matrix": {"roll", "pitch", "yaw"},
    "poses.zyz_to_matrix": {"alpha", "beta", "gamma"},
    "rotations.rodrigues_rotate": {"theta"},
    "rotations.euler_interpolate": {"t"},
    "invariants.cross_ratio": {"A", "B", "C", "D"},
    "invariants.cross_ratio_1d": {"a", "b", "c", "d"},
    "invariants.pencil_cross_ratio": {"O", "A", "B", "C", "D"},
    "invariants.pencil_cross_ratio_angles": {"t1", "t2", "t3", "t4"},
    "invariants.line_intersection": {"P1", "d1", "P2", "d2"},
    "invariants.conic_cross_ratio": {"P", "A", "B", "C", "D"},
    "conics.ellipse_points": {"t"},
    "conics.is_on_conic": {"points"},
    "conics.conic_residual": {"points"},
    "homographies.apply_homography": {"pts"},
}


def _defaults_to_none(fn, name):
    """True if None is the documented 'not given' value of the argument."""
    param = inspect.signature(fn).parameters.get(name)
    return param is not None and param.default is None


def _cases():
    for cid, fn, good, names in CALLS:
        for name in names:
            for how in CORRUPTIONS:
                if how == "wrong_shape" and name in BATCHED.get(cid, ()):
                    continue
                if how == "None" and _defaults_to_none(fn, name):
                    continue
                yield pytest.param(fn, good, name, how, id=f"{cid}-{name}-{how}")


def test_the_matrix_calls_every_public_function_of_the_numeric_core():
    # A public function added without an entry in CALLS would escape the corrupted-input checks.
    assert uncovered(CALLS) == []
    names = {name for name, _ in public_callables()}
    assert set(NOT_IN_THE_MATRIX) <= names, f"stale exemptions: {sorted(set(NOT_IN_THE_MATRIX) - names)}"


def test_the_coverage_check_can_fail():
    without = [c for c in CALLS if c[1] not in (frames.look_at, AffineCamera.fit)]
    assert uncovered(without) == ["AffineCamera.fit", "frames.look_at"]


@pytest.mark.parametrize("cid, fn, good, names", [pytest.param(*c, id=c[0]) for c in CALLS])
def test_every_call_in_the_matrix_succeeds_with_good_arguments(cid, fn, good, names):
    # Otherwise a corrupted call could "pass" by failing for an unrelated reason.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fn(**good)


@pytest.mark.parametrize("fn, good, name, how", list(_cases()))
def test_corrupted_argument_raises_value_error_naming_it(fn, good, name, how):
    kwargs = dict(good)
    kwargs[name] = CORRUPTIONS[how](good[name])
    with pytest.raises(ValueError) as info:
        with warnings.catch_warnings():
            # A ComplexWarning or RuntimeWarning instead of the error is a failure too.
            warnings.simplefilter("error")
            fn(**kwargs)
    message = str(info.value)
    assert re.search(rf"(?<![\w.]){re.escape(name)}(?![\w])", message), f"{name!r} not named in: {message}"
    assert "must" in message and "got" in message, f"expected vs received missing in: {message}"


# -- empty point sets and flags ---------------------------------------------------------------------------

_AFFINE_CAM = AffineCamera(np.ones((2, 3)), [1.0, 2.0])
EMPTY3, EMPTY2 = np.zeros((0, 3)), np.zeros((0, 2))
EMPTY_CALLS = [
    ("pinhole.image_plane_point", lambda: pinhole.image_plane_point(EMPTY3, F), "Xc"),
    ("frames.object_to_camera", lambda: frames.object_to_camera(EMPTY3, R0, T0), "X"),
    ("frames.camera_to_image", lambda: frames.camera_to_image(EMPTY3, F), "Xc"),
    ("frames.image_to_pixel", lambda: frames.image_to_pixel(EMPTY2, SX, SY, C0, ROW0), "U"),
    ("frames.pixel_to_image", lambda: frames.pixel_to_image(EMPTY2, SX, SY, C0, ROW0), "p"),
    ("frames.collinearity", lambda: frames.collinearity(EMPTY3, F, SX, SY, C0, ROW0, R0, T0), "X"),
    ("camera.project_homogeneous", lambda: camera.project_homogeneous(CAM.P, EMPTY3), "X"),
    ("Camera.depth", lambda: CAM.depth(EMPTY3), "X"),
    ("Camera.to_camera", lambda: CAM.to_camera(EMPTY3), "X"),
    ("Camera.projection_matrix", lambda: CAM.projection_matrix("affine", EMPTY3), "X"),
    ("Camera.affine_camera", lambda: CAM.affine_camera("paraperspective", EMPTY3), "X"),
    ("approximations.project_affine_matrix", lambda: approximations.project_affine_matrix(P_AFFINE, EMPTY3), "X"),
    ("AffineCamera.project", lambda: _AFFINE_CAM.project(EMPTY3), "X"),
    ("AffineCamera.project_relative", lambda: _AFFINE_CAM.project_relative(EMPTY3), "Xrel"),
    ("AffineCamera.relative", lambda: AffineCamera.relative(EMPTY3, EMPTY2, [0, 0, 0], [0, 0]), "X"),
] + [(f"Camera.project {m}", (lambda m=m: CAM.project(EMPTY3, m, **({"s": 1.0} if m == "scaled_orthographic" else {}))), "X")
     for m in camera.MODELS]


@pytest.mark.parametrize("call, name", [pytest.param(c, n, id=i) for i, c, n in EMPTY_CALLS])
def test_project_rejects_empty_points(call, name):
    # (0, 3) used to give a (0, 2) result (or, for the linear models, a message about centroids).
    with pytest.raises(ValueError, match=rf"{name} must hold at least one point.*got shape \(0, [23]\)"):
        call()


@pytest.mark.parametrize("flag", ["no", 1, None, np.array([True])])
@pytest.mark.parametrize("call", [
    lambda flag: pinhole.image_plane_point(X0 + [0, 0, 5], F, return_mask=flag),
    lambda flag: frames.camera_to_image(X0 + [0, 0, 5], F, return_mask=flag),
    lambda flag: frames.collinearity(X0, F, SX, SY, C0, ROW0, R0, T0, return_mask=flag),
    lambda flag: camera.project_homogeneous(CAM.P, X0, return_mask=flag),
    lambda flag: CAM.project(X0, return_mask=flag),
    lambda flag: CAM.project(X0, "weak_perspective", return_mask=flag),
], ids=["image_plane_point", "camera_to_image", "collinearity", "project_homogeneous", "project", "project_weak"])
def test_return_mask_must_be_a_bool(call, flag):
    # return_mask="no" is truthy: it used to return the (p, mask) tuple the caller said "no" to.
    with pytest.raises(ValueError, match="return_mask must be True or False"):
        call(flag)


# -- depths: one rule per point; magnitudes: no overflow to inf or NaN -------------------------------------

IDENTITY_CAM = Camera(F, SX, SY, C0, ROW0, np.eye(3), np.zeros(3))
NEAR_CENTRE = np.array([[1e-8, -2e-8, 1e-7]])  # a tiny scene near the centre: a well-defined image
FAR_POINT = np.array([[1e6, 0.0, 1.0]])
PROJECTORS = {
    "camera_to_image": lambda X: frames.camera_to_image(X, F, return_mask=True)[0],
    "image_plane_point": lambda X: pinhole.image_plane_point(X, F, return_mask=True)[0],
    "collinearity": lambda X: frames.collinearity(X, F, SX, SY, C0, ROW0, np.eye(3), np.zeros(3), return_mask=True)[0],
    "project_homogeneous": lambda X: camera.project_homogeneous(IDENTITY_CAM.P, X, return_mask=True)[0],
    "Camera.project": lambda X: IDENTITY_CAM.project(X, return_mask=True)[0],
}


@pytest.mark.parametrize("project", PROJECTORS.values(), ids=PROJECTORS.keys())
def test_zero_depth_rule_does_not_depend_on_the_rest_of_the_batch(project):
    # The tolerance used to be relative to the largest coordinate of the whole batch, so this point
    # projected on its own but "lay on the camera plane" next to a point a million units away.
    alone = project(NEAR_CENTRE)
    together = project(np.vstack([NEAR_CENTRE, FAR_POINT]))
    np.testing.assert_array_equal(together[:1], alone)
    # A point on the camera plane still raises, batch or not.
    with pytest.raises(ValueError, match="must not lie on the camera plane"):
        project(np.vstack([NEAR_CENTRE, [[1.0, 1.0, 0.0]], FAR_POINT]))


def test_huge_scene_projects_like_the_same_scene_at_unit_scale():
    # Perspective is unchanged when X and T scale together, and P is homogeneous. Sums of products
    # used to overflow to inf, and inf / inf gave NaN pixels with only a RuntimeWarning.
    expected = CAM.project(X0)
    big = 2.0**1015  # about 4e305: f sx times it overflows
    cam = Camera(F, SX, SY, C0, ROW0, R0, T0 * 2.0**200)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        np.testing.assert_allclose(frames.collinearity(X0 * big, F, SX, SY, C0, ROW0, R0, T0 * big), expected,
                                   rtol=1e-13)
        np.testing.assert_allclose(camera.project_homogeneous(cam.P * 2.0**800, X0 * 2.0**200), expected, rtol=1e-13)
        np.testing.assert_allclose(cam.project(X0 * 2.0**200), expected, rtol=1e-13)
        np.testing.assert_allclose(camera.project_homogeneous(CAM.P / 2.0**1000, X0), expected, rtol=1e-13)


def test_image_coordinates_do_not_overflow_when_f_over_zc_would():
    # f / zc = 1e310 used to overflow before the multiplication by xc = 1e-10 brought it back.
    Xc = [[1e-10, -1e-10, 1e-10]]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        np.testing.assert_allclose(frames.camera_to_image(Xc, 1e300), [[1e300, -1e300]], rtol=1e-15)
        np.testing.assert_allclose(pinhole.image_plane_point(Xc, 1e300), [[1e300, -1e300]], rtol=1e-15)


@pytest.mark.parametrize("call, name", [
    (lambda: CAM.project(X0 * 1e306, "weak_perspective", zbar=1.0), "X"),
    (lambda: CAM.project(X0 * 1e307, "orthographic"), "X"),
    (lambda: frames.object_to_camera([[1.7e308, 1.7e308, 0.0]], rotations.rotation_z(-np.pi / 4), T0), "X"),
    (lambda: frames.image_to_pixel([[1e307, 1.0]], 1e3, 1.0, 0.0, 0.0), "U"),
    (lambda: frames.pixel_to_image([[1e300, 1.0]], 1e-10, 1.0, 0.0, 0.0), "p"),
    (lambda: frames.camera_to_image([[1e10, 1.0, 1.0]], 1e300), "f"),
], ids=["weak_perspective", "orthographic", "object_to_camera", "image_to_pixel", "pixel_to_image", "camera_to_image"])
def test_result_beyond_float64_raises_instead_of_returning_inf(call, name):
    with pytest.raises(ValueError, match=rf"{name} must be small enough for .* to fit in float64"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # the overflow itself; the error is what counts
            call()


@pytest.mark.parametrize("f, sx", [(1e200, 1e200), (1e-200, 1e-200)], ids=["overflow", "underflow"])
def test_f_sx_product_must_be_finite_and_nonzero(f, sx):
    # Camera(1e200, 1e200, ...) used to build W with an inf entry (NaN pixels); 1e-200 * 1e-200 = 0 built a
    # singular W, which the f, sx != 0 checks were there to prevent.
    for call in (lambda: Camera(f, sx, SY, C0, ROW0, R0, T0), lambda: camera.intrinsic_matrix(f, sx, SY, C0, ROW0),
                 lambda: frames.collinearity(X0, f, sx, SY, C0, ROW0, R0, T0)):
        with pytest.raises(ValueError, match="f and sx must have a product f sx .* finite and nonzero"):
            call()


# -- every message: the argument, what was expected, what was received ---------------------------------------

SEMANTIC_ERRORS = [
    ("camera plane", lambda: frames.camera_to_image([[1.0, 2.0, 0.0]], F), "Xc"),
    ("camera plane P", lambda: CAM.project([CAM.center + R0[0]]), "X"),
    ("singular W", lambda: camera.intrinsic_matrix(F, 0.0, SY, C0, ROW0), "sx"),
    ("reflection", lambda: camera.exterior_matrix(np.diag([1.0, 1, -1]), T0), "R"),
    ("not orthonormal", lambda: camera.exterior_matrix(R0 * 1.01, T0), "R"),
    ("P rank 2", lambda: camera.project_homogeneous(np.vstack([CAM.P[:2], CAM.P[0]]), X0), "P"),
    ("P singular block", lambda: camera.decompose_projection_matrix(np.hstack([np.ones((3, 3)), np.ones((3, 1))])), "P"),
    ("skew", lambda: Camera.from_P(np.hstack([[[1.0, 3, 0], [0, 1, 0], [0, 0, 1]], np.ones((3, 1))])), "P"),
    ("unknown model", lambda: CAM.project(X0, "fisheye"), "model"),
    ("perspective affine_camera", lambda: CAM.affine_camera("perspective"), "model"),
    ("unused reference", lambda: CAM.project(X0, "perspective", zbar=5.0), "zbar"),
    ("two references", lambda: CAM.project(X0, "weak_perspective", zbar=5.0, Xbar=[0, 0, 0]), "zbar"),
    ("missing reference", lambda: CAM.projection_matrix("affine"), "X"),
    ("zbar behind", lambda: CAM.project(X0, "weak_perspective", zbar=-1.0), "zbar"),
    ("centroid behind", lambda: CAM.project(X0, "paraperspective", Xbar=2 * CAM.center), "Xbar"),
    ("s zero", lambda: CAM.project(X0, "scaled_orthographic", s=0.0), "s"),
    ("not an intrinsic W", lambda: approximations.weak_perspective_matrix(np.ones((3, 3)), R0, T0, 6.0), "W"),
    ("affine P perspective", lambda: AffineCamera.from_P(CAM.P), "P"),
    ("fit 3 points", lambda: AffineCamera.fit(X0[:3], X0[:3, :2]), "X"),
    ("fit coplanar", lambda: AffineCamera.fit(X0 * [1, 1, 0], X0[:, :2]), "X"),
    ("fit lengths", lambda: AffineCamera.fit(X0, X0[:4, :2]), "X"),
    ("zero axis", lambda: rotations.axis_angle_to_matrix([0.0, 0, 0], 1.0), "axis"),
    ("zero quaternion", lambda: rotations.quaternion_to_matrix([0.0, 0, 0, 0]), "q"),
    ("broadcast", lambda: rotations.euler_to_matrix(np.ones(2), np.ones(3), 0.0), "omega"),
    ("negative gimbal_tol", lambda: rotations.matrix_to_euler(R0, gimbal_tol=-1.0), "gimbal_tol"),
    ("coinciding points", lambda: invariants.cross_ratio([0.0, 0], [0.0, 0], [1.0, 0], [2.0, 0]), "A"),
    ("all coincide", lambda: invariants.cross_ratio_1d(1.0, 1.0, 1.0, 1.0), "a"),
    ("not collinear", lambda: invariants.cross_ratio([0.0, 0], [1.0, 0], [2.0, 0], [3.0, 1]), "A"),
    ("point at the centre", lambda: invariants.pencil_cross_ratio(*FAN[:2], FAN[0], *FAN[3:]), "B"),
    ("coinciding lines", lambda: invariants.pencil_cross_ratio_angles(0.0, 1.0, np.pi, 2.0), "t1"),
    ("parallel lines", lambda: invariants.line_intersection([0.0, 0], [1.0, 1], [1.0, 0], [2.0, 2]), "d1"),
    ("zero direction", lambda: invariants.line_intersection([0.0, 0], [0.0, 0], [1.0, 0], [2.0, 2]), "d1"),
    ("few conic points", lambda: invariants.fit_conic(ON_ELLIPSE[:4]), "points"),
    ("no unique conic", lambda: invariants.fit_conic([[0.0, 0], [1, 1], [2, 2], [3, 3], [4, 4]]), "points"),
    ("line pair", lambda: invariants.fit_conic([[0.0, 0], [1, 0], [2, 0], [0, 1], [1, 2]]), "points"),
    ("off the conic", lambda: invariants.conic_cross_ratio(ON_ELLIPSE[0] + 0.1, *ON_ELLIPSE[1:], conic=ELLIPSE), "P"),
    ("degenerate conic", lambda: invariants.conic_cross_ratio(*ON_ELLIPSE, conic=np.diag([1.0, -1, 0])), "conic"),
    ("asymmetric conic", lambda: invariants.conic_length_scale(ELLIPSE + np.triu(np.ones((3, 3)), 1)), "C"),
    ("singular H", lambda: invariants.apply_homography(np.diag([1.0, 1, 0]), ON_ELLIPSE), "H"),
    ("to infinity", lambda: invariants.apply_homography([[0.0, 0, 1], [0, 1, 0], [1, 0, 0]], [[0.0, 1.0]]), "pts"),
    ("negative axes", lambda: invariants.conic_from_ellipse([0.0, 0], [1.0, -1], 0.0), "axes"),
    ("object in the focal plane", lambda: pinhole.thin_lens_image_distance(1.0, [2.0, 1.0]), "zo"),
    ("no real object", lambda: pinhole.thin_lens_object_distance(1.0, 0.5), "zi"),
    ("unknown pinhole model", lambda: pinhole.image_plane_point([0.0, 0, 1], 1.0, model="pinhole"), "model"),
]


@pytest.mark.parametrize("call, name", [pytest.param(c, n, id=i) for i, c, n in SEMANTIC_ERRORS])
def test_every_error_message_names_the_argument_and_states_expected_and_received(call, name):
    with pytest.raises(ValueError) as info:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", camtheory.BehindCameraWarning)
            call()
    message = str(info.value)
    assert re.match(rf"(lines |points )?{re.escape(name)}\b", message), f"message does not start with {name!r}: {message}"
    assert " must " in message and "got" in message, f"expected vs received missing in: {message}"


# -- nearly orthonormal R: one documented tolerance everywhere -----------------------------------------------

R_TAKERS = {
    "Camera": lambda R: Camera(F, SX, SY, C0, ROW0, R, T0),
    "exterior_matrix": lambda R: camera.exterior_matrix(R, T0),
    "object_to_camera": lambda R: frames.object_to_camera(X0, R, T0),
    "collinearity": lambda R: frames.collinearity(X0, F, SX, SY, C0, ROW0, R, T0),
    "weak_perspective_matrix": lambda R: approximations.weak_perspective_matrix(CAM.W, R, T0, 6.0),
    "orthographic_matrix": lambda R: approximations.orthographic_matrix(SX, SY, C0, ROW0, R, T0),
    "paraperspective_matrix": lambda R: approximations.paraperspective_matrix(CAM.W, R, T0, [0, 0, 0]),
    "affine_matrix": lambda R: affine.affine_matrix(CAM.W, R, T0, [0, 0, 0]),
    "matrix_to_euler": lambda R: rotations.matrix_to_euler(R),
    "matrix_to_axis_angle": lambda R: rotations.matrix_to_axis_angle(R),
    "matrix_to_quaternion": lambda R: rotations.matrix_to_quaternion(R),
}


@pytest.mark.parametrize("size", [1e-9, 1e-7, 3e-7, 1e-6, 3e-6, 1e-5])
def test_nearly_orthonormal_R_is_judged_by_the_documented_tolerance_everywhere(size):
    # Accepted exactly when max|R^T R - I| <= ROTATION_ATOL (1e-6), by every function that takes R.
    from camtheory._validate import ROTATION_ATOL

    rng = np.random.default_rng(int(size * 1e10))
    R = R0 + size * rng.uniform(-1, 1, (3, 3))
    deviation = np.abs(R.T @ R - np.eye(3)).max()
    accepted = deviation <= ROTATION_ATOL
    assert bool(rotations.is_rotation(R, atol=ROTATION_ATOL)) == accepted
    for name, call in R_TAKERS.items():
        if accepted:
            call(R)
        else:
            with pytest.raises(ValueError, match=r"R must be orthonormal \(R\^T R = I to within 1e-06\)"):
                call(R)


# -- properties over the whole float64 range ------------------------------------------------------------------

FAST = settings(max_examples=60, deadline=None)
exponents = st.integers(-1000, 1000)  # powers of two from about 1e-301 to 1e301


@FAST
@given(e=exponents, p_exp=exponents)
def test_perspective_pixels_do_not_depend_on_the_unit_of_length_or_the_scale_of_P(e, p_exp):
    # Scaling X and T together changes no pixel, nor does scaling P; every path must agree to rounding.
    assume(abs(e + p_exp) <= 1000)  # the last column of P is scaled by both
    k, m = 2.0**e, 2.0**p_exp
    expected = CAM.project(X0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        np.testing.assert_allclose(frames.collinearity(X0 * k, F, SX, SY, C0, ROW0, R0, T0 * k), expected, rtol=1e-12)
        P = CAM.P * m
        P[:, 3] *= k
        np.testing.assert_allclose(camera.project_homogeneous(P, X0 * k), expected, rtol=1e-12)
        np.testing.assert_allclose(Camera.from_P(CAM.P * m, f=F).project(X0), expected, rtol=1e-11)


# -- memory layouts, read-only and integer inputs -----------------------------------------------------------

def _values(result):
    """The numbers in a result, whatever its type, as a list of float arrays."""
    if isinstance(result, Camera):
        return [result.P]
    if isinstance(result, AffineCamera):
        return [result.M, result.v]
    if isinstance(result, tuple):
        return [v for item in result for v in _values(item)]
    return [np.asarray(result, dtype=float)]


def _layouts(a):
    """Read-only, strided (non-contiguous), Fortran-ordered and, when exact, integer versions of `a`."""
    arr = np.array(a, dtype=float)
    if arr.ndim == 0:
        return {}
    readonly = arr.copy()
    readonly.setflags(write=False)
    out = {
        "readonly": readonly,
        "strided": np.repeat(arr[..., None], 3, axis=-1)[..., 1],
        "fortran": np.asfortranarray(arr),
        "transposed_twice": np.ascontiguousarray(arr.T).T,
        "list": arr.tolist(),
    }
    if np.all(arr == np.round(arr)):
        out["int"] = arr.astype(np.int64)
    return out


def _layout_cases():
    for cid, fn, good, names in CALLS:
        for name in names:
            for how in _layouts(good[name]):
                yield pytest.param(fn, good, name, how, id=f"{cid}-{name}-{how}")


@pytest.mark.parametrize("fn, good, name, how", list(_layout_cases()))
def test_memory_layout_and_integer_dtype_do_not_change_the_result(fn, good, name, how):
    expected = _values(fn(**good))
    kwargs = dict(good)
    kwargs[name] = _layouts(good[name])[how]
    before = np.array(kwargs[name], dtype=float)
    got = _values(fn(**kwargs))
    for g, e in zip(got, expected):
        # BLAS may sum in another order for another layout: equal to rounding (the inputs are of size 1).
        np.testing.assert_allclose(g, e, rtol=1e-14, atol=1e-14 * max(1.0, float(np.abs(e).max(initial=0.0))))
    # Inputs are never written to.
    np.testing.assert_array_equal(np.array(kwargs[name], dtype=float), before)


def test_integer_scene_projects_like_its_float_copy():
    # Integer arrays everywhere: W from ints, R the integer identity, X and T integer.
    X = np.array([[0, 0, 0], [1, 2, 3], [-4, 5, 6]])
    cam_int = Camera(2, 100, 100, 320, 240, np.eye(3, dtype=int), np.array([1, -1, 20]))
    cam_float = Camera(2.0, 100.0, 100.0, 320.0, 240.0, np.eye(3), np.array([1.0, -1.0, 20.0]))
    np.testing.assert_array_equal(cam_int.P, cam_float.P)
    for model in camera.MODELS:
        np.testing.assert_array_equal(cam_int.project(X, model), cam_float.project(X.astype(float), model))
    assert invariants.cross_ratio([0, 0], [1, 2], [2, 4], [3, 6]) == pytest.approx(4 / 3, rel=1e-15)
    np.testing.assert_array_equal(rotations.matrix_to_quaternion(np.eye(3, dtype=int)), [1.0, 0, 0, 0])
    np.testing.assert_array_equal(rotations.quaternion_to_matrix([0, 0, 0, 2]), np.diag([-1.0, -1, 1]))


# -- every path to the same pixels ---------------------------------------------------------------------------

@FAST
@given(seed=st.integers(0, 2**32 - 1), f_sign=st.sampled_from([-1.0, 1.0]), sx_sign=st.sampled_from([-1.0, 1.0]),
       log_zbar=st.floats(0, 4), log_spread=st.floats(-3, -0.5))
def test_every_projection_path_agrees(seed, f_sign, sx_sign, log_zbar, log_spread):
    # Camera.project, project_homogeneous(P), collinearity, each model's matrix (through
    # project_affine_matrix, project_homogeneous and AffineCamera.from_P), affine_camera, and a
    # decomposition of a rescaled P: one scene, the same pixels.
    rng = np.random.default_rng(seed)
    R = rotations.quaternion_to_matrix(rng.normal(size=4))
    f, sx, sy = f_sign * rng.uniform(0.1, 50), sx_sign * rng.uniform(10, 1e4), rng.uniform(10, 1e4)
    c0, r0 = rng.uniform(-1e3, 1e3, 2)
    zbar = 10.0**log_zbar
    X = rng.normal(size=(6, 3)) * zbar * 10.0**log_spread
    T = np.append(rng.normal(size=2) * zbar / 5, 0.0)
    T[2] = zbar - R[2] @ X.mean(axis=0)
    cam = Camera(f, sx, sy, c0, r0, R, T)
    assume(np.all(cam.depth(X) > 0))
    p = cam.project(X)
    tol = dict(rtol=1e-12, atol=1e-12 * float(np.abs(p).max()))
    np.testing.assert_allclose(camera.project_homogeneous(cam.P, X), p, **tol)
    np.testing.assert_allclose(frames.collinearity(X, f, sx, sy, c0, r0, R, T), p, **tol)
    for model in camera.MODELS[1:]:
        pm = cam.project(X, model)
        P = cam.projection_matrix(model, X)
        Xin = X - X.mean(axis=0) if model == "affine" else X  # eq. 17 acts on centroid-relative points
        tol = dict(rtol=1e-12, atol=1e-12 * float(np.abs(pm).max()))
        np.testing.assert_allclose(approximations.project_affine_matrix(P, Xin), pm, **tol)
        np.testing.assert_allclose(camera.project_homogeneous(P, Xin), pm, **tol)
        np.testing.assert_allclose(AffineCamera.from_P(P).project(Xin), pm, **tol)
        np.testing.assert_allclose(cam.affine_camera(model, X).project(X), pm, **tol)
    scale = 10.0 ** rng.uniform(-200, 200) * rng.choice([-1.0, 1.0])
    again, _ = Camera.from_P(cam.P * scale, f=abs(f)).project(X, return_mask=True)  # a mirrored W flips depths
    np.testing.assert_allclose(again, p, rtol=1e-10, atol=1e-10 * float(np.abs(p).max()))


def test_subnormal_inputs_are_rescaled_not_flushed():
    # A P of subnormal size made lambda subnormal too (digits lost, or a false "camera plane"), and
    # rescaling factors formed as 2.0**-e overflowed to inf for subnormal lengths.
    P_tiny = CAM.P * 1e-318  # subnormal: P_tiny itself has lost digits, its exact rescaling has not
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        np.testing.assert_allclose(camera.project_homogeneous(P_tiny, X0),
                                   camera.project_homogeneous(np.ldexp(P_tiny, 1060), X0), rtol=1e-15)
        f = 5e-324 * 4  # the fourth subnormal
        assert pinhole.thin_lens_image_distance(f, 2 * f) == 2 * f
        assert pinhole.thin_lens_object_distance(f, 2 * f) == 2 * f
