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
    examples, True for every other case of the hidden tests.
    """

    group: str
    scored: bool
    case: object
    expected: object
    mutants: tuple = ()
    hidden: bool = True


@dataclass(frozen=True)
class Prepared:
    """A task with its prepared cases and the request sent to the child."""

    task: object
    cases: tuple
    payload: dict


# ---------------------------------------------------------------------------------------------
# Formatting values and calls for feedback
# ---------------------------------------------------------------------------------------------


def fmt(value, limit=400, digits=4):
    """Short, readable text of an input or output value, numbers to `digits` significant digits."""
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "fc":
            body = np.array2string(value, separator=", ", threshold=24, max_line_width=100,
                                   formatter={"float_kind": lambda x: f"{x:.{digits}g}",
                                              "complex_kind": lambda x: f"{x:.{digits}g}"})
        else:
            body = np.array2string(value, separator=", ", threshold=24, max_line_width=100)
        text = f"array({body})"
    elif isinstance(value, (float, np.floating)):
        text = f"{float(value):.{digits}g}"
    elif isinstance(value, (complex, np.complexfloating)):
        text = f"{complex(value):.{digits}g}"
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


def decode_result(task, raw):
    """The child's output of one case: ("ok", value) | ("error", info) | ("unreadable", why)."""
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
        got = SympyAnswer(got.text)
    return "ok", got


def judge_case(task, case, exp, outcome, warnings_seen=()):
    """(status, detail) of one case against `exp`; status None when the case passes.

    `outcome` is :func:`decode_result`'s answer. The same function judges a
    student against the reference and against a misconception's mutant.
    """
    kind, got = outcome
    detail = Detail(call=describe_call(task, case), note=case.note, expected=describe_expected(exp))
    if kind == "unreadable":
        detail["reason"] = got
        return "error", detail
    if kind == "error":
        etype = str(got.get("type", "Exception"))[:100]
        emsg = str(got.get("message", ""))[:300]
        where = f" ({got['where']})" if isinstance(got.get("where"), str) else ""
        detail["got"] = f"{etype}: {emsg}{where}"
        if got.get("timeout"):
            detail["reason"] = "it did not finish within the time limit"
            return "timeout", detail
        if got.get("not_implemented"):
            stub = got.get("stub") if isinstance(got.get("stub"), str) else None
            detail["stub"] = stub
            if stub and stub != task.function:
                detail["reason"] = (f"{task.function} calls {stub}, which is not implemented yet "
                                    f"(it raises NotImplementedError)")
            else:
                detail["reason"] = f"{task.function} is not implemented yet: it raises NotImplementedError"
            return "not_implemented", detail
        if exp.error is not None and exp.error.startswith("ValueError"):
            if got.get("value_error"):
                return None, detail
            detail["reason"] = "it should raise ValueError for this input"
            return "failed", detail
        if etype == "SystemExit":
            detail["reason"] = f"it called sys.exit({got.get('exit', '')}){where}"
            return "error", detail
        detail["reason"] = f"it raised {etype}"
        return ("failed" if exp.error is not None else "error"), detail
    detail["got"] = fmt(got)
    if exp.error is not None:
        detail["reason"] = ("it should raise ValueError for this input" if exp.error.startswith("ValueError")
                            else "the expected outcome here is an error")
        return "failed", detail
    reason = task.comparator()(exp.value, got, case)
    if reason:
        detail["reason"] = reason
        return "failed", detail
    if task.warns and exp.warned and not warnings_seen:
        detail["reason"] = "the result is right, but it should also warn (warnings.warn)"
        return "failed", detail
    return None, detail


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


def judge(prep, raw, flags, cell_errors, diagnose=None, deadline=None):
    """Turn the child's raw result for one task into its :class:`~camtheory.grading.row.TaskResult`.

    Parameters
    ----------
    prep : Prepared
    raw : dict or None
        The child's ``task_end`` event for this task (or the runner's record of how it ended).
    flags : list of str
        Rules the intake analysis found broken (camtheory reference, forbidden names).
    cell_errors : dict
        Errors of the notebook's cells, by cell index.
    diagnose : callable, optional
        ``diagnose(prep, group_name, outcomes)`` -> (simplest, misconception) for a failed group.
    deadline : float, optional
        ``time.monotonic()`` after which no more case is judged (they fail, saying so) and no group
        diagnosed: what a submission's answers cost to check here is bounded (see :data:`JUDGE_SECONDS`).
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
    ended = None
    if "killed" in raw:
        ended = ("timeout" if raw.get("timeout") else "crashed", f"while running {name}: {raw['killed']}")
    elif raw.get("missing"):
        ended = ("missing", f"{name} is not defined in the notebook{_cell_hint(cell_errors)}")
    elif "not_callable" in raw:
        ended = ("missing", f"{name} should be a function, but it is {raw['not_callable']}")
    elif str(raw.get("module", "")).split(".")[0] == "camtheory":
        ended = ("flagged", f"{name} is the camtheory reference function itself; write it yourself with numpy")
        out["flagged"] = True
    if ended:
        out["status"], out["summary"] = ended
        for g in out["groups"]:
            g["status"] = ended[0]
        return out

    results = raw.get("results") if isinstance(raw.get("results"), list) else []
    groups = {g["name"]: g for g in out["groups"]}
    outcomes = []  # (prepared case, outcome, status, detail) in request order
    for i, pc in enumerate(prep.cases):
        if deadline is not None and time.monotonic() > deadline:
            outcome = ("unreadable", f"the grader stopped judging this submission's answers: checking them took "
                                     f"longer than {JUDGE_SECONDS:g} s")
            status, detail = judge_case(task, pc.case, pc.expected, outcome)
        elif i >= len(results):
            outcome = ("unreadable", f"no result for this case (the task stopped after {len(results)} calls)")
            status, detail = judge_case(task, pc.case, pc.expected, outcome)
        else:
            outcome = decode_result(task, results[i])
            status, detail = judge_case(task, pc.case, pc.expected, outcome, warned(results[i]))
        detail.hidden = pc.hidden
        outcomes.append((pc, outcome, status, detail, results[i] if i < len(results) else None))
        if not pc.scored:
            continue
        g = groups[pc.group]
        g["cases_total"] += 1
        if status is None:
            g["cases_passed"] += 1
        elif g["failure"] is None:
            g["failure"] = detail
            g["status"] = status
    statuses = []
    for gname, g in groups.items():
        if g["cases_total"] and g["cases_passed"] == g["cases_total"]:
            g["passed"], g["points"], g["status"] = True, g["max_points"], "passed"
        elif diagnose is not None and g["failure"] is not None and (deadline is None or time.monotonic() < deadline):
            g["simplest"], g["misconception"] = diagnose(prep, gname, outcomes)
        statuses.append(g["status"])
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

