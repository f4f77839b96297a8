"""The book's interactive 3-D views: written into the book being built, and none missing from the build.

- At ``config-inited`` the folder for the views, the ``interactive`` folder of the first
  ``html_extra_path`` entry (``book/_generated/interactive``), is put in
  ``$CAMTHEORY_INTERACTIVE_DIR``. The kernels that execute the chapters inherit it, and
  ``camtheory.figures`` writes every view there: into this book, wherever camtheory itself is
  installed from.
- At ``build-finished`` every ``<iframe src=...>`` of the HTML output that points into the build
  must name a file that exists. A missing one is a warning, so that ``-W`` fails the build instead
  of publishing a page whose view answers 404.
- Then every view in the build that no page embeds or links to is deleted, from the build and from the
  views folder: a chapter that stops drawing a view leaves no stale copy behind (a reader could still open it
  by its address, and nothing would check it against the book).
"""

import os
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

from sphinx.util import logging

from camtheory.figures import INTERACTIVE_DIR_ENV

logger = logging.getLogger(__name__)

#: Sub-folder of the html_extra_path entry (and so of the built site) that holds the views.
VIEWS = "interactive"


def views_dir(confdir, html_extra_path):
    """The folder the chapters write their views to, or None when nothing is copied into the build."""
    if not html_extra_path:
        return None
    return (Path(confdir) / html_extra_path[0] / VIEWS).resolve()


class _IframeSources(HTMLParser):
    def __init__(self):
        super().__init__()
        self.sources, self.links = [], []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "iframe" and attrs.get("src"):
            self.sources.append(attrs["src"])
        elif tag == "a" and attrs.get("href"):
            self.links.append(attrs["href"])


def iframe_sources(html):
    """The ``src`` of every iframe of an HTML text, in order."""
    parser = _IframeSources()
    parser.feed(html)
    return parser.sources


def page_urls(outdir):
    """``(page, iframe sources, link targets)`` of every HTML file under `outdir`, sorted, each read once."""
    scanned = []
    for page in sorted(Path(outdir).rglob("*.html")):
        parser = _IframeSources()
        parser.feed(page.read_text(encoding="utf-8", errors="replace"))
        scanned.append((page, parser.sources, parser.links))
    return scanned


def _local_target(outdir, page, url):
    """The file inside the build that `url` (found on `page`) names, or None for another host or no path."""
    parts = urlsplit(url)
    if parts.scheme or parts.netloc or not parts.path:
        return None
    path = unquote(parts.path)
    return (outdir / path.lstrip("/") if path.startswith("/") else page.parent / path).resolve()


def unreferenced_views(outdir, pages=None):
    """The views in the build's ``interactive`` folder that no page (outside that folder) embeds or links to.

    `pages` is :func:`page_urls` of `outdir`, when the caller has it already.
    """
    outdir = Path(outdir)
    views = outdir / VIEWS
    used = set()
    for page, sources, links in page_urls(outdir) if pages is None else pages:
        if page.parent != views:
            used.update(_local_target(outdir, page, url) for url in sources + links)
    return sorted(view for view in views.glob("*.html") if view.resolve() not in used)


def missing_iframe_targets(outdir, pages=None):
    """``(page, src)`` for every iframe of the HTML files under `outdir` whose target file is missing.

    Only targets inside the build are checked: a ``src`` with a scheme or a host
    (``https://...``, ``//host/...``) is not the build's to serve. `pages` is :func:`page_urls` of
    `outdir`, when the caller has it already.
    """
    outdir = Path(outdir)
    missing = []
    for page, sources, _links in page_urls(outdir) if pages is None else pages:
        for src in sources:
            target = _local_target(outdir, page, src)
            if target is not None and not target.is_file():
                missing.append((page.relative_to(outdir).as_posix(), src))
    return missing


def _name_views_dir(app, config):
    folder = views_dir(app.confdir, config.html_extra_path)
    if folder is None:
        logger.warning("html_extra_path is empty: the interactive views would not be copied into the build",
                       type="camtheory", subtype="interactive")
        return
    folder.mkdir(parents=True, exist_ok=True)
    os.environ[INTERACTIVE_DIR_ENV] = str(folder)


def _check_iframes(app, exception):
    if exception is not None or app.builder.format != "html":
        return
    pages = page_urls(app.outdir)  # every page parsed once, for both checks
    for page, src in missing_iframe_targets(app.outdir, pages):
        logger.warning(f"{page}: the iframe's target {src!r} is not in the build (the interactive view was not "
                       f"written to ${INTERACTIVE_DIR_ENV})", type="camtheory", subtype="iframe")
    source = views_dir(app.confdir, app.config.html_extra_path)
    for view in unreferenced_views(app.outdir, pages):
        logger.info(f"interactive view {view.name}: no page embeds it any more; deleted")
        view.unlink()
        if source is not None:
            (source / view.name).unlink(missing_ok=True)


def setup(app):
    app.connect("config-inited", _name_views_dir)
    app.connect("build-finished", _check_iframes)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
