"""The student release: what a student gets, and nothing else.

``camtheory exercises release DIR`` writes::

    DIR/README.md              how to start, in three commands
    DIR/requirements.txt       numpy, sympy, JupyterLab, ipywidgets and camtheory, pinned
    DIR/course.toml            a course with role = "student": public checks, no hidden tests
    DIR/<exercise>.ipynb       the student notebooks (stubs where the solutions are)
    DIR/checks/<exercise>.json the public checks: the examples with their expected values

No instructor source, no solution and no hidden test goes in; a test reads
every file of the bundle to prove it. The course seed stays with the
instructor too: the public checks are the fixed examples, not the random cases.
"""

import json
from importlib import metadata
from pathlib import Path

from camtheory.grading.exercises import sources
from camtheory.grading.notebook import build_notebook, notebook_text
from camtheory.grading.public import public_checks

README = """# {name}: exercises

One notebook per chapter of the book. In each, replace every `raise NotImplementedError(...)` by your code, run the
example cells, and run the last cell, `check()`, to see how your functions do on the notebook's public checks.

## Start, on your own machine (Python 3.11 or newer)

```bash
python3 -m venv .venv && .venv/bin/pip install -r requirements.txt
.venv/bin/jupyter lab
```

Then open a notebook, for example `ch1_pinhole.ipynb`. From a terminal, `.venv/bin/camtheory check ch1_pinhole.ipynb`
prints the same feedback as the notebook's last cell.

## What the checks are

`check()` runs your saved notebook from top to bottom in a fresh, sandboxed process and compares your functions with
the expected values of the notebook's examples (the files in `checks/`). Your instructor grades with hidden checks as
well: new random inputs and the awkward edge cases each task mentions (gimbal lock, a half turn, points behind the
camera, degenerate input). Make the functions right, not just the examples.

Only numpy (and sympy where a notebook says so) and the standard library can be imported in a graded notebook.

## Handing in

Hand in the `.ipynb` files, saved, under the names your instructor asks for.
"""


def _version(name):
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None


def requirements_text():
    lines = ["# What a student needs to work on the exercises and run check()."]
    for name in ("numpy", "sympy", "jupyterlab", "ipywidgets", "camtheory"):
        v = _version(name)
        lines.append(f"{name}=={v}" if v else name)
    return "\n".join(lines) + "\n"


def release(course, target):
    """Write the student release of `course` into the folder `target` (created; must not exist or be empty).

    Returns the list of files written.
    """
    target = Path(target)
    if target.exists() and any(target.iterdir()):
        raise ValueError(f"target must be a new or empty folder, got {target} (not empty)")
    target.mkdir(parents=True, exist_ok=True)
    (target / "checks").mkdir()
    exercises = course.exercises()
    written = []
    for src in sources(course.exercises_dir):
        nb_path = target / f"{src.stem}.ipynb"
        nb_path.write_text(notebook_text(build_notebook(src, "student", course.book_url)), encoding="utf-8")
        written.append(nb_path)
        if src.stem in exercises:
            checks = target / "checks" / f"{src.stem}.json"
            checks.write_text(json.dumps(public_checks(exercises[src.stem]), indent=1) + "\n", encoding="utf-8")
            written.append(checks)
    toml = target / "course.toml"
    toml.write_text(
        "# A student release of the course: public checks only (the hidden tests stay with the instructor).\n"
        f"[course]\nname = {json.dumps(course.name)}\nrole = \"student\"\nexercises = \".\"\nchecks = \"checks\"\n"
        f"book_url = {json.dumps(course.book_url)}\n\n[grading]\ntimeout = {course.timeout:g}\n",
        encoding="utf-8")
    (target / "README.md").write_text(README.format(name=course.name), encoding="utf-8")
    (target / "requirements.txt").write_text(requirements_text(), encoding="utf-8")
    written += [toml, target / "README.md", target / "requirements.txt"]
    return written
