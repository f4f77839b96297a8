"""The exercise grader.

A course (:mod:`camtheory.grading.course`, a folder with a ``course.toml``)
holds the exercise notebooks and their hidden tests
(``tests/grading/tasks_<exercise>.py``), which compare the student's
functions with the ``camtheory`` reference, check group by check group, on
random inputs drawn for each submission from the course seed and on fixed edge cases. Every
submission runs in its own sandboxed process; the grading process decides
pass or fail.

Every notebook is graded by one pipeline (:mod:`~camtheory.grading.pipeline`,
its stages declared as data): the naming decides student and exercise,
:mod:`~camtheory.grading.intake` reads a regular file in a bounded child, the
cases of every task are prepared, :mod:`~camtheory.grading.runner` runs the
code in the sandboxed child (:mod:`~camtheory.grading._child`, with its wire
format :mod:`~camtheory.grading.wire` and its lock-down
:mod:`~camtheory.grading.sandbox`), :mod:`~camtheory.grading.verify` and
:mod:`~camtheory.grading.diagnose` judge here, and the result is one typed
:class:`~camtheory.grading.row.Row`, which :mod:`~camtheory.grading.report`
and :mod:`~camtheory.grading.feedback` write for instructors and students.
The hidden tests (:class:`~camtheory.grading.grader.Grader`) and a release's
public checks (:class:`~camtheory.grading.public.PublicChecks`) are two
sources of checks for the same pipeline.

Typical use::

    from camtheory.grading import Grader
    grader = Grader()                      # the course of the working directory
    rows = grader.grade_many(["alice_ch6.ipynb", "bob_ch6.ipynb"], jobs=2)

or, in a student's notebook, ``check()``.
"""

from pathlib import Path

__all__ = ["Course", "Grader", "check"]


def __getattr__(name):
    # Loaded on first use, so that `import camtheory.grading` (and the CLI's --help) stays light.
    if name == "Grader":
        from camtheory.grading.grader import Grader

        return Grader
    if name == "Course":
        from camtheory.grading.course import Course

        return Course
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def check(notebook=None, *, course=None, timeout=None):
    """Check the notebook this is called from (or `notebook`) and return its feedback.

    In Jupyter the feedback shows as a table per task; elsewhere it prints as
    text. Save the notebook first: the saved file is checked, run from top to
    bottom in a fresh sandboxed process. In the instructor's course the hidden
    checks run; in a student release, the public checks of the examples.

    Parameters
    ----------
    notebook : str or Path, optional
        The ``.ipynb`` file; by default the notebook this code runs in, whatever its name.
    course : str or Path, optional
        The course folder (default: found from the notebook's folder upwards).
    timeout : float, optional
        Seconds each task may run.

    Returns
    -------
    camtheory.grading.feedback.Feedback
        Displays itself; ``.row`` is the report row (score, max_score, tasks, ...).
    """
    from camtheory.grading.course import Course
    from camtheory.grading.feedback import Feedback
    from camtheory.grading.grader import Grader
    from camtheory.grading.locate import current_notebook
    from camtheory.grading.public import check_public

    if notebook is None:
        path, _ = current_notebook()
    else:
        path = Path(notebook)
        if not path.is_file():
            raise ValueError(f"notebook must be a saved .ipynb file, got {notebook!r} (no such file)")
    crs = Course.find(course, start=path.resolve().parent)
    if crs.has_hidden_tests:
        row = Grader(crs, timeout=timeout).grade(path, trust_metadata=True)
    else:
        row = check_public(crs, path, timeout)
    return Feedback(row)
