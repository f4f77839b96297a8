"""Figures of chapter 6 (camtheory.figures.rotations): Euler frames, axis and angle, gimbal lock, interpolation.

Each figure function is checked for the kind of object it returns and its structure (axes, lines,
titles), and the numbers it draws or prints are checked against independent oracles: scipy's
Rotation, closed-form formulas, or the geometry the figure is meant to show.
"""

import os

os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")
os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.text import Text
from scipy.spatial.transform import Rotation

from camtheory import rotations as rot
from camtheory.figures import rotations as fr

SMALL = (160, 120)  # render size of the 3-D scenes in the tests


def _texts(fig):
    """Every text string of a figure: titles, labels, annotations, legend entries, suptitles."""
    return [t.get_text() for t in fig.findobj(Text)]


def _is_3d(ax):
    return ax.name == "3d"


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
    assert len(axes) == 4
    moving = _texts(fig)
    fixed = _texts(fr.euler_sequence_figure(moving_axes=False))
    assert sum("about $y'$" in t for t in moving) == 1 and not any("about fixed" in t for t in moving)
    assert sum("about fixed $y$" in t for t in fixed) == 1
    # The verdicts: only the fixed-axes sequence reproduces R.
    assert any("R_z R_y R_x \\neq R" in t for t in moving)
    assert any("R_x R_y R_z = R" in t for t in fixed)


def test_euler_sequence_labels_do_not_coincide():
    # A grey object-axis label must not print on top of a turned axis label (they used to overlap where
    # the turned axis lies along the object axis: at the start and about the axis of the first turn).
    from mpl_toolkits.mplot3d import proj3d

    figs = [fr.euler_sequence_figure(), fr.euler_sequence_figure(moving_axes=False)]
    for fig in figs:
        fig.canvas.draw()
    for ax in [a for fig in figs for a in fig.findobj(lambda a: getattr(a, "name", None) == "3d")]:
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
    def test_renders_a_non_uniform_image(self, render):
        img = render(fr.axis_angle_scene(window_size=SMALL))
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


def test_rodrigues_derivation_figure_draws_the_turned_part_on_the_circle():
    axis, theta, v = np.array([0.3, 0.2, 1.0]), np.radians(120.0), np.array([1.0, 0.0, 0.5])
    fig = fr.rodrigues_derivation_figure(axis, theta, v)
    assert isinstance(fig, Figure) and len(fig.axes) == 2
    top = fig.axes[1]
    # The arrows are annotations; the last of the dial's three ends at (cos, sin) * |v_perp|.
    arrows = [t for t in top.texts if t.arrow_patch is not None]
    assert len(arrows) == 3
    _, v_perp, _ = rot.rodrigues_parts(axis, v)
    r = np.linalg.norm(v_perp)
    np.testing.assert_allclose(arrows[2].xy, r * np.array([np.cos(theta), np.sin(theta)]), atol=1e-12)
    # Oracle: the same turn by scipy, seen in the dial's axes.
    Rv = Rotation.from_rotvec(theta * axis / np.linalg.norm(axis)).apply(v)
    w = axis / np.linalg.norm(axis)
    turned = Rv - (Rv @ w) * w
    np.testing.assert_allclose(turned @ (v_perp / r), arrows[2].xy[0], atol=1e-12)
    with pytest.raises(ValueError, match="v must not lie along the axis"):
        fr.rodrigues_derivation_figure(axis, theta, 2 * axis)


def test_half_angle_figure_shows_q_and_minus_q_opposite():
    fig = fr.half_angle_figure(n=9)
    circle, curves = fig.axes
    first, second = [ln for ln in circle.get_lines() if ln.get_marker() in ("o", "s")]
    a, b = np.column_stack(first.get_data()), np.column_stack(second.get_data())
    # theta and theta + 360 degrees: opposite points of the circle (q and -q).
    np.testing.assert_allclose(b[:4], -a, atol=1e-12)
    q0_curve = [ln for ln in curves.get_lines() if "q_0" in str(ln.get_label())][0]
    x, y = q0_curve.get_data()
    assert y[np.argmin(np.abs(x - 360))] == pytest.approx(-1.0)
    assert y[-1] == pytest.approx(1.0)
    with pytest.raises(ValueError, match="n must be an int >= 3"):
        fr.half_angle_figure(n=2)
