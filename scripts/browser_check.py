#!/usr/bin/env python3
"""Open every page of the built book in headless Chromium and check what a reader sees.

Usage::

    .venv/bin/python scripts/browser_check.py [HTML_DIR] [--screenshots DIR] [--report FILE]

``HTML_DIR`` defaults to ``_build/html``. The folder is served on 127.0.0.1 (a free port, Python's
``http.server`` in a thread) and each page is opened in Debian's Chromium (``/usr/bin/chromium``, driven by
playwright; playwright's own browser downloads are never used).

Which pages are walked
    Every ``.html`` file under ``HTML_DIR`` except

    * files under folders whose name starts with ``_`` (``_static``, ``_sources``, ``_images``, ...): assets;
      except ``_modules/``, the highlighted source pages of ``sphinx.ext.viewcode``, which readers open from
      the API reference's "[source]" links and which are checked like any page (they are reached from those
      links, not from a navigation bar, so they are never reported as orphans);
    * ``interactive/``: the vtk.js exports, checked inside the pages that embed them, and each also opened
      on its own (as a reader's "open frame in new tab" does; :meth:`BookChecker.check_view_alone`): it
      must load, draw, log no error and neither request nor name (``src``/``href`` in its DOM) anything
      outside 127.0.0.1;
    * the Sphinx helpers ``genindex.html``, ``search.html``, ``py-modindex.html`` and ``_modules/index.html``
      (generated lists and a JavaScript search form, no authored content; viewcode's list nests a ``<ul>``
      directly in a ``<ul>``); links to them are still checked;
    * redirect stubs (a ``<meta http-equiv="refresh">`` and nothing else, like the root ``index.html`` that
      jupyter-book writes): only their target is checked.

    A page on disk that no navigation bar links to is reported as a warning (an orphan).

What each page must satisfy (any failure makes the exit status 1)
    * ``load``: the page answers HTTP 200;
    * ``console``: no console error and no uncaught exception (in the page or its frames);
    * ``request``: every request succeeds (no network failure, no HTTP status >= 400);
    * ``offline``: no request leaves 127.0.0.1 (such requests are recorded and aborted, so the check never
      touches the network);
    * ``math``: every Sphinx math element (``span.math``, ``div.math``) holds a MathJax ``mjx-container``, no
      TeX source is left untypeset and MathJax reports no error (``mjx-merror`` / ``data-mjx-error``);
    * ``image``: every ``<img>`` has loaded (``naturalWidth > 0``); ``alt``: it has real alternative text
      (not empty, not its file name, which is what docutils writes when no alt is given) and, in the article
      body, a sentence that says more than the caption's first words (:func:`weak_alt`); ``caption``: an
      image in the article body sits in a ``<figure>`` with a non-empty caption;
    * ``dark-mode``: in light and in dark mode (``data-theme="dark"`` on ``<html>``, the pydata theme's
      switch) an article image is opaque or its ink stands out from the backdrop the page CSS gives it;
    * ``view``: each interactive 3-D view (an iframe whose page lives under ``/interactive/``) draws into
      its canvas (a screenshot of the canvas is not all one colour), has a title, and names with
      ``aria-describedby`` its static fallback: a figure of the same scene with alt text (the vtk.js view
      is driven by the mouse; the figure is its text alternative);
    * ``axe``: axe-core (the pinned npm package in ``scripts/a11y``, injected into every frame by an init
      script, never fetched) finds no violation of the WCAG 2.0 / 2.1 A and AA rules (:data:`AXE_TAGS`), in
      light and in dark mode; the counts per page, mode and rule also go to ``a11y-report.json``;
    * ``math-speech``: every typeset equation carries MathJax's assistive MathML (or a speech string), and
      for a sample of ``--math-sample`` equations per page the MathML holds every letter and digit of the TeX;
    * ``keyboard``: pressing Tab walks every rendered control (links, buttons, summaries, frames, elements
      with ``tabindex="0"``) once, in document order (no ``tabindex`` above 0), each showing a visible
      focus indicator and ending up in the viewport, without a keyboard trap; in light and in dark mode;
    * ``motion`` (WCAG 2.2.2): a matplotlib animation player (``div.animation``) does not play by itself,
      has pause, next-frame and previous-frame buttons and alt text on its frames; no video plays by itself
      without controls; nothing else moves for more than 5 s (CSS or Web animations);
    * ``width``: at the window widths of :data:`NARROW_VIEWPORTS` (a phone, 390 px, and the book's column,
      688 px) the page does not scroll sideways, and nothing in the article reaches past its right edge
      unless a box on the way scrolls or clips it (a wide equation or output scrolls inside its box);
    * ``favicon``: the page names an icon (``<link rel="icon">``) that loads, so no browser falls back to
      asking for ``/favicon.ico`` (a 404);
    * ``link``: every link to a local file resolves, and its ``#anchor`` exists on the target page;
    * ``size``: the page's transfer size stays under ``--max-page-mb``.

Warnings (reported, exit status unchanged): an orphan page, an interactive export that no page embeds, more
than ``--max-views`` 3-D views on one page, a code cell showing stderr output, an element that Tab reaches but
that is not a control.

Outputs
    ``a11y-report.json`` next to the report: the axe violations (elements) per page, mode and rule.
    ``SCREENSHOTS/NAME.png`` and ``SCREENSHOTS/NAME-dark.png`` (full page, cut at ``--max-shot-height``
    pixels) for every page, where NAME is the
    page path with ``/`` turned into ``-`` (``book-01_pinhole``); a JSON report (per page: transfer size, the
    number of requests, images, math elements and 3-D views, the problems and warnings); a readable summary on
    standard output ending with ``browser: N passed, M failed`` (pages).

Transfer sizes are those of a first visit: playwright's request routing disables the HTTP cache, so every
page downloads all of its resources, and the sum of response body sizes is reported.
"""

import argparse
import base64
import contextlib
import functools
import html.parser
import http.server
import json
import re
import shutil
import sys
import tempfile
import threading
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path, PurePosixPath
from urllib.parse import unquote, urlsplit

import numpy as np

CHROMIUM = "/usr/bin/chromium"

#: Chromium switches: no sandbox (CI runs as root), software rendering only, and nothing that phones home.
#: ``--enable-unsafe-swiftshader`` opts in to the software WebGL that the vtk.js views need without a GPU
#: (Chromium deprecated the silent fallback); the content is our own local pages.
CHROMIUM_FLAGS = (
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--enable-unsafe-swiftshader",
)

HELPER_PAGES = frozenset({"genindex.html", "search.html", "py-modindex.html", "_modules/index.html"})
#: The folder of sphinx.ext.viewcode's source pages: walked, although its name starts with ``_``.
SOURCE_DIR = "_modules"
INTERACTIVE_DIR = "interactive"
VIEWPORT = {"width": 1280, "height": 900}
#: Window widths at which wide content must wrap or scroll inside its box (check ``width``).
NARROW_VIEWPORTS = (390, 688)

#: An image sample counts as transparent below this alpha (0-255), and as ink at or above INK_ALPHA.
OPAQUE_ALPHA = 250
INK_ALPHA = 128
#: Below this contrast ratio against its backdrop an ink pixel is practically invisible.
INVISIBLE_CONTRAST = 1.5
#: A transparent image fails when more than this share of its ink is invisible.
MAX_INVISIBLE_INK = 0.05
#: A 3-D view has drawn when at least this share of its canvas differs from the dominant colour.
MIN_DRAWN_FRACTION = 0.001

#: axe-core rules run on every page: WCAG 2.0 and 2.1, levels A and AA.
AXE_TAGS = ("wcag2a", "wcag2aa", "wcag21a", "wcag21aa")
#: The pinned axe-core (scripts/a11y/package.json), installed by ``npm ci --prefix scripts/a11y``.
AXE_SCRIPT = Path(__file__).resolve().parent / "a11y" / "node_modules" / "axe-core" / "axe.min.js"
AXE_INSTALL_HINT = "npm ci --prefix scripts/a11y"

_FILE_NAME_ALT = re.compile(r"^[\w./\\-]+\.(png|jpe?g|gif|svg|webp|bmp)$", re.IGNORECASE)


# ----------------------------------------------------------------------------------------------------------
# Pure helpers (no browser): tested in tests/test_browser_check.py
# ----------------------------------------------------------------------------------------------------------

@dataclass
class Problem:
    """One finding on one page: ``check`` is the short category listed in the module docstring."""

    check: str
    message: str


@dataclass
class PageResult:
    """What was measured on one page; serialised as is into the JSON report."""

    page: str
    url: str = ""
    status: int | None = None
    seconds: float = 0.0
    transfer_bytes: int = 0
    interactive_bytes: int = 0
    requests: int = 0
    images: int = 0
    math: int = 0
    math_typeset: int = 0
    interactive_views: int = 0
    links_checked: int = 0
    height_px: int = 0
    axe: dict = field(default_factory=dict)
    math_spoken: int = 0
    math_compared: int = 0
    focusable: int = 0
    tab_stops: int = 0
    animations: int = 0
    largest: list = field(default_factory=list)
    screenshots: list = field(default_factory=list)
    problems: list = field(default_factory=list)
    warnings: list = field(default_factory=list)

    def fail(self, check, message):
        self.problems.append(Problem(check, message))

    def warn(self, check, message):
        self.warnings.append(Problem(check, message))


