"""Grade submissions: a grade is a function of the submission's bytes, the course seed and the hidden tests.

For each exercise the grader prepares, once per run, every case of every
check group (random ones from generators seeded by the course seed, and the
fixed edge cases), the reference's answer to each, and each misconception's
answer. Then, per submission:

1. intake (:mod:`camtheory.grading.intake`): a regular file, read and
   analysed by a bounded child;
2. the run (:mod:`camtheory.grading.runner`): the code cells and the calls
   of every case in the sandboxed child;
3. judging (:mod:`camtheory.grading.verify`) and diagnosis
   (:mod:`camtheory.grading.diagnose`) here, in the grading process.

Regrading the same bytes with the same course gives the same report, apart
from times.
"""

import threading
import time

from camtheory.grading import _child
from camtheory.grading.course import Course, identify
from camtheory.grading.diagnose import make_diagnose
from camtheory.grading.feedback import task_text
from camtheory.grading.intake import IntakeError, read_submission
from camtheory.grading.runner import run_submission
from camtheory.grading.sanitize import clean_row
from camtheory.grading.spec import expected_for, group_rng
from camtheory.grading.verify import STATUSES, Prepared, PreparedCase, judge

__all__ = ["DEFAULT_TIMEOUT", "DEFAULT_TOTAL_TIMEOUT", "Grader", "STATUSES"]

#: Seconds each task (all its cases together) and each top-level cell may run.
DEFAULT_TIMEOUT = 10.0
#: Wall-clock seconds for a whole submission, restarts included.
DEFAULT_TOTAL_TIMEOUT = 180.0
#: Bytes of a submission's printed output kept in the report, per stream.
OUTPUT_KEPT = 4096


def prepare_task(exercise, task, seed):
    """The task's cases (scored groups, then each group's ladder), with reference and mutant answers."""
    mutants = [m.mutant(task.reference) for m in task.misconceptions]
    cases = []
    for group in task.groups:
        rng = group_rng(seed, exercise.name, task.function, group.name)
        scored = [(c, True) for c in group.cases(rng)]
        ladder = [(c, False) for c in (group.simple() if group.simple else ())]
        for case, is_scored in scored + ladder:
            cases.append(PreparedCase(
                group=group.name,
                scored=is_scored,
                case=case,
                expected=expected_for(task.reference, case),
                mutants=tuple(expected_for(m, case, reference=False) for m in mutants),
            ))
    return cases


def payload_of(task, cases, timeout):
    return {
        "name": task.function,
        "function": task.function,
        "budget": timeout,
        "cases": [{"args": _child.encode(tuple(pc.case.args)), "kwargs": _child.encode(dict(pc.case.kwargs))}
                  for pc in cases],
    }


