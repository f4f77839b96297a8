"""The student release: what a student gets, and nothing else.

``camtheory exercises release DIR`` writes::

    DIR/README.md                                   how to start: two commands
    DIR/requirements.txt                            numpy, sympy, JupyterLab, ipywidgets (pinned) and the checker
    DIR/camtheory-<version>+student-py3-none-any.whl  the checker (see :mod:`camtheory.grading.checker`)
    DIR/<exercise>.ipynb                            the student notebooks (stubs where the solutions are)

The checker carries the course: a ``course.toml`` with ``role = "student"``
and the public checks (the examples of each notebook with their expected
values); no hidden test, no reference implementation, no solution. No
instructor source goes in either; a test reads every file of the release,
inside the wheel too, to prove it. The course seed stays with the instructor:
the public checks are the fixed examples, not the random cases.

The notebooks' hints link to the book at the course's ``book_url``. A course
that names none gets hints that name the book's sections without a link (a
relative link would lead nowhere on a student's machine), and a warning.
"""

import json
import shutil
import tempfile
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path

from camtheory.grading import checker
from camtheory.grading.exercises import sources
from camtheory.grading.notebook import build_notebook, notebook_text
from camtheory.grading.public import public_checks

#: What a student installs besides the checker; each pinned to the version of the instructor's environment.
STUDENT_PACKAGES = ("numpy", "sympy", "jupyterlab", "ipywidgets")

README = """# {name}: exercises

One notebook per chapter of the book. In each, replace every `raise NotImplementedError(...)` by your code, run the
example cells, and run the last cell, `check()`, to see how your functions do on the notebook's public checks.

## Start, on your own machine (Python 3.11 or newer)

In this folder:

```bash
python3 -m venv .venv && .venv/bin/pip install -r requirements.txt
.venv/bin/jupyter lab
```

The first command installs JupyterLab, numpy, sympy and the course's checker (`{wheel}`, in this folder) from
the package index; from then on everything works offline. (On Windows: `py -m venv .venv`, then
`.venv\\Scripts\\pip install -r requirements.txt` and `.venv\\Scripts\\jupyter lab`.)

Then open a notebook, for example `ch1_pinhole.ipynb`. From a terminal, `.venv/bin/camtheory check ch1_pinhole.ipynb`
prints the same feedback as the notebook's last cell. A notebook downloaded alone from the book is checked the same
way, wherever you save it.

## What the checks are

`check()` runs your saved notebook from top to bottom in a fresh, sandboxed process and compares your functions with
the expected values of the notebook's examples. For a failed example it shows the call, what was expected and what
came back, and, when your answers match a known mistake, the misconception and the book section that explains it.
Your instructor grades with hidden checks as well: new random inputs and the awkward edge cases each task mentions
(gimbal lock, a half turn, points behind the camera, degenerate input). Make the functions right, not just the
examples.

Only numpy (and sympy where a notebook says so) and the standard library can be imported in a graded notebook.

## Handing in

Hand in the `.ipynb` files, saved, under the names your instructor asks for.
"""


@dataclass
class Release:
    """What :func:`release` wrote: the files, and warnings for the instructor."""

    files: list
    warnings: list = field(default_factory=list)


def _version(name):
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None


def requirements_text(wheel_name):
    lines = ["# What a student needs to work on the exercises and run check(): run `pip install -r requirements.txt`",
             "# in this folder. The last line is the course's checker, shipped here (it is on no package index)."]
    for name in STUDENT_PACKAGES:
        v = _version(name)
        lines.append(f"{name}=={v}" if v else name)
    lines.append(f"./{wheel_name}")
    return "\n".join(lines) + "\n"


def course_toml(course, book_url):
    """The release's course.toml, carried by the checker: a student course with public checks."""
    return ("# A student release of the course: public checks only (the hidden tests stay with the instructor).\n"
            f"[course]\nname = {json.dumps(course.name)}\nrole = \"student\"\nexercises = \".\"\nchecks = \"checks\"\n"
            f"book_url = {json.dumps(book_url)}\n\n[grading]\ntimeout = {course.timeout:g}\n")


def release(course, target, book_url=None):
    """Write the student release of `course` into the folder `target` (created; must not exist or be empty).

    Parameters
    ----------
    course : Course
        An instructor's course (with hidden tests).
    target : str or Path
    book_url : str, optional
        Where the book is served (its root); default: the course's ``book_url``.

    Returns
    -------
    Release
        The files written, and warnings (a course without a book address).
    """
    target = Path(target)
    if target.exists() and any(target.iterdir()):
        raise ValueError(f"target must be a new or empty folder, got {target} (not empty)")
    book_url = (course.book_url if book_url is None else book_url).strip()
    warnings = []
    if not book_url:
        warnings.append("the course names no book_url (course.toml, [course] book_url, or --book-url): the "
                        "release's hints name the book's sections without linking them")
    target.mkdir(parents=True, exist_ok=True)
    exercises = course.exercises()
    written, checks = [], {}
    for src in sources(course.exercises_dir):
        nb_path = target / f"{src.stem}.ipynb"
        nb = build_notebook(src, "student", book_url, links=bool(book_url))
        nb_path.write_text(notebook_text(nb), encoding="utf-8")
        written.append(nb_path)
        if src.stem in exercises:
            checks[src.stem] = json.dumps(public_checks(exercises[src.stem]), indent=1) + "\n"
    wheel = checker.write_wheel(target, course_toml(course, book_url), checks)
    (target / "README.md").write_text(README.format(name=course.name, wheel=wheel.name), encoding="utf-8")
    (target / "requirements.txt").write_text(requirements_text(wheel.name), encoding="utf-8")
    written += [wheel, target / "README.md", target / "requirements.txt"]
    return Release(files=written, warnings=warnings)


#: Name of the release's folder and zip file among the book's downloads.
BOOK_DOWNLOAD = "camtheory-exercises"


def book_downloads(course, folder):
    """The book's downloads of the release: ``<folder>/camtheory-exercises.zip`` and ``<folder>/notebooks/*.ipynb``.

    The notebooks offered one by one are the release's own files, so that a
    notebook downloaded alone links and checks as it does in the release.
    Returns the :class:`Release` (its files are those inside the zip).
    """
    folder = Path(folder)
    notebooks = folder / "notebooks"
    shutil.rmtree(notebooks, ignore_errors=True)
    notebooks.mkdir(parents=True)
    with tempfile.TemporaryDirectory() as tmp:
        made = release(course, Path(tmp) / BOOK_DOWNLOAD)
        for path in made.files:
            if path.suffix == ".ipynb":
                shutil.copy(path, notebooks / path.name)
        shutil.make_archive(str(folder / BOOK_DOWNLOAD), "zip", tmp, BOOK_DOWNLOAD)
    return made