class _MetaParser(html.parser.HTMLParser):
    """Collect element ids, ``<a name>`` anchors and a meta refresh target from static HTML."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.ids = set()
        self.refresh = None
        self.has_body_content = False

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if attrs.get("id"):
            self.ids.add(attrs["id"])
        if tag == "a" and attrs.get("name"):
            self.ids.add(attrs["name"])
        if tag == "meta" and (attrs.get("http-equiv") or "").lower() == "refresh":
            match = re.search(r"url\s*=\s*['\"]?([^'\";]+)", attrs.get("content") or "", re.IGNORECASE)
            if match:
                self.refresh = match.group(1).strip()
        if tag not in {"html", "head", "meta", "title", "link", "body"}:
            self.has_body_content = True

    def handle_data(self, data):
        if data.strip():
            self.has_body_content = True


def parse_static(path):
    """Return ``(ids, refresh_target)`` of an HTML file read from disk.

    ``refresh_target`` is the URL of a redirect stub (a meta refresh with no other content), else None.
    """
    parser = _MetaParser()
    parser.feed(Path(path).read_text(encoding="utf-8", errors="replace"))
    return parser.ids, parser.refresh if parser.refresh and not parser.has_body_content else None


def discover_pages(html_dir):
    """Find the pages to walk in a built book.

    Parameters
    ----------
    html_dir : path-like
        The built HTML folder.

    Returns
    -------
    pages : list of str
        Paths relative to `html_dir`, POSIX separators, sorted (see the module docstring for what is left out).
    redirects : dict of str to str
        Redirect stubs found among the candidates, mapped to their target URL.
    """
    root = Path(html_dir)
    pages, redirects = [], {}
    for path in sorted(root.rglob("*.html")):
        rel = path.relative_to(root).as_posix()
        parts = PurePosixPath(rel).parts
        if (parts[0] != SOURCE_DIR and any(part.startswith("_") for part in parts[:-1])) or parts[0] == INTERACTIVE_DIR:
            continue
        if rel in HELPER_PAGES:
            continue
        _, refresh = parse_static(path)
        if refresh is not None:
            redirects[rel] = refresh
        else:
            pages.append(rel)
    return pages, redirects


def discover_views(html_dir):
    """The interactive 3-D views of a built book (``interactive/*.html``), relative paths, sorted."""
    root = Path(html_dir) / INTERACTIVE_DIR
    return sorted(p.relative_to(html_dir).as_posix() for p in root.glob("*.html")) if root.is_dir() else []


def screenshot_name(page):
    """``book/01_pinhole.html`` -> ``book-01_pinhole`` (file stem of the page's screenshots)."""
    stem = page[:-5] if page.endswith(".html") else page
    return stem.replace("/", "-")


def local_target(url, origin, html_dir):
    """Map a URL on the local server to a file of the book.

    Parameters
    ----------
    url : str
        Absolute URL (as the browser resolved an ``href``).
    origin : str
        ``http://127.0.0.1:PORT`` of the server.
    html_dir : path-like
        The folder the server serves.

    Returns
    -------
    (rel, fragment) or None
        None for a URL on another origin or a non-HTTP scheme. Otherwise `rel` is the served file relative to
        `html_dir` (a folder means its ``index.html``) and `fragment` the decoded ``#anchor`` ('' if none).
        `rel` is returned whether or not the file exists.
    """
    parts = urlsplit(url)
    if f"{parts.scheme}://{parts.netloc}" != origin:
        return None
    rel = unquote(parts.path).lstrip("/")
    if rel == "" or rel.endswith("/") or (Path(html_dir) / rel).is_dir():
        rel = (rel.rstrip("/") + "/index.html").lstrip("/")
    return rel, unquote(parts.fragment)


def download_problem(path):
    """Why a linked download is not what a reader expects, or None.

    A ``.ipynb`` link must give a notebook (nbformat 4 JSON with a list of cells, naming its exercise or its
    chapter in ``metadata.camtheory``); a ``.zip`` must be a readable archive holding a README.md and a notebook.
    """
    path = Path(path)
    if path.suffix == ".ipynb":
        try:
            nb = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, ValueError) as exc:
            return f"not a notebook ({type(exc).__name__})"
        if not isinstance(nb, dict) or nb.get("nbformat") != 4 or not isinstance(nb.get("cells"), list):
            return "not an nbformat 4 notebook with a list of cells"
        meta = nb.get("metadata", {}).get("camtheory", {})
        if not nb["cells"] or not any(isinstance(meta.get(key), str) for key in ("exercise", "chapter")):
            return "a notebook without cells or without the exercise or chapter it belongs to"
        return None
    if path.suffix == ".zip":
        import zipfile

        try:
            with zipfile.ZipFile(path) as zf:
                names = zf.namelist()
                bad = zf.testzip()
        except (OSError, zipfile.BadZipFile) as exc:
            return f"not a zip archive ({type(exc).__name__})"
        if bad is not None:
            return f"a damaged zip archive ({bad})"
        if not any(n.endswith("README.md") for n in names) or not any(n.endswith(".ipynb") for n in names):
            return "a zip without a README.md and a notebook"
    return None


def check_links(links, origin, html_dir, anchors_of):
    """Check the local links of one page.

    Parameters
    ----------
    links : iterable of str
        Absolute ``href`` URLs as resolved by the browser.
    origin, html_dir
        As for :func:`local_target`.
    anchors_of : callable
        ``anchors_of(rel) -> set of str``: the ids defined on the HTML page `rel`.

    Returns
    -------
    checked : int
        Number of distinct local links checked (links elsewhere are not followed).
    problems : list of str
        One message per dead link or missing anchor.
    """
    problems, checked = [], 0
    for url in sorted(set(links)):
        target = local_target(url, origin, html_dir)
        if target is None:
            continue
        checked += 1
        rel, fragment = target
        path = Path(html_dir) / rel
        if not path.is_file():
            problems.append(f"dead link {url[len(origin):]}: no file {rel}")
            continue
        why = download_problem(path)
        if why:
            problems.append(f"bad download {url[len(origin):]}: {why}")
            continue
        # "#top" scrolls to the top of any HTML document, with or without such an id.
        if fragment and fragment != "top" and rel.endswith(".html") and fragment not in anchors_of(rel):
            problems.append(f"dead link {url[len(origin):]}: no id {fragment!r} on {rel}")
    return checked, problems


def is_missing_alt(alt, src):
    """True when `alt` gives no description: absent, blank, or just the image's file name or src."""
    if alt is None or not alt.strip():
        return True
    alt = alt.strip()
    src = (src or "").strip()
    return alt == src or alt == PurePosixPath(src).name or bool(_FILE_NAME_ALT.match(alt))


#: An alt text shorter than this many words is not a sentence that says what a figure shows.
MIN_ALT_WORDS = 6
_WORD = re.compile(r"[a-z0-9]+")


def weak_alt(alt, caption=None):
    """Why `alt` does not say what its figure shows, or None when it does.

    An alt text fails when it has fewer than :data:`MIN_ALT_WORDS` words (shorter than a sentence), or when
    it only repeats the caption's first words (its words, case and punctuation aside, are the first words of
    `caption`; the whole caption counts too: the alt then tells a screen-reader user nothing the caption
    does not already say). Missing and file-name alts are :func:`is_missing_alt`'s business.
    """
    words = _WORD.findall((alt or "").lower())
    if len(words) < MIN_ALT_WORDS:
        return f"alt text of {len(words)} word(s), shorter than a sentence ({MIN_ALT_WORDS} words at least)"
    cap = _WORD.findall((caption or "").lower())
    if cap and cap[:len(words)] == words:
        return "alt text only repeats the first words of the caption"
    return None


def canvas_drawn(pixels, dominant):
    """True when a canvas of `pixels` pixels, `dominant` of them of its most common colour, shows a drawing."""
    if pixels <= 0:
        return False
    return (pixels - dominant) >= max(1.0, MIN_DRAWN_FRACTION * pixels)


def relative_luminance(rgb):
    """WCAG relative luminance of sRGB colours, channels 0-255; shape (..., 3) -> (...)."""
    c = np.asarray(rgb, dtype=float) / 255.0
    linear = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    return linear @ np.array([0.2126, 0.7152, 0.0722])


def contrast_ratio(a, b):
    """WCAG contrast ratio (1 to 21) between sRGB colours `a` and `b` (broadcasting, channels 0-255)."""
    la, lb = relative_luminance(a), relative_luminance(b)
    return (np.maximum(la, lb) + 0.05) / (np.minimum(la, lb) + 0.05)


def ink_legibility(samples, backdrop):
    """Judge whether an image stays legible over the colour the page paints behind it.

    Parameters
    ----------
    samples : array_like, shape (N, 4)
        RGBA pixels (0-255) sampled from the image (the browser samples it scaled down to 256 px).
    backdrop : array_like, shape (3,)
        RGB colour (0-255) showing through the image's transparent pixels.

    Returns
    -------
    dict
        ``transparent`` (share of samples with alpha below OPAQUE_ALPHA), ``invisible`` (share of ink
        samples, alpha >= INK_ALPHA, whose colour has a contrast ratio below INVISIBLE_CONTRAST with the
        backdrop) and ``legible``: an (almost) opaque image carries its own background and is legible; a
        transparent one is legible unless more than MAX_INVISIBLE_INK of its ink is invisible.
    """
    samples = np.asarray(samples, dtype=float).reshape(-1, 4)
    if samples.shape[0] == 0:
        return {"transparent": 0.0, "invisible": 0.0, "legible": True}
    alpha = samples[:, 3]
    transparent = float(np.mean(alpha < OPAQUE_ALPHA))
    ink = samples[alpha >= INK_ALPHA, :3]
    if transparent < 0.01 or ink.shape[0] == 0:
        return {"transparent": transparent, "invisible": 0.0, "legible": True}
    invisible = float(np.mean(contrast_ratio(ink, np.asarray(backdrop, dtype=float)[:3]) < INVISIBLE_CONTRAST))
    return {"transparent": transparent, "invisible": invisible, "legible": invisible <= MAX_INVISIBLE_INK}


def format_bytes(n):
    """Human-readable size: ``1536`` -> ``'1.5 KB'`` (powers of 1024)."""
    size = float(n)
    for unit in ("B", "KB", "MB"):
        if size < 1024 or unit == "MB":
            return f"{size:.0f} {unit}" if unit == "B" else f"{size:.1f} {unit}"
        size /= 1024
    return f"{size:.1f} MB"  # pragma: no cover  (loop always returns)


def accessibility_summary(report):
    """The accessibility numbers of a report: axe violations (elements) per page, mode and rule.

    Returns a dict ``{"tags", "pages": {page: {"light": {rule: n}, "dark": {rule: n}, "violations": n}},
    "violations": total, "pages_with_violations": n}``, written next to the report as ``a11y-report.json``.
    """
    pages = {}
    for p in report["pages"]:
        modes = p.get("axe", {})
        pages[p["page"]] = {**{mode: dict(sorted(rules.items())) for mode, rules in modes.items()},
                            "violations": sum(sum(rules.values()) for rules in modes.values())}
    return {"tags": list(AXE_TAGS), "pages": pages,
            "violations": sum(v["violations"] for v in pages.values()),
            "pages_with_violations": sum(1 for v in pages.values() if v["violations"])}


def format_summary(report):
    """The readable summary printed at the end of a run (a string ending in a newline)."""
    pages = report["pages"]
    width = max([len("page")] + [len(p["page"]) for p in pages])
    head = f"{'page':<{width}}  {'size':>9}  {'req':>4}  {'img':>3}  {'math':>4}  {'3-D':>3}  {'links':>5}  problems"
    lines = [f"Browser check of {report['html_dir']}: {len(pages)} pages, {report['chromium']}, "
             f"{report['seconds']:.1f} s", head, "-" * len(head)]
    for p in pages:
        lines.append(f"{p['page']:<{width}}  {format_bytes(p['transfer_bytes']):>9}  {p['requests']:>4}  "
                     f"{p['images']:>3}  {p['math']:>4}  {p['interactive_views']:>3}  {p['links_checked']:>5}  "
                     f"{len(p['problems'])}")
    total = sum(p["transfer_bytes"] for p in pages)
    lines.append(f"{'total':<{width}}  {format_bytes(total):>9}")
    for kind, key in (("WARNING", "warnings"), ("PROBLEM", "problems")):
        for p in pages:
            for item in p[key]:
                lines.append(f"{kind} {p['page']} [{item['check']}] {item['message']}")
        if key == "warnings":
            for item in report["warnings"]:
                lines.append(f"{kind} [{item['check']}] {item['message']}")
    lines.append(f"screenshots: {report['screenshots_dir']}   report: {report['report']}")
    failed = sum(1 for p in pages if p["problems"]) + (1 if report["problems_outside_pages"] else 0)
    for item in report["problems_outside_pages"]:
        lines.append(f"PROBLEM [{item['check']}] {item['message']}")
    lines.append(f"browser: {len(pages) - sum(1 for p in pages if p['problems'])} passed, {failed} failed")
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------------------------------------
# The local server
# ----------------------------------------------------------------------------------------------------------

class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {
        **http.server.SimpleHTTPRequestHandler.extensions_map,
        ".js": "text/javascript", ".mjs": "text/javascript", ".css": "text/css", ".svg": "image/svg+xml",
        ".woff": "font/woff", ".woff2": "font/woff2", ".wasm": "application/wasm", ".json": "application/json",
    }

    def log_message(self, format, *args):  # noqa: A002  (signature of the base class)
        pass

    def handle(self):
        # The browser may drop a connection it no longer needs (a page closed mid-load).
        with contextlib.suppress(ConnectionError):
            super().handle()


@contextlib.contextmanager
def serve(html_dir):
    """Serve `html_dir` on 127.0.0.1 at a free port in a daemon thread; yields the origin URL."""
    handler = functools.partial(_QuietHandler, directory=str(html_dir))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    server.daemon_threads = True
    thread = threading.Thread(target=server.serve_forever, name="book-server", daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()


# ----------------------------------------------------------------------------------------------------------
# Browser-side snippets
# ----------------------------------------------------------------------------------------------------------

_JS_WAIT_IMAGES = r"""async (timeoutMs) => {
  const imgs = Array.from(document.images);
  for (const img of imgs) if (img.loading === 'lazy') img.loading = 'eager';
  const done = Promise.all(imgs.map(img => img.complete ? null : new Promise(resolve => {
    img.addEventListener('load', resolve, {once: true});
    img.addEventListener('error', resolve, {once: true});
  })));
  await Promise.race([done, new Promise(resolve => setTimeout(resolve, timeoutMs))]);
  await document.fonts.ready;
}"""

_JS_MATH = r"""() => {
  const elements = Array.from(document.querySelectorAll('span.math, div.math'));
  const where = el => { const a = el.closest('[id]'); return a ? '#' + a.id : 'page'; };
  const untypeset = [];
  for (const el of elements) {
    const copy = el.cloneNode(true);
    copy.querySelectorAll('mjx-container, .eqno, .headerlink').forEach(n => n.remove());
    const left = copy.textContent.trim();
    if (!el.querySelector('mjx-container') || /[\\$]/.test(left))
      untypeset.push(where(el) + ': ' + (left || el.textContent.trim()).slice(0, 80));
  }
  const errors = Array.from(document.querySelectorAll('mjx-merror, [data-mjx-error]')).map(
    el => where(el) + ': ' + (el.getAttribute('data-mjx-error') || el.textContent.trim()).slice(0, 120));
  // MathJax's noundefined extension draws an undefined macro as red text instead of an error: find those,
  // and errors, in MathJax's own tree of every typeset expression.
  const doc = window.MathJax && MathJax.startup && MathJax.startup.document;
  for (const item of (doc && doc.math) || []) {
    if (!item.root || !item.root.walkTree) continue;
    const tex = String(item.math).trim().slice(0, 80);
    item.root.walkTree(node => {
      if (node.isKind('merror'))
        errors.push(`${tex}: ${node.attributes.get('data-mjx-error') || 'error'}`);
      else if (node.isKind('mtext') && node.attributes.get('mathcolor') === 'red' &&
               node.getText().startsWith('\\'))
        errors.push(`${tex}: undefined control sequence ${node.getText()}`);
    });
  }
  return {math: elements.length, typeset: document.querySelectorAll('mjx-container').length,
          untypeset, errors: Array.from(new Set(errors))};
}"""

_JS_PAGE = r"""() => {
  const content = document.querySelector('.bd-article') || document.querySelector('main') || document.body;
  const images = Array.from(document.images).map((img, index) => {
    const fig = img.closest('figure');
    const cap = fig ? (fig.querySelector('figcaption .caption-text') || fig.querySelector('figcaption')) : null;
    return {index, src: img.currentSrc || img.src, attr_src: img.getAttribute('src'), alt: img.getAttribute('alt'),
            complete: img.complete, natural_width: img.naturalWidth, in_content: content.contains(img),
            in_figure: !!fig, caption: cap ? cap.textContent.trim() : null,
            in_animation: !!img.closest('div.animation')};
  });
  const links = Array.from(document.querySelectorAll('a[href]')).map(a => ({
    href: a.href, nav: !!a.closest('nav')}));
  const ids = Array.from(document.querySelectorAll('[id]')).map(el => el.id).concat(
    Array.from(document.querySelectorAll('a[name]')).map(a => a.getAttribute('name')));
  // A 3-D view's static fallback: the figures its aria-describedby names, each with its picture's alt text.
  const fallback = f => (f.getAttribute('aria-describedby') || '').split(/\s+/).filter(Boolean).map(id => {
    const el = document.getElementById(id);
    const img = el ? (el.tagName === 'IMG' ? el : el.querySelector('img')) : null;
    return {id, found: !!el, alt: img ? img.getAttribute('alt') : null, src: img ? img.getAttribute('src') : null};
  });
  const iframes = Array.from(document.querySelectorAll('iframe')).map((f, index) => ({
    index, src: f.src, title: f.getAttribute('title'), fallback: fallback(f)}));
  const stderr = Array.from(document.querySelectorAll('.output.stderr, .output_stderr')).map(
    el => el.textContent.trim().split('\n')[0].slice(0, 160));
  return {images, links, ids, iframes, stderr};
}"""

# Content that sticks out of the article at the current window width: an element whose right edge passes the
# article's (or the window's) with no ancestor inside the article that scrolls or clips it sideways.
_JS_WIDTH = r"""() => {
  const vw = document.documentElement.clientWidth;
  const article = document.querySelector('.bd-article') || document.querySelector('main') || document.body;
  const edge = Math.min(article.getBoundingClientRect().right, vw) + 1;
  const contained = el => {
    for (let a = el.parentElement; a && a !== article.parentElement; a = a.parentElement) {
      const ox = getComputedStyle(a).overflowX;
      if (['auto', 'scroll', 'hidden', 'clip'].includes(ox)) return true;
    }
    return false;
  };
  const describe = el => el.tagName.toLowerCase() + (el.id ? '#' + el.id : '') +
    (el.classList.length ? '.' + Array.from(el.classList).slice(0, 2).join('.') : '');
  const offenders = [];
  for (const el of article.querySelectorAll('*')) {
    const r = el.getBoundingClientRect();
    if (r.width === 0 || r.height === 0 || r.right <= edge) continue;
    if (getComputedStyle(el).position === 'fixed' || contained(el)) continue;
    // Report the outermost offender only.
    if (offenders.some(o => o.el.contains(el))) continue;
    offenders.push({el, what: describe(el), right: Math.round(r.right)});
  }
  const scrolled = Array.from(article.querySelectorAll('div.math')).filter(
    el => el.getBoundingClientRect().width > 0 && el.scrollWidth > el.clientWidth + 1).map(el => el.scrollWidth);
  return {viewport: vw, scroll_width: document.documentElement.scrollWidth, edge: Math.round(edge),
          offenders: offenders.slice(0, 5).map(o => ({what: o.what, right: o.right})), count: offenders.length,
          scrolled_math: scrolled};
}"""

_JS_FAVICON = r"""async () => {
  const link = document.querySelector('link[rel~="icon"]');
  if (!link) return null;
  try { return {href: link.href, status: (await fetch(link.href)).status}; }
  catch (e) { return {href: link.href, status: 0}; }
}"""

# Samples a content image's pixels (scaled down, every k-th pixel) and the backdrop colour the CSS
# paints behind it (the first ancestor-or-self with an opaque background; white, the canvas default, if none).
_JS_IMAGE_SAMPLES = r"""(maxSamples) => {
  const content = document.querySelector('.bd-article') || document.querySelector('main') || document.body;
  const probe = document.createElement('canvas').getContext('2d', {willReadFrequently: true});
  const rgba = css => { probe.clearRect(0, 0, 1, 1); probe.fillStyle = '#000'; probe.fillStyle = css;
                        probe.fillRect(0, 0, 1, 1); return Array.from(probe.getImageData(0, 0, 1, 1).data); };
  const backdrop = el => {
    for (let e = el; e; e = e.parentElement) {
      const c = rgba(getComputedStyle(e).backgroundColor);
      if (c[3] >= 128) return c.slice(0, 3);
    }
    return [255, 255, 255];
  };
  const out = [];
  Array.from(document.images).forEach((img, index) => {
    if (!content.contains(img) || !img.complete || !img.naturalWidth || img.getClientRects().length === 0) return;
    // Scaled down to at most 256 px: a stroke blurs into partly transparent ink of the same colour, which
    // keeps the verdict, and reading the pixels stays cheap.
    const scale = Math.min(1, 256 / Math.max(img.naturalWidth, img.naturalHeight || 1));
    const w = Math.max(1, Math.round(img.naturalWidth * scale));
    const h = Math.max(1, Math.round((img.naturalHeight || img.naturalWidth) * scale));
    const canvas = document.createElement('canvas'); canvas.width = w; canvas.height = h;
    const g = canvas.getContext('2d', {willReadFrequently: true});
    let data;
    try { g.drawImage(img, 0, 0, w, h); data = g.getImageData(0, 0, w, h).data; }
    catch (e) { out.push({index, src: img.src, error: String(e)}); return; }
    const n = w * h, step = Math.max(1, Math.floor(n / maxSamples)), picked = [];
    for (let p = 0; p < n; p += step) picked.push(data[4*p], data[4*p+1], data[4*p+2], data[4*p+3]);
    // As base64: playwright hands a long array of numbers over one by one, which takes seconds.
    let bin = '';
    for (let i = 0; i < picked.length; i += 8192) bin += String.fromCharCode.apply(null, picked.slice(i, i + 8192));
    out.push({index, src: img.src, backdrop: backdrop(img), samples: btoa(bin)});
  });
  return out;
}"""

_JS_DARK = r"""() => {
  const root = document.documentElement;
  root.dataset.theme = 'dark'; root.dataset.mode = 'dark';
  return new Promise(resolve => requestAnimationFrame(() => requestAnimationFrame(resolve)));
}"""

# Decodes a PNG (base64) and counts its most common colour.
_JS_PIXELS = r"""async (b64) => {
  const bytes = Uint8Array.from(atob(b64), ch => ch.charCodeAt(0));
  const bitmap = await createImageBitmap(new Blob([bytes], {type: 'image/png'}));
  const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
  const g = canvas.getContext('2d');
  g.drawImage(bitmap, 0, 0);
  const data = g.getImageData(0, 0, bitmap.width, bitmap.height).data;
  const counts = new Map();
  let dominant = 0;
  for (let i = 0; i < data.length; i += 4) {
    const key = (data[i] << 16) | (data[i+1] << 8) | data[i+2];
    const c = (counts.get(key) || 0) + 1;
    counts.set(key, c);
    if (c > dominant) dominant = c;
  }
  return {pixels: bitmap.width * bitmap.height, dominant, colours: counts.size};
}"""

# Runs axe-core (injected into every frame by an init script) on the page and its frames.
_JS_AXE = r"""async (tags) => {
  if (!window.axe) return {error: 'axe-core is not loaded in the page'};
  const result = await axe.run(document, {
    runOnly: {type: 'tag', values: tags}, resultTypes: ['violations'], iframes: true, frameWaitTime: 15000});
  const target = t => Array.isArray(t) ? t.map(target).join(' >>> ') : String(t);
  return {version: axe.version, violations: result.violations.map(v => ({
    id: v.id, impact: v.impact, help: v.help,
    nodes: v.nodes.map(n => ({target: target(n.target), html: n.html.replace(/\s+/g, ' ').slice(0, 160),
                              summary: (n.failureSummary || '').replace(/\s+/g, ' ').slice(0, 240)}))}))};
}"""

# The elements a keyboard user should reach with Tab, in document order (an iframe is one stop: what is inside
# a frame is the frame's own business), each with its look when not focused, and a focusin listener that logs
# every focus move: index into the list (-1 if elsewhere), whether the focus shows, whether it is on screen.
# An element counts when Tab can focus it (tabIndex >= 0, not disabled, not inert) and it is rendered
# (checkVisibility: not display:none, not visibility:hidden, not in a closed <details>).
# "Shows": the element, one of its three nearest ancestors, or one of their ::before / ::after boxes looks
# different from the unfocused snapshot (an outline, a shadow, a colour, an underline), as the pydata theme
# draws some rings on a parent's pseudo-element.
_JS_FOCUS_SETUP = r"""() => {
  const sel = 'a[href], area[href], button, input:not([type=hidden]), select, textarea, iframe, summary, ' +
              '[tabindex], [contenteditable=""], [contenteditable=true], audio[controls], video[controls]';
  const props = ['outlineStyle', 'outlineWidth', 'outlineColor', 'boxShadow', 'backgroundColor', 'color',
                 'borderTopColor', 'borderBottomColor', 'textDecorationLine', 'textDecorationThickness', 'opacity'];
  const one = (el, pseudo) => { const s = getComputedStyle(el, pseudo); return props.map(p => s[p]).join('|'); };
  const look = el => {
    const parts = [];
    for (let e = el, depth = 0; e && e.nodeType === 1 && depth < 4; e = e.parentElement, depth++)
      parts.push(one(e, null), one(e, '::before'), one(e, '::after'));
    return parts.join('#');
  };
  const rendered = el => (el.checkVisibility ? el.checkVisibility({visibilityProperty: true})
                                             : el.getClientRects().length > 0) && !el.closest('[inert]');
  const all = Array.from(document.querySelectorAll(sel));
  const positive = all.filter(el => el.tabIndex > 0).map(el => el.outerHTML.slice(0, 120));
  // A group of radio buttons is one Tab stop: its checked button, or its first one if none is checked.
  const radioStop = el => {
    if (el.type !== 'radio' || !el.name) return true;
    const group = all.filter(r => r.type === 'radio' && r.name === el.name && r.form === el.form && !r.disabled);
    return el === (group.find(r => r.checked) || group[0]);
  };
  const list = all.filter(el => el.tabIndex >= 0 && !el.disabled && rendered(el) && radioStop(el) &&
                                !(el.tagName === 'SUMMARY' && el.parentElement.tagName !== 'DETAILS'));
  const looks = list.map(look);
  const describe = e => (e.tagName.toLowerCase() + (e.id ? '#' + e.id : '') +
    (typeof e.className === 'string' && e.className.trim() ? '.' + e.className.trim().split(/\s+/).slice(0, 2).join('.') : '') +
    ' "' + (e.getAttribute('aria-label') || e.textContent || e.getAttribute('title') || '').trim().replace(/\s+/g, ' ').slice(0, 40) + '"');
  const log = [];
  let seq = 0;
  // Tab starts from here: the top of the page (Chromium resumes from the last focused element otherwise).
  const start = document.createElement('span');
  start.tabIndex = -1;
  document.body.prepend(start);
  start.focus({preventScroll: true});
  const onScreen = el => {
    const r = el.getBoundingClientRect();
    return r.width > 0 && r.height > 0 && r.bottom > 0 && r.right > 0 && r.top < innerHeight && r.left < innerWidth;
  };
  const ring = (el, view) => {
    const s = view.getComputedStyle(el);
    return (s.outlineStyle !== 'none' && parseFloat(s.outlineWidth) >= 1) || s.boxShadow !== 'none';
  };
  const record = el => {
    const n = seq++, index = list.indexOf(el);
    const visible = index >= 0 ? look(el) !== looks[index] : true;
    // Controls that appear while the reader moves (the page-contents sidebar unfolds the current section).
    const dynamic = index < 0 && el.matches(sel) && rendered(el);
    const entry = {n, index, what: describe(el), visible, dynamic, frame: el.tagName === 'IFRAME', onScreen: null};
    log.push(entry);
    if (entry.frame) {
      // Judged when the focus lands on an element inside the frame (frameFocus below); a frame with nothing
      // focusable inside keeps the look of the frame element itself.
      setTimeout(() => { if (entry.onScreen === null) entry.onScreen = onScreen(el); }, 50);
      return entry;
    }
    // Where it ends up once its transitions are over (a skip link slides in), at most 1 s later.
    const settled = Promise.all(el.getAnimations ? el.getAnimations().map(a => a.finished.catch(() => null)) : []);
    Promise.race([settled, new Promise(r => setTimeout(r, 1000))]).then(() => { entry.onScreen = onScreen(el); });
    return entry;
  };
  // The focus arrived on `inner`, inside `frame` (same origin): the frame's stop shows when `inner` does.
  const frameFocus = (frame, inner) => {
    let entry = log.length ? log[log.length - 1] : null;
    if (!entry || entry.index !== list.indexOf(frame)) entry = record(frame);
    if (inner && inner !== inner.ownerDocument.body && ring(inner, inner.ownerDocument.defaultView))
      entry.visible = true;
    entry.onScreen = onScreen(frame);
  };
  document.addEventListener('focusin', ev => {
    if (window.__a11yFocus === state && ev.target !== start) record(ev.target);
  }, true);
  // Focus moving into a frame fires no focusin here: the element before it loses focus (focusout), the
  // window may lose it too (blur), and the frame becomes the active element.
  const intoFrame = () => setTimeout(() => {
    const el = document.activeElement;
    if (window.__a11yFocus === state && el && el.tagName === 'IFRAME' &&
        (!log.length || log[log.length - 1].index !== list.indexOf(el)))
      record(el);
  }, 0);
  window.addEventListener('blur', intoFrame);
  document.addEventListener('focusout', intoFrame, true);
  // Surer, for frames of this origin: the frame's own window and document hear the focus arrive.
  list.filter(el => el.tagName === 'IFRAME').forEach(frame => {
    try {
      frame.contentWindow.addEventListener('focus', () => {
        if (window.__a11yFocus === state) frameFocus(frame, null);
      });
      frame.contentDocument.addEventListener('focusin', ev => {
        if (window.__a11yFocus === state) frameFocus(frame, ev.target);
      }, true);
    } catch (e) { /* another origin: the blur and focusout above */ }
  });
  const state = {list, log, start, rendered};  // the listeners of an earlier walk see another state: idle
  window.__a11yFocus = state;
  window.scrollTo(0, 0);
  return {count: list.length, positive};
}"""

_JS_FOCUS_LOG = r"""async () => {
  const f = window.__a11yFocus;
  await new Promise(r => setTimeout(r, 0));
  return {log: f.log.map(e => ({...e})), active: document.activeElement === document.body ||
          !document.activeElement ? -2 : f.list.indexOf(document.activeElement)};
}"""

_JS_FOCUS_SETTLED = r"""async () => {
  const f = window.__a11yFocus;
  const t0 = Date.now();
  while (f.log.some(e => e.onScreen === null) && Date.now() - t0 < 1500) await new Promise(r => setTimeout(r, 50));
  const out = f.log.map(e => ({...e}));
  f.log.length = 0;
  if (document.activeElement && document.activeElement !== document.body) document.activeElement.blur();
  f.start.remove();
  window.scrollTo(0, 0);
  // Controls no longer rendered at the end (a sidebar section folded up again) are not expected any more.
  const gone = f.list.map((el, i) => f.rendered(el) ? -1 : i).filter(i => i >= 0);
  return {log: out, gone};
}"""

_JS_FOCUS_NAMES = r"""(ix) => ix.map(i => { const e = window.__a11yFocus.list[i];
  return e.tagName.toLowerCase() + ' ' + (e.getAttribute('href') || e.textContent || '').trim().slice(0, 40); })"""

# Every typeset equation must carry something a screen reader can speak: MathJax's hidden MathML copy
# (mjx-assistive-mml) or a speech string (aria-label / data-semantic-speech). For a sample of equations
# the MathML must also hold what the TeX says: every letter and digit of the TeX source (outside control
# words and environment names) appears in the MathML's text.
_JS_MATH_SPEECH = r"""(sample) => {
  const doc = window.MathJax && MathJax.startup && MathJax.startup.document;
  const items = Array.from((doc && doc.math) || []);  // a MathJax LinkedList: iterable, no length
  const containers = Array.from(document.querySelectorAll('mjx-container'));
  const spoken = c => {
    const mml = c.querySelector('mjx-assistive-mml math');
    const speech = c.getAttribute('aria-label') || c.getAttribute('data-semantic-speech') ||
                   (c.querySelector('[data-semantic-speech]') || {getAttribute: () => ''}).getAttribute('data-semantic-speech');
    return {mml: mml ? mml.textContent.replace(/\s+/g, '') : '', speech: (speech || '').trim()};
  };
  const missing = [];
  containers.forEach((c, i) => {
    const s = spoken(c);
    if (!s.mml && !s.speech) {
      const host = c.closest('[id]');
      missing.push((host ? '#' + host.id : 'page') + ': ' + (c.textContent || '').slice(0, 60));
    }
  });
  // Letters that TeX does not print: environment names and array column specs, spacing dimensions
  // (\\[4pt], \hspace{1em}, \mkern3mu), labels and colours.
  const texChars = tex => new Set(String(tex)
      .replace(/\\begin\{array\}\{[^}]*\}/g, ' ')
      .replace(/\\(begin|end)\{[^}]*\}/g, ' ')
      .replace(/\\\\\s*\[[^\]]*\]/g, ' ')
      .replace(/\\(hspace|vspace|kern|mkern|hskip|mskip|mspace)\*?\s*\{?[-+0-9.]*[a-z]{0,2}\}?/g, ' ')
      .replace(/\\(label|ref|eqref|color|textcolor|href)\{[^}]*\}/g, ' ')
      .replace(/\\(operatorname|mathrm|text|mathbf|mathit|mathsf|mathcal|mathbb|boldsymbol)\b/g, ' ')
      .replace(/\\[a-zA-Z]+/g, ' ').replace(/\\./g, ' ')
      .replace(/[^a-zA-Z0-9]/g, ''));
  const step = Math.max(1, Math.floor(items.length / sample));
  const mismatched = [], checked = [];
  for (let i = 0; i < items.length && checked.length < sample; i += step) {
    const item = items[i];
    const root = item.typesetRoot;
    if (!root || !root.querySelector) continue;
    const s = spoken(root);
    const letters = texChars(item.math);
    const lost = Array.from(letters).filter(ch => !s.mml.includes(ch) && !s.speech.includes(ch));
    checked.push(String(item.math).slice(0, 40));
    if (lost.length) mismatched.push(String(item.math).trim().slice(0, 80) + ' (missing ' + lost.join('') + ')');
  }
  return {containers: containers.length, missing, checked: checked.length, mismatched};
}"""

# Motion (WCAG 2.2.2 Pause, Stop, Hide): players of matplotlib HTML animations (div.animation, written by
# Animation.to_jshtml / camtheory.figures.animation_html), videos, and anything else that moves by itself.
_JS_MOTION_INFO = r"""() => {
  const name = el => (el.getAttribute('aria-label') || el.getAttribute('title') || el.textContent || '').trim();
  const players = Array.from(document.querySelectorAll('div.animation')).map((div, index) => {
    const img = div.querySelector('img');
    const buttons = Array.from(div.querySelectorAll('button')).map(name);
    return {index, src: img ? img.src.slice(-64) : null, alt: img ? img.getAttribute('alt') : null, buttons,
            slider: !!div.querySelector('input[type=range]')};
  });
  const videos = Array.from(document.querySelectorAll('video')).map(v => ({
    autoplay: v.autoplay, controls: v.controls, loop: v.loop, paused: v.paused, src: (v.currentSrc || '').slice(-64)}));
  const moving = document.getAnimations().filter(a => a.playState === 'running').map(a => {
    const t = a.effect && a.effect.getTiming ? a.effect.getTiming() : {};
    return {iterations: t.iterations, duration: t.duration, target: a.effect && a.effect.target ?
            a.effect.target.tagName.toLowerCase() + '.' + String(a.effect.target.className).slice(0, 40) : '?'};
  }).filter(a => a.iterations === Infinity || (a.duration * (a.iterations || 1)) > 5000);
  return {players, videos, moving};
}"""

# A fingerprint of the frame each player shows (frames are data: URLs that end alike: hash all of it).
_JS_MOTION_FRAMES = r"""() => Array.from(document.querySelectorAll('div.animation img')).map(img => {
  let h = 0;
  for (let i = 0; i < img.src.length; i++) h = (h * 31 + img.src.charCodeAt(i)) | 0;
  return img.src.length + ':' + h;
})"""

# Every URL that an element of the document (head included) names in src or href and that is not on this
# server: a view opened on its own must not name one, whether or not the browser fetches it at once (icons).
_JS_EXTERNAL_REFS = r"""() => Array.from(document.querySelectorAll('[src], [href]')).map(el => {
  const raw = el.getAttribute('src') || el.getAttribute('href') || '';
  let url;
  try { url = new URL(raw, document.baseURI); } catch (e) { return null; }
  if (!/^(https?|wss?|ftp):$/.test(url.protocol) || url.origin === location.origin) return null;
  return el.tagName.toLowerCase() + (el.getAttribute('rel') ? '[rel=' + el.getAttribute('rel') + ']' : '') + ' ' + raw;
}).filter(Boolean)"""

_JS_LARGEST_CANVAS = r"""() => {
  let best = -1, area = 0;
  document.querySelectorAll('canvas').forEach((c, i) => {
    const r = c.getBoundingClientRect();
    if (r.width * r.height > area) { area = r.width * r.height; best = i; }
  });
  return best;
}"""


# ----------------------------------------------------------------------------------------------------------
# The checker
# ----------------------------------------------------------------------------------------------------------

class BookChecker:
    """Walk the pages of one built book in one Chromium; see the module docstring for the checks."""

    def __init__(self, html_dir, screenshots_dir, origin, context, options):
        self.html_dir = Path(html_dir)
        self.screenshots_dir = Path(screenshots_dir)
        self.origin = origin
        self.context = context
        self.opt = options
        self.current = None  # the PageResult being filled (pages are checked one at a time)
        self.external = []  # (page, url) of every request that tried to leave 127.0.0.1
        self.ids = {}  # page -> ids seen in the browser's DOM
        self.links = {}  # page -> list of (href, in_nav)
        self.embedded = set()  # interactive files embedded by some page
        self._inflight = set()  # requests of the current page not yet finished or failed
        context.route("**/*", self._route)
        context.route_web_socket("**/*", self._route_ws)
        # Every page is a reader's first visit: nothing remembered from the pages checked before it.
        context.add_init_script("try { localStorage.clear(); sessionStorage.clear(); } catch (e) {}")
        # axe-core from the pinned npm package, into every document and frame (never from the network, and
        # not a file of the book: readers do not download it).
        context.add_init_script(path=str(options.axe))

    # Requests ------------------------------------------------------------------------------------------
    def _route(self, route):
        url = route.request.url
        if url.startswith(self.origin + "/") or url == self.origin:
            route.continue_()
            return
        page = self.current.page if self.current else "?"
        self.external.append((page, url))
        if self.current is not None:
            self.current.fail("offline", f"request outside the book's server blocked: {url[:200]}")
        route.abort("blockedbyclient")

    def _route_ws(self, ws):
        # A routed WebSocket that is never connected to its server stays a local mock: nothing is sent.
        # (Closing it from this handler would deadlock playwright's synchronous API.)
        page = self.current.page if self.current else "?"
        self.external.append((page, ws.url))
        if self.current is not None:
            self.current.fail("offline", f"WebSocket blocked: {ws.url[:200]}")

    def _attach(self, page, result, finished, failed_urls):
        def on_console(msg):
            if msg.type != "error":
                return
            source = (msg.location or {}).get("url", "")
            # A failed resource is already reported, with its URL, by the request checks.
            if msg.text.startswith("Failed to load resource") and source in failed_urls:
                return
            result.fail("console", f"{msg.text[:300]} ({source[len(self.origin):] or 'inline'})")

        def on_request_failed(request):
            failed_urls.add(request.url)
            failure = request.failure or ""
            if "ERR_BLOCKED_BY_CLIENT" in failure and not request.url.startswith(self.origin):
                return  # reported by _route as an offline problem
            result.fail("request", f"{request.url[len(self.origin):][:200]} failed: {failure}")

        def on_response(response):
            if response.status >= 400:
                failed_urls.add(response.url)
                result.fail("request", f"{response.url[len(self.origin):][:200]} answered HTTP {response.status}")

        page.on("console", on_console)
        page.on("pageerror", lambda exc: result.fail("console", f"uncaught exception: {str(exc)[:300]}"))
        page.on("requestfailed", on_request_failed)
        page.on("response", on_response)
        page.on("requestfinished", lambda request: finished.append(request))
        page.on("request", lambda request: self._inflight.add(request))
        page.on("requestfinished", lambda request: self._inflight.discard(request))
        page.on("requestfailed", lambda request: self._inflight.discard(request))

    def _wait_quiet(self, page, quiet=0.25, limit=10.0):
        """Wait until no request has been in flight for `quiet` seconds (at most `limit` seconds).

        Playwright's "networkidle" waits a fixed 500 ms; this is the same idea, shorter, on a local server.
        A page that keeps polling is checked all the same after `limit`.
        """
        deadline, quiet_since = time.monotonic() + limit, None
        while time.monotonic() < deadline:
            if self._inflight:
                quiet_since = None
            elif quiet_since is None:
                quiet_since = time.monotonic()
            elif time.monotonic() - quiet_since >= quiet:
                return
            page.wait_for_timeout(50)  # lets playwright deliver the request events

    # One page --------------------------------------------------------------------------------------------
    def check_page(self, rel):
        """Open `rel` (path relative to the HTML folder), run every check and return its PageResult."""
        start = time.monotonic()
        result = PageResult(page=rel, url=f"{self.origin}/{rel}")
        self.current = result
        finished, failed_urls = [], set()
        self._inflight = set()
        page = self.context.new_page()
        page.set_default_timeout(self.opt.timeout * 1000)
        self._attach(page, result, finished, failed_urls)
        try:
            self._run_checks(page, rel, result)
        except Exception as exc:  # a crashed check is a failed page, not a crashed run
            result.fail("load", f"check aborted: {type(exc).__name__}: {str(exc).splitlines()[0][:300]}")
        finally:
            sizes = []
            for request in finished:
                with contextlib.suppress(Exception):
                    body = max(request.sizes()["responseBodySize"], 0)
                    path = urlsplit(request.url).path
                    sizes.append((body, path))
                    result.transfer_bytes += body
                    if path.startswith(f"/{INTERACTIVE_DIR}/"):
                        result.interactive_bytes += body
            result.requests = len(finished)
            result.largest = [{"path": path, "bytes": body} for body, path in sorted(sizes, reverse=True)[:5]]
            page.close()
            self.current = None
        if result.transfer_bytes > self.opt.max_page_mb * 2**20:
            result.fail("size", f"page transfers {format_bytes(result.transfer_bytes)}, over the budget of "
                                f"{self.opt.max_page_mb:g} MB (--max-page-mb)")
        result.seconds = round(time.monotonic() - start, 2)
        return result

    def _run_checks(self, page, rel, result):
        response = page.goto(result.url, wait_until="load")
        result.status = response.status if response else None
        if result.status != 200:
            result.fail("load", f"HTTP status {result.status}")
            return
        self._wait_quiet(page)
        self._check_math(page, result)
        page.evaluate(_JS_WAIT_IMAGES, self.opt.timeout * 1000)
        info = page.evaluate(_JS_PAGE)
        self._check_images(info["images"], result)
        for line in info["stderr"]:
            result.warn("stderr", f"a code cell shows stderr output to the reader: {line}")
        self._check_views(page, info["iframes"], result)
        self.ids[rel] = set(info["ids"])
        self.links[rel] = [(link["href"], link["nav"]) for link in info["links"]]
        self._check_legibility(page, info["images"], result, "light")
        self._check_axe(page, result, "light")
        self._check_keyboard(page, result, "light")
        self._check_motion(page, result)
        self._check_width(page, result)
        self._check_favicon(page, result)
        page.evaluate("() => window.scrollTo(0, 0)")
        name = screenshot_name(rel)
        result.height_px = page.evaluate("() => document.documentElement.scrollHeight")
        self._screenshot(page, self.screenshots_dir / f"{name}.png", result.height_px)
        page.evaluate(_JS_DARK)
        self._check_legibility(page, info["images"], result, "dark")
        self._check_axe(page, result, "dark")
        self._check_keyboard(page, result, "dark")
        self._screenshot(page, self.screenshots_dir / f"{name}-dark.png", result.height_px)
        result.screenshots = [f"{name}.png", f"{name}-dark.png"]

    def _screenshot(self, page, path, height):
        # A very long page (the API reference) is cut: PNG encoding of a 40 000 px page takes seconds, and
        # nobody scrolls through such a picture.
        clip = None
        if height > self.opt.max_shot_height:
            clip = {"x": 0, "y": 0, "width": VIEWPORT["width"], "height": self.opt.max_shot_height}
        page.screenshot(path=str(path), full_page=True, clip=clip)

    def _check_math(self, page, result):
        count = page.evaluate("() => document.querySelectorAll('span.math, div.math').length")
        if count == 0:
            return
        try:
            page.wait_for_function("() => window.MathJax && MathJax.startup && MathJax.startup.promise",
                                   timeout=self.opt.timeout * 1000)
            page.evaluate("() => MathJax.startup.promise.then(() => true)")
        except Exception as exc:
            result.math = count
            result.fail("math", f"MathJax did not start on a page with {count} math elements "
                                f"({type(exc).__name__})")
            return
        math = page.evaluate(_JS_MATH)
        result.math, result.math_typeset = math["math"], math["typeset"]
        for item in math["untypeset"]:
            result.fail("math", f"not typeset: {item}")
        for item in math["errors"]:
            result.fail("math", f"MathJax error: {item}")
        speech = page.evaluate(_JS_MATH_SPEECH, self.opt.math_sample)
        result.math_spoken = speech["containers"] - len(speech["missing"])
        result.math_compared = speech["checked"]
        if speech["containers"] and not speech["checked"]:
            result.fail("math-speech", "no equation could be compared with its TeX (MathJax's math list is empty)")
        for item in speech["missing"][:10]:
            result.fail("math-speech", f"equation without assistive MathML or speech: {item}")
        if len(speech["missing"]) > 10:
            result.fail("math-speech", f"... and {len(speech['missing']) - 10} more equations without speech")
        for item in speech["mismatched"]:
            result.fail("math-speech", f"assistive MathML does not say what the TeX says: {item}")

    def _check_axe(self, page, result, mode):
        """axe-core's WCAG 2.0/2.1 A and AA rules (AXE_TAGS) on the page and its frames, in `mode`."""
        found = page.evaluate(_JS_AXE, list(AXE_TAGS))
        if "error" in found:
            result.fail("axe", f"{mode} mode: {found['error']}")
            return
        result.axe[mode] = {v["id"]: len(v["nodes"]) for v in found["violations"]}
        for v in found["violations"]:
            first = v["nodes"][0] if v["nodes"] else {"target": "?", "html": "", "summary": ""}
            result.fail("axe", f"{mode} mode: {v['id']} ({v['impact']}) on {len(v['nodes'])} element(s): "
                               f"{v['help']}; first: {first['target']} {first['html']} -- {first['summary']}")

    def _check_keyboard(self, page, result, mode):
        """Tab through the page: every control reached once, in document order, each showing its focus.

        Tab is pressed in batches (a focusin listener in the page logs each move), until the focus leaves the
        page or comes back to the first control; a frame may hold the focus for ``--max-frame-tabs`` presses.
        """
        info = page.evaluate(_JS_FOCUS_SETUP)
        result.focusable = info["count"]
        for html in info["positive"][:5]:
            result.fail("keyboard", f"tabindex > 0 reorders the Tab sequence: {html}")
        budget = info["count"] + self.opt.max_frame_tabs * 4 + 10
        pressed, done = 0, False
        while pressed < budget and not done:
            for _ in range(min(25, budget - pressed)):
                page.keyboard.press("Tab")
                pressed += 1
            state = page.evaluate(_JS_FOCUS_LOG)
            log = state["log"]
            done = state["active"] == -2 or any(e["index"] == 0 for e in log[1:]) or (
                info["count"] == 0)
        settled = page.evaluate(_JS_FOCUS_SETTLED)
        log = settled["log"]
        order, invisible, offscreen, stray, in_frame = [], [], [], [], 0
        for entry in log:
            index = entry["index"]
            if index == -1:
                if not entry["dynamic"]:
                    stray.append(entry["what"])
                elif not entry["visible"]:
                    invisible.append(entry["what"])
                continue
            if order and index <= order[-1]:
                if index == 0:
                    break  # wrapped round to the first control: the walk is complete
                result.fail("keyboard", f"{mode} mode: Tab goes back to {entry['what']} (stop {index + 1} "
                                        f"after stop {order[-1] + 1}: not the document order)")
                break
            order.append(index)
            if not entry["visible"]:
                invisible.append(entry["what"])
            if entry["onScreen"] is False:
                offscreen.append(entry["what"])
        if not done and info["count"]:
            last = order[-1] if order else -1
            frame = page.evaluate("(i) => i >= 0 && window.__a11yFocus.list[i].tagName === 'IFRAME'", last)
            if frame:
                in_frame = pressed
                result.fail("keyboard", f"{mode} mode: keyboard trap: the focus does not leave the frame at stop "
                                        f"{last + 1} after {in_frame} presses of Tab")
        result.tab_stops = len(order)
        skipped = sorted(set(range(info["count"])) - set(order) - set(settled["gone"]))
        if skipped and not in_frame:
            names = page.evaluate(_JS_FOCUS_NAMES, skipped[:5])
            result.fail("keyboard", f"{mode} mode: {len(skipped)} of {info['count']} controls not reached with Tab "
                                    f"(first: {'; '.join(names)})")
        if invisible:
            result.fail("keyboard", f"{mode} mode: no visible focus on {len(invisible)} control(s), first: "
                                    f"{'; '.join(invisible[:3])}")
        if offscreen:
            result.fail("keyboard", f"{mode} mode: {len(offscreen)} focused control(s) outside the viewport, "
                                    f"first: {'; '.join(offscreen[:3])}")
        if stray:
            result.warn("keyboard", f"{mode} mode: Tab reached {len(stray)} element(s) not counted as controls, "
                                    f"first: {'; '.join(stray[:3])}")

    def _check_motion(self, page, result):
        """WCAG 2.2.2: animations start paused (or can be paused) and have step controls; nothing else moves."""
        info = page.evaluate(_JS_MOTION_INFO)
        result.animations = len(info["players"])
        # Watch the players for --motion-wait seconds (six looks): a frame that changes means it plays.
        samples = [page.evaluate(_JS_MOTION_FRAMES)] if info["players"] else []
        for _ in range(6 if info["players"] else 0):
            page.wait_for_timeout(self.opt.motion_wait * 1000 / 6)
            samples.append(page.evaluate(_JS_MOTION_FRAMES))
        for k, player in enumerate(info["players"]):
            label = f"animation {player['index'] + 1}"
            names = " | ".join(player["buttons"])
            if len({frames[k] for frames in samples if k < len(frames)}) > 1:
                result.fail("motion", f"{label} plays by itself on load (it must start paused)")
            for need, pattern in (("pause control", r"\bpause\b"), ("next-frame step", r"next frame|step forward"),
                                  ("previous-frame step", r"previous frame|step back")):
                if not re.search(pattern, names, re.IGNORECASE):
                    result.fail("motion", f"{label} has no {need} (buttons: {names or 'none'})")
            if not player["slider"]:
                result.warn("motion", f"{label} has no frame slider")
            if is_missing_alt(player["alt"], player["src"]):
                result.fail("motion", f"{label}: its frames have no alternative text")
        for video in info["videos"]:
            if video["autoplay"] and not video["controls"]:
                result.fail("motion", f"video {video['src']} plays by itself without controls to pause it")
        for item in info["moving"]:
            result.fail("motion", f"{item['target']} moves by itself for more than 5 s "
                                  f"(a CSS or Web animation, {item['iterations']} iterations of {item['duration']} ms)")

    def _check_favicon(self, page, result):
        icon = page.evaluate(_JS_FAVICON)
        if icon is None:
            result.fail("favicon", "the page names no icon (<link rel=\"icon\">): browsers ask for /favicon.ico")
        elif icon["status"] != 200:
            result.fail("favicon", f"the page's icon {icon['href']} answers HTTP {icon['status']}")

    def _check_width(self, page, result):
        """At narrow windows, wide content scrolls or wraps inside its box and the page never scrolls sideways."""
        try:
            for width in NARROW_VIEWPORTS:
                page.set_viewport_size({"width": width, "height": VIEWPORT["height"]})
                page.wait_for_timeout(150)  # the theme's layout settles on resize
                info = page.evaluate(_JS_WIDTH)
                if info["scroll_width"] > info["viewport"] + 1:
                    result.fail("width", f"at {width} px the page scrolls sideways "
                                         f"({info['scroll_width']} px wide for a {info['viewport']} px window)")
                if width == max(NARROW_VIEWPORTS) and info["scrolled_math"]:
                    widest = max(info["scrolled_math"])
                    result.warn("width", f"at {width} px {len(info['scrolled_math'])} equation(s) scroll inside their "
                                         f"box (the widest is {widest} px)")
                if info["count"]:
                    names = ", ".join(f"{o['what']} (to {o['right']} px)" for o in info["offenders"])
                    result.fail("width", f"at {width} px {info['count']} element(s) reach past the article's "
                                         f"edge at {info['edge']} px without a box that scrolls them: {names}")
        finally:
            page.set_viewport_size(VIEWPORT)
            page.wait_for_timeout(150)

    def _check_images(self, images, result):
        result.images = len(images)
        for img in images:
            label = img["attr_src"] or img["src"]
            if not (img["complete"] and img["natural_width"] > 0):
                result.fail("image", f"image did not load: {label[:200]}")
            if is_missing_alt(img["alt"], img["attr_src"]):
                result.fail("alt", f"image without alternative text: {label[:200]}")
            if img["in_animation"]:
                continue  # an animation player's frame: its alt text is the motion check's business
            if img["in_content"] and not (img["in_figure"] and img["caption"]):
                result.fail("caption", f"image without a figure caption: {label[:200]}")
            weak = None if is_missing_alt(img["alt"], img["attr_src"]) or not img["in_content"] else \
                weak_alt(img["alt"], img["caption"])
            if weak:
                result.fail("alt", f"{weak}: {label[:120]} (alt {img['alt'][:80]!r})")

    def _check_legibility(self, page, images, result, mode):
        for item in page.evaluate(_JS_IMAGE_SAMPLES, 10_000):
            label = images[item["index"]]["attr_src"] or item["src"]
            if "error" in item:
                result.fail("dark-mode", f"cannot read the pixels of {label[:200]} ({item['error'][:100]})")
                continue
            samples = np.frombuffer(base64.b64decode(item["samples"]), dtype=np.uint8).reshape(-1, 4)
            verdict = ink_legibility(samples, item["backdrop"])
            if not verdict["legible"]:
                result.fail("dark-mode", f"{mode} mode: {verdict['invisible']:.0%} of the ink of {label[:200]} "
                                         f"is invisible on its backdrop rgb{tuple(item['backdrop'])} "
                                         f"({verdict['transparent']:.0%} of the image is transparent)")

    def _check_views(self, page, iframes, result):
        handles = page.query_selector_all("iframe")
        for frame_info, handle in zip(iframes, handles):
            target = local_target(frame_info["src"], self.origin, self.html_dir)
            if target is None or not target[0].startswith(f"{INTERACTIVE_DIR}/"):
                continue
            result.interactive_views += 1
            self.embedded.add(target[0])
            label = target[0]
            if not (frame_info["title"] or "").strip():
                result.fail("view", f"3-D view {label} has no title (its accessible name)")
            # Its text alternative: a static figure of the same scene, with alt text, named by aria-describedby.
            fallbacks = [f for f in frame_info["fallback"] if f["found"] and not is_missing_alt(f["alt"], f["src"])]
            if not fallbacks:
                ids = ", ".join(f["id"] for f in frame_info["fallback"]) or "none"
                result.fail("view", f"3-D view {label} has no static fallback: aria-describedby must name a "
                                    f"figure of the same scene with alt text (named: {ids})")
            self._check_one_view(page, handle, label, result)
        if result.interactive_views > self.opt.max_views:
            result.warn("size", f"{result.interactive_views} interactive 3-D views on one page "
                                f"(more than {self.opt.max_views}: keep them to the pages that need them)")

    def _check_one_view(self, page, handle, label, result):
        handle.scroll_into_view_if_needed()  # a lazy iframe loads only near the viewport
        frame = handle.content_frame()
        if frame is None:
            result.fail("view", f"3-D view {label}: the iframe has no document")
            return
        self._check_view_canvas(page, frame, label, result)

    def _check_view_canvas(self, page, frame, label, result):
        """The view in `frame` (an iframe's document or a page's main frame) draws into its canvas."""
        try:
            frame.wait_for_load_state("load")
            frame.wait_for_selector("canvas", state="attached", timeout=self.opt.view_timeout * 1000)
        except Exception:
            result.fail("view", f"3-D view {label}: no canvas within {self.opt.view_timeout:g} s")
            return
        canvas = frame.locator("canvas").nth(max(frame.evaluate(_JS_LARGEST_CANVAS), 0))
        deadline = time.monotonic() + self.opt.view_timeout
        stats = None
        while True:
            with contextlib.suppress(Exception):
                shot = canvas.screenshot(timeout=5_000)
                stats = page.evaluate(_JS_PIXELS, base64.b64encode(shot).decode())
                if canvas_drawn(stats["pixels"], stats["dominant"]):
                    return
            if time.monotonic() > deadline:
                break
            time.sleep(0.5)
        detail = (f"{stats['colours']} colour(s), {stats['pixels'] - stats['dominant']} of {stats['pixels']} "
                  f"pixels off the dominant one" if stats else "no screenshot of the canvas")
        result.fail("view", f"3-D view {label} drew nothing within {self.opt.view_timeout:g} s ({detail})")

    def check_view_alone(self, rel):
        """Open the 3-D view `rel` (``interactive/NAME.html``) on its own and return its PageResult.

        Checks ``load``, ``console``, ``request`` and ``offline`` as for a page (every request that leaves
        127.0.0.1 is recorded and aborted), ``offline`` also for any element of its DOM whose ``src`` or
        ``href`` names another host (an icon link the browser may fetch later), and ``view``: it draws.
        """
        start = time.monotonic()
        result = PageResult(page=rel, url=f"{self.origin}/{rel}")
        self.current = result
        finished, failed_urls = [], set()
        self._inflight = set()
        page = self.context.new_page()
        page.set_default_timeout(self.opt.timeout * 1000)
        self._attach(page, result, finished, failed_urls)
        try:
            response = page.goto(result.url, wait_until="load")
            result.status = response.status if response else None
            if result.status != 200:
                result.fail("load", f"HTTP status {result.status}")
            else:
                result.interactive_views = 1
                self._check_view_canvas(page, page.main_frame, rel, result)
                self._wait_quiet(page)
                for ref in page.evaluate(_JS_EXTERNAL_REFS):
                    result.fail("offline", f"the view names a URL outside the book's server: {ref[:200]}")
        except Exception as exc:
            result.fail("load", f"check aborted: {type(exc).__name__}: {str(exc).splitlines()[0][:300]}")
        finally:
            for request in finished:
                with contextlib.suppress(Exception):
                    result.transfer_bytes += max(request.sizes()["responseBodySize"], 0)
            result.requests = len(finished)
            page.close()
            self.current = None
        result.seconds = round(time.monotonic() - start, 2)
        return result

    # After all pages -------------------------------------------------------------------------------------
    def anchors_of(self, rel):
        if rel not in self.ids:
            path = self.html_dir / rel
            self.ids[rel] = parse_static(path)[0] if path.is_file() else set()
        return self.ids[rel]

    def finish_links(self, results, redirects):
        """Check every page's links (after the walk, so that every target's DOM ids are known)."""
        for result in results:
            links = [href for href, _ in self.links.get(result.page, [])]
            result.links_checked, problems = check_links(links, self.origin, self.html_dir, self.anchors_of)
            for message in problems:
                result.fail("link", message)
        outside = []
        for stub, target in redirects.items():
            url = f"{self.origin}/{(PurePosixPath(stub).parent / target).as_posix()}".replace("/./", "/")
            _, problems = check_links([url], self.origin, self.html_dir, self.anchors_of)
            outside += [Problem("link", f"redirect {stub}: {m}") for m in problems]
        return outside


