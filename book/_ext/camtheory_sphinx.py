"""Small Sphinx fixes for the book: every page loads without a console error and meets WCAG 2.1 AA.

Loading
- Sphinx 7.4 adds some inline scripts to a page twice (once under the filename None and
  once under ''), so sphinx-thebe's ``const THEBE_JS_URL`` is declared twice and throws.
- The pydata theme logs "invalid theme mode" on a first visit unless a default mode is set.

Accessibility (issue 18; checked by axe-core in scripts/browser_check.py, in light and dark mode)
- ``book/_templates`` overrides two theme components: the search button (its aria-label "Search" hid the
  visible "Ctrl+K") and the colour-mode button (its icons' titles counted as visible text); see the files.
- ``book/_static/camtheory-a11y.css``: link colours with a contrast of at least 4.5:1 on the tinted
  backgrounds of admonitions and exercises, a visible keyboard focus ring on every control, math that a
  keyboard user can reach, and the static fallback of each interactive 3-D view.
- The page body is rewritten in three places (see :data:`BODY_FIXES`): myst-nb's "Show code cell source"
  toggles carry an aria-label that hides their visible text; the bibliography's entries carry the deprecated
  role ``doc-biblioentry`` inside a ``role="list"`` that then has no list items.
- MathJax's assistive MathML is switched on explicitly (:data:`MATHJAX_A11Y`), so every equation carries a
  hidden MathML copy that screen readers speak (served from the book's own ``_static/mathjax``).

Parallel build (``make book`` reads the pages in parallel, scripts/build_book.py)
- sphinx.ext.viewcode remembers a module a page looked up even when none of the page's objects is defined
  there (``camtheory.images`` re-exports what its submodules define). A serial build forgets such a module
  when it reads the next page; a parallel build does not, and would write a source page nothing links to.
  :func:`drop_unlinked_sources` forgets them after every build, serial or parallel, so both write the same
  pages.
"""

import re
from pathlib import Path

BOOK = Path(__file__).resolve().parents[1]

#: (pattern, replacement, why) applied to the HTML body of every page.
BODY_FIXES = (
    (re.compile(r'<summary aria-label="Toggle hidden content">'), "<summary>",
     "the name of a toggle must contain its visible text (WCAG 2.5.3)"),
    (re.compile(r'(<div class="citation"[^>]*?) role="doc-biblioentry"'), r'\1 role="listitem"',
     "doc-biblioentry is deprecated, and a role=list needs listitem children (WCAG 1.3.1)"),
)

#: MathJax 3 options merged into ``mathjax3_config``: the assistive-MathML extension, always on (the
#: menu's setting is also its default, but a reader's stored menu choice could otherwise turn it off).
MATHJAX_A11Y = {
    "loader": {"load": ["a11y/assistive-mml"]},
    "options": {"enableAssistiveMml": True, "menuOptions": {"settings": {"assistiveMml": True}}},
}


def _drop_repeated_scripts(app, pagename, templatename, context, doctree):
    seen, unique = set(), []
    for js in context.get("script_files", []):
        key = (js.filename or "", js.priority, tuple(sorted(js.attributes.items())))
        if key not in seen:
            seen.add(key)
            unique.append(js)
    context["script_files"][:] = unique


def fix_body(body):
    """Apply :data:`BODY_FIXES` to the HTML of a page body; returns the new HTML."""
    for pattern, replacement, _why in BODY_FIXES:
        body = pattern.sub(replacement, body)
    return body


def _fix_body(app, pagename, templatename, context, doctree):
    if "body" in context:
        context["body"] = fix_body(context["body"])


#: The sidebar's chevron that opens a chapter's pages: a <summary> that holds only an icon (axe summary-name).
TOGGLE = '<summary><span class="toctree-toggle" role="presentation">'
NAMED_TOGGLE = '<summary aria-label="Show or hide the pages of this chapter"><span class="toctree-toggle" role="presentation">'


def name_toggles(html):
    """Give every sidebar toggle of `html` a name that screen readers announce; returns the new HTML."""
    return html.replace(TOGGLE, NAMED_TOGGLE)


def _name_sidebar_toggles(app, pagename, templatename, context, doctree):
    generate = context.get("generate_toctree_html")
    if generate is None or getattr(generate, "_camtheory_named", False):
        return

    def named(*args, **kwargs):
        return name_toggles(str(generate(*args, **kwargs)))

    named._camtheory_named = True
    context["generate_toctree_html"] = named


def _merge(base, extra):
    """Deep-merge dict `extra` into dict `base` (lists are extended without duplicates)."""
    for key, value in extra.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            _merge(base[key], value)
        elif isinstance(value, list) and isinstance(base.get(key), list):
            base[key] += [v for v in value if v not in base[key]]
        else:
            base.setdefault(key, value)
    return base


def _configure(app, config):
    config.html_context.setdefault("default_mode", "auto")
    templates = str(BOOK / "_templates")
    if templates not in config.templates_path:
        config.templates_path.insert(0, templates)
    static = str(BOOK / "_static")
    if static not in config.html_static_path:
        config.html_static_path.append(static)
    config.mathjax3_config = _merge(dict(config.mathjax3_config or {}), MATHJAX_A11Y)


def drop_unlinked_sources(modules):
    """Forget viewcode's modules that no documented object links to (in place).

    Parameters
    ----------
    modules : dict of str to tuple or False
        sphinx.ext.viewcode's ``env._viewcode_modules``: module name -> ``(code, tags, used, refname)``, or
        False for a module it could not analyse; ``used`` maps each linked object to the page documenting it.

    Returns
    -------
    list of str
        The names forgotten, sorted.
    """
    unlinked = sorted(name for name, entry in modules.items() if entry and not entry[2])
    for name in unlinked:
        del modules[name]
    return unlinked


def _drop_unlinked_sources(app, env):
    drop_unlinked_sources(getattr(env, "_viewcode_modules", {}))
    return []  # no page needs re-reading


def setup(app):
    app.connect("config-inited", _configure)
    app.connect("html-page-context", _drop_repeated_scripts, priority=900)
    app.connect("html-page-context", _fix_body, priority=901)
    app.connect("html-page-context", _name_sidebar_toggles, priority=902)
    # env-updated runs in the main process once every page is read (and the parallel readers are merged)
    app.connect("env-updated", _drop_unlinked_sources)
    app.add_css_file("camtheory-a11y.css", priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
