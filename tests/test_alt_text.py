"""Alt text that says something (issue 18): every image of the book's sources and of the exercise notebooks.

An alt text must be at least a sentence (``MIN_ALT_WORDS`` words) and must not only repeat the first words of its
figure's caption (``browser_check.weak_alt``; the browser check applies the same rule to the built pages). The
sources are read as they are written:

* book pages (MyST notebooks, ``book/*.md``): the ``mystnb.image.alt`` and ``mystnb.figure.caption`` of a code
  cell's metadata (for an animation, the ``alt=`` given to ``figures.animation_html`` in the cell), ``{figure}`` / ``{image}`` directives with ``:alt:``, Markdown images ``![alt](src)`` and HTML
  ``<img alt=...>``;
* exercise notebooks (``exercises/*.ipynb``): the same in Markdown cells, and every image output of a code cell,
  whose alt text must be in the cell's ``mystnb.image.alt`` metadata (the notebooks have no images today; the
  rule is ready for the first one).
"""

import importlib.util
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("browser_check", ROOT / "scripts" / "browser_check.py")
bc = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(bc)

_MD_IMAGE = re.compile(r"!\[([^\]]*)\]\(([^)\s]+)[^)]*\)")
_HTML_IMG = re.compile(r"<img\b[^>]*>", re.IGNORECASE)
_HTML_ALT = re.compile(r"""\balt\s*=\s*(?:"([^"]*)"|'([^']*)')""", re.IGNORECASE)
_DIRECTIVE = re.compile(r"^(```+|:::+)\{(figure|image)\}\s*(\S*)\s*\n(.*?)^\1\s*$", re.MULTILINE | re.DOTALL)
_OPTION = re.compile(r"^:(\w+):\s*(.*)$", re.MULTILINE)


def _markdown_images(text, where):
    """(where, alt, caption) of the images written in Markdown text (caption None: none is attached)."""
    found = []
    for match in _DIRECTIVE.finditer(text):
        body = match.group(4)
        options = dict(_OPTION.findall(body))
        caption = _OPTION.sub("", body).strip() if match.group(2) == "figure" else None
        found.append((f"{where}: {{{match.group(2)}}} {match.group(3)}", options.get("alt"), caption))
    text = _DIRECTIVE.sub("", text)
    for match in _MD_IMAGE.finditer(text):
        found.append((f"{where}: ![...]({match.group(2)})", match.group(1), None))
    for tag in _HTML_IMG.findall(text):
        alt = _HTML_ALT.search(tag)
        found.append((f"{where}: {tag[:60]}", (alt.group(1) if alt.group(1) is not None else alt.group(2))
                      if alt else None, None))
    return found


def _cell_images(cells, where, outputs=False):
    """(where, alt, caption) of every image of a list of notebook cells (nbformat dicts)."""
    found = []
    for number, cell in enumerate(cells, 1):
        source = cell["source"] if isinstance(cell["source"], str) else "".join(cell["source"])
        here = f"{where} cell {number}"
        if cell["cell_type"] == "markdown":
            found += _markdown_images(source, here)
            continue
        if cell["cell_type"] != "code":
            continue
        meta = cell.get("metadata", {}).get("mystnb", {}) or {}
        image, figure = meta.get("image", {}) or {}, meta.get("figure", {}) or {}
        shows = outputs and any(key.startswith("image/") for out in cell.get("outputs", [])
                                for key in out.get("data", {}))
        if image or figure or shows:
            alt = image.get("alt")
            if alt is None and "animation_html(" in source:
                alt = _animation_alt(source)  # an animation's alt goes to the player's frames
            found.append((here, alt, figure.get("caption")))
    return found


def _animation_alt(source):
    """The ``alt=`` argument of the ``animation_html(...)`` call in a code cell, or None."""
    import ast

    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Call) and getattr(node.func, "attr", getattr(node.func, "id", None)) == "animation_html":
            for kw in node.keywords:
                if kw.arg == "alt" and isinstance(kw.value, ast.Constant) and isinstance(kw.value.value, str):
                    return kw.value.value
    return None


def images_of(path):
    """(where, alt, caption) of every image in a book page (``.md``, MyST notebook) or a notebook (``.ipynb``)."""
    path = Path(path)
    if path.suffix == ".ipynb":
        return _cell_images(json.loads(path.read_text(encoding="utf-8"))["cells"], path.name, outputs=True)
    import jupytext

    notebook = jupytext.read(path)
    return _cell_images(notebook.cells, path.name)


def alt_problems(path):
    """Messages for every image of `path` whose alt text is missing or says too little."""
    problems = []
    for where, alt, caption in images_of(path):
        if alt is None or not alt.strip():
            problems.append(f"{where}: no alt text")
        elif (reason := bc.weak_alt(alt, caption)):
            problems.append(f"{where}: {reason} ({alt[:60]!r})")
    return problems


