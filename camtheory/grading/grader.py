"""Grade submissions against the hidden tests: a grade is a function of the bytes, the seed and the hidden tests.

The :class:`Grader` is the hidden tests' source of checks for the grading
pipeline (:mod:`camtheory.grading.pipeline`, which runs the stages of every
submission): it decides the exercise from the instructor's naming, gives the
intake its static rules, and prepares every case of every check group with
the reference's answer to it and each misconception's answer: once per run
the cases every submission shares (fixed edge cases, the ladders of simple
inputs), and for each submission its own random cases, drawn from the course
seed, the student and the notebook's bytes, so that nobody can replay them.

Regrading the same bytes of the same student with the same course gives the
same report, apart from times.
"""

import hashlib
import json
import threading
from dataclasses import dataclass
from typing import Optional

from camtheory.grading import pipeline, wire
from camtheory.grading.course import Course, identify
from camtheory.grading.diagnose import make_diagnose
from camtheory.grading.pipeline import DEFAULT_TOTAL_TIMEOUT
from camtheory.grading.row import Fingerprints
from camtheory.grading.spec import expected_for, group_rng
from camtheory.grading.verify import STATUSES, Prepared, PreparedCase

__all__ = ["DEFAULT_TIMEOUT", "DEFAULT_TOTAL_TIMEOUT", "Grader", "STATUSES"]

#: Seconds each task (all its cases together) and each top-level cell may run.
DEFAULT_TIMEOUT = 10.0


class _Recorder:
    """A case generator's random generator that remembers whether anything was drawn from it."""

    def __init__(self, rng):
        self._rng = rng
        self.drawn = False

    def __getattr__(self, name):
        self.drawn = True
        return getattr(self._rng, name)


def _prepared_cases(task, group, cases, scored, mutants, public):
    return [PreparedCase(
        group=group.name,
        scored=scored,
        case=case,
        expected=expected_for(task.reference, case),
        mutants=tuple(expected_for(m, case, reference=False) for m in mutants),
        hidden=_call_key(case) not in public,
    ) for case in cases]


def _call_key(case):
    return json.dumps([wire.encode(tuple(case.args)), wire.encode(dict(case.kwargs))], sort_keys=True)


@dataclass(frozen=True)
class _GroupPlan:
    """One check group of a task as every submission gets it: its fixed cases, or None when they are random."""

    group: object
    fixed: Optional[tuple]
    ladder: tuple


@dataclass(frozen=True)
class _TaskPlan:
    task: object
    mutants: tuple
    public: frozenset
    groups: tuple


def plan_task(exercise, task, seed):
    """What every submission shares of a task: the ladders and the groups whose generator draws nothing.

    A group whose generator draws nothing from its random generator gives
    every submission the same cases (its fixed edge cases): they and their
    answers are prepared once. The others are drawn for each submission
    (:func:`prepare_task`).
    """
    mutants = tuple(m.mutant(task.reference) for m in task.misconceptions)
    public = frozenset(_call_key(c) for c in (task.examples() if task.examples else ()))
    groups = []
    for group in task.groups:
        rng = _Recorder(group_rng(seed, exercise.name, task.function, group.name))
        cases = list(group.cases(rng))
        fixed = None if rng.drawn else tuple(_prepared_cases(task, group, cases, True, mutants, public))
        ladder = tuple(_prepared_cases(task, group, group.simple() if group.simple else (), False, mutants, public))
        groups.append(_GroupPlan(group=group, fixed=fixed, ladder=ladder))
    return _TaskPlan(task=task, mutants=mutants, public=public, groups=tuple(groups))


def prepare_task(exercise, plan, seed, submission):
    """The task's cases for one submission (each group's scored cases, then its ladder), with their answers.

    The random cases are drawn from the course seed and `submission` (the
    student and the notebook's bytes): the same notebook of the same student
    gets the same cases in every run, a classmate or a changed notebook others.
    """
    cases = []
    for g in plan.groups:
        if g.fixed is None:
            rng = group_rng(seed, exercise.name, plan.task.function, g.group.name, submission)
            cases += _prepared_cases(plan.task, g.group, g.group.cases(rng), True, plan.mutants, plan.public)
        else:
            cases += g.fixed
        cases += g.ladder
    return cases


