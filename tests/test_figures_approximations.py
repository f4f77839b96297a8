"""Figures of chapter 4 (camtheory.figures.approximations): the errors of the linear models, the projection lines."""

import os

import numpy as np
import pytest

os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")
os.environ.setdefault("MPLBACKEND", "Agg")

from matplotlib.figure import Figure  # noqa: E402

from camtheory.figures import approximations as fapprox  # noqa: E402


def test_weak_perspective_relative_error_is_the_relative_depth():
    rel = np.array([0.01, 0.05, 0.2])
    px, relerr = fapprox.weak_errors(rel, offset=(0.1, 0.05))
    # Exact result: |c - c_weak| = |c - c0| |dz| / zbar, largest for the deepest points.
    assert np.allclose(relerr, rel, rtol=1e-9)
    assert np.all(np.diff(px) > 0)


def test_weak_perspective_error_is_about_five_percent_of_the_offset_at_the_rule():
    cam = fapprox.aligned_camera((0.2, 0.0))
    X = np.array([[0.5, 0.0, -0.25], [0.5, 0.0, 0.25]])  # dz = zbar / 20 = 0.25
    p = cam.project(X)
    pw = cam.project(X, "weak_perspective", zbar=fapprox.ZBAR)
    offset = np.abs(p[:, 0] - cam.c0)
    assert np.allclose(np.abs(p[:, 0] - pw[:, 0]) / offset, 0.05)


def test_depth_spread_and_error_figures_structure():
    fig = fapprox.depth_spread_figure(spreads=(0.02, 0.3))
    assert len(fig.axes) == 2
    for ax in fig.axes:
        assert len(ax.get_lines()) == 24 and "max error" in ax.get_title()
    fig = fapprox.weak_error_figure()
    assert len(fig.axes) == 2 and all(ax.get_xscale() == "log" for ax in fig.axes)


def test_spread_box_rejects_spread_beyond_the_camera():
    with pytest.raises(ValueError, match="rel_spread"):
        fapprox.spread_box(1.0)


def test_paraperspective_beats_weak_perspective_off_axis_only():
    weak, para = fapprox.offaxis_errors([0.0, 0.1, 0.3])
    assert np.isclose(weak[0], para[0])  # on the axis they are the same model
    assert np.all(para[1:] < weak[1:])
    assert weak[2] > weak[1] > weak[0]


def test_projection_lines_follow_each_model_definition():
    Xc, edges, centroid = fapprox.rays_object(zbar=4.0, offset=0.35)
    f = 1.5
    assert np.allclose(Xc.mean(axis=0), centroid) and edges.shape == (12, 2)
    hits, paths = fapprox.projection_lines("perspective", Xc, centroid, f)
    # Central projection: the image point is on the segment from the point to the centre, at depth f.
    assert np.allclose(hits[:, 2], f) and np.allclose(hits[:, :2], f * Xc[:, :2] / Xc[:, 2:3])
    assert np.allclose(paths[0][1], 0.0)
    hits, _ = fapprox.projection_lines("orthographic", Xc, centroid, f)
    assert np.allclose(hits[:, :2], Xc[:, :2]) and np.allclose(hits[:, 2], f)  # u = x_c: true size
    hits, (leg,) = fapprox.projection_lines("paraperspective", Xc, centroid, f)
    d = leg[1] - leg[0]
    # Every line is parallel to the centroid's ray: its cross product with that direction vanishes.
    assert np.allclose(np.cross(d, centroid), 0.0, atol=1e-12) and np.allclose(hits[:, 2], f)
    # Shrunk by f / zbar about the centroid's image, it is the para-perspective image u = f (x_c - xbar (z_c - zbar)/zbar)/zbar.
    zbar = centroid[2]
    u_para = f * (Xc[:, 0] - centroid[0] * (Xc[:, 2] - zbar) / zbar) / zbar
    shrunk = f * centroid[0] / zbar + (f / zbar) * (hits[:, 0] - hits[:, 0].mean())
    assert np.allclose(shrunk - shrunk.mean(), u_para - u_para.mean())
    with pytest.raises(ValueError, match="model"):
        fapprox.projection_lines("fisheye", Xc, centroid, f)


def test_model_gallery_and_offaxis_figures():
    fig = fapprox.model_gallery_figure()
    assert len(fig.axes) == 4
    assert len(fig.axes[0].get_lines()) == 12 and all(len(ax.get_lines()) == 24 for ax in fig.axes[1:])
    # The second figure of the book: para-perspective and orthographic, each over the truth.
    fig = fapprox.model_gallery_figure(models=fapprox.GALLERY_GROUPS[1])
    assert [ax.get_title().split("\n")[0] for ax in fig.axes] == ["para-perspective", "orthographic (own scale)"]
    assert all(len(ax.get_lines()) == 24 for ax in fig.axes)
    with pytest.raises(ValueError, match="models"):
        fapprox.model_gallery_figure(models=list(fapprox.MODEL_STYLE))  # six panels: too many
    with pytest.raises(ValueError, match="models"):
        fapprox.model_gallery_figure(models=("fisheye",))
    fig = fapprox.offaxis_error_figure()
    assert len(fig.axes[0].get_lines()) == 3


def test_projection_rays_scene_and_validation(scene, assert_picture):
    pl = fapprox.projection_rays_scene("paraperspective", window_size=(200, 160))
    assert_picture(scene.render(pl))
    pl.close()
    pl = fapprox.projection_rays_scene(("perspective", "orthographic"), window_size=(200, 160))
    assert_picture(scene.render(pl))
    pl.close()
    with pytest.raises(ValueError, match="model"):
        fapprox.projection_rays_scene("fisheye")
    with pytest.raises(ValueError, match="model"):
        fapprox.projection_rays_scene(())
    with pytest.raises(ValueError, match="zbar"):
        fapprox.projection_rays_scene(zbar=1.0)  # the box would straddle the image plane


def test_projection_rays_figure_writes_the_interactive_view(scene, tmp_path, monkeypatch):
    monkeypatch.setattr(scene, "INTERACTIVE_DIR", tmp_path)
    fig = fapprox.projection_rays_figure(models=("orthographic",), interactive="rays_test")
    assert isinstance(fig, Figure) and len(fig.axes) == 1 and fig.axes[0].get_title() == "orthographic"
    html = (tmp_path / "rays_test.html").read_text(encoding="utf-8")
    assert "OfflineLocalView.load" in html
