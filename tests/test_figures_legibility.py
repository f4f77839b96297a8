"""Figures that read at the column width (issue 14, item 4): every matplotlib figure of camtheory.figures.

A figure is shown one figure inch to one CSS inch (its PNG has twice as many pixels, and the page is told the
display width, ``_style.display_width``), and never wider than the book's text column, :data:`COLUMN_PX` = 688
CSS px (``_style.COLUMN_PX``): a figure wider than that would be shrunk to it (``max-width: 100%``). So a font of
``s`` points in a figure ``w`` inches wide is seen at

    effective size = s * min(COLUMN_PX, w * 96) / (w * 96)   points

(96 CSS px per inch), and every text of every figure must be at least :data:`MIN_EFFECTIVE_PT` = 9 pt
there. A figure has at most :data:`MAX_PANELS` = 4 panels (axes, colour bars excepted): more do not
read at the column width and are split into several figures.

Rendered 3-D scenes (pyvista) carry their labels in the picture, as 3-D text: ``_scene.label_heights``
measures how tall each is drawn in the render, ``_scene.record_label_heights`` carries that into the figure
(``fig.camtheory_scene_labels``, figure pixels). pyvista scales a label's glyphs so that the whole string
has the label's height, from its lowest descender to its highest ascender, so the font size it amounts to
depends on its letters (:func:`label_em`): "x" is one x-height tall (0.55 em), "centre" one capital height
(0.73 em), "x_c" or "ray" an x-height and a descender (0.8 em), "plane" ascender to descender (1.17 em).
That font size, seen at the column width, must be at least 9 pt as well.
"""

import importlib
import inspect

import pytest
from matplotlib.figure import Figure
from matplotlib.text import Text

#: Width in CSS pixels of the book's text column (see the module docstring).
COLUMN_PX = 688
#: CSS pixels per inch.
CSS_PX_PER_INCH = 96
#: No text smaller than this, in points, at the column width.
MIN_EFFECTIVE_PT = 9.0
#: At most this many panels a figure.
MAX_PANELS = 4

#: pyvista renderings among the figures: their labels are 3-D text in the picture.
RENDERED = {"image_planes_figure", "four_frames_figure", "projection_rays_figure", "axis_angle_figure"}

CHAPTERS = ["pinhole", "frames", "camera", "approximations", "affine", "rotations", "invariants", "images", "real_cameras"]


def display_scale(fig, column_px=COLUMN_PX):
    """The factor from a font size in `fig` to the size a reader sees in the column (effective pt = pt * this)."""
    shown_px = fig.get_figwidth() * CSS_PX_PER_INCH  # one figure inch to one CSS inch
    return min(column_px, shown_px) / shown_px


def effective_sizes(fig, column_px=COLUMN_PX):
    """(effective size in pt, text) of every visible, non-empty text of `fig` at the column width."""
    fig.canvas.draw()  # tick labels exist once the figure is drawn
    scale = display_scale(fig, column_px)
    return [(t.get_fontsize() * scale, t.get_text()) for t in fig.findobj(Text)
            if t.get_visible() and t.get_text().strip() and _shown(t)]


def _shown(text):
    # A tick label outside its axis' view limits is not drawn.
    return text.get_figure(root=True) is not None


def small_texts(fig, minimum=MIN_EFFECTIVE_PT, column_px=COLUMN_PX):
    """Texts of `fig` seen smaller than `minimum` points at the column width: list of (text, pt)."""
    return sorted({(text[:40], round(size, 1)) for size, text in effective_sizes(fig, column_px) if size < minimum - 0.005})


def label_em(text):
    """The height of the string `text` in em of its font (from DejaVu Sans and VTK's Arial-like vector font)."""
    tall = any(ch.isupper() or ch.isdigit() or ch in "bdfhiklt=" for ch in text)  # up to cap height or more
    low = any(ch in "gjpqy_," for ch in text)  # below the baseline
    return {(True, True): 1.17, (True, False): 0.73, (False, True): 0.8, (False, False): 0.55}[(tall, low)]


def small_scene_labels(fig, minimum=MIN_EFFECTIVE_PT, column_px=COLUMN_PX):
    """3-D labels of a rendered scene in `fig` whose font size, seen at the column width, is under `minimum`
    points: list of (text, pt)."""
    shown_px = min(column_px, fig.get_figwidth() * CSS_PX_PER_INCH)
    pt_per_figure_px = shown_px / (fig.get_figwidth() * fig.dpi) * 72 / CSS_PX_PER_INCH
    sizes = [(text, h * pt_per_figure_px / label_em(text)) for text, h in getattr(fig, "camtheory_scene_labels", [])]
    return [(text, round(pt, 1)) for text, pt in sizes if pt < minimum - 0.005]


def panels(fig):
    """The panels of `fig`: its visible axes, colour bars excepted."""
    return [ax for ax in fig.get_axes() if ax.get_visible() and getattr(ax, "_colorbar", None) is None
            and ax.get_label() != "<colorbar>"]