BOOK_PAGES = sorted((ROOT / "book").glob("*.md"))
NOTEBOOKS = sorted((ROOT / "exercises").glob("*.ipynb"))


@pytest.mark.parametrize("path", BOOK_PAGES + NOTEBOOKS, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_every_image_has_alt_text_that_says_what_it_shows(path):
    assert alt_problems(path) == []


def test_the_sources_are_found_and_the_figures_counted():
    assert len(BOOK_PAGES) >= 10 and len(NOTEBOOKS) >= 7
    figures = sum(len(images_of(p)) for p in BOOK_PAGES)
    assert figures >= 30  # every figure of the chapters is seen by the reader above


@pytest.mark.parametrize(("alt", "caption", "weak"), [
    ("A figure.", "A figure of the pinhole camera.", True),  # shorter than a sentence
    ("Three panels", None, True),
    ("One bundle of rays, two image planes", "One bundle of rays, two image planes. Each corner ...", True),
    ("one bundle of RAYS; two image-planes.", "One bundle of rays, two image planes. Each corner ...", True),
    ("The four frames in one scene, seen from behind.", "The four frames in one scene, seen from behind.", True),
    ("Three panels: a green F, an orange F turned by half a turn, a blue upright F.",
     "The object (left) and its images on the physical and virtual planes.", False),
    ("One bundle of rays crosses two square planes on either side of a pinhole.",
     "One bundle of rays, two image planes.", False),
])
def test_weak_alt_rejects_short_alts_and_caption_openings(alt, caption, weak):
    assert (bc.weak_alt(alt, caption) is not None) is weak


def test_the_scanner_finds_planted_defects_in_a_page_and_a_notebook(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("""---
jupytext:
  text_representation: {extension: .md, format_name: myst}
kernelspec: {display_name: Python 3, language: python, name: python3}
---
# A page

![](plain.png) and <img src="x.png" alt="Tiny."> and ![A grey ray through four blue dots on a line.](ok.png)

```{figure} pic.png
:alt: A dot
:name: fig-pic

A dot on a line.
```

```{code-cell} ipython3
---
mystnb:
  figure:
    caption: The same box through the baseline camera and five others.
  image:
    alt: The same box through the baseline camera
---
draw()
```

```{code-cell} ipython3
---
mystnb:
  figure:
    caption: A box stretching in depth.
---
figures.animation_html(figures.approximations.weak_error_animation(), alt="Moving.")
```

```{code-cell} ipython3
---
mystnb:
  figure:
    caption: A box stretching in depth.
---
figures.animation_html(
    figures.approximations.weak_error_animation(),
    alt=("Animation of a blue box drawing pulling away from an orange dashed square "
         "as the box stretches in depth."),
)
```
""", encoding="utf-8")
    problems = alt_problems(page)
    assert len(problems) == 5, problems
    assert any("'Moving.'" in p and "shorter than a sentence" in p for p in problems)
    assert any("plain.png" in p and "no alt text" in p for p in problems)
    assert any("x.png" in p and "shorter than a sentence" in p for p in problems)
    assert any("{figure} pic.png" in p for p in problems)
    assert any("cell" in p and "first words of the caption" in p for p in problems)

    notebook = tmp_path / "ex.ipynb"
    cells = [
        {"cell_type": "markdown", "metadata": {}, "source": ["Look: ![a plot](plot.png)"]},
        {"cell_type": "code", "metadata": {}, "execution_count": 1, "source": "plot()",
         "outputs": [{"output_type": "display_data", "metadata": {}, "data": {"image/png": "iVBORw0KGgo="}}]},
        {"cell_type": "code", "metadata": {"mystnb": {"image": {"alt": "A rising line from the origin to "
                                                                        "the top right corner."}}},
         "execution_count": 2, "source": "plot()",
         "outputs": [{"output_type": "display_data", "metadata": {}, "data": {"image/png": "iVBORw0KGgo="}}]},
        {"cell_type": "code", "metadata": {}, "execution_count": 3, "source": "1 + 1",
         "outputs": [{"output_type": "execute_result", "metadata": {}, "execution_count": 3,
                      "data": {"text/plain": "2"}}]},
    ]
    notebook.write_text(json.dumps({"cells": cells, "metadata": {}, "nbformat": 4, "nbformat_minor": 5}),
                        encoding="utf-8")
    problems = alt_problems(notebook)
    assert len(problems) == 2, problems
    assert any("cell 1" in p and "shorter than a sentence" in p for p in problems)
    assert any("cell 2" in p and "no alt text" in p for p in problems)
