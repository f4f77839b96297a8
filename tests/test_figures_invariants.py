"""Figures of chapter 7 (camtheory.figures.invariants): what survives, conics, cross ratios, Chasles, their uses.

The numbers each figure draws or prints are checked against independent oracles: closed-form
formulas, or the geometry the figure is meant to show.
"""

import os
import re

os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")
os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np
import pytest
from matplotlib.text import Text

from camtheory.figures import invariants as fi

SMALL = (160, 120)  # render size of the 3-D scenes in the tests


def _texts(fig):
    """Every text string of a figure: titles, labels, annotations, legend entries, suptitles."""
    return [t.get_text() for t in fig.findobj(Text)]


class TestLookAtCamera:
    def test_centre_principal_point_and_up(self):
        eye, target = np.array([0.5, -2.0, 1.5]), np.array([0.1, 0.3, 0.0])
        cam = fi.look_at_camera(eye, target)
        np.testing.assert_allclose(cam.center, eye, atol=1e-12)
        np.testing.assert_allclose(cam.project(target)[0], [cam.c0, cam.r0], atol=1e-9)
        above = cam.project(target + [0, 0, 0.3])[0]
        assert above[1] < cam.r0  # up in the world is up in the image (smaller row)
        assert np.linalg.det(cam.R) == pytest.approx(1.0)

    def test_errors(self):
        with pytest.raises(ValueError, match="target"):
            fi.look_at_camera((1, 1, 1), (1, 1, 1))
        with pytest.raises(ValueError, match="up"):
            fi.look_at_camera((0, 0, 2), (0, 0, 0), up=(0, 0, 1))


def test_circle_points_lie_on_the_circle():
    c, n = np.array([0.2, -0.1, 0.5]), np.array([1.0, 2.0, 2.0]) / 3
    X = fi.circle_points(c, 0.7, 50, normal=n)
    assert X.shape == (50, 3)
    np.testing.assert_allclose(np.linalg.norm(X - c, axis=1), 0.7)
    np.testing.assert_allclose((X - c) @ n, 0, atol=1e-12)


def test_what_survives_figure():
    fig = fi.what_survives_figure(n_tiles=4)
    assert len(fig.axes) == 2
    # 2 (n + 1) grid lines, the circle, two marked edges, two corner dots on each side.
    for ax in fig.axes:
        assert len(ax.get_lines()) == 2 * 5 + 1 + 2 + 2
    text = " ".join(_texts(fig))
    angles = [float(a) for a in re.findall(r"(\d+)\$\^\\circ\$", text)]
    assert angles[:2] == [90.0, 90.0]
    assert all(abs(a - 90) > 5 for a in angles[2:]) and len(angles) == 4
    bend = float(re.search(r"bend of a line: ([0-9.e+-]+) px", text).group(1))
    assert bend < 1e-6


def test_projected_circle_figure_reports_a_conic():
    fig = fi.projected_circle_figure()
    assert len(fig.axes) == 3
    text = " ".join(_texts(fig))
    residuals = [float(v) for v in re.findall(r"conic fit within ([0-9.e+-]+) px", text)]
    assert len(residuals) == 3 and max(residuals) < 1e-6
    for ax in fig.axes:
        assert ax.collections  # the conic contour


def test_projected_circle_scene_renders(render):
    img = render(fi.projected_circle_scene(window_size=SMALL))
    assert img.std() > 10


def test_cross_ratio_lines_figure_values():
    t = (0.0, 0.9, 1.6, 3.0)
    fig = fi.cross_ratio_lines_figure(t=t)
    a, b, c, d = t
    oracle = (c - a) * (d - b) / ((c - b) * (d - a))  # signed cross ratio of the line parameters
    values = [float(v) for v in re.findall(r"cross ratio = ([-0-9.]+)", " ".join(_texts(fig)))]
    assert values == pytest.approx([oracle, oracle], abs=1e-4)
    ratios = [float(v) for v in re.findall(r"B'?C'? = ([0-9.]+),\s", " ".join(_texts(fig)))]
    assert len(ratios) == 4 and not np.isclose(ratios[1], ratios[3])  # the plain ratio changes


