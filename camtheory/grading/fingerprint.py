"""What decides a grade, written down as digests, so that ``--resume`` and ``--task`` keep only rows that still hold.

A submission's row is a function of

* the submission's bytes, and the student and exercise the instructor's naming
  decides for it (``--exercise``, the naming pattern); with the course seed,
  the student and the bytes also draw the submission's random cases;
* for each task of that exercise: its check groups and points, the code that
  draws and answers its cases (the groups' generators and ladders, the
  reference, each misconception), its comparison and its rules;
* the time limits, and the code that grades: camtheory's own sources (the
  grader and the reference implementations) and the versions of Python,
  numpy and sympy.

:class:`Fingerprinter` digests all of it: ``{"base": ..., "tasks": {task:
...}}`` per submission, one digest per task so that ``--task NAME`` can keep
the other tasks of a row whose own tests are unchanged. A task's digest also
holds the cases an anonymous submission gets, with the reference's and each
misconception's answers (prepared once per run), so that a change anywhere in
what answers a case shows even where the code that changed is not the task's
own. A row is kept only when every digest it recorded matches the one computed
now. The roster is recorded in the run's settings (:func:`run_fingerprint`)
but decides no row: the gradebook is made anew from the rows in every run.
"""

import hashlib
import json
import sys
from importlib import metadata
from pathlib import Path


_ENGINE = None


def digest(obj):
    """SHA-256 (hex) of a JSON-able object, keys sorted."""
    text = json.dumps(obj, sort_keys=True, separators=(",", ":"), default=_stable)
    return hashlib.sha256(text.encode("utf-8", "surrogatepass")).hexdigest()


def _stable(value):
    """A value of a prepared case as text that is the same in every run and changes with any bit of it.

    Not the wire format (it shortens long strings and lists, which a digest must not) nor numpy's repr (it rounds
    to 8 digits and elides large arrays): arrays by dtype, shape and the hash of their bytes, floats by their
    round-trip repr, sympy objects by ``srepr``, containers item by item.
    """
    return json.dumps(_canonical(value), sort_keys=True)


def _canonical(value):
    import numpy as np

    if value is None or isinstance(value, (bool, str)):
        return [type(value).__name__, value]
    if isinstance(value, int):
        return ["int", str(value)]  # any size: JSON numbers are doubles
    if isinstance(value, (float, complex)):
        return [type(value).__name__, repr(value)]
    if isinstance(value, (np.ndarray, np.generic)):
        a = np.asarray(value)
        if a.dtype.hasobject:
            return ["object-array", list(a.shape), [_canonical(x) for x in a.ravel().tolist()]]
        return ["ndarray" if isinstance(value, np.ndarray) else "np-scalar", a.dtype.str, list(a.shape),
                hashlib.sha256(np.ascontiguousarray(a).tobytes()).hexdigest()]
    if isinstance(value, (tuple, list)):
        return [type(value).__name__, [_canonical(x) for x in value]]
    if isinstance(value, dict):
        return ["dict", sorted([repr(k), _canonical(v)] for k, v in value.items())]
    if type(value).__module__.startswith("sympy"):
        import sympy as sp

        return ["sympy", sp.srepr(value)]
    return [type(value).__qualname__, repr(value)]


def _code(fn, seen=None):
    """What a function computes: its code and constants, its closure, and the functions of its module it calls.

    A comparison of a hidden-test module may call a helper of that module; the
    helper's code is followed too (each function once), so that editing it
    changes the digest although no expected answer changes.
    """
    if fn is None:
        return None
    seen = set() if seen is None else seen
    code = getattr(fn, "__code__", None)
    out = {"name": getattr(fn, "__qualname__", repr(fn)), "tolerance": list(getattr(fn, "tolerance", ()) or ())}
    if code is None or id(code) in seen:
        return out
    seen.add(id(code))
    out["code"] = _code_object(code)
    out["closure"] = [_cell(c, seen) for c in (getattr(fn, "__closure__", None) or ())]
    module, namespace = getattr(fn, "__module__", None), getattr(fn, "__globals__", {})
    helpers = {}
    for name in _names(code):
        value = namespace.get(name)
        if callable(value) and getattr(value, "__module__", None) == module and hasattr(value, "__code__"):
            helpers[name] = _code(value, seen)
    out["helpers"] = helpers
    return out


def _names(code):
    names = set(code.co_names)
    for const in code.co_consts:
        if hasattr(const, "co_code"):
            names.update(_names(const))
    return sorted(names)


