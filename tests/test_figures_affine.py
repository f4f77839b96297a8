"""Figures of chapter 5 (camtheory.figures.affine): the error fields of the affine camera."""

import os

import numpy as np
import pytest

os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")
os.environ.setdefault("MPLBACKEND", "Agg")

from matplotlib.figure import Figure  # noqa: E402

from camtheory.figures import affine as faffine  # noqa: E402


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
