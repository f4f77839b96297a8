"""Figures of chapter 9 draw what the numeric modules compute (camtheory.figures.real_cameras)."""

import numpy as np

from camtheory import distortion, finite, poses
from camtheory.figures import real_cameras as F


def test_the_grid_figure_draws_each_line_through_its_lens():
    fig = F.distorted_grid_figure(k1_values=(-0.3, 0.3), n=5)
    lines = F.grid_lines(5)
    for ax, k1 in zip(fig.axes, (-0.3, 0.3)):
        solid = [l for l in ax.lines if l.get_linestyle() == "-"]
        assert len(solid) == len(lines) == 10
        for artist, xn in zip(solid, lines):
            expected = distortion.to_pixels(distortion.distort(xn, [k1, 0, 0, 0, 0]), F.CAMERA_W)
            assert np.allclose(artist.get_xydata(), expected)
    # Barrel pulls the corner of the sensor in, pincushion pushes it out.
    corner = lambda ax: np.abs(np.vstack([l.get_xydata() for l in ax.lines if l.get_linestyle() == "-"])[:, 0] - 282).max()
    assert corner(fig.axes[0]) < 282 < corner(fig.axes[1])


def test_the_undistortion_error_grows_towards_the_corners():
    fig = F.undistortion_error_figure(step=20)
    moved, error = (ax.images[0].get_array() for ax in fig.axes[:2] if ax.images)
    centre = tuple(s // 2 for s in moved.shape)
    assert moved[0, 0] > 10 * moved[centre] and moved[0, 0] > 20  # pixels
    assert error[0, 0] > -4 > error[centre]  # log10 of pixels: 5 fixed-point steps leave 1e-2 px at the corner


def test_the_back_projected_plane_is_P_transpose_l():
    fig = F.back_projection_figure(line=(1.0, -0.6, -0.3))
    plane = finite.back_project_line(np.hstack([np.eye(3), np.zeros((3, 1))]), [1.0, -0.6, -0.3])[0]
    patch = fig.axes[0].collections[0]
    vertices = np.asarray(patch._vec[:3].T)  # the triangle C, and the far ends of two rays
    assert len(vertices) == 3
    assert np.allclose(vertices @ plane[:3] + plane[3], 0, atol=1e-12)


def test_the_pose_chain_places_the_camera_by_the_composed_pose():
    fig = F.pose_chain_figure()
    ax = fig.axes[0]
    G_wb = poses.pose_matrix(poses.rpy_to_matrix(0.0, 0.0, np.radians(30.0)), [3.0, 1.2, 0.0])
    G_wc = poses.compose_poses(G_wb, poses.pose_matrix(F._R_BC, [0.3, 0.0, 1.4]))
    R_wc, C = poses.pose_parts(G_wc)
    starts = [np.array([l.get_data_3d()[i][0] for i in range(3)]) for l in ax.lines]
    assert any(np.allclose(s, C) for s in starts)
    # The camera looks forward and down: its optical axis has a negative world z component.
    assert R_wc[2, 2] < 0
    R, T = poses.pose_parts(poses.invert_pose(G_wc))
    assert np.allclose(R @ C + T, 0)


def test_the_animation_passes_through_no_distortion():
    anim = F.distortion_animation(n_frames=49)
    assert anim.n_frames == 49
    texts = []
    for k in (0, 24, 48):
        anim._func(k)
        texts.append(anim._fig.axes[0].get_title())
    assert "barrel" in texts[0] and "no distortion" in texts[1] and "pincushion" in texts[2]