def _navigation_warnings(checker, pages, html_dir):
    """Orphan pages (in no navigation bar) and interactive exports that no page embeds."""
    in_nav = set()
    for page_links in checker.links.values():
        for href, nav in page_links:
            target = local_target(href, checker.origin, html_dir)
            if nav and target:
                in_nav.add(target[0])
    warnings = [Problem("navigation", f"{p} is not linked from any navigation bar") for p in pages
                if p not in in_nav and not p.startswith(f"{INTERACTIVE_DIR}/") and not p.startswith(SOURCE_DIR + "/")]
    views = Path(html_dir) / INTERACTIVE_DIR
    for path in sorted(views.glob("*.html")) if views.is_dir() else []:
        rel = path.relative_to(html_dir).as_posix()
        if rel not in checker.embedded:
            warnings.append(Problem("size", f"{rel} is not embedded by any page (dead weight in the build)"))
    return warnings


def run(html_dir, screenshots_dir, report_path, options, pages=None, log=print):
    """Check a built book and write the screenshots and the JSON report.

    Parameters
    ----------
    html_dir : path-like
        The built HTML folder.
    screenshots_dir : path-like
        Where NAME.png / NAME-dark.png go; its old ``*.png`` files are removed first.
    report_path : path-like
        The JSON report to write.
    options : argparse.Namespace
        Any of the command-line options (``chromium``, ``timeout``, ``view_timeout``, ``max_page_mb``,
        ``max_views``, ``max_shot_height``); those not given take their command-line defaults.
    pages : list of str, optional
        Pages to check instead of all those :func:`discover_pages` finds.
    log : callable
        Receives one progress line per page.

    Returns
    -------
    dict
        The report (also written to `report_path`); ``report["ok"]`` is False on any problem.
    """
    from playwright.sync_api import sync_playwright

    html_dir, screenshots_dir, report_path = Path(html_dir), Path(screenshots_dir), Path(report_path)
    options = argparse.Namespace(**{**vars(parse_args([])), **vars(options)})  # defaults for what is not given
    found, redirects = discover_pages(html_dir)
    # Every interactive view is also opened on its own, after the pages (a reader may open it in a tab).
    pages = found + discover_views(html_dir) if pages is None else list(pages)
    found = found + discover_views(html_dir)
    screenshots_dir.mkdir(parents=True, exist_ok=True)
    for old in screenshots_dir.glob("*.png"):
        old.unlink()
    start = time.monotonic()
    profile = tempfile.mkdtemp(prefix="camtheory-chromium-")
    try:
        with serve(html_dir) as origin, sync_playwright() as pw:
            context = pw.chromium.launch_persistent_context(
                profile, executable_path=options.chromium, headless=True, args=list(CHROMIUM_FLAGS),
                viewport=VIEWPORT, reduced_motion="reduce", service_workers="block", accept_downloads=False)
            try:
                version = f"Chromium {context.browser.version}" if context.browser else "Chromium"
                checker = BookChecker(html_dir, screenshots_dir, origin, context, options)
                results = []
                for rel in pages:
                    view = rel.startswith(f"{INTERACTIVE_DIR}/")
                    result = checker.check_view_alone(rel) if view else checker.check_page(rel)
                    results.append(result)
                    log(f"  {rel}{' (view, alone)' if view else ''}: {format_bytes(result.transfer_bytes)}, "
                        f"{len(result.problems)} problem(s), {result.seconds:.1f} s")
                outside = checker.finish_links(results, redirects)
                # A request that left while no page was being checked fails the run all the same.
                outside += [Problem("offline", f"request outside the book's server between pages: {url[:200]}")
                            for page, url in checker.external if page == "?"]
                warnings = _navigation_warnings(checker, pages, html_dir) if pages == found else []
            finally:
                context.close()
    finally:
        shutil.rmtree(profile, ignore_errors=True)
    report = {
        "html_dir": str(html_dir), "chromium": version, "seconds": round(time.monotonic() - start, 1),
        "screenshots_dir": str(screenshots_dir), "report": str(report_path),
        "redirects": redirects, "external_requests": [{"page": p, "url": u} for p, u in checker.external],
        "pages": [asdict(r) for r in results],
        "warnings": [asdict(w) for w in warnings],
        "problems_outside_pages": [asdict(p) for p in outside],
    }
    report["problems"] = sum(len(p["problems"]) for p in report["pages"]) + len(outside)
    report["ok"] = report["problems"] == 0
    a11y_path = report_path.with_name("a11y-report.json")
    report["a11y_report"] = str(a11y_path)
    report_path.parent.mkdir(parents=True, exist_ok=True)
    report_path.write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    a11y_path.write_text(json.dumps(accessibility_summary(report), indent=2) + "\n", encoding="utf-8")
    return report


