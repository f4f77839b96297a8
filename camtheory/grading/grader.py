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
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Optional

from camtheory.grading import forkserver, pipeline, wire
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


class MutantAnswers(Sequence):
    """The answers of a task's misconceptions (their mutants) to one case, each computed when it is first read.

    Only a failed check group is diagnosed (:mod:`camtheory.grading.diagnose`),
    so most submissions never need them: computing every mutant's answer to
    every case beforehand was most of the cost of preparing a submission.
    """

    def __init__(self, mutants, case):
        self._mutants, self._case = tuple(mutants), case
        self._answers = [None] * len(self._mutants)

    def __len__(self):
        return len(self._mutants)

    def __getitem__(self, k):
        if isinstance(k, slice):
            return tuple(self[i] for i in range(len(self))[k])
        if self._answers[k] is None:
            self._answers[k] = expected_for(self._mutants[k], self._case, reference=False)
        return self._answers[k]


def _prepared_cases(task, group, cases, scored, mutants, public):
    out = []
    for case in cases:
        call = _wire_call(case)
        out.append(PreparedCase(group=group.name, scored=scored, case=case, expected=expected_for(task.reference, case),
                                mutants=MutantAnswers(mutants, case), hidden=_call_key(call) not in public,
                                wire_call=call))
    return out


def _wire_call(case):
    """The case's arguments as the child gets them: ``{"args", "kwargs"}`` in the wire format (encoded once)."""
    return {"args": wire.encode(tuple(case.args)), "kwargs": wire.encode(dict(case.kwargs))}


def _call_key(call):
    return json.dumps([call["args"], call["kwargs"]], sort_keys=True)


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
    public = frozenset(_call_key(_wire_call(c)) for c in (task.examples() if task.examples else ()))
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

    The child is asked for the scored cases first and for the ladders only where one of them fails
    (:func:`prepared_task`); the order here is the feedback's (a group's simplest case is its first that fails).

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
        "cases": [pc.wire_call or _wire_call(pc.case) for pc in cases],
    }


def prepared_task(task, cases, timeout):
    """The :class:`Prepared` task: its scored cases asked for first, its ladder only when one of them fails."""
    ladder = [pc for pc in cases if not pc.scored]
    return Prepared(task=task, cases=tuple(cases), payload=payload_of(task, [pc for pc in cases if pc.scored], timeout),
                    ladder=payload_of(task, ladder, timeout) if ladder else None)


def start_fork_servers(grants=(("numpy",),), fork_server=None):
    """Start one grading zygote per import grant in `grants`, unless they run.

    Each imports in a process of its own: started before the hidden tests load
    (``camtheory grade`` starts those the hidden tests declare, see
    :func:`camtheory.grading.spec.declared_grants`), they use the core that
    the grading process's own start leaves idle. The intake zygote starts
    when it is first needed: a grading child reads its own notebook wherever
    the file's name decides the exercise.
    """
    if not forkserver.enabled(fork_server):
        return
    from camtheory.grading.runner import grading_zygote

    for packages in grants:
        grading_zygote(packages).start()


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
    fork_server : bool, optional
        Fork the children from zygotes (:mod:`camtheory.grading.forkserver`), or
        start a process of its own for each (False: ``--process-per-submission``).
        By default the platform's choice, unless ``CAMTHEORY_FORK_SERVER=0``.
    """

    def __init__(self, course=None, *, hidden_dir=None, timeout=None, total_timeout=DEFAULT_TOTAL_TIMEOUT,
                 seed=None, sandbox=True, limits=None, quota=None, tasks=None, fork_server=None):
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
        self.fork_server = forkserver.enabled(fork_server)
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
            prepared.append(prepared_task(plan.task, cases, self.timeout))
        return tuple(prepared)

    def decide_exercise(self, path, exercise=None, root=None):
        """(student, exercise, how) that the instructor's naming decides for `path` (found in the folder `root`)."""
        student, named = identify(path, self.course, root=root)
        if exercise is not None:
            resolved = self.course.resolve_exercise(exercise)
            if resolved is None:
                raise ValueError(f"exercise must be one of {', '.join(sorted(self.exercises))}, got {exercise!r}")
            return student, resolved, "given"
        return student, named, "file name" if named else None

    def start_fork_servers(self):
        """Start the zygotes this grader's exercises fork from (intake, and one per import grant), unless they run.

        They import numpy and sympy in the background while the grading
        process gets ready; without fork servers, nothing happens.
        """
        start_fork_servers(sorted({tuple(ex.packages) for ex in self.exercises.values()}), self.fork_server)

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
        from camtheory.grading.feedback import UNKNOWN_EXERCISE

        return (f"{UNKNOWN_EXERCISE}: pass --exercise, or name the file after the "
                f"exercise (one of {', '.join(sorted(self.exercises))})")

    def rules(self, exercise):
        return [{"function": t.function, "forbid": list(t.forbid)} for t in exercise.tasks] if exercise else []

    def fingerprints(self, sub):
        return Fingerprints(code_hash=sub.code_hash, fingerprints=list(sub.fingerprints),
                            functions={k: list(v) for k, v in sub.function_fingerprints.items()})

    def items(self, paths, exercise=None, roots=None):
        """``{"path", "exercise", "student"}`` of each path, as the instructor's naming decides them.

        `roots` gives each path's submissions folder (see :func:`camtheory.grading.run.collect`).
        """
        out = []
        for p, root in zip(paths, roots or [None] * len(paths)):
            student, name, how = self.decide_exercise(p, exercise, root)
            out.append({"path": p, "exercise": name, "student": student, "decided_by": how})
        return out

    def grade_many(self, paths, jobs=1, exercise=None, on_row=None, executor=None, roots=None):
        """Grade notebooks, `jobs` at a time (or on `executor`), each in its own processes; rows come back in order.

        `on_row(index, row)` is called as each submission finishes. `executor`
        is a callable ``executor(grader, items)`` yielding (index, row), such as
        :func:`camtheory.grading.executors.dask` with its cluster bound.
        """
        from camtheory.grading import executors

        paths = list(paths)
        if executor is None:
            self.start_fork_servers()
        items = self.items(paths, exercise, roots)
        stream = executor(self, items) if executor is not None else executors.local(self, items, jobs)
        rows = [None] * len(paths)
        for i, row in stream:
            rows[i] = row
            if on_row:
                on_row(i, row)
        return rows

