"""Tests of scripts/browser_check.py, the browser test of the built book.

The first part tests the checker's pure logic and needs neither the built book nor Chromium. The second part
runs the checker in headless Chromium on a small synthetic site written to a temporary folder, with one good
page and one page per kind of defect, to show that every check can fail and that a good page passes. It is
skipped where /usr/bin/chromium is missing (CI installs Chromium only after the unit tests have run).
"""

import argparse
import importlib.util
import json
import re
import struct
import sysconfig
import urllib.request
import zlib
from pathlib import Path

import numpy as np
import pytest

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "browser_check.py"
_spec = importlib.util.spec_from_file_location("browser_check", SCRIPT)
bc = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(bc)

ORIGIN = "http://127.0.0.1:8000"


def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


def png_bytes(rgba):
    """Encode an (H, W, 4) uint8 array as a PNG (filter type 0 on every row)."""
    rgba = np.ascontiguousarray(rgba, dtype=np.uint8)
    h, w, _ = rgba.shape
    raw = b"".join(b"\x00" + rgba[row].tobytes() for row in range(h))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def ink_image(opaque, h=60, w=80):
    """Black bars (a fifth of the pixels) on white (opaque) or on nothing (transparent)."""
    img = np.zeros((h, w, 4), dtype=np.uint8)
    if opaque:
        img[...] = 255
    img[::5, :, :3] = 0
    img[::5, :, 3] = 255
    return img


# ----------------------------------------------------------------------------------------------------------
# Pure logic
# ----------------------------------------------------------------------------------------------------------

def test_discover_pages_skips_assets_helpers_views_and_redirect_stubs(tmp_path):
    write(tmp_path / "index.html", '<meta http-equiv="Refresh" content="0; url=book/intro.html" />')
    write(tmp_path / "book" / "intro.html", "<html><body><p>Intro</p></body></html>")
    write(tmp_path / "book" / "deep" / "two.html", "<p>two</p>")
    # A meta refresh on a page that also has content is a page, not a stub.
    write(tmp_path / "moved.html", '<meta http-equiv="refresh" content="5; url=book/intro.html"><p>Moved</p>')
    for helper in ("genindex.html", "search.html", "py-modindex.html", "_static/x.html", "_sources/a.html",
                   "book/_images/y.html", "interactive/view.html"):
        write(tmp_path / helper, "<p>helper</p>")
    # viewcode's highlighted sources are pages a reader opens from the API reference: walked.
    write(tmp_path / "_modules" / "camtheory" / "camera.html", "<p>source</p>")
    write(tmp_path / "_modules" / "index.html", "<ul><li>camtheory</li></ul>")  # viewcode's generated list
    pages, redirects = bc.discover_pages(tmp_path)
    assert pages == ["_modules/camtheory/camera.html", "book/deep/two.html", "book/intro.html", "moved.html"]
    assert redirects == {"index.html": "book/intro.html"}
    # The views are walked too, each on its own, after the pages.
    assert bc.discover_views(tmp_path) == ["interactive/view.html"]
    assert bc.discover_views(tmp_path / "book") == []


def test_parse_static_collects_ids_and_named_anchors(tmp_path):
    path = write(tmp_path / "p.html", '<h1 id="top-title">T</h1><a name="old-style">x</a><div id="eq-1"></div>')
    ids, refresh = bc.parse_static(path)
    assert ids == {"top-title", "old-style", "eq-1"}
    assert refresh is None


def test_screenshot_name_flattens_the_page_path():
    assert bc.screenshot_name("book/01_pinhole.html") == "book-01_pinhole"
    assert bc.screenshot_name("intro.html") == "intro"


def test_local_target_maps_urls_on_the_server_to_files(tmp_path):
    (tmp_path / "book").mkdir()
    assert bc.local_target("https://example.org/a.html", ORIGIN, tmp_path) is None
    assert bc.local_target("http://127.0.0.1:9999/a.html", ORIGIN, tmp_path) is None
    assert bc.local_target("mailto:someone@example.org", ORIGIN, tmp_path) is None
    assert bc.local_target(f"{ORIGIN}/book/a%20b.html#eq%2D1", ORIGIN, tmp_path) == ("book/a b.html", "eq-1")
    assert bc.local_target(f"{ORIGIN}/book/", ORIGIN, tmp_path) == ("book/index.html", "")
    assert bc.local_target(f"{ORIGIN}/book", ORIGIN, tmp_path) == ("book/index.html", "")
    assert bc.local_target(f"{ORIGIN}/", ORIGIN, tmp_path) == ("index.html", "")


