"""Notebooks: instructor sources, generated student versions, and code extraction.

An instructor source is a jupytext MyST-markdown file (``exercises/src/*.md``).
Inside a code cell, the reference solution sits between two marker lines::

    def thin_lens_image_distance(f, zo):
        \"\"\"...\"\"\"
        ### BEGIN SOLUTION
        return f * zo / (zo - f)
        ### END SOLUTION

The student version replaces each region by one line,
``raise NotImplementedError(...)``, indented like the BEGIN marker; the
solution version just drops the marker lines. Both are plain ``.ipynb``
notebooks written deterministically (no outputs, fixed cell ids), so a
committed student notebook can be compared byte for byte with a fresh build.

Cells tagged ``skip-grading`` (the "check your work" cell) are left out when
a submission is graded; reading submissions is :mod:`camtheory.grading.intake`'s job.
"""

import re
from pathlib import Path

BEGIN = "### BEGIN SOLUTION"
END = "### END SOLUTION"
SKIP_TAG = "skip-grading"

_DEF = re.compile(r"^(\s*)def\s+([A-Za-z_][A-Za-z0-9_]*)\s*\(")


class NotebookError(ValueError):
    """A notebook or an instructor source cannot be used."""


def _formats():
    """(jupytext, nbformat): the grader's notebook libraries, the ``grading`` extra of the package."""
    try:
        import jupytext
        import nbformat
    except ImportError as exc:
        raise NotebookError(f"building notebooks needs jupytext and nbformat, got no module {exc.name!r}: "
                            f"pip install 'camtheory[grading]'") from None
    return jupytext, nbformat


# ---------------------------------------------------------------------------------------------
# Instructor source -> student / solution notebooks
# ---------------------------------------------------------------------------------------------


def _enclosing_function(lines, index, indent):
    """Name of the nearest ``def`` above line `index` that is less indented than `indent`."""
    for line in reversed(lines[:index]):
        m = _DEF.match(line)
        if m and len(m.group(1)) < indent:
            return m.group(2)
    return None


def transform_code(source, variant, where="cell"):
    """Apply the solution markers of one code cell.

    Parameters
    ----------
    source : str
        Cell source.
    variant : {"student", "solution"}
        ``"student"`` replaces each marked region by a NotImplementedError
        stub; ``"solution"`` keeps the code and drops the marker lines.
    where : str
        Location used in error messages.

    Returns
    -------
    str
        The transformed source.

    Raises
    ------
    NotebookError
        If markers are unbalanced or nested.
    """
    if variant not in ("student", "solution"):
        raise ValueError(f"variant must be 'student' or 'solution', got {variant!r}")
    lines = source.split("\n")
    out = []
    begin_at = None
    for i, line in enumerate(lines):
        marker = line.strip()
        if marker == BEGIN:
            if begin_at is not None:
                raise NotebookError(f"{where}, line {i + 1}: {BEGIN} inside another solution region")
            begin_at = i
            indent = len(line) - len(line.lstrip())
            if variant == "student":
                name = _enclosing_function(lines, i, indent)
                what = f"{name}: " if name else ""
                out.append(" " * indent + f'raise NotImplementedError("{what}write your solution here")')
            continue
        if marker == END:
            if begin_at is None:
                raise NotebookError(f"{where}, line {i + 1}: {END} without {BEGIN}")
            begin_at = None
            continue
        if begin_at is None or variant == "solution":
            out.append(line)
    if begin_at is not None:
        raise NotebookError(f"{where}, line {begin_at + 1}: {BEGIN} is never closed")
    return "\n".join(out)


def _cell_id(exercise, index):
    return f"{exercise}-{index:02d}"[-64:]


#: Where hints link the book when the course names no book_url: the build beside the exercises folder.
LOCAL_BOOK = "../_build/html"


def build_notebook(source_path, variant="student", book_url=""):
    """Build the student or solution notebook of an instructor source.

    Parameters
    ----------
    source_path : str or Path
        A jupytext MyST-markdown file, ``<exercise>.md``.
    variant : {"student", "solution"}
    book_url : str
        Replaces ``{{ book }}`` in markdown cells (links of the hints to the
        book's sections); empty: the locally built book, ``../_build/html``.

    Returns
    -------
    nbformat.NotebookNode
        A version-4 notebook without outputs whose metadata names the
        exercise (``metadata["camtheory"]["exercise"]``).
    """
    jupytext, nbformat = _formats()
    source_path = Path(source_path)
    exercise = source_path.stem
    src = jupytext.read(source_path)
    nb = nbformat.v4.new_notebook()
    nb.metadata = {
        "camtheory": {
            "exercise": exercise,
            "variant": variant,
            "generated_from": f"src/{source_path.name}",
        },
        "kernelspec": {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"},
        "language_info": {"name": "python"},
    }
    for i, cell in enumerate(src.cells):
        metadata = {}
        tags = list(cell.get("metadata", {}).get("tags", []))
        if tags:
            metadata["tags"] = tags
        if cell.cell_type == "code":
            text = transform_code(cell.source, variant, where=f"{source_path.name}, cell {i}")
            new = nbformat.v4.new_code_cell(text, metadata=metadata)
        elif cell.cell_type == "markdown":
            text = cell.source.replace("{{ book }}", (book_url or LOCAL_BOOK).rstrip("/"))
            new = nbformat.v4.new_markdown_cell(text, metadata=metadata)
        else:
            new = nbformat.v4.new_raw_cell(cell.source, metadata=metadata)
        new["id"] = _cell_id(exercise, i)
        nb.cells.append(new)
    return nb


def notebook_text(nb):
    """Deterministic JSON text of a notebook, as committed."""
    _, nbformat = _formats()
    return nbformat.writes(nb, version=4) + "\n"
