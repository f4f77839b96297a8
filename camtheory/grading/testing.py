"""Helpers for testing exercises and hidden tests: write notebooks from code.

Instructors use them to check that a hidden test fails a wrong solution:
build the solution notebook, append a cell that redefines one function
wrongly, grade it, and expect that task (and only it) to fail.
"""

from pathlib import Path

from camtheory.grading.exercises import default_exercises_dir
from camtheory.grading.notebook import build_notebook, notebook_text


def write_notebook(path, cells, exercise=None):
    """Write a notebook whose code cells are `cells` (strings); return its path.

    Parameters
    ----------
    path : str or Path
        Where to write the ``.ipynb`` file.
    cells : sequence of str
        Code cell sources, in order.
    exercise : str, optional
        Exercise named in the notebook metadata (else the file name decides).
    """
    import nbformat

    nb = nbformat.v4.new_notebook()
    if exercise is not None:
        nb.metadata["camtheory"] = {"exercise": exercise}
    nb.cells = [nbformat.v4.new_code_cell(src) for src in cells]
    for i, cell in enumerate(nb.cells):
        cell["id"] = f"cell-{i}"
    path = Path(path)
    path.write_text(notebook_text(nb), encoding="utf-8")
    return path


def variant_notebook(exercise, path, variant="solution", extra_cells=(), exercises_dir=None):
    """Build the `variant` notebook of `exercise`, append `extra_cells`, write it to `path`.

    Parameters
    ----------
    exercise : str
        Exercise name, e.g. ``"ch6_rotations"``.
    path : str or Path
        Output ``.ipynb`` path.
    variant : {"solution", "student"}
    extra_cells : sequence of str
        Code cells appended at the end (later definitions override earlier ones).
    exercises_dir : str or Path, optional
        Folder holding ``src/<exercise>.md`` (default: the exercises of the course found from here).
    """
    import nbformat

    exercises_dir = Path(exercises_dir) if exercises_dir is not None else default_exercises_dir()
    nb = build_notebook(exercises_dir / "src" / f"{exercise}.md", variant)
    for i, src in enumerate(extra_cells):
        cell = nbformat.v4.new_code_cell(src)
        cell["id"] = f"extra-{i}"
        nb.cells.append(cell)
    path = Path(path)
    path.write_text(notebook_text(nb), encoding="utf-8")
    return path


def plant_notebook(exercise, path, function, code, variant="solution", exercises_dir=None):
    """The `variant` notebook of `exercise` with `code` inserted right after the cell that defines `function`.

    Planted there, a mistake reaches the task's own example cells too, as it
    would in a student's notebook.
    """
    import nbformat

    exercises_dir = Path(exercises_dir) if exercises_dir is not None else default_exercises_dir()
    nb = build_notebook(exercises_dir / "src" / f"{exercise}.md", variant)
    at = next((i for i, c in enumerate(nb.cells) if c.cell_type == "code" and f"def {function}(" in c.source), None)
    if at is None:
        raise ValueError(f"function must be defined in a code cell of {exercise}, got {function!r} (not found)")
    cell = nbformat.v4.new_code_cell(code)
    cell["id"] = f"planted-{function}"[:64]
    nb.cells.insert(at + 1, cell)
    path = Path(path)
    path.write_text(notebook_text(nb), encoding="utf-8")
    return path


def release_course(release_dir, folder):
    """The course that the student release in `release_dir` carries in its checker, unpacked into `folder`.

    For checking a release's public checks from the instructor's environment,
    where the checker itself is not installed: returns a
    :class:`~camtheory.grading.course.Course` with ``role = "student"``.
    """
    import zipfile

    from camtheory.grading.course import BUNDLED_COURSE, COURSE_FILE, Course

    (wheel,) = Path(release_dir).glob("*.whl")
    prefix = f"camtheory/grading/{BUNDLED_COURSE}/"
    folder = Path(folder)
    with zipfile.ZipFile(wheel) as zf:
        for name in zf.namelist():
            if name.startswith(prefix) and not name.endswith("/"):
                target = folder / name[len(prefix):]
                target.parent.mkdir(parents=True, exist_ok=True)
                target.write_bytes(zf.read(name))
    return Course.load(folder / COURSE_FILE)
