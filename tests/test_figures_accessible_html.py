"""The HTML that camtheory.figures writes into book pages for 3-D views and animations (issue 18)."""

import re

import pytest
from matplotlib.animation import FuncAnimation
from matplotlib.figure import Figure

from camtheory.figures import _style, animation_html, interactive_iframe


def test_a_view_with_a_fallback_names_it():
    html = interactive_iframe("image_planes", "A 3-D view", fallback="fig-image-planes")._repr_html_()
    assert 'aria-describedby="fig-image-planes"' in html and "tabindex" not in html
    assert '<a href="#fig-image-planes">' in html and 'title="A 3-D view"' in html
    plain = interactive_iframe("image_planes", "A 3-D view")._repr_html_()
    assert "aria-describedby" not in plain and "tabindex" not in plain
    for bad in ("", "fig one", 'x" onload="y'):
        with pytest.raises(ValueError, match="fallback"):
            interactive_iframe("image_planes", "A 3-D view", fallback=bad)


def _animation(frames=3):
    fig = Figure(figsize=(1.5, 1.0), dpi=30)
    (line,) = fig.subplots().plot([0, 1], [0, 0])
    return FuncAnimation(fig, lambda i: (line.set_ydata([0, i]), line)[1:], frames=frames, interval=100)


def test_animation_html_is_offline_paused_and_labelled():
    html = animation_html(_animation(), 'A line that tilts "up".').html
    assert not re.search(r"https?://", html)  # no CDN stylesheet
    assert 'class="fa' not in html  # icons drawn as text glyphs
    assert 'alt="A line that tilts &quot;up&quot;."' in html
    assert 'aria-label="Frame"' in html
    for name in ("Pause", "Play", "Previous frame", "Next frame", "First frame", "Last frame"):
        assert f'aria-label="{name}"' in html
    assert re.search(r'value="once"[^>]*\n?\s*checked', html)  # plays once when asked, never loops by itself
    assert "play_animation()" not in html.split("new Animation(")[1].split("</script>")[0]  # not started
    assert set(_style.ANIMATION_GLYPHS) and all(glyph for glyph in _style.ANIMATION_GLYPHS.values())


def test_animation_html_wants_alt_text():
    anim = _animation()
    with pytest.raises(ValueError, match="alt"):
        animation_html(anim, "  ")
    animation_html(anim, "A line that tilts up.")  # rendered once, so matplotlib does not warn


def test_animation_button_glyphs_exist_in_the_fallback_font():
    # The player's buttons show text glyphs. Characters of the Miscellaneous Technical block (the media
    # symbols U+23EE, U+23F8, U+23ED) are missing from DejaVu Sans, the font Chromium falls back to on the
    # book's Debian build machine: they showed as empty boxes. Every glyph must be in DejaVu Sans.
    from matplotlib import font_manager
    from matplotlib.ft2font import FT2Font

    font = FT2Font(font_manager.findfont("DejaVu Sans", fallback_to_default=False))
    missing = {icon: ch for icon, glyph in _style.ANIMATION_GLYPHS.items() for ch in glyph
               if not font.get_char_index(ord(ch))}
    assert missing == {}
    assert FT2Font(font_manager.findfont("DejaVu Sans")).get_char_index(0x23F8) == 0  # the check can fail
