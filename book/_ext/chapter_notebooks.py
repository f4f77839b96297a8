"""Every chapter as a Jupyter notebook to download (issue 25, item 6).

When a build starts, each chapter's MyST source (``book/NN_name.md``) is converted with jupytext into
``book/_notebooks/NN_name.ipynb``: the same markdown and code cells, not executed, with a first cell that says
how to run it. The chapter links it with ``{download}`` (the line :data:`DOWNLOAD_LINE`, on every chapter page), so Sphinx copies
it into the built book like any download. The notebook names its chapter in ``metadata.camtheory.chapter``,
which the browser check reads to tell a chapter's notebook from a broken download.
"""

import re
from pathlib import Path

#: The chapters: book/NN_*.md.
CHAPTER = re.compile(r"^\d\d_[a-z_]+\.md$")
#: Where the notebooks are written, relative to the book's source folder.
OUT_DIR = "_notebooks"
#: The line on each chapter page that offers its notebook (the chapter's stem in place of {stem}).
DOWNLOAD_LINE = ("{{download}}`Download this page as a notebook <_notebooks/{stem}.ipynb>`: put it in the "
                 "`exercises` folder of a clone of the project and open it with `make lab`, whose environment has "
                 "every package it imports.")
#: The first cell of every chapter notebook.
RUN_CELL = ("*This notebook is a chapter of the camtheory book, converted from its source page. To run it, put it "
            "in the `exercises` folder of a clone of the project, run `make lab` at the top of the clone (it "
            "installs the pinned environment first and opens JupyterLab on that folder), open it and Run All. "
            "Cross-references such as "
            "{eq}`eq-1` are the book's own markup: the built book shows them as links.*")


def chapters(book_dir):
    """The chapter sources of the book, in order."""
    return sorted(p for p in Path(book_dir).iterdir() if CHAPTER.match(p.name))


def chapter_notebook(source):
    """The notebook of one chapter source, as an nbformat node (not executed)."""
    import jupytext
    import nbformat

    nb = jupytext.read(source, fmt="md:myst")
    nb.cells.insert(0, nbformat.v4.new_markdown_cell(RUN_CELL))
    nb.metadata.pop("jupytext", None)
    nb.metadata["camtheory"] = {"chapter": Path(source).stem}
    nb.metadata.setdefault("kernelspec", {"display_name": "Python 3", "language": "python", "name": "python3"})
    for k, cell in enumerate(nb.cells):  # fixed ids: the same source gives the same file
        cell["id"] = f"{Path(source).stem}-{k}"
    nbformat.validate(nb)
    return nb


def write_notebooks(book_dir):
    """Write every chapter's notebook into ``book_dir/_notebooks``; returns the paths written."""
    import nbformat

    out = Path(book_dir) / OUT_DIR
    out.mkdir(exist_ok=True)
    written = []
    for source in chapters(book_dir):
        target = out / f"{source.stem}.ipynb"
        text = nbformat.writes(chapter_notebook(source))
        if not target.is_file() or target.read_text(encoding="utf-8") != text:
            target.write_text(text, encoding="utf-8")  # unchanged files keep their time: no re-copy
        written.append(target)
    return written


def _builder_inited(app):
    write_notebooks(Path(app.srcdir) / "book")


def setup(app):
    app.connect("builder-inited", _builder_inited)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
