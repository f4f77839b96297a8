"""Public checks: the notebooks' visible examples with their expected values, for a student release.

The instructor's grader writes them (``camtheory exercises release``): for
every task, the cases of its ``examples`` with the answers the reference
gives, as JSON in the wire format. In the release, ``camtheory check`` (and
``check()`` in the notebook) runs the student's notebook in the same sandbox
and compares with these answers; no hidden test, no reference, no solution
is needed or shipped.
"""

import json
from pathlib import Path

from camtheory.grading import _child
from camtheory.grading.intake import IntakeError, read_submission
from camtheory.grading.runner import run_submission
from camtheory.grading.sanitize import clean_row
from camtheory.grading.spec import Case, Expected, Group, Task, close, expected_for, symbolic
from camtheory.grading.verify import Prepared, PreparedCase, judge

PUBLIC_VERSION = 1
GROUP = "examples of the notebook"


def _tolerance(task):
    compare = task.comparator()
    return list(getattr(compare, "tolerance", (1e-7, 1e-9)))


def public_checks(exercise):
    """The JSON document of an exercise's public checks (cases and expected answers)."""
    tasks = []
    for task in exercise.tasks:
        cases = []
        for case in (task.examples() if task.examples else ()):
            exp = expected_for(task.reference, case)
            cases.append({
                "args": _child.encode(tuple(case.args)),
                "kwargs": _child.encode(dict(case.kwargs)),
                "note": case.note,
                "evaluate": dict(case.evaluate) if case.evaluate else None,
                "expected": {"error": exp.error} if exp.error else {"value": _child.encode(exp.value)},
            })
        tasks.append({"function": task.function, "points": task.points, "symbolic": task.symbolic,
                      "tolerance": _tolerance(task), "cases": cases})
    return {"version": PUBLIC_VERSION, "exercise": exercise.name, "title": exercise.title,
            "packages": list(exercise.packages), "tasks": tasks}


def _prepared(doc, timeout):
    out = []
    for t in doc["tasks"]:
        rtol, atol = t["tolerance"]
        compare = symbolic(rtol, atol) if t["symbolic"] else close(rtol, atol)
        task = Task(function=t["function"], reference=None, compare=compare, symbolic=t["symbolic"],
                    groups=[Group(GROUP, max(len(t["cases"]), 1), cases=lambda rng: ())])
        cases = []
        for c in t["cases"]:
            case = Case(args=_child.decode(c["args"]), kwargs=_child.decode(c["kwargs"]), note=c.get("note", ""),
                        evaluate=c.get("evaluate"))
            e = c["expected"]
            exp = Expected(error=e["error"]) if "error" in e else Expected(value=_child.decode(e["value"]))
            cases.append(PreparedCase(group=GROUP, scored=True, case=case, expected=exp))
        payload = {"name": task.function, "function": task.function, "budget": timeout,
                   "cases": [{"args": c["args"], "kwargs": c["kwargs"]} for c in t["cases"]]}
        out.append(Prepared(task=task, cases=tuple(cases), payload=payload))
    return out


def check_public(course, path, timeout=None):
    """Run a notebook against its exercise's public checks; return a report row (``mode: public``)."""
    timeout = course.timeout if timeout is None else timeout
    row = {"submission": str(path), "exercise": None, "score": 0, "max_score": 0, "status": "error", "reason": "",
           "tasks": [], "notebook_errors": [], "flags": [], "mode": "public"}
    try:
        sub = read_submission(path)
    except IntakeError as exc:
        row["reason"] = f"cannot check this file: {exc}"
        return clean_row(row)
    name = course.resolve_exercise(sub.claimed_exercise) or course.resolve_exercise(Path(path).stem.split(" ")[0])
    file = course.checks_dir / f"{name}.json" if name else None
    if file is None or not file.is_file():
        row["reason"] = f"no public checks for this notebook in {course.checks_dir}"
        return clean_row(row)
    doc = json.loads(file.read_text(encoding="utf-8"))
    prepared = _prepared(doc, timeout)
    outcome = run_submission(sub.cells, [p.payload for p in prepared], cell_budget=timeout, total_timeout=120,
                             packages=doc.get("packages", ("numpy",)))
    row["exercise"] = name
    row["tasks"] = [judge(p, outcome.tasks.get(p.task.function), None, outcome.cell_errors) for p in prepared]
    for t in row["tasks"]:  # the public checks count checks, not points
        t["max_points"] = t["cases_total"]
        t["points"] = t["cases_passed"]
    row["score"] = sum(t["points"] for t in row["tasks"])
    row["max_score"] = sum(t["max_points"] for t in row["tasks"])
    row["notebook_errors"] = [{"cell": i, "type": str(e.get("type")), "message": str(e.get("message", ""))[:500],
                               "where": e.get("where", "")} for i, e in sorted(outcome.cell_errors.items())]
    row["status"] = "graded"
    return clean_row(row)
