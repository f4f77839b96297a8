"""Figures that read at the column width (issue 14, item 4): every matplotlib figure of camtheory.figures.

A figure's PNG is shown scaled to the book's column: an image wider than the column is shrunk to it
(``max-width: 100%``), a narrower one is shown at its own size (one PNG pixel to one CSS pixel). The column
of the book's theme (sphinx-book-theme 1.3 on pydata-sphinx-theme 0.17) is at most 60em (960 CSS px) wide,
less its paddings: 790 CSS px of text, and a cell output image gets :data:`COLUMN_PX` = 774 of them
(measured in Chromium at 1440 and 1920 px wide windows; narrower windows shrink figures further, and a
reader can zoom). So a font of ``s`` points in a figure ``w`` inches wide at ``dpi`` is seen at

    effective size = s * min(COLUMN_PX, w * dpi) / (w * 96)   points

(96 CSS px per inch), and every text of every figure must be at least :data:`MIN_EFFECTIVE_PT` = 9 pt
there. A figure has at most :data:`MAX_PANELS` = 4 panels (axes, colour bars excepted): more do not
read at the column width and are split into several figures.

Rendered 3-D scenes (pyvista) carry their labels in the picture; their titles are checked here.
"""

import importlib
import inspect

import pytest
from matplotlib.figure import Figure
from matplotlib.text import Text

#: Width in CSS pixels of an output image in the widest column of the book's theme (see the module docstring).
COLUMN_PX = 774
#: CSS pixels per inch.
CSS_PX_PER_INCH = 96
#: No text smaller than this, in points, at the column width.
MIN_EFFECTIVE_PT = 9.0
#: At most this many panels a figure.
MAX_PANELS = 4

CHAPTERS = ["pinhole", "frames", "camera", "approximations", "affine", "rotations", "invariants", "images"]


def display_scale(fig, column_px=COLUMN_PX):
    """The factor from a font size in `fig` to the size a reader sees in the column (effective pt = pt * this)."""
    width_px = fig.get_figwidth() * fig.dpi
    return min(column_px, width_px) / (fig.get_figwidth() * CSS_PX_PER_INCH)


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
    fig = Figure(figsize=(9.0, 4.0), dpi=110)
    axes = fig.subplots(2, 3)
    axes[0, 0].text(0.5, 0.5, "tiny", fontsize=7)
    axes[0, 1].set_title("ok", fontsize=12)
    # 9 in at 110 dpi is 990 px, shown at 774 CSS px: 7 pt reads as 6.3 pt, 12 pt as 10.75 pt.
    assert display_scale(fig) == pytest.approx(774 / 864)
    assert ("tiny", 6.3) in small_texts(fig)
    assert all(text != "ok" for text, _ in small_texts(fig))
    assert len(panels(fig)) == 6
    # A narrow figure is shown at its own size (one PNG pixel a CSS pixel): its fonts read larger.
    narrow = Figure(figsize=(4.0, 3.0), dpi=110)
    narrow.text(0.5, 0.5, "small but shown large", fontsize=8)
    assert display_scale(narrow) == pytest.approx(110 / 96)
    assert small_texts(narrow) == []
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
