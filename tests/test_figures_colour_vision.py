"""Figures for colour-blind eyes (issue 18): every matplotlib figure of camtheory.figures, checked three ways.

Every ``*_figure`` and every ``*_animation`` (its figure, on the first frame) is checked.

1. **Colours stay apart under colour-vision deficiency.** The colours a figure draws its data with (lines,
   markers, filled regions; colour-mapped data excepted, the book's colour map viridis is designed for this) are
   passed through the deuteranopia and protanopia simulations of Machado, Oliveira and Fernandes (2009, severity
   1, applied to linear RGB). Two colours of one axes that differ for normal vision (CIEDE2000 >= ``DISTINCT``)
   must still differ by at least ``MIN_CVD_DELTA_E`` for both simulations, unless their artists also differ in
   kind or style (a set of dots and a line, a solid and a dashed line). The book's palette
   (``_style.COLORS``) meets the same rule for every pair, which covers the rendered 3-D scenes too.
2. **Not by colour alone.** The entries of every legend differ in something besides colour: line style,
   marker, hatch or kind of artist (WCAG 1.4.1 Use of Color). ``_style.style()`` gives entries that only
   their colour told apart a marker or a hatch of their own (``_style.make_accessible``).
3. **Text contrast.** Every text of a figure has a contrast ratio of at least 4.5:1 (WCAG 1.4.3) with what is
   behind it: its box when it has one, else the axes or figure background (``make_accessible`` darkens a
   coloured label in its own hue where needed).

CIEDE2000 follows Sharma, Wu and Dalal (2005), checked below against their published test pairs. A
difference of 10 is far above the just-noticeable difference (about 1 to 2) and is what tells two thin lines
apart at a glance; the Okabe-Ito palette keeps at least 11 between its colours under both simulations.
"""

import importlib
import inspect
import itertools

import numpy as np
import pytest
from matplotlib.collections import Collection
from matplotlib.colors import to_rgba
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.text import Text

from camtheory.figures import _style

#: Two colours this far apart (CIEDE2000) for normal vision are meant to be told apart.
DISTINCT = 10.0
#: ... and must stay this far apart for deuteranopes and protanopes.
MIN_CVD_DELTA_E = 10.0
#: WCAG 1.4.3 contrast for text.
MIN_TEXT_CONTRAST = 4.5

#: Machado et al. (2009), severity 1.0, for linear RGB.
MACHADO_2009 = {
    "protanopia": np.array([[0.152286, 1.052583, -0.204868],
                            [0.114503, 0.786281, 0.099216],
                            [-0.003882, -0.048116, 1.051998]]),
    "deuteranopia": np.array([[0.367322, 0.860646, -0.227968],
                              [0.280085, 0.672501, 0.047413],
                              [-0.011820, 0.042940, 0.968881]]),
}

CHAPTERS = ["pinhole", "frames", "camera", "approximations", "affine", "rotations", "invariants", "images", "real_cameras"]
#: Figures that are pictures rendered by pyvista (their colours are the palette's, tested on its own).
RENDERED = {"image_planes_figure", "four_frames_figure", "projection_rays_figure", "axis_angle_figure"}


# ----------------------------------------------------------------------------------------------------------
# Colour science
# ----------------------------------------------------------------------------------------------------------

def _linear(rgb):
    c = np.asarray(rgb, dtype=float)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def _encode(linear):
    c = np.clip(linear, 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)


def simulate(rgb, kind):
    """sRGB colours (0-1, shape (..., 3)) as seen with the colour-vision deficiency `kind`."""
    return _encode(_linear(rgb) @ MACHADO_2009[kind].T)


def lab(rgb):
    """CIE L*a*b* (D65) of sRGB colours (0-1)."""
    m = np.array([[0.4124564, 0.3575761, 0.1804375], [0.2126729, 0.7151522, 0.0721750],
                  [0.0193339, 0.1191920, 0.9503041]])
    xyz = _linear(rgb) @ m.T / np.array([0.95047, 1.0, 1.08883])
    f = np.where(xyz > (6 / 29) ** 3, np.cbrt(xyz), xyz / (3 * (6 / 29) ** 2) + 4 / 29)
    return np.stack([116 * f[..., 1] - 16, 500 * (f[..., 0] - f[..., 1]), 200 * (f[..., 1] - f[..., 2])], axis=-1)