def test_check_links_reports_dead_files_and_missing_anchors(tmp_path):
    write(tmp_path / "a.html", "<p id='here'>a</p>")
    write(tmp_path / "_sources" / "a.md", "# a")
    anchors = {"a.html": {"here"}}
    links = [
        f"{ORIGIN}/a.html#here",  # fine
        f"{ORIGIN}/a.html#top",  # fine: #top always scrolls to the top
        f"{ORIGIN}/a.html",  # fine
        f"{ORIGIN}/a.html",  # a duplicate is checked once
        f"{ORIGIN}/_sources/a.md#anything",  # fine: no anchors in a non-HTML file
        f"{ORIGIN}/a.html#gone",  # missing anchor
        f"{ORIGIN}/missing.html",  # dead file
        "https://example.org/elsewhere.html",  # not followed
    ]
    checked, problems = bc.check_links(links, ORIGIN, tmp_path, lambda rel: anchors.get(rel, set()))
    assert checked == 6
    assert len(problems) == 2
    assert any("'gone'" in p and "a.html" in p for p in problems)
    assert any("missing.html" in p for p in problems)


def test_links_to_downloads_must_give_a_notebook_or_a_release(tmp_path):
    import zipfile

    good = write(tmp_path / "_downloads" / "a" / "ch1.ipynb",
                 json.dumps({"nbformat": 4, "nbformat_minor": 5, "cells": [{"cell_type": "code"}],
                             "metadata": {"camtheory": {"exercise": "ch1"}}}))
    bad_json = write(tmp_path / "_downloads" / "b" / "ch2.ipynb", "<html>404</html>")
    no_meta = write(tmp_path / "_downloads" / "c" / "ch3.ipynb", json.dumps({"nbformat": 4, "cells": [{}]}))
    with zipfile.ZipFile(tmp_path / "release.zip", "w") as zf:
        zf.writestr("release/README.md", "x")
        zf.writestr("release/ch1.ipynb", "{}")
    with zipfile.ZipFile(tmp_path / "empty.zip", "w") as zf:
        zf.writestr("x.txt", "x")
    write(tmp_path / "broken.zip", "not a zip")
    assert bc.download_problem(good) is None and bc.download_problem(tmp_path / "release.zip") is None
    assert "not a notebook" in bc.download_problem(bad_json)
    assert "exercise" in bc.download_problem(no_meta)
    assert "README.md" in bc.download_problem(tmp_path / "empty.zip")
    assert "not a zip" in bc.download_problem(tmp_path / "broken.zip")
    links = [f"{ORIGIN}/_downloads/a/ch1.ipynb", f"{ORIGIN}/_downloads/b/ch2.ipynb", f"{ORIGIN}/broken.zip"]
    checked, problems = bc.check_links(links, ORIGIN, tmp_path, lambda rel: set())
    assert checked == 3 and len(problems) == 2 and all(p.startswith("bad download") for p in problems)


@pytest.mark.parametrize(("alt", "src", "missing"), [
    (None, "../_images/a.png", True),
    ("", "../_images/a.png", True),
    ("   ", "../_images/a.png", True),
    ("../_images/a.png", "../_images/a.png", True),  # what docutils writes when no alt is given
    ("a.png", "../_images/a.png", True),
    ("0f3c9a.svg", "../_images/0f3c9a.svg", True),
    ("Rays through the pinhole meet the image plane.", "../_images/a.png", False),
    ("Logo", "logo.png", False),
])
def test_is_missing_alt(alt, src, missing):
    assert bc.is_missing_alt(alt, src) is missing


def test_canvas_drawn_needs_more_than_one_colour_over_a_visible_area():
    assert not bc.canvas_drawn(0, 0)
    assert not bc.canvas_drawn(600 * 400, 600 * 400)  # all one colour
    assert not bc.canvas_drawn(600 * 400, 600 * 400 - 3)  # three stray pixels
    assert bc.canvas_drawn(600 * 400, int(0.99 * 600 * 400))  # a drawing covering 1 %
    assert bc.canvas_drawn(100, 99)  # small canvas: one pixel is a tenth of a percent or more


