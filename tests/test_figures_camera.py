"""Figures of chapter 3 (camtheory.figures.camera): the homogeneous ray, the parameters' effects, the camera's image."""

import os

import numpy as np
import pytest

os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")
os.environ.setdefault("MPLBACKEND", "Agg")

from matplotlib.figure import Figure  # noqa: E402

from camtheory.figures import _objects  # noqa: E402
from camtheory.figures import camera as fcamera  # noqa: E402


def _line_data(ax):
    return [np.column_stack(line.get_data()) for line in ax.get_lines()]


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
    assert len(fig.axes) == 3
    for ax in fig.axes:
        assert len(ax.get_lines()) == 24 and ax.get_title()
    # Changing c0 by 120 px shifts every projected corner by exactly 120 columns.
    base = np.vstack(_line_data(fig.axes[1])[:12])
    shifted = np.vstack(_line_data(fig.axes[1])[12:])
    assert np.allclose(shifted - base, [120.0, 0.0])
    # The exterior changes are the other figure: t_x moves the box, and its shape changes with it.
    fig = fcamera.parameter_effects_figure(cam, kind="exterior")
    assert [ax.get_title() for ax in fig.axes] == ["R turned 20 deg about $z_c$", "$t_x$ + 0.5",
                                                    "$t_z$ x 1.5 (farther)"]
    moved = np.vstack(_line_data(fig.axes[1])[12:]) - np.vstack(_line_data(fig.axes[1])[:12])
    assert np.ptp(moved[:, 0]) > 1.0  # not a rigid shift: the perspective changes
    with pytest.raises(ValueError, match="kind"):
        fcamera.parameter_effects_figure(cam, kind="both")


def test_camera_image_figure_draws_twelve_edges():
    fig = fcamera.camera_image_figure()
    assert len(fig.axes[0].get_lines()) == 13  # 12 edges and the principal point


def test_vanishing_points_scene_lines_meet_at_the_columns_of_P():
    s = fcamera.vanishing_points_scene()
    P = s["camera"].P
    np.testing.assert_allclose(s["vx"], P[:2, 0] / P[2, 0], rtol=1e-12)
    np.testing.assert_allclose(s["vy"], P[:2, 1] / P[2, 1], rtol=1e-12)
    np.testing.assert_allclose(s["origin"], P[:2, 3] / P[2, 3], rtol=1e-12)
    # Each drawn grid line, extended, passes through its vanishing point (collinear within rounding).
    for lines, v in ((s["x_lines"], s["vx"]), (s["y_lines"], s["vy"])):
        for a, b in lines:
            d1, d2 = b - a, v - a
            assert abs(d1[0] * d2[1] - d1[1] * d2[0]) <= 1e-9 * np.linalg.norm(d1) * np.linalg.norm(d2)
    # Both vanishing points lie on the horizon l = vx x vy.
    for v in (s["vx"], s["vy"]):
        assert abs(s["horizon"] @ np.append(v, 1.0)) < 1e-9 * np.linalg.norm(np.append(v, 1.0))


def test_vanishing_points_figure_structure():
    fig = fcamera.vanishing_points_figure()
    assert len(fig.axes) == 1
    labels = [t.get_text() for legend in fig.legends for t in legend.get_texts()]
    assert any("column 1 of $P$" in t for t in labels) and any("column 4 of $P$" in t for t in labels)
    assert any("horizon" in t for t in labels)
    # The horizon of a camera without roll is a horizontal image line.
    s = fcamera.vanishing_points_scene()
    assert s["vx"][1] == pytest.approx(s["vy"][1])
