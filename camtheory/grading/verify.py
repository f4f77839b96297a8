"""Judge a task in the grading process: decode the child's outputs, compare, score each group.

Nothing from the child is trusted but as data: every output is decoded by
:func:`camtheory.grading.wire.decode` (which validates the wire format),
a sympy answer is parsed by :mod:`camtheory.grading.symtext`, and every
comparison is made here against answers this process computed itself.
"""

import time
from dataclasses import dataclass

import numpy as np

from camtheory.grading import wire
from camtheory.grading.row import Detail, GroupResult, TaskResult, points
from camtheory.grading.spec import NOISE, SCALAR_NOISE, denoised, number_text  # noqa: F401 (re-exported)
from camtheory.grading.symtext import SympyAnswer

#: Seconds the grading process spends judging one submission's answers, all its tasks together.
JUDGE_SECONDS = 60.0
#: Task statuses, from best to worst, and how the feedback names them.
STATUSES = {
    "passed": "passed",
    "partial": "partly right",
    "failed": "wrong answer",
    "not_implemented": "not implemented",
    "missing": "not defined",
    "error": "raised an error",
    "timeout": "time limit exceeded",
    "crashed": "ended the process",
    "flagged": "breaks a rule of the task",
    "not_run": "not run",
}


@dataclass(frozen=True)
class PreparedCase:
    """One call of a task with everything the grading process knows about it.

    ``group`` names the check group; ``scored`` is False for the group's
    ladder of simple inputs (feedback only). ``expected`` is the reference's
    answer, ``mutants`` the answer of each misconception of the task, in order.
    ``hidden`` is False for a call that is one of the notebook's public
    examples, True for every other case of the hidden tests. ``wire_call``
    is the call as the child gets it (``{"args", "kwargs"}`` encoded), where
    it was encoded already.
    """

    group: str
    scored: bool
    case: object
    expected: object
    mutants: tuple = ()
    hidden: bool = True
    wire_call: object = None


@dataclass(frozen=True)
class Prepared:
    """A task with its prepared cases and the requests sent to the child.

    ``payload`` asks for the scored cases, in order; ``ladder``, sent only
    when one of them fails (:func:`needs_ladder`), for the ladder cases in
    order (None: the task has no ladder).
    """

    task: object
    cases: tuple
    payload: dict
    ladder: dict = None


# ---------------------------------------------------------------------------------------------
# Formatting values and calls for feedback
# ---------------------------------------------------------------------------------------------


def fmt(value, limit=400, digits=4):
    """Short, readable text of an input or output value, as a person reads it.

    Numbers have at most `digits` significant digits, and rounding noise is 0:
    in an array or a tuple of numbers, an entry below ``NOISE`` times the
    largest one beside it; a number alone, below ``SCALAR_NOISE``
    (:func:`camtheory.grading.spec.denoised`). ``-0`` is ``0``.
    """
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "fc":
            body = np.array2string(denoised(value), separator=", ", threshold=24, max_line_width=100,
                                   formatter={"float_kind": lambda x: number_text(x, digits),
                                              "complex_kind": lambda x: number_text(x, digits)})
        else:
            body = np.array2string(value, separator=", ", threshold=24, max_line_width=100)
        text = f"array({body})"
    elif isinstance(value, (bool, np.bool_)):
        text = repr(bool(value))
    elif isinstance(value, (float, np.floating, complex, np.complexfloating)):
        text = number_text(denoised(value).item(), digits)
    elif isinstance(value, tuple) and value and all(_is_real(v) for v in value):
        text = "(" + ", ".join(number_text(x, digits) for x in denoised([float(v) for v in value]).tolist()) + \
            ("," if len(value) == 1 else "") + ")"
    elif isinstance(value, tuple):
        text = "(" + ", ".join(fmt(v, limit, digits) for v in value) + ("," if len(value) == 1 else "") + ")"
    elif isinstance(value, list):
        text = "[" + ", ".join(fmt(v, limit, digits) for v in value) + "]"
    elif isinstance(value, dict):
        text = "{" + ", ".join(f"{k!r}: {fmt(v, limit, digits)}" for k, v in value.items()) + "}"
    elif type(value).__name__ == "SympyInput":
        text = value.text
    else:
        text = repr(value)
    text = " ".join(text.split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _is_real(v):
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))


def describe_call(task, case, digits=4):
    parts = [fmt(a, 160, digits) for a in case.args] + [f"{k}={fmt(v, 160, digits)}" for k, v in case.kwargs.items()]
    text = f"{task.function}({', '.join(parts)})"
    if case.evaluate:
        text += " evaluated at " + ", ".join(f"{k}={fmt(float(v), digits=digits)}" for k, v in case.evaluate.items())
    return text


