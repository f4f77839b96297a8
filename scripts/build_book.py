"""Build the book exactly as ``jupyter-book build`` does, with its pages read (and executed) in parallel.

Usage: ``python scripts/build_book.py [jupyter-book build options] [PATH]`` (``make book`` calls it with
``. -W -n --keep-going``). The options are jupyter-book's own; this script adds two things its command line
does not offer:

* ``jobs``: Sphinx reads the pages in ``CAMTHEORY_BOOK_JOBS`` processes (default: the number of CPUs, at
  most 4). jupyter-book 1.x's ``build_sphinx`` takes a ``jobs`` argument, but its CLI never passes one, so
  every notebook of a clean build executed one after another.
* one page per reading process: Sphinx cuts the pages into ``len(pages) // jobs`` contiguous chunks, which put
  chapters 1-7 (most of the execution time) into one process and the light reference pages into the other.
  With chunks of one page, a process that finishes a page takes the next one, so both CPUs stay busy.

Every extension the book uses declares itself safe for parallel reading and writing except the three
in ``UNDECLARED``, which declare nothing; what each does is stated there, and none keeps anything in the
environment of a reading process, so they are declared safe here. A new extension that declares nothing makes
Sphinx warn, and ``-W`` fails the build, so the parallel build cannot silently become a serial one.
"""

import functools
import importlib
import os
import sys

import jupyter_book.sphinx
import sphinx.builders
from jupyter_book.cli.main import main

# Extensions that do not declare parallel safety, and why they are safe.
UNDECLARED = (
    # 0.1.3, loaded by jupyter-book for the numbered chapters: replaces the toctree collector's
    # assign_section_numbers, which runs in the main process after the reading processes are merged.
    "sphinx_multitoc_numbering",
    # 0.0.2: sets mathjax_path and copies MathJax on build-finished, in the main process.
    "sphinx-mathjax-offline",
    # 1.0.0, loaded by jupyter-book: its read-time transforms change only the page's own doctree (toctree
    # nodes, the root page's sections); what it keeps in the environment is set for the LaTeX builder only.
    "sphinx_jupyterbook_latex",
)


def book_jobs(environ=os.environ, cpus=None):
    """The number of reading processes: ``$CAMTHEORY_BOOK_JOBS``, else the CPU count capped at 4.

    Raises
    ------
    ValueError
        If ``CAMTHEORY_BOOK_JOBS`` is not a whole number >= 1.
    """
    raw = environ.get("CAMTHEORY_BOOK_JOBS")
    if raw is None:
        return max(1, min(4, cpus if cpus is not None else (os.cpu_count() or 1)))
    try:
        jobs = int(raw)
    except ValueError:
        jobs = 0
    if jobs < 1:
        raise ValueError(f"CAMTHEORY_BOOK_JOBS must be a whole number >= 1, got {raw!r}")
    return jobs


def one_page_chunks(docnames, nproc, maxbatch=10):
    """Sphinx's ``make_chunks`` replaced: every page is its own chunk (``nproc`` and ``maxbatch`` unused)."""
    return [[name] for name in docnames]


def declare_parallel_safe(module):
    """Wrap ``module.setup`` so that it returns what the module's code is: safe for parallel read and write."""
    original = module.setup

    @functools.wraps(original)
    def setup(app):
        metadata = dict(original(app) or {})
        metadata.update(parallel_read_safe=True, parallel_write_safe=True)
        return metadata

    module.setup = setup


if __name__ == "__main__":
    for name in UNDECLARED:
        declare_parallel_safe(importlib.import_module(name))
    jupyter_book.sphinx.build_sphinx = functools.partial(jupyter_book.sphinx.build_sphinx, jobs=book_jobs())
    sphinx.builders.make_chunks = one_page_chunks
    main(["build", *sys.argv[1:]])