def test_contrast_ratio_matches_wcag_reference_values():
    assert bc.contrast_ratio([0, 0, 0], [255, 255, 255]) == pytest.approx(21.0)
    assert bc.contrast_ratio([120, 30, 200], [120, 30, 200]) == pytest.approx(1.0)
    # WCAG's classic example: #767676 on white is 4.54:1, the lightest grey passing AA for text.
    assert bc.contrast_ratio([0x76] * 3, [255] * 3) == pytest.approx(4.54, abs=0.01)
    # Symmetric, and broadcasts over pixels.
    ratios = bc.contrast_ratio([[0, 0, 0], [255, 255, 255]], [18, 18, 18])
    assert ratios.shape == (2,)
    assert ratios[1] == pytest.approx(bc.contrast_ratio([18, 18, 18], [255, 255, 255]))


def test_ink_legibility_of_opaque_and_transparent_images():
    opaque = ink_image(opaque=True).reshape(-1, 4)
    transparent = ink_image(opaque=False).reshape(-1, 4)
    dark, light = [18, 18, 18], [255, 255, 255]
    assert bc.ink_legibility(opaque, dark)["legible"]  # carries its own white background
    verdict = bc.ink_legibility(transparent, dark)
    assert not verdict["legible"]
    assert verdict["transparent"] == pytest.approx(0.8)
    assert verdict["invisible"] == pytest.approx(1.0)
    assert bc.ink_legibility(transparent, light)["legible"]
    yellow = transparent.copy()
    yellow[yellow[:, 3] == 255, :3] = [255, 220, 0]
    assert bc.ink_legibility(yellow, dark)["legible"]
    assert not bc.ink_legibility(yellow, light)["legible"]  # yellow on white is too faint
    assert bc.ink_legibility(np.zeros((0, 4)), dark)["legible"]


def test_format_bytes():
    assert bc.format_bytes(0) == "0 B"
    assert bc.format_bytes(1023) == "1023 B"
    assert bc.format_bytes(1536) == "1.5 KB"
    assert bc.format_bytes(3 * 2**20) == "3.0 MB"
    assert bc.format_bytes(5 * 2**30) == "5120.0 MB"


def _page(name, problems=(), warnings=(), size=1000):
    return {"page": name, "transfer_bytes": size, "requests": 3, "images": 1, "math": 2, "interactive_views": 0,
            "links_checked": 4, "problems": [{"check": c, "message": m} for c, m in problems],
            "warnings": [{"check": c, "message": m} for c, m in warnings]}


def test_format_summary_lists_sizes_problems_and_a_closing_tally():
    report = {"html_dir": "_build/html", "chromium": "Chromium 1", "seconds": 2.0, "screenshots_dir": "s",
              "report": "r.json", "warnings": [{"check": "navigation", "message": "orphan.html is lonely"}],
              "problems_outside_pages": [],
              "pages": [_page("a.html", size=2048), _page("b.html", problems=[("math", "bad TeX")])]}
    text = bc.format_summary(report)
    lines = text.splitlines()
    assert any(line.startswith("a.html") and "2.0 KB" in line for line in lines)
    assert "PROBLEM b.html [math] bad TeX" in lines
    assert "WARNING [navigation] orphan.html is lonely" in lines
    assert lines[-1] == "browser: 1 passed, 1 failed"
    report["problems_outside_pages"] = [{"check": "link", "message": "redirect index.html: dead"}]
    assert bc.format_summary(report).splitlines()[-1] == "browser: 1 passed, 2 failed"


def test_serve_answers_on_loopback_only(tmp_path):
    write(tmp_path / "hello.html", "<p>hello</p>")
    with bc.serve(tmp_path) as origin:
        assert origin.startswith("http://127.0.0.1:")
        with urllib.request.urlopen(f"{origin}/hello.html", timeout=5) as response:
            assert response.status == 200
            assert response.read() == b"<p>hello</p>"
        with pytest.raises(urllib.error.HTTPError) as missing:
            urllib.request.urlopen(f"{origin}/nope.html", timeout=5)
        assert missing.value.code == 404


