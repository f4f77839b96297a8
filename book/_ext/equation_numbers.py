"""One equation numbering: every displayed equation of a chapter is (chapter.k) (issue 25, item 2).

The book numbers its equations by chapter, (4.1), (4.2), ..., counting every numbered display of the chapter in
order, whatever its label; on a page outside the chapters, such as the conventions, the page's initial stands for
the chapter: (C.1). The equations that are equations of the source notes keep labels ``eq-N`` (N the notes'
number), so that the errata and the ledger can name them; the ledger page lists which book number each has.
Sphinx numbers displayed math like figures (``math_numfig``), in ``env.toc_fignumbers``, when it emits
``env-get-updated`` (the toctree collector's handler); the numbers are rewritten by a later handler of that event,
and both the equation's label and every reference to it are read from that table when the pages are written.
"""

import re

#: Labels of the notes' own equations: ``eq-N`` is equation N of the source notes.
NOTES_LABEL = re.compile(r"^equation-eq-(\d+)$")


def book_numbering(numbers, page="page", counter=None):
    """Renumber one page's displayed equations.

    Parameters
    ----------
    numbers : dict of str to tuple of int
        Sphinx's numbers of the page's equations, node id -> (section numbers..., counter), in page order.
    page : str
        The page's name: on a page outside the numbered chapters its first letter, upper case, stands for the
        chapter, so that its equations read (C.1), (C.2), ...
    counter : dict, optional
        The count so far of each chapter's equations, updated in place: a chapter split over several pages
        (chapter 6) numbers on from its previous page when the pages are renumbered in reading order with one
        counter. By default the page counts from 1.

    Returns
    -------
    dict of str to tuple
        node id -> (chapter, k), k = 1, 2, ... over the page's equations, in order.
    """
    out = {}
    counter = {} if counter is None else counter
    letter = (page.rsplit("/", 1)[-1].lstrip("0123456789_") or "x")[0].upper()
    for node_id, number in numbers.items():
        chapter = tuple(number[:1]) if len(number) > 1 else (letter,)
        counter[chapter] = counter.get(chapter, 0) + 1
        out[node_id] = (*chapter, counter[chapter])
    return out


def reading_order(secnumbers, docnames):
    """`docnames` sorted as a reader meets them: by their section numbers (a chapter's pages in order), unnumbered
    pages first, by name."""
    return sorted(docnames, key=lambda doc: (tuple(secnumbers.get(doc, {}).get("", ())), doc))


def _renumber(app, env):
    counter = {}
    for docname in reading_order(env.toc_secnumbers, env.toc_fignumbers):
        figtypes = env.toc_fignumbers[docname]
        if "displaymath" in figtypes:
            figtypes["displaymath"] = book_numbering(figtypes["displaymath"], docname, counter)
    return []  # no document needs re-reading


def setup(app):
    # after the toctree collector (priority 500), which assigns the numbers
    app.connect("env-get-updated", _renumber, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
