"""Figures of chapters 6 (rotations) and 7 (perspective invariants).

Each figure function is checked for the kind of object it returns and its
structure (axes, lines, titles), and the numbers it draws or prints are
checked against independent oracles: scipy's Rotation, closed-form
formulas, or the geometry the figure is meant to show.
"""

import os
import re

os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")
os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.text import Text
from scipy.spatial.transform import Rotation

from camtheory import rotations as rot
from camtheory.figures import invariants as fi
from camtheory.figures import rotations as fr

SMALL = (160, 120)  # render size of the 3-D scenes in the tests


def _texts(fig):
    """Every text string of a figure: titles, labels, annotations, legend entries, suptitles."""
    return [t.get_text() for t in fig.findobj(Text)]


def _is_3d(ax):
    return ax.name == "3d"


def _render(pl):
    from camtheory.figures import _scene

    img = _scene.render(pl)
    pl.close()
    return img


# ============================================================================ chapter 6


class TestEulerFrames:
    angles = (0.4, -0.7, 1.1)

    def test_fixed_axes_give_the_notes_matrix(self):
        frames, _ = fr.euler_frames(*self.angles, moving_axes=False)
        # Oracle: scipy's extrinsic xyz rotation, inverted (the notes' passive R).
        R_scipy = Rotation.from_euler("xyz", self.angles).inv().as_matrix()
        np.testing.assert_allclose(frames[3].T, R_scipy, atol=1e-12)
        np.testing.assert_allclose(frames[3].T, rot.euler_to_matrix(*self.angles), atol=1e-12)

    def test_moving_axes_give_the_reversed_product(self):
        frames, _ = fr.euler_frames(*self.angles, moving_axes=True)
        w, p, k = self.angles
        reversed_product = rot.rotation_z(k) @ rot.rotation_y(p) @ rot.rotation_x(w)
        np.testing.assert_allclose(frames[3].T, reversed_product, atol=1e-12)
        # Oracle: intrinsic XYZ in scipy is exactly "about x, then y', then z''".
        np.testing.assert_allclose(frames[3], Rotation.from_euler("XYZ", self.angles).as_matrix(), atol=1e-12)
        assert not np.allclose(frames[3].T, rot.euler_to_matrix(*self.angles), atol=1e-3)

    @pytest.mark.parametrize("moving", [True, False])
    def test_each_step_is_a_rotation_about_its_axis(self, moving):
        frames, axes = fr.euler_frames(*self.angles, moving_axes=moving)
        assert frames.shape == (4, 3, 3) and axes.shape == (3, 3)
        np.testing.assert_allclose(frames[0], np.eye(3))
        for k in range(3):
            F = frames[k + 1]
            np.testing.assert_allclose(F.T @ F, np.eye(3), atol=1e-12)
            assert np.linalg.det(F) == pytest.approx(1.0)
            # The turn axis is fixed by the step, and it is the frame's own axis k (moving) or e_k (fixed).
            step = F @ frames[k].T
            np.testing.assert_allclose(step @ axes[k], axes[k], atol=1e-12)
            expected_axis = frames[k][:, k] if moving else np.eye(3)[k]
            np.testing.assert_allclose(axes[k], expected_axis, atol=1e-12)
            # ... and the angle turned is the k-th Euler angle.
            assert Rotation.from_matrix(step).magnitude() == pytest.approx(abs(self.angles[k]))

    def test_bad_angle(self):
        with pytest.raises(ValueError, match="phi"):
            fr.euler_frames(0.1, [0.2, 0.3], 0.4)


def test_euler_sequence_figure_structure():
    fig = fr.euler_sequence_figure()
    assert isinstance(fig, Figure)
    axes = fig.findobj(lambda a: hasattr(a, "name") and getattr(a, "name", None) == "3d")
    assert len(axes) == 8
    texts = _texts(fig)
    assert sum("about $y'$" in t for t in texts) == 1
    assert sum("about fixed $y$" in t for t in texts) == 1
    # The verdicts: only the fixed-axes row reproduces R.
    assert any("R_z R_y R_x \\neq R" in t for t in texts)
    assert any("R_x R_y R_z = R" in t for t in texts)


def test_euler_sequence_labels_do_not_coincide():
    # A grey object-axis label must not print on top of a turned axis label (they used to overlap where
    # the turned axis lies along the object axis: at the start and about the axis of the first turn).
    from mpl_toolkits.mplot3d import proj3d

    fig = fr.euler_sequence_figure()
    fig.canvas.draw()
    for ax in fig.findobj(lambda a: getattr(a, "name", None) == "3d"):
        pos = []
        for t in ax.texts:
            x, y, _ = proj3d.proj_transform(*t.get_position_3d(), ax.get_proj())
            pos.append(ax.transData.transform((x, y)))
        pos = np.array(pos)
        gaps = np.linalg.norm(pos[:, None] - pos[None], axis=-1)[np.triu_indices(len(pos), 1)]
        assert gaps.min() > 20.0  # display pixels between label anchors (the old placement gave 8)