def test_main_refuses_a_missing_book_or_browser(tmp_path, capsys):
    assert bc.main([str(tmp_path / "nothing")]) == 2
    assert "no built book" in capsys.readouterr().err
    write(tmp_path / "index.html", "<p>x</p>")
    assert bc.main([str(tmp_path), "--chromium", str(tmp_path / "no-chromium")]) == 2
    assert "no Chromium" in capsys.readouterr().err


def test_parse_args_defaults():
    args = bc.parse_args([])
    assert args.html_dir == "_build/html"
    assert args.chromium == "/usr/bin/chromium"
    assert args.max_page_mb > 0 and args.timeout > 0 and args.view_timeout > 0


# ----------------------------------------------------------------------------------------------------------
# The checker in Chromium, on a synthetic site
# ----------------------------------------------------------------------------------------------------------

MATHJAX = Path(sysconfig.get_paths()["purelib"]) / "sphinx-mathjax-offline" / "static" / "mathjax"
needs_chromium = pytest.mark.skipif(not Path(bc.CHROMIUM).is_file(), reason="needs /usr/bin/chromium")

PAGES = ["good.html", "bad_math.html", "bad_image.html", "bad_link.html", "bad_console.html",
         "bad_offline.html", "bad_view.html", "bad_dark.html", "bad_size.html", "orphan.html",
         "bad_axe.html", "bad_keyboard.html", "bad_motion.html", "bad_speech.html", "bad_alt.html", "bad_mml.html",
         "bad_wide.html", "bad_favicon.html"]
#: The interactive views of the synthetic book, each also opened on its own after the pages.
VIEWS = ["interactive/blank.html", "interactive/drawn.html", "interactive/phones_home.html",
         "interactive/unused.html"]

_HEAD = """<!doctype html><html lang="en" data-theme="light"><head><meta charset="utf-8"><title>{title}</title>
{icon}<style>
  html[data-theme="dark"] body {{ background: #121212; color: #eee; }}
  html[data-theme="dark"] a {{ color: #8ab4f8; }}
  html[data-theme="dark"] .backdrop img {{ background: #fff; }}
</style>
{mathjax}</head><body>
<nav>{nav}</nav><main>
"""

_MATHJAX = """<script>window.MathJax = {{loader: {{load: ["a11y/assistive-mml"]}},
  options: {{processHtmlClass: "math", enableAssistiveMml: {speech}, menuOptions: {{settings: {{assistiveMml: {speech}}}}}}}}};</script>
<script defer src="_static/mathjax/tex-chtml.js"></script>
"""

_WEBGL = """<!doctype html><html><body style="margin:0"><canvas id="c" width="200" height="150"></canvas><script>
const gl = document.getElementById('c').getContext('webgl');
gl.clearColor(1, 1, 1, 1); gl.clear(gl.COLOR_BUFFER_BIT);
{draw}
</script></body></html>"""
_DRAW = """gl.enable(gl.SCISSOR_TEST); gl.scissor(20, 20, 80, 60);
gl.clearColor(0.2, 0.4, 0.8, 1); gl.clear(gl.COLOR_BUFFER_BIT);"""


def animation(autoplay, steps=True):
    """A matplotlib animation player as camtheory.figures.animation_html writes it (four frames, paused);
    `autoplay` starts it on load, `steps=False` removes its pause and step buttons."""
    from matplotlib.animation import FuncAnimation
    from matplotlib.figure import Figure

    from camtheory.figures import _style

    fig = Figure(figsize=(1.6, 1.2), dpi=40)
    ax = fig.subplots()
    (line,) = ax.plot([0, 1], [0, 0])
    anim = FuncAnimation(fig, lambda i: (line.set_ydata([0, i / 3]), line)[1:], frames=4, interval=150)
    html = _style.animation_html(anim, "A line rising from flat to steep in four frames.").html
    if not steps:
        html = re.sub(r'<button title="(Pause|Previous frame|Next frame)"[^>]*>.*?</button>', "", html, flags=re.DOTALL)
    if autoplay:
        html = html.replace("loop_select_id);", "loop_select_id); setTimeout(() => { "
                            "document.querySelector('.anim-state input[value=loop]').click(); "
                            "document.querySelector('.anim-buttons button[title=Play]').click(); }, 50);", 1)
    return html


