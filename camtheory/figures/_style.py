"""Shared matplotlib style for every figure of the book.

All 2-D figures (and the 2-D frame around rendered 3-D scenes) go through
:func:`new_figure` so that the chapters look alike: the same width, dpi,
fonts, colour palette and an opaque white background (the book theme has a
dark mode; a transparent PNG would put black axes on a black page).

Figures are built with :class:`matplotlib.figure.Figure` directly, not with
``pyplot``: nothing is registered with a GUI or inline backend, so a figure
is displayed exactly once (when a notebook cell returns it) and is garbage
collected afterwards. :func:`register_notebook_display` teaches IPython to show
such a figure as a PNG whatever ``MPLBACKEND`` says (the book builds with
``MPLBACKEND=Agg``, where IPython would otherwise print ``<Figure ...>``).

Colour names follow the roles they play in the book, so the same thing has
the same colour on every page (the object is always green, the perspective
image always blue, and so on).
"""

import contextlib
import io
import os
from pathlib import Path

import matplotlib
from matplotlib.figure import Figure

#: CSS pixels per inch: a figure is shown one figure inch to one CSS inch, so a font of s points reads as s points.
CSS_PX_PER_INCH = 96
#: Width in CSS pixels of the book's text column, and so of a full-width figure.
COLUMN_PX = 688
#: Default figure width in inches: the column's width (688 px / 96 = 7.17 in).
FIG_WIDTH = COLUMN_PX / CSS_PX_PER_INCH
#: Default height-to-width ratio of a single-panel figure.
ASPECT = 0.55
#: The figures' own resolution: one figure pixel is one CSS pixel (their layout, and the tests, count in these).
DPI = CSS_PX_PER_INCH
#: The PNGs shown in the book have twice as many pixels as the figure is displayed wide (sharp on high-density
#: screens); :func:`register_notebook_display` tells the page the display width.
PNG_DPI = 2 * DPI

#: Okabe-Ito palette (readable by colour-blind readers), named by the role each colour plays.
COLORS = {
    "object": "#009E73",        # the 3-D object and object frame (green)
    "camera": "#0072B2",        # camera frame, full perspective image (blue)
    "image": "#D55E00",         # image plane / image frame (vermillion)
    "pixel": "#CC79A7",         # row-column frame (purple)
    "perspective": "#0072B2",   # full perspective projection (blue)
    "weak": "#E69F00",          # weak perspective (orange)
    "orthographic": "#56B4E9",  # orthographic (sky blue)
    "scaled": "#F0E442",        # scaled orthographic (yellow)
    "para": "#CC79A7",          # para-perspective (purple)
    "affine": "#D55E00",        # affine camera (vermillion)
    "error": "#D55E00",         # error arrows / error curves
    "guide": "#666666",         # reference lines, thresholds, rays (grey; 5.7:1 on white, apart from green for deuteranopes)
    "black": "#000000",
}

#: Colour cycle used when a plot has several series without a role.
CYCLE = ["#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#F0E442", "#000000"]

#: Colour map for scalar error fields (perceptually uniform, monotone in lightness).
ERROR_CMAP = "viridis"

#: rcParams applied while a figure is being built.
RC = {
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "figure.facecolor": "white",
    "figure.edgecolor": "white",
    "savefig.facecolor": "white",
    "savefig.edgecolor": "white",
    "savefig.transparent": False,
    "axes.facecolor": "white",
    "axes.edgecolor": "#333333",
    "axes.labelcolor": "#222222",
    "axes.titlesize": 12,
    "axes.titleweight": "semibold",
    "axes.labelsize": 11,
    "axes.grid": True,
    "axes.axisbelow": True,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.prop_cycle": matplotlib.cycler(color=CYCLE),
    "grid.color": "#DDDDDD",
    "grid.linewidth": 0.7,
    "xtick.labelsize": 10,
    "ytick.labelsize": 10,
    "xtick.color": "#333333",
    "ytick.color": "#333333",
    "legend.fontsize": 10,
    "legend.frameon": True,
    "legend.framealpha": 0.9,
    "legend.edgecolor": "#CCCCCC",
    "lines.linewidth": 1.8,
    "lines.markersize": 5,
    "font.size": 11,
    "font.family": "DejaVu Sans",
    "mathtext.fontset": "dejavusans",
    "figure.titlesize": 13,
    "figure.titleweight": "semibold",
    "image.cmap": ERROR_CMAP,
}