def describe_expected(exp):
    if exp.error is not None:
        return f"a ValueError ({exp.error[:200]})" if exp.error.startswith("ValueError") else exp.error[:200]
    return fmt(exp.value)


# ---------------------------------------------------------------------------------------------
# One case
# ---------------------------------------------------------------------------------------------


def decode_result(task, raw, parsed=None):
    """The child's output of one case: ("ok", value) | ("error", info) | ("unreadable", why).

    `parsed` (a dict) keeps each sympy answer's parse by its text, for the other cases of the task.
    """
    if not isinstance(raw, dict):
        return "unreadable", "the grader received no readable result"
    err = raw.get("error")
    if isinstance(err, dict):
        return "error", err
    if "ok" not in raw:
        return "unreadable", "the grader received no readable result"
    try:
        got = wire.decode(raw["ok"])
    except wire.WireError as exc:
        return "unreadable", f"it returned a value the grader cannot read ({exc})"
    if isinstance(got, wire.SympyText):
        if parsed is None:
            return "ok", SympyAnswer(got.text)
        if got.text not in parsed:
            parsed[got.text] = SympyAnswer(got.text)  # read-only once made: one parse serves every case
        got = parsed[got.text]
    return "ok", got


def judge_case(task, case, exp, outcome, warnings_seen=(), describe=True):
    """(status, detail) of one case against `exp`; status None when the case passes.

    `outcome` is :func:`decode_result`'s answer. The same function judges a
    student against the reference and against a misconception's mutant.
    With ``describe=False`` a case that passes has no detail (None): its
    texts are written only where a feedback shows them.
    """
    status, fields = _verdict(task, case, exp, outcome, warnings_seen)
    if status is None and not describe:
        return None, None
    return status, _detail(task, case, exp, outcome, fields)


def _detail(task, case, exp, outcome, fields):
    detail = Detail(call=describe_call(task, case), note=case.note, expected=describe_expected(exp))
    kind, got = outcome
    if kind == "ok":
        detail["got"] = fmt(got)
    for key, value in fields.items():
        detail[key] = value
    return detail


def _verdict(task, case, exp, outcome, warnings_seen):
    """(status, the detail's fields besides the call, the expected and an answer's text) of one case."""
    kind, got = outcome
    if kind == "unreadable":
        return "error", {"reason": got}
    if kind == "error":
        etype = str(got.get("type", "Exception"))[:100]
        emsg = str(got.get("message", ""))[:300]
        where = f" ({got['where']})" if isinstance(got.get("where"), str) else ""
        fields = {"got": f"{etype}: {emsg}{where}"}
        if got.get("timeout"):
            return "timeout", {**fields, "reason": "it did not finish within the time limit"}
        if got.get("not_implemented"):
            stub = got.get("stub") if isinstance(got.get("stub"), str) else None
            fields["stub"] = stub
            if stub and stub != task.function:
                fields["reason"] = (f"{task.function} calls {stub}, which is not implemented yet "
                                    f"(it raises NotImplementedError)")
            else:
                fields["reason"] = f"{task.function} is not implemented yet: it raises NotImplementedError"
            return "not_implemented", fields
        if exp.error is not None and exp.error.startswith("ValueError"):
            if got.get("value_error"):
                return None, fields
            return "failed", {**fields, "reason": "it should raise ValueError for this input"}
        if etype == "SystemExit":
            return "error", {**fields, "reason": f"it called sys.exit({got.get('exit', '')}){where}"}
        return ("failed" if exp.error is not None else "error"), {**fields, "reason": f"it raised {etype}"}
    if exp.error is not None:
        return "failed", {"reason": ("it should raise ValueError for this input" if exp.error.startswith("ValueError")
                                     else "the expected outcome here is an error")}
    reason = task.comparator()(exp.value, got, case)
    if reason:
        return "failed", {"reason": reason}
    if task.warns and exp.warned and not warnings_seen:
        return "failed", {"reason": "the result is right, but it should also warn (warnings.warn)"}
    return None, {}


def warned(raw):
    """Whether the child saw a warning during the case (names of the warning's classes)."""
    if not isinstance(raw, dict):
        return False
    return any(isinstance(w, list) and "Warning" in w for w in raw.get("warnings", []) if isinstance(w, list))


# ---------------------------------------------------------------------------------------------
# One task
# ---------------------------------------------------------------------------------------------


