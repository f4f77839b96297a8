"""Figures that survive a close look (issue 25, item 5): no styling drops data, no text is clipped or covers another.

Every matplotlib figure of camtheory.figures is drawn with Agg. While it draws, every call that puts markers on the
canvas is recorded with the line it belongs to, so a series drawn by its markers alone can be compared with the
points it was given: the book style once thinned such series (``set_markevery``) and Fig. 7.9 showed 10 of its 38
points. Then the bounding boxes of every title, axis label, tick label, text and legend are compared with the
figure's canvas (clipped text) and with each other (overlapping text).
"""

import contextlib

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.text import Text

from camtheory.figures import _style
from test_figures_legibility import FIGURES, RENDERED, drawn  # noqa: F401 (drawn is a fixture)


@contextlib.contextmanager
def recording_markers():
    """Record, for every Line2D drawn, how many finite marker positions were sent to the renderer."""
    counts = {}
    original = Line2D.draw

    def draw(line, renderer):
        inner = renderer.draw_markers

        def draw_markers(gc, marker_path, marker_trans, path, trans, rgbFace=None):
            finite = np.isfinite(path.vertices).all(axis=1).sum() if len(path.vertices) else 0
            counts[id(line)] = counts.get(id(line), 0) + int(finite)
            return inner(gc, marker_path, marker_trans, path, trans, rgbFace)

        renderer.draw_markers = draw_markers
        try:
            return original(line, renderer)
        finally:
            renderer.draw_markers = inner

    Line2D.draw = draw
    try:
        yield counts
    finally:
        Line2D.draw = original


def _marker_only(line):
    return _style._no(line.get_linestyle()) and not _style._no(line.get_marker())


def _in_view(line):
    """The line's finite points inside its axes' view limits (those the figure can show)."""
    xy = np.asarray(line.get_xydata(), dtype=float)
    if xy.ndim != 2 or not len(xy):
        return 0
    ok = np.isfinite(xy).all(axis=1)
    ax = line.axes
    if ax is not None and ax.name == "rectilinear":
        (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
        ok &= (xy[:, 0] >= x0) & (xy[:, 0] <= x1) & (xy[:, 1] >= y0) & (xy[:, 1] <= y1)
    return int(ok.sum())


def dropped_points(fig):
    """(label, drawn, given) of every marker-only series of `fig` that drew fewer markers than it has points."""
    with recording_markers() as counts:
        FigureCanvasAgg(fig).draw()
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend()] + list(fig.legends)
    in_legend = {id(a) for lg in legends for a in lg.findobj(Line2D)}  # a legend's sample shows one marker
    out = []
    for line in fig.findobj(Line2D):
        if line.get_visible() and _marker_only(line) and line.axes is not None and id(line) not in in_legend:
            given = _in_view(line)
            drawn = counts.get(id(line), 0)
            if drawn < given:
                out.append((line.get_label(), drawn, given))
    return out


def test_the_marker_count_catches_a_thinned_series():
    fig = Figure(figsize=(4, 3))
    ax = fig.subplots()
    ax.plot(np.arange(40), np.arange(40), "o", label="all")
    thin, = ax.plot(np.arange(40), np.arange(40) + 1, "s", label="thinned")
    thin.set_markevery(5)
    assert dropped_points(fig) == [("thinned", 8, 40)]


def test_the_style_never_thins_a_marker_only_series():
    # Two entries told apart only by colour get distinct markers; a series of markers alone keeps all of them.
    with _style.style():
        fig, ax = _style.new_figure()
        ax.plot(np.arange(38), np.sin(np.arange(38)), "o", color="#0072B2", label="accepted")
        ax.plot(np.arange(38), np.cos(np.arange(38)), "o", color="#D55E00", label="rejected")
        ax.plot(np.arange(38), np.arange(38) / 38, "-", color="#009E73", label="line a")
        ax.plot(np.arange(38), np.arange(38) / 30, "-", color="#CC79A7", label="line b")
        ax.legend()
    assert dropped_points(fig) == []
    lines = {ln.get_label(): ln for ln in ax.lines}
    assert lines["line b"].get_markevery() is not None  # a drawn line may still carry a marker every few points


@pytest.mark.parametrize("fn", FIGURES)
def test_every_point_given_is_drawn(fn, drawn):
    assert dropped_points(drawn(fn)) == []


# --- text that is clipped or covers other text -------------------------------------------------------------------


@contextlib.contextmanager
def recording_texts():
    """Record every Text that is actually drawn (a tick label outside the view is not), with its box."""
    drawn = []
    original = Text.draw

    def draw(text, renderer):
        result = original(text, renderer)
        if text.get_visible() and text.get_text().strip():
            drawn.append((text, text.get_window_extent(renderer)))
        return result

    Text.draw = draw
    try:
        yield drawn
    finally:
        Text.draw = original


def _drawn(fig):
    """(texts drawn with their boxes, legends with their boxes) of `fig`, in display pixels."""
    with recording_texts() as drawn:
        canvas = FigureCanvasAgg(fig)
        canvas.draw()
    renderer = canvas.get_renderer()
    texts = [(t, bb) for t, bb in drawn if not (t.axes is not None and t.axes.name == "3d")]
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend()] + list(fig.legends)
    return texts, [(lg, lg.get_window_extent(renderer)) for lg in legends]


