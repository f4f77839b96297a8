"""Tests for camtheory.pinhole: the two pinhole models and the thin lens."""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from camtheory.frames import BehindCameraWarning, camera_to_image
from camtheory.pinhole import (
    image_distance_excess,
    image_plane_point,
    thin_lens_image_distance,
    thin_lens_object_distance,
)
from camtheory import pinhole

FAST = settings(max_examples=60, deadline=None)
coord = st.floats(-50, 50, allow_nan=False)
depth = st.floats(0.5, 200, allow_nan=False)
focal = st.floats(0.1, 100, allow_nan=False)


def ray_plane_hit(X, plane_z):
    """Where the ray from the centre through X meets the plane z = plane_z (independent of the code)."""
    X = np.asarray(X, dtype=float)
    lam = plane_z / X[:, 2]
    return lam[:, None] * X[:, :2]


# ----------------------------------------------------------------- pinhole models


@FAST
@given(x=coord, y=coord, z=depth, f=focal)
def test_virtual_model_is_the_ray_hit_on_the_plane_in_front(x, y, z, f):
    X = np.array([[x, y, z]])
    np.testing.assert_allclose(image_plane_point(X, f), ray_plane_hit(X, f), rtol=1e-12, atol=1e-12)


@FAST
@given(x=coord, y=coord, z=depth, f=focal)
def test_physical_model_is_the_ray_hit_on_the_plane_behind(x, y, z, f):
    X = np.array([[x, y, z]])
    U = image_plane_point(X, f, model="physical")
    # The ray continues through the centre to z = -f: the image is inverted.
    np.testing.assert_allclose(U, ray_plane_hit(X, -f), rtol=1e-12, atol=1e-12)


@FAST
@given(x=coord, y=coord, z=depth, f=focal)
def test_physical_is_virtual_with_the_sign_flipped(x, y, z, f):
    X = np.array([[x, y, z]])
    np.testing.assert_allclose(image_plane_point(X, f, "physical"), -image_plane_point(X, f, "virtual"), atol=0)


@FAST
@given(x=coord, y=coord, z=depth, f=focal, k=st.floats(0.01, 100))
def test_points_on_one_ray_share_an_image(x, y, z, f, k):
    X = np.array([[x, y, z]])
    np.testing.assert_allclose(image_plane_point(k * X, f), image_plane_point(X, f), rtol=1e-12, atol=1e-12)


def test_image_scales_with_f_and_inversely_with_depth():
    X = np.array([[2.0, -1.0, 4.0]])
    U1 = image_plane_point(X, 1.0)
    np.testing.assert_allclose(image_plane_point(X, 3.0), 3.0 * U1)
    np.testing.assert_allclose(image_plane_point(X * [1, 1, 2], 1.0), U1 / 2)
    # Hand value: (2, -1, 4) at f = 2 -> (1, -0.5).
    np.testing.assert_allclose(image_plane_point(X, 2.0), [[1.0, -0.5]])


def test_single_point_and_shapes():
    U = image_plane_point([1.0, 2.0, 4.0], 2.0)
    assert U.shape == (1, 2)
    U = image_plane_point(np.ones((7, 3)), 2.0)
    assert U.shape == (7, 2)


def test_point_on_camera_plane_raises_with_count():
    X = np.array([[1.0, 1.0, 0.0], [1.0, 2.0, 3.0], [0.0, 1.0, 0.0]])
    with pytest.raises(ValueError, match=r"Xc must not lie on the camera plane.*got 2 of 3 point\(s\) on it"):
        image_plane_point(X, 1.0)
    with pytest.raises(ValueError, match="camera plane zc = 0"):
        image_plane_point(X, 1.0, return_mask=True)


def test_depth_zero_is_relative_to_the_point_scale():
    # zc at rounding level of the other coordinates counts as zero ...
    with pytest.raises(ValueError, match="1 of 1 point"):
        image_plane_point([[1e3, 0.0, 1e-10]], 1.0)
    # ... but a small point near the centre is fine.
    np.testing.assert_allclose(image_plane_point([[1e-10, 0.0, 1e-10]], 1.0), [[1.0, 0.0]])