def _figure_functions():
    for chapter in CHAPTERS:
        module = importlib.import_module(f"camtheory.figures.{chapter}")
        for name, fn in inspect.getmembers(module, inspect.isfunction):
            if name.endswith("_figure") and fn.__module__ == module.__name__ and not name.startswith("_"):
                yield pytest.param(fn, id=f"{chapter}.{name}")


FIGURES = list(_figure_functions())


@pytest.fixture(scope="module")
def drawn():
    cache = {}

    def draw(fn):
        if fn not in cache:
            cache[fn] = fn()
        return cache[fn]

    return draw


def test_every_chapter_module_is_enumerated():
    assert len(FIGURES) >= 30
    assert {p.id.split(".")[0] for p in FIGURES} == set(CHAPTERS)


def test_the_measures_catch_planted_defects():
    fig = Figure(figsize=(9.0, 4.0), dpi=96)
    axes = fig.subplots(2, 3)
    axes[0, 0].text(0.5, 0.5, "tiny", fontsize=8)
    axes[0, 1].set_title("ok", fontsize=12)
    # 9 in is 864 CSS px, shrunk to the 688 px column: 8 pt reads as 6.4 pt, 12 pt as 9.6 pt.
    assert display_scale(fig) == pytest.approx(688 / 864)
    assert ("tiny", 6.4) in small_texts(fig)
    assert all(text != "ok" for text, _ in small_texts(fig))
    assert len(panels(fig)) == 6
    # A figure at most as wide as the column is shown at its own size: 8.5 pt stays 8.5 pt, and is too small.
    narrow = Figure(figsize=(4.0, 3.0), dpi=96)
    narrow.text(0.5, 0.5, "too small", fontsize=8.5)
    narrow.text(0.5, 0.2, "large enough", fontsize=9)
    assert display_scale(narrow) == pytest.approx(1.0)
    assert small_texts(narrow) == [("too small", 8.5)]
    # Colour bars are not panels.
    ax = narrow.subplots()
    narrow.colorbar(ax.imshow([[0, 1], [1, 0]]), ax=ax)
    assert len(panels(narrow)) == 1


@pytest.mark.parametrize("fn", FIGURES)
def test_no_text_smaller_than_9_pt_at_the_column_width(fn, drawn):
    assert small_texts(drawn(fn)) == []


@pytest.mark.parametrize("fn", FIGURES)
def test_at_most_four_panels(fn, drawn):
    assert len(panels(drawn(fn))) <= MAX_PANELS


@pytest.mark.parametrize("fn", [p for p in FIGURES if p.id.split(".")[1] in RENDERED])
def test_labels_of_rendered_scenes_read_at_the_column_width(fn, drawn):
    fig = drawn(fn)
    assert getattr(fig, "camtheory_scene_labels", [])  # the scene's labels were measured
    assert small_scene_labels(fig) == []


def test_the_circle_cone_scene_reads_at_the_column_width():
    # Chapter 7 shows this scene through figures.scene_figure, not through a *_figure function.
    from camtheory.figures import _scene, invariants

    fig = _scene.scene_figure(invariants.projected_circle_scene())
    assert fig.camtheory_scene_labels and small_scene_labels(fig) == []


def test_scene_label_heights_follow_the_label_size(scene):
    # A label twice as tall is drawn twice as tall; shown in a figure half as wide, it is printed half as tall.
    pl = scene.new_plotter(window_size=(200, 150))
    scene.set_view(pl, position=(0, 0, -10), focal_point=(0, 0, 0), up=(0, -1, 0))
    scene.add_label(pl, "A", (0, 0, 0), 0.5)
    scene.add_label(pl, "A", (1, 1, 0), 1.0)
    (_, h1), (_, h2) = scene.label_heights(pl)
    assert h2 == pytest.approx(2 * h1, rel=1e-6) and h1 > 1
    img = scene.render(pl)
    pl.close()
    wide, narrow = scene.image_figure(img, width=7.0), scene.image_figure(img, width=3.5)
    for fig in (wide, narrow):
        scene.record_label_heights(fig, fig.axes[0], img.shape[1], [("A", h1)])
    assert narrow.camtheory_scene_labels[0][1] == pytest.approx(wide.camtheory_scene_labels[0][1] / 2, rel=0.05)
    # 200 px of scene shown 8 in wide: a 1-pt-tall label is flagged, a large one is not.
    tiny = Figure(figsize=(8.0, 4.0), dpi=110)
    tiny.camtheory_scene_labels = [("tiny", 2.0), ("large", 40.0)]
    assert [t for t, _ in small_scene_labels(tiny)] == ["tiny"]
    # The same height is a larger font for "x" (an x-height) than for "plane" (ascender to descender).
    assert label_em("x") < label_em("x_c") < label_em("plane") and label_em("centre") == 0.73
    both = Figure(figsize=(8.0, 4.0), dpi=110)
    both.camtheory_scene_labels = [("x", 12.0), ("plane", 12.0)]
    assert [t for t, _ in small_scene_labels(both)] == ["plane"]