def ciede2000(lab1, lab2):
    """CIEDE2000 colour difference of two L*a*b* colours (Sharma, Wu and Dalal 2005)."""
    (l1, a1, b1), (l2, a2, b2) = lab1, lab2
    c_bar = (np.hypot(a1, b1) + np.hypot(a2, b2)) / 2
    g = 0.5 * (1 - np.sqrt(c_bar ** 7 / (c_bar ** 7 + 25.0 ** 7)))
    a1p, a2p = (1 + g) * a1, (1 + g) * a2
    c1p, c2p = np.hypot(a1p, b1), np.hypot(a2p, b2)
    h1p = np.degrees(np.arctan2(b1, a1p)) % 360 if c1p else 0.0
    h2p = np.degrees(np.arctan2(b2, a2p)) % 360 if c2p else 0.0
    dh = 0.0 if c1p * c2p == 0 else (h2p - h1p + 180) % 360 - 180
    if c1p * c2p and abs(h2p - h1p) == 180:  # the convention of the paper for opposite hues
        dh = 180.0 if h2p <= h1p else -180.0
    d_l, d_c = l2 - l1, c2p - c1p
    d_h = 2 * np.sqrt(c1p * c2p) * np.sin(np.radians(dh / 2))
    l_bar, cp_bar = (l1 + l2) / 2, (c1p + c2p) / 2
    if c1p * c2p == 0:
        h_bar = h1p + h2p
    elif abs(h1p - h2p) <= 180:
        h_bar = (h1p + h2p) / 2
    else:
        h_bar = (h1p + h2p + 360) / 2 if h1p + h2p < 360 else (h1p + h2p - 360) / 2
    t = (1 - 0.17 * np.cos(np.radians(h_bar - 30)) + 0.24 * np.cos(np.radians(2 * h_bar))
         + 0.32 * np.cos(np.radians(3 * h_bar + 6)) - 0.20 * np.cos(np.radians(4 * h_bar - 63)))
    d_theta = 30 * np.exp(-(((h_bar - 275) / 25) ** 2))
    r_c = 2 * np.sqrt(cp_bar ** 7 / (cp_bar ** 7 + 25.0 ** 7))
    s_l = 1 + 0.015 * (l_bar - 50) ** 2 / np.sqrt(20 + (l_bar - 50) ** 2)
    s_c, s_h = 1 + 0.045 * cp_bar, 1 + 0.015 * cp_bar * t
    r_t = -np.sin(np.radians(2 * d_theta)) * r_c
    return float(np.sqrt((d_l / s_l) ** 2 + (d_c / s_c) ** 2 + (d_h / s_h) ** 2 + r_t * (d_c / s_c) * (d_h / s_h)))


def delta_e(rgb1, rgb2, kind=None):
    """CIEDE2000 between two sRGB colours (0-1), for normal vision or as seen with deficiency `kind`."""
    if kind is not None:
        rgb1, rgb2 = simulate(rgb1, kind), simulate(rgb2, kind)
    return ciede2000(lab(np.asarray(rgb1)), lab(np.asarray(rgb2)))


def contrast(rgb1, rgb2):
    """WCAG contrast ratio of two sRGB colours (0-1)."""
    y1, y2 = (float(_linear(c) @ [0.2126, 0.7152, 0.0722]) for c in (rgb1, rgb2))
    return (max(y1, y2) + 0.05) / (min(y1, y2) + 0.05)


def over(rgba, background):
    """An RGBA colour composited over an opaque RGB background."""
    rgba = np.asarray(rgba, dtype=float)
    return rgba[:3] * rgba[3] + np.asarray(background[:3], dtype=float) * (1 - rgba[3])