def make_site(root):
    """Write the synthetic book: one good page, one page per defect, an orphan, a redirect stub."""
    (root / "_static").mkdir(parents=True)
    (root / "_static" / "mathjax").symlink_to(MATHJAX, target_is_directory=True)
    write(root / "_static" / "notes.txt", "plain file")
    write(root / "_static" / "favicon.svg", '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 2 2">'
                                            '<rect width="2" height="2"/></svg>')
    (root / "_images").mkdir()
    (root / "_images" / "opaque.png").write_bytes(png_bytes(ink_image(opaque=True)))
    (root / "_images" / "transparent.png").write_bytes(png_bytes(ink_image(opaque=False)))
    write(root / "interactive" / "drawn.html", _WEBGL.format(draw=_DRAW))
    write(root / "interactive" / "blank.html", _WEBGL.format(draw=""))
    write(root / "interactive" / "unused.html", _WEBGL.format(draw=_DRAW))
    # A view that draws but, like vtk.js's viewer, links its icons from another host: harmless inside a
    # frame, fetched when a reader opens the view in a tab of its own.
    write(root / "interactive" / "phones_home.html", _WEBGL.format(draw=_DRAW + """
const icon = document.createElement('link'); icon.rel = 'icon';
icon.href = 'https://example.invalid/favicon-16x16.png'; document.head.appendChild(icon);"""))
    nav = " ".join(f'<a href="{p}">{p}</a>' for p in PAGES if p != "orphan.html")
    write(root / "index.html", '<meta http-equiv="refresh" content="0; url=good.html">')

    def page(name, body):
        # MathJax only where there is math, as Sphinx does: it is the heaviest file of a page.
        speech = "false" if name == "bad_speech.html" else "true"
        mathjax = _MATHJAX.format(speech=speech) if 'class="math' in body else ""
        icon = "" if name == "bad_favicon.html" else '<link rel="icon" href="_static/favicon.svg">\n'
        write(root / name, _HEAD.format(title=name, nav=nav, mathjax=mathjax, icon=icon) + body
              + "\n</main></body></html>")

    figure = ('<figure class="backdrop" id="fig-{id}"><img src="_images/{src}" alt="{alt}">'
              '<figcaption><p><span class="caption-number">Fig. 1 </span><span class="caption-text">{cap}'
              '</span></p></figcaption></figure>')
    alt = "Twelve black bars, evenly spaced, across a white field."
    page("good.html", f"""
<h1 id="title">Good</h1>
<p>Inline <span class="math notranslate nohighlight">\\(u = f x_c / z_c\\)</span> and display:</p>
<div class="math notranslate nohighlight" id="equation-col"><span class="eqno">(1)<a class="headerlink"
  href="#equation-col">#</a></span>\\[c = s_x u + c_0\\]</div>
{figure.format(id="opaque", src="opaque.png", alt=alt, cap="Opaque bars.")}
{figure.format(id="transparent", src="transparent.png", alt=alt, cap="Transparent bars on a light backdrop.")}
<iframe src="interactive/drawn.html" width="220" height="170" title="A blue rectangle" loading="lazy"
  aria-describedby="fig-opaque" tabindex="-1"></iframe>
<iframe src="interactive/phones_home.html" width="220" height="170" title="Another blue rectangle"
  loading="lazy" aria-describedby="fig-opaque" tabindex="-1"></iframe>
{animation(autoplay=False)}
<div style="overflow-x: auto" tabindex="0" role="region" aria-label="A wide row"><div style="width: 1400px">A row
  wider than any window, scrolled inside its box.</div></div>
<p><a href="#equation-col">eq. 1</a>, <a href="bad_link.html#kept">kept</a>, <a href="good.html#top">top</a>,
<a href="_static/notes.txt">notes</a>, <a href="./">home</a>, <a href="https://example.org/">outside</a>.</p>""")
    page("bad_math.html", '<p id="p1">Undefined <span class="math notranslate nohighlight">'
                          '\\(\\frac{1}{\\nosuchmacro}\\)</span>, unbalanced '
                          '<span class="math notranslate nohighlight">\\(x^{2\\)</span>.</p>')
    page("bad_image.html", """
<figure><img src="_images/missing.png" alt="A picture that is not there."><figcaption>Gone.</figcaption></figure>
<figure><img src="_images/opaque.png" alt="../_images/opaque.png"><figcaption>No alt.</figcaption></figure>
<img src="_images/opaque.png" alt="Black bars on white, shown without any caption.">""")
    page("bad_link.html", '<p id="kept"><a href="nowhere.html">dead</a> and <a href="good.html#no-such-id">'
                          'missing anchor</a>.</p>')
    page("bad_console.html", "<script>console.error('something broke');</script>"
                             "<script>throw new Error('uncaught here');</script><p>console</p>")
    page("bad_offline.html", '<figure><img src="https://example.invalid/remote.png" alt="A remote picture that an offline book must not load.">'
                             '<figcaption>Remote.</figcaption></figure>'
                             '<script>new WebSocket("wss://example.invalid/socket");</script>')
    page("bad_view.html", '<iframe src="interactive/blank.html" width="220" height="170" tabindex="-1"></iframe>')
    page("bad_dark.html", f'<figure><img src="_images/transparent.png" alt="{alt}">'
                          '<figcaption>Dark ink, no backdrop.</figcaption></figure>')
    page("bad_axe.html", '<p style="color: #bbb">Faint grey text on white.</p><button></button>')
    page("bad_keyboard.html", '<style>a.plain:focus { outline: none; }</style>'
                              '<p><a class="plain" href="good.html">no ring</a> and '
                              '<a href="good.html#title" tabindex="3">jumps the queue</a>.</p>')
    page("bad_motion.html", animation(autoplay=True, steps=False) +
         '<style>@keyframes turn { to { transform: rotate(1turn); } }</style>'
         '<p style="animation: turn 2s linear infinite">Spinning for ever.</p>')
    page("bad_speech.html", '<p>Silent <span class="math notranslate nohighlight">\\(u = f x_c / z_c\\)</span>.</p>')
    # The assistive MathML loses its identifiers after typesetting: what a screen reader says is not the TeX.
    page("bad_mml.html", '<p>Garbled <span class="math notranslate nohighlight">\\(c = s_x u + c_0\\)</span>.</p>'
                         '<script>window.addEventListener("load", () => MathJax.startup.promise.then(() => '
                         'document.querySelectorAll("mjx-assistive-mml mi").forEach(n => { n.textContent = "?"; '
                         '})));</script>')
    page("bad_alt.html", f'<figure><img src="_images/opaque.png" alt="Opaque bars.">'
                         '<figcaption>Opaque bars on white, twelve of them, evenly spaced.</figcaption></figure>'
                         f'<figure><img src="_images/opaque.png" alt="Opaque bars on white, twelve of them">'
                         '<figcaption>Opaque bars on white, twelve of them, evenly spaced.</figcaption></figure>')
    (root / "_static" / "big.bin").write_bytes(b"\0" * (2 * 2**20))
    page("bad_size.html", "<p>Heavy.</p><script>fetch('_static/big.bin').then(r => r.arrayBuffer());</script>")
    page("orphan.html", "<p>Nobody links here.</p>")
    page("bad_favicon.html", "<p>No icon of its own.</p>")
    page("bad_wide.html", '<p>Fits.</p><div style="width: 560px">A block 560 px wide: it fits a 688 px window and '
                          'sticks out of a 390 px one, with no box that scrolls it.</div>')