#: Figures made by :func:`new_figure` inside the innermost open :func:`style` context.
_OPEN = []

#: WCAG 1.4.3: the contrast of a figure's text with what is behind it.
MIN_TEXT_CONTRAST = 4.5
#: Markers and hatches given to legend entries that only their colour told apart (WCAG 1.4.1).
LEGEND_MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")
LEGEND_HATCHES = ("//", "\\\\", "xx", "..", "++", "oo")


@contextlib.contextmanager
def style():
    """Context manager that applies the book style (:data:`RC`) to figures built inside it.

    Fonts, tick sizes and colour cycles are read when artists are created, so
    the whole figure function body should run inside the context. On leaving
    it, every figure made by :func:`new_figure` inside goes through
    :func:`make_accessible` (text contrast, legends not by colour alone).
    """
    _OPEN.append([])
    try:
        with matplotlib.rc_context(RC):
            yield
    finally:
        for fig in _OPEN.pop():
            make_accessible(fig)


def _no(value):
    return value is None or (isinstance(value, str) and value.strip().lower() in ("", "none"))


def legend_signature(handle):
    """What tells a legend entry apart besides its colour: kind of artist, line style, marker, hatch."""
    from matplotlib.collections import Collection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    if isinstance(handle, Line2D):
        ls = None if _no(handle.get_linestyle()) else handle.get_linestyle()
        marker = None if _no(handle.get_marker()) else handle.get_marker()
        filled = marker is not None and not _no(handle.get_markerfacecolor())
        return ("line", ls, marker, filled, round(float(handle.get_linewidth()) * 2) / 2 if ls else None)
    if isinstance(handle, Patch):
        return ("patch", handle.get_hatch(), handle.get_fill(), handle.get_linestyle())
    if isinstance(handle, Collection):
        paths = handle.get_paths()
        return ("collection", type(handle).__name__, len(paths[0].vertices) if paths else 0, handle.get_hatch())
    return (type(handle).__name__,)


def _contrast(rgb1, rgb2):
    def lum(c):
        c = [x / 12.92 if x <= 0.04045 else ((x + 0.055) / 1.055) ** 2.4 for x in c[:3]]
        return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]

    a, b = lum(rgb1), lum(rgb2)
    return (max(a, b) + 0.05) / (min(a, b) + 0.05)


def _over(rgba, background):
    return tuple(rgba[i] * rgba[3] + background[i] * (1 - rgba[3]) for i in range(3))


def text_background(text):
    """The opaque colour behind a :class:`~matplotlib.text.Text`: its box, else its axes, else the figure."""
    from matplotlib.colors import to_rgba

    fig = text.get_figure(root=True) if hasattr(text, "get_figure") else text.figure
    behind = to_rgba(fig.get_facecolor())[:3] if fig is not None else (1.0, 1.0, 1.0)
    ax = text.axes
    if ax is not None and ax.patch.get_visible():
        behind = _over(to_rgba(ax.get_facecolor()), behind)
    box = text.get_bbox_patch()
    if box is not None and box.get_facecolor()[3] > 0:
        behind = _over(box.get_facecolor(), behind)
    return behind


def readable_colour(colour, background, minimum=MIN_TEXT_CONTRAST):
    """`colour` darkened (on a light background) or lightened (on a dark one) to `minimum` contrast."""
    from matplotlib.colors import to_rgba

    rgb = _over(to_rgba(colour), background)
    if _contrast(rgb, background) >= minimum:
        return colour
    light_bg = _contrast((1, 1, 1), background) < _contrast((0, 0, 0), background)
    target = (0.0, 0.0, 0.0) if light_bg else (1.0, 1.0, 1.0)
    for step in range(1, 51):  # mix towards black (or white): the hue stays, the ink gets stronger
        t = step / 50
        mixed = tuple(c * (1 - t) + g * t for c, g in zip(rgb, target))
        if _contrast(mixed, background) >= minimum:
            return mixed
    return target