def cvd_conflicts(colours, distinct=DISTINCT, minimum=MIN_CVD_DELTA_E):
    """Pairs of `colours` (opaque sRGB, 0-1) that differ for normal vision but merge for a deficiency."""
    unique = sorted({tuple(np.round(c, 3)) for c in colours})
    found = []
    for a, b in itertools.combinations(unique, 2):
        if delta_e(a, b) < distinct:
            continue
        for kind in MACHADO_2009:
            d = delta_e(a, b, kind)
            if d < minimum:
                found.append((_hex(a), _hex(b), kind, round(d, 1)))
    return found


def _hex(rgb):
    return "#" + "".join(f"{round(255 * float(c)):02X}" for c in rgb)


# ----------------------------------------------------------------------------------------------------------
# What a figure draws
# ----------------------------------------------------------------------------------------------------------

def data_colours(ax):
    """(colour, style) of the data drawn in `ax`: opaque colours over its background, with what else tells the
    artist apart (``_style.legend_signature``: kind, line style, marker, hatch).

    Lines, markers, collections and patches count; colour-mapped collections (the colour map's business) and
    images do not.
    """
    bg = to_rgba(ax.get_facecolor())
    found = []
    for line in ax.lines:
        if not line.get_visible():
            continue
        sig = _style.legend_signature(line)
        if line.get_linestyle() not in ("None", "none", "", " "):
            found.append((over(to_rgba(line.get_color(), line.get_alpha()), bg), sig))
        if line.get_marker() not in (None, "None", "none", "", " "):
            face = line.get_markerfacecolor()
            if face not in ("none", "None") and to_rgba(face)[3] > 0:
                found.append((over(to_rgba(face, line.get_alpha()), bg), sig))
    for coll in ax.collections:
        if not coll.get_visible() or coll.get_array() is not None:
            continue
        sig = _style.legend_signature(coll)
        edges = list(coll.get_edgecolors()) if np.any(coll.get_linewidths()) else []
        found += [(over(rgba, bg), sig) for rgba in list(coll.get_facecolors()) + edges if rgba[3] > 0.05]
    for patch in ax.patches:
        if patch.get_visible():
            sig = _style.legend_signature(patch)
            for rgba in (patch.get_facecolor() if patch.get_fill() else (0, 0, 0, 0), patch.get_edgecolor()):
                if rgba[3] > 0.05:
                    found.append((over(rgba, bg), sig))
    return found


def axes_conflicts(ax):
    """Colour pairs of `ax` that merge for a deficiency between artists that nothing else tells apart."""
    groups = {}
    for colour, sig in data_colours(ax):
        groups.setdefault(sig, []).append(colour)
    return [c for colours in groups.values() for c in cvd_conflicts(colours)]


def legend_conflicts(fig):
    """Legend entries of `fig` that only their colour tells apart: list of (label, label)."""
    found = []
    for legend in fig.legends + [ax.get_legend() for ax in fig.axes if ax.get_legend()]:
        entries = [(text.get_text(), _style.legend_signature(handle))
                   for text, handle in zip(legend.get_texts(), legend.legend_handles) if handle is not None]
        for (la, sa), (lb, sb) in itertools.combinations(entries, 2):
            if sa == sb:
                found.append((la, lb))
    return found


def text_contrast_problems(fig, minimum=MIN_TEXT_CONTRAST):
    """Texts of `fig` with less than `minimum` contrast against what is behind them (box, axes or figure)."""
    found = []
    for text in fig.findobj(Text):
        if not text.get_visible() or not text.get_text().strip():
            continue
        behind = np.asarray(_style.text_background(text))
        colour = over(to_rgba(text.get_color(), text.get_alpha()), behind)
        ratio = contrast(colour, behind)
        if ratio < minimum:
            found.append((text.get_text()[:30], _hex(colour), _hex(behind), round(ratio, 2)))
    return found


def _figure_functions():
    for chapter in CHAPTERS:
        module = importlib.import_module(f"camtheory.figures.{chapter}")
        for name, fn in inspect.getmembers(module, inspect.isfunction):
            # Animations too: their figure (as the first frame shows it) is what the player's frames show.
            if (name.endswith("_figure") or name.endswith("_animation")) and fn.__module__ == module.__name__:
                yield pytest.param(fn, id=f"{chapter}.{name}",
                                   marks=[pytest.mark.skip(reason="a pyvista rendering: see the palette test")]
                                   if name in RENDERED else [])