@pytest.fixture(scope="module")
def site_report(tmp_path_factory):
    if not Path(bc.CHROMIUM).is_file():
        pytest.skip("needs /usr/bin/chromium")
    if not (MATHJAX / "tex-chtml.js").is_file():
        pytest.skip("needs the MathJax copy of sphinx-mathjax-offline")
    if not bc.AXE_SCRIPT.is_file():
        pytest.skip(f"needs axe-core ({bc.AXE_INSTALL_HINT})")
    root = tmp_path_factory.mktemp("site")
    html = root / "html"
    make_site(html)
    options = argparse.Namespace(chromium=bc.CHROMIUM, timeout=15.0, view_timeout=1.5, max_page_mb=1.6)
    report = bc.run(html, root / "screenshots", root / "report.json", options, log=lambda line: None)
    return html, root, report


def _page_of(report, name):
    return next(p for p in report["pages"] if p["page"] == name)


def _checks(report, name):
    return {item["check"] for item in _page_of(report, name)["problems"]}


@needs_chromium
def test_every_page_is_walked_and_the_report_is_written(site_report):
    html, root, report = site_report
    # The pages, then each interactive view opened on its own.
    assert [p["page"] for p in report["pages"]] == sorted(PAGES) + VIEWS
    assert report["redirects"] == {"index.html": "good.html"}
    assert report["problems_outside_pages"] == []
    assert not report["ok"]
    assert json.loads((root / "report.json").read_text()) == report


