"""The grading pipeline: the stages of one submission's trip, declared as data, and the one orchestrator.

Every way of grading a notebook goes through :func:`grade` with the same
stages (:data:`STAGES`), as nbgrader declares its preprocessors:
``camtheory grade`` and ``check()`` in the instructor's course grade against
the hidden tests (:class:`camtheory.grading.grader.Grader`), ``check()`` in
a student release against the public checks
(:class:`camtheory.grading.public.PublicChecks`). What differs between them
is the :class:`Checks` they grade against, never the stages.

Each stage reads and extends the submission's :class:`Trip`; a stage that
finds the submission cannot be graded raises :class:`Stop` with the reason
the row then gives. Whatever a stage raises, the submission gets its row,
and only its row says so.
"""

import time
from dataclasses import dataclass
from typing import Callable

from camtheory.grading.intake import IntakeError, read_submission
from camtheory.grading.row import NotebookError, Output, Row, points
from camtheory.grading.runner import run_submission

#: Wall-clock seconds for a whole submission, restarts included.
DEFAULT_TOTAL_TIMEOUT = 180.0
#: Bytes of a submission's printed output kept in the report, per stream.
OUTPUT_KEPT = 4096
#: Cell errors kept in a row (the reason counts the others).
MAX_NOTEBOOK_ERRORS = 100


class Stop(Exception):
    """The submission cannot be graded further; ``reason`` says why (the row's reason)."""

    def __init__(self, reason):
        super().__init__(reason)
        self.reason = reason


class Checks:
    """What a submission is graded against. Subclasses say where the tasks and their cases come from.

    Attributes
    ----------
    mode : str or None
        ``"public"`` for a release's public checks (the row says so).
    verb : str
        "grade" or "check", for the reasons a row gives.
    metadata_first : bool
        Whether the notebook's metadata names the exercise before the file name does
        (a student release, where the notebook is the student's own).
    timeout, total_timeout : float
        Seconds per cell and per task; wall-clock seconds per submission.
    seed : int or None
        Seed of the random cases, recorded in the row.
    sandbox, limits, quota
        How the child is locked down (see :func:`camtheory.grading.runner.run_submission`).
    diagnose : callable or None
        ``diagnose(prep, group, outcomes)`` for a failed group (see :func:`camtheory.grading.verify.judge`).
    """

    mode = None
    verb = "grade"
    metadata_first = False
    timeout = 10.0
    total_timeout = DEFAULT_TOTAL_TIMEOUT
    seed = None
    sandbox = True
    limits = None
    quota = None
    diagnose = None

    def decide(self, path, exercise):
        """(student, exercise name or None, how) that the naming gives `path` before it is read."""
        raise NotImplementedError

    def resolve(self, name):
        """The exercise a name from the notebook's metadata means, or None."""
        raise NotImplementedError

    def exercise(self, name):
        """The exercise `name` (with ``.name`` and ``.packages``), or None if there are no checks for it."""
        raise NotImplementedError

    def unknown_exercise(self):
        """The reason a row gives when no exercise could be decided."""
        raise NotImplementedError

    def rules(self, exercise):
        """The static rules of each task for the intake analysis: ``[{"function", "forbid"}]``."""
        return []

    def prepare(self, exercise, trip):
        """The exercise's tasks as :class:`camtheory.grading.verify.Prepared`, with the cases of this submission."""
        raise NotImplementedError

    def scored(self, task):
        """The task's result as this mode counts it (points by default)."""
        return task

    def fingerprints(self, sub):
        """The row's similarity fingerprints, or None."""
        return None


@dataclass
class Trip:
    """One submission on its way through the stages: what is known so far, and its row."""

    path: object
    row: Row
    given: object = None  # the exercise the caller gave (--exercise), if any
    decided_by: object = None
    trust_metadata: bool = False
    named: object = None  # the exercise the naming gave, before the notebook was read
    sub: object = None  # intake.Submission
    intake_for: object = None  # the exercise whose rules the intake applied
    exercise: object = None  # the Exercise decided
    prepared: tuple = ()
    outcome: object = None  # runner.Outcome


