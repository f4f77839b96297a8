"""Figures of chapters 1-5 (camtheory.figures: _style, _scene, pinhole, frames, camera, approximations, affine).

Checks that each figure function returns the object it promises with the
expected structure, that the numbers drawn are the package's numbers (tested
against formulas written out here, not copied from the figure code), that
bad input is refused, and that the 3-D scenes render to a real picture and
export to an offline page.
"""

import os
import re
import subprocess
import sys

import numpy as np
import pytest

os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")
os.environ.setdefault("MPLBACKEND", "Agg")

from matplotlib.figure import Figure  # noqa: E402

from camtheory.figures import _objects, _style  # noqa: E402
from camtheory.figures import affine as faffine  # noqa: E402
from camtheory.figures import approximations as fapprox  # noqa: E402
from camtheory.figures import camera as fcamera  # noqa: E402
from camtheory.figures import frames as fframes  # noqa: E402
from camtheory.figures import pinhole as fpinhole  # noqa: E402


def _line_data(ax):
    return [np.column_stack(line.get_data()) for line in ax.get_lines()]


# --- package and style ------------------------------------------------------------------


def test_importing_figures_does_not_import_pyvista():
    code = ("import sys, camtheory.figures as F; F.pinhole; F.approximations; F.affine; "
            "print('pyvista' in sys.modules, 'vtk' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={**os.environ, "MPLBACKEND": "Agg"})
    assert out.stdout.split() == ["False", "False"]


def test_unknown_attribute_raises_attribute_error():
    import camtheory.figures as F

    with pytest.raises(AttributeError, match="no_such_module"):
        F.no_such_module


def test_new_figure_is_opaque_white_and_png_has_white_corner():
    import matplotlib.image as mpimg
    import io

    with _style.style():
        fig, ax = _style.new_figure()
        ax.plot([0, 1], [0, 1])
    assert fig.get_facecolor() == (1.0, 1.0, 1.0, 1.0)
    assert fig.get_dpi() == _style.DPI
    img = mpimg.imread(io.BytesIO(_style.png_bytes(fig)))
    assert img.shape[1] == round(_style.FIG_WIDTH * _style.DPI)
    # RGBA corner pixel: white and fully opaque (dark-mode safe).
    assert np.allclose(img[0, 0], [1, 1, 1, 1])


def test_register_notebook_display_outside_ipython_is_a_no_op():
    assert _style.register_notebook_display() is False


def test_interactive_iframe_points_to_the_interactive_folder():
    html = _style.interactive_iframe("four_frames", 'The "four" frames', height=300)._repr_html_()
    assert 'src="../interactive/four_frames.html"' in html
    assert 'title="The &quot;four&quot; frames"' in html
    assert 'height="300"' in html
    with pytest.raises(ValueError, match="name"):
        _style.interactive_iframe("../evil", "x")


# --- shared objects --------------------------------------------------------------------


def test_box_has_twelve_edges_of_the_side_lengths():
    X, edges = _objects.box(1.0, 2.0, 3.0, center=(1, 1, 1))
    assert X.shape == (8, 3) and edges.shape == (12, 2)
    lengths = np.sort(np.linalg.norm(X[edges[:, 0]] - X[edges[:, 1]], axis=1))
    assert np.allclose(lengths, [1] * 4 + [2] * 4 + [3] * 4)
    assert np.allclose(X.mean(axis=0), [1, 1, 1])


def test_box_rejects_nonpositive_sides():
    with pytest.raises(ValueError, match="depth"):
        _objects.box(1.0, 1.0, 0.0)


def test_default_camera_centres_the_principal_point():
    cam = _objects.default_camera(T=(0.0, 0.0, 5.0), omega=0.0, phi=0.0, kappa=0.0)
    rows, cols = _objects.IMAGE_SHAPE
    # A point on the optical axis images at the centre of the sensor.
    assert np.allclose(cam.project([0.0, 0.0, 0.0]), [[cols / 2, rows / 2]])


# --- chapter 1 --------------------------------------------------------------------------


def test_image_planes_2d_physical_is_the_virtual_image_turned_by_pi():
    fig = fpinhole.image_planes_2d_figure(f=1.0, zo=4.0)
    assert isinstance(fig, Figure) and len(fig.axes) == 3
    virt = _line_data(fig.axes[2])[:3]
    phys = _line_data(fig.axes[1])[:3]
    for a, b in zip(phys, virt):
        assert np.allclose(a, -b)
    # The virtual image is the object scaled by f / zo (written out here, not taken from the code).
    obj = _line_data(fig.axes[0])[:3]
    for a, b in zip(virt, obj):
        assert np.allclose(a, b / 4.0)


def test_thin_lens_figure_curves_follow_the_lens_equation():
    fig = fpinhole.thin_lens_figure(focal_lengths_mm=(8.0, 50.0))
    ax1, ax2 = fig.axes
    lines = ax1.get_lines()
    assert len(lines) == 4  # one curve and one asymptote per focal length
    zo_m, zi = lines[2].get_data()
    assert np.allclose(1 / (zo_m * 1000) + 1 / zi, 1 / 50.0)
    ratio, excess_pct = ax2.get_lines()[0].get_data()
    assert np.allclose(excess_pct, 100 / (ratio - 1))
    assert ax1.get_title() and ax2.get_title()


def test_thin_lens_figure_rejects_bad_focal_lengths():
    with pytest.raises(ValueError, match="focal_lengths_mm"):
        fpinhole.thin_lens_figure(focal_lengths_mm=(8.0, -1.0))
    with pytest.raises(ValueError, match="zo_range_m"):
        fpinhole.thin_lens_figure(zo_range_m=(2.0, 1.0))


def test_thin_lens_diagram_rays_meet_at_the_image_tip():
    f, zo, h = 1.0, 3.0, 0.6
    fig = fpinhole.thin_lens_diagram_figure(f, zo, h)
    ax = fig.axes[0]
    zi = f * zo / (zo - f)
    tip = np.array([zi, -h * zi / zo])
    rays = [line for line in ax.get_lines() if line.get_label() and not line.get_label().startswith("_")]
    assert len(rays) == 3
    for line in rays:
        assert np.allclose(np.column_stack(line.get_data())[-1], tip)
    with pytest.raises(ValueError, match="zo"):
        fpinhole.thin_lens_diagram_figure(f=2.0, zo=1.0)


def test_letter_f_and_image_planes_scene_validation():
    X = fpinhole.letter_f(3.0)
    assert X.shape == (5, 3) and np.all(X[:, 2] == 3.0)
    with pytest.raises(ValueError, match="zo"):
        fpinhole.image_planes_scene(f=2.0, zo=1.0)


# --- chapter 2 --------------------------------------------------------------------------


def test_pixel_grid_figure_marks_the_pixel_of_eq4():
    sx, sy, c0, r0, U = 4.0, 5.0, 6.5, 4.5, (0.55, 0.4)
    fig = fframes.pixel_grid_figure(sx, sy, c0, r0, size=(12, 9), U=U)
    ax = fig.axes[0]
    texts = " ".join(t.get_text() for t in ax.texts)
    c, r = sx * U[0] + c0, sy * U[1] + r0
    assert f"(c, r) = ({c:g}, {r:g})" in texts
    # 13 vertical and 10 horizontal pixel boundaries, at u = (k - c0) / sx.
    verticals = [line for line in ax.get_lines() if np.ptp(line.get_xdata()) == 0 and len(line.get_xdata()) == 2]
    us = sorted({float(line.get_xdata()[0]) for line in verticals})
    assert np.allclose(us[0], -c0 / sx) and np.allclose(us[-1], (12 - c0) / sx)
    with pytest.raises(ValueError, match="sx"):
        fframes.pixel_grid_figure(sx=0.0)


def test_projection_chain_figure_shows_the_collinearity_pixel():
    from camtheory.frames import collinearity

    cam = fframes.scene_camera()
    fig = fframes.projection_chain_figure(cam, X=(0.6, 0.6, 0.6))
    texts = [t.get_text() for t in fig.axes[0].texts]
    c, r = collinearity(np.array([0.6, 0.6, 0.6]), cam.f, cam.sx, cam.sy, cam.c0, cam.r0, cam.R, cam.T)[0]
    assert f"c = {c:.1f}\nr = {r:.1f}" in texts


# --- chapter 3 --------------------------------------------------------------------------


def test_homogeneous_ray_points_lie_on_one_ray():
    fig = fcamera.homogeneous_ray_figure(u=0.6, lambdas=(0.5, 2.0))
    ax = fig.axes[0]
    markers = [np.column_stack(line.get_data()) for line in ax.get_lines() if line.get_marker() == "o"]
    pts = np.vstack([m for m in markers if m.shape == (1, 2)])
    nonzero = pts[pts[:, 1] != 0]
    assert np.allclose(nonzero[:, 0] / nonzero[:, 1], 0.6)
    with pytest.raises(ValueError, match="lambdas"):
        fcamera.homogeneous_ray_figure(lambdas=(0.0, 1.0))


def test_parameter_effects_interior_changes_keep_the_image_affinely_related():
    cam = _objects.default_camera()
    fig = fcamera.parameter_effects_figure(cam)
    assert len(fig.axes) == 6
    for ax in fig.axes:
        assert len(ax.get_lines()) == 24 and ax.get_title()
    # Changing c0 by 120 px shifts every projected corner by exactly 120 columns.
    base = np.vstack(_line_data(fig.axes[1])[:12])
    shifted = np.vstack(_line_data(fig.axes[1])[12:])
    assert np.allclose(shifted - base, [120.0, 0.0])


def test_camera_image_figure_draws_twelve_edges():
    fig = fcamera.camera_image_figure()
    assert len(fig.axes[0].get_lines()) == 13  # 12 edges and the principal point


# --- chapter 4 --------------------------------------------------------------------------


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
    assert len(fig.axes) == 6
    assert len(fig.axes[0].get_lines()) == 12 and all(len(ax.get_lines()) == 24 for ax in fig.axes[1:])
    fig = fapprox.offaxis_error_figure()
    assert len(fig.axes[0].get_lines()) == 3


# --- chapter 5 --------------------------------------------------------------------------


def test_model_errors_vanish_at_the_centroid():
    cam = faffine.error_field_camera()
    X = faffine.tilted_grid(n=5)  # odd n: the centre point is the centroid
    centre = np.argmin(np.linalg.norm(X - X.mean(axis=0), axis=1))
    _, d_aff, d_para = faffine.model_errors(cam, X)
    assert np.allclose(d_aff[centre], 0, atol=1e-9) and np.allclose(d_para[centre], 0, atol=1e-9)
    assert np.abs(d_aff).max() > 1


def test_error_orders_with_distance():
    zbars = np.array([40.0, 80.0])
    aff, para, fit = faffine.distance_errors(zbars)
    slope = lambda e: np.log(e[1] / e[0]) / np.log(zbars[1] / zbars[0])  # noqa: E731
    assert slope(aff) == pytest.approx(-1, abs=0.1)
    assert slope(para) == pytest.approx(-2, abs=0.1)
    assert np.all(fit <= para * 1.05)  # least squares is at least as good as the Taylor expansion (max norm, nearly)


def test_error_field_figure_structure():
    fig = faffine.error_field_figure()
    assert len(fig.axes) == 3  # two images and the colour bar
    assert all("max" in ax.get_title() for ax in fig.axes[:2])


# --- 3-D scenes -------------------------------------------------------------------------


@pytest.fixture(scope="module")
def scene():
    pytest.importorskip("pyvista")
    from camtheory.figures import _scene

    return _scene


def _assert_picture(img):
    assert img.ndim == 3 and img.shape[2] in (3, 4) and img.dtype == np.uint8
    assert img.std() > 10  # not a blank window
    assert len(np.unique(img.reshape(-1, img.shape[2]), axis=0)) > 50


def test_image_planes_scene_renders(scene):
    pl = fpinhole.image_planes_scene(window_size=(240, 160))
    _assert_picture(scene.render(pl))
    pl.close()


def test_four_frames_scene_renders_and_exports_offline(scene, tmp_path):
    pl = fframes.four_frames_scene(window_size=(240, 180))
    img = scene.render(pl)
    _assert_picture(img)
    assert img.shape[:2] == (scene.RENDER_SCALE * 180, scene.RENDER_SCALE * 240)
    path = scene.export_html(pl, "frames_test", directory=tmp_path)
    pl.close()
    html = path.read_text(encoding="utf-8")
    assert path.name == "frames_test.html" and len(html) > 100_000
    assert "OfflineLocalView.load" in html
    # Offline: no script, stylesheet or image fetched from the network.
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=[\"']https?:", html)


def test_projection_rays_scene_and_validation(scene):
    pl = fapprox.projection_rays_scene("paraperspective", window_size=(200, 160))
    _assert_picture(scene.render(pl))
    pl.close()
    pl = fapprox.projection_rays_scene(("perspective", "orthographic"), window_size=(200, 160))
    _assert_picture(scene.render(pl))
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


def test_scene_figure_exports_the_interactive_view_then_closes(scene, tmp_path, monkeypatch):
    monkeypatch.setattr(scene, "INTERACTIVE_DIR", tmp_path)
    pl = fpinhole.image_planes_scene(window_size=(120, 80))
    fig = scene.scene_figure(pl, crop=True, interactive="scene_test")
    assert isinstance(fig, Figure) and len(fig.axes) == 1
    assert "OfflineLocalView.load" in (tmp_path / "scene_test.html").read_text(encoding="utf-8")
    assert pl._closed
    pl = fpinhole.image_planes_scene(window_size=(120, 80))
    scene.scene_figure(pl, close=False)
    assert not pl._closed and list(tmp_path.iterdir()) == [tmp_path / "scene_test.html"]  # nothing exported
    pl.close()


def test_content_box_finds_the_drawing_and_keeps_a_border(scene):
    img = np.full((100, 200, 3), 255, dtype=np.uint8)
    img[40:60, 50:90] = 0  # a 20 x 40 block of content
    r0, r1, c0, c1 = scene.content_box(img, pad=0.05)
    assert (r0, r1, c0, c1) == (38, 62, 48, 92)  # border: 5 % of the larger side (40 px) = 2 px
    assert scene.crop_margins(img, pad=0.0).shape == (20, 40, 3)
    blank = np.full((10, 10, 3), 255, dtype=np.uint8)
    assert scene.content_box(blank) == (0, 10, 0, 10)
    with pytest.raises(ValueError, match="pad"):
        scene.content_box(img, pad=1.5)
    fig = scene.image_figure(img, crop=True)  # default pad 3 % of 40 px: a 1 px border, 22 x 42 px kept
    assert fig.get_size_inches()[1] == pytest.approx(fig.get_size_inches()[0] * 22 / 42)


def test_scene_helpers_reject_bad_input(scene):
    pl = scene.new_plotter(window_size=(64, 48))
    with pytest.raises(ValueError, match="focal_point"):
        scene.set_view(pl, (1, 1, 1), (1, 1, 1))
    with pytest.raises(ValueError, match="vector"):
        scene.add_arrow(pl, (0, 0, 0), (0, 0, 0), "red")
    with pytest.raises(ValueError, match="name"):
        scene.export_html(pl, "a b")
    with pytest.raises(ValueError, match="img"):
        scene.image_figure(np.zeros((4, 4)))
    assert scene.add_segments(pl, [[0, 0, 0]], [[0, 0, 0]], "red", 0.1) is None  # nothing to draw
    pl.close()


def test_label_faces_the_viewer(scene):
    pl = scene.new_plotter(window_size=(64, 48))
    scene.set_view(pl, position=(0, 0, -10), focal_point=(0, 0, 0), up=(0, -1, 0))
    actor = scene.add_label(pl, "x", (1, 2, 3), 0.5)
    pts = np.asarray(actor.mapper.dataset.points)
    # Flat text facing a viewer on the -z side: all points in the plane z = 3.
    assert np.allclose(pts[:, 2], 3.0)
    pl.close()