def _code_object(code):
    consts = [_code_object(c) if hasattr(c, "co_code") else repr(c) for c in code.co_consts]
    return {"co": code.co_code.hex(), "consts": consts, "names": list(code.co_names)}


def _cell(cell, seen):
    try:
        value = cell.cell_contents
    except ValueError:
        return None
    return _code(value, seen) if callable(value) else repr(value)


def engine_digest():
    """Digest of camtheory's own code (the grader and the references) and of the versions that run it."""
    global _ENGINE
    if _ENGINE is None:
        package = Path(__file__).resolve().parents[1]
        sources = {p.relative_to(package).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
                   for p in sorted(package.rglob("*.py"))}
        versions = {"python": list(sys.version_info[:3])}
        for name in ("numpy", "sympy"):
            try:
                versions[name] = metadata.version(name)
            except metadata.PackageNotFoundError:
                versions[name] = None
        _ENGINE = digest({"sources": sources, "versions": versions})
    return _ENGINE


def task_fingerprint(prepared):
    """Digest of one prepared task (:class:`camtheory.grading.verify.Prepared`): everything its points depend on."""
    task = prepared.task
    cases = []
    for pc in prepared.cases:
        exp = pc.expected
        cases.append({
            "group": pc.group, "scored": pc.scored, "args": _stable(tuple(pc.case.args)),
            "kwargs": _stable(dict(pc.case.kwargs)), "evaluate": _stable(pc.case.evaluate), "note": pc.case.note,
            "expected": [_stable(exp.value), exp.error, exp.warned],
        })  # the misconceptions' answers follow from their code (made_by) and the cases: not computed here
    return digest({
        "function": task.function,
        "groups": [[g.name, g.points, _code(g.cases), _code(g.simple)] for g in task.groups],
        "reference": _code(task.reference),
        "made_by": [_code(m.make) for m in task.misconceptions],
        "compare": _code(task.comparator()),
        "warns": task.warns, "symbolic": task.symbolic, "forbid": list(task.forbid),
        "misconceptions": [[m.name, m.explain, m.section.page, m.section.label] for m in task.misconceptions],
        "budget": prepared.payload.get("budget"),
        "cases": cases,
    })


class Fingerprinter:
    """The fingerprints of one run's submissions, as `grader` grades them (each task's digest computed once)."""

    def __init__(self, grader):
        self.grader = grader
        self._tasks = {}

    def tasks(self, exercise):
        """``{task: digest}`` of `exercise` (an Exercise of the grader)."""
        if exercise.name not in self._tasks:
            self._tasks[exercise.name] = {p.task.function: task_fingerprint(p) for p in self.grader.prepare(exercise)}
        return self._tasks[exercise.name]

    def row(self, item, submission_digest):
        """``{"base", "tasks"}`` of the submission `item` (path, student, exercise, decided_by)."""
        grader = self.grader
        base = {
            "engine": engine_digest(), "seed": grader.seed, "timeout": grader.timeout,
            "total_timeout": grader.total_timeout, "pattern": grader.course.pattern, "student": item.get("student"),
            "exercise": item.get("exercise"), "decided_by": item.get("decided_by"), "submission": submission_digest,
        }
        ex = grader.exercises.get(item.get("exercise")) if item.get("exercise") else None
        if ex is None:
            return {"base": digest(base), "tasks": {}}
        base["packages"] = list(ex.packages)
        return {"base": digest(base), "tasks": dict(self.tasks(ex))}


def matches(old, new, tasks=None):
    """Whether the recorded fingerprint `old` (a row's :class:`Decided`) matches `new` on the base and on `tasks`.

    Without `tasks`, every task must match (and the same tasks be there).
    """
    if old is None or old.get("base") != new["base"] or not isinstance(old.get("tasks"), dict):
        return False
    if tasks is None:
        return old["tasks"] == new["tasks"]
    return set(old["tasks"]) == set(new["tasks"]) and all(old["tasks"][t] == new["tasks"][t] for t in tasks)


def run_fingerprint(grader, roster_path=None):
    """The digests of a whole run, for its report: the engine, the seed, the limits, the naming, each exercise, the roster."""
    roster = None
    if roster_path is not None:
        try:
            roster = hashlib.sha256(Path(roster_path).read_bytes()).hexdigest()
        except OSError:
            roster = None
    return {"engine": engine_digest(), "seed": grader.seed, "timeout": grader.timeout,
            "total_timeout": grader.total_timeout, "pattern": grader.course.pattern, "roster": roster}