@dataclass(frozen=True)
class Stage:
    """A step of the pipeline: its name, what it does (one line), and the function that does it."""

    name: str
    what: str
    run: Callable


def _decide(checks, trip):
    student, named, how = checks.decide(trip.path, trip.given)
    trip.row.student = trip.row.student or student
    trip.named = named
    trip.decided_by = trip.decided_by or how


def _intake(checks, trip):
    _read(checks, trip, checks.exercise(trip.named) if trip.named else None)


def _read(checks, trip, ex):
    """Read the notebook, applying the static rules of `ex` (None: no rules yet)."""
    try:
        trip.sub = read_submission(trip.path, checks.rules(ex))
    except IntakeError as exc:
        raise Stop(f"cannot {checks.verb} this file: {exc}") from None
    trip.intake_for = ex


def _exercise(checks, trip):
    row, claimed = trip.row, trip.sub.claimed_exercise
    row.claimed_exercise = claimed
    by_metadata = checks.resolve(claimed) if (trip.trust_metadata or checks.metadata_first) else None
    if by_metadata and (checks.metadata_first or not trip.named):
        name, how = by_metadata, "notebook metadata"
    else:
        name, how = trip.named, trip.decided_by
    ex = checks.exercise(name) if name else None
    if ex is None:
        raise Stop(checks.unknown_exercise())
    if ex is not trip.intake_for and checks.rules(ex) != checks.rules(trip.intake_for):
        _read(checks, trip, ex)
    trip.exercise = ex
    row.exercise, row.exercise_from = ex.name, how
    if claimed is not None and claimed != ex.name:
        row.flags.append(f"the notebook's metadata names the exercise {claimed!r}, but it was handed in "
                         f"and graded as {ex.name!r}")


def _prepare(checks, trip):
    trip.prepared = tuple(checks.prepare(trip.exercise, trip))
    trip.row.max_score = points(sum(p.task.points for p in trip.prepared))


def _run(checks, trip):
    trip.outcome = run_submission(
        trip.sub.cells,
        [p.payload for p in trip.prepared],
        cell_budget=checks.timeout,
        total_timeout=checks.total_timeout,
        limits=checks.limits,
        sandbox=checks.sandbox,
        packages=trip.exercise.packages,
        quota=checks.quota,
    )


def _judge(checks, trip):
    from camtheory.grading import verify

    outcome = trip.outcome
    deadline = time.monotonic() + verify.JUDGE_SECONDS
    tasks = [checks.scored(verify.judge(p, outcome.tasks.get(p.task.function), trip.sub.flags.get(p.task.function),
                                        outcome.cell_errors, checks.diagnose, deadline)) for p in trip.prepared]
    trip.row.tasks = tasks
    trip.row.score = points(sum(t.points for t in tasks))
    trip.row.max_score = points(sum(t.max_points for t in tasks))


def _finish(checks, trip):
    row, outcome = trip.row, trip.outcome
    row.notebook_errors = [
        NotebookError(cell=i, type=str(e.get("type")), message=str(e.get("message", ""))[:500],
                      where=str(e.get("where", "")))
        for i, e in sorted(outcome.cell_errors.items())[:MAX_NOTEBOOK_ERRORS]
    ]
    row.status = "graded"
    row.reason = summary(row.tasks, outcome.cell_errors, outcome.fatal)
    row.sandbox = outcome.sandbox
    row.restarts = outcome.restarts
    row.output = Output(
        stdout_bytes=outcome.stdout_bytes,
        stderr_bytes=outcome.stderr_bytes,
        stdout_head=outcome.stdout[:OUTPUT_KEPT].decode("utf-8", "replace"),
        stderr_head=outcome.stderr[:OUTPUT_KEPT].decode("utf-8", "replace"),
    )
    row.similarity = checks.fingerprints(trip.sub)