def clipped_texts(fig):
    """Texts and legends of `fig` that reach outside the figure's canvas (clipped), with their overhang in pixels."""
    texts, legends = _drawn(fig)
    W, H = fig.bbox.width, fig.bbox.height
    out = []
    for what, bb in [(t.get_text()[:30], bb) for t, bb in texts] + [("legend", bb) for _, bb in legends]:
        over = max(-bb.x0, bb.x1 - W, -bb.y0, bb.y1 - H)
        if over > 1.0:
            out.append((what, round(float(over), 1)))
    return out


def overlapping_texts(fig, tolerance=1.0):
    """Pairs of texts of `fig` whose boxes overlap by more than `tolerance` pixels each way, and texts under a
    legend that are not its own."""
    texts, legends = _drawn(fig)
    own = {id(t) for lg, _ in legends for t in [*lg.get_texts(), lg.get_title()]}
    free = [(t, bb) for t, bb in texts if id(t) not in own]

    def overlap(a, b):
        return min(a.x1, b.x1) - max(a.x0, b.x0) > tolerance and min(a.y1, b.y1) - max(a.y0, b.y0) > tolerance

    out = [(t1.get_text()[:25], t2.get_text()[:25])
           for i, (t1, b1) in enumerate(free) for t2, b2 in free[i + 1:] if overlap(b1, b2)]
    out += [("legend", t.get_text()[:25]) for _, lb in legends for t, bb in free if overlap(lb, bb)]
    return out


def _display_points(artist, markers_only=False):
    """Points of a data artist in display pixels: a line's vertices and points along its segments, a scatter's
    offsets; None for anything else. With `markers_only`, only the points drawn as markers (a line without
    markers has none)."""
    from matplotlib.collections import PathCollection

    if isinstance(artist, Line2D):
        xy = np.asarray(artist.get_xydata(), dtype=float)
        if xy.ndim != 2 or not len(xy):
            return None
        if markers_only:
            return None if _style._no(artist.get_marker()) else artist.get_transform().transform(xy)
        if not _style._no(artist.get_linestyle()) and len(xy) > 1:
            t = np.linspace(0, 1, 8)[:, None, None]
            xy = (xy[:-1] * (1 - t) + xy[1:] * t).reshape(-1, 2)
        return artist.get_transform().transform(xy)
    if isinstance(artist, PathCollection):
        offsets = np.asarray(artist.get_offsets(), dtype=float)
        return artist.get_offset_transform().transform(offsets) if len(offsets) else None
    return None


def legends_over_data(fig, margin=2.0):
    """(legend's first entry or text, number of data points under it) for every legend of `fig`, and every text
    drawn inside an axes (a text box, an annotation), that hides data. A legend must hide no point of any line or
    marker; a text no marker (a label may sit on a line it names, never on a data point)."""
    texts, legends = _drawn(fig)
    in_axes = [(t, bb) for t, bb in texts if t.axes is not None and t in t.axes.texts]
    out = []
    for legend, lb in legends + in_axes:
        own = {id(a) for a in legend.findobj()}
        hidden = 0
        for ax in fig.axes:
            if ax.name != "rectilinear":
                continue
            for artist in [*ax.lines, *ax.collections]:
                if id(artist) in own or not artist.get_visible():
                    continue
                pts = _display_points(artist, markers_only=isinstance(legend, Text))
                if pts is None:
                    continue
                pts = pts[np.isfinite(pts).all(axis=1)]
                inside = ((pts[:, 0] > lb.x0 + margin) & (pts[:, 0] < lb.x1 - margin)
                          & (pts[:, 1] > lb.y0 + margin) & (pts[:, 1] < lb.y1 - margin))
                hidden += int(inside.sum())
        if hidden:
            if isinstance(legend, Text):
                out.append((legend.get_text()[:25], hidden))
            else:
                entries = legend.get_texts()
                out.append((entries[0].get_text()[:25] if entries else "legend", hidden))
    return out


def test_the_box_checks_catch_planted_defects():
    fig = Figure(figsize=(4, 3), dpi=100)
    ax = fig.subplots()
    ax.set_title("a title far too long to fit in a figure only four inches wide, so it is cut")
    ax.text(0.5, 0.5, "one label", transform=ax.transAxes)
    ax.text(0.52, 0.5, "another label", transform=ax.transAxes)
    assert clipped_texts(fig) and clipped_texts(fig)[0][0].startswith("a title")
    assert ("one label", "another label") in overlapping_texts(fig)
    covered = Figure(figsize=(4, 3), dpi=100)
    ax = covered.subplots()
    ax.plot(np.linspace(0, 1, 50), np.full(50, 0.9), "o", label="data under the legend")
    ax.plot([0, 1], [0, 0.1], label="a line")
    ax.legend(loc="upper left")
    assert legends_over_data(covered) and legends_over_data(covered)[0][0] == "data under the legend"


@pytest.mark.parametrize("fn", [p for p in FIGURES if p.id.split(".")[1] not in RENDERED])
def test_no_text_is_clipped(fn, drawn):
    assert clipped_texts(drawn(fn)) == []


@pytest.mark.parametrize("fn", [p for p in FIGURES if p.id.split(".")[1] not in RENDERED])
def test_no_text_covers_another_or_sits_under_a_legend(fn, drawn):
    assert overlapping_texts(drawn(fn)) == []


@pytest.mark.parametrize("fn", [p for p in FIGURES if p.id.split(".")[1] not in RENDERED])
def test_no_legend_covers_data(fn, drawn):
    assert legends_over_data(drawn(fn)) == []