def _task_row(prep, flags):
    task = prep.task
    return TaskResult(
        task=task.function,
        max_points=task.points,
        summary=f"{task.function} was not run",
        groups=[GroupResult(name=g.name, max_points=g.points) for g in task.groups],
        flags=list(flags or ()),
        flagged=bool(flags),
        cases_total=sum(1 for c in prep.cases if c.scored),
    )


def _cell_hint(cell_errors):
    for index in sorted(cell_errors):
        err = cell_errors[index]
        return f"; cell {index} raised {err.get('type')}: {str(err.get('message', ''))[:200]}"
    return ""


def _ended(name, raw, cell_errors):
    """(status, summary) of a task whose run gave no answers to judge (killed, missing, the reference), or None."""
    if "killed" in raw:
        return ("timeout" if raw.get("timeout") else "crashed", f"while running {name}: {raw['killed']}")
    if raw.get("missing"):
        return ("missing", f"{name} is not defined in the notebook{_cell_hint(cell_errors)}")
    if "not_callable" in raw:
        return ("missing", f"{name} should be a function, but it is {raw['not_callable']}")
    if str(raw.get("module", "")).split(".")[0] == "camtheory":
        return ("flagged", f"{name} is the camtheory reference function itself; write it yourself with numpy")
    return None


class _Later:
    """A failed case's detail, written when a feedback shows it (a group shows its first failure and ladder case)."""

    __slots__ = ("_fields", "_detail")

    def __init__(self, task, pc, outcome, fields):
        self._fields, self._detail = (task, pc, outcome, fields), None

    def __call__(self):
        if self._detail is None:
            task, pc, outcome, fields = self._fields
            self._detail = _detail(task, pc.case, pc.expected, outcome, fields)
            self._detail.hidden = pc.hidden
        return self._detail


def _judged(task, cases, raw, deadline):
    """(prepared case, outcome, status, its detail or None where it passed, raw result) of each of `cases`.

    `raw` is the task_end event whose results answer `cases`, one by one. A
    detail is a callable that writes it (:class:`_Later`): only a few are read.
    """
    results = raw.get("results") if isinstance(raw.get("results"), list) else []
    out, parsed = [], {}
    for i, pc in enumerate(cases):
        seen = ()
        if deadline is not None and time.monotonic() > deadline:
            outcome = ("unreadable", f"the grader stopped judging this submission's answers: checking them took "
                                     f"longer than {JUDGE_SECONDS:g} s")
        elif i >= len(results):
            outcome = ("unreadable", f"no result for this case (the task stopped after {len(results)} calls)")
        else:
            outcome, seen = decode_result(task, results[i], parsed), warned(results[i])
        status, fields = _verdict(task, pc.case, pc.expected, outcome, seen)
        detail = None if status is None else _Later(task, pc, outcome, fields)
        out.append((pc, outcome, status, detail, results[i] if i < len(results) else None))
    return out


def judge_scored(prep, raw, flags=None, cell_errors=None, deadline=None):
    """The judged scored cases of a task (see :func:`judge`), or None where the task has no answers to judge.

    What :func:`needs_ladder` decides on, and what :func:`judge` reuses (``judged``) rather than judge them twice.
    """
    if flags or not isinstance(raw, dict) or _ended(prep.task.function, raw, cell_errors or {}):
        return None
    return _judged(prep.task, [pc for pc in prep.cases if pc.scored], raw, deadline)


def needs_ladder(prep, judged):
    """Whether a task's ladder must run: it has one, and a scored case failed (`judged`: :func:`judge_scored`).

    Only a failed group is diagnosed (its simplest failing case is a ladder case), and the diagnosis weighs the
    answers to every case of the task, the ladders of its other groups too; a task whose groups all pass has no
    use for its ladder.
    """
    return bool(judged) and any(status is not None for _, _, status, _, _ in judged) and \
        any(not pc.scored for pc in prep.cases)