def submission_key(student, digest):
    """The bytes that, with the course seed, draw a submission's random cases: its student and its notebook."""
    return hashlib.sha256(f"{student or ''}\0{digest}".encode("utf-8", "replace")).digest()


def payload_of(task, cases, timeout):
    return {
        "name": task.function,
        "function": task.function,
        "budget": timeout,
        "cases": [{"args": wire.encode(tuple(pc.case.args)), "kwargs": wire.encode(dict(pc.case.kwargs))}
                  for pc in cases],
    }


class Grader(pipeline.Checks):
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
        self._plans = {}
        self._lock = threading.Lock()
        self.diagnose = make_diagnose(course.book_url)

    # -----------------------------------------------------------------------------------------

    def settings(self):
        """What decides the grades besides the submissions (recorded in the report)."""
        return {"course": self.course.name, "seed": self.seed, "timeout": self.timeout,
                "total_timeout": self.total_timeout, "tasks": list(self.only_tasks or ())}

    def tasks_of(self, exercise):
        return [t for t in exercise.tasks if self.only_tasks is None or t.function in self.only_tasks]

    def plans(self, exercise):
        """What every submission of `exercise` shares: ladders and fixed cases with their answers (once per run)."""
        with self._lock:
            if exercise.name not in self._plans:
                self._plans[exercise.name] = tuple(plan_task(exercise, t, self.seed) for t in self.tasks_of(exercise))
            return self._plans[exercise.name]

    def prepare(self, exercise, trip=None):
        """The tasks of `exercise` with the cases of the submission on `trip` and their answers.

        Without a trip (or a notebook's digest), the cases of an anonymous
        submission: what a test of the hidden tests needs.
        """
        sub = getattr(trip, "sub", None)
        key = submission_key(trip.row.student if trip else None, getattr(sub, "digest", ""))
        prepared = []
        for plan in self.plans(exercise):
            cases = tuple(prepare_task(exercise, plan, self.seed, key))
            prepared.append(Prepared(task=plan.task, cases=cases, payload=payload_of(plan.task, cases, self.timeout)))
        return tuple(prepared)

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

    def error_row(self, path, exercise, reason, student=None):
        """The row of a submission that could not be graded, for `reason`."""
        return pipeline.error_row(self, path, exercise, reason, student)

    def grade(self, path, exercise=None, *, student=None, trust_metadata=False, submission_name=None,
              decided_by=None):
        """Grade one notebook; always returns its :class:`~camtheory.grading.row.Row`, never raises.

        The exercise is the instructor's decision: `exercise` (``--exercise``),
        else the course's naming pattern or the file's name. The notebook's
        metadata only cross-checks it, except with ``trust_metadata=True``
        (a student checking their own notebook).
        """
        return pipeline.grade(self, path, exercise, student=student, trust_metadata=trust_metadata,
                              submission_name=submission_name, decided_by=decided_by)

    # What the pipeline asks of the hidden tests (pipeline.Checks) --------------------------------

    def decide(self, path, exercise):
        return self.decide_exercise(path, exercise)

    def resolve(self, name):
        return name if name in self.exercises else None

    def exercise(self, name):
        return self.exercises.get(name)

    def unknown_exercise(self):
        return (f"cannot tell which exercise this is: pass --exercise, or name the file after the "
                f"exercise (one of {', '.join(sorted(self.exercises))})")

    def rules(self, exercise):
        return [{"function": t.function, "forbid": list(t.forbid)} for t in exercise.tasks] if exercise else []

    def fingerprints(self, sub):
        return Fingerprints(code_hash=sub.code_hash, fingerprints=list(sub.fingerprints),
                            functions={k: list(v) for k, v in sub.function_fingerprints.items()})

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

