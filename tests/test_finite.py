"""Tests for camtheory.finite: the finite camera, its geometry, and P on lines, conics and quadrics.

Oracles: chapter 3's Camera and projection (P = W [R T], camera_center, decompose_projection_matrix),
points constructed on each plane, cone and tangent circle independently of the function under test,
and the angle between two camera-frame rays computed with arccos.
"""

import numpy as np
import pytest

from camtheory import finite as F
from camtheory.camera import Camera, decompose_projection_matrix, project_homogeneous
from camtheory.conics import conic_from_ellipse, ellipse_points
from camtheory.projective import camera_center
from camtheory.rotations import euler_to_matrix

W = F.calibration_matrix(800.0, 780.0, 320.0, 240.0, skew=3.0)
R = euler_to_matrix(0.2, -0.3, 0.5)
C = np.array([1.0, -2.0, -8.0])
P = F.finite_camera(W, R, C)


def points_in_front(rng, n=50):
    """Object points 5 to 15 units in front of the camera."""
    Xc = np.column_stack([rng.uniform(-3, 3, (n, 2)), rng.uniform(5, 15, n)])
    return (Xc + R @ C) @ R  # X = R^T (Xc - T), T = -R C


def test_finite_camera_is_W_R_T_with_T_minus_R_C():
    assert np.allclose(P, W @ np.column_stack([R, -R @ C]))
    assert np.allclose(camera_center(P), C)
    d = decompose_projection_matrix(P)
    assert np.allclose(d.W, W) and np.allclose(d.R, R) and np.allclose(d.T, -R @ C)
    assert d.skew == pytest.approx(3.0)


def test_calibration_matrix_without_skew_is_chapter_3s_W():
    cam = Camera(10.0, 80.0, 78.0, 320.0, 240.0, R, -R @ C)
    assert np.array_equal(F.calibration_matrix(800.0, 780.0, 320.0, 240.0), cam.W)


@pytest.mark.parametrize("k", [1.0, -1.0, 1e-5, -3e4])
def test_depth_is_zc_for_any_scale_of_P_negative_included(rng, k):
    X = points_in_front(rng)
    zc = (X @ R.T - R @ C)[:, 2]
    assert np.allclose(F.depth(k * P, X), zc, rtol=1e-12)
    # w alone is not the depth: it changes sign with P.
    w = np.column_stack([X, np.ones(len(X))]) @ (k * P)[2]
    assert np.all(np.sign(w) == np.sign(k))


def test_depth_is_negative_behind_and_zero_on_the_principal_plane(rng):
    X = points_in_front(rng, 5)
    behind = 2 * C - X  # the point reflection through the centre
    assert np.all(F.depth(P, behind) < 0)
    plane = F.principal_plane(P)
    assert plane @ np.append(C, 1.0) == pytest.approx(0.0, abs=1e-12)
    assert np.allclose(np.column_stack([X, np.ones(5)]) @ plane, F.depth(P, X))


def test_principal_axis_points_forward_whatever_the_sign_of_P():
    for scale in (1.0, -2.0):
        assert np.allclose(F.principal_axis(scale * P), R[2])
    assert np.allclose(F.principal_point(P), [320.0, 240.0])
    assert np.allclose(F.principal_point(-5 * P), [320.0, 240.0])
    # The axis's points project to the principal point.
    assert np.allclose(project_homogeneous(P, C + 7.0 * F.principal_axis(P)), [[320.0, 240.0]])


def test_an_affine_camera_has_no_principal_plane():
    affine = np.array([[1.0, 0, 0, 5], [0, 1.0, 0, 6], [0, 0, 0, 1.0]])
    with pytest.raises(ValueError, match="P must be a finite camera"):
        F.depth(affine, [[0.0, 0, 1]])


