"""Figures of chapter 2 (camtheory.figures.frames): the four frames, the pixel grid, the projection chain."""

import os
import re

import numpy as np
import pytest

os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")
os.environ.setdefault("MPLBACKEND", "Agg")

from matplotlib.figure import Figure  # noqa: E402

from camtheory.figures import frames as fframes  # noqa: E402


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


def test_four_frames_scene_renders_and_exports_offline(scene, tmp_path, assert_picture):
    pl = fframes.four_frames_scene(window_size=(240, 180))
    img = scene.render(pl)
    assert_picture(img)
    assert img.shape[:2] == (scene.RENDER_SCALE * 180, scene.RENDER_SCALE * 240)
    path = scene.export_html(pl, "frames_test", directory=tmp_path)
    pl.close()
    html = path.read_text(encoding="utf-8")
    assert path.name == "frames_test.html" and len(html) > 100_000
    assert "OfflineLocalView.load" in html
    # Offline: no script, stylesheet or image fetched from the network.
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=[\"']https?:", html)
