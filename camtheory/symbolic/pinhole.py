"""Derivation 9 (and the start of the notes): the pinhole camera and the thin lens.

The image of a point is where its ray through the centre of projection meets
the image plane: the plane z_c = -f behind the centre for the physical
pinhole (inverted image), the plane z_c = +f in front of it for the
computer-vision model. The thin-lens equation 1/f_lens = 1/z_o + 1/z_i relates
the focal length f_lens of a lens to the image distance z_i, which is what the
pinhole model's "f" really is.
"""

from functools import lru_cache

import sympy as sp

from ._core import assert_equal, assert_true, eq, f, u, v, xc, yc, zc

__all__ = ["pinhole", "check_pinhole", "thin_lens", "check_thin_lens", "zo", "zi", "f_lens", "image_distance"]

zo = sp.Symbol("z_o", positive=True)
#: The focal length of a thin lens: not the pinhole model's f, which is the image distance z_i.
f_lens = sp.Symbol(r"f_\mathrm{lens}", positive=True)
zi = sp.Symbol("z_i", real=True)
_k = sp.Symbol("k", real=True)  # ray parameter


def _ray_hit(plane_z):
    """Intersection of the ray k X_c (through the centre) with the plane z = plane_z: returns (u, v)."""
    k = sp.solve(sp.Eq(_k * zc, plane_z), _k)[0]
    return k * xc, k * yc


def pinhole():
    """Image coordinates of the physical pinhole and of the computer-vision model.

    The ray through the centre of projection and the point X_c is k X_c.
    It meets the plane z = -f at k = -f / z_c, so the physical pinhole sees
    (u, v) = (-f x_c / z_c, -f y_c / z_c): the image is point-reflected. The
    virtual plane z = +f of the computer-vision model gives the same
    coordinates without the minus sign.

    Returns
    -------
    dict of str to sympy objects
        ``"physical"``: Eq((u, v), (-f x_c / z_c, -f y_c / z_c));
        ``"virtual"``: Eq((u, v), (f x_c / z_c, f y_c / z_c)).
    """
    uv = sp.ImmutableMatrix([u, v])
    return {
        "physical": eq(uv, sp.ImmutableMatrix(_ray_hit(-f))),
        "virtual": eq(uv, sp.ImmutableMatrix(_ray_hit(f))),
    }


@lru_cache(maxsize=None)  # a proof is deterministic: run it once per process
def check_pinhole():
    """Prove the physical pinhole has u = -f x_c / z_c, v = -f y_c / z_c and the virtual plane the same with + signs.

    Returns True; raises AssertionError naming the failed identity.
    """
    up, vp = _ray_hit(-f)
    uv_, vv_ = _ray_hit(f)
    assert_equal(up, -f * xc / zc, "physical pinhole u")
    assert_equal(vp, -f * yc / zc, "physical pinhole v")
    assert_equal(uv_, f * xc / zc, "virtual image plane u")
    assert_equal(vv_, f * yc / zc, "virtual image plane v")
    # Similar triangles: the image is as far below the axis as the object is above, scaled by f / z_c.
    assert_equal(-up / xc, f / zc, "magnification f / z_c")
    return True


@lru_cache(maxsize=None)
def image_distance():
    """z_i solved from the thin-lens equation 1/f_lens = 1/z_o + 1/z_i: f_lens z_o / (z_o - f_lens)."""
    sol = sp.solve(sp.Eq(1 / f_lens, 1 / zo + 1 / zi), zi)
    assert_true(len(sol) == 1, f"the thin-lens equation should have one solution for z_i, got {sol}")
    return sol[0]


def thin_lens():
    """The image distance of a thin lens and how close it is to the lens's focal length f_lens.

    The lens's focal length is its own symbol, ``f_lens``, not the pinhole model's f (which is the image
    distance z_i). Solving 1/f_lens = 1/z_o + 1/z_i for the image distance gives
    z_i = f_lens z_o / (z_o - f_lens). The excess over the focal length is z_i - f_lens = f_lens^2 / (z_o - f_lens),
    so (z_i - f_lens) / f_lens = f_lens / (z_o - f_lens), which is f_lens / z_o + (f_lens / z_o)^2 + ... for a
    far object (a series in 1/z_o about z_o = infinity): the image distance tends to f_lens, and is within 1 %
    of it once the object is 100 focal lengths away.

    Returns
    -------
    dict of str to sympy objects
        ``"lens"``: the thin-lens equation; ``"z_i"``: Eq(z_i, f_lens z_o / (z_o - f_lens));
        ``"excess"``: Eq((z_i - f_lens)/f_lens, f_lens / (z_o - f_lens));
        ``"series"``: Eq((z_i - f_lens)/f_lens, its series in 1/z_o); ``"limit"``: Eq(lim z_i, f_lens).
    """
    zi_expr = image_distance()
    excess = sp.cancel((zi_expr - f_lens) / f_lens)
    series = sp.series(excess, zo, sp.oo, 4)
    # Displayed in the forms proved by check_thin_lens (sympy's own normal form puts f - z_o first).
    return {
        "lens": eq(1 / f_lens, 1 / zo + 1 / zi),
        "z_i": eq(zi, sp.Mul(f_lens * zo, sp.Pow(zo - f_lens, -1), evaluate=False)),
        "excess": eq((zi - f_lens) / f_lens, sp.Mul(f_lens, sp.Pow(zo - f_lens, -1), evaluate=False)),
        "series": eq((zi - f_lens) / f_lens, series),
        "limit": eq(sp.Limit(zi, zo, sp.oo), sp.limit(zi_expr, zo, sp.oo)),
    }


@lru_cache(maxsize=None)  # a proof is deterministic: run it once per process
def check_thin_lens():
    """Prove z_i = f_lens z_o / (z_o - f_lens), its excess f_lens/(z_o - f_lens) = f_lens/z_o + O(1/z_o^2), z_i -> f_lens, and 1 % at z_o = 101 f_lens.

    Returns True; raises AssertionError naming the failed identity.
    """
    F = f_lens
    zi_expr = image_distance()
    assert_equal(zi_expr, F * zo / (zo - F), "thin-lens image distance")
    assert_equal(1 / zo + 1 / zi_expr, 1 / F, "the solution satisfies the thin-lens equation")
    assert_equal((zi_expr - F) / F, F / (zo - F), "relative excess of z_i over f_lens")
    series = sp.series((zi_expr - F) / F, zo, sp.oo, 3).removeO()
    assert_equal(series, F / zo + F**2 / zo**2, "relative excess = f_lens/z_o + (f_lens/z_o)^2 + ...")
    assert_equal(sp.limit(zi_expr, zo, sp.oo), F, "z_i -> f_lens for a far object")
    assert_equal(((zi_expr - F) / F).subs(zo, 101 * F), sp.Rational(1, 100), "1 % excess at z_o = 101 f_lens")
    # 50 mm lens focused at 5 m: z_i = 50.505... mm.
    assert_equal(zi_expr.subs({F: 50, zo: 5000}), sp.Rational(5000, 99), "50 mm lens at 5 m")
    return True
