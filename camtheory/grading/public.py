"""Public checks: the notebooks' visible examples with their expected values, for a student release.

The instructor's grader writes them (``camtheory exercises release``): for
every task, the cases of its ``examples`` with the answers the reference
gives, as JSON in the wire format. In the release, ``camtheory check`` (and
``check()`` in the notebook) runs the student's notebook in the same sandbox
and compares with these answers; no hidden test, no reference, no solution
is needed or shipped.
"""

import json
from dataclasses import dataclass
from pathlib import Path

from camtheory.grading import pipeline, wire
from camtheory.grading.spec import Case, Expected, Group, Task, close, expected_for, symbolic
from camtheory.grading.verify import Prepared, PreparedCase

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
                "args": wire.encode(tuple(case.args)),
                "kwargs": wire.encode(dict(case.kwargs)),
                "note": case.note,
                "evaluate": dict(case.evaluate) if case.evaluate else None,
                "expected": {"error": exp.error} if exp.error else {"value": wire.encode(exp.value)},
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
            case = Case(args=wire.decode(c["args"]), kwargs=wire.decode(c["kwargs"]), note=c.get("note", ""),
                        evaluate=c.get("evaluate"))
            e = c["expected"]
            exp = Expected(error=e["error"]) if "error" in e else Expected(value=wire.decode(e["value"]))
            cases.append(PreparedCase(group=GROUP, scored=True, case=case, expected=exp, hidden=False))
        payload = {"name": task.function, "function": task.function, "budget": timeout,
                   "cases": [{"args": c["args"], "kwargs": c["kwargs"]} for c in t["cases"]]}
        out.append(Prepared(task=task, cases=tuple(cases), payload=payload))
    return out


@dataclass(frozen=True)
class PublicExercise:
    """An exercise of a release: its name, the packages it grants, its checks document."""

    name: str
    packages: tuple
    doc: dict


class PublicChecks(pipeline.Checks):
    """A student release's public checks (``checks/<exercise>.json``), as the pipeline grades against them.

    The notebook is the student's own, so its metadata names the exercise
    first (then its file name); each task counts its checks, not points.
    """

    mode = "public"
    verb = "check"
    metadata_first = True

    def __init__(self, course, timeout=None):
        self.course = course
        self.timeout = float(course.timeout if timeout is None else timeout)

    def decide(self, path, exercise):
        return None, self.resolve(exercise or Path(path).stem.split(" ")[0]), "file name"

    def resolve(self, name):
        return self.course.resolve_exercise(name)

    def exercise(self, name):
        file = self.course.checks_dir / f"{name}.json" if name and self.course.checks_dir else None
        if file is None or not file.is_file():
            return None
        doc = json.loads(file.read_text(encoding="utf-8"))
        return PublicExercise(name=name, packages=tuple(doc.get("packages", ("numpy",))), doc=doc)

    def unknown_exercise(self):
        return f"no public checks for this notebook in {self.course.checks_dir}"

    def prepare(self, exercise, trip):
        return _prepared(exercise.doc, self.timeout)

    def scored(self, task):
        return pipeline.count_checks(task)


def check_public(course, path, timeout=None):
    """Run a notebook against its exercise's public checks; return its report row (``mode: public``)."""
    return pipeline.grade(PublicChecks(course, timeout), path)
