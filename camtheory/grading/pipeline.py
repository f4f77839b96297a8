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

import re
import time
from dataclasses import dataclass, field
from typing import Callable

from camtheory.grading import forkserver
from camtheory.grading.intake import IntakeError, read_submission
from camtheory.grading.row import NotebookError, Output, Row, points
from camtheory.grading.runner import run_submission, start_reading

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
    fork_server : bool or None
        Whether the intake and grading children are forked from zygotes
        (:mod:`camtheory.grading.forkserver`); None: the platform's and the
        environment's choice.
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
    fork_server = None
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
    reading: object = None  # runner.Reading: the grading child that read the notebook, until the run takes it
    intake_for: object = None  # the exercise whose rules the intake applied
    exercise: object = None  # the Exercise decided
    prepared: tuple = ()
    outcome: object = None  # runner.Outcome
    judged: dict = field(default_factory=dict)  # task -> its scored cases judged while its child waited
    judging_left: float = None  # seconds of judging left after that (see verify.JUDGE_SECONDS)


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
    ex = checks.exercise(trip.named) if trip.named else None
    if ex is not None and not checks.metadata_first and forkserver.enabled(checks.fork_server):
        # The naming decides the exercise, so its grading child can read the notebook: one fork, not two. While
        # it reads, the cases are prepared here for the file's bytes as they are now (kept if the child read those).
        try:
            trip.reading = start_reading(trip.path, checks.rules(ex), packages=ex.packages,
                                         total_timeout=checks.total_timeout, limits=checks.limits,
                                         sandbox=checks.sandbox, quota=checks.quota,
                                         meanwhile=lambda: _prepared_early(checks, trip, ex))
        except IntakeError as exc:
            raise Stop(f"cannot {checks.verb} this file: {exc}") from None
        trip.sub, trip.intake_for = trip.reading.submission, ex
        early = trip.reading.meanwhile
        if early is not None and early[0] == trip.sub.digest:
            trip.prepared = early[1]
        return
    _read(checks, trip, ex)


def _prepared_early(checks, trip, ex):
    """(digest, prepared tasks) of `ex` for the file's bytes as they are now, or None (the prepare stage then does it).

    The grading child reads the notebook meanwhile; its digest decides whether these cases are the submission's.
    """
    from types import SimpleNamespace

    from camtheory.grading import intake

    try:
        digest = intake.file_digest(trip.path)
        return digest, tuple(checks.prepare(ex, SimpleNamespace(sub=SimpleNamespace(digest=digest), row=trip.row)))
    except Exception:  # the prepare stage meets it again, and its row says so
        return None


def _read(checks, trip, ex):
    """Read the notebook, applying the static rules of `ex` (None: no rules yet)."""
    if trip.reading is not None:  # a child that read it for another exercise is not this one's
        trip.reading.close()
        trip.reading = None
        trip.prepared = ()
    try:
        trip.sub = read_submission(trip.path, checks.rules(ex), fork_server=checks.fork_server)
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
    if not (trip.prepared and trip.exercise is trip.intake_for):  # none prepared while the child read the notebook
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
        fork_server=checks.fork_server,
        follow_ups=lambda outcomes: _ladders(checks, trip, outcomes),
        started=trip.reading if trip.reading is not None and trip.exercise is trip.intake_for else None,
    )
    _name_cells(trip.outcome.cell_errors.values(), [*trip.outcome.tasks.values(), *trip.outcome.ladders.values()],
                trip.sub.cells)


def _ladders(checks, trip, outcomes):
    """The ladders to run in the child that waits (of the tasks whose scored cases failed), judging those once.

    Called by the runner when every task has its outcome. The scored cases
    judged here are kept for the judge stage, and the time they took counts
    against the submission's judging time (:data:`verify.JUDGE_SECONDS`).
    """
    from camtheory.grading import verify

    if checks.diagnose is None:
        return []
    start = time.monotonic()
    deadline = start + verify.JUDGE_SECONDS
    _name_cells((), outcomes.values(), trip.sub.cells)  # as the judge stage would see them
    more = []
    for p in trip.prepared:
        if p.ladder is None:
            continue
        name = p.task.function
        try:
            judged = verify.judge_scored(p, outcomes.get(name), trip.sub.flags.get(name), deadline=deadline)
        except Exception:  # the judge stage meets it again, and its row says so
            continue
        if judged is not None:
            trip.judged[name] = judged
            if verify.needs_ladder(p, judged):
                more.append(p.ladder)
    trip.judging_left = verify.JUDGE_SECONDS - (time.monotonic() - start)
    return more


_WHERE = re.compile(r"^cell (\d+), line (\d+)$")
#: Characters of a cell's first line that name it in the feedback.
CELL_NAME = 50


def cell_name(number, source):
    """How the feedback names a cell: its number (from 1, as the front ends count) and its first line."""
    first = next((ln.strip() for ln in source.splitlines() if ln.strip()), "")
    if len(first) > CELL_NAME:
        first = first[: CELL_NAME - 3] + "..."
    return f"cell {number} ({first})" if first else f"cell {number}"


def _where(text, sources):
    """The child's ``cell N, line L`` as the feedback says it, with the cell's first line; other text unchanged."""
    m = _WHERE.match(text) if isinstance(text, str) else None
    if not m or int(m.group(1)) not in sources:
        return text
    return f"{cell_name(int(m.group(1)), sources[int(m.group(1))])}, line {m.group(2)}"


def _name_cells(cell_errors, tasks, cells):
    """Every ``where`` of the run's errors names its cell by number and first line (the parent has the sources).

    `cell_errors` and `tasks` (task_end events) are changed in place; a ``where`` already named stays as it is.
    """
    sources = {c.index: c.source for c in cells}
    for err in cell_errors:
        if isinstance(err, dict) and "where" in err:
            err["where"] = _where(err["where"], sources)
    for raw in tasks:
        results = raw.get("results") if isinstance(raw, dict) else None
        for result in results if isinstance(results, list) else ():
            err = result.get("error") if isinstance(result, dict) else None
            if isinstance(err, dict) and "where" in err:
                err["where"] = _where(err["where"], sources)


def _judge(checks, trip):
    from camtheory.grading import verify

    outcome = trip.outcome
    left = verify.JUDGE_SECONDS if trip.judging_left is None else trip.judging_left
    deadline = time.monotonic() + left
    tasks = []
    for p in trip.prepared:
        name = p.task.function
        tasks.append(checks.scored(verify.judge(p, outcome.tasks.get(name), trip.sub.flags.get(name),
                                                outcome.cell_errors, checks.diagnose, deadline,
                                                ladder=outcome.ladders.get(name), judged=trip.judged.get(name))))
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
    finally:
        if trip.reading is not None:  # a child that read the notebook and was never run: it goes now
            trip.reading.close()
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
    """A task scored by its checks instead of its points (the public checks count checks), its groups too.

    So the task's line and its group's line say the same count ("2 of 4"), not
    the task 2/4 above a group 0/4 that scores all or nothing.
    """
    task.max_points = task.cases_total
    task.points = task.cases_passed
    for group in task.groups:
        group.max_points = group.cases_total
        group.points = group.cases_passed
    return task


__all__ = ["Checks", "DEFAULT_TOTAL_TIMEOUT", "STAGES", "Stage", "Stop", "Trip", "grade"]