def test_field_of_view_and_focal_length():
    assert F.field_of_view(320.0, 640.0) == pytest.approx(np.pi / 2)  # focal = half the width: 90 degrees
    fov = F.field_of_view(np.array([400.0, 800.0, 1600.0]), 640.0)
    assert np.all(np.diff(fov) < 0)  # a longer focal length sees less
    assert np.allclose(F.focal_length_for_field_of_view(fov, 640.0), [400.0, 800.0, 1600.0])
    # The same angle as the rays of two opposite edge pixels (principal point at the centre).
    W0 = F.calibration_matrix(800.0, 800.0, 320.0, 240.0)
    assert F.field_of_view(800.0, 640.0) == pytest.approx(F.ray_angle(W0, [0.0, 240.0], [640.0, 240.0])[0])
    with pytest.raises(ValueError, match="fov must lie in"):
        F.focal_length_for_field_of_view(np.pi, 640.0)
    with pytest.raises(ValueError, match="focal must be positive"):
        F.field_of_view(-1.0, 640.0)


def test_a_line_back_projects_to_the_plane_of_its_rays(rng):
    l = np.array([[1.0, 2.0, -900.0], [0.3, -1.0, 100.0]])
    planes = F.back_project_line(P, l)
    assert planes.shape == (2, 4) and np.allclose(np.linalg.norm(planes, axis=1), 1)
    assert np.allclose(planes @ np.append(C, 1.0), 0, atol=1e-12)  # through the centre
    for plane, line in zip(planes, l):
        Y = rng.normal(size=(10, 3)) * 5
        Y -= ((Y @ plane[:3] + plane[3]) / (plane[:3] @ plane[:3]))[:, None] * plane[:3]  # onto the plane
        x = np.column_stack([project_homogeneous(P, Y, return_mask=True)[0], np.ones(10)])
        assert np.allclose(x @ line / np.linalg.norm(line[:2]), 0, atol=1e-8)  # pixel distances from the line


def test_a_conic_back_projects_to_a_cone_with_its_vertex_at_the_centre(rng):
    Cc = conic_from_ellipse([300.0, 200.0], [50.0, 30.0], 0.3)
    Q = F.back_project_conic(P, Cc)
    assert np.allclose(Q, Q.T) and np.linalg.matrix_rank(Q, tol=1e-10) == 3
    assert np.allclose(Q @ np.append(C, 1.0), 0, atol=1e-12)
    # Points on the rays of the ellipse's pixels lie on the cone.
    pix = ellipse_points([300.0, 200.0], [50.0, 30.0], 0.3, rng.uniform(0, 2 * np.pi, 20))
    rays = np.column_stack([pix, np.ones(20)]) @ np.linalg.inv(W @ R).T  # directions of the rays, object frame
    X = C + rng.uniform(1, 20, (20, 1)) * rays
    Xh = np.column_stack([X, np.ones(20)])
    assert np.allclose(np.einsum("ni,ij,nj->n", Xh, Q, Xh), 0, atol=1e-9)
    # ... and a point off them does not.
    off = np.append(C + 10 * F.principal_axis(P), 1.0)
    assert abs(off @ Q @ off) > 1e-6