@FAST
@given(x=coord, y=coord, z=depth, f=focal)
def test_agrees_with_the_frames_chapter(x, y, z, f):
    # camtheory.frames.camera_to_image is eq. 3; a negative f there is the physical pinhole.
    X = np.array([[x, y, z]])
    np.testing.assert_allclose(image_plane_point(X, f), camera_to_image(X, f), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(image_plane_point(X, f, "physical"), camera_to_image(X, -f), rtol=1e-12, atol=1e-12)


def test_point_behind_camera_warns():
    X = np.array([[1.0, 1.0, -2.0], [1.0, 2.0, 3.0]])
    with pytest.warns(BehindCameraWarning, match="1 of 2"):
        U = image_plane_point(X, 1.0)
    # Still projected through the centre.
    np.testing.assert_allclose(U, ray_plane_hit(X, 1.0))


def test_return_mask_reports_behind_without_warning():
    X = np.array([[1.0, 1.0, -2.0], [1.0, 2.0, 3.0], [0.0, 0.0, 1e-3]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        U, in_front = image_plane_point(X, 1.0, return_mask=True)
    np.testing.assert_array_equal(in_front, [False, True, True])
    assert U.shape == (3, 2)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(Xc=np.ones((3, 2)), f=1.0), r"Xc must have shape \(N, 3\)"),
        (dict(Xc=[[1.0, np.nan, 1.0]], f=1.0), "Xc must be finite"),
        (dict(Xc=[[1.0, 1.0, 1.0]], f=0.0), "f must be positive"),
        (dict(Xc=[[1.0, 1.0, 1.0]], f=-1.0), "f must be positive"),
        (dict(Xc=[[1.0, 1.0, 1.0]], f=[1.0, 2.0]), "f must be a scalar"),
        (dict(Xc=[[1.0, 1.0, 1.0]], f=1.0, model="real"), "model must be one of"),
    ],
)
def test_bad_input_raises(kwargs, match):
    with pytest.raises(ValueError, match=match):
        image_plane_point(**kwargs)


# ----------------------------------------------------------------- thin lens


@FAST
@given(f=focal, ratio=st.floats(1.001, 1e4) | st.floats(1e-3, 0.999))
def test_thin_lens_equation_holds(f, ratio):
    zo = ratio * f
    zi = thin_lens_image_distance(f, zo)
    np.testing.assert_allclose(1 / zo + 1 / zi, 1 / f, rtol=1e-9)
    # Real image beyond f for zo > f, virtual (negative) image for zo < f.
    assert (zi > f) if zo > f else (zi < 0)


def test_object_at_twice_f_images_at_twice_f():
    # Classic 1:1 imaging.
    assert thin_lens_image_distance(50.0, 100.0) == pytest.approx(100.0)


def test_image_distance_tends_to_f_for_far_objects():
    f = 35.0
    zo = f * np.logspace(1, 8, 15)
    zi = thin_lens_image_distance(f, zo)
    assert np.all(np.diff(zi) < 0), "zi must decrease as the object recedes"
    assert np.all(zi > f)
    np.testing.assert_allclose(zi[-1], f, rtol=1e-7)
    # zi - f ~ f^2 / zo: the gap shrinks like 1 / zo, up to a relative O(f / zo) correction.
    assert np.all(np.abs((zi - f) * zo / f**2 - 1.0) <= 1.2 * f / zo)


def test_excess_matches_definition_and_far_approximation():
    f = 8.0
    zo = f * np.logspace(0.5, 6, 12)
    excess = image_distance_excess(f, zo)
    zi = thin_lens_image_distance(f, zo)
    np.testing.assert_allclose(excess, (zi - f) / f, rtol=1e-9)
    # excess = f/(zo - f) ~ f/zo with relative error ~ f/zo.
    np.testing.assert_allclose(excess, f / zo, rtol=2 * f / zo.min())
    far = zo > 1e4 * f
    np.testing.assert_allclose(excess[far], f / zo[far], rtol=1e-4)
    # An object 100 focal lengths away: the pinhole f is about 1 % longer than the focal length.
    assert image_distance_excess(f, 100 * f) == pytest.approx(1 / 99)


