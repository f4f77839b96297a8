"""The book's animations (issue 14, item 5): every public ``*_animation`` function of camtheory.figures.

Each becomes a player with ``camtheory.figures.animation_html`` (paused on its first frame, pause and step
buttons, offline glyphs, alt text on its frames: WCAG 2.2.2). Checked here, for every animation:

* it is a matplotlib animation with the frames it says (``anim.n_frames``), at least 48 of them (smooth motion), and they
  differ (something moves); the player holds exactly those frames;
* the player is under the book's budget of 2 MB a player, and requests nothing (no URL in it);
* it opens paused on the first frame: the script only builds the player (nothing calls play), the first
  frame written is the figure as ``update(0)`` draws it, and the first and last frames differ;
* its frames carry the alt text, the slider has a name, the buttons a title;
* the figure is legible at the column width (test_figures_legibility's rule) and has at most four panels.

The frames are what a reader sees, so colours and legends are also checked by test_figures_colour_vision,
which draws every animation's figure.
"""

import base64
import importlib
import inspect
import io
import re
from html import escape

import numpy as np
import pytest
from matplotlib.animation import Animation

from camtheory.figures import _style, animation_html

from test_figures_legibility import CHAPTERS, MAX_PANELS, MIN_EFFECTIVE_PT, panels, small_texts

#: The book's budget for one animation player (its frames are inlined into the page).
MAX_PLAYER_BYTES = 2 * 2**20
MIN_FRAMES = 48
ALT = "A test animation's alternative text, a sentence about what moves."


def _animation_functions():
    for chapter in CHAPTERS:
        module = importlib.import_module(f"camtheory.figures.{chapter}")
        for name, fn in inspect.getmembers(module, inspect.isfunction):
            if name.endswith("_animation") and fn.__module__ == module.__name__ and not name.startswith("_"):
                yield pytest.param(fn, id=f"{chapter}.{name}")


ANIMATIONS = list(_animation_functions())


@pytest.fixture(scope="module")
def players():
    cache = {}

    def get(fn):
        if fn not in cache:
            anim = fn()
            cache[fn] = (anim, animation_html(anim, ALT).html)
        return cache[fn]

    return get


def _frames(html):
    """The frames of a player, decoded to RGB(A) arrays, in order."""
    import matplotlib.image as mpimg

    found = re.findall(r'frames\[(\d+)\] = "data:image/png;base64,([^"]+)"', html.replace("\\\n", ""))
    return [mpimg.imread(io.BytesIO(base64.b64decode(data))) for _, data in sorted(found, key=lambda f: int(f[0]))]


def test_the_book_has_at_least_five_animations():
    assert len(ANIMATIONS) >= 5


@pytest.mark.parametrize("fn", ANIMATIONS)
def test_animation_has_its_frames_and_they_move(fn, players):
    anim, html = players(fn)
    assert isinstance(anim, Animation)
    assert anim.n_frames >= MIN_FRAMES
    frames = _frames(html)
    assert len(frames) == anim.n_frames
    assert frames[0].shape == frames[-1].shape
    assert np.abs(frames[0] - frames[-1]).max() > 0.2  # the last frame is not the first


@pytest.mark.parametrize("fn", ANIMATIONS)
def test_player_is_under_two_megabytes_and_offline(fn, players):
    _, html = players(fn)
    assert len(html.encode("utf-8")) < MAX_PLAYER_BYTES
    assert re.findall(r"https?://", html) == []