def parse_args(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("html_dir", nargs="?", default="_build/html", help="built HTML folder (default _build/html)")
    parser.add_argument("--screenshots", help="screenshot folder (default HTML_DIR/../screenshots)")
    parser.add_argument("--report", help="JSON report (default HTML_DIR/../browser-report.json)")
    parser.add_argument("--chromium", default=CHROMIUM, help=f"Chromium executable (default {CHROMIUM})")
    parser.add_argument("--page", action="append", dest="pages", help="check only this page (repeatable)")
    parser.add_argument("--timeout", type=float, default=30.0, help="seconds for a page to load (default 30)")
    parser.add_argument("--view-timeout", type=float, default=20.0,
                        help="seconds for a 3-D view to draw (default 20)")
    parser.add_argument("--max-page-mb", type=float, default=10.0,
                        help="transfer size budget of one page in MiB (default 10)")
    parser.add_argument("--max-shot-height", type=int, default=12000,
                        help="cut full-page screenshots at this many CSS pixels (default 12000)")
    parser.add_argument("--axe", type=Path, default=AXE_SCRIPT,
                        help=f"axe-core script to inject (default: the pinned copy, {AXE_INSTALL_HINT})")
    parser.add_argument("--math-sample", type=int, default=12,
                        help="equations per page whose assistive MathML is compared with the TeX (default 12)")
    parser.add_argument("--max-frame-tabs", type=int, default=40,
                        help="Tab presses inside one frame before it counts as a keyboard trap (default 40)")
    parser.add_argument("--motion-wait", type=float, default=1.2,
                        help="seconds to watch an animation for frames changing by themselves (default 1.2)")
    parser.add_argument("--max-views", type=int, default=3,
                        help="warn above this many 3-D views on one page (default 3)")
    return parser.parse_args(argv)


def main(argv=None):
    args = parse_args(argv)
    html_dir = Path(args.html_dir)
    if not (html_dir / "index.html").is_file() and not any(html_dir.glob("*.html")):
        print(f"browser_check: no built book in {html_dir} (run `make book` first)", file=sys.stderr)
        return 2
    if not Path(args.chromium).is_file():
        print(f"browser_check: no Chromium at {args.chromium} (apt-get install chromium)", file=sys.stderr)
        return 2
    if not Path(args.axe).is_file():
        print(f"browser_check: no axe-core at {args.axe} (run `{AXE_INSTALL_HINT}`)", file=sys.stderr)
        return 2
    screenshots = Path(args.screenshots) if args.screenshots else html_dir.parent / "screenshots"
    report_path = Path(args.report) if args.report else html_dir.parent / "browser-report.json"
    print(f"browser_check: {html_dir} in {args.chromium}", flush=True)
    report = run(html_dir, screenshots, report_path, args, pages=args.pages,
                 log=lambda line: print(line, flush=True))
    sys.stdout.write(format_summary(report))
    return 0 if report["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