@needs_chromium
def test_a_good_page_passes_every_check(site_report):
    _, _, report = site_report
    good = _page_of(report, "good.html")
    assert good["problems"] == []
    assert good["warnings"] == []
    assert good["status"] == 200
    assert (good["math"], good["images"], good["interactive_views"]) == (2, 3, 2)  # 1 image: the animation
    assert good["math_typeset"] >= 2
    assert good["math_spoken"] == good["math_typeset"] and good["math_compared"] == 2
    assert good["axe"] == {"light": {}, "dark": {}}
    assert good["focusable"] >= len(PAGES) + 5 and good["tab_stops"] == good["focusable"]
    assert good["animations"] == 1
    assert good["links_checked"] == len(PAGES) - 1 + 5  # the nav, five in the text; none outside


@needs_chromium
def test_transfer_size_counts_every_response_body(site_report):
    html, _, report = site_report
    good = _page_of(report, "good.html")
    own = sum((html / rel).stat().st_size for rel in
              ("good.html", "_images/opaque.png", "_images/transparent.png", "interactive/drawn.html",
               "interactive/phones_home.html"))
    mathjax = (MATHJAX / "tex-chtml.js").stat().st_size
    assert good["transfer_bytes"] >= own + mathjax
    assert good["interactive_bytes"] == sum((html / f"interactive/{n}.html").stat().st_size
                                            for n in ("drawn", "phones_home"))
    assert good["largest"][0]["path"] == "/_static/mathjax/tex-chtml.js"


@needs_chromium
@pytest.mark.parametrize(("page", "expected"), [
    ("bad_math.html", {"math"}),
    ("bad_image.html", {"request", "image", "alt", "caption"}),
    ("bad_link.html", {"link"}),
    ("bad_console.html", {"console"}),
    ("bad_offline.html", {"offline", "image"}),
    ("bad_view.html", {"view"}),
    ("bad_dark.html", {"dark-mode"}),
    ("bad_size.html", {"size"}),
    ("bad_axe.html", {"axe"}),
    ("bad_keyboard.html", {"keyboard"}),
    ("bad_motion.html", {"motion"}),
    ("bad_speech.html", {"math-speech"}),
    ("bad_alt.html", {"alt"}),
    ("bad_mml.html", {"math-speech"}),
    ("bad_wide.html", {"width"}),
    ("bad_favicon.html", {"favicon"}),
    # Each view opened on its own: the one that names an icon on another host fails, a blank one draws nothing.
    ("interactive/phones_home.html", {"offline"}),
    ("interactive/blank.html", {"view"}),
    ("interactive/drawn.html", set()),
    ("interactive/unused.html", set()),
])
def test_each_defect_is_found_and_nothing_else(site_report, page, expected):
    _, _, report = site_report
    assert _checks(report, page) == expected