class Grader:
    """Grades notebooks of a course against its hidden tests.

    Parameters
    ----------
    course : Course, str or Path, optional
        The course (default: found from the working directory, see :meth:`Course.find`).
    hidden_dir : str or Path, optional
        Hidden tests to use instead of the course's.
    timeout : float, optional
        Seconds each task (all its cases) and each top-level cell may run
        (default: the course's).
    total_timeout : float
        Wall-clock seconds for one submission.
    seed : int, optional
        Seed of the random cases; by default the course's seed, so that every
        run of the course gives every submission the same cases.
    sandbox : bool
        Use Landlock, seccomp and the private tmpfs in the child.
    limits, quota : dict, optional
        Resource limits and disk quota of the child (see :mod:`camtheory.grading.runner`).
    tasks : sequence of str, optional
        Grade only these tasks (``--task``); the others are left out of the rows.
    """

    def __init__(self, course=None, *, hidden_dir=None, timeout=None, total_timeout=DEFAULT_TOTAL_TIMEOUT,
                 seed=None, sandbox=True, limits=None, quota=None, tasks=None):
        if not isinstance(course, Course):
            course = Course.find(course)
        self.course = course
        self.exercises = course.exercises(hidden_dir)
        timeout = course.timeout if timeout is None else timeout
        if not timeout > 0:
            raise ValueError(f"timeout must be positive seconds, got {timeout}")
        if not total_timeout > 0:
            raise ValueError(f"total_timeout must be positive seconds, got {total_timeout}")
        self.timeout = float(timeout)
        self.total_timeout = float(total_timeout)
        self.seed = int(course.seed if seed is None else seed)
        self.sandbox = sandbox
        self.limits = limits
        self.quota = quota
        self.only_tasks = tuple(tasks) if tasks else None
        if self.only_tasks:
            known = {t.function for ex in self.exercises.values() for t in ex.tasks}
            unknown = sorted(set(self.only_tasks) - known)
            if unknown:
                raise ValueError(f"task must name a graded function, got {', '.join(unknown)} "
                                 f"(known: {', '.join(sorted(known))})")
        self._prepared = {}
        self._lock = threading.Lock()
        self._diagnose = make_diagnose(course.book_url)

    # -----------------------------------------------------------------------------------------

    def settings(self):
        """What decides the grades besides the submissions (recorded in the report)."""
        return {"course": self.course.name, "seed": self.seed, "timeout": self.timeout,
                "total_timeout": self.total_timeout, "tasks": list(self.only_tasks or ())}

    def tasks_of(self, exercise):
        return [t for t in exercise.tasks if self.only_tasks is None or t.function in self.only_tasks]

    def prepare(self, exercise):
        """The tasks of `exercise` with their cases and answers (computed once per run)."""
        with self._lock:
            if exercise.name not in self._prepared:
                prepared = []
                for task in self.tasks_of(exercise):
                    cases = tuple(prepare_task(exercise, task, self.seed))
                    prepared.append(Prepared(task=task, cases=cases,
                                             payload=payload_of(task, cases, self.timeout)))
                self._prepared[exercise.name] = tuple(prepared)
            return self._prepared[exercise.name]

    def decide_exercise(self, path, exercise=None):
        """(student, exercise, how) that the instructor's naming decides for `path`."""
        student, named = identify(path, self.course)
        if exercise is not None:
            resolved = self.course.resolve_exercise(exercise)
            if resolved is None:
                raise ValueError(f"exercise must be one of {', '.join(sorted(self.exercises))}, got {exercise!r}")
            return student, resolved, "given"
        return student, named, "file name" if named else None

    def __getstate__(self):
        # Sent to Dask workers: everything but the lock.
        state = dict(self.__dict__)
        state.pop("_lock")
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)
        self._lock = threading.Lock()

    def _empty_row(self, path, student):
        return {
            "submission": str(path),
            "student": student,
            "exercise": None,
            "claimed_exercise": None,
            "score": 0,
            "max_score": 0,
            "status": "error",
            "reason": "",
            "tasks": [],
            "notebook_errors": [],
            "flags": [],
            "seed": self.seed,
        }

    def error_row(self, path, exercise, reason, student=None):
        """The row of a submission that could not be graded, for `reason`."""
        row = self._empty_row(path, student)
        row["exercise"] = exercise
        row["reason"] = reason
        row["seconds"] = 0.0
        return clean_row(row)

    def grade(self, path, exercise=None, *, student=None, trust_metadata=False, submission_name=None,
              decided_by=None):
        """Grade one notebook; always returns its row of the report, never raises.

        The exercise is the instructor's decision: `exercise` (``--exercise``),
        else the course's naming pattern or the file's name. The notebook's
        metadata only cross-checks it, except with ``trust_metadata=True``
        (a student checking their own notebook).
        """
        start = time.monotonic()
        row = self._empty_row(submission_name or path, student)
        try:
            self._grade_into(row, path, exercise, student, trust_metadata, decided_by)
        except Exception as exc:  # the grader reports its own failure in the row
            row["status"] = "error"
            row["reason"] = f"grader error: {type(exc).__name__}: {exc}"
        row["seconds"] = round(time.monotonic() - start, 3)
        row = clean_row(row)
        # Composed from the cleaned parts, so its only line breaks are the grader's own.
        for t in row["tasks"]:
            t["feedback"] = task_text(t)
        return row

    def _intake(self, path, ex):
        tasks = [{"function": t.function, "forbid": list(t.forbid)} for t in ex.tasks] if ex else []
        return read_submission(path, tasks)

    def _grade_into(self, row, path, exercise, student, trust_metadata, decided_by):
        named_student, name, how = self.decide_exercise(path, exercise)
        how = decided_by or how
        row["student"] = student or named_student
        ex = self.exercises.get(name) if name else None
        try:
            sub = self._intake(path, ex)
            claimed = sub.claimed_exercise
            if ex is None and trust_metadata and claimed in self.exercises:
                ex, name, how = self.exercises[claimed], claimed, "notebook metadata"
                sub = self._intake(path, ex)
        except IntakeError as exc:
            row["reason"] = f"cannot grade this file: {exc}"
            return
        row["claimed_exercise"] = claimed
        if ex is None:
            row["reason"] = (f"cannot tell which exercise this is: pass --exercise, or name the file after the "
                             f"exercise (one of {', '.join(sorted(self.exercises))})")
            return
        row["exercise"] = name
        row["exercise_from"] = how
        if claimed is not None and claimed != name:
            row["flags"].append(f"the notebook's metadata names the exercise {claimed!r}, but it was handed in "
                                f"and graded as {name!r}")
        prepared = self.prepare(ex)
        row["max_score"] = sum(p.task.points for p in prepared)
        outcome = run_submission(
            sub.cells,
            [p.payload for p in prepared],
            cell_budget=self.timeout,
            total_timeout=self.total_timeout,
            limits=self.limits,
            sandbox=self.sandbox,
            packages=ex.packages,
            quota=self.quota,
        )
        row["tasks"] = [judge(p, outcome.tasks.get(p.task.function), sub.flags.get(p.task.function),
                              outcome.cell_errors, self._diagnose) for p in prepared]
        row["score"] = _points(sum(t["points"] for t in row["tasks"]))
        row["notebook_errors"] = [
            {"cell": i, "type": str(e.get("type")), "message": str(e.get("message", ""))[:500],
             "where": e.get("where", "")}
            for i, e in sorted(outcome.cell_errors.items())
        ]
        row["status"] = "graded"
        row["reason"] = _summary(row["tasks"], outcome.cell_errors, outcome.fatal)
        row["sandbox"] = outcome.sandbox
        row["restarts"] = outcome.restarts
        row["output"] = {
            "stdout_bytes": outcome.stdout_bytes,
            "stderr_bytes": outcome.stderr_bytes,
            "stdout_head": outcome.stdout[:OUTPUT_KEPT].decode("utf-8", "replace"),
            "stderr_head": outcome.stderr[:OUTPUT_KEPT].decode("utf-8", "replace"),
        }
        row["similarity"] = {"code_hash": sub.code_hash, "fingerprints": list(sub.fingerprints),
                             "functions": {k: list(v) for k, v in sub.function_fingerprints.items()}}

    def items(self, paths, exercise=None):
        """``{"path", "exercise", "student"}`` of each path, as the instructor's naming decides them."""
        out = []
        for p in paths:
            student, name, how = self.decide_exercise(p, exercise)
            out.append({"path": p, "exercise": name, "student": student, "decided_by": how})
        return out

    def grade_many(self, paths, jobs=1, exercise=None, on_row=None, executor=None):
        """Grade notebooks, `jobs` at a time (or on `executor`), each in its own processes; rows come back in order.

        `on_row(index, row)` is called as each submission finishes. `executor`
        is a callable ``executor(grader, items)`` yielding (index, row), such as
        :func:`camtheory.grading.executors.dask` with its cluster bound.
        """
        from camtheory.grading import executors

        paths = list(paths)
        items = self.items(paths, exercise)
        stream = executor(self, items) if executor is not None else executors.local(self, items, jobs)
        rows = [None] * len(paths)
        for i, row in stream:
            rows[i] = row
            if on_row:
                on_row(i, row)
        return rows


def _points(x):
    x = round(float(x), 6)
    return int(x) if x == int(x) else x


def summary_of(tasks, notebook_errors):
    """A row's reason from its task rows and its ``notebook_errors`` (as a report row holds them)."""
    return _summary(tasks, {e["cell"]: e for e in notebook_errors}, None)


def _summary(tasks, cell_errors, fatal):
    parts = []
    if fatal:
        parts.append(fatal)
    by_status = {}
    for t in tasks:
        if t["status"] != "passed":
            by_status.setdefault(t["status"], []).append(t["task"])
    for status, names in by_status.items():
        parts.append(f"{STATUSES[status]}: {', '.join(names)}")
    for index in sorted(cell_errors)[:3]:
        err = cell_errors[index]
        parts.append(f"cell {index} raised {err.get('type')}: {str(err.get('message', ''))[:120]}")
    if len(cell_errors) > 3:
        parts.append(f"{len(cell_errors) - 3} more cell error(s)")
    return "; ".join(parts)