@pytest.mark.parametrize("fn", ANIMATIONS)
def test_player_opens_paused_on_the_first_frame(fn, players):
    import matplotlib.image as mpimg

    anim, html = players(fn)
    script = re.sub(r'frames\[\d+\] = "data:[^"]*";', "", html.replace("\\\n", ""))
    # The constructor shows frame 0 and starts no timer; the set-up code only builds the player; play runs
    # from its buttons alone; "once" (no loop) is the mode ticked.
    constructor = re.search(r"function Animation\(frames.*?\n  }\n", script, re.DOTALL).group(0)
    assert "this.current_frame = 0;" in constructor and "this.set_frame(this.current_frame);" in constructor
    assert not re.search(r"play_animation|reverse_animation|setInterval|setTimeout", constructor)
    setup = re.search(r"setTimeout\(function\(\) \{(.*?)\}, 0\);", script, re.DOTALL).group(1)
    assert re.fullmatch(r"\s*anim\w+ = new Animation\(frames, img_id, slider_id, [\d.]+,\s*loop_select_id\);\s*",
                        setup)
    assert "autoplay" not in script
    assert re.search(r'value="once"[^>]*\s+checked>', script)
    assert not re.search(r'value="(loop|reflect)"[^>]*\s+checked>', script)
    # The first frame of the player is the figure as update(0) leaves it.
    anim._func(0)
    first = mpimg.imread(io.BytesIO(_style.png_bytes(anim._fig, dpi=anim._fig.dpi)))  # frames: one pixel a CSS pixel
    frame0 = _frames(html)[0]
    assert frame0.shape[:2] == first.shape[:2]
    assert np.abs(frame0[..., :3] - first[..., :3]).mean() < 0.01


@pytest.mark.parametrize("fn", ANIMATIONS)
def test_player_has_alt_text_and_named_controls(fn, players):
    _, html = players(fn)
    assert re.search(r'<img id="_anim_img\w+" alt="' + re.escape(escape(ALT)) + '">', html)
    assert 'aria-label="Frame"' in html
    for title in ("Play", "Pause", "Previous frame", "Next frame"):
        assert f'title="{title}"' in html


@pytest.mark.parametrize("fn", ANIMATIONS)
def test_animation_reads_at_the_column_width(fn, players):
    anim, _ = players(fn)
    fig = anim._fig
    for k in (0, anim.n_frames - 1):  # texts change from frame to frame: the first and the last
        anim._func(k)
        assert small_texts(fig) == [], f"texts under {MIN_EFFECTIVE_PT} pt at the column width (frame {k})"
    assert len(panels(fig)) <= MAX_PANELS


def test_new_animation_rejects_a_single_frame():
    from matplotlib.figure import Figure

    with pytest.raises(ValueError, match="n_frames"):
        _style.new_animation(Figure(), lambda k: None, 1)


@pytest.mark.parametrize("fn", ANIMATIONS)
def test_blitted_frames_are_the_frames_drawn_whole(fn):
    # An animation that names its changing artists is drawn by blitting: the still part once, the artists
    # on each frame. Every frame must be what drawing it whole gives (no artist left out of the list).
    import matplotlib.image as mpimg

    anim = fn()
    if not anim.animated:
        pytest.skip("drawn whole on every frame (3-D axes are redrawn each frame)")
    blitted = _style.render_frames(anim)
    artists, anim.animated = anim.animated, None
    whole = _style.render_frames(anim)
    anim.animated = artists
    assert len(blitted) == len(whole) == anim.n_frames
    for k in (0, anim.n_frames // 2, anim.n_frames - 1):
        a, b = (mpimg.imread(io.BytesIO(f[k])) for f in (blitted, whole))
        # Equal up to a few pixels where a changing line crosses a spine (drawn under it when drawn whole):
        # an artist left out of the list would change hundreds of pixels (a title, a marker, a line).
        changed = (np.abs(a - b).max(axis=-1) > 0.05).mean()
        assert a.shape == b.shape and changed < 5e-4, f"frame {k}: {changed:.2%} of the pixels differ"


def test_jshtml_is_the_player_of_to_jshtml():
    # The player built around our frames is matplotlib's own: same script and controls as to_jshtml writes.
    from matplotlib.animation import FuncAnimation
    from matplotlib.figure import Figure

    fig = Figure(figsize=(1.6, 1.2), dpi=40)
    ax = fig.subplots()
    (line,) = ax.plot([0, 1], [0, 0])
    theirs = FuncAnimation(fig, lambda i: (line.set_ydata([0, i / 3]), line)[1:], frames=4,
                           interval=150).to_jshtml(default_mode="once")
    ours = _style.jshtml([b"\x89PNG a", b"\x89PNG b"], 150)
    volatile = r'[0-9a-f]{32}|\s*frames\[\d+\] = "data:[^"]*"|new Array\(\d+\)|slider_id, [\d.]+,'
    strip = lambda h: re.sub(volatile, "", h)  # noqa: E731 (ids, frames and the interval differ)
    assert strip(ours) == strip(theirs)