def make_accessible(fig):
    """Make `fig` readable without colour and with low vision (issue 18); returns `fig`.

    * every text gets at least :data:`MIN_TEXT_CONTRAST` against what is behind it (a coloured label is
      darkened in its own hue);
    * legend entries that only their colour told apart get distinct markers (lines, marker sets) or hatches
      (regions), in the legend and in the plot.
    """
    from matplotlib.collections import PathCollection
    from matplotlib.colors import to_rgba
    from matplotlib.lines import Line2D
    from matplotlib.markers import MarkerStyle
    from matplotlib.patches import Patch
    from matplotlib.text import Text

    for text in fig.findobj(Text):
        if not (text.get_visible() and text.get_text().strip()):
            continue
        colour = (*to_rgba(text.get_color())[:3], text.get_alpha() if text.get_alpha() is not None else 1.0)
        readable = readable_colour(colour, text_background(text))
        if readable is not colour:
            text.set_color(readable)
            text.set_alpha(None)
    legends = [(ax, ax.get_legend()) for ax in fig.axes if ax.get_legend()] + [(None, lg) for lg in fig.legends]
    for ax, legend in legends:
        pairs = [(t.get_text(), h) for t, h in zip(legend.get_texts(), legend.legend_handles) if h is not None]
        axes = [ax] if ax is not None else fig.axes
        used = {legend_signature(h) for _, h in pairs}
        seen = set()
        taken = {sig[2] for sig in used if sig[0] == "line"}
        markers = iter([m for m in LEGEND_MARKERS if m not in taken])
        hatches = iter(LEGEND_HATCHES)
        for label, handle in pairs:
            signature = legend_signature(handle)
            if signature not in seen:
                seen.add(signature)
                continue
            originals = [a for axis in axes for a in list(axis.lines) + list(axis.patches) + list(axis.collections)
                         if a.get_label() == label]
            if isinstance(handle, Line2D):
                marker = next(markers, "o")
                for artist in [handle] + originals:
                    if isinstance(artist, Line2D):
                        n = len(artist.get_xdata())
                        artist.set_marker(marker)
                        artist.set_markersize(max(artist.get_markersize(), 5))
                        # A marker every few points tells a drawn line apart; a series drawn by its markers alone
                        # keeps every one of them (thinning it would drop data).
                        if artist is not handle and n > 12 and not _no(artist.get_linestyle()):
                            artist.set_markevery(max(1, n // 8))
            elif isinstance(handle, Patch):
                hatch = next(hatches, "//")
                for artist in [handle] + originals:
                    if isinstance(artist, Patch):
                        artist.set_hatch(hatch)
            elif isinstance(handle, PathCollection):
                style_ = MarkerStyle(next(markers, "o"))
                path = style_.get_path().transformed(style_.get_transform())
                for artist in [handle] + originals:
                    if isinstance(artist, PathCollection):
                        artist.set_paths([path])
            seen.add(legend_signature(handle))
    return fig


def new_figure(nrows=1, ncols=1, width=FIG_WIDTH, height=None, subplot_kw=None, **gridspec_kw):
    """Create a styled figure with a grid of axes.

    Must be called inside :func:`style` (the rcParams are read at creation).

    Parameters
    ----------
    nrows, ncols : int
        Shape of the grid of axes.
    width : float
        Figure width in inches (default, and at most, :data:`FIG_WIDTH`; a wider request is scaled down to
        it, its height with it).
    height : float, optional
        Figure height in inches; default ``width * ASPECT`` for one row and
        grows by 0.8 of that per extra row.
    subplot_kw : dict, optional
        Passed to :meth:`Figure.subplots` (e.g. ``{"projection": "3d"}`` or
        ``{"aspect": "equal"}``).
    **gridspec_kw
        Passed to the grid spec (e.g. ``width_ratios``).

    Returns
    -------
    fig : matplotlib.figure.Figure
        With an opaque white background and constrained layout.
    axes : matplotlib.axes.Axes or ndarray of Axes
        A single Axes when ``nrows == ncols == 1``, else an array of shape
        (nrows, ncols) squeezed like :func:`matplotlib.pyplot.subplots`.
    """
    if height is None:
        height = width * ASPECT * (1.0 + 0.8 * (nrows - 1))
    if width > FIG_WIDTH:  # never wider than the column: shrink whole, so the text is not shrunk when shown
        height, width = height * FIG_WIDTH / width, FIG_WIDTH
    fig = Figure(figsize=(width, height), dpi=DPI, facecolor="white", edgecolor="white", layout="constrained")
    axes = fig.subplots(nrows, ncols, subplot_kw=subplot_kw, gridspec_kw=gridspec_kw or None, squeeze=True)
    if _OPEN:
        _OPEN[-1].append(fig)
    return fig, axes


def label(ax, xlabel=None, ylabel=None, title=None):
    """Set the axis labels and title of `ax` (units belong in the labels, e.g. ``"u (mm)"``)."""
    if xlabel is not None:
        ax.set_xlabel(xlabel)
    if ylabel is not None:
        ax.set_ylabel(ylabel)
    if title is not None:
        ax.set_title(title)
    return ax


def image_axes(ax, width, height, title=None, xlabel="c (column, px)", ylabel="r (row, px)"):
    """Set `ax` up as a picture in the row-column frame.

    The origin is the top-left corner, c grows to the right and r grows
    downwards, as in an image array; the aspect ratio is 1 pixel : 1 pixel.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    width, height : float
        Image size in pixels (columns, rows).
    """
    ax.set_xlim(0, width)
    ax.set_ylim(height, 0)
    ax.set_aspect("equal")
    label(ax, xlabel, ylabel, title)
    return ax


def png_bytes(fig, dpi=PNG_DPI):
    """Render `fig` to PNG bytes with an opaque white background (at :data:`PNG_DPI`: twice its display width)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, facecolor="white", edgecolor="white", transparent=False)
    return buf.getvalue()


def register_notebook_display():
    """Show :class:`~matplotlib.figure.Figure` objects as PNG in IPython, whatever the backend.

    Does nothing outside IPython. Safe to call more than once.

    Returns
    -------
    bool
        True if a formatter was registered (we are inside IPython).
    """
    try:
        from IPython import get_ipython
    except ImportError:  # IPython is not installed: plain Python, nothing to do
        return False
    shell = get_ipython()
    if shell is None:
        return False
    shell.display_formatter.formatters["image/png"].for_type(Figure, png_display)
    return True


def display_width(fig):
    """The width in CSS pixels at which the book shows `fig`: one figure inch to one CSS inch."""
    return round(fig.get_figwidth() * CSS_PX_PER_INCH)


def png_display(fig):
    """(PNG bytes at :data:`PNG_DPI`, output metadata with the display width): what a notebook shows for `fig`."""
    return png_bytes(fig), {"width": display_width(fig)}


def interactive_iframe(name, title, height=420, prefix="../interactive/", fallback=None):
    """Return an iframe that embeds ``interactive/NAME.html`` (written by ``_scene.export_html``) in a page.

    Parameters
    ----------
    name : str
        The file stem given to :func:`camtheory.figures._scene.export_html`.
    title : str
        Accessible title of the frame (read by screen readers).
    height : int
        Height in CSS pixels.
    prefix : str
        Path from the built page to the interactive folder. Chapters under
        ``book/`` are built to ``_build/html/book/`` and ``html_extra_path``
        copies ``book/_generated/interactive`` to ``_build/html/interactive``,
        hence ``../interactive/``.
    fallback : str, optional
        The ``name`` of the static figure that shows the same scene (its id in the page, e.g.
        ``"fig-image-planes"``). The vtk.js view is turned with the mouse (Tab reaches it, and its focus
        shows, but it has no keyboard commands for turning), so this still picture, with its alt text and
        caption, is the view's text alternative (WCAG 1.1.1, 2.1.1): the iframe names it with
        ``aria-describedby`` and a sentence under the view links to it. The browser check requires it.

    Returns
    -------
    RawHTML
        Displayed as the iframe by IPython.
    """
    from html import escape

    if not name or not all(ch.isalnum() or ch in "-_" for ch in name):
        raise ValueError(f"name must be a non-empty file stem of letters, digits, '-' or '_', got {name!r}")
    if fallback is not None and (not fallback or not all(ch.isalnum() or ch in "-_" for ch in fallback)):
        raise ValueError(f"fallback must be the name of a figure (letters, digits, '-' or '_'), got {fallback!r}")
    described = f' aria-describedby="{escape(fallback)}"' if fallback else ""
    frame = (
        f'<iframe src="{escape(prefix + name)}.html" width="100%" height="{int(height)}" title="{escape(title)}"'
        f'{described} loading="lazy" style="border: 1px solid #ccc; background: white;"></iframe>'
    )
    if fallback:
        frame += (
            '<p class="camtheory-view-fallback">The same scene as a still picture, with a text description: '
            f'<a href="#{escape(fallback)}">the figure above</a>.</p>'
        )
    return RawHTML(frame)


#: Visible glyphs for the buttons of matplotlib's animation player (it draws Font Awesome icons fetched
#: from a CDN, which an offline book cannot load). Each button keeps matplotlib's aria-label and title.
ANIMATION_GLYPHS = {
    # Geometric shapes only: the media symbols of U+23xx are missing from common fonts (DejaVu Sans among
    # them) and showed as empty boxes.
    "fa-minus": "\u2212", "fa-fast-backward": "|\u25c0", "fa-step-backward": "\u25c1|",
    "fa-play fa-flip-horizontal": "\u25c0", "fa-pause": "\u25ae\u25ae", "fa-play": "\u25b6",
    "fa-step-forward": "|\u25b7", "fa-fast-forward": "\u25b6|", "fa-plus": "+",
}


def animation_html(anim, alt, fps=None):
    """Return a matplotlib animation as an offline, accessible HTML player for a book page.

    The rule of the book for motion (WCAG 2.2.2 Pause, Stop, Hide): an animation starts paused, on its first
    frame, and plays once when asked; the reader can pause it and step through it frame by frame with the
    keyboard. :meth:`matplotlib.animation.Animation.to_jshtml` writes such a player (paused until Play is
    pressed, with pause and step buttons); this function also

    * removes the stylesheet it links from a CDN and draws the buttons' icons as text glyphs instead;
    * gives the frames the alternative text `alt` and the frame slider a name.

    The browser check (``scripts/browser_check.py``, check ``motion``) fails a page whose player plays by
    itself, lacks a pause or step control, or has frames without alt text.

    An animation made by :func:`new_animation` has its frames drawn by :func:`render_frames` (blitted when
    it names its changing artists) and put in the same player by :func:`jshtml`; any other goes through
    ``to_jshtml``.

    Parameters
    ----------
    anim : matplotlib.animation.Animation
    alt : str
        What the animation shows, as a sentence (it is the alt text of every frame).
    fps : float, optional
        Passed to ``to_jshtml``.

    Returns
    -------
    RawHTML
    """
    import re
    from html import escape

    if not isinstance(alt, str) or not alt.strip():
        raise ValueError(f"alt must be a non-empty sentence describing the animation, got {alt!r}")
    if hasattr(anim, "n_frames"):  # made by new_animation: frames drawn by render_frames (blitted if it can)
        html = jshtml(render_frames(anim), 1000 / fps if fps else anim._interval)
    else:
        html = anim.to_jshtml(fps=fps, default_mode="once")
    html = re.sub(r'<link rel="stylesheet"\s+href="https?://[^"]*"\s*/?>', "", html)
    for icon, glyph in ANIMATION_GLYPHS.items():
        html = html.replace(f'<i class="fa {icon}"></i>', f'<span aria-hidden="true">{glyph}</span>')
    html = re.sub(r'<img id="(_anim_img\w+)">', lambda m: f'<img id="{m.group(1)}" alt="{escape(alt)}">', html)
    html = html.replace('type="range" class="anim-slider"', 'type="range" class="anim-slider" aria-label="Frame"')
    return RawHTML(html)


class RawHTML:
    """A piece of HTML that IPython displays as is.

    (``IPython.display.HTML`` warns about iframes, and the warning would be
    printed into the book page.)
    """

    def __init__(self, html):
        self.html = str(html)

    def _repr_html_(self):
        return self.html

    def __repr__(self):
        return f"RawHTML({self.html!r})"


#: Environment variable through which a book build names the folder for its interactive views.
#: The book's Sphinx extension (book/_ext/interactive_views.py) sets it to the ``interactive``
#: folder of the book's ``html_extra_path``; the kernels that execute the chapters inherit it.
INTERACTIVE_DIR_ENV = "CAMTHEORY_INTERACTIVE_DIR"


def interactive_dir():
    """The folder that interactive views are written to when no folder is given.

    ``$CAMTHEORY_INTERACTIVE_DIR`` while a book is built (the folder of the
    book being built, whatever checkout or installation camtheory itself
    comes from); otherwise ``interactive`` in the current directory.

    Returns
    -------
    pathlib.Path
    """
    named = os.environ.get(INTERACTIVE_DIR_ENV)
    return Path(named) if named else Path.cwd() / "interactive"


def new_animation(fig, update, n_frames, interval=120, animated=None):
    """A :class:`matplotlib.animation.FuncAnimation` of `fig` over frames ``0 .. n_frames - 1``.

    ``update(k)`` redraws the figure for frame k (it is called once with 0 first, so the figure shows frame 0
    when the player opens). The animation is not played here: a book page turns it into a paused,
    offline player with :func:`animation_html` (every frame is written into the page, so keep the figure
    small: the book's budget is 2 MB a player, for at least 48 frames).

    Parameters
    ----------
    animated : list of matplotlib artists, optional
        Every artist that `update` changes, when the rest of the figure stays as it is: the frames are then
        drawn by blitting (the still part is drawn once, only these artists on each frame), about four
        times faster than drawing every frame whole (:func:`render_frames`).

    Returns
    -------
    matplotlib.animation.FuncAnimation
        With ``n_frames`` frames; ``anim.n_frames`` says how many, ``anim.animated`` the changing artists.
    """
    from matplotlib.animation import FuncAnimation

    n_frames = int(n_frames)
    if n_frames < 2:
        raise ValueError(f"n_frames must be at least 2, got {n_frames!r}")
    update(0)
    # Lay the figure out once, on its first frame, and keep that layout: every frame then has the same
    # geometry (nothing jumps when a title changes length), and a frame is drawn once (constrained layout
    # draws to measure).
    _agg_canvas(fig).draw()
    fig.set_layout_engine("none")
    anim = FuncAnimation(fig, update, frames=n_frames, interval=interval, blit=False, repeat=False,
                         cache_frame_data=False)
    anim.n_frames = n_frames
    anim.animated = list(animated) if animated is not None else None
    return anim


def _agg_canvas(fig):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    return fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)


def render_frames(anim):
    """The frames of an animation made by :func:`new_animation`, as PNG bytes, first to last.

    Each frame is ``update(k)`` drawn with Agg at the figure's dpi. With ``anim.animated`` the still part of
    the figure is drawn once and each frame draws only the changing artists over it (blitting); without,
    each frame is drawn whole. The figure is left on its first frame.

    Returns
    -------
    list of bytes
    """
    import numpy as np
    from PIL import Image

    fig, update = anim._fig, anim._func
    canvas = _agg_canvas(fig)

    def png():
        # A palette of 128 colours, without dithering: a plot has few colours besides the anti-aliased edges,
        # and the frames shrink to about a third, so 48 of them fit the 2 MB budget of a player.
        buf = io.BytesIO()
        rgb = Image.fromarray(np.asarray(canvas.buffer_rgba())[..., :3])
        rgb.quantize(colors=ANIMATION_COLOURS, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE).save(
            buf, format="png", optimize=True)
        return buf.getvalue()

    frames = []
    artists = getattr(anim, "animated", None)
    if artists:
        # Legends lie on top of the data: drawn with the changing artists, in the order of their zorder.
        legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None] + list(fig.legends)
        artists = sorted(list(artists) + legends, key=lambda a: a.get_zorder())
        for artist in artists:
            artist.set_animated(True)
        try:
            update(0)
            canvas.draw()  # everything but the animated artists
            background = canvas.copy_from_bbox(fig.bbox)
            for k in range(anim.n_frames):
                update(k)
                canvas.restore_region(background)
                for artist in artists:
                    fig.draw_artist(artist)
                frames.append(png())
        finally:
            for artist in artists:
                artist.set_animated(False)
    else:
        for k in range(anim.n_frames):
            update(k)
            canvas.draw()
            frames.append(png())
    update(0)
    return frames


#: Colours of an animation frame's palette (:func:`render_frames`).
ANIMATION_COLOURS = 128


def jshtml(frames, interval):
    """matplotlib's HTML animation player (the one of ``Animation.to_jshtml``) around PNG `frames`.

    It opens on the first frame, paused, with "once" as the loop mode; `interval` is ms between frames.
    """
    import base64
    import uuid

    from matplotlib._animation_data import DISPLAY_TEMPLATE, JS_INCLUDE, STYLE_INCLUDE
    from matplotlib.animation import _embedded_frames

    fill = _embedded_frames([base64.encodebytes(f).decode("ascii") for f in frames], "png")
    return JS_INCLUDE + STYLE_INCLUDE + DISPLAY_TEMPLATE.format(
        id=uuid.uuid4().hex, Nframes=len(frames), fill_frames=fill, interval=int(interval),
        once_checked="checked", loop_checked="", reflect_checked="")