@pytest.fixture(scope="module")
def drawn():
    cache = {}

    def draw(fn):
        if fn not in cache:
            drawn = fn()
            cache[fn] = getattr(drawn, "_fig", drawn)  # an Animation: the figure of its frames
        return cache[fn]

    return draw


# ----------------------------------------------------------------------------------------------------------
# The tests
# ----------------------------------------------------------------------------------------------------------

@pytest.mark.parametrize(("lab1", "lab2", "expected"), [
    # Sharma, Wu and Dalal (2005), table 1: pairs 1, 7, 13, 17, 25 and 34.
    ((50.0, 2.6772, -79.7751), (50.0, 0.0, -82.7485), 2.0425),
    ((50.0, 0.0, 0.0), (50.0, -1.0, 2.0), 2.3669),
    ((50.0, 2.4900, -0.0010), (50.0, -2.4900, 0.0009), 7.1792),
    ((50.0, 2.5, 0.0), (73.0, 25.0, -18.0), 27.1492),
    ((60.2574, -34.0099, 36.2677), (60.4626, -34.1751, 39.4387), 1.2644),
    ((22.7233, 20.0904, -46.6940), (23.0331, 14.9730, -42.5619), 2.0373),
])
def test_ciede2000_matches_the_published_test_pairs(lab1, lab2, expected):
    assert ciede2000(lab1, lab2) == pytest.approx(expected, abs=1e-4)


def test_the_simulations_merge_red_and_green_and_keep_grey():
    red, green, grey = (0.8, 0.1, 0.1), (0.1, 0.6, 0.1), (0.5, 0.5, 0.5)
    assert delta_e(red, green) > 60
    for kind in MACHADO_2009:
        assert np.allclose(simulate(grey, kind), grey, atol=0.01)  # neutral colours are kept
    assert delta_e(red, green, "deuteranopia") < 25
    # A classic red/green pair is flagged, the palette's blue and orange are not.
    assert cvd_conflicts([(0.84, 0.15, 0.16), (0.17, 0.63, 0.17)])
    assert not cvd_conflicts([to_rgba("#0072B2")[:3], to_rgba("#E69F00")[:3]])


def test_the_palette_stays_distinguishable_for_deuteranopes_and_protanopes():
    colours = [to_rgba(c)[:3] for c in set(_style.COLORS.values()) | set(_style.CYCLE)] + [(1.0, 1.0, 1.0)]
    assert cvd_conflicts(colours) == []


def test_the_checkers_catch_planted_defects():
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.subplots()
    ax.plot([0, 1], [0, 1], color="#D62728", label="red")
    ax.plot([0, 1], [1, 0], color="#2CA02C", label="green")  # same style, only the hue differs
    ax.text(0.5, 0.5, "faint", color="#BBBBBB")
    ax.legend()
    assert axes_conflicts(ax)
    assert legend_conflicts(fig) == [("red", "green")]
    assert [p[0] for p in text_contrast_problems(fig)] == ["faint"]
    # make_accessible (run by _style.style() on every figure of the book) repairs both.
    _style.make_accessible(fig)
    assert legend_conflicts(fig) == []
    assert ax.lines[1].get_marker() not in (None, "None", "none", "")
    assert text_contrast_problems(fig) == []
    assert delta_e(to_rgba(ax.texts[0].get_color())[:3], to_rgba("#BBBBBB")[:3]) < 40  # still a grey


@pytest.mark.parametrize("fn", list(_figure_functions()))
def test_figure_colours_survive_colour_vision_deficiency(fn, drawn):
    fig = drawn(fn)
    problems = {i: axes_conflicts(ax) for i, ax in enumerate(fig.axes)}
    assert {i: p for i, p in problems.items() if p} == {}


@pytest.mark.parametrize("fn", list(_figure_functions()))
def test_legend_entries_differ_in_more_than_colour(fn, drawn):
    assert legend_conflicts(drawn(fn)) == []


@pytest.mark.parametrize("fn", list(_figure_functions()))
def test_figure_text_has_enough_contrast(fn, drawn):
    assert text_contrast_problems(drawn(fn)) == []