def test_pencil_transversals_all_agree_with_the_sine_formula():
    angles = np.radians((20.0, 55.0, 95.0, 140.0))
    fig = fi.pencil_transversals_figure(np.degrees(angles))
    t1, t2, t3, t4 = angles
    oracle = np.sin(t3 - t1) * np.sin(t4 - t2) / (np.sin(t3 - t2) * np.sin(t4 - t1))
    (ax,) = fig.axes
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert len(legend) == 4
    for entry in legend:
        assert float(entry.rsplit(" ", 1)[1]) == pytest.approx(oracle, abs=1e-6)


def test_chasles_figure_values():
    t_abcd, t_p = (0.3, 1.4, 2.6, 4.0), (5.2, 5.9, 2.0, 0.85)
    fig = fi.chasles_figure(t_abcd, t_p)
    assert len([ax for ax in fig.axes if ax.get_visible()]) == 4
    # Oracle: with the rational parameter s = tan(t/2) the ellipse is a projective line, and the
    # pencil's cross ratio is the cross ratio of the parameters.
    a, b, c, d = np.tan(np.asarray(t_abcd) / 2)
    oracle = (c - a) * (d - b) / ((c - b) * (d - a))
    values = [float(v) for v in re.findall(r"PD = ([-0-9.]+)", " ".join(_texts(fig)))]
    assert values == pytest.approx([oracle] * 4, abs=1e-6)


class TestGroundPlane:
    def test_floor_invariants_are_those_of_the_floor_itself(self):
        from camtheory import invariants as inv

        d = fi.ground_plane_data(n_frames=8)
        G = d["X"][:5, :2]  # floor coordinates: the "image" of an ideal overhead camera
        oracle = [inv.pencil_cross_ratio(G[0], G[1], G[2], G[3], G[4]),
                  inv.pencil_cross_ratio(G[1], G[0], G[2], G[3], G[4])]
        np.testing.assert_allclose(d["ground"], np.tile(oracle, (8, 1)), rtol=1e-9)

    def test_raised_point_breaks_the_invariants(self):
        d = fi.ground_plane_data(n_frames=8)
        assert np.all(np.ptp(d["mixed"], axis=0) > 1e-2)
        cols, rows = 640, 480
        assert np.all((d["p"][..., 0] > 0) & (d["p"][..., 0] < cols) & (d["p"][..., 1] > 0) & (d["p"][..., 1] < rows))

    def test_figure_and_errors(self):
        fig = fi.ground_plane_figure(n_frames=6)
        assert len(fig.axes) == 2 and len(fig.axes[1].get_lines()) == 4
        # The image panel is zoomed on the points, and every point of every drawn frame stays inside it.
        ax = fig.axes[0]
        (x0, x1), (y1, y0) = ax.get_xlim(), ax.get_ylim()  # rows grow downwards
        assert x1 - x0 < 640 and y1 - y0 < 480
        p = fi.ground_plane_data(n_frames=6)["p"][[0, -1]].reshape(-1, 2)
        assert np.all((p[:, 0] > x0) & (p[:, 0] < x1) & (p[:, 1] > y0) & (p[:, 1] < y1))
        with pytest.raises(ValueError, match="n_frames"):
            fi.ground_plane_data(n_frames=1)
        with pytest.raises(ValueError, match="height"):
            fi.ground_plane_data(height=0)


class TestEllipseDetection:
    def test_edge_points(self):
        pts, kind = fi.edge_points(seed=3)
        assert pts.shape == (len(kind), 2)
        assert set(kind) == {"target", "other ellipse", "line", "clutter"}
        np.testing.assert_array_equal(pts, fi.edge_points(seed=3)[0])  # reproducible
        with pytest.raises(ValueError, match="noise"):
            fi.edge_points(noise=-1)

    def test_figure_finds_the_ellipse(self):
        fig = fi.ellipse_detection_figure()
        assert len(fig.axes) == 2
        m = re.search(r"edge points: (\d+) of (\d+) on the ellipse\nand (\d+) of (\d+) others accepted", " ".join(_texts(fig)))
        hits, n_target, false, n_other = map(int, m.groups())
        assert hits >= 0.9 * n_target
        assert false <= 0.1 * n_other