@needs_chromium
def test_problem_messages_say_what_is_wrong(site_report):
    _, _, report = site_report
    messages = {p["page"]: " | ".join(x["message"] for x in p["problems"]) for p in report["pages"]}
    assert "undefined control sequence \\nosuchmacro" in messages["bad_math.html"]
    assert "x^{2" in messages["bad_math.html"]  # the unbalanced brace: a MathJax error
    assert "nowhere.html" in messages["bad_link.html"] and "'no-such-id'" in messages["bad_link.html"]
    assert "something broke" in messages["bad_console.html"] and "uncaught here" in messages["bad_console.html"]
    assert "example.invalid" in messages["bad_offline.html"]
    assert "interactive/blank.html" in messages["bad_view.html"]
    assert "dark mode" in messages["bad_dark.html"] and "light mode" not in messages["bad_dark.html"]
    assert "color-contrast" in messages["bad_axe.html"] and "button-name" in messages["bad_axe.html"]
    assert "light mode" in messages["bad_axe.html"] and "dark mode" in messages["bad_axe.html"]
    assert "tabindex > 0" in messages["bad_keyboard.html"] and "no visible focus" in messages["bad_keyboard.html"]
    assert "no ring" in messages["bad_keyboard.html"]
    for needed in ("plays by itself", "no pause control", "no next-frame step", "moves by itself"):
        assert needed in messages["bad_motion.html"]
    assert "without assistive MathML" in messages["bad_speech.html"]
    assert "does not say what the TeX says" in messages["bad_mml.html"] and "missing" in messages["bad_mml.html"]
    assert "shorter than a sentence" in messages["bad_alt.html"] and "first words" in messages["bad_alt.html"]
    assert "no static fallback" in messages["bad_view.html"] and "no title" in messages["bad_view.html"]
    assert sorted(r["url"] for r in report["external_requests"] if r["page"] == "bad_offline.html") == [
        "https://example.invalid/remote.png", "wss://example.invalid/socket"]
    assert {r["page"] for r in report["external_requests"]} - {"interactive/phones_home.html"} == {"bad_offline.html"}
    assert "example.invalid/favicon-16x16.png" in messages["interactive/phones_home.html"]
    assert "at 390 px 1 element(s) reach past" in messages["bad_wide.html"] and "at 688 px" not in messages["bad_wide.html"]


@needs_chromium
def test_warnings_for_orphans_unused_views_and_untitled_views(site_report):
    _, _, report = site_report
    assert _page_of(report, "orphan.html")["problems"] == []
    global_warnings = {(w["check"], w["message"].split()[0]) for w in report["warnings"]}
    assert global_warnings == {("navigation", "orphan.html"), ("size", "interactive/unused.html")}
    assert _page_of(report, "bad_view.html")["warnings"] == []


@needs_chromium
def test_screenshots_in_light_and_dark_mode(site_report):
    _, root, report = site_report
    for page in PAGES:
        name = bc.screenshot_name(page)
        light, dark = root / "screenshots" / f"{name}.png", root / "screenshots" / f"{name}-dark.png"
        assert light.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert dark.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert _page_of(report, page)["screenshots"] == [light.name, dark.name]
    # The dark page CSS changes the background, so the two screenshots differ.
    good = bc.screenshot_name("good.html")
    assert (root / "screenshots" / f"{good}.png").read_bytes() != (root / "screenshots" / f"{good}-dark.png").read_bytes()


@needs_chromium
def test_main_checks_the_pages_asked_for_and_fails_on_problems(site_report, tmp_path, capsys):
    html, _, _ = site_report
    args = [str(html), "--page", "good.html", "--page", "bad_link.html", "--screenshots", str(tmp_path / "s"),
            "--report", str(tmp_path / "r.json"), "--view-timeout", "2"]
    assert bc.main(args) == 1
    assert capsys.readouterr().out.splitlines()[-1] == "browser: 1 passed, 1 failed"
    assert sorted(p.name for p in (tmp_path / "s").iterdir()) == [
        "bad_link-dark.png", "bad_link.png", "good-dark.png", "good.png"]
    assert [p["page"] for p in json.loads((tmp_path / "r.json").read_text())["pages"]] == ["good.html",
                                                                                         "bad_link.html"]


def test_main_exits_zero_when_the_report_is_clean(tmp_path, monkeypatch, capsys):
    write(tmp_path / "html" / "a.html", "<p>a</p>")
    seen = {}

    def fake_run(html_dir, screenshots_dir, report_path, options, pages=None, log=print):
        seen.update(html_dir=html_dir, screenshots_dir=screenshots_dir, report_path=report_path)
        return {"html_dir": str(html_dir), "chromium": "Chromium 0", "seconds": 0.1, "screenshots_dir": "s",
                "report": "r", "warnings": [], "problems_outside_pages": [], "pages": [_page("a.html")],
                "ok": True}

    monkeypatch.setattr(bc, "run", fake_run)
    axe = write(tmp_path / "axe.min.js", "/* a stand-in: run is faked */")  # the real one may not be installed
    assert bc.main([str(tmp_path / "html"), "--chromium", str(SCRIPT), "--axe", str(axe)]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == "browser: 1 passed, 0 failed"
    # Outputs default to siblings of the HTML folder, like _build/screenshots next to _build/html.
    assert seen["screenshots_dir"] == tmp_path / "screenshots"
    assert seen["report_path"] == tmp_path / "browser-report.json"
