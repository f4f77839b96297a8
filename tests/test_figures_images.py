"""Chapter 8: the experiments (camtheory.images.experiments) return the right data, their figures
(camtheory.figures.images) the right artists.

The numbers are checked against oracles written here (Camera.project, the
inscribed-angle theorem, the true camera), not against the figure code.
"""

import os

import numpy as np
import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

from matplotlib.figure import Figure  # noqa: E402
from matplotlib.image import AxesImage  # noqa: E402
from matplotlib.quiver import Quiver  # noqa: E402

from camtheory.figures import images as F  # noqa: E402
from camtheory.images import experiments as E  # noqa: E402


def _images(ax):
    return [a for a in ax.get_children() if isinstance(a, AxesImage)]


@pytest.fixture(scope="module")
def cal_exp():
    return E.calibration_experiment()


def test_gallery_camera_puts_the_plane_centre_off_axis_by_the_requested_pixels():
    for d in (1.6, 12.0):
        cam = E.gallery_camera(d, offset_px=(-90.0, -50.0))
        np.testing.assert_allclose(cam.project([0.0, 0.0, 0.0])[0], [cam.c0 - 90, cam.r0 - 50], atol=0.05)
        # Dolly zoom: f grows with the distance, so the image keeps its size.
        assert cam.f == pytest.approx(0.55 * d)


def test_model_images_outlines_are_the_models_projections():
    data = E.model_images(3.0, output_width=60)
    corners = data.face.point([[0, 0], [1, 0], [1, 1], [0, 1]])
    for model, _ in E.GALLERY_MODELS:
        np.testing.assert_allclose(data.outlines[model], data.camera.project(corners, model), atol=1e-8)
        img = data.images[model]
        assert img.shape[1] == 60 and img.std() > 0.05  # a real picture, not a flat panel
    assert 0 < data.spread < 1


def test_model_images_figure_structure():
    fig = F.model_images_figure(distance=12.0, output_width=60)
    assert isinstance(fig, Figure)
    axes = fig.axes
    assert len(axes) == 4
    assert all(len(_images(ax)) == 1 for ax in axes)
    assert [ax.get_title().split("\n")[0] for ax in axes] == [name for _, name in E.GALLERY_MODELS]


def test_calibration_experiment_and_summary(cal_exp):
    cam, cal = cal_exp.camera, cal_exp.calibration
    rows = dict((r[0], r) for r in E.calibration_summary(cal_exp))
    assert rows["f sx (px)"][1] == cam.W[0, 0]
    assert abs(rows["f sx (px)"][2] / cam.W[0, 0] - 1) < 0.01
    assert float(rows["rotation"][3].split()[0]) < 0.5
    assert cal.W[0, 0] == rows["f sx (px)"][2]


def test_calibration_figure_structure(cal_exp):
    fig = F.calibration_figure(cal_exp)
    ax, ax2 = fig.axes
    assert len(_images(ax)) == 1
    # detections, one marker set per face, reprojections
    assert len(ax.get_lines()) == 1 + len(cal_exp.rig.faces) + 1
    quivers = [c for c in ax2.get_children() if isinstance(c, Quiver)]
    assert sum(q.N for q in quivers) == len(cal_exp.calibration.index)


def test_single_plane_experiment_and_figure(cal_exp):
    plane = E.single_plane_experiment(cal_exp, output_side=64)
    cam = cal_exp.camera
    assert plane.fsx_fsy[0] == pytest.approx(cam.W[0, 0], rel=0.03)
    np.testing.assert_allclose(plane.T, plane.T_true, atol=0.01 * np.linalg.norm(cam.T))
    assert plane.rectified.shape == (64, 64)
    # The rectified face is a checkerboard again: square (0, 0) dark, square (1, 0) light.
    q = 64 // 6
    assert plane.rectified[:q, :q].mean() + 0.3 < plane.rectified[:q, q:2 * q].mean() or \
        plane.rectified[:q, q:2 * q].mean() + 0.3 < plane.rectified[:q, :q].mean()
    fig = F.single_plane_figure(cal_exp, plane)
    ax, ax2 = fig.axes
    n = int(cal_exp.rig.faces[1].extent[0])
    assert len(ax.get_lines()) == 2 * (n + 1)
    assert len(_images(ax2)) == 1


def test_dolly_experiment_and_affine_residual_figure():
    data = E.dolly_experiment(dollies=(1.0, 4.0))
    assert data.spread[0] == pytest.approx(4.0 * data.spread[1], rel=0.1)
    assert data.affine_rms[0] > data.affine_rms[1] > data.dlt_rms[1]
    fig = F.affine_residual_figure(data)
    (ax,) = fig.axes
    assert len(ax.get_lines()) == 4  # three curves and the 1/20 line
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"


def test_ellipse_experiment_and_figure():
    exp = E.ellipse_experiment()
    assert np.median(exp.cr_edges) == pytest.approx(exp.cr_true, rel=0.01)
    assert np.ptp(exp.cr_fit) < 1e-9 * abs(exp.cr_true)
    fig = F.ellipse_figure(exp)
    assert len(fig.axes) == 3
    assert sum(len(_images(a)) for a in fig.axes) == 1  # one picture, two plots


def test_ground_experiment_and_figure():
    views, truth, spacing = E.ground_experiment()
    assert truth == pytest.approx(1.25) and spacing == pytest.approx(0.5)
    assert all(v.cross_ratio == pytest.approx(truth, rel=0.005) for v in views)
    fig = F.ground_line_figure((views, truth, spacing))
    assert len(fig.axes) == 2
    for ax, v in zip(fig.axes, views):
        assert f"{v.cross_ratio:.4f}" in ax.get_title()