def test_active_passive_figure_prints_both_readings():
    theta, p = np.radians(30.0), (1.6, 0.6)
    fig = fr.active_passive_figure(theta, p)
    assert isinstance(fig, Figure) and len(fig.axes) == 2
    texts = " ".join(_texts(fig))
    c, s = np.cos(theta), np.sin(theta)
    active = (c * p[0] - s * p[1], s * p[0] + c * p[1])     # point turned counter-clockwise
    passive = (c * p[0] + s * p[1], -s * p[0] + c * p[1])   # coordinates in the turned frame
    assert f"({active[0]:.3f},\\ {active[1]:.3f})" in texts
    assert f"({passive[0]:.3f},\\ {passive[1]:.3f})" in texts


class TestAxisAngleScene:
    def test_renders_a_non_uniform_image(self):
        img = _render(fr.axis_angle_scene(window_size=SMALL))
        assert img.ndim == 3 and img.shape[2] == 3
        assert img.std() > 10  # not a blank canvas

    def test_rejects_a_vector_along_the_axis(self):
        with pytest.raises(ValueError, match="parallel"):
            fr.axis_angle_scene(axis=(0, 0, 2), v=(0, 0, 1), window_size=SMALL)

    def test_rejects_zero_axis(self):
        with pytest.raises(ValueError, match="axis"):
            fr.axis_angle_scene(axis=(0, 0, 0), window_size=SMALL)


class TestGimbalLock:
    def test_omega_and_kappa_trace_the_same_circle_at_lock(self):
        # The claim drawn in the figure, checked on the matrices: at phi = pi/2 only omega - kappa matters.
        s = np.linspace(-1, 1, 9)
        a = rot.euler_to_matrix(0.2 + s, np.pi / 2, 0.5)
        b = rot.euler_to_matrix(0.2, np.pi / 2, 0.5 - s)
        np.testing.assert_allclose(a, b, atol=1e-12)
        c = rot.euler_to_matrix(0.2 + s, 0.6, 0.5)
        d = rot.euler_to_matrix(0.2, 0.6, 0.5 - s)
        assert not np.allclose(c[1:], d[1:], atol=1e-3)

    def test_figure_structure(self):
        fig = fr.gimbal_lock_figure()
        assert isinstance(fig, Figure)
        assert len(fig.axes) == 3
        assert [_is_3d(ax) for ax in fig.axes].count(True) == 2
        flat = [ax for ax in fig.axes if not _is_3d(ax)][0]
        assert len(flat.get_lines()) == 4  # three singular values and |det J|
        assert any("90^\\circ" in t for t in _texts(fig))


class TestInterpolation:
    e0 = np.radians((-60.0, 10.0, -40.0))
    e1 = np.radians((120.0, 75.0, 150.0))

    def test_slerp_has_constant_speed_equal_to_the_shortest_angle(self):
        d = fr.interpolation_paths(self.e0, self.e1, n=21)
        R0, R1 = rot.euler_to_matrix(*self.e0), rot.euler_to_matrix(*self.e1)
        shortest = Rotation.from_matrix(R1 @ R0.T).magnitude()  # scipy oracle
        assert d["angle"] == pytest.approx(shortest)
        np.testing.assert_allclose(d["speed_slerp"], shortest, rtol=1e-9)
        np.testing.assert_allclose(d["R_slerp"][0], R0, atol=1e-12)
        np.testing.assert_allclose(d["R_slerp"][-1], R1, atol=1e-12)

    def test_euler_path_is_uneven_and_longer(self):
        d = fr.interpolation_paths(self.e0, self.e1, n=21)
        np.testing.assert_allclose(d["R_euler"][-1], rot.euler_to_matrix(*self.e1), atol=1e-12)
        assert np.ptp(d["speed_euler"]) > 0.5
        dt = d["t"][1] - d["t"][0]
        assert np.sum(d["speed_euler"]) * dt > 1.2 * d["angle"]

    def test_bad_n(self):
        with pytest.raises(ValueError, match="n must"):
            fr.interpolation_paths(self.e0, self.e1, n=2)

    def test_figure_structure(self):
        fig = fr.interpolation_figure(self.e0, self.e1)
        assert len(fig.axes) == 2 and [_is_3d(ax) for ax in fig.axes].count(True) == 1
        speed_ax = [ax for ax in fig.axes if not _is_3d(ax)][0]
        labels = [line.get_label() for line in speed_ax.get_lines()]
        assert any(lab.startswith("slerp") for lab in labels)
        assert any(lab.startswith("Euler") for lab in labels)


# ============================================================================ chapter 7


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
    residuals = [float(v) for v in re.findall(r"fitted conic: ([0-9.e+-]+) px", text)]
    assert len(residuals) == 3 and max(residuals) < 1e-6
    for ax in fig.axes:
        assert ax.collections  # the conic contour


def test_projected_circle_scene_renders():
    img = _render(fi.projected_circle_scene(window_size=SMALL))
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
        m = re.search(r"accepted (\d+) of (\d+) target points\nand (\d+) of (\d+) others", " ".join(_texts(fig)))
        hits, n_target, false, n_other = map(int, m.groups())
        assert hits >= 0.9 * n_target
        assert false <= 0.1 * n_other
