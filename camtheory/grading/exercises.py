"""Build the student notebooks from the instructor sources, or check they are up to date.

The exercises folder is the course's (``course.toml``, see
:mod:`camtheory.grading.course`), never a path inside the installed package.

Layout::

    exercises/src/<name>.md    instructor source (jupytext MyST markdown, solutions between markers)
    exercises/<name>.ipynb     student notebook, generated: never edit by hand
"""

from pathlib import Path

from camtheory.grading.notebook import build_notebook, notebook_text


def default_exercises_dir():
    """The exercises folder of the course found from the working directory (see :class:`Course`)."""
    from camtheory.grading.course import Course

    return Course.find().exercises_dir


def sources(exercises_dir=None):
    """The instructor sources, sorted by name."""
    exercises_dir = Path(exercises_dir) if exercises_dir is not None else default_exercises_dir()
    found = sorted((exercises_dir / "src").glob("*.md"))
    if not found:
        raise ValueError(f"exercises_dir must contain src/*.md instructor sources, got none in {exercises_dir}")
    return found


def student_path(source):
    """Where the student notebook of `source` is committed."""
    source = Path(source)
    return source.parent.parent / f"{source.stem}.ipynb"


def _outdated(exercises_dir, book_url=""):
    """(student notebook path, fresh text) for each notebook missing or differing from a fresh build."""
    out = []
    for src in sources(exercises_dir):
        target = student_path(src)
        fresh = notebook_text(build_notebook(src, "student", book_url))
        if not target.exists() or target.read_text(encoding="utf-8") != fresh:
            out.append((target, fresh))
    return out


def stale(exercises_dir=None, book_url=""):
    """Student notebooks that are missing or differ from a fresh build of their source."""
    return [target for target, _ in _outdated(exercises_dir, book_url)]


def build(exercises_dir=None, book_url=""):
    """Write every student notebook whose content changed; return the paths written."""
    written = []
    for target, fresh in _outdated(exercises_dir, book_url):
        target.write_text(fresh, encoding="utf-8")
        written.append(target)
    return written
