"""One equation numbering: the notes' own numbers on the notes' equations (issue 14, item 7).

An equation labelled ``eq-N`` (N a whole number) is equation N of the source notes; it is shown, and referred
to by ``{eq}``, as ``(N)``, the number the captions and the text use ("eq. 17"). Every other numbered equation
is the book's own and is numbered ``(chapter.k)``, k counting only the book's own equations of that chapter, so
the two kinds never share a number (on a page outside the chapters, such as the conventions, the page's initial
stands for the chapter: (C.1)). Sphinx numbers displayed math like figures (``math_numfig``), in
``env.toc_fignumbers``, when it emits ``env-get-updated`` (the toctree collector's handler); the numbers are
rewritten by a later handler of that event, and both the equation's label and every reference to it are read
from that table when the pages are written.
"""

import re

NOTES_LABEL = re.compile(r"^equation-eq-(\d+)$")


def notes_numbering(numbers, page="page"):
    """Renumber one page's displayed equations.

    Parameters
    ----------
    numbers : dict of str to tuple of int
        Sphinx's numbers of the page's equations, node id -> (section numbers..., counter), in page order.
    page : str
        The page's name: on a page outside the numbered chapters its first letter, upper case, stands for the
        chapter, so that its equations (C.1), (C.2), ... cannot be taken for the notes' (1), (2), ...

    Returns
    -------
    dict of str to tuple
        ``equation-eq-N`` -> (N,); any other id -> (chapter, k), k = 1, 2, ... over the page's other equations.
    """
    out, counter = {}, {}
    letter = (page.rsplit("/", 1)[-1].lstrip("0123456789_") or "x")[0].upper()
    for node_id, number in numbers.items():
        m = NOTES_LABEL.match(node_id)
        if m:
            out[node_id] = (int(m.group(1)),)
            continue
        chapter = tuple(number[:1]) if len(number) > 1 else (letter,)
        counter[chapter] = counter.get(chapter, 0) + 1
        out[node_id] = (*chapter, counter[chapter])
    return out


def _renumber(app, env):
    for docname, figtypes in env.toc_fignumbers.items():
        if "displaymath" in figtypes:
            figtypes["displaymath"] = notes_numbering(figtypes["displaymath"], docname)
    return []  # no document needs re-reading


def setup(app):
    # after the toctree collector (priority 500), which assigns the numbers
    app.connect("env-get-updated", _renumber, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