def test_excess_has_no_cancellation_for_very_far_objects():
    # (zi - f)/f computed naively would lose all digits here; f/(zo - f) does not.
    assert image_distance_excess(1.0, 1e17) == pytest.approx(1e-17, rel=1e-12)


@FAST
@given(f=focal, ratio=st.floats(1.001, 1e4) | st.floats(1e-3, 0.999))
def test_object_distance_inverts_image_distance(f, ratio):
    zo = ratio * f
    np.testing.assert_allclose(thin_lens_object_distance(f, thin_lens_image_distance(f, zo)), zo, rtol=1e-8)


def test_vectorised_shapes_and_scalars():
    zo = np.array([[20.0, 30.0], [40.0, 5.0]])
    zi = thin_lens_image_distance(10.0, zo)
    assert zi.shape == (2, 2)
    assert isinstance(thin_lens_image_distance(10.0, 20.0), float)
    assert image_distance_excess(10.0, zo).shape == (2, 2)
    assert thin_lens_object_distance(10.0, zi).shape == (2, 2)


def test_object_in_focal_plane_raises():
    with pytest.raises(ValueError, match="zo must differ from the focal length.*infinity.*1 value"):
        thin_lens_image_distance(10.0, [5.0, 10.0, 20.0])
    with pytest.raises(ValueError, match="infinity"):
        image_distance_excess(10.0, 10.0)
    with pytest.raises(ValueError, match="zi must differ from the focal length"):
        thin_lens_object_distance(10.0, 10.0)


@pytest.mark.parametrize(
    "func, f, z, match",
    [
        (thin_lens_image_distance, 10.0, 0.0, "zo must be positive"),
        (thin_lens_image_distance, 10.0, [-5.0, 20.0], "zo must be positive"),
        (thin_lens_image_distance, 0.0, 20.0, "f must be positive"),
        (thin_lens_image_distance, 10.0, np.inf, "zo must be finite"),
        (image_distance_excess, -1.0, 20.0, "f must be positive"),
        (image_distance_excess, 10.0, [np.nan], "zo must be finite"),
        (thin_lens_object_distance, 10.0, 5.0, r"zi must be > f .* or < 0"),
        (thin_lens_object_distance, 10.0, 0.0, r"in \[0, f\)"),
        (thin_lens_object_distance, 10.0, "far", "zi must be numeric"),
    ],
)
def test_thin_lens_bad_input(func, f, z, match):
    with pytest.raises(ValueError, match=match):
        func(f, z)

# -- hostile input: the adversarial QA's regression tests for this module (the cross-module input
# -- matrix is test_adversarial.py; the scene is reference.py's matrix scene) ------------------------


@pytest.mark.parametrize("f", [1e-200, 1e-100, 1.0, 1e100, 1e200])
def test_thin_lens_formulas_scale_with_f(f):
    # zi / f depends only on zo / f. The product f zo used to underflow to 0 (zi = 0 for f = 1e-200)
    # or overflow to inf (f = 1e200, zo = 1e300).
    ratios = np.array([2.0, 3.0, 1e3, 0.5, 1e-6])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        zi = pinhole.thin_lens_image_distance(f, ratios * f)
        zo = pinhole.thin_lens_object_distance(f, zi)
    np.testing.assert_allclose(zi / f, ratios / (ratios - 1), rtol=1e-14)
    np.testing.assert_allclose(zo / f, ratios, rtol=1e-12)  # the inverse loses digits as zo / f grows


def test_thin_lens_image_distance_beyond_float64_raises():
    # An object a hair off the focal plane of a 1e300 lens images beyond float64.
    with pytest.raises(ValueError, match="zo must be small enough for the image distance to fit in float64"):
        pinhole.thin_lens_image_distance(1e300, 1e300 * (1 + 2**-52))