#: The stages of every submission's trip, in order.
STAGES = (
    Stage("decide", "student and exercise, as the instructor's naming decides them", _decide),
    Stage("intake", "a regular file, read and analysed by a bounded child", _intake),
    Stage("exercise", "the exercise settled (metadata only cross-checks it), its rules applied", _exercise),
    Stage("prepare", "the tasks and their cases for this submission, with the expected answers", _prepare),
    Stage("run", "the code cells and every case in the sandboxed child", _run),
    Stage("judge", "every answer decoded, compared and scored here, failures diagnosed", _judge),
    Stage("finish", "the status, summary, notebook errors, output and fingerprints of the row", _finish),
)


def grade(checks, path, exercise=None, *, student=None, trust_metadata=False, submission_name=None,
          decided_by=None, stages=STAGES):
    """Grade one notebook against `checks`; always returns its :class:`Row`, never raises.

    Parameters
    ----------
    checks : Checks
    path : str or Path
        The notebook file.
    exercise : str, optional
        The exercise it is graded as (``--exercise``), else the naming decides.
    student : str, optional
        The student, when the caller knows it.
    trust_metadata : bool
        Let the notebook's metadata name the exercise when the naming does not
        (a student checking their own notebook).
    submission_name : str, optional
        The name the row gives the submission (a Dask worker grades a copy).
    decided_by : str, optional
        How the exercise was decided, when the caller decided it.
    """
    start = time.monotonic()
    row = Row(submission=str(submission_name or path), student=student, seed=checks.seed, mode=checks.mode)
    trip = Trip(path=path, row=row, given=exercise, decided_by=decided_by, trust_metadata=trust_metadata)
    stage = None
    try:
        for stage in stages:
            stage.run(checks, trip)
    except Stop as stop:
        row.status, row.reason = "error", stop.reason
    except Exception as exc:  # the grader reports its own failure in the row
        row.status = "error"
        row.reason = f"grader error ({stage.name if stage else 'start'}): {type(exc).__name__}: {exc}"
    row.seconds = round(time.monotonic() - start, 3)
    return finished(row)


def finished(row):
    """`row` cleaned, checked against its schema, with each task's feedback text; an error row if it fails."""
    from camtheory.grading.feedback import task_text

    try:
        row = Row.from_dict(row.cleaned().to_dict())
        # Composed from the cleaned parts, so its only line breaks are the grader's own.
        for t in row.tasks:
            t.feedback = task_text(t)
        return row
    except Exception as exc:
        bare = Row(submission=row.submission if isinstance(row.submission, str) else "?", seed=row.seed,
                   mode=row.mode, reason=f"grader error (row): {type(exc).__name__}: {exc}")
        return bare.cleaned()


def error_row(checks, path, exercise, reason, student=None):
    """The row of a submission that could not be graded, for `reason`."""
    return finished(Row(submission=str(path), student=student, exercise=exercise, reason=reason, seed=checks.seed,
                        mode=checks.mode))


def summary(tasks, cell_errors, fatal):
    """The row's reason: what ended the run, which tasks did not pass, the first cell errors."""
    from camtheory.grading.verify import STATUSES

    parts = []
    if fatal:
        parts.append(fatal)
    by_status = {}
    for t in tasks:
        if t.status != "passed":
            by_status.setdefault(t.status, []).append(t.task)
    for status, names in by_status.items():
        parts.append(f"{STATUSES[status]}: {', '.join(names)}")
    for index in sorted(cell_errors)[:3]:
        err = cell_errors[index]
        parts.append(f"cell {index} raised {err.get('type')}: {str(err.get('message', ''))[:120]}")
    if len(cell_errors) > 3:
        parts.append(f"{len(cell_errors) - 3} more cell error(s)")
    return "; ".join(parts)


def count_checks(task):
    """A task scored by its checks instead of its points (the public checks count checks)."""
    task.max_points = task.cases_total
    task.points = task.cases_passed
    return task


__all__ = ["Checks", "DEFAULT_TOTAL_TIMEOUT", "STAGES", "Stage", "Stop", "Trip", "grade"]
