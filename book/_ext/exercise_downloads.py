"""The book's downloads of the exercises: the student release, written before any page is read.

Every page that offers a notebook (each chapter's "graded notebook", the Exercises page's table) links
``book/_generated/downloads/notebooks/<exercise>.ipynb``, and the Exercises page links the whole release,
``book/_generated/downloads/camtheory-exercises.zip``. Both are the release of the course the book is built
in (:func:`camtheory.grading.release.book_downloads`): a notebook downloaded from any page links and checks as
it does in the release. They are written at ``builder-inited``, before the pages are read (in parallel), so
that every ``{download}`` finds its file.
"""

from pathlib import Path

from sphinx.util import logging

logger = logging.getLogger(__name__)
DOWNLOADS = Path(__file__).resolve().parents[1] / "_generated" / "downloads"


def _write_downloads(app):
    from camtheory.grading.course import Course
    from camtheory.grading.release import book_downloads

    made = book_downloads(Course.find(start=app.srcdir), DOWNLOADS)
    for warning in made.warnings:
        logger.info(f"exercise downloads: {warning}")  # a course without a book_url: its hints name sections


def setup(app):
    app.connect("builder-inited", _write_downloads)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
