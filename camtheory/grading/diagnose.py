"""Feedback that teaches: the simplest failing case, and the misconception behind a failure.

For a failed check group the grader looks at two things it already has:

* the group's ladder of simple inputs (never scored, and run only for a task
  one of whose scored cases failed, after them): the first one that fails is
  the simplest failing case, shown with at most four significant digits so
  that the student can redo it by hand;
* the task's catalogue of misconceptions: each is a mutant of the reference
  whose answers the grader computed on every case. When the student's
  outputs agree with a mutant on every failing case of the group, the
  feedback names the misconception and the book section that explains it.
  If several agree there, the one that agrees with the student on the most
  cases overall is named (the catalogue's tests keep the mutants apart).
"""

from camtheory.grading.row import Found
from camtheory.grading.verify import judge_case, warned


def _mutant_agrees(task, pc, k, outcome, raw):
    exp = pc.mutants[k] if k < len(pc.mutants) else None
    if exp is None:
        return False
    if exp.error is not None and not exp.error.startswith("ValueError"):
        return False  # the mutant itself broke on this input: it explains nothing here
    status, _ = judge_case(task, pc.case, exp, outcome, warned(raw), describe=False)
    return status is None


def misconception_of(task, failing, everything):
    """Index of the misconception that explains `failing` (list of (pc, outcome, raw)), or None."""
    if not task.misconceptions or not failing:
        return None
    best, best_score = None, -1
    for k in range(len(task.misconceptions)):
        if not all(_mutant_agrees(task, pc, k, outcome, raw) for pc, outcome, raw in failing):
            continue
        score = sum(_mutant_agrees(task, pc, k, outcome, raw) for pc, outcome, raw in everything)
        if score > best_score:
            best, best_score = k, score
    return best


def describe_misconception(m, book_url=""):
    return Found(name=m.name, explain=m.explain, section=m.section.text(), url=m.section.url(book_url))


def make_diagnose(book_url=""):
    """The ``diagnose(prep, group, outcomes)`` callable of :func:`camtheory.grading.verify.judge`."""

    def diagnose(prep, group, outcomes):
        # outcomes: (prepared case, outcome, status, a callable giving its detail or None, raw) of each case
        task = prep.task
        simplest = None
        failing, everything = [], []
        for pc, outcome, status, detail, raw in outcomes:
            if outcome[0] == "error" and outcome[1].get("not_implemented"):
                continue
            everything.append((pc, outcome, raw))
            if pc.group != group or status is None:
                continue
            failing.append((pc, outcome, raw))
            if not pc.scored and simplest is None:
                simplest = detail()
        k = misconception_of(task, failing, everything)
        found = describe_misconception(task.misconceptions[k], book_url) if k is not None else None
        return simplest, found

    return diagnose