def test_the_outline_of_a_sphere_is_the_image_of_its_tangent_circle(rng):
    centre, radius = C + 10 * R[2] + [0.5, -0.4, 0.3], 1.5
    outline = F.quadric_outline(P, F.sphere_quadric(centre, radius))
    # The rays from C that touch the sphere touch it on a circle: centre m, radius s, in the plane normal to d.
    d = centre - C
    dist = np.linalg.norm(d)
    d /= dist
    m, s = centre - radius**2 / dist * d, radius * np.sqrt(1 - radius**2 / dist**2)
    e1 = np.cross(d, [1.0, 0.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(d, e1)
    t = rng.uniform(0, 2 * np.pi, 30)
    touch = m + s * (np.cos(t)[:, None] * e1 + np.sin(t)[:, None] * e2)
    assert np.allclose(np.linalg.norm(touch - centre, axis=1), radius)
    x = np.column_stack([project_homogeneous(P, touch), np.ones(30)])
    grad = 2 * x @ outline
    algebraic = np.einsum("ni,ij,nj->n", x, outline, x)
    assert np.allclose(algebraic / np.linalg.norm(grad[:, :2], axis=1), 0, atol=1e-9)  # pixel distances
    # The image of the sphere's centre lies inside (the other sign).
    xc = np.append(project_homogeneous(P, centre)[0], 1.0)
    assert np.sign(xc @ outline @ xc) != np.sign(np.append(project_homogeneous(P, m + 2 * s * e1)[0], 1.0)
                                                  @ outline @ np.append(project_homogeneous(P, m + 2 * s * e1)[0], 1.0))


def test_a_quadric_through_the_centre_has_no_proper_outline():
    with pytest.raises(ValueError, match="Q must not pass through the centre of P"):
        F.quadric_outline(P, F.sphere_quadric(C + [0.0, 0.0, 2.0], 2.0))
    with pytest.raises(ValueError, match="Q must be a non-degenerate quadric"):
        F.quadric_outline(P, np.diag([1.0, 1.0, -1.0, 0.0]))  # a cone
    with pytest.raises(ValueError, match="Q must be symmetric"):
        F.quadric_outline(P, np.eye(4) + np.triu(np.ones((4, 4)), 1))


def test_the_image_of_the_absolute_conic_depends_on_W_alone_and_gives_W_back():
    omega = F.image_of_absolute_conic(W)
    assert np.allclose(omega, np.linalg.inv(W @ W.T))
    assert np.all(np.linalg.eigvalsh(omega) > 0)  # no real point on it
    for scale in (1.0, -3.0, 1e-8):
        assert np.allclose(F.intrinsics_from_absolute_conic(scale * omega), W)
    with pytest.raises(ValueError, match="omega must be definite"):
        F.intrinsics_from_absolute_conic(np.diag([1.0, -1.0, 1.0]))


def test_zhangs_constraints_hold_for_the_homography_of_any_plane():
    omega = F.image_of_absolute_conic(W)
    for angles in ((0.3, 0.2, 0.1), (-1.0, 0.4, 2.0)):
        Rp = euler_to_matrix(*angles)
        H = W @ np.column_stack([Rp[:, 0], Rp[:, 1], [0.2, -0.1, 5.0]])
        h1, h2 = H[:, 0], H[:, 1]
        assert h1 @ omega @ h2 == pytest.approx(0.0, abs=1e-12)
        assert h1 @ omega @ h1 == pytest.approx(h2 @ omega @ h2, rel=1e-12)


def test_ray_angle_is_the_angle_between_the_camera_frame_rays(rng):
    p1, p2 = rng.uniform(0, 640, (20, 2)), rng.uniform(0, 640, (20, 2))
    d1 = np.column_stack([p1, np.ones(20)]) @ np.linalg.inv(W).T
    d2 = np.column_stack([p2, np.ones(20)]) @ np.linalg.inv(W).T
    cos = np.sum(d1 * d2, axis=1) / np.linalg.norm(d1, axis=1) / np.linalg.norm(d2, axis=1)
    assert np.allclose(F.ray_angle(W, p1, p2), np.arccos(cos), atol=1e-12)
    # x1^T omega x2 over the norms is the same cosine.
    omega = F.image_of_absolute_conic(W)
    x1, x2 = np.column_stack([p1, np.ones(20)]), np.column_stack([p2, np.ones(20)])
    num = np.einsum("ni,ij,nj->n", x1, omega, x2)
    den = np.sqrt(np.einsum("ni,ij,nj->n", x1, omega, x1) * np.einsum("ni,ij,nj->n", x2, omega, x2))
    assert np.allclose(num / den, cos)
    # Rays a thousandth of a pixel apart keep their angle (arccos would give 0 or noise).
    tiny = F.ray_angle(W, [320.0, 240.0], [320.001, 240.0])[0]
    assert tiny == pytest.approx(np.arctan(0.001 / 800.0), rel=1e-9)
