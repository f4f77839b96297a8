"""Figures of chapter 1 (camtheory.figures.pinhole): the image planes, the thin lens.

The numbers drawn are checked against formulas written out here, not copied from the figure code.
"""

import os

import numpy as np
import pytest

os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")
os.environ.setdefault("MPLBACKEND", "Agg")

from matplotlib.figure import Figure  # noqa: E402

from camtheory.figures import pinhole as fpinhole  # noqa: E402


def _line_data(ax):
    return [np.column_stack(line.get_data()) for line in ax.get_lines()]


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


def test_image_planes_scene_renders(scene, assert_picture):
    pl = fpinhole.image_planes_scene(window_size=(240, 160))
    assert_picture(scene.render(pl))
    pl.close()
