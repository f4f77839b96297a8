"""The figures package (camtheory.figures): lazy submodules, the style, the shared objects and the 3-D scene helpers.

The chapters' own figures are tested in test_figures_<chapter>.py; the scenes render to a real picture
and export to an offline page.
"""

import os
import subprocess
import sys

import numpy as np
import pytest

os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")
os.environ.setdefault("MPLBACKEND", "Agg")

from matplotlib.figure import Figure  # noqa: E402

from camtheory.figures import _objects, _style  # noqa: E402
from camtheory.figures import pinhole as fpinhole  # noqa: E402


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
    assert img.shape[1] == round(_style.FIG_WIDTH * _style.PNG_DPI) == 2 * _style.COLUMN_PX  # twice the display width
    png, meta = _style.png_display(fig)
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and meta == {"width": _style.COLUMN_PX}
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


# --- 3-D scene helpers -----------------------------------------------------------------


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


def test_scene_labels_draw_subscripts_and_theta(scene):
    import pyvista as pv

    plain, sub = scene._symbol_text("zc"), scene._symbol_text("z_c")
    # The c of "z_c" is smaller and lower than the z: its glyphs reach below the baseline, where "zc" has none.
    assert sub.bounds[2] < plain.bounds[2] - 0.1 and (sub.bounds[1] - sub.bounds[0]) < (plain.bounds[1] - plain.bounds[0])
    # "z_c = f" keeps "= f" on the baseline, after the subscript.
    eq = scene._symbol_text("z_c = f")
    assert eq.bounds[1] > sub.bounds[1] + 0.5
    theta = scene._symbol_text("theta")  # one glyph, not five letters
    assert theta.n_points > 0 and (theta.bounds[1] - theta.bounds[0]) < 0.5 * (
        pv.Text3D("theta", depth=0.0).bounds[1] - pv.Text3D("theta", depth=0.0).bounds[0])