def judge(prep, raw, flags, cell_errors, diagnose=None, deadline=None, ladder=None, judged=None):
    """Turn the child's raw result for one task into its :class:`~camtheory.grading.row.TaskResult`.

    Parameters
    ----------
    prep : Prepared
    raw : dict or None
        The child's ``task_end`` event for this task, answering its scored cases in order (or the
        runner's record of how it ended).
    flags : list of str
        Rules the intake analysis found broken (camtheory reference, forbidden names).
    cell_errors : dict
        Errors of the notebook's cells, by cell index.
    diagnose : callable, optional
        ``diagnose(prep, group_name, outcomes)`` -> (simplest, misconception) for a failed group.
    deadline : float, optional
        ``time.monotonic()`` after which no more case is judged (they fail, saying so) and no group
        diagnosed: what a submission's answers cost to check here is bounded (see :data:`JUDGE_SECONDS`).
    ladder : dict, optional
        The ``task_end`` event answering the task's ladder cases in order (run only when a scored case
        failed, :func:`needs_ladder`); without it, or where it did not run to its end, the diagnosis
        has only the scored cases.
    judged : list, optional
        :func:`judge_scored`'s answer for `raw`, when it was judged already.
    """
    task = prep.task
    name = task.function
    out = _task_row(prep, flags)
    if flags:
        out["status"] = "flagged"
        out["summary"] = f"{name} breaks a rule of the task, so it scores nothing: " + "; ".join(flags)
        for g in out["groups"]:
            g["status"] = "flagged"
        return out
    if raw is None:
        return out
    ended = _ended(name, raw, cell_errors)
    if ended:
        out["status"], out["summary"] = ended
        out["flagged"] = ended[0] == "flagged"
        for g in out["groups"]:
            g["status"] = ended[0]
        return out

    if judged is None:
        judged = judge_scored(prep, raw, deadline=deadline)
    steps = iter(judged)
    rungs = None
    if isinstance(ladder, dict) and not _ended(name, ladder, cell_errors):
        rungs = iter(_judged(task, [pc for pc in prep.cases if not pc.scored], ladder, deadline))
    groups = {g["name"]: g for g in out["groups"]}
    outcomes = []  # (prepared case, outcome, status, its detail or None where it passed, raw) in the cases' order
    for pc in prep.cases:
        if not pc.scored:
            if rungs is not None:
                outcomes.append(next(rungs))
            continue
        step = next(steps)
        outcomes.append(step)
        status, detail = step[2], step[3]
        g = groups[pc.group]
        g["cases_total"] += 1
        if status is None:
            g["cases_passed"] += 1
        elif g["failure"] is None:
            g["failure"] = detail()
            g["status"] = status
    for gname, g in groups.items():
        if g["cases_total"] and g["cases_passed"] == g["cases_total"]:
            g["passed"], g["points"], g["status"] = True, g["max_points"], "passed"
        elif diagnose is not None and g["failure"] is not None and (deadline is None or time.monotonic() < deadline):
            g["simplest"], g["misconception"] = diagnose(prep, gname, outcomes)
        out["cases_passed"] += g["cases_passed"]
    _no_credit_for_refusing_everything(prep, groups)
    out["points"] = points(sum(g["points"] for g in groups.values()))
    passed = [g for g in groups.values() if g["passed"]]
    if len(passed) == len(groups):
        out["status"] = "passed"
        out["summary"] = f"{name}: all {out['cases_total']} checks passed"
        return out
    failing = [g for g in groups.values() if not g["passed"]]
    first = failing[0]["failure"] or Detail(reason="no checks ran")
    if all(g["status"] == "not_implemented" for g in failing) and not passed:
        out["status"] = "not_implemented"
        out["summary"] = first["reason"]
    elif any(g["status"] == "timeout" for g in failing):
        out["status"] = "timeout" if not passed else "partial"
        out["summary"] = f"{name}: {first['reason']}"
    elif passed:
        out["status"] = "partial"
        out["summary"] = (f"{name}: {len(passed)} of {len(groups)} check groups passed "
                          f"({out['points']:g} of {task.points:g} points)")
    else:
        # Code that crashes on valid input is an error, even where its bad-input group merely "failed".
        errored = [g for g in failing if g["status"] == "error"]
        out["status"] = "error" if errored else "failed"
        out["summary"] = f"{name}: {(errored[0]['failure'] if errored else first)['reason']}"
    return out


def _error_only(prep, gname):
    scored = [pc for pc in prep.cases if pc.scored and pc.group == gname]
    return bool(scored) and all(pc.expected.error is not None for pc in scored)


def _no_credit_for_refusing_everything(prep, groups):
    """A group that only checks that bad input raises counts once the function also gets a valid input right.

    Otherwise ``raise ValueError`` as the whole body would earn the input-check points without the work.
    """
    refusing = [n for n in groups if _error_only(prep, n)]
    if not refusing or any(g["passed"] for n, g in groups.items() if n not in refusing):
        return
    for n in refusing:
        g = groups[n]
        if g["passed"]:
            g["passed"], g["points"], g["status"] = False, 0, "failed"
            g["failure"] = Detail(reason="these input checks count once the function also gets valid input right "
                                         "(no other check group passed)")

